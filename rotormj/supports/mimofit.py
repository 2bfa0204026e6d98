"""One modal fit shared by all ports of a support FRF matrix: common poles, a residue matrix per mode.

Model (real residue matrices: classical damping; no rigid-body modes, the support is grounded)::

    H(w) = sum_r A_r / (w_r^2 - w^2 + 2 i zeta_r w_r w) + R ,    A_r, R real symmetric (p, p)

Method: variable projection on the unique entries ``h_ij = (H_ij + H_ji) / 2`` (i <= j;
reciprocity).  For given poles the residues and the residual flexibility of every entry are
linear and solved by weighted least squares (one batched QR for all entries); the poles are
adjusted by ``scipy.optimize.least_squares`` with the Kaufman Jacobian of the projected
residual.  The residual is relative, ``(H_model - H) / |H|`` (floored at 1e-4 of the entry's
peak), the maximum-likelihood weighting for proportional noise.  Start poles: peaks of the
driving points and of the first two singular values of H(f) (the complex mode indicator
function, which also shows the modes in which the bearings move against each other).  When
``n_modes`` is None, modes are added where the smoothed residual is largest while the fit's
BIC falls, and modes whose residue matrix is below the noise are pruned.

A mode's residue matrix is a sum of ``phi phi^T`` terms only if it is positive semi-definite:
that is what a passive network can carry (:func:`realizable_columns`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import scipy.optimize
import scipy.signal

from rotormj.arrays import readonly_float as _readonly
from rotormj.errors import FitError, FRFError

#: An entry below this fraction of its driving points' peaks is structurally zero (y-z terms of
#: a structure symmetric about x-z): it is not fitted and its residues are 0.
NEGLIGIBLE = 1e-8
#: Largest damping ratio a fitted mode may take.
ZETA_MAX = 0.5
#: A residue-matrix eigenvalue counts (positive or negative) when it exceeds this many standard
#: errors of the matrix (Frobenius norm of its entries' standard errors).
SIGNIFICANCE = 4.0
#: Relative RMS residual below which a fit is exact (noise-free data): no modes are added.
EXACT_FIT = 1e-4
#: Lines of a long record (> 1200 lines) the pole search runs on: "adaptive" (every k-th line,
#: k <= 3 such that the sharpest start peak keeps at least 2 lines per half-power band) or an
#: int k (2: the previous path).
SEARCH_STEP = "adaptive"
#: Sum of squares at a line-search trial: "normal" (semi-normal equations with refinement, no
#: QR) or "qr" (the full solve, the previous path); see ``_Problem.trial_sse``.
TRIAL_SSE = "normal"
#: Relative fall of the sum of squares below which a Levenberg-Marquardt run stops.
FIT_RTOL = 1e-6
# weights floor, relative to an entry's peak magnitude
_WEIGHT_FLOOR = 1e-4


@dataclass(frozen=True)
class MultiportFit:
    """Result of :func:`fit_multiport`, modes sorted by frequency.

    Attributes
    ----------
    ports : tuple of str, length p
    natural_freq_hz, damping_ratio : array, shape (n,)
    residues_per_kg : array, shape (n, p, p)
        Real symmetric residue matrices A_r, 1/kg.
    residue_std_per_kg : array, shape (n, p, p)
        Standard errors of their entries (linearised, poles fixed).
    residual_m_per_n : array, shape (p, p)
        Residual flexibility R of the modes above the band, m/N.
    residual_rise_m_s2_per_n : array, shape (p, p)
        R2 of the term ``R2 w^2`` (the same modes' rise towards the top line), m s^2/N.
    noise_level : float
        RMS relative residual (estimated noise), per real and imaginary part, times sqrt(2).
    fitted_entries : tuple of (i, j)
        Entries used in the fit (others structurally zero).
    freq_hz : array, shape (nf,)
    """

    ports: tuple
    natural_freq_hz: np.ndarray
    damping_ratio: np.ndarray
    residues_per_kg: np.ndarray
    residue_std_per_kg: np.ndarray
    residual_m_per_n: np.ndarray
    residual_rise_m_s2_per_n: np.ndarray
    noise_level: float
    fitted_entries: tuple
    freq_hz: np.ndarray = field(repr=False)

    def __post_init__(self):
        for k in ("natural_freq_hz", "damping_ratio", "residues_per_kg", "residue_std_per_kg", "residual_m_per_n",
                  "residual_rise_m_s2_per_n", "freq_hz"):
            object.__setattr__(self, k, _readonly(getattr(self, k)))

    @property
    def n_modes(self) -> int:
        return self.natural_freq_hz.size

    def evaluate(self, freq_hz) -> np.ndarray:
        """The fitted receptance matrix, complex shape (nf, p, p), m/N."""
        w = 2 * np.pi * np.atleast_1d(np.asarray(freq_hz, dtype=float))
        wn = 2 * np.pi * self.natural_freq_hz
        b = 1.0 / (wn[None] ** 2 - w[:, None] ** 2 + 2j * self.damping_ratio[None] * wn[None] * w[:, None])
        return (np.einsum("fr,rij->fij", b, self.residues_per_kg) + self.residual_m_per_n[None]
                + w[:, None, None] ** 2 * self.residual_rise_m_s2_per_n[None])


# ------------------------------------------------------------------------------ internals
class _Problem:
    """Weighted variable projection over all unique entries with common poles.

    Complex arithmetic throughout: for real coefficients x, ``||W (B x - h)||^2`` over real
    and imaginary parts has normal matrix ``Re(A^H A)`` and right side ``Re(A^H W h)``.
    """

    def __init__(self, w: np.ndarray, he: np.ndarray):
        self.w = w                                     # (nf,)
        peak = np.max(np.abs(he), axis=1, keepdims=True)
        self.wt = 1.0 / np.maximum(np.abs(he), _WEIGHT_FLOOR * peak)    # (ne, nf)
        self.hw = self.wt * he                          # (ne, nf) weighted data
        self.b = np.concatenate([self.hw.real, self.hw.imag], axis=1)   # (ne, 2nf)
        self.wt2 = np.concatenate([self.wt, self.wt], axis=1)           # weights of b's rows
        self.n_obs = 2 * he.size
        self._cache = None
        self.nfit = self.njac = 0

    def _scaled_columns(self, theta):
        """Poles, their basis B (nf, n) and the weighted real columns ``A_e / sc_e``
        (ne, 2nf, n + 1) with their norms ``sc`` (ne, 1, n + 1)."""
        n = theta.size // 2
        wn, zeta = np.exp(theta[:n]), theta[n:]
        w = self.w[:, None]
        B = 1.0 / (wn[None] ** 2 - w**2 + 2j * zeta[None] * wn[None] * w)   # (nf, n)
        # + residual flexibility R (the modes above the band); real and imaginary rows, so
        # the weighted columns are one real product per entry
        nf = self.w.size
        Br = np.empty((2 * nf, n + 1))
        Br[:nf, :n], Br[nf:, :n] = B.real, B.imag
        Br[:nf, n], Br[nf:, n] = 1.0, 0.0
        Ar = self.wt2[:, :, None] * Br[None]                             # (ne, 2nf, n+1)
        sc = np.sqrt(np.matmul(self.wt2**2, Br**2))[:, None, :]          # column norms
        sc[sc == 0] = 1.0
        return wn, zeta, B, Ar, sc

    def solve(self, theta):
        """Residues x (ne, n + 1) for poles theta = [ln wn, zeta]; the weighted residual."""
        if self._cache is not None and np.array_equal(self._cache[0], theta):
            return self._cache[1]
        wn, zeta, B, Ar, sc = self._scaled_columns(theta)
        Q, Rq = np.linalg.qr(Ar / sc)
        qb = np.matmul(Q.transpose(0, 2, 1), self.b[..., None])
        xs = np.linalg.solve(Rq, qb)
        x = xs[..., 0] / sc[:, 0, :]
        rr = np.matmul(Ar, x[..., None])[..., 0] - self.b                 # (ne, 2nf)
        nf = self.w.size
        res = rr[:, :nf] + 1j * rr[:, nf:]
        An, Lc = Q, Rq
        out = (x, An, Lc, res, B, wn, zeta, sc)
        self._cache = (theta.copy(), out)
        return out

    def sse(self, theta):
        r = self.solve(theta)[3]
        return float(np.sum(r.real**2 + r.imag**2))

    def trial_sse(self, theta):
        """:meth:`sse` at a trial step of the line search, without the QR.

        The semi-normal equations ``G y = A^T b`` (``G`` the Gram matrix of the scaled columns,
        one batched matrix product) with one step of iterative refinement, and the residual
        formed explicitly: the sum of squares exceeds the least-squares minimum by
        ``|A dy|^2``, second order in the solution's error (about cond(A)^2 eps before the
        refinement), far below what a step is judged by. A Gram matrix that is not positive
        definite to working precision falls back to the QR (:meth:`sse`). The QR (and the
        Jacobian) are formed only where a step is taken.
        """
        if TRIAL_SSE != "normal" or (self._cache is not None and np.array_equal(self._cache[0], theta)):
            return self.sse(theta)
        _, _, _, Ar, sc = self._scaled_columns(theta)
        As = Ar / sc
        AsT = As.transpose(0, 2, 1)
        G = np.matmul(AsT, As)
        try:
            np.linalg.cholesky(G)
        except np.linalg.LinAlgError:
            return self.sse(theta)
        y = np.linalg.solve(G, np.matmul(AsT, self.b[..., None]))
        r = self.b[..., None] - np.matmul(As, y)
        y = y + np.linalg.solve(G, np.matmul(AsT, r))
        r = self.b[..., None] - np.matmul(As, y)
        return float(np.sum(r**2))

    def normal(self, theta):
        """Gauss-Newton normal matrix J^T J and gradient J^T r (Kaufman's VARPRO Jacobian)."""
        x, An, Lc, res, B, wn, zeta, _ = self.solve(theta)
        w = self.w[:, None]
        B2 = B**2
        n = wn.size
        D = np.concatenate([-(2 * wn[None] + 2j * zeta[None] * w) * B2 * wn[None],   # d/d ln wn
                            -(2j * wn[None] * w) * B2], axis=1)                      # d/d zeta
        xx = np.concatenate([x[:, :n], x[:, :n]], axis=1)                  # (ne, 2n)
        Dre = np.concatenate([D.real, D.imag], axis=0)                    # (2nf, 2n), real rows
        # entry e's derivative columns are Dw_e diag(xx_e): the residues scale the small
        # (2n, 2n) products, not the (2nf, 2n) columns
        Dw = self.wt2[:, :, None] * Dre[None]                             # (ne, 2nf, 2n)
        DwT = Dw.transpose(0, 2, 1)
        # J = (I - Q Q^T) D: J^T J = D^T D - (Q^T D)^T (Q^T D); J^T r = D^T r (r is orthogonal
        # to the range of Q)
        QtD = np.matmul(An.transpose(0, 2, 1), Dw)
        Mw = np.matmul(DwT, Dw) - np.matmul(QtD.transpose(0, 2, 1), QtD)
        JTJ = np.einsum("ei,eij,ej->ij", xx, Mw, xx)
        rr = np.concatenate([res.real, res.imag], axis=1)
        g = np.sum(xx * np.matmul(DwT, rr[..., None])[..., 0], axis=0)
        return JTJ, g

    def fit(self, wn0, zeta0, wlo, whi, max_nfev=40):
        self.nfit += 1
        n = wn0.size
        if n == 0:
            th = np.zeros(0)
            return th, self.sse(th)
        th0 = np.concatenate([np.log(wn0), np.clip(zeta0, 1e-5, ZETA_MAX * 0.99)])
        lo = np.concatenate([np.full(n, np.log(wlo)), np.full(n, 1e-7)])
        hi = np.concatenate([np.full(n, np.log(whi)), np.full(n, ZETA_MAX)])
        th = np.clip(th0, lo, hi)
        # Levenberg-Marquardt on the normal equations (2n unknowns; the residual has tens of
        # thousands of rows)
        sse = self.sse(th)
        lam = 1e-3
        for _ in range(max_nfev):
            JTJ, g = self.normal(th)
            self.njac += 1
            dg = np.maximum(np.diag(JTJ), 1e-300)
            rel = 0.0
            for _ in range(12):
                try:
                    step = -np.linalg.solve(JTJ + lam * np.diag(dg), g)
                except np.linalg.LinAlgError:
                    lam *= 10
                    continue
                t1 = np.clip(th + step, lo, hi)
                s1 = self.trial_sse(t1)
                if s1 < sse:
                    rel = (sse - s1) / sse
                    th, sse = t1, s1
                    lam = max(lam / 5, 1e-9)
                    break
                lam *= 8
            if rel < FIT_RTOL:
                break
        return th, self.sse(th)


def _chol_solve(L, b):
    """Solve (L L^T) x = b for batched lower-triangular L."""
    import scipy.linalg

    out = np.empty_like(b)
    for e in range(L.shape[0]):
        out[e] = scipy.linalg.cho_solve((L[e], True), b[e], check_finite=False)
    return out


def _smooth(y):
    k = np.ones(3) / 3
    s = np.convolve(y, k, mode="same")
    s[0], s[-1] = y[0], y[-1]
    return s


def _start_poles(f, H, max_peaks):
    """Peak picks of the driving points and of the first two singular values of H(f)."""
    p = H.shape[1]
    sig = np.linalg.svd(H, compute_uv=False)                # (nf, p), descending
    curves = [np.abs(H[:, i, i]) for i in range(p)] + [sig[:, k] for k in range(min(2, p))]
    cands = []
    for c in curves:
        if not np.all(c > 0):
            continue
        lg = _smooth(np.log(c))
        idx, props = scipy.signal.find_peaks(lg, prominence=0.1)
        for i, pr in zip(idx, props["prominences"]):
            cands.append((pr, int(i), c))
    cands.sort(key=lambda t: -t[0])
    picked, zetas = [], []
    for pr, i, c in cands:
        zg = _zeta_guess(f, c, i)
        # one pick per resonance: merge picks within its half-power band (noise splits a peak)
        if all(abs(f[i] - f[j]) > max(0.01, max(zg, zj)) * f[i] for j, zj in zip(picked, zetas)):
            picked.append(i)
            zetas.append(zg)
        if len(picked) >= max_peaks:
            break
    o = np.argsort(picked)
    return 2 * np.pi * f[np.array(picked, int)[o]], np.array(zetas)[o] if zetas else np.zeros(0)


def _search_step(f, wn, zeta) -> int:
    """Every how many lines the pole search uses (:data:`SEARCH_STEP`).

    "adaptive": the largest k <= 3 that leaves at least two lines in the half-power band
    ``2 zeta f`` of the sharpest start pick (a resonance seen with fewer is stepped over);
    2 when there is no pick.
    """
    if SEARCH_STEP != "adaptive":
        return int(SEARCH_STEP)
    if wn.size == 0:
        return 2
    df = float(np.median(np.diff(f)))
    bw = float(np.min(2 * np.maximum(zeta, 1e-4) * wn / (2 * np.pi)))
    return int(np.clip(np.floor(bw / (2 * df)), 1, 3))


def _fit_top(f, H, wn) -> int:
    """Number of lines to fit: all, unless the data end on the rising flank of a mode above
    them; then up to the lowest point of the first singular value after the last peak.

    A mode just beyond the top line has only a flank in the data: its pole and residue trade
    off against the residual terms, and whatever the fit does with them spoils the band below.
    Cut at the trough, that mode sits well above the fitted band and R + R2 w^2 carry it.
    """
    sig = _smooth(np.linalg.svd(H, compute_uv=False)[:, 0])
    last = int(np.searchsorted(f, wn[-1] / (2 * np.pi))) if wn.size else 0
    tail = sig[last:]
    if tail.size < 16:
        return f.size
    k = last + int(np.argmin(tail))
    # rising flank: the top line is well above the trough (3 dB)
    if k < f.size - 8 and sig[-1] > np.sqrt(2) * sig[k]:
        return max(k + 1, 16)
    return f.size


def _zeta_guess(f, a, i):
    half = a[i] / np.sqrt(2)
    lo = i
    while lo > 0 and a[lo] > half:
        lo -= 1
    hi = i
    while hi < a.size - 1 and a[hi] > half:
        hi += 1
    if lo == 0 or hi == a.size - 1:
        return 0.01
    return float(np.clip((f[hi] - f[lo]) / (2 * f[i]), 1e-4, 0.2))


def _bic(sse, n_modes, n_obs, ne):
    return n_obs * np.log(max(sse, 1e-300) / n_obs) + (2 * n_modes + ne * n_modes) * np.log(n_obs)


def fit_multiport(freq_hz, h, ports: Sequence[str], n_modes: int | None = None, *, max_modes: int = 30,
                  min_significance: float = 5.0) -> MultiportFit:
    """Identify common poles and residue matrices of a support's FRF matrix.

    Parameters
    ----------
    freq_hz : array, shape (nf,)
        Strictly increasing, Hz, > 0.
    h : complex array, shape (nf, p, p)
        Receptance matrix at the ports, m/N (noisy or not).
    ports : sequence of str, length p
    n_modes : int, optional
        Number of modes in the band; None: chosen from the data (module notes).
    max_modes : int
        Upper bound when choosing.
    min_significance : float
        A mode is kept when the largest eigenvalue of its residue matrix is at least this many
        standard errors.

    Returns
    -------
    MultiportFit
    """
    f = np.asarray(freq_hz, dtype=float)
    H = np.asarray(h).astype(complex)
    p = len(ports)
    if f.ndim != 1 or H.shape != (f.size, p, p) or f.size < 16:
        raise FRFError(f"fit_multiport: need freq_hz (nf >= 16,) and h (nf, {p}, {p}), got {f.shape}, {H.shape}")
    if f[0] <= 0 or np.any(np.diff(f) <= 0):
        raise FRFError("fit_multiport: freq_hz must be > 0 and strictly increasing")
    if not np.all(np.isfinite(H)):
        i = int(np.argwhere(~np.isfinite(H))[0][0])
        raise FRFError(f"fit_multiport: h at line {i} ({f[i]:g} Hz) is not finite")
    peak = np.max(np.abs(H), axis=0)
    for i in range(p):
        if peak[i, i] == 0:
            raise FRFError(f"fit_multiport: driving point {ports[i]}/{ports[i]} is zero")
    entries = [(i, j) for i in range(p) for j in range(i, p)
               if max(peak[i, j], peak[j, i]) > NEGLIGIBLE * np.sqrt(peak[i, i] * peak[j, j])]
    wn, zeta = _start_poles(f, H, max_modes)
    he = np.array([(H[:, i, j] + H[:, j, i]) / 2 for i, j in entries])
    w = 2 * np.pi * f
    # the pole search runs on every k-th line of a long record (the poles need a few lines per
    # half-power bandwidth, not all of them); the final polish and the residues use every line
    step = _search_step(f, wn, zeta) if f.size > 1200 else 1
    full = _Problem(w, he)
    prob = _Problem(w[::step], he[:, ::step]) if step > 1 else full
    # poles above the top line model the modes beyond it (their residues are not data modes)
    wlo, whi = w[0] * 0.5, w[-1] * 1.5
    if n_modes is not None:
        if n_modes < wn.size:   # keep the strongest picks by the driving-point sum at the peak
            s = np.array([np.sum(np.abs(np.diagonal(H[np.argmin(np.abs(w - x))]))) for x in wn])
            k = np.sort(np.argsort(-s)[:n_modes])
            wn, zeta = wn[k], zeta[k]
    th, sse = prob.fit(wn, zeta, wlo, whi, max_nfev=25)
    n_obs = prob.n_obs
    ne = len(entries)
    if n_modes is None:
        bic = _bic(sse, th.size // 2, n_obs, ne)
        for _ in range(max(0, max_modes - th.size // 2)):
            if np.sqrt(sse / n_obs) < EXACT_FIT:
                break
            res = prob.solve(th)[3]
            r2 = np.sum(res.real**2 + res.imag**2, axis=0)
            k = int(np.argmax(_smooth(_smooth(r2))))
            wk = prob.w[k]
            n = th.size // 2
            wn1 = np.concatenate([np.exp(th[:n]), [wk]])
            z1 = np.concatenate([th[n:], [float(np.median(th[n:])) if n else 0.02]])
            th1, sse1 = prob.fit(wn1, z1, wlo, whi, max_nfev=8)
            bic1 = _bic(sse1, n + 1, n_obs, ne)
            # a systematic misfit (noise-free data, model truncation) lowers the BIC forever:
            # also ask for a real gain (2 % of the residual) before a mode is added
            if bic1 < bic - 10 and sse1 < 0.98 * sse:
                th, sse = prob.fit(np.exp(th1[:n + 1]), th1[n + 1:], wlo, whi, max_nfev=25)
                bic = _bic(sse, n + 1, n_obs, ne)
            else:
                break
    # prune modes below the noise (or, for noise-free data, below 1e-4 of the strongest),
    # the least significant first
    for _ in range(max_modes):
        A, Astd, *_ = _residue_matrices(prob, th, entries, p, n_obs)
        n = th.size // 2
        if n == 0:
            break
        big = np.array([np.max(np.abs(np.linalg.eigvalsh(A[r]))) for r in range(n)])
        wn_, z_ = np.exp(th[:n]), th[n:]
        o = np.argsort(wn_)
        close = [(o[k], o[k + 1]) for k in range(n - 1)
                 if wn_[o[k + 1]] - wn_[o[k]] < max(z_[o[k]], z_[o[k + 1]], 1e-3) * wn_[o[k + 1]]]
        if close and n_modes is None:
            # two poles inside one half-power band share one resonance: keep the stronger
            a, b = close[0]
            keep = np.ones(n, dtype=bool)
            keep[a if big[a] < big[b] else b] = False
            th, sse = prob.fit(wn_[keep], z_[keep], wlo, whi, max_nfev=25)
            continue
        sig = np.array([big[r] / max(np.linalg.norm(Astd[r]), EXACT_FIT * big.max() / min_significance, 1e-300)
                        for r in range(n)])
        bad = sig < min_significance
        if not np.any(bad) or (n_modes is not None):
            break
        # every mode below the noise at once (spurious start picks come in numbers), then refit
        keep = ~bad
        th, sse = prob.fit(np.exp(th[:n][keep]), th[n:][keep], wlo, whi, max_nfev=25)
    if prob is not full:
        n = th.size // 2
        th, sse = full.fit(np.exp(th[:n]), th[n:], wlo, whi, max_nfev=6)
    prob = full
    A, Astd, Rm, noise = _residue_matrices(prob, th, entries, p, prob.n_obs)
    n = th.size // 2
    wn, zeta = np.exp(th[:n]), th[n:]
    o = np.argsort(wn)
    if n == 0:
        raise FitError("fit_multiport: no resonance found in the data")
    return MultiportFit(tuple(ports), wn[o] / (2 * np.pi), zeta[o], A[o], Astd[o], Rm[0], Rm[1], noise,
                        tuple(entries), f)


def _residue_matrices(prob: _Problem, th, entries, p, n_obs):
    x, An, Lc, res, B, wn, zeta, sc = prob.solve(th)
    n = wn.size
    sse = float(np.sum(res.real**2 + res.imag**2))
    dof = max(n_obs - (2 * n + x.size), 1)
    sigma2 = max(sse / dof, 1e-24)
    # cov(x_e) = sigma^2 (A^T A)^-1 = sigma^2 diag(1/sc) Rq^-1 Rq^-T diag(1/sc)
    Ri = np.linalg.inv(Lc)                                           # (ne, n+1, n+1)
    var = sigma2 * np.sum(Ri**2, axis=2) / sc[:, 0, :] ** 2          # (ne, n+1)
    std = np.sqrt(var)
    A = np.zeros((n, p, p))
    Astd = np.zeros((n, p, p))
    Rm = np.zeros((p, p))
    R2 = np.zeros((p, p))
    for e, (i, j) in enumerate(entries):
        A[:, i, j] = A[:, j, i] = x[e, :n]
        Astd[:, i, j] = Astd[:, j, i] = std[e, :n]
        Rm[i, j] = Rm[j, i] = x[e, n]
    return A, Astd, (Rm, R2), float(np.sqrt(2 * sigma2))


def realizable_columns(fit: MultiportFit, drop_unrealizable: bool = False, significance: float = SIGNIFICANCE):
    """Rank-one factors of every realisable mode, and the dropped modes.

    A mode's residue matrix ``A_r = sum_s lambda_s v_s v_s^T``: components with ``lambda_s``
    above ``significance`` standard errors become network modes ``sqrt(lambda_s) v_s``;
    smaller ones are noise and are left out.  A negative ``lambda_s`` beyond the noise means
    no passive network carries the mode: it is dropped and named (``drop_unrealizable``), else
    :class:`~rotormj.errors.FitError`.

    Returns
    -------
    shapes : array, shape (p, n_cols)
    freq_hz, damping_ratio : arrays, shape (n_cols,)
    modes : list of dict
        Per kept mode: ``frequency_hz``, ``damping_ratio``, ``rank``.
    dropped : list of dict
        ``frequency_hz``, ``damping_ratio``, ``min_eigenvalue_per_kg``, ``std_per_kg``, ``reason``.
    residual : array, shape (p, p)
        R projected onto the positive semi-definite matrices.
    """
    cols, fr, zr, modes, dropped = [], [], [], [], []
    R = np.array(fit.residual_m_per_n)
    f_top = float(fit.freq_hz[-1])
    for r in range(fit.n_modes):
        A = fit.residues_per_kg[r]
        fr_r, z_r = float(fit.natural_freq_hz[r]), float(fit.damping_ratio[r])
        tol = significance * float(np.linalg.norm(fit.residue_std_per_kg[r]))
        lam, V = np.linalg.eigh(A)
        # floor: a noise-free fit still carries the model's own error (the constant R for the
        # modes above the band), ~1e-4 of the residues
        tol = max(tol, EXACT_FIT * float(np.max(np.abs(lam))))
        # An in-band mode is unrealizable only beyond the fit's own misfit as well: at its
        # resonance a relative misfit noise_level of |H| is that fraction of its residue, so a
        # negative eigenvalue below noise_level x the largest is not resolved (it is left out,
        # like the small positive ones). Without this a strong rank-one mode of a fit with 1e-3
        # model error (the modes above a 1200 Hz band) showed a -1e-3 relative eigenvalue and
        # was dropped as unrealizable.
        tol_drop = max(tol, float(fit.noise_level) * float(np.max(np.abs(lam))))
        in_band = fr_r * (1 + 2 * z_r) < f_top
        if lam[0] < -tol and not (in_band and lam[0] >= -tol_drop):
            if not in_band:
                # a pole above the data (its peak not among the lines) is the fit's model of the
                # modes above the band, not a mode of the data: it enters as residual flexibility
                R = R + A / (2 * np.pi * fr_r) ** 2
                continue
            reason = (f"residue matrix not positive semi-definite: eigenvalue {lam[0]:.4g} 1/kg beyond the noise "
                      f"({tol / significance:.3g} 1/kg standard error), which no passive network can carry")
            m = {"frequency_hz": fr_r, "damping_ratio": z_r,
                 "min_eigenvalue_per_kg": float(lam[0]), "std_per_kg": tol / significance, "reason": reason}
            if not drop_unrealizable:
                raise FitError(f"mode at {fr_r:.2f} Hz: {reason}; use --drop-unrealizable "
                               "(case: [support] drop_unrealizable = true) to drop it")
            dropped.append(m)
            continue
        k = lam > tol
        if not np.any(k):
            continue
        for s in np.flatnonzero(k):
            cols.append(np.sqrt(lam[s]) * V[:, s])
            fr.append(fr_r)
            zr.append(z_r)
        modes.append({"frequency_hz": fr_r, "damping_ratio": z_r, "rank": int(np.sum(k)), "in_band": bool(in_band)})
    lr, Vr = np.linalg.eigh(0.5 * (R + R.T))
    if lr[0] < 0:
        # against the static compliance of the fit (round-off of a zero R is not a finding)
        scale = float(np.max(np.abs(np.diagonal(fit.evaluate(fit.freq_hz[:1])[0]))))
        if lr[0] < -1e-3 * max(lr[-1], scale):
            dropped.append({"frequency_hz": None, "min_eigenvalue_m_per_n": float(lr[0]),
                            "reason": "negative part of the fitted residual flexibility (modes above the band): "
                                      "not representable, set to 0"})
        lr = np.maximum(lr, 0.0)
    p = len(fit.ports)
    shapes = np.array(cols).T if cols else np.zeros((p, 0))
    return shapes, np.array(fr), np.array(zr), modes, dropped, (Vr * lr) @ Vr.T
