"""The paper's analysis paths on a case, side by side.

- impedance coupling: rotor FRF (housings free) + support FRF, eq. 24 general form;
- improved model: rotor FE + equivalent chains (given or fitted);
- full system: rotor FE + the support's structural model, assembled directly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from rotormj.analysis.frf import receptance
from rotormj.analysis.unbalance import UnbalanceResponse, unbalance_forces
from rotormj.case.schema import Case
from rotormj.coupling.lmfbs import couple
from rotormj.coupling.rotor_frf import housing_labels, rotor_housing_frf
from rotormj.errors import CaseError
from rotormj.frf.core import FRF


def interface(case: Case) -> dict[str, str]:
    """Rotor housing DOF -> support DOF, for every bearing and direction."""
    return {f"{b.name}.housing.{d}": f"{b.name}.{d}" for b in case.bearings for d in ("y", "z")}


def coupled_receptance(case: Case, freq_hz: np.ndarray, outputs: Sequence[str], inputs: Sequence[str], *,
                       speed_rad_s: float = 0.0, synchronous: bool = False, support: FRF | None = None, **kw) -> FRF:
    """Receptance of rotor + support by impedance coupling.

    Parameters
    ----------
    support : FRF, optional
        The support's receptance at ``<bearing>.<y|z>`` on ``freq_hz``; default from the
        case's ``[support]`` (any source: FRF data alone suffices).
    outputs, inputs : sequence of str
        Rotor DOF labels; ``<bearing>.housing.<y|z>`` is the support's motion at a bearing.
    **kw : mesh options for the rotor (:func:`rotormj.rotor.assembly.rotor_system`).
    """
    from rotormj.supports.sources import support_frf

    freq_hz = np.asarray(freq_hz, dtype=float)
    if case.support is None and support is None:
        raise CaseError("support", "impedance coupling needs a support: the case has no [support] and none was given")
    h2 = support if support is not None else support_frf(case, freq_hz)
    iface = interface(case)
    # every requested label is a rotor label: stations (``ob.y`` is the journal) or housings
    # (``ob.housing.y`` is the bearing's outer end = the support's ``ob.y``)
    hl = housing_labels(case)
    rows = list(dict.fromkeys(list(outputs) + hl))
    cols = list(dict.fromkeys(list(inputs) + hl))
    h1 = rotor_housing_frf(case, freq_hz, rows, cols, speed_rad_s=speed_rad_s, synchronous=synchronous, **kw)
    return couple(h1, h2, iface, list(outputs), list(inputs))


def coupled_unbalance_response(case: Case, speeds_rad_s: np.ndarray, stations: Sequence[str], **kw) -> UnbalanceResponse:
    """Synchronous unbalance response of rotor + support from the coupled FRFs."""
    speeds = np.asarray(speeds_rad_s, dtype=float)
    in_labels, f = unbalance_forces(case.unbalances)
    outs = [f"{s}.{d}" for s in stations for d in ("y", "z")]
    h = coupled_receptance(case, speeds / (2 * np.pi), outs, in_labels, synchronous=True, **kw).h
    x = np.einsum("foi,i->fo", h, f) * speeds[:, None] ** 2
    return UnbalanceResponse(speeds, tuple(stations), x[:, 0::2].copy(), x[:, 1::2].copy())


def resonance_peaks(freq_hz: np.ndarray, h: np.ndarray, min_prominence_db: float = 3.0) -> list[dict]:
    """Peaks of |h| with their frequency (parabolic interpolation in dB) and magnitude."""
    from scipy.signal import find_peaks

    db = 20 * np.log10(np.abs(h))
    k, _ = find_peaks(db, prominence=min_prominence_db)
    out = []
    for i in k:
        if 0 < i < db.size - 1:
            a, b, c = db[i - 1], db[i], db[i + 1]
            den = a - 2 * b + c
            d = 0.5 * (a - c) / den if den != 0 else 0.0
            f = freq_hz[i] + d * (freq_hz[i + 1] - freq_hz[i - 1]) / 2
        else:
            f = freq_hz[i]
        out.append({"frequency_hz": float(f), "magnitude_m_per_n": float(np.abs(h[i]))})
    return out


@dataclass(frozen=True)
class PathComparison:
    """FRFs at one DOF pair from each available path, on one frequency axis."""

    freq_hz: np.ndarray
    dof: str
    curves: dict  # path name -> complex (nf,)

    def error_db(self, path: str, reference: str) -> np.ndarray:
        return 20 * np.log10(np.abs(self.curves[path]) / np.abs(self.curves[reference]))

    def summary(self, reference: str) -> dict:
        ref_peaks = resonance_peaks(self.freq_hz, self.curves[reference])
        out = {"dof": self.dof, "reference": reference, "paths": {}}
        for name, h in self.curves.items():
            peaks = resonance_peaks(self.freq_hz, h)
            e = self.error_db(name, reference)
            shifts = []
            for p in ref_peaks:
                if peaks:
                    q = min(peaks, key=lambda q: abs(q["frequency_hz"] - p["frequency_hz"]))
                    shifts.append({"reference_hz": p["frequency_hz"], "frequency_hz": q["frequency_hz"],
                                   "shift_pct": 100 * (q["frequency_hz"] / p["frequency_hz"] - 1),
                                   "peak_ratio_db": 20 * np.log10(q["magnitude_m_per_n"] / p["magnitude_m_per_n"])})
            out["paths"][name] = {"peaks": peaks, "max_abs_error_db": float(np.max(np.abs(e))),
                                  "rms_error_db": float(np.sqrt(np.mean(e**2))),
                                  "max_rel_error": float(np.max(np.abs(h - self.curves[reference])) / np.max(np.abs(self.curves[reference]))),
                                  "resonance_shifts": shifts}
        return out
