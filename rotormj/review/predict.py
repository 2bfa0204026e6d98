"""The synchronous prediction for the log's case, beside the tracked 1x response.

With a ``[support]`` the prediction is the product's reference, the coupled FRFs
(`rotormj.coupling.paths.coupled_unbalance_response`); without one, the rotor model on rigid
ground (`rotormj.analysis.unbalance.unbalance_response` on `build_system(case, "rotor")`).
Both are steady-state: on a run-up they differ from the tracked response by the sweep's
transient (small when the ramp is slow against the half-power bandwidth) and by the
simulation's discretisation.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from rotormj.case.schema import Case
from rotormj.review.orders import OrderTrack
from rotormj.review.signals import RPM, ReviewError
from rotormj.arrays import readonly_float as _ro

MAX_PREDICT_SPEEDS = 400


@dataclass(frozen=True)
class Prediction:
    """Predicted 1x phasors at a subset of the tracked windows (``window_index``).

    ``predicted``/``measured``: Mapping (station, direction) -> complex (np,), m.
    ``difference_pct`` = 100 (|measured| - |predicted|) / |predicted|; ``phase_difference_deg`` =
    angle(measured / predicted).
    """

    method: str
    model: str
    window_index: np.ndarray
    speed_rpm: np.ndarray
    predicted: Mapping
    measured: Mapping

    def __post_init__(self):
        object.__setattr__(self, "window_index", np.array(self.window_index, dtype=np.int64))
        self.window_index.setflags(write=False)
        object.__setattr__(self, "speed_rpm", _ro(self.speed_rpm))
        for k in ("predicted", "measured"):
            object.__setattr__(self, k, MappingProxyType({q: _ro(v, complex) for q, v in getattr(self, k).items()}))

    def difference_pct(self, station: str, direction: str) -> np.ndarray:
        p, m = self.predicted[(station, direction)], self.measured[(station, direction)]
        return 100.0 * (np.abs(m) - np.abs(p)) / np.abs(p)

    def phase_difference_deg(self, station: str, direction: str) -> np.ndarray:
        p, m = self.predicted[(station, direction)], self.measured[(station, direction)]
        return np.degrees(np.angle(m / p))

    def to_dict(self) -> dict:
        out = {"method": self.method, "model": self.model, "window_index": self.window_index.tolist(),
               "speed_rpm": self.speed_rpm.tolist(), "stations": {}}
        for (s, d), p in self.predicted.items():
            dp = self.difference_pct(s, d)
            out["stations"].setdefault(s, {})[d] = {
                "amplitude_m": np.abs(p).tolist(), "phase_deg": np.degrees(np.angle(p)).tolist(),
                "measured_amplitude_m": np.abs(self.measured[(s, d)]).tolist(),
                "difference_pct": dp.tolist(), "phase_difference_deg": self.phase_difference_deg(s, d).tolist(),
                "max_abs_difference_pct": float(np.nanmax(np.abs(dp))) if dp.size else None,
                "rms_difference_pct": float(np.sqrt(np.nanmean(dp**2))) if dp.size else None,
            }
        return out


def predict_synchronous(case: Case, track: OrderTrack, stations: Sequence[str] | None = None,
            max_speeds: int = MAX_PREDICT_SPEEDS) -> Prediction:
    """Synchronous prediction at (up to ``max_speeds``) tracked windows for the case's stations.

    Raises
    ------
    ReviewError
        If the case has no unbalance, or none of the tracked stations is a case station.
    """
    if not case.unbalances:
        raise ReviewError("--predict: the case has no [[unbalance]]: nothing to predict")
    known = case.named_positions()
    st = [s for s in (stations or track.stations) if s in known]
    if not st:
        raise ReviewError(f"--predict: none of the tracked stations ({', '.join(track.stations)}) is a station "
                          f"of case {case.name!r} ({', '.join(known)})")
    ok = np.flatnonzero(np.isfinite(track.speed_rpm) & (track.speed_rpm > 0))
    if ok.size == 0:
        raise ReviewError("--predict: no tracked window with a positive speed")
    idx = ok[np.unique(np.round(np.linspace(0, ok.size - 1, min(max_speeds, ok.size))).astype(int))]
    # the models want increasing, distinct speeds: a coast-down or a dwell is neither
    speeds, back = np.unique(track.speed_rpm[idx] * RPM, return_inverse=True)
    if case.support is not None:
        from rotormj.coupling.paths import coupled_unbalance_response

        r = coupled_unbalance_response(case, speeds, st)
        method, model = "coupled FRF (impedance coupling)", "rotor + support"
    else:
        from rotormj.analysis.unbalance import unbalance_response
        from rotormj.models import build_system

        sys_ = build_system(case, "rotor")
        r = unbalance_response(sys_, case.unbalances, speeds, st)
        method, model = "unbalance response", getattr(sys_, "name", "rotor")
    pred, meas = {}, {}
    for s in st:
        y, z = r.at(s)
        pred[(s, "y")], pred[(s, "z")] = y[back], z[back]
        meas[(s, "y")], meas[(s, "z")] = track.get(s, "y")[idx], track.get(s, "z")[idx]
    return Prediction(method, model, idx, track.speed_rpm[idx], pred, meas)
