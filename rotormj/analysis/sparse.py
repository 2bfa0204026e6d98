"""Modes and receptances of a sparse LinearSystem (a large mesh, ``LinearSystem.sparse``).

A mesh beyond ``rotormj.rotor.mesh.DENSE_MAX_ELEMENTS`` elements is assembled as
``scipy.sparse`` matrices (banded: each shaft node couples to its two neighbours).  Its dense
eigensolution would cost O(n^3) time and O(n^2) memory; here:

- modes: the lowest ones by shift-invert Arnoldi (``scipy.sparse.linalg.eigs``) on the
  first-order form ``A x = lambda B x``, ``x = [q; q']``, ``A = [[0, I], [-K, -D]]``,
  ``B = [[I, 0], [0, M]]``, ``D = C + Omega G``.  One sparse LU of ``Q = K + s D + s^2 M`` (n x n,
  banded) applies ``(A - s B)^{-1} B``: with ``b = B x``, ``z1 = -Q^{-1} (b2 + (D + s M) b1)``,
  ``z2 = b1 + s z1``.  The eigenvalues of the operator are ``1 / (lambda - s)``, so the largest
  are the roots nearest ``s`` (0, or a small negative shift when K is singular).
- receptance: one sparse LU of the dynamic stiffness per frequency line.

Both give the dense analyses' results to round-off (tests/analysis/test_sparse.py).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse
import scipy.sparse.linalg as spla

from rotormj.errors import RotormjError
from rotormj.system import LinearSystem

#: Modes returned when the caller asks for "all" (a sparse system has too many to list).
DEFAULT_SPARSE_MODES = 12


def _lu(A, what: str):
    try:
        return spla.splu(scipy.sparse.csc_array(A))
    except RuntimeError as e:  # "Factor is exactly singular"
        raise RotormjError(f"{what}: the matrix is singular ({e})") from None


def sparse_modes(system: LinearSystem, speed_rad_s: float, n_modes: int | None, min_frequency_hz: float,
                 overdamped_zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (ascending Im > 0) and displacement eigenvectors (n, m) of the lowest modes.

    Roots with Im <= 2 pi ``min_frequency_hz`` (rigid-body) or damping ratio >=
    ``overdamped_zeta`` are dropped, as in the dense modal analysis.
    """
    n_modes = n_modes or DEFAULT_SPARSE_MODES
    n = system.n
    M, K = system.M.tocsc(), system.K.tocsc()
    D = (system.C + speed_rad_s * system.G).tocsc()
    kscale = float(abs(K).max()) or 1.0
    if D.count_nonzero() == 0 and float(abs(K - K.T).max()) <= 1e-12 * kscale:
        return _symmetric_modes(system, K, M, n_modes, min_frequency_hz)
    # shift: 0 unless K is singular (a free body); then a small negative real one
    scale = float(np.sqrt(np.max(np.abs(K.diagonal())) / np.max(M.diagonal()))) or 1.0
    lu, s = None, 0.0
    try:
        lu = spla.splu(K)
    except RuntimeError:
        s = -1e-3 * scale
        lu = _lu(K + s * D + s * s * M, f"{system.name}: modal analysis")
    DsM = (D + s * M).tocsr()
    Mr = M.tocsr()

    def op(x):
        x1, x2 = x[:n], x[n:]
        z1 = -lu.solve(np.ascontiguousarray(Mr @ x2 + DsM @ x1))
        return np.concatenate([z1, x1 + s * z1])

    # real matrices and a real shift: a real operator (ARPACK's real nonsymmetric driver)
    A = spla.LinearOperator((2 * n, 2 * n), matvec=op, dtype=float)
    k = min(2 * n_modes + 8, 2 * n - 2)
    wmin = 2 * np.pi * min_frequency_hz
    while True:
        try:
            nu, X = spla.eigs(A, k=k, which="LM", tol=1e-12, maxiter=max(1000, 20 * k))
        except spla.ArpackNoConvergence as e:   # keep what converged (degenerate pairs slow ARPACK)
            nu, X = e.eigenvalues, e.eigenvectors
            if nu.size < min(2 * n_modes, k):
                raise RotormjError(f"{system.name}: the sparse eigensolver did not converge "
                                   f"({nu.size} of {k} roots)") from None
        lam = s + 1.0 / nu
        keep = (lam.imag > wmin) & (-lam.real < overdamped_zeta * np.abs(lam))
        lk, Xk = lam[keep], X[:n, keep]
        order = np.argsort(lk.imag)
        lk, Xk = lk[order], Xk[:, order]
        # every root nearer s than the farthest one found is found: the n_modes lowest are right
        # if the n-th one's |lambda - s| is below that radius (else ask for more roots)
        radius = np.max(np.abs(lam - s))
        enough = lk.size >= n_modes and np.abs(lk[n_modes - 1] - s) <= radius * (1 - 1e-9)
        if enough or k >= 2 * n - 2 or k >= 400:
            break
        k = min(2 * k, 2 * n - 2)
    if lk.size == 0:
        raise RotormjError(f"{system.name}: no vibration mode found above {min_frequency_hz:g} Hz")
    return lk[:n_modes], Xk[:, :n_modes]


def _symmetric_modes(system, K, M, n_modes, min_frequency_hz):
    """Undamped, non-spinning, symmetric K: the real modes of (K, M) by symmetric shift-invert
    Lanczos (``eigsh``, shift just below 0 so a free body's K may be singular)."""
    n = system.n
    wmin2 = (2 * np.pi * min_frequency_hz) ** 2
    scale = float(np.max(np.abs(K.diagonal())) / np.max(M.diagonal())) or 1.0
    k = min(n_modes + 6, n - 1)
    while True:
        w2, phi = spla.eigsh(K, k=k, M=M, sigma=-1e-6 * scale, which="LM", tol=1e-12)
        order = np.argsort(w2)
        w2, phi = w2[order], phi[:, order]
        ok = w2 > wmin2
        if ok.sum() >= n_modes or k >= n - 1 or k >= 400:
            break
        k = min(2 * k, n - 1)
    return 1j * np.sqrt(w2[ok][:n_modes]), phi[:, ok][:, :n_modes].astype(complex)


def _pattern(system: LinearSystem):
    """The union sparsity pattern of K, C, G, M and the speed terms' blocks.

    Returns (rows, cols, values) with values a dict name -> real array on the pattern's slots
    (``K``, ``C``, ``G``, ``M``) and ``terms``: for each speed term, the slots of its block.
    """
    n = system.n
    mats = {k: scipy.sparse.coo_array(getattr(system, k)) for k in ("K", "C", "G", "M")}
    keys = [m.row.astype(np.int64) * n + m.col for m in mats.values()]
    for t in system.speed_terms:
        i = np.asarray(t.idx, np.int64)
        keys.append((i[:, None] * n + i[None, :]).ravel())
    uniq, inv = np.unique(np.concatenate(keys), return_inverse=True)
    values, at = {}, 0
    for k, m in mats.items():
        # float always: numpy gives an integer array for an empty matrix (C = 0), which would
        # round the bearing tables' damping added to it
        values[k] = np.bincount(inv[at:at + m.nnz], weights=m.data, minlength=uniq.size).astype(float)
        at += m.nnz
    terms = []
    for t in system.speed_terms:
        terms.append(inv[at:at + len(t.idx) ** 2])
        at += len(t.idx) ** 2
    return uniq // n, uniq % n, values, terms


def sparse_receptance(system: LinearSystem, omega: np.ndarray, oi: np.ndarray, ii: np.ndarray, *,
                      speed_rad_s: float, synchronous: bool) -> np.ndarray:
    """``h[nf, n_out, n_in]``: one sparse LU of the dynamic stiffness per line.

    Fixed speed: ``K + j w (C + Omega G) - w^2 M``; synchronous (Omega = w at every line):
    ``K + j w C - w^2 (M - j G)``, with speed-dependent bearings taken at w.  The matrices are
    put on one sparsity pattern once (a line is then a few vector operations, bearing tables
    included), then factorised by SuperLU (COLAMD ordering: a reverse Cuthill-McKee band
    order without column pivoting freedom was 1.5 x faster but lost two digits, 4e-8 against
    the dense solve instead of 1e-10).
    """
    n = system.n
    pr, pc, val, term_slots = _pattern(system)
    F = np.zeros((n, ii.size), complex)
    F[ii, np.arange(ii.size)] = 1.0
    out_rows = oi
    h = np.empty((omega.size, oi.size, ii.size), complex)
    for k, w in enumerate(omega):
        K, C = val["K"], val["C"]
        if system.speed_terms:
            K, C = K.copy(), C.copy()
            sp = w if synchronous else speed_rad_s
            for t, slots in zip(system.speed_terms, term_slots):
                kt, ct = t.matrices_at([sp])
                np.add.at(K, slots, kt[0].ravel())
                np.add.at(C, slots, ct[0].ravel())
        if synchronous:
            z = K + 1j * w * C - w * w * (val["M"] - 1j * val["G"])
        else:
            z = K + 1j * w * (C + speed_rad_s * val["G"]) - w * w * val["M"]
        Z = scipy.sparse.csc_array((z, (pr, pc)), shape=(n, n))
        try:
            lu = spla.splu(Z)
        except RuntimeError as e:  # "Factor is exactly singular"
            raise RotormjError(f"receptance at {w / (2 * np.pi):g} Hz: the matrix is singular ({e})") from None
        h[k] = lu.solve(F)[out_rows]
    return h
