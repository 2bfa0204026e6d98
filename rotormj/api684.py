"""API 684 rules used by both the log review and the sweeps: one implementation.

Formulas (API 684, 2nd ed., 2005, in the form it shares with API 617, 7th ed.):

- Amplification factor by the half-power bandwidth method on the 1x amplitude-speed curve:
  AF = N_c / (N_2 - N_1), N_c the peak speed, N_1 < N_c < N_2 where the amplitude is
  peak / sqrt(2).
- AF < 2.5: critically damped, no separation margin required.
- AF >= 2.5, critical below the operating speed: SM_required = min(16, 17 (1 - 1 / (AF - 1.5))) %;
  above it: SM_required = min(26, 10 + 17 (1 - 1 / (AF - 1.5))) % (an undamped critical,
  AF = inf, requires 16 % / 26 %).
- Vibration limit A1 = 25.4 sqrt(12000 / N_mcs) um peak to peak, at most 25.4 um (API 617).

The formulas were written from the standard as remembered, not checked against its text.
"""

from __future__ import annotations

import math

import numpy as np

AF_CRITICALLY_DAMPED = 2.5
PEAK_FRACTION = 0.97  # points above this fraction of the maximum enter the parabola fit


def required_margin_pct(af: float, below: bool) -> float:
    """Required separation margin, % of the operating speed (0 if AF < 2.5 or AF is unknown)."""
    if np.isnan(af) or af < AF_CRITICALLY_DAMPED:
        return 0.0
    base = 17.0 * (1.0 - 1.0 / (af - 1.5))
    return float(min(16.0, base)) if below else float(min(26.0, 10.0 + base))


def separation_margin_pct(critical_rpm: float, operating_rpm: float) -> float:
    """Separation margin of a critical from the operating speed, % of the operating speed."""
    return abs(critical_rpm - operating_rpm) / operating_rpm * 100.0


def amplitude_limit_um(max_continuous_rpm: float) -> float:
    """Peak-to-peak vibration limit A1 = 25.4 sqrt(12000 / N) um, at most 25.4 um."""
    if max_continuous_rpm <= 0:
        return 25.4
    return float(min(25.4, 25.4 * math.sqrt(12000.0 / max_continuous_rpm)))


def parabolic_peak(x: np.ndarray, y: np.ndarray, i: int, fraction: float = PEAK_FRACTION) -> tuple[float, float]:
    """(x, y) of the vertex of a least-squares parabola through the points around ``i``.

    Uses the contiguous points around ``i`` with ``y >= fraction * y[i]`` (at least ``i-1..i+1``).
    Falls back to the sample if the fit is not concave or its vertex leaves the points used.
    """
    n = x.size
    lo = i
    while lo > 0 and y[lo - 1] >= fraction * y[i]:
        lo -= 1
    hi = i
    while hi < n - 1 and y[hi + 1] >= fraction * y[i]:
        hi += 1
    lo, hi = min(lo, max(i - 1, 0)), max(hi, min(i + 1, n - 1))
    if hi - lo < 2:
        return float(x[i]), float(y[i])
    xs, ys = x[lo : hi + 1], y[lo : hi + 1]
    x0 = x[i]
    scale = max(float(np.ptp(xs)), 1e-300)
    c2, c1, c0 = np.polyfit((xs - x0) / scale, ys, 2)
    if c2 >= 0:
        return float(x[i]), float(y[i])
    u = -c1 / (2 * c2)
    xv = x0 + u * scale
    if not (xs.min() <= xv <= xs.max()):
        return float(x[i]), float(y[i])
    return float(xv), float(c0 - c1 * c1 / (4 * c2))


def _crossing(x, y, level, i, step):
    """First crossing of ``level`` going from index i in direction ``step`` (linear interp.)."""
    j = i
    while 0 <= j + step < x.size:
        k = j + step
        if y[k] <= level:
            f = (y[j] - level) / (y[j] - y[k]) if y[j] != y[k] else 0.0
            return float(x[j] + f * (x[k] - x[j]))
        j = k
    return float("nan")


def half_power(speed_rpm: np.ndarray, amp: np.ndarray, i: int, min_band_points: int = 0):
    """Peak and half-power band of the resonance at index ``i`` of an amplitude-speed curve.

    Returns ``(n_c, a_c, n_1, n_2, af)``: the parabola-interpolated peak, the speeds where the
    amplitude is ``a_c / sqrt(2)`` and AF = n_c / (n_2 - n_1).  The band edges and AF are NaN
    when a half-power point lies outside the curve, or when fewer than ``min_band_points``
    samples lie inside the band (a peak the speed grid does not resolve).
    """
    nc, ac = parabolic_peak(speed_rpm, amp, int(i))
    level = ac / np.sqrt(2.0)
    n1 = _crossing(speed_rpm, amp, level, int(i), -1)
    n2 = _crossing(speed_rpm, amp, level, int(i), +1)
    inside = int(np.count_nonzero((speed_rpm > n1) & (speed_rpm < n2))) if np.isfinite(n1) and np.isfinite(n2) else 0
    if not (np.isfinite(n1) and np.isfinite(n2) and n2 > n1) or inside < min_band_points:
        return nc, ac, float("nan"), float("nan"), float("nan")
    return nc, ac, n1, n2, float(nc / (n2 - n1))
