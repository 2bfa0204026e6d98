"""The rotor's FRF with its bearings' outer ends (housings) free: substructure 1 of the coupling."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from rotormj.analysis.frf import receptance
from rotormj.case.schema import Case
from rotormj.errors import DOFError
from rotormj.frf.core import FRF
from rotormj.rotor.assembly import rotor_system


def housing_labels(case: Case) -> list[str]:
    """``<bearing>.housing.y``, ``<bearing>.housing.z`` for every bearing, bearing by bearing."""
    return [f"{b.name}.housing.{d}" for b in case.bearings for d in ("y", "z")]


def rotor_housing_frf(case: Case, freq_hz: np.ndarray, outputs: Sequence[str], inputs: Sequence[str], *,
                      speed_rad_s: float = 0.0, synchronous: bool = False, **kw) -> FRF:
    """Receptance of the free rotor with its bearings, the housings being the free outer ends.

    The housing is massless: a force f on it passes through the bearing to the journal, so

        H[h, x] = H_ff[j, x],  H[x, h] = H_ff[x, j],  H[h, h'] = H_ff[j, j'] + delta (K_b + j w C_b)^-1

    with H_ff the free-free rotor (no bearings) and j the journal of bearing b.  This is exact
    and avoids massless DOFs in the mass matrix.  The free-free rotor is singular at 0 Hz.
    Bearings with coefficient tables are taken at ``speed_rad_s``, or (``synchronous``) at
    each line's frequency.

    Parameters
    ----------
    outputs, inputs : sequence of str
        Rotor DOF labels and/or housing labels ``<bearing>.housing.<y|z>``.
    speed_rad_s, synchronous : see :func:`rotormj.analysis.frf.receptance`.
    **kw : passed to :func:`rotormj.rotor.assembly.rotor_system` (mesh density, shear...).
    """
    freq_hz = np.asarray(freq_hz, dtype=float)
    if freq_hz[0] <= 0:
        raise DOFError("rotor_housing_frf: the free rotor is singular at 0 Hz; start the frequency axis above 0")
    free = rotor_system(case, bearings=False, **kw)
    bear = {b.name: b for b in case.bearings}

    def shaft_label(lab: str) -> str:
        parts = lab.split(".")
        if len(parts) == 3 and parts[1] == "housing":
            if parts[0] not in bear or parts[2] not in ("y", "z"):
                raise DOFError(f"unknown housing DOF {lab!r}; available: {', '.join(housing_labels(case))}")
            return f"{parts[0]}.{parts[2]}"
        return lab

    so = [shaft_label(x) for x in outputs]
    si = [shaft_label(x) for x in inputs]
    uo, ui = list(dict.fromkeys(so)), list(dict.fromkeys(si))   # a housing and its journal share a shaft row
    ff = receptance(free, freq_hz, uo, ui, speed_rad_s=speed_rad_s, synchronous=synchronous, method="direct")
    h = ff.h[:, [uo.index(x) for x in so]][:, :, [ui.index(x) for x in si]]
    jw = 2j * np.pi * freq_hz
    for a, lo in enumerate(outputs):
        for c, li in enumerate(inputs):
            po, pi = lo.split("."), li.split(".")
            if len(po) == 3 and po[1] == "housing" and len(pi) == 3 and pi[1] == "housing" and po[0] == pi[0]:
                b = bear[po[0]]
                # the bearing's coefficients at the spin speed: fixed, or the line's own frequency
                kk, cc = b.coefficients_at(2 * np.pi * freq_hz if synchronous else np.full(freq_hz.size, speed_rad_s))
                kb = kk + jw[:, None, None] * cc
                flex = np.linalg.inv(kb)  # (nf, 2, 2)
                h[:, a, c] += flex[:, "yz".index(po[2]), "yz".index(pi[2])]
    meta = dict(ff.meta)
    meta["system"] = f"{case.name} rotor (housings free)"
    return FRF(freq_hz, h, tuple(outputs), tuple(inputs), meta=meta)
