"""The built-in pedestal takes the case's bearing names (issue 15 item 16: it silently needed
bearings named `ib` and `ob`, "DOF 'outb.y' not in this structure model")."""

import numpy as np
import pytest

import rotormj
from rotormj.case.loader import builtin_case_path, loads_case
from rotormj.errors import CaseError

PUMP = builtin_case_path("reference_pump").read_text()


def _renamed(first: str, second: str):
    # the pump's bearings are ib (first [[bearing]]) and ob (second); renaming changes no physics
    text = PUMP.replace('name = "ib"', 'name = "@1"').replace('name = "ob"', 'name = "@2"')
    return loads_case(text.replace("@1", first).replace("@2", second))


def test_any_two_bearing_names_give_the_same_model():
    ref = rotormj.modal(None, modes=6, speed_rpm=3000).per_speed[0].frequency_hz
    case = _renamed("de", "nde")
    got = rotormj.modal(case, modes=6, speed_rpm=3000).per_speed[0].frequency_hz
    np.testing.assert_allclose(got, ref, rtol=1e-12)
    from rotormj.supports.sources import support_structure

    assert support_structure(case).ports == ("de.y", "nde.y", "de.z", "nde.z")
    # the coupled FRF at a housing is the pump's, under the case's name
    a = rotormj.couple(case, outputs="nde.housing.y", inputs="impeller.y", lines=40).h_m_per_n
    b = rotormj.couple(None, outputs="ob.housing.y", inputs="impeller.y", lines=40).h_m_per_n
    np.testing.assert_allclose(a, b, rtol=1e-12)


def test_housings_by_order_documented_map():
    from rotormj.supports.sources import pedestal_housing_map

    assert pedestal_housing_map(_renamed("de", "nde")) == {"ib": "de", "ob": "nde"}
    assert pedestal_housing_map(_renamed("ob", "ib")) == {"ib": "ib", "ob": "ob"}


def test_pedestal_needs_two_bearings_and_says_so():
    # drop the second [[bearing]] table (up to the next table header)
    i = PUMP.index("[[bearing]]", PUMP.index("[[bearing]]") + 1)
    j = PUMP.index("\n[", i)
    case = loads_case(PUMP[:i] + PUMP[j + 1:])
    assert [b.name for b in case.bearings] == ["ib"]
    with pytest.raises(CaseError, match=r'support.source: the built-in "pedestal" support has two bearing housings '
                                         r"\(ib, ob\); the case has 1 bearing\(s\) \(ib\)"):
        rotormj.modal(case, modes=2)
