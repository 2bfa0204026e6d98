"""Keyphasor: once-per-turn pulses to spin angle and speed, with missing and extra pulses found.

Edges: the times where the pulse signal crosses ``threshold`` in the ``edge`` direction
(``"rising"`` or ``"falling"``), linearly interpolated between samples; after an edge the signal
must return past ``threshold -/+ hysteresis`` before the next one counts (so a noisy flank gives
one edge).

Cleaning (``tolerance`` = the fraction of a revolution by which an interval may differ from
the local period, the running median of 9 intervals):

- an edge that comes less than ``(1 - tolerance)`` local periods after the last kept one is an
  extra pulse (a glitch, a scratch on the shaft) and is dropped;
- an interval of ``n`` local periods (``|interval / period - n| <= tolerance``, n >= 2) holds
  ``n - 1`` missing pulses: the revolution count steps by ``n``;
- an interval that is neither (between 1 + tolerance and 2 - tolerance periods) is counted as
  the nearest whole number of revolutions and reported as irregular.

The spin angle is 2 pi k at the k-th revolution's pulse and a cubic spline in time in between;
the speed is the spline's derivative.  Phase convention: a phasor Y of a signal is
y(t) = Re(Y e^{j theta(t)}), so its phase is 0 when the signal peaks at the pulse; the phase lag
that proximity-probe instruments display (API 670; the angle from the pulse to the signal's
next positive peak, against the rotation) is ``-phase`` modulo 360 degrees.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotormj.review.signals import ReviewError

MEDIAN_INTERVALS = 9


@dataclass(frozen=True)
class PulseReport:
    """What the keyphasor cleaning found.

    ``t_s``: kept pulse times; ``revolution``: revolution number of each kept pulse (steps by
    more than one across missing pulses); ``missing_t_s``: estimated times of the missing pulses;
    ``extra_t_s``: dropped edges; ``irregular_t_s``: starts of intervals that were no whole number
    of revolutions within the tolerance.
    """

    source: str
    edges: int
    t_s: np.ndarray
    revolution: np.ndarray
    missing_t_s: tuple
    extra_t_s: tuple
    irregular_t_s: tuple
    tolerance: float

    def to_dict(self) -> dict:
        return {"source": self.source, "edges": self.edges, "pulses": int(self.t_s.size),
                "revolutions": int(self.revolution[-1] - self.revolution[0]) if self.revolution.size else 0,
                "missing": len(self.missing_t_s), "missing_t_s": list(self.missing_t_s),
                "extra": len(self.extra_t_s), "extra_t_s": list(self.extra_t_s),
                "irregular": len(self.irregular_t_s), "irregular_t_s": list(self.irregular_t_s),
                "tolerance_rev": self.tolerance}


def pulse_edges(t_s, v, threshold: float, edge: str = "rising", hysteresis: float = 0.0) -> np.ndarray:
    """Times of the ``edge`` crossings of ``threshold`` by ``v`` (linear interpolation), s."""
    t = np.asarray(t_s, float)
    x = np.asarray(v, float)
    if edge not in ("rising", "falling"):
        raise ReviewError(f"keyphasor edge {edge!r}: expected 'rising' or 'falling'")
    if edge == "falling":
        x, threshold = -x, -threshold
    h = abs(float(hysteresis))
    above = x >= threshold
    up = np.flatnonzero(~above[:-1] & above[1:])  # x[i] < thr <= x[i+1]
    if h > 0 and up.size:
        # keep an up-crossing only if the signal went below thr - h since the last kept one
        low = np.flatnonzero(x < threshold - h)
        keep, last = [], -1
        for i in up:
            j = np.searchsorted(low, i, side="right") - 1  # last low sample at or before i
            if j >= 0 and low[j] > last:
                keep.append(i)
                last = i
        up = np.asarray(keep, dtype=int)
    if up.size == 0:
        return np.empty(0)
    x0, x1 = x[up], x[up + 1]
    f = (threshold - x0) / np.where(x1 != x0, x1 - x0, 1.0)
    return t[up] + f * (t[up + 1] - t[up])


def _running_median(d: np.ndarray, n: int = MEDIAN_INTERVALS) -> np.ndarray:
    from scipy.ndimage import median_filter

    return median_filter(d, size=min(n, max(1, d.size)), mode="nearest")


def clean_pulses(times, tolerance: float = 0.25, source: str = "pulses") -> PulseReport:
    """Drop extra pulses and count missing ones (module docstring)."""
    t = np.sort(np.asarray(times, float))
    if not 0 < tolerance < 0.5:
        raise ReviewError(f"keyphasor tolerance {tolerance}: expected a fraction of a revolution in (0, 0.5)")
    if t.size < 4:
        raise ReviewError(f"keyphasor: {t.size} pulse(s) found, at least 4 are needed (check threshold and edge)")
    period = _running_median(np.diff(t))
    per_at = lambda k: period[min(max(k, 0), period.size - 1)]  # noqa: E731
    kept, extra = [t[0]], []
    for k in range(1, t.size):
        if t[k] - kept[-1] < (1 - tolerance) * per_at(k - 1):
            extra.append(float(t[k]))
        else:
            kept.append(t[k])
    kept = np.asarray(kept)
    if kept.size < 4:
        raise ReviewError(f"keyphasor: {kept.size} pulses left after dropping {len(extra)} extra ones")
    # the local period again, on the clean sequence (the first estimate saw the glitches)
    d = np.diff(kept)
    period = _running_median(d)
    ratio = d / period
    n = np.maximum(np.rint(ratio), 1).astype(np.int64)
    missing, irregular = [], []
    for k in np.flatnonzero((n > 1) | (np.abs(ratio - n) > tolerance)):
        if abs(ratio[k] - n[k]) > tolerance:
            irregular.append(float(kept[k]))
        for m in range(1, int(n[k])):
            missing.append(float(kept[k] + m * d[k] / n[k]))
    rev = np.concatenate([[0], np.cumsum(n)])
    return PulseReport(source, int(t.size), kept, rev, tuple(missing), tuple(extra), tuple(irregular), float(tolerance))


def angle_from_pulses(t_s, report: PulseReport) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(mask of samples between the first and last pulse, angle rad, speed rpm) at ``t_s``."""
    from scipy.interpolate import CubicSpline

    t = np.asarray(t_s, float)
    spline = CubicSpline(report.t_s, 2 * np.pi * report.revolution.astype(float))
    keep = (t >= report.t_s[0]) & (t <= report.t_s[-1])
    angle = np.full(t.size, np.nan)
    speed = np.full(t.size, np.nan)
    angle[keep] = spline(t[keep])
    speed[keep] = spline(t[keep], 1) * 30 / np.pi
    return keep, angle, speed


__all__ = ["PulseReport", "pulse_edges", "clean_pulses", "angle_from_pulses"]
