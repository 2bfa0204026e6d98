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
coefficients) is not: measured on random float64 chains, Lanczos with full
re-orthogonalisation reaches 1.5e-14 at n = 5 and 3.5e-12 at n = 40, where plain Lanczos fails
from n = 10 and the paper's coefficient matching recovered 6 % of n = 5 chains.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from rotormj.errors import FitError, RotormjError
from rotormj.frf.core import FRF
from rotormj.arrays import readonly_float as _readonly


class ChainError(RotormjError, ValueError):
    """An invalid chain definition (names the offending array element)."""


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


# ------------------------------------------------------------------------- fit from an FRF
@dataclass(frozen=True)
class FitResult:
    """An equivalent chain fitted to a driving-point FRF.

    Attributes
    ----------
    chain : Chain
        Masses, springs and dampers; ``chain.n_dof`` = modes kept (+1, see ``fit_chain``).
    frf : FRF
        The chain's receptance on the data lines, ``h`` shape (nf, 1, 1).
    fit_error_db : dict
        ``{"max": ..., "rms": ...}`` of ``|20 log10 |H_fit / H_data||``, dB, over the
        lines away from the chain's anti-resonances.
    dropped_modes : list of dict
        ``{"frequency_hz", "residue_per_kg", "reason"}`` of modes left out.
    poles : PoleResidueFit
        The underlying pole-residue identification.
    label : str
        DOF label of the driving point.
    extra_dof : bool
        True when the last DOF stands for the out-of-band residual compliance.
    frf_modal : FRF
        The chain's masses and springs with the identified modal damping
        ``C = M Phi diag(2 zeta_j w_j) Phi^T M`` (see :func:`modal_damping_matrix`) instead of
        the discrete dampers. Discrete dampers ``c_i >= 0`` cannot give every mode its own
        damping ratio (Table 4 y with 2 % in all modes needs negative ``c_2, c_5``), so
        ``frf`` is only approximate at the peaks; ``frf_modal`` is the faithful one.
    low_dof : bool
        True when one DOF (the lowest mode) stands for the content below the first line of
        band-limited data: the poles there and the residual inertance ``-R_m / w^2``.
    """

    chain: Chain
    frf: FRF
    fit_error_db: dict
    dropped_modes: list
    poles: object
    label: str = "ob.y"
    extra_dof: bool = False
    frf_modal: FRF | None = None
    low_dof: bool = False


#: Lump the content below the first line of band-limited data (poles there and the residual
#: inertance) into one low chain DOF (fit_chain); False: the previous path (R_m ignored).
LOW_BAND = True
#: Jacobian of the damper fit: "analytic" (one tridiagonal solve per step) or "2-point"
#: (finite differences, N + 1 dense solves per step; the earlier path, kept for the benchmark).
DAMPER_JACOBIAN = "analytic"


def _chain_displacements(m, k, c, w) -> np.ndarray:
    """Displacements ``x (nf, N)`` of the chain for a unit force on ``m_1``, all lines at once.

    ``(K + j w C - w^2 M) x = e_1`` is tridiagonal: the Thomas algorithm, vectorised over the
    lines, O(nf N) (a dense solve per line is O(nf N^3)). Chains are diagonally dominant
    enough in practice; a zero pivot (an undamped line exactly on a resonance) gives inf.
    """
    n = m.size
    jw = 1j * w[:, None]
    kk = k[None] + jw * c[None]                         # complex spring i (m_i to m_(i+1) / ground)
    diag = kk.copy()
    diag[:, 1:] += kk[:, :-1]
    diag = diag - (w[:, None] ** 2) * m[None]
    off = -kk[:, :-1]                                   # Z[i, i+1] = Z[i+1, i]
    nf = w.size
    cp = np.zeros((nf, max(n - 1, 0)), complex)
    dp = np.zeros((nf, n), complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        beta = diag[:, 0]
        dp[:, 0] = 1.0 / beta
        for i in range(1, n):
            cp[:, i - 1] = off[:, i - 1] / beta
            beta = diag[:, i] - off[:, i - 1] * cp[:, i - 1]
            dp[:, i] = -off[:, i - 1] * dp[:, i - 1] / beta
        x = np.empty((nf, n), complex)
        x[:, -1] = dp[:, -1]
        for i in range(n - 2, -1, -1):
            x[:, i] = dp[:, i] - cp[:, i] * x[:, i + 1]
    return x


def _fit_dampers(chain: Chain, wn: np.ndarray, zeta: np.ndarray, freq_hz: np.ndarray,
                 target: np.ndarray) -> np.ndarray:
    """Dampers ``c_i >= 0`` whose chain FRF matches ``target`` (the identified modal model).

    Step 1, modal form: with ``Phi`` the mass-normalised modes of the chain, the diagonal
    modal damping is linear in ``c``: ``sum_i c_i (phi_ij - phi_(i+1)j)^2 = 2 zeta_j w_j``
    (``phi_(N+1) = 0``). Solved by non-negative least squares, each row divided by its
    right-hand side (relative error in each zeta_j).
    Step 2: ``least_squares`` on ``c >= 0`` of the relative FRF error, from step 1, so that
    the non-proportional chain dampers reproduce the peaks even where no ``c >= 0`` gives
    the modal damping exactly.
    """
    if not np.any(zeta > 0):
        return np.zeros(chain.n_dof)
    M, _, K = chain_matrices(chain)
    lam, phi = scipy.linalg.eigh(K, M)
    d = phi - np.vstack([phi[1:], np.zeros((1, phi.shape[1]))])
    A = (d**2).T  # (modes, dampers)
    b = 2 * zeta * wn
    wt = 1.0 / np.maximum(b, 1e-300)
    c0, _ = scipy.optimize.nnls(A * wt[:, None], b * wt)
    wtf = 1.0 / np.abs(target)
    scale = np.maximum(np.max(c0), 1e-300)

    w = 2 * np.pi * np.asarray(freq_hz, dtype=float)
    m, k = np.asarray(chain.mass_kg), np.asarray(chain.stiffness_n_per_m)
    memo: dict = {}

    def state(q):
        key = q.tobytes()
        if key not in memo:
            memo.clear()
            memo[key] = _chain_displacements(m, k, np.maximum(q, 0) * scale, w)
        return memo[key]

    def fun(q):
        e = (state(q)[:, 0] - target) * wtf
        return np.concatenate([e.real, e.imag])

    def jac(q):
        # H = e1' Z^-1 e1 with Z symmetric: dH/dc_i = -j w (x_i - x_(i+1))^2, x = Z^-1 e1
        x = state(q)
        dx = x - np.concatenate([x[:, 1:], np.zeros((x.shape[0], 1))], axis=1)
        J = (-1j * w[:, None] * dx**2 * scale) * wtf[:, None]
        J = J * (q > 0)[None] if np.any(q < 0) else J
        return np.concatenate([J.real, J.imag])

    sol = scipy.optimize.least_squares(fun, c0 / scale, jac=jac if DAMPER_JACOBIAN == "analytic" else "2-point",
                                       bounds=(0, np.inf), method="trf", x_scale=1.0, max_nfev=50 * chain.n_dof)
    c = sol.x * scale
    return c if np.sum(fun(sol.x) ** 2) <= np.sum(fun(c0 / scale) ** 2) else c0


def _fit_error_db(chain: Chain, freq_hz, h_fit, h_data, zeta_typ: float) -> dict:
    """Max and RMS dB error away from anti-resonances (within max(2 zeta, 1 %) of each)."""
    fa = chain_antiresonances_hz(chain)
    f = np.asarray(freq_hz)
    keep = np.ones(f.size, dtype=bool)
    half = max(2 * zeta_typ, 0.01)
    for x in fa:
        keep &= np.abs(f - x) > half * x
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.abs(20 * np.log10(np.abs(h_fit[keep]) / np.abs(h_data[keep])))
    e = e[np.isfinite(e)]
    if e.size == 0:
        return {"max": float("nan"), "rms": float("nan")}
    return {"max": float(np.max(e)), "rms": float(np.sqrt(np.mean(e**2)))}


def _as_driving_point(frf_or_arrays, dof):
    if isinstance(frf_or_arrays, FRF):
        frf = frf_or_arrays
        if frf.kind != "receptance":
            frf = frf.to("receptance")
        if dof is None:
            if len(frf.outputs) != 1 or len(frf.inputs) != 1:
                raise FitError(f"fit_chain: the FRF has {len(frf.outputs)}x{len(frf.inputs)} entries; "
                               "name the driving point with dof=")
            dof = frf.outputs[0]
            if frf.inputs[0] != dof:
                raise FitError(f"fit_chain: {frf.outputs[0]}/{frf.inputs[0]} is a transfer FRF; "
                               "a chain needs a driving point")
        return np.array(frf.freq_hz), frf.values(dof, dof), dof
    try:
        f, h = frf_or_arrays
    except (TypeError, ValueError):
        raise FitError("fit_chain: expected an FRF or a (freq_hz, h) pair") from None
    return np.asarray(f, dtype=float), np.asarray(h).astype(complex).ravel(), dof or "ob.y"


def fit_chain(frf_or_arrays, n_dof: int | None = None, drop_unrealizable: bool = False, *,
              dof: str | None = None, noise_level: float | None = None,
              min_significance: float = 5.0) -> FitResult:
    """Fit an equivalent chain (with dampers) to a measured driving-point receptance.

    Parameters
    ----------
    frf_or_arrays : FRF or (freq_hz, h)
        An FRF (driving point ``dof``; receptance, or converted to it) or arrays:
        ``freq_hz`` (nf,) Hz and complex ``h`` (nf,) m/N.
    n_dof : int, optional
        Chain size. None: one DOF per identified in-band mode, plus one when poles were
        identified above the top line (see below). ``n_modes + 1`` (the paper's rule,
        one DOF more than the resonances): the extra DOF is an undamped mode placed above
        the band that stands for the residual compliance ``R_c``: its frequency is refitted
        (bounded to >= 1.2 x the highest line) together with the in-band modes, its residue
        ``R_c w_e^2`` starts from the fitted ``R_c``. Larger: the extra in-band modes are
        forced into the fit and checked like the others (typically "lost in noise").
        Smaller than the identified modes: FitError. Poles identified above the top line
        (modes just above the band, whose skirts a constant ``R_c`` cannot follow, and poles
        standing for the modes far above) are not chain modes: with ``R_c`` they make one
        extra DOF whose static compliance and ``w^2`` slope match theirs (exact to
        ``O((w / w_j)^4)``), damped like them; it counts as the ``n_modes + 1``-th DOF.
    drop_unrealizable : bool
        Drop modes no chain can represent (negative residue; residue below the noise) and
        list them in ``dropped_modes``, instead of raising FitError.
    dof : str, optional
        Driving-point label when the FRF holds several DOFs.
    noise_level : float, optional
        Relative noise of the data; default estimated from the fit residual.
    min_significance : float
        A mode whose residue is below ``min_significance`` standard errors, or whose peak
        is below 3 x the noise level of the response there, is "lost in noise".

    Returns
    -------
    FitResult

    Raises
    ------
    FitError
        Unrealizable data (names the mode and its frequency), unless ``drop_unrealizable``.
    """
    from rotormj.supports.polefit import fit_poles_residues

    f, h, label = _as_driving_point(frf_or_arrays, dof)
    pr = fit_poles_residues(f, h, None, noise_level=noise_level, min_significance=min_significance)
    forced = ""   # the FitError's preamble when n_dof forces modes the data do not show
    if n_dof is not None:
        if n_dof < 1:
            raise FitError(f"fit_chain: n_dof must be >= 1, got {n_dof}")
        fin = pr.natural_freq_hz[pr.natural_freq_hz <= f[-1]]
        if n_dof < fin.size:
            raise FitError(f"fit_chain: the band holds {fin.size} resonances "
                           f"({', '.join(f'{x:.1f}' for x in fin)} Hz); "
                           f"n_dof = {n_dof} cannot represent them")
        if n_dof > fin.size + 1:
            # more DOFs than the data show modes: the extra ones are forced into the fit
            forced = (f"n_dof = {n_dof} asks for {n_dof - 1} in-band modes (+ 1 residual DOF), but the data show "
                      f"{fin.size} resonance{'s' if fin.size != 1 else ''}"
                      + (f" ({', '.join(f'{x:.1f}' for x in fin)} Hz)" if fin.size else "")
                      + f"; use n_dof <= {fin.size + 1}. ")
            pr = fit_poles_residues(f, h, n_dof - 1, noise_level=noise_level)

    dropped = []
    # Modes above the top line (the skirt of a mode just above the band, or poles standing
    # for the modes far above) are not the chain's own: with R_c they are the out-of-band
    # residual, lumped into one extra DOF below.
    above = pr.natural_freq_hz > f[-1]
    # Likewise below the first line (band-limited data starting above 0 Hz): poles there and
    # the residual inertance -R_m / w^2 are the content of the modes below the band, lumped
    # into one low DOF (automatic chain size only; LOW_BAND = False: the previous path).
    below = (pr.natural_freq_hz < f[0]) if (LOW_BAND and n_dof is None and f[0] > 0) else np.zeros(pr.n_modes, bool)
    keep = ~above & ~below
    sig = pr.significance
    for j in np.flatnonzero(keep):
        fj, rj = float(pr.natural_freq_hz[j]), float(pr.residues_per_kg[j])
        reason = None
        if rj <= 0:
            reason = ("negative residue: an anti-phase mode (or a transfer FRF); "
                      "no chain of positive masses and springs has it")
        elif sig[j] < min_significance or pr.peak_fraction[j] < 3 * pr.noise_level:
            reason = (f"residue lost in noise (peak {pr.peak_fraction[j]:.2g} of |H| vs noise "
                      f"{pr.noise_level:.2g}; {sig[j]:.2g} standard errors)")
        if reason:
            if not drop_unrealizable:
                raise FitError(f"{forced}mode {j + 1} at {fj:.6g} Hz (residue {rj:.4g} 1/kg): {reason}")
            keep[j] = False
            dropped.append({"frequency_hz": fj, "residue_per_kg": rj, "reason": reason})
    fk, zk, rk = pr.natural_freq_hz[keep], pr.damping_ratio[keep], pr.residues_per_kg[keep]
    n_in = int(np.sum(~above))
    extra = False
    low = False
    if LOW_BAND and n_dof is None and f[0] > 0:
        # Content below the band: sum r_j / (w_j^2 - w^2) = -T1 / w^2 - T2 / w^4 - ... for w above
        # the w_j, T1 = R_m + sum r_j, T2 = sum r_j w_j^2; one DOF r_l / (w_l^2 - w^2) with
        # r_l = T1 and w_l^2 = T2 / T1 matches both (exact to O((w_j / w)^6)); with R_m alone
        # (T2 = 0, a free mass to a grounded chain) w_l is 0.1 x the first line, where its own
        # w_l^2 / w^2 adds at most 1 % at the first line.
        rb, wb = pr.residues_per_kg[below], 2 * np.pi * pr.natural_freq_hz[below]
        t1 = float(np.sum(rb)) + pr.residual_inertance_per_kg
        t2 = float(np.sum(rb * wb**2))
        w0 = 2 * np.pi * f[0]
        # worth a DOF where it changes the first line by more than the noise (and the fit's
        # own error on exact data)
        visible = abs(t1) / w0**2 > max(3 * pr.noise_level, 1e-3) * abs(h[0])
        if t1 > 0 and visible:
            wl = float(np.clip(np.sqrt(t2 / t1) if t2 > 0 else 0.1 * w0, 0.1 * w0, 0.95 * w0))
            fk, rk = np.append(fk, wl / (2 * np.pi)), np.append(rk, t1)
            zl = pr.damping_ratio[below]
            zk = np.append(zk, float(np.median(zl)) if zl.size else (float(np.median(zk)) if zk.size else 0.02))
            low = True
        elif visible or np.any(below):
            reason = (f"content below the first line ({f[0]:.6g} Hz) with a negative residual inertance "
                      f"({t1:.3g} 1/kg): not representable by a chain")
            if t1 <= 0 and visible:
                if not drop_unrealizable:
                    raise FitError(f"below {f[0]:.6g} Hz: {reason}")
                dropped.append({"frequency_hz": float("nan"), "residue_per_kg": t1, "reason": reason})
    if np.any(above):
        # Out-of-band content: the modes above the band and R_c, as one undamped-like DOF
        # whose static compliance S0 and w^2 slope S1 (the first two terms of the Taylor series
        # of r / (w_j^2 - w^2)) are those of the lumped content: exact to O((w / w_j)^4).
        ra, wa = pr.residues_per_kg[above], 2 * np.pi * pr.natural_freq_hz[above]
        s0 = float(np.sum(ra / wa**2)) + pr.residual_compliance_m_per_n
        s1 = float(np.sum(ra / wa**4))
        w_min = 2 * np.pi * 1.05 * max(f[-1], float(np.max(fk)) if fk.size else 0.0)
        if s0 > 0:
            we = max(np.sqrt(s0 / s1), w_min) if s1 > 0 else 2 * w_min
            fk, rk = np.append(fk, we / (2 * np.pi)), np.append(rk, s0 * we**2)
            # its damping: that of the lumped modes (typical), so the damper fit has a target
            zk = np.append(zk, float(np.median(pr.damping_ratio[above])))
            extra = True
        else:
            reason = (f"negative static compliance of the content above the band ({s0:.3g} m/N): "
                      "not representable")
            if not drop_unrealizable:
                raise FitError(f"above {f[-1]:.6g} Hz: {reason}")
            dropped.append({"frequency_hz": float("nan"), "residue_per_kg": s0, "reason": reason})
    elif n_dof is not None and n_dof == n_in + 1:
        rc = pr.residual_compliance_m_per_n
        if rc > 0:
            # Fit the extra undamped out-of-band mode with the in-band ones: a one-term model
            # of the residual compliance (and its rise towards the band edge).
            fe, re_ = _fit_extra_mode(f, h, pr, rc)
            fk, zk, rk = np.append(fk, fe), np.append(zk, 0.0), np.append(rk, re_)
            extra = True
        else:
            reason = (f"no positive residual compliance above the band (fitted {rc:.3g} m/N) "
                      "to represent with the extra DOF")
            if not drop_unrealizable:
                raise FitError(f"extra DOF {n_dof} above {f[-1]:.6g} Hz: {reason}")
            dropped.append({"frequency_hz": float("nan"), "residue_per_kg": 0.0, "reason": reason})
    if fk.size == 0:
        raise FitError("fit_chain: no realizable mode left")
    base = synthesize_chain(fk, rk)
    wn = 2 * np.pi * fk
    w = 2 * np.pi * f
    target = np.sum(rk / (wn**2 - w[:, None] ** 2 + 2j * zk * wn * w[:, None]), axis=1)
    # The chain's modes come out in ascending order: pair them with the sorted zeta.
    c = _fit_dampers(base, 2 * np.pi * chain_natural_frequencies_hz(base), zk[np.argsort(fk)], f, target)
    chain = base.with_damping(c)
    h_fit = chain_receptance(chain, f)
    err = _fit_error_db(chain, f, h_fit, h, float(np.median(zk)) if zk.size else 0.0)
    frf = FRF(f, h_fit[:, None, None], (label,), (label,), "receptance", {"source": "fit_chain"})
    M, _, K = chain_matrices(base)
    h_modal = receptance_from_matrices(M, modal_damping_matrix(base, zk[np.argsort(fk)]), K, f)
    frf_modal = FRF(f, h_modal[:, None, None], (label,), (label,), "receptance",
                    {"source": "fit_chain, modal damping"})
    return FitResult(chain, frf, err, dropped, pr, label, extra, frf_modal, low)


def _fit_extra_mode(f, h, pr, rc):
    """Frequency (Hz) and residue (1/kg) of an out-of-band mode standing for ``R_c``.

    The in-band modes are held; the mode ``r_e / (w_e^2 - w^2)`` replaces ``R_c`` and is
    fitted to the data's relative residual with ``w_e >= 1.2 x`` the top line.
    """
    w = 2 * np.pi * np.asarray(f)
    inband = pr.evaluate(f, include_residual=False)
    if pr.residual_inertance_per_kg:
        inband = inband - pr.residual_inertance_per_kg / w**2
    wt = 1 / np.abs(h)
    w_lo = 1.2 * w[-1]

    def fun(p):
        we = w_lo * (1 + np.exp(p[0]))
        re_ = rc * we**2 * np.exp(p[1])
        e = (inband + re_ / (we**2 - w**2) - h) * wt
        return np.concatenate([e.real, e.imag])

    sol = scipy.optimize.least_squares(fun, [np.log(1.0), 0.0], method="lm")
    we = w_lo * (1 + np.exp(sol.x[0]))
    return we / (2 * np.pi), rc * we**2 * np.exp(sol.x[1])


def fit_chains(frf: FRF, **kwargs) -> dict:
    """:func:`fit_chain` for every driving point of ``frf`` (labels in both outputs and inputs).

    Returns ``{label: FitResult}``.
    """
    labels = [x for x in frf.outputs if x in frf.inputs]
    return {lab: fit_chain(frf, dof=lab, **kwargs) for lab in labels}
