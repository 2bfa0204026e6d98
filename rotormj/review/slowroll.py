"""Slow-roll compensation: subtract the 1x (and 2x) vectors measured at slow roll.

At slow roll the dynamic response is negligible and what the probes see at 1x and 2x is
runout (mechanical and electrical, fixed on the shaft, so a constant phasor against the
keyphasor at every speed).  The compensation vector of each station, direction and order is
the mean of the tracked phasors in the slow-roll band; it is subtracted from every window.

The band is given (``from_rpm``, ``to_rpm``) or found automatically: the lowest speeds of the
run, up to the smallest of twice the lowest speed, the lowest speed plus 5 % of the speed range,
and 15 % of the top speed (at least the 5 slowest windows).  The run must reach below 25 % of
its top speed for that; otherwise the band has to be given.  What the band still holds of the
dynamic response is subtracted with the runout: for a single mode it is r^2 / (1 - r^2) of
U/m at r = N / N_c (0.4 % of the response at the critical for r = 0.1, zeta = 0.05).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from rotormj.review.orders import OrderTrack
from rotormj.review.signals import ReviewError

AUTO_MAX_START = 0.25   # the run's lowest speed, fraction of its top speed
MIN_WINDOWS = 5


@dataclass(frozen=True)
class SlowRollCompensation:
    """The slow-roll band and the vectors subtracted, (station, direction, order) -> complex, m."""

    from_rpm: float
    to_rpm: float
    auto: bool
    windows: int
    orders: tuple
    vectors: Mapping

    def __post_init__(self):
        object.__setattr__(self, "vectors", MappingProxyType(dict(self.vectors)))

    def to_dict(self) -> dict:
        st: dict = {}
        for (s, d, o), v in self.vectors.items():
            st.setdefault(s, {}).setdefault(d, {})[f"{o}x"] = {
                "amplitude_m": abs(v), "phase_deg": float(np.degrees(np.angle(v))), "re_m": v.real, "im_m": v.imag}
        return {"from_rpm": self.from_rpm, "to_rpm": self.to_rpm, "auto": self.auto, "windows": self.windows,
                "orders": list(self.orders), "vectors": st}


def auto_band(speed_rpm: np.ndarray) -> tuple[float, float]:
    """The automatic slow-roll band of a run (module docstring)."""
    sp = np.asarray(speed_rpm, float)
    sp = sp[np.isfinite(sp)]
    if sp.size < MIN_WINDOWS:
        raise ReviewError("slow roll: too few tracked windows")
    lo, top = float(sp.min()), float(sp.max())
    if lo > AUTO_MAX_START * top:
        raise ReviewError(f"slow roll: the run's lowest speed {lo:.0f} rpm is above {AUTO_MAX_START:.0%} of its top "
                          f"speed {top:.0f} rpm, so no slow-roll band can be found: give one (--slow-roll-rpm LO HI)")
    hi = min(2 * lo, lo + 0.05 * (top - lo), 0.15 * top)
    hi = max(hi, float(np.sort(sp)[MIN_WINDOWS - 1]))
    return lo, hi


def compensate_slow_roll(track: OrderTrack, from_rpm: float | None = None, to_rpm: float | None = None,
                         orders: Sequence[int] = (1, 2)) -> tuple[OrderTrack, SlowRollCompensation]:
    """The track with the slow-roll vectors subtracted, and what was subtracted.

    Without ``from_rpm``/``to_rpm`` the band is found automatically (`auto_band`).

    Raises
    ------
    ReviewError
        If the band holds fewer than 5 tracked windows, or an order is not tracked.
    """
    auto = from_rpm is None and to_rpm is None
    if auto:
        from_rpm, to_rpm = auto_band(track.speed_rpm)
    elif from_rpm is None or to_rpm is None or not from_rpm < to_rpm:
        raise ReviewError(f"slow roll: band {from_rpm}-{to_rpm} rpm: expected from_rpm < to_rpm")
    orders = tuple(int(o) for o in orders if int(o) in track.orders)
    if not orders:
        raise ReviewError(f"slow roll: none of the orders is tracked (tracked: {track.orders})")
    sel = (track.speed_rpm >= from_rpm) & (track.speed_rpm <= to_rpm)
    n = int(np.count_nonzero(sel))
    if n < MIN_WINDOWS:
        raise ReviewError(f"slow roll: {n} tracked window(s) between {from_rpm:.0f} and {to_rpm:.0f} rpm (the run "
                          f"covers {np.nanmin(track.speed_rpm):.0f}-{np.nanmax(track.speed_rpm):.0f} rpm); "
                          f"at least {MIN_WINDOWS} are needed")
    vectors, phasors = {}, {}
    for key, x in track.phasors.items():
        s, d, o = key
        if o in orders:
            v = complex(np.mean(x[sel]))
            vectors[key] = v
            phasors[key] = x - v
        else:
            phasors[key] = x
    out = OrderTrack(track.t_s, track.speed_rpm, track.orders, track.revs_per_window, track.step_revs,
                     track.stations, phasors)
    return out, SlowRollCompensation(float(from_rpm), float(to_rpm), auto, n, orders, vectors)
