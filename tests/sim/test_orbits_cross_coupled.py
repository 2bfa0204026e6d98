"""Orbits with cross-coupled, speed-dependent bearings against the coupled FRFs (issue 11).

Reference: the product's ``couple`` path (impedance coupling of the rotor FE, housings free,
with the support's FRF), the bearings' table coefficients taken at each speed; the support is
given as chains (Table 4 with dampers c_i = 3e-4 k_i), for which the improved model is exact.
The rotor FE has the same shear setting as the MuJoCo shaft (``[simulation] shear``, default on:
Timoshenko).

Case: :func:`rotormj.sim.cases.table4_cross_coupled_case` (illustrative fluid-film-like tables,
k_yz = -k_zy up to 1e8 N/m, direct damping 6.4-8e5 N s/m).  Coupled criticals at the impeller
(Timoshenko, 60 elements, parabolic peaks on a 2 rpm grid): y 5353 rpm (5.3 %), z 6007 rpm
(1.6 %, the least damped).

Budget for 1 % / 1 degree in the dwells: the model's own linearisation against the coupled FRF
at these speeds (impeller and in-board bearing; rotormj.sim.linearize.unbalance_phasors against
coupled_unbalance_response), measured: 24 segments within 0.62 % / 0.14 degrees, 20 segments
1.58 % at 5850 rpm (z: near the 1.6 % mode the amplitude moves ~25 % per 1 % of frequency).
Hence 24 segments for the dwells.  The dwell's start transient decays with the least-damped
mode (1.6 % at 101 Hz: tau = 0.096 s, 0.7 s = 7.3 tau leaves 0.07 %), the 1x fit over whole
revolutions.  The run-up (2 %) uses 20 segments: off resonance their linearisation is within
0.7 %.
"""

import numpy as np
import pytest

from rotormj.coupling.paths import coupled_unbalance_response
from rotormj.mjcf.generator import build_spec
from rotormj.review.orders import track_orders
from rotormj.sim.cases import table4_cross_coupled_case
from rotormj.sim.orders import fit_1x
from rotormj.sim.profile import RPM, SpeedProfile
from rotormj.sim.runup import run_profile

N = 24          # dwells (see the budget above)
N_RUNUP = 20
DWELL_S = 0.7
FIT_REVS = 10
# two within 3 % of a critical: 5200 (2.9 % below 5353), 5850 (2.6 % below 6007); 6200 is
# 3.2 % above the z critical
DWELL_RPM = [3500.0, 5200.0, 5850.0, 6200.0, 7500.0]
STATIONS = ("impeller", "ib")


@pytest.fixture(scope="module")
def case():
    return table4_cross_coupled_case()


def _shear(case) -> bool:
    return bool(case.simulation.shear)


def _coupled(case, rpm):
    return coupled_unbalance_response(case, np.asarray(rpm) * RPM, list(STATIONS), shear=_shear(case), elements_per_shaft=60)


@pytest.fixture(scope="module")
def model(case):
    return build_spec(case, N).compile()


def test_speeds_cover_the_first_two_criticals(case):
    """Two dwell speeds within 3 % of the coupled path's first two critical speeds (recomputed
    from the coupled response here)."""
    from rotormj.review.critical import find_criticals

    rpm = np.arange(4800.0, 6400.0, 8.0)  # parabolic peaks: a few rpm, far inside the 3 %
    Y, Z = _coupled(case, rpm).at("impeller")
    crit = [min(find_criticals(rpm, x, "impeller", d), key=lambda c: c.speed_rpm).speed_rpm for d, x in (("y", Y), ("z", Z))]
    assert sum(min(abs(s / c - 1) for c in crit) < 0.03 for s in DWELL_RPM) >= 2
    for c in crit:
        assert min(abs(s / c - 1) for s in DWELL_RPM) < 0.03


@pytest.mark.parametrize("rpm", DWELL_RPM)
def test_dwell_orbit_matches_coupled_frf(case, model, rpm):
    res = run_profile(case, SpeedProfile.dwell(rpm, DWELL_S), segments=N, record_rate_hz=rpm / 60 * 40, model=model)
    a = res["spin_angle_rad"]
    ref = _coupled(case, [rpm])
    worst = [0.0, 0.0]
    for st in STATIONS:
        Yr, Zr = ref.at(st)
        for d, r in (("y", Yr[0]), ("z", Zr[0])):
            got = fit_1x(a, res[f"{st}.{d}"], FIT_REVS)
            e_amp, e_deg = abs(got) / abs(r) - 1, np.degrees(np.angle(got / r))
            worst = [max(worst[0], abs(e_amp)), max(worst[1], abs(e_deg))]
            assert abs(e_amp) < 0.01, (rpm, st, d, abs(got), abs(r))
            assert abs(e_deg) < 1.0, (rpm, st, d, e_deg)
    print(f"dwell {rpm:.0f} rpm: worst 1x amplitude error {100 * worst[0]:.2f} %, phase {worst[1]:.2f} deg")


# Slow run-up across the horizontal critical (5353 rpm, 5.3 %) to below the vertical one:
# 4300 -> 5750 rpm at 8 Hz/s, slowed to 2 Hz/s from 5200 to 5450 rpm for the peak.  Sweep error
# off the doubled half-power band: alpha / (zeta w)^2 = 0.06 for the horizontal mode (~1 %);
# the vertical flank at 5750 rpm is 4.3 % below 6007.  Peak lag: the envelope trails the steady
# curve by ~1.5-2 tau in time (tau = 1 / (zeta w) = 34 ms), 2 Hz/s x 68 ms = 8 rpm (0.15 %);
# at 8 Hz/s it would be 0.6 %.  The vertical critical (1.6 %, tau = 0.1 s) needs <= 1.2 Hz/s
# for 0.3 %: it has a run of its own below (runup_z).
START_RPM, END_RPM, RATE_HZ_S = 4300.0, 5750.0, 8.0
SLOW_RPM, SLOW_RATE_HZ_S = (5200.0, 5450.0), 2.0
SKIP_S = 0.4  # start transient, 4 tau of the least-damped mode
COUPLED_Y_CRITICAL_RPM = 5353.0  # see the module docstring (rechecked in the test)


def _runup_profile() -> SpeedProfile:
    rpm = [START_RPM, SLOW_RPM[0], SLOW_RPM[1], END_RPM]
    rates = [RATE_HZ_S, SLOW_RATE_HZ_S, RATE_HZ_S]
    t = [0.0]
    for a, b, r in zip(rpm[:-1], rpm[1:], rates):
        t.append(t[-1] + (b - a) / (60.0 * r))
    return SpeedProfile.table(t, rpm)


@pytest.fixture(scope="module")
def runup(case):
    res = run_profile(case, _runup_profile(), segments=N_RUNUP, record_rate_hz=END_RPM / 60 * 20,
                      model=build_spec(case, N_RUNUP).compile())
    assert res.status == "completed"
    return track_orders(res["spin_angle_rad"], np.column_stack([res["impeller.y"], res["impeller.z"]]),
                        res.t_s, res["speed_rpm"], orders=(1,), revs_per_window=4)


@pytest.fixture(scope="module")
def coupled_fine(case):
    """The coupled horizontal 1x at the impeller on a 2 rpm grid over the run (a parabolic
    vertex on it is far finer than 2 rpm)."""
    fine = np.arange(START_RPM, END_RPM, 2.0)
    return fine, _coupled(case, fine).at("impeller")[0]


def test_slow_runup_follows_coupled_frf_off_resonance(case, runup, coupled_fine):
    t, sp, ph = runup
    ref = _coupled(case, sp)
    Y, Z = ref.at("impeller")
    # the horizontal peak's half-power band, doubled about the peak, from the reference itself
    fine, Yf = coupled_fine
    amp = np.abs(Yf)
    kp = int(np.argmax(amp))
    band = fine[amp >= amp[kp] / np.sqrt(2)]
    lo, hi = fine[kp] - 2 * (fine[kp] - band[0]), fine[kp] + 2 * (band[-1] - fine[kp])
    off = (t > t[0] + SKIP_S) & ~((sp > lo) & (sp < hi))
    assert off.sum() >= 20
    worst = {}
    for k, (d, r) in enumerate((("y", Y), ("z", Z))):
        err = np.abs(ph[:, 0, k][off]) / np.abs(r[off]) - 1
        worst[d] = (float(np.max(np.abs(err))), float(sp[off][np.argmax(np.abs(err))]))
        assert np.max(np.abs(err)) < 0.02, (d, worst[d])
    print("cross-coupled run-up, off-resonance max |error| (fraction, at rpm):", worst, "band", (lo, hi))


def test_slow_runup_peak_speed_with_cross_coupled_bearings(runup, coupled_fine):
    """Issue 11: the run-up's peak within 0.3 % of the coupled critical speed, with the
    cross-coupled, speed-dependent bearings.  Both peaks are parabolic vertices
    (rotormj.review.critical.find_criticals): the simulated one of the order-tracked 1x, the
    coupled one on a 2 rpm grid.  Budget: sweep lag ~0.15 % (above), discretisation (the
    20-segment model's linearised peak speeds within 0.05 %), the parabola on 4-revolution
    windows (< 0.1 %)."""
    from rotormj.review.critical import find_criticals

    t, sp, ph = runup
    fine, Yf = coupled_fine
    c = min(find_criticals(fine, Yf, "impeller", "y"), key=lambda q: abs(q.speed_rpm - COUPLED_Y_CRITICAL_RPM))
    assert abs(c.speed_rpm / COUPLED_Y_CRITICAL_RPM - 1) < 2e-3
    keep = t > t[0] + SKIP_S
    sim = [s for s in find_criticals(sp[keep], ph[keep, 0, 0], "impeller", "y") if abs(s.speed_rpm / c.speed_rpm - 1) < 0.05]
    assert sim, "no simulated horizontal peak within 5 % of the coupled critical"
    s = min(sim, key=lambda q: abs(q.speed_rpm - c.speed_rpm))
    err = s.speed_rpm / c.speed_rpm - 1
    print(f"cross-coupled run-up: y peak {s.speed_rpm:.0f} rpm vs coupled {c.speed_rpm:.0f} rpm ({100 * err:+.2f} %), "
          f"amplitude {100 * (s.amplitude_m / c.amplitude_m - 1):+.2f} %")
    assert abs(err) < 0.003, (s.speed_rpm, c.speed_rpm)
    assert err > -0.002  # the sweep delays the peak: one found early would mean something else is wrong


# The vertical critical (6007 rpm, 1.6 %: tau = 1 / (zeta w) = 0.1 s) in a run of its own:
# 5600 -> 5900 rpm at 8 Hz/s (0.6 s, past the start transient), 0.8 Hz/s to 6120 rpm, then on
# to 6200 rpm.  Peak lag ~1.5-2 tau: 0.8 Hz/s x 0.2 s = 0.16 Hz = 10 rpm (0.16 %).
Z_PROFILE_RPM = (5600.0, 5900.0, 6120.0, 6200.0)
Z_RATES_HZ_S = (8.0, 0.8, 8.0)
COUPLED_Z_CRITICAL_RPM = 6007.0  # see the module docstring (rechecked in the test)


@pytest.fixture(scope="module")
def runup_z(case):
    t = [0.0]
    for a, b, r in zip(Z_PROFILE_RPM[:-1], Z_PROFILE_RPM[1:], Z_RATES_HZ_S):
        t.append(t[-1] + (b - a) / (60.0 * r))
    res = run_profile(case, SpeedProfile.table(t, list(Z_PROFILE_RPM)), segments=N_RUNUP,
                      record_rate_hz=Z_PROFILE_RPM[-1] / 60 * 20, model=build_spec(case, N_RUNUP).compile())
    assert res.status == "completed"
    return track_orders(res["spin_angle_rad"], np.column_stack([res["impeller.y"], res["impeller.z"]]),
                        res.t_s, res["speed_rpm"], orders=(1,), revs_per_window=4)


def test_slow_runup_vertical_peak_speed_with_cross_coupled_bearings(case, runup_z):
    """Issue 11: the vertical (least damped) peak of a slow run-up within 0.3 % of the coupled
    critical speed, with the cross-coupled, speed-dependent bearings.  Budget: sweep lag
    ~0.16 % (above), discretisation (20 segments: peak speeds of the linearised model within
    0.05 %), the parabola on 4-revolution windows (< 0.1 %)."""
    from rotormj.review.critical import find_criticals

    fine = np.arange(Z_PROFILE_RPM[0], Z_PROFILE_RPM[-1], 2.0)
    Zf = _coupled(case, fine).at("impeller")[1]
    c = min(find_criticals(fine, Zf, "impeller", "z"), key=lambda q: abs(q.speed_rpm - COUPLED_Z_CRITICAL_RPM))
    assert abs(c.speed_rpm / COUPLED_Z_CRITICAL_RPM - 1) < 2e-3
    t, sp, ph = runup_z
    keep = t > t[0] + SKIP_S
    sim = [s for s in find_criticals(sp[keep], ph[keep, 0, 1], "impeller", "z") if abs(s.speed_rpm / c.speed_rpm - 1) < 0.05]
    assert sim, "no simulated vertical peak within 5 % of the coupled critical"
    s = min(sim, key=lambda q: abs(q.speed_rpm - c.speed_rpm))
    err = s.speed_rpm / c.speed_rpm - 1
    print(f"cross-coupled run-up: z peak {s.speed_rpm:.0f} rpm vs coupled {c.speed_rpm:.0f} rpm ({100 * err:+.2f} %), "
          f"amplitude {100 * (s.amplitude_m / c.amplitude_m - 1):+.2f} %")
    assert abs(err) < 0.003, (s.speed_rpm, c.speed_rpm)
    assert err > -0.002  # the sweep delays the peak
