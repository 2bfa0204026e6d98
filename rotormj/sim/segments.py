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


def case_top_speed_rpm(case) -> float:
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

    top = top_rpm or case_top_speed_rpm(case)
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
                    n_min: int = 6, n_max: int = 40, elements_per_shaft: int = 80,
                    shear: bool | None = None, best_effort: bool = False) -> tuple[int, float]:
    """Smallest segment count for which every mode below 1.5x the top speed (at rest and at
    the top speed) is within ``tol`` of the FE model: Timoshenko when the MuJoCo shaft carries
    shear (the default), else the FE model without shear.  Returns (N, worst error).

    The search is bounded by ``n_max`` (40: the serial chain's dense mass matrix makes each
    step cost grow fast with N).  If no N meets ``tol``, raises, or with ``best_effort``
    returns the N with the smallest worst error.
    """
    from rotormj.errors import CaseError

    shear = case.simulation.shear if shear is None else bool(shear)
    refs = reference_modes(case, chains, top_speed_rpm, shear=shear, elements_per_shaft=elements_per_shaft)
    best = (n_min, np.inf)
    for n in range(n_min, n_max + 1):
        try:
            m = build_spec(case, n, chains=chains, unbalance=False, visual=False, shear=shear).compile()
        except CaseError as e:
            if e.path == "simulation.segments":  # too few segments to centre every disk and bearing
                continue
            raise
        except Exception:
            continue
        worst = mode_errors(m, refs)
        if worst <= tol:
            return n, worst
        if worst < best[1]:
            best = (n, worst)
    if best_effort:
        return best
    f_lim = 1.5 * (top_speed_rpm or case_top_speed_rpm(case)) / 60
    raise RotormjError(f"choose_segments: no N from {n_min} to {n_max} has every mode below {f_lim:.1f} Hz within "
                       f"{tol:.2%} of the FE model; best N = {best[0]} (worst {best[1]:.2%})")


def segment_choice(case, chains=None, tol: float = CHOICE_TOL) -> tuple[int, str]:
    """The automatic segment count and why: (N, one-line reason for the user).

    The smallest N (6..40) whose modes below 1.5x the top speed, at rest and at that speed,
    are within ``tol`` of the FE model (Timoshenko unless ``[simulation] shear = false``); if
    none is, the best N found, said so.
    """
    from rotormj.mjcf.generator import check_shaft_damping

    check_shaft_damping(case)
    top = case_top_speed_rpm(case)
    n, worst = choose_segments(case, chains, tol=tol, best_effort=True)
    fe = "Timoshenko FE model" if case.simulation.shear else "FE model without shear"
    what = f"modes below {1.5 * top / 60:.0f} Hz (1.5x the top speed {top:.0f} rpm), at rest and at speed,"
    if worst <= tol:
        return n, f"{n} segments (automatic): the fewest with every one of the {what} within {tol:.1%} of the {fe} (worst {worst:.2%})"
    if not np.isfinite(worst):
        return DEFAULT_SEGMENTS, (f"{DEFAULT_SEGMENTS} segments (fallback): no N from 6 to 40 reproduces the {what}; "
                                  "set [simulation] segments")
    return n, (f"{n} segments (automatic, best effort): no N from 6 to 40 has all {what} within {tol:.1%} of the "
               f"{fe}; this one is the closest (worst {worst:.2%})")


def default_segments(case, chains=None) -> int:
    """``[simulation] segments`` if given, else :func:`segment_choice`."""
    if case.simulation.segments:
        return int(case.simulation.segments)
    return segment_choice(case, chains)[0]


def resolve_segments(case, segments: int | None = None, chains=None) -> int:
    """``segments`` if given, else :func:`default_segments`."""
    return int(segments) if segments else default_segments(case, chains)
