"""Linearisation of the MuJoCo model against the FE model without shear (the hinge chain
carries no shear), at rest and at 3600 rpm, forward/backward split included."""

import numpy as np
import pytest

from rotormj.analysis.modal import modal_analysis
from rotormj.case.loader import load_reference_rotor_case as load_reference_case  # grounded bearings
from rotormj.mjcf.generator import build_spec
from rotormj.sim.cases import table4_case
from rotormj.sim.linearize import RK4_LIMIT, linearize, stable_timestep
from rotormj.sim.reference import fe_system

F_MAX_HZ = 300.0
# 0.5 % is the spec's tolerance; with disks and bearings mid-segment N = 16 gives <= 0.22 %
# on the reference pump (1/N^2 convergence; N = 24: 0.08 %, N = 40: 0.03 %).
TOL = 5e-3
N = 16


def _pair(case, speed_rpm, n=N):
    fe = fe_system(case, elements_per_shaft=60)
    w = speed_rpm * np.pi / 30
    fr = modal_analysis(fe, w).frequency_hz
    fr = fr[fr < F_MAX_HZ]
    m = build_spec(case, n, unbalance=False, visual=False).compile()
    f = linearize(m, w).frequencies_hz()
    return fr, f[:fr.size]


@pytest.mark.parametrize("make", [load_reference_case, table4_case], ids=["grounded", "table4"])
@pytest.mark.parametrize("rpm", [0.0, 3600.0])
def test_natural_frequencies_match_fe_without_shear(make, rpm):
    fr, f = _pair(make(), rpm)
    assert fr.size >= 2
    err = f / fr - 1
    assert np.max(np.abs(err)) < TOL, np.c_[fr, f, 100 * err]


def test_forward_backward_split_matches_fe():
    fr, f = _pair(load_reference_case(), 3600.0)
    # the first pair splits by gyroscopic coupling: backward below, forward above
    split_fe, split_mj = fr[1] - fr[0], f[1] - f[0]
    assert split_fe > 0.1
    assert split_mj == pytest.approx(split_fe, rel=0.03)


def test_independent_of_spin_angle():
    """Stationary coordinates: the state matrix must not depend on where the chain is in its turn
    (checked by linearising a model whose unbalance mass sits elsewhere: no change beyond FD noise)."""
    c = table4_case()
    m0 = build_spec(c, 8, unbalance=False).compile()
    a = linearize(m0, 3600 * np.pi / 30).frequencies_hz()
    b = linearize(build_spec(c, 8, unbalance=True).compile(), 3600 * np.pi / 30).frequencies_hz()
    assert np.max(np.abs(a[:10] / b[:10] - 1)) < 1e-4


def test_timestep_from_fastest_eigenvalue():
    m = build_spec(load_reference_case(), 12, unbalance=False).compile()
    h = stable_timestep(m, 0.0, safety=1.0)
    lam = np.abs(linearize(m, 0.0).eigenvalues()).max()
    assert h <= RK4_LIMIT / lam * (1 + 1e-12)
    assert stable_timestep(m, 0.0, safety=0.5) == pytest.approx(h / 2)
