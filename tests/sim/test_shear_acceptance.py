"""Issue 11, shear in the MuJoCo shaft: the linearised model at the DEFAULT segment count
(`rotormj.sim.segments.default_segments`), at rest and at the top speed, has every mode below
1.5x the top speed within 0.3 % of the Timoshenko FE model (forward/backward split included:
at speed the modes are paired in order, so a wrong split shows as an error of one of them).

Reference: the Timoshenko FE model (Cowper's kappa, the same sections, bearings and chains) on
a 120-element mesh, finer than the 80 elements the segment choice uses, so the check is not
the choice's own.  Cases: the reference pump on its grounded ball bearings, the reference pump
on its default support (chains fitted to the pedestal FE model), and a short thick rotor
(L/d = 5, `rotormj.sim.cases.short_thick_rotor_case`) where shear moves the first mode by 3.7 %.
"""

import numpy as np
import pytest

from rotormj.case.loader import load_reference_case, load_reference_rotor_case
from rotormj.mjcf.generator import build_spec
from rotormj.sim.cases import short_thick_rotor_case
from rotormj.sim.segments import default_segments, mode_errors, reference_modes

TOL = 3e-3  # issue 11
CASES = {"rigid": load_reference_rotor_case, "pedestal": load_reference_case, "short_thick": short_thick_rotor_case}


@pytest.fixture(scope="module", params=list(CASES))
def case_and_n(request):
    case = CASES[request.param]()
    return request.param, case, default_segments(case)


def test_default_segments_match_timoshenko(case_and_n):
    name, case, n = case_and_n
    refs = reference_modes(case, elements_per_shaft=120)
    assert all(f.size >= 2 for f in refs.values()), refs  # the check covers something at each speed
    m = build_spec(case, n, unbalance=False, visual=False).compile()
    worst = mode_errors(m, refs)
    print(f"{name}: default N = {n}, worst mode error {100 * worst:.3f} %")
    assert worst < TOL, (name, n, worst)


def test_short_thick_rotor_needs_shear():
    """Shear moves the first mode by >= 3 % on this rotor (FE with against without shear), and
    the chain without shear at the default N misses Timoshenko by about as much."""
    case = short_thick_rotor_case()
    with_shear = reference_modes(case, shear=True)[0.0]
    without = reference_modes(case, shear=False)[0.0]
    assert without[0] / with_shear[0] - 1 >= 0.03
    n = default_segments(case)
    plain = build_spec(case, n, unbalance=False, visual=False, shear=False).compile()
    assert mode_errors(plain, reference_modes(case)) > 0.03
