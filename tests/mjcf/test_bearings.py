"""General bearings as MuJoCo elements: zero-stiffness tendons, motor actuators, the coefficient
table in the model (and its XML), decoded back to the case's coefficients."""

import mujoco
import numpy as np
import pytest

from rotormj.mjcf.bearings import general_bearings, needs_callback
from rotormj.mjcf.generator import build_spec, write_mjcf
from rotormj.sim.cases import table4_case, table4_cross_coupled_case


@pytest.fixture(scope="module")
def case():
    return table4_cross_coupled_case()


def test_general_bearing_elements(case):
    m = build_spec(case, 8).compile()
    gb = {g.name: g for g in general_bearings(m)}
    assert set(gb) == {"ib", "ob"} and all(needs_callback(b) for b in case.bearings)
    for b in case.bearings:
        g = gb[b.name]
        for t, a, d in zip(g.tendons, g.actuators, "yz"):
            assert m.tendon(t).name == f"{b.name}.{d}" and m.tendon_stiffness[t] == 0 and m.tendon_damping[t] == 0
            assert m.actuator(a).name == f"{b.name}.force.{d}"
            assert m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_TENDON and m.actuator_trnid[a, 0] == t
            assert m.actuator_gainprm[a, 0] == 1.0 and not m.actuator_ctrllimited[a]
        # the decoded table is the case's, and interpolates as the case's Bearing does
        np.testing.assert_array_equal(g.speeds_rad_s, b.speeds_rad_s)
        np.testing.assert_array_equal(g.k, b.k_n_per_m)
        np.testing.assert_array_equal(g.c, b.c_n_s_per_m)
        for w in (0.0, 123.4, 500.0, 942.4777960769379):
            for got, ref in zip(g.coefficients(w), b.coefficients(w)):
                np.testing.assert_allclose(got, ref, rtol=1e-14)
            for got, ref in zip(g.coefficients_at([w]), b.coefficients_at([w])):
                np.testing.assert_allclose(got, ref, rtol=1e-14)


def test_plain_bearings_keep_their_tendon_springs():
    m = build_spec(table4_case(), 8).compile()
    assert general_bearings(m) == () and m.nu == 1  # only the spin servo
    assert m.tendon_stiffness[m.tendon("ib.y").id] == 2.76e8


def test_xml_keeps_the_table(case, tmp_path):
    m1 = build_spec(case, 8).compile()
    m2 = mujoco.MjModel.from_xml_path(str(write_mjcf(case, tmp_path / "m.xml", segments=8)))
    for a, b in zip(general_bearings(m1), general_bearings(m2)):
        assert (a.name, a.tendons, a.actuators, a.hold) == (b.name, b.tendons, b.actuators, b.hold)
        np.testing.assert_array_equal(a.k, b.k)
        np.testing.assert_array_equal(a.c, b.c)
        np.testing.assert_array_equal(a.speeds_rad_s, b.speeds_rad_s)
