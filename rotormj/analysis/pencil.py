"""Quadratic eigenproblems and modal synthesis of receptances.

Both receptances a rotor engineer needs have the form ``P(w)^-1`` with

    P(w) = A0 + w A1 + w^2 A2,

fixed spin speed Omega:   A0 = K, A1 = j (C + Omega G), A2 = -M
synchronous (Omega = w):  A0 = K, A1 = j C,             A2 = -(M - j G)

One eigendecomposition of the companion linearisation then gives the receptance between any
DOFs at any number of frequencies at the cost of a modal sum (no solve per frequency):

    P(w)^-1 = X diag(1 / (w - mu)) Y,   X = V[:n], Y = (V^-1)[:, n:] A2^-1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sl

from rotormj.errors import RotormjError
from rotormj.system import LinearSystem


@dataclass(frozen=True)
class Pencil:
    """Eigendecomposition of a quadratic pencil; mu are the roots w of det P(w) = 0."""

    mu: np.ndarray  # (2n,)
    X: np.ndarray   # (n, 2n) right eigenvectors (displacement part)
    Y: np.ndarray   # (2n, n) left factor, including A2^-1
    cond: float     # condition number of the eigenvector matrix


def _cond1(V, Vinv) -> float:
    """1-norm condition number from the inverse we already have (an SVD would cost more than the eig)."""
    return float(np.linalg.norm(V, 1) * np.linalg.norm(Vinv, 1))


def _w0(A0, A2) -> float:
    """Frequency scale (rad/s) that balances [x; w x] in the first-order forms; without it the
    velocity half of high modes dominates and the eigenvector matrix is needlessly ill-conditioned."""
    return float(np.sqrt(np.linalg.norm(A0, 1) / max(np.linalg.norm(A2, 1), 1e-300))) or 1.0


def quadratic_pencil(A0: np.ndarray, A1: np.ndarray, A2: np.ndarray) -> Pencil:
    """Eigen-decompose P(w) = A0 + w A1 + w^2 A2 through its companion form."""
    n = A0.shape[0]
    A2inv = np.linalg.inv(A2)
    w0 = _w0(A0, A2)
    # standard form: w z = B z with z = [x; w x / w0]
    B = np.zeros((2 * n, 2 * n), dtype=complex)
    B[:n, n:] = w0 * np.eye(n)
    B[n:, :n] = -(A2inv @ A0) / w0
    B[n:, n:] = -A2inv @ A1
    mu, V = sl.eig(B, overwrite_a=True, check_finite=False)
    Vinv = np.linalg.inv(V)
    # (w I - B)^-1 applied to [0; A2^-1 f / w0] gives [x; w x / w0]
    return Pencil(mu, V[:n], Vinv[:, n:] @ A2inv / w0, _cond1(V, Vinv))


def fixed_speed_pencil(system: LinearSystem, speed_rad_s: float) -> Pencil:
    """Fixed spin speed: the real first-order form x' = A x, x = [q; q' / w0] (real eig is
    ~2.5x cheaper than the complex companion form).  (jw - lambda)^-1 = -j (w - mu)^-1,
    mu = -j lambda.  Speed-dependent bearings are taken at ``speed_rad_s``."""
    system = system.at_speed(speed_rad_s)
    n = system.n
    Minv = np.linalg.inv(system.M)
    w0 = _w0(system.K, system.M)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = w0 * np.eye(n)
    A[n:, :n] = -(Minv @ system.K) / w0
    A[n:, n:] = -Minv @ (system.C + speed_rad_s * system.G)
    lam, V = sl.eig(A, overwrite_a=True, check_finite=False)
    Vinv = np.linalg.inv(V)
    return Pencil(-1j * lam, V[:n], -1j * (Vinv[:, n:] @ Minv) / w0, _cond1(V, Vinv))


def synchronous_pencil(system: LinearSystem) -> Pencil:
    """Synchronous whirl, P(w) = K + j w C - w^2 (M - j G).

    Without damping this is a linear pencil in w^2 of half the companion size:
    K V = M' V L, M' = M - j G, so P^-1 = V diag(1 / (L - w^2)) V^-1 M'^-1, written as modal
    fractions in w with 1 / (L - w^2) = (1 / 2s) (1 / (w + s) - 1 / (w - s)), s = sqrt(L).

    Only for constant coefficients: with bearings that follow the spin speed the synchronous
    problem is not a polynomial pencil (see :func:`synchronous_direct_receptance`).
    """
    if system.speed_dependent:
        raise RotormjError(f"{system.name or 'system'}: bearing coefficients depend on speed, so the synchronous "
                           "problem has no single pencil; evaluate it speed by speed")
    Mp = system.M - 1j * system.G
    if np.any(system.C):
        return quadratic_pencil(system.K.astype(complex), 1j * system.C.astype(complex), -Mp)
    lam, V = sl.eig(system.K.astype(complex), Mp, check_finite=False)
    if not np.all(np.isfinite(lam)) or np.min(np.abs(lam)) < 1e-12 * np.max(np.abs(lam)):
        return quadratic_pencil(system.K.astype(complex), 1j * system.C.astype(complex), -Mp)
    Vinv = np.linalg.inv(V)
    s_ = np.sqrt(lam)
    right = (Vinv @ np.linalg.inv(Mp)) / (2 * s_)[:, None]
    return Pencil(np.concatenate([s_, -s_]), np.hstack([V, V]), np.vstack([-right, right]), _cond1(V, Vinv))


def pencil_receptance(p: Pencil, omega: np.ndarray, out_idx: np.ndarray, in_idx: np.ndarray) -> np.ndarray:
    """Modal sum: H[k] = X[out] diag(1 / (omega_k - mu)) Y[:, in], shape (nf, n_out, n_in)."""
    xo = p.X[out_idx]          # (no, 2n)
    yi = p.Y[:, in_idx]        # (2n, ni)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = 1.0 / (omega[:, None] - p.mu[None, :])  # (nf, 2n)
    return np.einsum("om,fm,mi->foi", xo, d, yi, optimize=True)


def direct_receptance(A0, A1, A2, omega, out_idx, in_idx, chunk: int = 64) -> np.ndarray:
    """Reference: P(w)^-1 by batched LU solves (chunked to bound memory).

    ``A1`` and ``A2`` may be callables of omega (for the synchronous case they are fixed);
    here all are fixed matrices.
    """
    n = A0.shape[0]
    omega = np.asarray(omega, dtype=float)
    out = np.empty((omega.size, len(out_idx), len(in_idx)), dtype=complex)
    rhs = np.zeros((n, len(in_idx)), dtype=complex)
    rhs[in_idx, np.arange(len(in_idx))] = 1.0
    for s in range(0, omega.size, chunk):
        w = omega[s:s + chunk, None, None]
        P = A0[None] + w * A1[None] + w**2 * A2[None]
        x = np.linalg.solve(P, np.broadcast_to(rhs, (P.shape[0], n, len(in_idx))))
        out[s:s + chunk] = x[:, out_idx, :]
    return out


def synchronous_direct_receptance(system: LinearSystem, omega: np.ndarray, out_idx, in_idx, chunk: int = 32) -> np.ndarray:
    """Synchronous receptance by direct solves with the bearing coefficients at each line:
    P(w) = K(w) + j w C(w) - w^2 (M - j G), shape (nf, n_out, n_in).  Works for constant and
    speed-dependent systems alike (the reference for both)."""
    n = system.n
    omega = np.asarray(omega, dtype=float)
    out = np.empty((omega.size, len(out_idx), len(in_idx)), dtype=complex)
    rhs = np.zeros((n, len(in_idx)), dtype=complex)
    rhs[in_idx, np.arange(len(in_idx))] = 1.0
    Mp = system.M - 1j * system.G
    for s in range(0, omega.size, chunk):
        w = omega[s:s + chunk]
        K, C = system.stiffness_damping_at(w)
        wb = w[:, None, None]
        P = K + 1j * wb * C - wb**2 * Mp[None]
        x = np.linalg.solve(P, np.broadcast_to(rhs, (P.shape[0], n, len(in_idx))))
        out[s:s + chunk] = x[:, out_idx, :]
    return out
