"""Order analysis of recorded runs: the 1x (synchronous) component against the spin angle."""

from __future__ import annotations

import numpy as np

from rotormj.errors import SimulationError


def fit_1x(angle_rad, y, last_revs: float | None = None) -> complex:
    """Least-squares 1x phasor of ``y`` against the spin angle: y = Re(Y e^{j angle}) + c.

    ``last_revs``: use only the last that many revolutions (steady state).  Returns Y, so that
    y(t) = Re(Y e^{j Omega t}) with the spin angle Omega t (zero at t = 0).
    """
    a = np.asarray(angle_rad, float)
    y = np.asarray(y, float)
    if last_revs is not None:
        keep = a >= a[-1] - 2 * np.pi * last_revs
        a, y = a[keep], y[keep]
    if a.size < 8 or a[-1] - a[0] < 2 * np.pi * 0.99:
        raise SimulationError("fit_1x: need at least one revolution of samples")
    X = np.column_stack([np.cos(a), np.sin(a), np.ones_like(a)])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    return complex(coef[0], -coef[1])


def order_track(angle_rad, speed_rpm, y, revs_per_window: float = 4.0, step_revs: float = 1.0):
    """1x phasor of ``y`` in sliding windows of ``revs_per_window`` revolutions.

    Returns (speed_rpm at each window centre, complex 1x phasors).
    """
    a = np.asarray(angle_rad, float)
    nrev = (a[-1] - a[0]) / (2 * np.pi)
    starts = np.arange(0.0, nrev - revs_per_window, step_revs)
    sp, ph = [], []
    for s0 in starts:
        lo, hi = a[0] + 2 * np.pi * s0, a[0] + 2 * np.pi * (s0 + revs_per_window)
        i0, i1 = np.searchsorted(a, [lo, hi])
        if i1 - i0 < 16:
            continue
        sl = slice(i0, i1)
        ph.append(fit_1x(a[sl], np.asarray(y)[sl]))
        sp.append(float(np.mean(np.asarray(speed_rpm)[sl])))
    return np.array(sp), np.array(ph)
