"""Linearisation of the MuJoCo model against the FE model at rest and at 3600 rpm,
forward/backward split included: the default shaft (with shear) against the Timoshenko FE
model, and the chain without shear (``shear=False``) against the FE model without shear."""

import numpy as np
import pytest

from rotormj.analysis.modal import modal_analysis
from rotormj.case.loader import load_reference_rotor_case as load_reference_case  # grounded bearings
from rotormj.mjcf.generator import build_spec
from rotormj.sim.cases import table4_case
from rotormj.sim.linearize import RK4_LIMIT, linearize, stable_timestep
from rotormj.sim.reference import fe_system

F_MAX_HZ = 300.0
# 0.5 % below 300 Hz at a fixed N = 16 (disks and bearings mid-segment, 1/N^2 convergence):
# measured <= 0.32 % with shear against Timoshenko, <= 0.22 % without against the FE model
# without shear.  The acceptance figure at the default N is in test_shear_acceptance.py.
TOL = 5e-3
N = 16


def _pair(case, speed_rpm, n=N, shear=True):
    fe = fe_system(case, shear=shear, elements_per_shaft=60)
    w = speed_rpm * np.pi / 30
    fr = modal_analysis(fe, w).frequency_hz
    fr = fr[fr < F_MAX_HZ]
    m = build_spec(case, n, unbalance=False, visual=False, shear=shear).compile()
    f = linearize(m, w).frequencies_hz()
    return fr, f[:fr.size]


@pytest.mark.parametrize("shear", [True, False], ids=["timoshenko", "no-shear"])
@pytest.mark.parametrize("make", [load_reference_case, table4_case], ids=["grounded", "table4"])
@pytest.mark.parametrize("rpm", [0.0, 3600.0])
def test_natural_frequencies_match_fe(make, rpm, shear):
    fr, f = _pair(make(), rpm, shear=shear)
    assert fr.size >= 2
    err = f / fr - 1
    assert np.max(np.abs(err)) < TOL, np.c_[fr, f, 100 * err]


def test_shear_switch_is_the_difference():
    """The no-shear chain sits 0.9 % above Timoshenko on the first mode (FE: 1.29 % at N = 16
    for the chain, 0.92 % between the FE models); with shear the chain is within 0.35 %."""
    c = load_reference_case()
    fr, f_shear = _pair(c, 0.0, shear=True)
    _, f_plain = _pair(c, 0.0, shear=False)
    assert abs(f_shear[0] / fr[0] - 1) < 3.5e-3
    assert f_plain[0] / fr[0] - 1 > 8e-3


def test_forward_backward_split_matches_fe_without_shear():
    """The first pair splits by gyroscopic coupling: backward below, forward above; the chain
    without shear at N = 16 against the FE model without shear: split within 3 %."""
    fr, f = _pair(load_reference_case(), 3600.0, shear=False)
    split_fe, split_mj = fr[1] - fr[0], f[1] - f[0]
    assert split_fe > 0.1
    assert split_mj == pytest.approx(split_fe, rel=0.03)


def test_forward_backward_split_with_shear():
    """Issue 11: every mode within 0.3 % of the Timoshenko FE model, the forward/backward split
    included, asserted where the split is large: the reference pump (grounded) at 3600 rpm, its
    first two pairs, at N = 24.  The second pair (404 / 425 Hz) is the impeller's tilt: its
    gyroscopic split, 21.65 Hz (5 % of the frequency), must itself be within 0.3 %.

    This holds because the disk turns with its section (psi, a tilt hinge on the segment's
    shear angle), as in the Timoshenko element; carried on the rigid segment (its slope) the
    split came out 12.6 % too large at N = 24 (18 % at N = 40: it did not converge).  Measured
    at N = 24: frequencies within 0.06 %, second split +0.19 % (+0.10 % before the zig-zag
    armature of issue 17, which turns with the shaft and adds a little split).  The first pair's split is tiny
    (0.235 Hz, 0.24 % of its frequency) and comes from the shaft's own rotary inertia, which
    still turns with the segment's slope: measured +3.5 % of the split, 8e-5 of the
    frequency, inside the 0.3 % on the modes asserted here."""
    c = load_reference_case()
    w = 3600.0 * np.pi / 30
    fr = modal_analysis(fe_system(c, shear=True, elements_per_shaft=120), w).frequency_hz[:4]
    f = linearize(build_spec(c, 24, unbalance=False, visual=False).compile(), w).frequencies_hz()[:4]
    np.testing.assert_allclose(f, fr, rtol=3e-3)
    split_fe, split_mj = fr[3] - fr[2], f[3] - f[2]
    print(f"modes {np.round(100 * (f / fr - 1), 3)} %; split of the {fr[2]:.0f}/{fr[3]:.0f} Hz pair {split_mj:.3f} Hz "
          f"against {split_fe:.3f} Hz ({100 * (split_mj / split_fe - 1):+.2f} %); first pair {f[1] - f[0]:.4f} against "
          f"{fr[1] - fr[0]:.4f} Hz")
    assert split_fe > 0.04 * fr[2]  # the gyroscopic split is large here
    assert split_mj == pytest.approx(split_fe, rel=3e-3)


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
