"""Pole-residue identification of a driving-point receptance from sampled FRF data.

Model (real residues, i.e. proportional / light damping, no rigid-body modes)::

    H(w) = sum_j r_j / (w_j^2 - w^2 + 2 i zeta_j w_j w)  +  R_c  -  R_m / w^2

``r_j`` in 1/kg, ``w_j = 2 pi f_j`` in rad/s, ``R_c`` the residual compliance (m/N) of the
modes above the band, ``R_m`` (N^-1 s^-2 m, i.e. 1/kg) the residual inertance of the modes
below it (omitted when the data include 0 Hz, where it is singular).

Method: variable projection. For given poles ``(w_j, zeta_j)`` the residues and residual
terms are linear and solved by weighted linear least squares; ``scipy.optimize.least_squares``
adjusts the poles only. The residual is relative, ``(H_model - H_data) / |H_data|``, so the
small-amplitude regions (anti-resonances, weak modes) count as much as the peaks; with
proportional noise this is the maximum-likelihood weighting. Start values come from peak
picks (peaks of ``|H|`` and of the phase lag). When ``n_modes`` is None the modes in the
band are chosen by a significance test: candidate modes are added where the smoothed residual
is largest and kept while they lower the residual sum of squares by more than a BIC-like
threshold ``3 ln(2 nf)`` noise variances; modes whose residue is below the noise are pruned.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize
import scipy.signal

from rotormj.errors import FitError, FRFError
from rotormj.arrays import readonly_float as _readonly

#: A pole narrower than a frequency line whose largest relative change of H over the lines is
#: below this (0.01 dB) is dropped: it fits rounding, not a mode (fit_poles_residues).
MIN_UNRESOLVED_CONTRIBUTION = 1e-3
#: Relative residual below which the data are taken as noise-free (float64 model error).
NOISE_FLOOR = 1e-9
#: RMS relative residual below which a fit is taken as exact (the data are a modal model).
EXACT_FIT = 1e-4
#: Largest damping ratio a fitted mode may take.
ZETA_MAX = 0.5
#: Nonlinear fit: "lm" (variable projection, Levenberg-Marquardt on the 2n x 2n normal
#: equations), "varpro" (the same problem through scipy's trust-region solver, the previous
#: path) or "full" (every parameter, the first path).
FIT_METHOD = "lm"
#: Vector-fit orders of the stabilisation start: "staged" (three orders from the peak count;
#: three at the top only when those do not already fit the data exactly), "triples" (both
#: runs of three orders always, the previous path) or "all".
STABILISATION = "staged"

#: Lines the stabilisation vector fits use at most (every k-th line of longer data).
VF_MAX_LINES = 1000
#: Relative pole movement at which a vector-fit relocation has converged.
VF_TOL = 1e-7
#: Tolerances of the nonlinear fit (scipy least_squares ftol/xtol/gtol).
LSQ_TOL = 1e-12


@dataclass(frozen=True)
class PoleResidueFit:
    """Result of :func:`fit_poles_residues`, modes sorted by frequency.

    Attributes
    ----------
    natural_freq_hz : array, shape (n,)
        Undamped natural frequencies ``f_j``, Hz.
    damping_ratio : array, shape (n,)
        Modal damping ratios ``zeta_j``, dimensionless.
    residues_per_kg : array, shape (n,)
        Real residues ``r_j``, 1/kg (> 0 for a driving point of a passive chain).
    residue_std_per_kg : array, shape (n,)
        Standard error of each residue (linearised, from the weighted fit), 1/kg.
    peak_fraction : array, shape (n,)
        Each mode's contribution at its own resonance divided by ``|H|`` there: how much of
        the response the mode is; compare with ``noise_level``.
    residual_compliance_m_per_n : float
        ``R_c``, m/N.
    residual_inertance_per_kg : float
        ``R_m`` of the term ``-R_m / w^2``, 1/kg (0 when not fitted).
    noise_level : float
        Estimated relative noise (RMS of the complex relative residual), or the given one.
    rms_relative_error : float
        RMS over the lines of ``|H_fit - H| / |H|``.
    freq_hz : array, shape (nf,)
        The lines used.
    natural_freq_std_hz, damping_ratio_std : arrays, shape (n,)
        Standard errors of ``f_j`` (Hz) and ``zeta_j``: linearised, from the Jacobian of the
        weighted residual at the solution and the residual variance (or the given noise
        level), like ``residue_std_per_kg``. With 1 % noise they are what the data allow,
        not a bound on model error (a missing mode is not in them).
    """

    natural_freq_hz: np.ndarray
    damping_ratio: np.ndarray
    residues_per_kg: np.ndarray
    residue_std_per_kg: np.ndarray
    peak_fraction: np.ndarray
    residual_compliance_m_per_n: float
    residual_inertance_per_kg: float
    noise_level: float
    rms_relative_error: float
    freq_hz: np.ndarray
    natural_freq_std_hz: np.ndarray | None = None
    damping_ratio_std: np.ndarray | None = None

    def __post_init__(self):
        n = np.asarray(self.natural_freq_hz).size
        for name in ("natural_freq_std_hz", "damping_ratio_std"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.full(n, np.nan))
        for name in ("natural_freq_hz", "damping_ratio", "residues_per_kg", "residue_std_per_kg",
                     "peak_fraction", "freq_hz", "natural_freq_std_hz", "damping_ratio_std"):
            object.__setattr__(self, name, _readonly(getattr(self, name)))

    @property
    def n_modes(self) -> int:
        return self.natural_freq_hz.size

    @property
    def significance(self) -> np.ndarray:
        """``|r_j| / std(r_j)``, shape (n,)."""
        with np.errstate(divide="ignore"):
            return np.abs(self.residues_per_kg) / self.residue_std_per_kg

    def evaluate(self, freq_hz, include_residual: bool = True) -> np.ndarray:
        """The fitted receptance, m/N, complex shape (nf,)."""
        w = 2 * np.pi * np.atleast_1d(np.asarray(freq_hz, dtype=float))
        wn = 2 * np.pi * self.natural_freq_hz
        h = np.sum(self.residues_per_kg / (wn**2 - w[:, None] ** 2 + 2j * self.damping_ratio * wn * w[:, None]),
                   axis=1).astype(complex)
        if include_residual:
            h = h + self.residual_compliance_m_per_n
            if self.residual_inertance_per_kg != 0.0:
                with np.errstate(divide="ignore"):
                    h = h - self.residual_inertance_per_kg / w**2
        return h


# ------------------------------------------------------------------------------ internals
class _Problem:
    """Weighted variable-projection problem on fixed data."""

    def __init__(self, w, h, residual_mass):
        self.w = w
        self.h = h
        self.wt = 1.0 / np.abs(h)  # relative residual: small amplitudes count
        cols = [np.ones_like(w)]
        if residual_mass:
            cols.append(-1.0 / w**2)
        self.res_cols = np.array(cols).T  # (nf, n_res), real
        self.n_res = self.res_cols.shape[1]
        self.b = np.concatenate([(self.wt * h).real, (self.wt * h).imag])

    def basis(self, wn, zeta):
        w = self.w[:, None]
        phi = 1.0 / (wn[None] ** 2 - w**2 + 2j * zeta[None] * wn[None] * w)
        return np.concatenate([phi, self.res_cols.astype(complex)], axis=1)

    def linear(self, wn, zeta):
        B = self.basis(wn, zeta) * self.wt[:, None]
        A = np.concatenate([B.real, B.imag], axis=0)
        # Column scaling: residues and residual terms differ by many decades.
        s = np.linalg.norm(A, axis=0)
        s[s == 0] = 1.0
        x, *_ = np.linalg.lstsq(A / s, self.b, rcond=None)
        x = x / s
        return x, A @ x - self.b, A

    def fit(self, wn0, zeta0, wlo, whi, zeta_lo=None, max_iter=100):
        """Nonlinear fit from the given poles: :meth:`fit_lm` (default), :meth:`fit_varpro` or
        :meth:`fit_full` (the earlier paths, kept for the benchmark), per :data:`FIT_METHOD`."""
        if FIT_METHOD == "full":
            return self.fit_full(wn0, zeta0, wlo, whi, zeta_lo, max_iter)
        if FIT_METHOD == "lm":
            return self.fit_lm(wn0, zeta0, wlo, whi, zeta_lo, max_iter)
        return self.fit_varpro(wn0, zeta0, wlo, whi, zeta_lo, max_iter)

    def _projected(self, wn, zeta):
        """Linear solution at fixed poles and an orthonormal basis of the weighted columns.

        Returns ``(x, r, U)``: residues and residual terms, residual ``A x - b`` and ``U``
        (2 nf, rank) spanning ``A``'s columns (column-scaled SVD; directions below 1e-13 of
        the largest singular value are dropped, as ``lstsq`` with ``rcond=None`` would).
        """
        B = self.basis(wn, zeta) * self.wt[:, None]
        A = np.concatenate([B.real, B.imag], axis=0)
        s = np.linalg.norm(A, axis=0)
        s[s == 0] = 1.0
        U, S, Vt = np.linalg.svd(A / s, full_matrices=False)
        keep = S > S[0] * max(A.shape) * np.finfo(float).eps if S.size else S > 0
        U, S, Vt = U[:, keep], S[keep], Vt[keep]
        c = U.T @ self.b
        x = (Vt.T @ (c / S)) / s
        return x, A @ x - self.b, U

    def _projected_qr(self, wn, zeta):
        """:meth:`_projected` by a column-scaled QR (a few times cheaper than the SVD); falls
        back to the SVD when the columns are numerically dependent."""
        B = self.basis(wn, zeta) * self.wt[:, None]
        A = np.concatenate([B.real, B.imag], axis=0)
        s = np.sqrt(np.einsum("ij,ij->j", A, A))
        s[s == 0] = 1.0
        Q, R = np.linalg.qr(A / s)
        d = np.abs(np.diagonal(R))
        if d.size and d.min() <= d.max() * max(A.shape) * np.finfo(float).eps * 1e3:
            return self._projected(wn, zeta)
        x = scipy.linalg.solve_triangular(R, Q.T @ self.b, check_finite=False) / s
        return x, A @ x - self.b, Q

    def fit_lm(self, wn0, zeta0, wlo, whi, zeta_lo=None, max_iter=100):
        """Variable projection solved by Levenberg-Marquardt on the normal equations.

        The same problem as :meth:`fit_varpro` (poles only, residues and residual terms the
        linear least-squares solution, Kaufman's Jacobian ``J = P_perp dA/dtheta x``), but the
        step comes from the ``2n x 2n`` system ``(J^T J + lambda diag(J^T J)) d = -J^T r`` with
        ``J^T J = D^T D - (Q^T D)^T (Q^T D)`` and ``J^T r = D^T r`` (``r`` is orthogonal to
        the columns ``Q``): no SVD of the ``2 nf x 2n`` Jacobian per iteration, as the
        trust-region solver needs. Bounds (log w, zeta) by projection of the step. Stops when
        the sum of squares falls by less than :data:`LSQ_TOL` relative, or no step lowers it.
        ``max_iter`` Jacobian evaluations at most.
        """
        n = wn0.size
        zeta0 = np.clip(zeta0, 1e-6, ZETA_MAX)
        zl = np.zeros(n) if zeta_lo is None else np.asarray(zeta_lo, dtype=float)
        lo = np.concatenate([np.full(n, np.log(wlo)), zl])
        hi = np.concatenate([np.full(n, np.log(whi)), np.full(n, ZETA_MAX)])
        th = np.clip(np.concatenate([np.log(wn0), zeta0]), lo + 1e-12, hi - 1e-12)
        w = self.w[:, None]

        def solve(p):
            wn, z = np.exp(p[:n]), p[n:]
            x, r, Q = self._projected_qr(wn, z)
            return wn, z, x, r, Q, float(r @ r)

        cur = solve(th)
        lam = 1e-3
        for _ in range(max(int(max_iter), 1)):
            wn, z, x, r, Q, sse = cur
            D = wn[None] ** 2 - w**2 + 2j * z[None] * wn[None] * w
            rr = x[:n][None] / D**2
            Jc = np.concatenate([-rr * (2 * wn[None] + 2j * z[None] * w) * wn[None],   # d/d(log w)
                                 -rr * (2j * wn[None] * w)], axis=1) * self.wt[:, None]
            Dm = np.concatenate([Jc.real, Jc.imag], axis=0)
            QtD = Q.T @ Dm
            JTJ = Dm.T @ Dm - QtD.T @ QtD
            g = Dm.T @ r
            dg = np.maximum(np.diag(JTJ), 1e-300)
            nxt = None
            for _ in range(16):
                try:
                    step = -np.linalg.solve(JTJ + lam * np.diag(dg), g)
                except np.linalg.LinAlgError:
                    lam *= 10
                    continue
                # strictly inside the bounds, as the trust-region solver keeps it (zeta = 0
                # exactly would make a mode's own peak singular)
                t1 = np.clip(th + step, lo + 1e-12, hi - 1e-12)
                if np.array_equal(t1, th):
                    break
                c1 = solve(t1)
                if c1[5] < sse:
                    nxt = (t1, c1)
                    lam = max(lam / 5, 1e-12)
                    break
                lam *= 8
            if nxt is None:
                break
            th, cur = nxt
            if sse - cur[5] <= LSQ_TOL * sse:
                break
        wn, z, x, r, _, sse = cur
        return wn, z, x, sse

    def fit_varpro(self, wn0, zeta0, wlo, whi, zeta_lo=None, max_iter=100):
        """Variable projection (Golub & Pereyra 1973): only the poles are iterated.

        For given poles the residues and residual terms are the weighted linear least-squares
        solution; ``least_squares`` (trust region, bounds on log w and zeta) minimises the
        projected residual with Kaufman's (1975) Jacobian ``P_perp dA/dtheta x``. Two
        unknowns per mode instead of three, and the linear part always optimal, so far fewer
        iterations than :meth:`fit_full` (see ``benchmarks/bench_support_fit.py``).
        """
        n = wn0.size
        zeta0 = np.clip(zeta0, 1e-6, ZETA_MAX)
        zl = np.zeros(n) if zeta_lo is None else np.asarray(zeta_lo, dtype=float)
        lo = np.concatenate([np.full(n, np.log(wlo)), zl])
        hi = np.concatenate([np.full(n, np.log(whi)), np.full(n, ZETA_MAX)])
        p0 = np.clip(np.concatenate([np.log(wn0), zeta0]), lo + 1e-12, hi - 1e-12)
        memo: dict = {}

        def solve(p):
            k = p.tobytes()
            if k not in memo:
                memo.clear()
                wn, z = np.exp(p[:n]), p[n:]
                memo[k] = (wn, z) + self._projected(wn, z)
            return memo[k]

        def fun(p):
            return solve(p)[3]

        def jac(p):
            wn, z, x, _, U = solve(p)
            w = self.w[:, None]
            D = wn[None] ** 2 - w**2 + 2j * z[None] * wn[None] * w
            r = x[:n][None]
            d_wn = -r * (2 * wn[None] + 2j * z[None] * w) / D**2 * wn[None]   # d/d(log w)
            d_z = -r * (2j * wn[None] * w) / D**2
            Jc = np.concatenate([d_wn, d_z], axis=1) * self.wt[:, None]
            J = np.concatenate([Jc.real, Jc.imag], axis=0)
            return J - U @ (U.T @ J)

        sol = scipy.optimize.least_squares(fun, p0, jac=jac, bounds=(lo, hi), method="trf",
                                           x_scale="jac", xtol=LSQ_TOL, ftol=LSQ_TOL, gtol=LSQ_TOL,
                                           max_nfev=max_iter * (n + 1))
        wn, z, x, r, _ = solve(sol.x)
        return wn, z, x, float(r @ r)

    def fit_full(self, wn0, zeta0, wlo, whi, zeta_lo=None, max_iter=100):
        """Nonlinear fit of all parameters from the given poles, analytic Jacobian.

        Start: the linear (variable-projection) solution at the given poles. Unknowns are
        scaled (log w, zeta, and residues in units of their weighted column norms) so
        that ``least_squares`` sees O(1) parameters whatever the units.
        """
        n = wn0.size
        zeta0 = np.clip(zeta0, 1e-6, ZETA_MAX)
        x0, _, A0 = self.linear(wn0, zeta0)
        s = np.linalg.norm(A0, axis=0)
        s[s == 0] = 1.0
        zl = np.zeros(n) if zeta_lo is None else np.asarray(zeta_lo, dtype=float)
        lo = np.concatenate([np.full(n, np.log(wlo)), zl, np.full(n + self.n_res, -np.inf)])
        hi = np.concatenate([np.full(n, np.log(whi)), np.full(n, ZETA_MAX), np.full(n + self.n_res, np.inf)])
        p0 = np.concatenate([np.log(wn0), zeta0, x0 * s])
        p0[: 2 * n] = np.clip(p0[: 2 * n], lo[: 2 * n] + 1e-12, hi[: 2 * n] - 1e-12)

        def unpack(p):
            return np.exp(p[:n]), p[n: 2 * n], p[2 * n:] / s

        def fun(p):
            wn, z, x = unpack(p)
            B = self.basis(wn, z) @ x * self.wt
            return np.concatenate([B.real, B.imag]) - self.b

        def jac(p):
            wn, z, x = unpack(p)
            J = self.full_jacobian(wn, z, x)
            J[:, :n] *= wn[None]          # d/d(log w) = w d/dw
            J[:, 2 * n:] /= s[None]
            return J

        sol = scipy.optimize.least_squares(fun, p0, jac=jac, bounds=(lo, hi), method="trf",
                                           x_scale="jac", xtol=LSQ_TOL, ftol=LSQ_TOL, gtol=LSQ_TOL,
                                           max_nfev=max_iter * (n + 1))
        wn, z, x = unpack(sol.x)
        r = fun(sol.x)
        return wn, z, x, float(r @ r)

    def full_jacobian(self, wn, zeta, x):
        """Jacobian of the weighted residual w.r.t. (w_j, zeta_j, r_j, residual terms)."""
        n = wn.size
        w = self.w[:, None]
        D = wn[None] ** 2 - w**2 + 2j * zeta[None] * wn[None] * w
        r = x[:n][None]
        d_wn = -r * (2 * wn[None] + 2j * zeta[None] * w) / D**2
        d_z = -r * (2j * wn[None] * w) / D**2
        B = self.basis(wn, zeta)
        J = np.concatenate([d_wn, d_z, B], axis=1) * self.wt[:, None]
        return np.concatenate([J.real, J.imag], axis=0)


def _peak_picks(f, h, max_peaks):
    """Candidate resonances: peaks of log|H| and of the phase lag, strongest first."""
    a = np.abs(h)
    logm = np.log(a)
    # -Im H peaks at each resonance of a passive driving point (the phase lag does not: it
    # peaks between a resonance and the next anti-resonance). Its log shows weak modes.
    neg_im = -h.imag
    tiny = 1e-12 * a
    logi = np.log(np.where(neg_im > tiny, neg_im, tiny))
    cands = []
    # Prominence threshold 0.1 in ln (~0.9 dB), well above 1 % noise (0.09 dB) after the
    # 3-line smoothing below.
    k = np.ones(3) / 3
    sm = np.convolve(logm, k, mode="same")
    si = np.convolve(logi, k, mode="same")
    sm[0], sm[-1], si[0], si[-1] = logm[0], logm[-1], logi[0], logi[-1]
    sigs = [(sm, 0.1)]
    if np.any(neg_im > 1e-9 * a):  # damped data
        sigs.append((si, 0.1))
    for sig, prom in sigs:
        idx, props = scipy.signal.find_peaks(sig, prominence=prom)
        for i, p in zip(idx, props["prominences"]):
            # A resonance lags by tens of degrees; -Im H < 0.2 |H| (12 deg) is noise.
            if neg_im[i] > 0.2 * a[i] or sig is sm:
                cands.append((p / prom, int(i)))
    cands.sort(reverse=True)
    picked: list[int] = []
    for _, i in cands:
        # One candidate per resonance: merge picks closer than 1 % in frequency.
        if all(abs(f[i] - f[j]) > 0.01 * f[i] for j in picked):
            picked.append(i)
        if len(picked) >= max_peaks:
            break
    return sorted(picked)


def _zeta_guess(f, h, i):
    """Half-power bandwidth estimate around line ``i``; 1 % when the peak is not resolved."""
    a = np.abs(h)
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


def _summarise(prob, f, wn, zeta, x, sse, noise_given, dof_lines):
    n = wn.size
    o = np.argsort(wn)
    res = x[n:]
    wn, zeta, r = wn[o], zeta[o], x[:n][o]
    nf2 = prob.b.size
    p = 3 * n + prob.n_res
    sigma2_hat = sse / max(nf2 - p, 1)
    sigma2 = max(sigma2_hat, NOISE_FLOOR**2) if noise_given is None else (noise_given**2) / 2
    x_sorted = np.concatenate([r, res])
    J = prob.full_jacobian(wn, zeta, x_sorted)
    s = np.linalg.norm(J, axis=0)
    s[s == 0] = 1.0
    try:
        cov = np.linalg.pinv((J / s).T @ (J / s)) / np.outer(s, s) * sigma2
        dg = np.sqrt(np.maximum(np.diag(cov), 0.0))
        std, w_std, z_std = dg[2 * n: 3 * n], dg[:n], dg[n: 2 * n]
    except np.linalg.LinAlgError:
        std = w_std = z_std = np.full(n, np.inf)
    model = prob.basis(wn, zeta) @ x_sorted
    rel = np.abs(model - prob.h) / np.abs(prob.h)
    # |H| at each resonance from the model (noise-free there).
    wr = wn[:, None]
    Dr = wn[None] ** 2 - wr**2 + 2j * zeta[None] * wn[None] * wr
    h_at = np.abs((1 / Dr) @ r + res[0] - (res[1] / wn**2 if prob.n_res > 1 else 0))
    with np.errstate(divide="ignore", invalid="ignore"):
        peak_fraction = np.abs(r) / np.maximum(2 * zeta * wn**2, 1e-300) / h_at
    noise = float(np.sqrt(2 * sigma2_hat)) if noise_given is None else float(noise_given)
    return PoleResidueFit(
        natural_freq_hz=wn / (2 * np.pi), damping_ratio=zeta, residues_per_kg=r, residue_std_per_kg=std,
        peak_fraction=peak_fraction, residual_compliance_m_per_n=float(res[0]),
        residual_inertance_per_kg=float(res[1]) if prob.n_res > 1 else 0.0, noise_level=noise,
        rms_relative_error=float(np.sqrt(np.mean(rel**2))), freq_hz=f,
        natural_freq_std_hz=w_std / (2 * np.pi), damping_ratio_std=z_std)


def _coalesced(fit: PoleResidueFit) -> bool:
    """Two poles closer than their half-power bandwidths: one resonance split in two."""
    f, z = fit.natural_freq_hz, fit.damping_ratio
    if f.size < 2:
        return False
    sep = np.diff(f) / f[1:]
    return bool(np.any(sep < np.maximum(np.maximum(z[1:], z[:-1]), 1e-4)))


def _vector_fit(w, h, wt, npairs, residual_mass, n_iter=12):
    """Poles of a rational fit of ``h`` (vector fitting, Gustavsen & Semlyen 1999).

    ``npairs`` complex-conjugate pole pairs, started on a line ``-b/100 + i b`` spread over
    the band, are relocated ``n_iter`` times: the weighted linear least-squares fit of
    ``sigma(s) h(s) ~ p(s)`` (both partial fractions on the current poles, ``sigma``
    monic at infinity; ``p`` also has the residual terms ``d`` and ``e / s^2``) gives the
    zeros of ``sigma``, which are the new poles (unstable ones reflected). Unlike peak
    picking it resolves modes closer than their bandwidth and poles above the band.
    Returns ``(wn, zeta)`` sorted by ``wn`` (rad/s); real poles are dropped.
    """
    ws = w[-1]
    s = 1j * w / ws
    b = np.linspace(max(w[0], 0.02 * ws) / ws, 1.2, npairs)
    poles = -0.01 * b + 1j * b
    nf = w.size
    res_cols = [np.ones(nf)] + ([1.0 / s**2] if residual_mass else [])
    R = np.array(res_cols).T.astype(complex)
    for _ in range(n_iter):
        if poles.size == 0:
            break
        d1 = 1.0 / (s[:, None] - poles[None])
        d2 = 1.0 / (s[:, None] - np.conj(poles)[None])
        P = np.empty((nf, 2 * poles.size), dtype=complex)
        P[:, 0::2] = d1 + d2
        P[:, 1::2] = 1j * (d1 - d2)
        A = np.concatenate([P, R, -h[:, None] * P], axis=1) * wt[:, None]
        Ar = np.concatenate([A.real, A.imag])
        br = np.concatenate([(wt * h).real, (wt * h).imag])
        sc = np.linalg.norm(Ar, axis=0)
        sc[sc == 0] = 1.0
        x = np.linalg.lstsq(Ar / sc, br, rcond=None)[0] / sc
        ct = x[P.shape[1] + R.shape[1]:]
        n = poles.size
        Am = np.zeros((2 * n, 2 * n))
        bm = np.zeros(2 * n)
        for k, a in enumerate(poles):
            Am[2 * k: 2 * k + 2, 2 * k: 2 * k + 2] = [[a.real, a.imag], [-a.imag, a.real]]
            bm[2 * k] = 2.0
        z = np.linalg.eigvals(Am - np.outer(bm, ct))
        if not np.all(np.isfinite(z)):
            break
        z = np.where(z.real > 0, -np.conj(z), z)
        new = z[z.imag > 1e-12]
        # Converged: the poles seed the nonlinear fit and the stability test (0.2 % in
        # frequency), so 1e-7 relative movement is far below anything that matters.
        done = new.size == poles.size and np.all(np.abs(np.sort_complex(new) - np.sort_complex(poles))
                                                  <= VF_TOL * np.abs(np.sort_complex(poles)))
        poles = new
        if done:
            break
    wn = np.abs(poles) * ws
    zeta = -poles.real / np.maximum(np.abs(poles), 1e-300)
    o = np.argsort(wn)
    return wn[o], zeta[o]


def _order_triples(n_start: int, n_max: int) -> list[int]:
    """Vector-fit orders to run: every order up to ``n_max`` (:data:`STABILISATION` "all", the
    earliest path), or three consecutive orders at the top and three from the peak count
    ("triples", "staged"): a physical pole is stable from the order that resolves it on, so
    these find it without the orders in between."""
    if STABILISATION == "all" or n_max <= 6:
        return list(range(1, n_max + 1))
    lo = max(1, min(n_start, n_max - 5))
    return sorted({lo, lo + 1, lo + 2, n_max - 2, n_max - 1, n_max})


def _order_stages(n_start: int, n_max: int) -> list[list[int]]:
    """The vector-fit runs :func:`fit_poles_residues` tries in turn.

    "staged": first three orders two above the peak count (room for the poles above the band
    that carry its skirt; cheap, since a fit's cost grows with order^2), ending the search
    when they fit the data exactly; then the orders of :func:`_order_triples` (the previous
    path's, so inexact data get the same start as before). Otherwise just the latter.
    """
    orders = _order_triples(n_start, n_max)
    lo = min(n_start + 2, n_max - 5)
    if STABILISATION != "staged" or len(orders) <= 3 or lo < 1:
        return [orders]
    return [[lo, lo + 1, lo + 2], orders]


def _stable_poles(w, h, wt, residual_mass, n_max, df_tol=2e-3, dz_tol=0.05, n_start: int = 1,
                  orders: list[int] | None = None, memo: dict | None = None):
    """Poles that persist over three successive vector-fit orders (a stabilisation diagram).

    A pole of order ``n`` is stable when orders ``n - 1`` and ``n - 2`` have one within
    ``df_tol`` in frequency and ``dz_tol`` (relative, at least 0.002 absolute) in damping.
    Physical modes are stable from the order that first resolves them; poles that only fit
    noise or model error move from order to order. The latest estimate of each stable pole
    (merged within ``df_tol``) is returned, ``(wn, zeta)`` sorted. ``orders``: the vector-fit
    orders (default :func:`_order_triples`); ``memo`` keeps each order's poles between calls.
    """
    history = []
    found: list[tuple[float, float]] = []
    if w.size > VF_MAX_LINES:
        # The poles only seed the full-data fit: every k-th line is plenty for the rational
        # fit (its cost grows with lines x order^2), the nonlinear fit then uses all lines.
        k = -(-w.size // VF_MAX_LINES)
        w, h, wt = w[::k], h[::k], wt[::k]

    def near(a, za, b, zb):
        return abs(a - b) <= df_tol * a and abs(za - zb) <= max(dz_tol * za, 0.002)

    if orders is None:
        orders = _order_triples(n_start, n_max)
    memo = {} if memo is None else memo
    for k, n in enumerate(orders):
        if n not in memo:
            memo[n] = _vector_fit(w, h, wt, n, residual_mass)
        wn, z = memo[n]
        history.append((wn, z))
        if len(history) < 3 or orders[k - 2] != n - 2:
            continue
        for a, za in zip(wn, z):
            if not (0 < za < ZETA_MAX):
                continue
            if all(any(near(a, za, b, zb) for b, zb in zip(*history[-k])) for k in (2, 3)):
                for i, (b, zb) in enumerate(found):
                    if abs(a - b) <= df_tol * a:
                        found[i] = (a, za)
                        break
                else:
                    found.append((a, za))
    found.sort()
    return np.array([x[0] for x in found]), np.array([x[1] for x in found])


def _bic(sse, n_modes, nf2):
    """Bayesian information criterion of a fit with ``3 n_modes`` parameters."""
    return nf2 * np.log(max(sse, 1e-300) / nf2) + 3 * n_modes * np.log(nf2)


def fit_poles_residues(freq_hz, h, n_modes: int | None = None, *, residual_mass: bool | None = None,
                       noise_level: float | None = None, max_modes: int = 40,
                       min_significance: float = 5.0) -> PoleResidueFit:
    """Identify the modes of a driving-point receptance by weighted nonlinear least squares.

    Parameters
    ----------
    freq_hz : array_like, shape (nf,)
        Strictly increasing frequencies, Hz, >= 0.
    h : complex array_like, shape (nf,)
        Driving-point receptance, m/N (damped or not, possibly noisy).
    n_modes : int, optional
        Number of modes in the band. None: chosen from the data (peak picks, then
        significance-tested additions and pruning; see the module notes).
    residual_mass : bool, optional
        Fit the ``-R_m / w^2`` term of modes below the band. Default: when ``freq_hz[0] > 0``.
    noise_level : float, optional
        Relative noise of ``h`` (RMS of ``|dh| / |h|``). Default: estimated from the fit.
    max_modes : int
        Upper bound on the number of modes when ``n_modes`` is None.
    min_significance : float
        Automatic selection keeps modes with ``|r_j| / std(r_j)`` at least this.

    Returns
    -------
    PoleResidueFit

    Raises
    ------
    FRFError
        Malformed data. FitError: no resonance to fit.
    """
    f = np.asarray(freq_hz, dtype=float)
    hh = np.asarray(h).astype(complex)
    if f.ndim != 1 or hh.shape != f.shape or f.size < 8:
        raise FRFError(f"fit_poles_residues: need 1-D freq_hz and h of equal length >= 8, got {f.shape}, {hh.shape}")
    if np.any(np.diff(f) <= 0) or f[0] < 0:
        raise FRFError("fit_poles_residues: freq_hz must be >= 0 and strictly increasing")
    if not np.all(np.isfinite(hh)) or np.any(hh == 0):
        i = int(np.flatnonzero(~np.isfinite(hh) | (hh == 0))[0])
        raise FRFError(f"fit_poles_residues: h[{i}] ({f[i]:g} Hz) is zero or not finite")
    if residual_mass is None:
        residual_mass = bool(f[0] > 0)
    if residual_mass and f[0] == 0:
        raise FRFError("fit_poles_residues: residual_mass needs freq_hz[0] > 0")
    w = 2 * np.pi * f
    prob = _Problem(w, hh, residual_mass)
    # Poles may sit a little outside the band (a resonance at the edge), not far.
    wpos = w[w > 0]
    wlo, whi = 0.5 * wpos[0], 1.5 * w[-1]
    nf2 = prob.b.size

    undamped = bool(np.all(np.abs(hh.imag) <= 1e-9 * np.abs(hh)))
    if undamped:
        # Real data: every pole is a sign change + to - of H (H11 increases between poles);
        # exact picks whatever the residue, so no peak prominence is needed.
        hr = hh.real
        idx = np.flatnonzero((hr[:-1] > 0) & (hr[1:] < 0))
        wn = 0.5 * (w[idx] + w[idx + 1])
        zeta = np.zeros(idx.size)
    else:
        picks = _peak_picks(f, hh, max_modes if n_modes is None else max(n_modes, 1))
        wn = w[picks].astype(float)
        zeta = np.array([_zeta_guess(f, hh, i) for i in picks])
    if n_modes is not None and n_modes < 0:
        raise FitError(f"fit_poles_residues: n_modes must be >= 0, got {n_modes}")
    target = n_modes

    def fit(wn_, z_, zlo=None, max_iter=100, whi_=None):
        if wn_.size == 0:
            x, r, _ = prob.linear(np.zeros(0), np.zeros(0))
            return wn_, z_, x, float(r @ r)
        return prob.fit(wn_, z_, wlo, whi if whi_ is None else whi_, zlo, max_iter)

    def candidate_sites(wn_, z_, x):
        """Lines where the smoothed squared residual is largest, away from fitted poles."""
        r = prob.linear(wn_, z_)[1] if wn_.size else prob.b * -1.0
        e2 = r[: f.size] ** 2 + r[f.size:] ** 2
        win = max(3, f.size // 200)
        sm = np.convolve(e2, np.ones(win) / win, mode="same")
        order = np.argsort(sm)[::-1]
        sites = []
        for i in order:
            if w[i] <= 0:
                continue
            if all(abs(w[i] - wj) > max(3 * zj, 0.01) * wj for wj, zj in zip(wn_, z_)) and \
                    all(abs(w[i] - w[j]) > 0.02 * w[i] for j in sites):
                sites.append(int(i))
            if len(sites) >= 3:
                break
        return sites

    def prune(wn, zeta, x, sse, whi_=None):
        """Drop modes the data do not support (noise peaks), weakest first, refitting."""
        result = _summarise(prob, f, wn, zeta, x, sse, noise_level, nf2)
        while target is None and result.n_modes:
            sig = result.significance
            j = int(np.argmin(sig))
            if sig[j] >= min_significance:
                break
            keep = np.arange(result.n_modes) != j
            wn2, z2 = 2 * np.pi * result.natural_freq_hz[keep], result.damping_ratio[keep]
            wn, zeta, x, sse = fit(wn2, z2, whi_=whi_)
            result = _summarise(prob, f, wn, zeta, x, sse, noise_level, nf2)
        return result, sse

    df = np.gradient(f)

    def drop_unresolved(result, sse, whi_=None):
        """Drop poles narrower than a frequency line (2 zeta f < df) that change the FRF by
        less than :data:`MIN_UNRESOLVED_CONTRIBUTION` at every line.

        The added modes of the search below must be one line wide; the vector-fit start has
        no such bound.  On rounded data (a UFF file's 6 significant digits, summed into
        H_driving + H_transfer where the two nearly cancel) it can put a pole of 0.1 %
        damping between two lines to absorb the rounding of a few of them: the built-in
        compressor's 101.7 Hz at nde.y, which changed H by 4e-5 at most.  Such a pole is
        below a line's resolution and has no effect an engineer could see; a real sharp mode
        between lines makes a peak (a contribution of order 1 at the nearest line) and stays.
        """
        while target is None and result.n_modes > 1:
            fn, zn, rn = result.natural_freq_hz, result.damping_ratio, result.residues_per_kg
            wj = 2 * np.pi * fn
            contrib = np.abs(rn[None] / (wj[None] ** 2 - w[:, None] ** 2 + 2j * zn[None] * wj[None] * w[:, None]))
            contrib = np.max(contrib / np.abs(hh)[:, None], axis=0)
            drop = np.flatnonzero((2 * zn * fn < np.interp(fn, f, df)) & (contrib < MIN_UNRESOLVED_CONTRIBUTION))
            if drop.size == 0:
                break
            keep = np.arange(result.n_modes) != drop[np.argmin(contrib[drop])]
            wn2, z2, x2, sse2 = fit(wj[keep], zn[keep], whi_=whi_)
            result, sse = _summarise(prob, f, wn2, z2, x2, sse2, noise_level, nf2), sse2
        return result, sse

    vf_result, vf_sse = None, np.inf
    if target is None and not undamped:
        # First start: the stable poles of vector fits of increasing order. It resolves
        # modes closer than their bandwidth (no peak of their own) and places poles above
        # the band for the skirts of the modes there, which a constant R_c cannot follow
        # (peak picks then grow spurious, heavily damped in-band modes instead). Poles up
        # to 2 x the top line are kept (the rest is smooth in the band: R_c). When it fits
        # to float64 model error it is the answer; else the peak-pick start below is tried
        # too and the lower BIC wins.
        whi_vf = 2.0 * w[-1]
        n_max = int(min(max_modes, 2 * max(wn.size, 1) + 8))
        stages = _order_stages(max(wn.size, 1), n_max)
        memo: dict = {}
        for k, orders in enumerate(stages):
            vf_result, vf_sse = None, np.inf
            wv, zv = _stable_poles(w, hh, prob.wt, residual_mass, n_max, orders=orders, memo=memo)
            ok = (wv > wlo) & (wv < whi_vf)
            if not np.any(ok):
                continue
            res_k, sse_k = drop_unresolved(*prune(*fit(wv[ok], zv[ok], max_iter=20, whi_=whi_vf), whi_=whi_vf),
                                           whi_=whi_vf)
            if res_k.n_modes == 0:
                continue
            if res_k.rms_relative_error < EXACT_FIT:
                return res_k
            if STABILISATION == "staged" and res_k.rms_relative_error < 100 * EXACT_FIT:
                # Nearly exact: what is left is often the skirt of the modes above the band,
                # which one more pole there (free to move) carries better than R_c; the vector
                # fit does not keep such a pole stable from order to order. Taken only when it
                # makes the fit exact.
                wx = np.append(2 * np.pi * res_k.natural_freq_hz, 1.5 * w[-1])
                zx = np.append(res_k.damping_ratio, np.median(res_k.damping_ratio))
                t_res, _ = drop_unresolved(*prune(*fit(wx, zx, max_iter=20, whi_=whi_vf), whi_=whi_vf), whi_=whi_vf)
                if t_res.rms_relative_error < EXACT_FIT:
                    return t_res
            # an early stage ends the search only with an exact fit; the last one is the
            # previous path's start, compared by BIC below
            vf_result, vf_sse = res_k, sse_k

    if target is not None and wn.size > target:
        # Keep the strongest picks: prominence order is lost after sorting, so refit and
        # drop the weakest residues.
        wn_, z_, x, _ = fit(wn, zeta)
        keep = np.argsort(np.abs(x[: wn.size]) / np.maximum(2 * z_ * wn_**2, 1e-300))[::-1][:target]
        wn, zeta = wn_[keep], z_[keep]
    wn, zeta, x, sse = fit(wn, zeta)

    def sigma2_of(sse_, n_):
        return max(sse_ / max(nf2 - 3 * n_ - prob.n_res, 1), NOISE_FLOOR**2) if noise_level is None \
            else noise_level**2 / 2

    with np.errstate(divide="ignore"):
        res_zeta = np.where(f > 0, 0.5 * df / np.where(f > 0, f, 1.0), ZETA_MAX)
    # Two nonlinear parameters per mode adapt to noise more than a chi-square count of 3
    # suggests: demand a clear drop (BIC penalty 3 ln(2 nf) plus a margin of 50 variances).
    threshold = 50.0 + 3.0 * np.log(nf2)  # BIC penalty per added mode (3 parameters), in variances
    while True:
        n = wn.size
        if target is not None and n >= target:
            break
        if target is None and n >= max_modes:
            break
        best = None
        for i in candidate_sites(wn, zeta, x):
            zg = max(np.median(zeta) if zeta.size else 0.02, 2 * res_zeta[i])
            # An added mode must be at least one line wide (2 zeta f >= df): otherwise a
            # pole could chase a single noisy line.
            zlo = np.append(np.zeros(n), res_zeta[i])
            # Trials get a few iterations only: a real mode lowers the residual at once.
            t = fit(np.append(wn, w[i]), np.append(zeta, zg), zlo, max_iter=5)
            if best is None or t[3] < best[3]:
                best = t + (zlo,)
        if best is None:
            break
        if target is None:
            gain = (sse - best[3]) / sigma2_of(best[3], n + 1)
            if not gain > threshold:
                break
        best = fit(best[0], best[1], best[4])
        if target is None:
            trial = _summarise(prob, f, *best, noise_level, nf2)
            if np.min(trial.significance) < min_significance or _coalesced(trial):
                break
        wn, zeta, x, sse = best

    result, sse = drop_unresolved(*prune(wn, zeta, x, sse))
    if vf_result is not None and _bic(vf_sse, vf_result.n_modes, nf2) < _bic(sse, result.n_modes, nf2):
        result = vf_result
    if result.n_modes == 0:
        raise FitError("fit_poles_residues: no resonance found in the band "
                       f"{f[0]:g}..{f[-1]:g} Hz")
    return result
