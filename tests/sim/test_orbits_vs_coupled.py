"""Issue 11: steady 1x orbits from MuJoCo dwells against impedance coupling of the Timoshenko
rotor with the support FRF (`rotormj.coupling.paths.coupled_unbalance_response`, the product's
`couple` path), on a support given as chains, where the improved model is exact.

Case: the reference pump on the Table 4 chains, chain dampers c_i = beta k_i (beta = 3e-4 s)
and bearing dashpots 3e5 N s/m (the same as test_orbits.py).  Coupled critical speeds at the
impeller: y 5314 rpm (mode damping 4.9 %), z 5932 rpm (1.6 %, the least damped).  Speeds:
3000 and 4500 rpm, 5160 rpm (2.9 % below the y critical), 6105 rpm (2.9 % above the z
critical), 8000 rpm.  Bounds (issue 11): 1x amplitude within 1 %, phase within 1 degree, at the
impeller and at the in-board bearing journal, y and z.

Segments: the DEFAULT count (`rotormj.sim.segments.default_segments`, 24 here).  Near the
lightly damped z critical the 1x amplitude moves by ~26 % per 1 % of natural frequency
(detuning 3 %, damping 1.6 %), so 1 % asks for 0.04 % on that mode.  The automatic choice
asks for that (its orbit tolerance, 0.020 % on this mode); the 0.2 % frequency bar alone chose
13 segments (before disks turned with their sections: 10), not enough for this resonant
sensitivity (linearised MJCF against the coupled FRFs at 6105 rpm, z, impeller, before the
disk fix: N = 16: +8.1 %, 20: +1.0 %, 24: -0.59 %).
Dwell 0.6 s (6 time constants of the z mode; 0.5 s at the two lowest speeds); the 1x is
fitted over the last 10 revolutions.
"""

import numpy as np
import pytest

from rotormj.coupling.paths import coupled_unbalance_response
from rotormj.mjcf.generator import build_spec
from rotormj.sim.cases import table4_case
from rotormj.sim.orders import fit_1x
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.runup import run_profile
from rotormj.sim.segments import default_segments

FIT_REVS = 10
SPEEDS_RPM = {3000.0: 0.5, 4500.0: 0.5, 5160.0: 0.6, 6105.0: 0.6, 8000.0: 0.6}  # speed -> dwell (s)
COUPLED_CRITICALS_RPM = (5314.0, 5932.0)  # parabolic peaks of the coupled 1x on a 2 rpm grid (y, z)
STATIONS = ("impeller", "ib")


@pytest.fixture(scope="module")
def case():
    return table4_case(3e-4, bearing_c_n_s_per_m=3e5)


@pytest.fixture(scope="module")
def n_segments(case):
    return default_segments(case)


@pytest.fixture(scope="module")
def model(case, n_segments):
    return build_spec(case, n_segments).compile()


@pytest.fixture(scope="module")
def coupled(case):
    speeds = np.array(sorted(SPEEDS_RPM)) * np.pi / 30
    u = coupled_unbalance_response(case, speeds, list(STATIONS))
    return {rpm: {st: (u.at(st)[0][i], u.at(st)[1][i]) for st in STATIONS} for i, rpm in enumerate(sorted(SPEEDS_RPM))}


def test_speeds_cover_the_first_two_criticals(case):
    """Two of the five speeds within 3 % of the coupled path's first two critical speeds
    (recomputed here from the coupled response, not taken on trust)."""
    from rotormj.review.critical import find_criticals

    rpm = np.arange(4500.0, 7000.0, 2.0)
    u = coupled_unbalance_response(case, rpm * np.pi / 30, ["impeller"])
    Y, Z = u.at("impeller")
    crit = sorted(min(find_criticals(rpm, x, "impeller", d), key=lambda c: c.speed_rpm).speed_rpm for d, x in (("y", Y), ("z", Z)))
    np.testing.assert_allclose(crit, COUPLED_CRITICALS_RPM, rtol=1e-3)
    for c in crit:
        assert min(abs(s / c - 1) for s in SPEEDS_RPM) < 0.03


@pytest.mark.parametrize("rpm", sorted(SPEEDS_RPM))
def test_dwell_orbit_matches_coupled_frf(case, n_segments, model, coupled, rpm):
    res = run_profile(case, SpeedProfile.dwell(rpm, SPEEDS_RPM[rpm]), segments=n_segments, record_rate_hz=rpm / 60 * 40,
                      model=model)
    a = res["spin_angle_rad"]
    for st in STATIONS:
        for k, d in enumerate(("y", "z")):
            got = fit_1x(a, res[f"{st}.{d}"], FIT_REVS)
            ref = coupled[rpm][st][k]
            amp = abs(got) / abs(ref) - 1
            ph = np.degrees(np.angle(got / ref))
            print(f"{rpm:.0f} rpm, {n_segments} segments, {st}.{d}: amplitude {100 * amp:+.3f} %, phase {ph:+.3f} deg")
            assert abs(amp) < 0.01, (rpm, st, d, amp)
            assert abs(ph) < 1.0, (rpm, st, d, ph)
