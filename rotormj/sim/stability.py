"""Stability in the time domain: free responses at a fixed speed, their growth rates, and the
diagnosis of a run that grows without bound.

A free response starts from a lateral displacement of the whole rotor (the root slides) at a
fixed spin speed, without unbalance.  After the better-damped modes have died out the
least-damped mode dominates and the orbit radius varies as ``exp(sigma t)``: ``sigma < 0``
below the onset of instability, ``> 0`` above it.  The FE model's onset is where the
least-damped mode's damping ratio crosses zero (:func:`rotormj.analysis.stability.stability`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotormj.arrays import readonly as _ro
from rotormj.errors import SimulationError

RPM = np.pi / 30


@dataclass(frozen=True)
class GrowthFit:
    """Exponential fit r ~ exp(sigma t) of an orbit radius envelope.

    Attributes
    ----------
    sigma_1_per_s : float
        Growth rate (1/s), -zeta w_n of the dominant mode; > 0 grows.
    t0_s, t1_s : float
        The fitted time span.
    residual : float
        RMS of the log-envelope residual (how exponential the envelope is).
    """

    sigma_1_per_s: float
    t0_s: float
    t1_s: float
    residual: float


def growth_rate(t_s: np.ndarray, radius_m: np.ndarray, window_s: float | None = None, skip_fraction: float = 0.3) -> GrowthFit:
    """Growth rate of an envelope: least squares on the log of the largest radius per window.

    Parameters
    ----------
    t_s, radius_m : ndarray (n,)
        Time and orbit radius sqrt(y^2 + z^2) (m) at a station.
    window_s : float, optional
        Window of the envelope maxima; default 1/40 of the span (at least 5 samples).  It
        should hold at least a whirl period, so that the maxima of an elliptic orbit are alike.
    skip_fraction : float
        Leading part of the record ignored (transients of the better-damped modes).
    """
    t = np.asarray(t_s, float)
    r = np.asarray(radius_m, float)
    if t.size < 20 or t.size != r.size:
        raise SimulationError(f"growth_rate: need at least 20 samples of equal length, got {t.size} and {r.size}")
    k0 = int(skip_fraction * t.size)
    t, r = t[k0:], r[k0:]
    span = t[-1] - t[0]
    w = window_s or span / 40
    nwin = max(int(span / w), 4)
    edges = np.linspace(t[0], t[-1], nwin + 1)
    idx = np.clip(np.searchsorted(t, edges), 0, t.size)
    tc, lr = [], []
    for a, b in zip(idx[:-1], idx[1:]):
        if b - a >= 2:
            j = a + int(np.argmax(r[a:b]))
            if r[j] > 0:
                tc.append(t[j])
                lr.append(np.log(r[j]))
    tc, lr = np.array(tc), np.array(lr)
    if tc.size < 3:
        raise SimulationError("growth_rate: too few envelope points; give a longer record")
    p = np.polyfit(tc, lr, 1)
    res = float(np.sqrt(np.mean((np.polyval(p, tc) - lr) ** 2)))
    return GrowthFit(float(p[0]), float(tc[0]), float(tc[-1]), res)


@dataclass(frozen=True)
class FreeResponse:
    """Free response at a fixed speed: the orbit of one station and its growth rate."""

    speed_rad_s: float
    station: str
    t_s: np.ndarray
    y_m: np.ndarray
    z_m: np.ndarray
    growth: GrowthFit
    timestep_s: float
    segments: int


def free_response(case, speed_rpm: float, duration_s: float, *, displacement_m: float = 1e-5, station: str | None = None,
                  segments: int | None = None, timestep_s: float | None = None, chains=None,
                  record_rate_hz: float = 5000.0, skip_fraction: float = 0.3) -> FreeResponse:
    """Simulate the balanced rotor at ``speed_rpm`` from a lateral offset ``displacement_m`` of
    the whole shaft (the root slide ``root_y``) and fit the growth rate at ``station`` (default:
    the first disk, else the first bearing)."""
    from rotormj.mjcf.generator import build_spec, resolve_chains
    from rotormj.sim.profile import SpeedProfile
    from rotormj.sim.runup import run_profile

    chains = resolve_chains(case, chains)
    st = station or (case.disks[0].name if case.disks else case.bearings[0].name)
    model = build_spec(case, segments, chains=chains, unbalance=False, visual=False).compile()
    res = run_profile(case, SpeedProfile.dwell(speed_rpm, duration_s), segments=segments, timestep_s=timestep_s,
                      record_rate_hz=record_rate_hz, chains=chains, model=model, initial_qpos={"root_y": displacement_m})
    y, z = res[f"{st}.y"], res[f"{st}.z"]
    g = growth_rate(res.t_s, np.hypot(y, z), skip_fraction=skip_fraction)
    return FreeResponse(speed_rpm * RPM, st, res.t_s, _ro(y), _ro(z), g, res.timestep_s, res.segments)


def onset_from_growth(speeds_rad_s, sigmas_1_per_s) -> float:
    """Speed (rad/s) where the growth rate crosses zero: linear least squares through the
    points (the growth rate is smooth in speed near the onset)."""
    w = np.asarray(speeds_rad_s, float)
    s = np.asarray(sigmas_1_per_s, float)
    if w.size < 2 or not (np.any(s < 0) and np.any(s > 0)):
        raise SimulationError("onset_from_growth: need growth rates of both signs (speeds below and above the onset)")
    p = np.polyfit(w, s, 1 if w.size < 4 else 2)
    roots = np.roots(p)
    roots = roots[np.isreal(roots)].real
    roots = roots[(roots >= w.min()) & (roots <= w.max())]
    if roots.size == 0:
        raise SimulationError("onset_from_growth: the fitted growth rate does not cross zero inside the speeds given")
    return float(roots[0])


def fe_onset(case, chains, lo_rad_s: float, hi_rad_s: float, n_grid: int = 13):
    """The FE model's onset of instability between two speeds (StabilityResult), on the
    reference the simulator is checked against (:func:`rotormj.sim.reference.fe_system`)."""
    from rotormj.analysis.stability import stability
    from rotormj.sim.reference import fe_system

    fe = fe_system(case, chains)
    rng = fe.speed_range_rad_s()
    if rng is not None:
        lo, hi = max(lo_rad_s, rng[0]), min(hi_rad_s, rng[1])
    else:
        lo, hi = lo_rad_s, hi_rad_s
    return stability(fe, np.linspace(lo, max(hi, lo + 1e-6), n_grid), n_modes=10, xtol_rad_s=1e-3)


def diagnose_growth(case, chains, t_s, radius_m, speed_rpm: float, lo_rpm: float, hi_rpm: float) -> str:
    """A message for a run whose vibration grew until it had to stop: the growth rate over the
    last samples, the speed, and the FE model's onset of instability (if any in the range)."""
    parts = []
    try:
        g = growth_rate(t_s, radius_m, skip_fraction=0.0)
        parts.append(f"the lateral vibration grew at {g.sigma_1_per_s:.3g} 1/s (x e every {1 / g.sigma_1_per_s:.3g} s) "
                     f"over {g.t1_s - g.t0_s:.3g} s" if g.sigma_1_per_s > 0 else
                     f"no steady exponential growth in the last {g.t1_s - g.t0_s:.3g} s (fitted rate {g.sigma_1_per_s:.3g} 1/s)")
    except SimulationError:
        parts.append("too few samples to fit a growth rate")
    try:
        st = fe_onset(case, chains, min(lo_rpm, hi_rpm) * RPM, max(lo_rpm, hi_rpm) * RPM)
        if st.unstable_at_start:
            parts.append(f"the FE model is already unstable at {min(lo_rpm, hi_rpm):.0f} rpm "
                         f"(damping ratio {st.min_damping_ratio[0]:.3g})")
        elif st.onset_speed_rad_s is not None:
            parts.append(f"the FE model's onset of instability is {st.onset_speed_rpm:.1f} rpm "
                         f"({st.onset_whirl} whirl at {st.onset_frequency_hz:.4g} Hz): self-excited vibration, "
                         "not a numerical problem")
        else:
            parts.append(f"the FE model is stable from {min(lo_rpm, hi_rpm):.0f} to {max(lo_rpm, hi_rpm):.0f} rpm "
                         "(least damping ratio {:.3g}): likely numerical; use a smaller timestep_s".format(float(np.min(st.min_damping_ratio))))
    except Exception as e:  # the diagnosis must never hide the original stop
        parts.append(f"FE stability check unavailable ({type(e).__name__}: {e})")
    return f"at {speed_rpm:.1f} rpm " + "; ".join(parts)
