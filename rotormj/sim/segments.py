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

# The orbit bar (issue 11: steady 1x within 1 % in amplitude and 1 degree in phase of the
# coupled FRFs, at speeds down to 3 % from a critical).  Near a mode of damping ratio zeta, at
# a speed ratio r = Omega / omega with delta = 1 - r^2, a relative error e of the natural
# frequency (from the inertia, -2 e on the mass) moves the 1x amplitude by
# e * 2 r^2 delta / (delta^2 + 4 zeta^2 r^2) and its phase by e * 4 zeta r^3 / (delta^2 +
# 4 zeta^2 r^2) rad (single-mode response 1 / (k - m (1 - 2 e) Omega^2 + j c Omega)).  The same
# error from the stiffness moves the amplitude 1 / r^2 times more off resonance; the margin
# below (half the bar) and the cap CHOICE_TOL keep that inside the full bar too (r >= 0.71:
# at most 2x; below, 2 CHOICE_TOL / delta <= 0.8 %).
# Half the bar goes to the natural frequencies (ORBIT_AMPLITUDE, ORBIT_PHASE_RAD), the rest is
# left to mode shapes, the time run and the reference.  A mode sees the closest speed of the
# run, but no closer than ORBIT_DETUNING (orbits are asked for 3 % from a critical; at the
# critical itself the amplitude is insensitive to first order and the phase bound, zeta-wide,
# applies).  So on a 1.6 %-damped mode inside the speed range the frequency must be within
# 0.019 %, on a 5 % mode 0.057 %; a mode at 1.5x the top speed (detuning 33 %) gets 0.2 %.
ORBIT_AMPLITUDE = 0.005
ORBIT_PHASE_RAD = np.radians(0.5)
ORBIT_DETUNING = 0.03


def orbit_tolerance(freq_hz, zeta, top_speed_rpm: float, tol: float = CHOICE_TOL) -> np.ndarray:
    """Relative natural-frequency error allowed on each mode so that the steady 1x meets the
    orbit bar at every speed from 0 to ``top_speed_rpm`` no closer than 3 % to a critical
    (module constants ORBIT_*), capped at ``tol``.

    Parameters
    ----------
    freq_hz, zeta : array_like, shape (n,)
        Natural frequencies (Hz) and damping ratios of the reference modes.
    """
    f = np.asarray(freq_hz, float)
    z = np.abs(np.asarray(zeta, float))
    top_hz = top_speed_rpm / 60.0
    # every speed ratio the run reaches, up to 3 % short of the mode: the amplitude bound is
    # tightest at delta ~ 2 zeta r, which for zeta > 1.5 % lies below the 3 % detuning
    r_max = np.minimum(np.where(f > top_hz, top_hz / np.maximum(f, 1e-300), 1.0), 1.0 - ORBIT_DETUNING)
    r = r_max[:, None] * np.linspace(0.05, 1.0, 200)[None, :]
    zz = z[:, None]
    delta = 1.0 - r * r
    den = delta ** 2 + 4 * (zz * r) ** 2
    e_amp = np.min(ORBIT_AMPLITUDE * den / (2 * delta * r * r), axis=1)
    e_phase = np.min(ORBIT_PHASE_RAD * den / np.maximum(4 * zz * r ** 3, 1e-300), axis=1)
    return np.minimum(tol, np.minimum(e_amp, e_phase))


def case_top_speed_rpm(case) -> float:
    """The speed the model must cover: max of [runup] stop_rpm and the rated speed (rpm)."""
    return float(max(case.runup.stop_rpm, case.rated_speed_rpm))


def reference_poles(case, chains=None, top_rpm: float | None = None, *, shear: bool | None = None,
                    elements_per_shaft: int = 80) -> dict:
    """FE natural frequencies (Hz) and damping ratios of the modes below 1.5x the top speed, at
    rest and at the top speed: {speed_rad_s: (frequencies, damping ratios)}.

    The FE model carries shear exactly when the MuJoCo model does (``[simulation] shear``).
    """
    from rotormj.analysis.modal import modal_analysis
    from rotormj.sim.reference import fe_system

    top = top_rpm or case_top_speed_rpm(case)
    f_lim = 1.5 * top / 60
    fe = fe_system(case, chains, shear=shear, elements_per_shaft=elements_per_shaft)
    out = {}
    for w in (0.0, top * np.pi / 30):
        ma = modal_analysis(fe, w)
        k = (ma.frequency_hz < f_lim) & (ma.damping_ratio < MAX_ZETA)
        out[w] = (ma.frequency_hz[k], ma.damping_ratio[k])
    return out


def reference_modes(case, chains=None, top_rpm: float | None = None, *, shear: bool | None = None,
                    elements_per_shaft: int = 80) -> dict:
    """FE natural frequencies (Hz) below 1.5x the top speed, at rest and at the top speed
    (:func:`reference_poles` without the damping).  Returns {speed_rad_s: frequencies}."""
    return {w: f for w, (f, _) in reference_poles(case, chains, top_rpm, shear=shear,
                                                   elements_per_shaft=elements_per_shaft).items()}


# Modes damped beyond this have no resonance to reproduce (and an ill-defined frequency): left
# out of the comparison on both sides (the cross-coupled Table 4 case has an 11.6 Hz root with
# zeta 0.989 at 6000 rpm, which paired in order shifted every comparison by one mode).
MAX_ZETA = 0.5


def _paired_frequencies(model, w: float, fr: np.ndarray) -> np.ndarray | None:
    """The linearised model's natural frequencies (Hz) paired with ``fr``: the assignment of
    least total relative distance between eigenvalues (lightly damped roots only); None if the
    model has fewer."""
    from scipy.optimize import linear_sum_assignment

    lam = linearize(model, w).eigenvalues()
    lam = lam[lam.imag > 2 * np.pi * 1e-3]
    lam = lam[-lam.real / np.abs(lam) < 0.9]  # generous: a reference mode near MAX_ZETA still finds its partner
    f = np.sort(lam.imag) / (2 * np.pi)
    if f.size < fr.size:
        return None
    if not fr.size:
        return f[:0]
    # relative distance in frequency; a band around each reference is enough, but the full
    # assignment is cheap (a few dozen modes)
    cost = np.abs(f[None, :] / fr[:, None] - 1)
    rows, cols = linear_sum_assignment(cost)
    out = np.empty(fr.size)
    out[rows] = f[cols]
    return out


def mode_errors(model, refs: dict, tolerances: dict | None = None, stop_above: float = np.inf) -> float:
    """Largest relative error of the linearised model's natural frequencies against ``refs``
    (:func:`reference_modes`), each reference mode paired with one model mode (least total
    distance; in order when both lists are close, so a wrong forward/backward split shows);
    inf if the model has fewer.  With ``tolerances`` ({speed: per-mode tolerance}) the largest
    error / tolerance instead.  Stops (returning what it has) once the worst exceeds
    ``stop_above``."""
    worst = 0.0
    for w, fr in refs.items():
        f = _paired_frequencies(model, w, np.asarray(fr, float))
        if f is None:
            return np.inf
        if fr.size:
            e = np.abs(f / fr - 1)
            if tolerances is not None:
                e = e / tolerances[w]
            worst = max(worst, float(np.max(e)))
            if worst > stop_above:
                break
    return worst


def choose_segments(case, chains=None, top_speed_rpm: float | None = None, tol: float = CHOICE_TOL,
                    n_min: int = 6, n_max: int = 40, elements_per_shaft: int = 80,
                    shear: bool | None = None, best_effort: bool = False, orbit: bool = True) -> tuple[int, float]:
    """Smallest segment count for which every mode below 1.5x the top speed (at rest and at
    the top speed) is within its tolerance of the FE model: Timoshenko when the MuJoCo shaft
    carries shear (the default), else the FE model without shear.  The tolerance is ``tol``,
    and with ``orbit`` (default) tighter on lightly damped modes inside the speed range,
    :func:`orbit_tolerance` (so that steady 1x orbits meet 1 % / 1 degree of the FE model).
    Returns (N, worst error / tolerance): <= 1 when met.

    The search is bounded by ``n_max`` (40: the serial chain's dense mass matrix makes each
    step cost grow fast with N).  If no N meets the tolerances, raises, or with
    ``best_effort`` returns the N with the smallest worst ratio.
    """
    from rotormj.errors import CaseError

    shear = case.simulation.shear if shear is None else bool(shear)
    top = top_speed_rpm or case_top_speed_rpm(case)
    poles = reference_poles(case, chains, top, shear=shear, elements_per_shaft=elements_per_shaft)
    refs = {w: f for w, (f, _) in poles.items()}
    tols = {w: (orbit_tolerance(f, z, top, tol) if orbit else np.full(f.size, tol)) for w, (f, z) in poles.items()}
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
        # a count that fails and cannot be the best need not be linearised at every speed
        worst = mode_errors(m, refs, tols, stop_above=max(1.0, best[1]))
        if worst <= 1.0:
            return n, worst
        if worst < best[1]:
            best = (n, worst)
    if best_effort:
        return best
    f_lim = 1.5 * top / 60
    raise RotormjError(f"choose_segments: no N from {n_min} to {n_max} has every mode below {f_lim:.1f} Hz within "
                       f"its tolerance of the FE model; best N = {best[0]} ({best[1]:.2f}x the tolerance)")


def segment_choice(case, chains=None, tol: float = CHOICE_TOL) -> tuple[int, str]:
    """The automatic segment count and why: (N, one-line reason for the user).

    The smallest N (6..40) whose modes below 1.5x the top speed, at rest and at that speed,
    are within their tolerance of the FE model (Timoshenko unless ``[simulation] shear =
    false``): ``tol``, tighter on lightly damped modes inside the speed range
    (:func:`orbit_tolerance`); if none is, the best N found, said so.
    """
    from rotormj.mjcf.generator import check_shaft_damping

    check_shaft_damping(case)
    top = case_top_speed_rpm(case)
    n, worst = choose_segments(case, chains, tol=tol, best_effort=True)
    fe = "Timoshenko FE model" if case.simulation.shear else "FE model without shear"
    what = f"modes below {1.5 * top / 60:.0f} Hz (1.5x the top speed {top:.0f} rpm), at rest and at speed,"
    bar = (f"within {tol:.1%} of the {fe}, tighter on lightly damped modes in the speed range (steady 1x within "
           f"{2 * ORBIT_AMPLITUDE:.0%} / {2 * np.degrees(ORBIT_PHASE_RAD):.0f} deg from {ORBIT_DETUNING:.0%} off a critical)")
    if worst <= 1.0:
        return n, f"{n} segments (automatic): the fewest with every one of the {what} {bar} (worst {worst:.2f}x its tolerance)"
    if not np.isfinite(worst):
        return DEFAULT_SEGMENTS, (f"{DEFAULT_SEGMENTS} segments (fallback): no N from 6 to 40 reproduces the {what}; "
                                  "set [simulation] segments")
    return n, (f"{n} segments (automatic, best effort): no N from 6 to 40 has all {what} {bar}; "
               f"this one is the closest ({worst:.2f}x the tolerance)")


def default_segments(case, chains=None) -> int:
    """``[simulation] segments`` if given, else :func:`segment_choice`."""
    if case.simulation.segments:
        return int(case.simulation.segments)
    return segment_choice(case, chains)[0]


def resolve_segments(case, segments: int | None = None, chains=None) -> int:
    """``segments`` if given, else :func:`default_segments`."""
    return int(segments) if segments else default_segments(case, chains)
