"""Steady 1x orbits at the impeller from MuJoCo against the FE improved model (Timoshenko, as
the shaft with shear: `rotormj.sim.reference.fe_system`, same chains) and against the MuJoCo
model's own linearisation (the integrator's error).  The issue-11 comparison with the coupled
FRFs themselves (1 %, 1 degree) is in test_orbits_vs_coupled.py.

Test case: the reference pump on the Table 4 chains with stationary damping so that a short
dwell reaches steady state: stiffness-proportional chain dampers c_i = beta k_i with
beta = 3e-4 s (4-9 % on the horizontal modes) and bearing dashpots 3e5 N s/m (the vertical
rotor mode at 99 Hz hardly moves the stiff z chains; with these it gets 1.6 %).  The same
damping is in the FE model.  The first critical speed of this case is 88.8 Hz (5330 rpm).
"""

import numpy as np
import pytest

from rotormj.analysis.unbalance import orbit_ellipse, unbalance_response
from rotormj.mjcf.generator import build_spec
from rotormj.sim.cases import table4_case
from rotormj.sim.linearize import unbalance_phasors
from rotormj.sim.orders import fit_1x
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.runup import run_profile
from rotormj.sim.reference import fe_system

N = 20           # coarse for speed; discretisation error of the first modes ~0.1 %
DWELL_S = 0.6    # >= 6 time constants of the least damped mode
FIT_REVS = 10
SPEEDS_RPM = {"below": 3000.0, "near": 5280.0, "above": 8000.0}


@pytest.fixture(scope="module")
def case():
    return table4_case(3e-4, bearing_c_n_s_per_m=3e5)


@pytest.fixture(scope="module")
def model(case):
    return build_spec(case, N).compile()


@pytest.mark.parametrize("where", list(SPEEDS_RPM))
def test_steady_orbit_matches_fe_and_linearisation(case, model, where):
    rpm = SPEEDS_RPM[where]
    w = rpm * np.pi / 30
    res = run_profile(case, SpeedProfile.dwell(rpm, DWELL_S), segments=N, record_rate_hz=rpm / 60 * 40, model=model)
    a = res["spin_angle_rad"]
    Y, Z = fit_1x(a, res["impeller.y"], FIT_REVS), fit_1x(a, res["impeller.z"], FIT_REVS)
    fe = unbalance_response(fe_system(case), case.unbalances, [w], ["impeller"])
    Yf, Zf = fe.Y[0, 0], fe.Z[0, 0]
    Yl, Zl = unbalance_phasors(model, case, [w], "impeller")
    for got, ref in ((Y, Yf), (Z, Zf)):
        assert abs(abs(got) / abs(ref) - 1) < 0.02, (where, abs(got), abs(ref))
        assert abs(np.degrees(np.angle(got / ref))) < 3.0
    for got, ref in ((Y, Yl[0]), (Z, Zl[0])):
        assert abs(got / ref - 1) < 0.005, (where, got, ref)
    e, ef = orbit_ellipse(np.array([Y]), np.array([Z])), orbit_ellipse(np.array([Yf]), np.array([Zf]))
    assert e.semi_major_m[0] == pytest.approx(ef.semi_major_m[0], rel=0.02)
    assert e.semi_minor_m[0] == pytest.approx(ef.semi_minor_m[0], rel=0.02, abs=0.02 * ef.semi_major_m[0])
