"""Order tracking: 1x, 2x, ... phasors against speed from the spin angle.

In each window of ``revs_per_window`` whole revolutions (stepped by ``step_revs``) every signal
is fitted in the least-squares sense by

    y(theta) = c + sum_n Re(Y_n e^{j n theta}) = c + sum_n (a_n cos n theta + b_n sin n theta),

so Y_n = a_n - j b_n, the convention of `rotormj.analysis.unbalance` (y(t) = Re(Y e^{j Omega t})
with the spin angle Omega t).  Whole revolutions make the basis nearly orthogonal, so the fit is
the discrete Fourier coefficient of the window, robust to uneven angle steps in a run-up.

The normal equations are summed per revolution once (``np.add.reduceat``) and the windows are
cumulative-sum differences of those: the cost is one pass over the samples whatever the window
overlap (600,000 samples x 12 signals: ~0.2 s).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from rotormj.review.signals import ReviewError, RunSignals
from rotormj.arrays import readonly_float as _ro

SAMPLES_PER_PERIOD = 4  # at least, of the highest order fitted (2 is Nyquist)


@dataclass(frozen=True)
class OrderTrack:
    """Order phasors per window.

    Attributes
    ----------
    t_s, speed_rpm : ndarray (nw,)
        Mean time and mean speed of the samples of each window.
    orders : tuple of int
    revs_per_window, step_revs : int
    stations : tuple of str
    phasors : Mapping (station, "y"|"z", order) -> complex ndarray (nw,), m
    """

    t_s: np.ndarray
    speed_rpm: np.ndarray
    orders: tuple
    revs_per_window: int
    step_revs: int
    stations: tuple
    phasors: Mapping

    def __post_init__(self):
        object.__setattr__(self, "t_s", _ro(self.t_s))
        object.__setattr__(self, "speed_rpm", _ro(self.speed_rpm))
        object.__setattr__(self, "phasors", MappingProxyType({k: _ro(v, complex) for k, v in self.phasors.items()}))

    def get(self, station: str, direction: str, order: int = 1) -> np.ndarray:
        try:
            return self.phasors[(station, direction, order)]
        except KeyError:
            raise ReviewError(f"no {order}x {station}.{direction} in the order track "
                              f"(stations {', '.join(self.stations)}, orders {self.orders})") from None

    def to_dict(self) -> dict:
        out = {"revs_per_window": self.revs_per_window, "step_revs": self.step_revs,
               "orders": list(self.orders), "t_s": self.t_s.tolist(), "speed_rpm": self.speed_rpm.tolist(),
               "stations": {}}
        for s in self.stations:
            out["stations"][s] = {
                d: {f"{n}x": _phasor_dict(self.phasors[(s, d, n)]) for n in self.orders} for d in ("y", "z")}
        return out


def _phasor_dict(x: np.ndarray) -> dict:
    return {"amplitude_m": np.abs(x).tolist(), "phase_deg": np.degrees(np.angle(x)).tolist(),
            "re_m": x.real.tolist(), "im_m": x.imag.tolist()}


def track_orders(angle_rad, signals: np.ndarray, t_s=None, speed_rpm=None, *, orders: Sequence[int] = (1, 2),
                 revs_per_window: int = 4, step_revs: int = 1):
    """Order phasors of ``signals`` (n, m) in windows of whole revolutions of ``angle_rad`` (n,).

    Returns
    -------
    t_s, speed_rpm : ndarray (nw,)
        Window means (``nan`` if not given).
    phasors : complex ndarray (nw, len(orders), m)
    """
    a = np.asarray(angle_rad, float)
    y = np.asarray(signals, float)
    if y.ndim == 1:
        y = y[:, None]
    n = a.size
    if y.shape[0] != n:
        raise ReviewError(f"track_orders: {y.shape[0]} signal samples for {n} angles")
    if revs_per_window < 1 or step_revs < 1:
        raise ReviewError("track_orders: revs_per_window and step_revs must be >= 1")
    orders = tuple(int(o) for o in orders)
    if not orders or min(orders) < 1:
        raise ReviewError(f"track_orders: orders {orders} must be positive integers")
    t = np.asarray(t_s, float) if t_s is not None else np.full(n, np.nan)
    sp = np.asarray(speed_rpm, float) if speed_rpm is not None else np.full(n, np.nan)
    rev = np.floor((a - a[0]) / (2 * np.pi)).astype(np.int64)
    if np.any(np.diff(rev) < 0):
        raise ReviewError("track_orders: the spin angle must not decrease")
    starts = np.flatnonzero(np.r_[True, np.diff(rev) > 0])
    n_rev = starts.size  # the last revolution may be incomplete: dropped below
    cols = [np.ones(n)]
    for o in orders:
        cols += [np.cos(o * a), np.sin(o * a)]
    B = np.column_stack(cols)  # (n, p)
    p = B.shape[1]
    iu = np.triu_indices(p)
    prod = B[:, iu[0]] * B[:, iu[1]]  # (n, p(p+1)/2)
    per_g = np.add.reduceat(prod, starts, axis=0)
    per_r = np.empty((n_rev, p, y.shape[1]))  # (nr, p, m); a column at a time bounds memory
    for k in range(p):
        per_r[:, k, :] = np.add.reduceat(B[:, k : k + 1] * y, starts, axis=0)
    per_n = np.diff(np.r_[starts, n]).astype(float)
    per_t = np.add.reduceat(t, starts)
    per_s = np.add.reduceat(sp, starts)
    full = n_rev - 1  # complete revolutions (the last one is cut by the end of the record)
    if full < revs_per_window:
        return np.empty(0), np.empty(0), np.empty((0, len(orders), y.shape[1]), complex)

    def win(x):
        c = np.concatenate([np.zeros((1,) + x.shape[1:]), np.cumsum(x[:full], axis=0)])
        w0 = np.arange(0, full - revs_per_window + 1, step_revs)
        return c[w0 + revs_per_window] - c[w0]

    G_u, R, N = win(per_g), win(per_r), win(per_n)
    T, S = win(per_t) / N, win(per_s) / N
    # A window must not span a gap in the samples (data lost to a damaged chunk): its phasor
    # would mix the response on both sides.  A gap just before a window's first sample is fine.
    gap = np.zeros(n)
    if t_s is not None and n > 2:
        dt = np.diff(t)
        step = np.median(dt[dt > 0]) if np.any(dt > 0) else 0.0
        gap[1:] = dt > 1.5 * step
    w0 = np.arange(0, full - revs_per_window + 1, step_revs)
    spans_gap = (win(np.add.reduceat(gap, starts)) - gap[starts[w0]]) > 0
    G = np.empty((G_u.shape[0], p, p))
    G[:, iu[0], iu[1]] = G_u
    G[:, iu[1], iu[0]] = G_u
    ok = (N >= SAMPLES_PER_PERIOD * max(orders) * revs_per_window + p) & ~spans_gap
    coef = np.full(R.shape, np.nan)
    if ok.any():
        coef[ok] = np.linalg.solve(G[ok], R[ok])
    ph = coef[:, 1::2, :] - 1j * coef[:, 2::2, :]
    return T[ok], S[ok], ph[ok]


def order_track(sig: RunSignals, *, orders: Sequence[int] = (1, 2), revs_per_window: int = 4,
                step_revs: int = 1) -> OrderTrack:
    """Order-track every station of ``sig`` (y and z)."""
    cols, keys = [], []
    for s in sig.stations:
        for d, src in (("y", sig.y_m), ("z", sig.z_m)):
            cols.append(src[s])
            keys.append((s, d))
    t, sp, ph = track_orders(sig.angle_rad, np.column_stack(cols), sig.t_s, sig.speed_rpm, orders=orders,
                             revs_per_window=revs_per_window, step_revs=step_revs)
    if t.size == 0:
        raise ReviewError(f"the log has fewer than {revs_per_window + 1} revolutions with "
                          f">= {SAMPLES_PER_PERIOD * max(orders)} samples each: nothing to order-track")
    phasors = {}
    for j, (s, d) in enumerate(keys):
        for i, o in enumerate(orders):
            phasors[(s, d, int(o))] = ph[:, i, j]
    return OrderTrack(t, sp, tuple(int(o) for o in orders), int(revs_per_window), int(step_revs),
                      tuple(sig.stations), phasors)
