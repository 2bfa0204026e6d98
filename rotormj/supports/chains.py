"""Equivalent serial spring-mass chains of a support, and their exact synthesis.

A chain has masses ``m_1 .. m_N`` with ``m_1`` at the bearing (the driving point); spring
``k_i`` joins ``m_i`` to ``m_(i+1)`` and ``k_N`` joins ``m_N`` to the rigid baseplate
(paper eq. 25). Optional dampers ``c_i`` act in parallel with ``k_i``.

Synthesis (the inverse problem) goes from the poles and residues of the undamped
driving-point receptance

    H11(w) = sum_j r_j / (w_j^2 - w^2),   r_j > 0 (1/kg),

to the chain, exactly: ``m_1 = 1 / sum(r_j)``; Lanczos with full re-orthogonalisation on
``diag(w_j^2)`` from the unit vector ``sqrt(r_j m_1)`` gives the Jacobi matrix
``T = M^-1/2 K M^-1/2``; the masses and stiffnesses follow element by element from
``a_i = (k_(i-1) + k_i) / m_i`` (``k_0 = 0``) and ``b_i = -k_i / sqrt(m_i m_(i+1))``.
This is well conditioned where the coefficient matching of the paper (polynomial
coefficients) is not; see ``/work/shared/reference/findings.md``, "Chain synthesis".
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from rotormj.errors import FitError, RotormjError
from rotormj.frf.core import FRF


class ChainError(RotormjError, ValueError):
    """An invalid chain definition (names the offending array element)."""


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


def _check_array(name: str, a, strictly_positive: bool, n: int | None) -> np.ndarray:
    try:
        arr = np.asarray(a, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ChainError(f"{name}: expected real numbers ({exc})") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ChainError(f"{name}: expected a non-empty 1-D array, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise ChainError(f"{name}: expected {n} values (one per mass), got {arr.size}")
    for i, v in enumerate(arr):
        if not np.isfinite(v):
            raise ChainError(f"{name}[{i}]: must be finite, got {v:g}")
        if strictly_positive and not v > 0:
            raise ChainError(f"{name}[{i}]: must be > 0, got {v:g}")
        if not strictly_positive and v < 0:
            raise ChainError(f"{name}[{i}]: must be >= 0, got {v:g}")
    return arr


@dataclass(frozen=True)
class Chain:
    """A grounded serial spring-mass(-damper) chain, driving point at ``m_1``.

    Parameters
    ----------
    mass_kg : array, shape (N,)
        Masses ``m_1 .. m_N``, kg, > 0; ``m_1`` is at the bearing.
    stiffness_n_per_m : array, shape (N,)
        ``k_i`` joins ``m_i`` to ``m_(i+1)``; ``k_N`` joins ``m_N`` to ground. N/m, > 0.
    damping_n_s_per_m : array, shape (N,), optional
        Dampers ``c_i`` in parallel with ``k_i``, N s/m, >= 0. Default zeros.
    """

    mass_kg: np.ndarray
    stiffness_n_per_m: np.ndarray
    damping_n_s_per_m: np.ndarray | None = None

    def __post_init__(self):
        m = _check_array("mass_kg", self.mass_kg, True, None)
        k = _check_array("stiffness_n_per_m", self.stiffness_n_per_m, True, m.size)
        if self.damping_n_s_per_m is None:
            c = np.zeros(m.size)
        else:
            c = _check_array("damping_n_s_per_m", self.damping_n_s_per_m, False, m.size)
        object.__setattr__(self, "mass_kg", _readonly(m))
        object.__setattr__(self, "stiffness_n_per_m", _readonly(k))
        object.__setattr__(self, "damping_n_s_per_m", _readonly(c))

    @property
    def n_dof(self) -> int:
        """Number of masses N."""
        return self.mass_kg.size

    @property
    def is_damped(self) -> bool:
        return bool(np.any(self.damping_n_s_per_m > 0))

    def with_damping(self, damping_n_s_per_m) -> "Chain":
        """The same masses and springs with the given dampers, N s/m, shape (N,)."""
        return Chain(self.mass_kg, self.stiffness_n_per_m, damping_n_s_per_m)

    def __eq__(self, other):  # arrays: compare by value
        if not isinstance(other, Chain):
            return NotImplemented
        return (np.array_equal(self.mass_kg, other.mass_kg)
                and np.array_equal(self.stiffness_n_per_m, other.stiffness_n_per_m)
                and np.array_equal(self.damping_n_s_per_m, other.damping_n_s_per_m))

    __hash__ = None  # mutable-looking array fields: not hashable


# ---------------------------------------------------------------------------- forward model
def _tridiag_chain(v: np.ndarray) -> np.ndarray:
    """The eq. 25 pattern: diag ``v_(i-1) + v_i`` (``v_0 = 0``), off-diagonal ``-v_i``."""
    n = v.size
    d = v.copy()
    d[1:] += v[:-1]
    return np.diag(d) - np.diag(v[:-1], 1) - np.diag(v[:-1], -1) if n > 1 else np.diag(d)


def chain_matrices(chain: Chain) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness matrices of the chain (paper eq. 25).

    Returns
    -------
    M, C, K : arrays, shape (N, N)
        kg, N s/m, N/m. ``M`` diagonal; ``K[0, 0] = k_1``, ``K[i, i] = k_i + k_(i+1)``
        (1-based), ``K[i, i+1] = -k_(i+1)``; ``C`` has the pattern of ``K``.
    """
    return (np.diag(np.array(chain.mass_kg)), _tridiag_chain(np.array(chain.damping_n_s_per_m)),
            _tridiag_chain(np.array(chain.stiffness_n_per_m)))


def _jacobi_of_chain(chain: Chain) -> tuple[np.ndarray, np.ndarray]:
    """Diagonal ``a`` (N,) and off-diagonal ``b`` (N-1,) of ``M^-1/2 K M^-1/2``, 1/s^2."""
    m, k = chain.mass_kg, chain.stiffness_n_per_m
    a = k.copy()
    a[1:] += k[:-1]
    a = a / m
    b = -k[:-1] / np.sqrt(m[:-1] * m[1:])
    return a, b


def chain_modes(chain: Chain) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies and driving-point residues of the chain.

    Returns
    -------
    natural_freq_hz : array, shape (N,)
        Ascending, Hz.
    residues_per_kg : array, shape (N,)
        ``r_j = phi_1j^2`` of the mass-normalised modes, 1/kg, so that
        ``H11(w) = sum_j r_j / (w_j^2 - w^2)``.

    Notes
    -----
    Float64 (LAPACK tridiagonal eigensolver). Residues far below ``eps * 1/m_1`` are not
    accurate in float64; see findings.md ("hidden" modes of random-order chains).
    """
    a, b = _jacobi_of_chain(chain)
    lam, u = scipy.linalg.eigh_tridiagonal(a, b)
    r = u[0, :] ** 2 / chain.mass_kg[0]
    return np.sqrt(np.maximum(lam, 0.0)) / (2 * np.pi), r


def chain_natural_frequencies_hz(chain: Chain) -> np.ndarray:
    """Undamped natural frequencies of the grounded chain, Hz, ascending, shape (N,)."""
    a, b = _jacobi_of_chain(chain)
    lam = scipy.linalg.eigh_tridiagonal(a, b, eigvals_only=True)
    return np.sqrt(np.maximum(lam, 0.0)) / (2 * np.pi)


def chain_antiresonances_hz(chain: Chain) -> np.ndarray:
    """Undamped anti-resonances of the driving point ``H11``, Hz, shape (N-1,).

    They are the natural frequencies of the chain with ``m_1`` held fixed.
    """
    if chain.n_dof == 1:
        return np.zeros(0)
    a, b = _jacobi_of_chain(chain)
    lam = scipy.linalg.eigh_tridiagonal(a[1:], b[1:], eigvals_only=True)
    return np.sqrt(np.maximum(lam, 0.0)) / (2 * np.pi)


def chain_receptance(chain: Chain, freq_hz) -> np.ndarray:
    """Driving-point receptance at ``m_1``.

    Parameters
    ----------
    chain : Chain
    freq_hz : array_like, shape (nf,)
        Frequencies, Hz.

    Returns
    -------
    h : complex array, shape (nf,)
        ``X_1 / F_1``, m/N, for ``(K + j w C - w^2 M) X = F``. At an exact undamped
        resonance the solve is singular and the value is not finite.
    """
    M, C, K = chain_matrices(chain)
    return receptance_from_matrices(M, C, K, freq_hz, dof=0)


def chain_frf(chain: Chain, freq_hz, label: str = "ob.y") -> FRF:
    """The chain's driving-point receptance as an :class:`FRF`, ``h`` shape (nf, 1, 1)."""
    f = np.asarray(freq_hz, dtype=float)
    h = chain_receptance(chain, f)
    return FRF(f, h[:, None, None], (label,), (label,), "receptance", {"source": "chain"})


def modal_damping_matrix(chain: Chain, damping_ratio) -> np.ndarray:
    """Full modal damping matrix ``C = M Phi diag(2 zeta_j w_j) Phi^T M``, N s/m, (N, N).

    ``Phi`` holds the mass-normalised undamped modes, so ``Phi^T C Phi = diag(2 zeta w)``
    exactly: every mode keeps its real residue and gets the damping ratio ``zeta_j``.
    This is not a chain of dampers (it couples every mass); it is how test data with
    exact modal damping are made.
    """
    M, _, K = chain_matrices(chain)
    lam, phi = scipy.linalg.eigh(K, M)
    zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), lam.shape)
    w = np.sqrt(lam)
    return M @ phi @ np.diag(2 * zeta * w) @ phi.T @ M


def receptance_from_matrices(M, C, K, freq_hz, dof: int = 0) -> np.ndarray:
    """Driving-point receptance at ``dof`` of general ``(M, C, K)``, m/N, complex (nf,)."""
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    w = 2 * np.pi * f
    Z = K[None] + 1j * w[:, None, None] * C[None] - (w[:, None, None] ** 2) * M[None]
    rhs = np.zeros((f.size, K.shape[0], 1), dtype=complex)
    rhs[:, dof, 0] = 1.0
    try:
        return np.linalg.solve(Z, rhs)[:, dof, 0]
    except np.linalg.LinAlgError:
        # A line sits exactly on an undamped resonance: solve the others, flag those.
        sign, _ = np.linalg.slogdet(Z)
        ok = sign != 0
        h = np.full(f.size, np.inf + 0j)
        if np.any(ok):
            h[ok] = np.linalg.solve(Z[ok], rhs[ok])[:, dof, 0]
        return h


# -------------------------------------------------------------------------------- synthesis
def _lanczos_full(lam: np.ndarray, q0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lanczos on ``diag(lam)`` from unit ``q0`` with full re-orthogonalisation.

    Returns the Jacobi matrix's diagonal ``alpha`` (n,) and off-diagonal ``beta`` (n-1,),
    ``beta > 0``. Re-orthogonalising twice against all previous vectors ("twice is
    enough") keeps the basis orthogonal to working precision; plain Lanczos loses it
    from n ~ 10 on spread spectra (findings.md).
    """
    n = lam.size
    Q = np.zeros((n, n))
    alpha = np.zeros(n)
    beta = np.zeros(max(n - 1, 0))
    Q[:, 0] = q0 / np.linalg.norm(q0)
    for j in range(n):
        q = Q[:, j]
        v = lam * q
        alpha[j] = q @ v
        if j == n - 1:
            break
        for _ in range(2):
            v = v - Q[:, : j + 1] @ (Q[:, : j + 1].T @ v)
        bj = np.linalg.norm(v)
        if not bj > 0:
            raise FitError(f"synthesis: Krylov space exhausted at step {j + 1} of {n} "
                           "(repeated natural frequencies or a zero residue)")
        beta[j] = bj
        Q[:, j + 1] = v / bj
    return alpha, beta


def synthesize_chain(natural_freq_hz, residues_per_kg) -> Chain:
    """The unique grounded chain whose undamped driving-point receptance has these modes.

    Parameters
    ----------
    natural_freq_hz : array_like, shape (N,)
        Distinct natural frequencies, Hz, > 0 (any order).
    residues_per_kg : array_like, shape (N,)
        Residues ``r_j > 0`` of ``H11(w) = sum_j r_j / (w_j^2 - w^2)``, 1/kg.

    Returns
    -------
    Chain
        N masses and stiffnesses (no dampers), ``m_1`` at the driving point.

    Raises
    ------
    FitError
        A non-positive or non-finite residue or frequency, repeated frequencies, or (never
        in exact arithmetic for valid data) a non-positive recovered element.
    """
    f = np.atleast_1d(np.asarray(natural_freq_hz, dtype=float))
    r = np.atleast_1d(np.asarray(residues_per_kg, dtype=float))
    if f.shape != r.shape or f.ndim != 1 or f.size == 0:
        raise FitError(f"synthesis: natural_freq_hz and residues_per_kg must be 1-D of equal "
                       f"length, got {f.shape} and {r.shape}")
    order = np.argsort(f)
    f, r = f[order], r[order]
    for j in range(f.size):
        if not (np.isfinite(f[j]) and f[j] > 0):
            raise FitError(f"synthesis: mode {j + 1} natural frequency must be > 0 and finite, "
                           f"got {f[j]:g} Hz")
        if not (np.isfinite(r[j]) and r[j] > 0):
            raise FitError(f"synthesis: mode {j + 1} at {f[j]:.6g} Hz has residue {r[j]:.4g} 1/kg; "
                           "a chain needs every residue > 0")
    if f.size > 1 and np.any(np.diff(f) <= 0):
        j = int(np.flatnonzero(np.diff(f) <= 0)[0])
        raise FitError(f"synthesis: modes {j + 1} and {j + 2} share the frequency {f[j]:.6g} Hz; "
                       "a driving point sees one mode per frequency")
    lam = (2 * np.pi * f) ** 2
    m1 = 1.0 / np.sum(r)
    # Scale to unit spectral radius: the recursion is homogeneous, and this keeps the
    # Lanczos vectors O(1) whatever the frequency range.
    scale = lam[-1]
    alpha, beta = _lanczos_full(lam / scale, np.sqrt(r * m1))
    alpha = alpha * scale
    beta = beta * scale  # |b_i| = k_i / sqrt(m_i m_(i+1))
    n = f.size
    m = np.zeros(n)
    k = np.zeros(n)
    m[0] = m1
    k_prev = 0.0
    for i in range(n):  # element by element down the chain
        k[i] = alpha[i] * m[i] - k_prev
        if not (np.isfinite(k[i]) and k[i] > 0):
            raise FitError(f"synthesis: stiffness k_{i + 1} came out {k[i]:.4g} N/m (round-off "
                           "in an ill-conditioned spectrum)")
        if i < n - 1:
            m[i + 1] = k[i] ** 2 / (beta[i] ** 2 * m[i])
            if not (np.isfinite(m[i + 1]) and m[i + 1] > 0):
                raise FitError(f"synthesis: mass m_{i + 2} came out {m[i + 1]:.4g} kg")
        k_prev = k[i]
    return Chain(m, k)
