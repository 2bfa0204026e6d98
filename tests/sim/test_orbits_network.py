"""Issue 12, acceptance 3: MuJoCo dwell orbits on the support NETWORK at five speeds, two of
them within 3 % of the first two critical speeds, within 1 % in amplitude and 1 degree in
phase of impedance coupling with the support FRF.

Case: the built-in reference pump on its default support, the pedestal (the network
equivalent: every pedestal mode at both bearings, in-phase and anti-phase, plus the residual
flexibility), with bearing dashpots 3e5 N s/m as in the orbit tests on chains
(test_orbits_vs_coupled.py) so that a dwell settles in well under a second.  Reference: the
product's `couple` path (`coupled_unbalance_response`: the Timoshenko rotor FE coupled with the
pedestal's receptance at the bearings).  Coupled critical speeds at the impeller (parabolic
peaks on an 8 rpm grid): y 5145 rpm, z 5919 rpm.  Speeds: 3000, 4500, 5000 (2.8 % below y),
5750 (2.9 % below z), 6090 rpm (2.9 % above z).  Stations: impeller and in-board bearing, y and z.

Segments: the DEFAULT count (`default_segments`, 24 here): the automatic choice's orbit
tolerance on the two lightly damped modes in the speed range (85.8 Hz, 1.6 %, and 98.6 Hz,
1.36 %) asks for 0.020 % / 0.019 % on their frequencies.  Budget, measured: the linearised
MJCF against the coupled 1x at these speeds within 0.64 % / 0.16 degrees (20 segments: 1.6 %);
the FE improved model on the network against coupling within 0.01 % (the network is exact
from the pedestal's modes).  The dwell's start transient decays with the least-damped mode
(1.36 % at 98.6 Hz: tau = 0.12 s): 0.85 s = 7 tau beside the vertical critical (0.1 % of the
start transient left; with 0.7 s the 6090 rpm z orbit was -0.91 %, its linearisation -0.64 %),
0.7 s at 5000 rpm, 0.6 and 0.45 s at 4500 and 3000 rpm, where the transient is a smaller part
of the response (4500 rpm after 0.45 s: +0.64 %, 0.44 degrees).  The 1x is fitted over the
last 10 revolutions.
"""

import dataclasses

import numpy as np
import pytest

from rotormj.case.loader import load_reference_case
from rotormj.coupling.paths import coupled_unbalance_response
from rotormj.mjcf.generator import build_spec, resolve_chains
from rotormj.mjcf.network import is_network
from rotormj.sim.orders import fit_1x
from rotormj.sim.profile import RPM, SpeedProfile
from rotormj.sim.runup import run_profile
from rotormj.sim.segments import default_segments

BEARING_C = 3e5
FIT_REVS = 10
SPEEDS_RPM = {3000.0: 0.45, 4500.0: 0.6, 5000.0: 0.7, 5750.0: 0.85, 6090.0: 0.85}  # speed -> dwell (s)
COUPLED_CRITICALS_RPM = (5145.0, 5919.0)  # y, z at the impeller (see the docstring)
STATIONS = ("impeller", "ib")


@pytest.fixture(scope="module")
def case():
    c = load_reference_case()
    return c.replace(bearings=tuple(dataclasses.replace(b, c_n_s_per_m=np.eye(2) * BEARING_C) for b in c.bearings))


@pytest.fixture(scope="module")
def n_segments(case):
    return default_segments(case)


@pytest.fixture(scope="module")
def model(case, n_segments):
    assert is_network(resolve_chains(case))  # the MJCF carries the network, not chains
    return build_spec(case, n_segments).compile()


@pytest.fixture(scope="module")
def coupled(case):
    speeds = np.array(sorted(SPEEDS_RPM)) * RPM
    u = coupled_unbalance_response(case, speeds, list(STATIONS))
    return {rpm: {st: (u.at(st)[0][i], u.at(st)[1][i]) for st in STATIONS} for i, rpm in enumerate(sorted(SPEEDS_RPM))}


def test_speeds_cover_the_first_two_criticals(case):
    """Two of the five speeds within 3 % of the coupled first two critical speeds (recomputed
    from the coupled response here, not taken on trust)."""
    from rotormj.review.critical import find_criticals

    rpm = np.arange(4700.0, 6400.0, 8.0)
    Y, Z = coupled_unbalance_response(case, rpm * RPM, ["impeller"]).at("impeller")
    crit = [min(find_criticals(rpm, x, "impeller", d), key=lambda c: c.speed_rpm).speed_rpm for d, x in (("y", Y), ("z", Z))]
    np.testing.assert_allclose(crit, COUPLED_CRITICALS_RPM, rtol=2e-3)
    for c in crit:
        assert min(abs(s / c - 1) for s in SPEEDS_RPM) < 0.03


@pytest.mark.parametrize("rpm", sorted(SPEEDS_RPM))
def test_dwell_orbit_on_the_network_matches_coupled_frf(case, n_segments, model, coupled, rpm):
    res = run_profile(case, SpeedProfile.dwell(rpm, SPEEDS_RPM[rpm]), segments=n_segments, record_rate_hz=rpm / 60 * 40,
                      model=model)
    assert res.status == "completed"
    a = res["spin_angle_rad"]
    for st in STATIONS:
        for k, d in enumerate(("y", "z")):
            got = fit_1x(a, res[f"{st}.{d}"], FIT_REVS)
            ref = coupled[rpm][st][k]
            amp = abs(got) / abs(ref) - 1
            ph = np.degrees(np.angle(got / ref))
            print(f"network, {n_segments} segments, {rpm:.0f} rpm {st}.{d}: amplitude {100 * amp:+.3f} %, phase {ph:+.3f} deg")
            assert abs(amp) < 0.01, (rpm, st, d, amp)
            assert abs(ph) < 1.0, (rpm, st, d, ph)
