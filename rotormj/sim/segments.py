"""The default segment count of the MuJoCo shaft, chosen against the FE model.

This sits above both :mod:`rotormj.mjcf.generator` (which builds a model for a given N) and
:mod:`rotormj.sim.linearize` (which linearises it), so the layers read one way:
``mjcf`` <- ``sim.linearize`` <- ``sim.segments``.
"""

from __future__ import annotations

import numpy as np

from rotormj.errors import RotormjError
from rotormj.mjcf.generator import DEFAULT_SEGMENTS, build_spec
from rotormj.sim.linearize import linearize

# The automatic choice asks for 0.2 % so that the linearised model at the chosen N is within
# the 0.3 % of issue 11 against a finer FE mesh with margin (FE mesh at 80 elements: its own
# error on these modes is < 0.01 %).
CHOICE_TOL = 2e-3


def top_speed_rpm(case) -> float:
    """The speed the model must cover: max of [runup] stop_rpm and the rated speed (rpm)."""
    return float(max(case.runup.stop_rpm, case.rated_speed_rpm))


def reference_modes(case, chains=None, top_rpm: float | None = None, *, shear: bool | None = None,
                    elements_per_shaft: int = 80) -> dict:
    """FE natural frequencies (Hz) below 1.5x the top speed, at rest and at the top speed.

    The FE model carries shear exactly when the MuJoCo model does (``[simulation] shear``).
    Returns {speed_rad_s: frequencies}.
    """
    from rotormj.analysis.modal import modal_analysis
    from rotormj.sim.reference import fe_system

    top = top_rpm or top_speed_rpm(case)
    f_lim = 1.5 * top / 60
    fe = fe_system(case, chains, shear=shear, elements_per_shaft=elements_per_shaft)
    out = {}
    for w in (0.0, top * np.pi / 30):
        f = modal_analysis(fe, w).frequency_hz
        out[w] = f[f < f_lim]
    return out


def mode_errors(model, refs: dict) -> float:
    """Largest relative error of the linearised model's frequencies against ``refs``
    (:func:`reference_modes`), modes paired in order (inf if the model has fewer)."""
    worst = 0.0
    for w, fr in refs.items():
        f = linearize(model, w).frequencies_hz()
        if f.size < fr.size:
            return np.inf
        if fr.size:
            worst = max(worst, float(np.max(np.abs(f[:fr.size] / fr - 1))))
    return worst


def choose_segments(case, chains=None, top_speed_rpm: float | None = None, tol: float = CHOICE_TOL,
                    n_min: int = 6, n_max: int = 80, elements_per_shaft: int = 80,
                    shear: bool | None = None) -> tuple[int, float]:
    """Smallest segment count for which every mode below 1.5x the top speed (at rest and at
    the top speed) is within ``tol`` of the FE model: Timoshenko when the MuJoCo shaft carries
    shear (the default), else the FE model without shear.  Returns (N, worst error)."""
    shear = case.simulation.shear if shear is None else bool(shear)
    refs = reference_modes(case, chains, top_speed_rpm, shear=shear, elements_per_shaft=elements_per_shaft)
    for n in range(n_min, n_max + 1):
        try:
            m = build_spec(case, n, chains=chains, unbalance=False, visual=False, shear=shear).compile()
        except Exception:
            continue
        worst = mode_errors(m, refs)
        if worst <= tol:
            return n, worst
    raise RotormjError(f"choose_segments: no N up to {n_max} meets {tol:.2%}")


def default_segments(case, chains=None) -> int:
    """``[simulation] segments`` if given, else :func:`choose_segments` (falling back to
    :data:`rotormj.mjcf.generator.DEFAULT_SEGMENTS` if no N meets the tolerance)."""
    if case.simulation.segments:
        return int(case.simulation.segments)
    try:
        return choose_segments(case, chains)[0]
    except RotormjError:
        return DEFAULT_SEGMENTS


def resolve_segments(case, segments: int | None = None, chains=None) -> int:
    """``segments`` if given, else :func:`default_segments`."""
    return int(segments) if segments else default_segments(case, chains)
