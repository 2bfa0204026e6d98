"""Issues 5 and 11: a slow run-up's 1x amplitude, order-tracked from the spin angle, follows
the prediction within 2 % away from the resonances, and its peaks sit within 0.3 % of the
predicted critical speeds; a fast ramp is measurably worse at the peak (lower and later).

Reference: impedance coupling of the Timoshenko rotor with the support FRF of the same chains
and dampers (`rotormj.coupling.paths.coupled_unbalance_response`, the product's `couple` path);
the MuJoCo shaft carries shear.

Test case: the reference pump on the Table 4 chains, chain dampers c_i = beta k_i with
beta = 3e-4 s and bearing dashpots 5e5 N s/m.  Modes at 5300-6000 rpm: 89.1 Hz 5.4 %,
100.4 Hz 1.84 % (the vertical rotor mode, the least damped: bearing dashpots saturate near
1.84 % because the z chains are stiff), 100.1 Hz 9.5 %, 111.2 Hz 6.2 %.  Coupled peaks at the
impeller: y ~5330 rpm, z ~5975 rpm, y ~6740 rpm (outside this run).

How slow is slow?  For a mode (zeta, w) swept at alpha (rad/s^2) the envelope lags the steady
curve by about 1.5-2 / (zeta w) in time, and off resonance, at a detuning Delta (rad/s), the
relative amplitude error is about alpha / Delta^2.  Peak within 0.3 %: the lag must be below
0.3 % of the speed, so 3 Hz/s through the y peak (tau = 34 ms) and 1.2 Hz/s through the z peak
(tau = 86 ms).  Off resonance = outside 3 half-power half-widths of each peak (z: +/- 5.4 %,
y: +/- 16 %); 2 Hz/s on the z flanks keeps alpha / Delta^2 near 1 % there, 10 Hz/s below
5150 rpm 0.9 % (measured with 8 Hz/s right after the z band: 8.4 % at 6200 rpm, the sweep
physics, not the model).  The fast ramp is 20 Hz/s throughout.  See
benchmarks/bench_runup_rate.py for the errors against a constant ramp rate.

Model: 24 shaft segments.  Its steady 1x at the impeller (own linearisation) is within 0.62 %
of the coupled prediction at 4450-6400 rpm (20 segments: 1.4 %, on the z flank).  Gravity off.
Run time: 13 s + 1 s simulated, RK4 at 1.9e-5 s: about a minute on one idle core.
"""

import numpy as np
import pytest

from rotormj.coupling.paths import coupled_unbalance_response
from rotormj.mjcf.generator import build_spec
from rotormj.review.critical import find_criticals
from rotormj.review.orders import track_orders
from rotormj.sim.cases import table4_case
from rotormj.sim.profile import RPM, SpeedProfile
from rotormj.sim.runup import run_profile

N = 24
CHAIN_BETA_S = 3e-4
BEARING_C = 5e5
START_RPM, END_RPM = 3600.0, 6400.0   # 0.68 to 1.20 x the first critical (5330 rpm)
# (from rpm, rate Hz/s) pieces of the slow run-up
PIECES = ((START_RPM, 10.0), (5150.0, 3.0), (5480.0, 2.0), (5850.0, 1.2), (6020.0, 2.0))
BAND_HALF_WIDTHS = 3  # "off resonance": outside Nc -/+ 3 half-power half-widths of every peak
FAST_RATE_HZ_S = 20.0
REVS = 4                # order-tracking window (whole revolutions; 40 ms at 100 Hz)
RECORD_PER_REV = 20     # samples per revolution at the top speed (the 1x fit needs >= 4)
# Start transient (unbalance switched on at speed, zero initial deflection): it decays with the
# least damped mode it excites, tau = 1 / (zeta w) = 0.086 s for the vertical mode; 0.4 s is 4.6
# tau (1 % of its start amplitude).
SKIP_S = 0.4
FINE_STEP_RPM = 1.0     # FE grid for the peaks: parabolic vertex error << 1 rpm


def _profile() -> SpeedProfile:
    t, r = [0.0], [START_RPM]
    ends = [p[0] for p in PIECES[1:]] + [END_RPM]
    for (a, rate), b in zip(PIECES, ends):
        t.append(t[-1] + (b - a) / (60.0 * rate))
        r.append(b)
    return SpeedProfile.table(t, r)


@pytest.fixture(scope="module")
def case():
    return table4_case(CHAIN_BETA_S, bearing_c_n_s_per_m=BEARING_C)


def _coupled(case, rpm):
    return coupled_unbalance_response(case, np.asarray(rpm, float) * RPM, ["impeller"])


@pytest.fixture(scope="module")
def model(case):
    return build_spec(case, N).compile()


@pytest.fixture(scope="module")
def fe_peaks(case):
    """Coupled criticals per direction (parabolic peak and half-power points on a 1 rpm grid)."""
    fine = np.arange(START_RPM, END_RPM + 1000.0, FINE_STEP_RPM)
    u = _coupled(case, fine)
    Y, Z = u.at("impeller")
    return {d: find_criticals(fine, x, "impeller", d) for d, x in (("y", Y), ("z", Z))}


def _tracked(case, model, profile):
    res = run_profile(case, profile, segments=N, record_rate_hz=END_RPM / 60 * RECORD_PER_REV, model=model)
    assert res.status == "completed"
    t, sp, ph = track_orders(res["spin_angle_rad"], np.column_stack([res["impeller.y"], res["impeller.z"]]),
                             res.t_s, res["speed_rpm"], orders=(1,), revs_per_window=REVS)
    return t, sp, {"y": ph[:, 0, 0], "z": ph[:, 0, 1]}


@pytest.fixture(scope="module")
def slow(case, model):
    return _tracked(case, model, _profile())


@pytest.fixture(scope="module")
def fast(case, model):
    return _tracked(case, model, SpeedProfile.ramp(5200.0, END_RPM, FAST_RATE_HZ_S * 60))


def _match(sim_crits, c):
    near = [s for s in sim_crits if abs(s.speed_rpm / c.speed_rpm - 1) < 0.05]
    assert near, f"no simulated peak within 5 % of the coupled critical at {c.speed_rpm:.0f} rpm"
    return min(near, key=lambda s: abs(s.speed_rpm - c.speed_rpm))


def _in_run(c, sp):
    return sp.min() < c.n1_rpm and c.n2_rpm < sp.max()


def test_slow_runup_follows_frf_off_resonance(case, fe_peaks, slow):
    """Within 2 % outside the excluded bands.  Band: the half-power band [N1, N2] of each
    coupled peak tripled about the peak, [Nc - 3 (Nc - N1), Nc + 3 (N2 - Nc)].  Budget:
    discretisation <= 0.62 % (above) + sweep lag (alpha / Delta^2 <= 1 % at the band edges, see
    the module docstring) + order-tracking leakage of the decaying transients (4-revolution
    windows of whole revolutions: small)."""
    t, sp, ph = slow
    u = _coupled(case, sp)
    worst = {}
    for k, d in enumerate(("y", "z")):
        ref = np.abs(u.at("impeller")[k])
        off = t > t[0] + SKIP_S
        for c in fe_peaks[d]:  # the peaks this channel shows (y's modes hardly appear in z)
            lo = c.speed_rpm - BAND_HALF_WIDTHS * (c.speed_rpm - c.n1_rpm)
            hi = c.speed_rpm + BAND_HALF_WIDTHS * (c.n2_rpm - c.speed_rpm)
            off &= ~((sp > lo) & (sp < hi))
        assert off.sum() >= 20, (d, off.sum())  # the comparison covers something
        err = np.abs(ph[d])[off] / ref[off] - 1
        worst[d] = (float(np.max(np.abs(err))), float(sp[off][np.argmax(np.abs(err))]))
        assert np.max(np.abs(err)) < 0.02, (d, worst[d])
    print("off-resonance max |error| (fraction, at rpm):", worst)


def test_slow_runup_peak_speeds(fe_peaks, slow):
    """Peak speed within 0.3 %: parabolic vertex of the tracked amplitude (review.critical)
    against the coupled vertex on a 1 rpm grid.  Budget: the sweep delays the peak by ~1.5-2
    tau in time (0.15-0.2 % at 1.2 Hz/s at the vertical critical, 0.15-0.2 % at 3 Hz/s at the
    horizontal one) + discretisation (peak speeds of the linearised model within 0.05 %) +
    parabola on 1-revolution steps (< 0.1 %)."""
    t, sp, ph = slow
    n = 0
    for d in ("y", "z"):
        sim = find_criticals(sp, ph[d], "impeller", d)
        for c in fe_peaks[d]:
            if not _in_run(c, sp):
                continue
            s = _match(sim, c)
            n += 1
            assert abs(s.speed_rpm / c.speed_rpm - 1) < 0.003, (d, s.speed_rpm, c.speed_rpm)
            # the lag delays the peak: a peak found early would mean something else is wrong
            assert s.speed_rpm > c.speed_rpm * (1 - 0.002), (d, s.speed_rpm, c.speed_rpm)
            print(f"{d}: peak {s.speed_rpm:.0f} rpm vs coupled {c.speed_rpm:.0f} rpm ({100 * (s.speed_rpm / c.speed_rpm - 1):+.2f} %), "
                  f"amplitude {100 * (s.amplitude_m / c.amplitude_m - 1):+.2f} %")
    assert n == 2  # the horizontal and the vertical critical


def test_fast_ramp_is_lower_and_later_at_the_vertical_critical(fe_peaks, slow, fast):
    """The 1.84 % vertical mode at 20 Hz/s (alpha / (zeta w)^2 = 0.93): the sweep effect is
    physical and large (measured: -9 % amplitude against the slow run, +2.2 % speed).  Bounds, so that the test
    fails if the simulated run were somehow steady: the fast peak is at least 4 % lower than
    the slow one and at least 1 % later than the coupled critical (the slow one is within 1 %)."""
    c = max(fe_peaks["z"], key=lambda q: q.amplitude_m)
    s_slow = _match(find_criticals(slow[1], slow[2]["z"], "impeller", "z"), c)
    s_fast = _match(find_criticals(fast[1], fast[2]["z"], "impeller", "z"), c)
    print(f"z peak: slow {s_slow.speed_rpm:.0f} rpm {s_slow.amplitude_m * 1e6:.1f} um, fast {s_fast.speed_rpm:.0f} rpm "
          f"{s_fast.amplitude_m * 1e6:.1f} um, coupled {c.speed_rpm:.0f} rpm {c.amplitude_m * 1e6:.1f} um")
    assert s_fast.amplitude_m < 0.96 * s_slow.amplitude_m
    assert s_fast.speed_rpm > 1.01 * c.speed_rpm
    assert s_fast.speed_rpm > s_slow.speed_rpm
