"""DOF labels of frf/couple: the bearing's outer end is `<bearing>.housing.<d>`; the logs'
old name `<bearing>.support.<d>` is accepted as an alias (issue 16 item 10)."""

import numpy as np

import rotormj


def test_support_is_an_alias_of_housing():
    new = rotormj.couple(outputs="ib.housing.y", lines=30)
    old = rotormj.couple(outputs="ib.support.y", lines=30)
    assert old.outputs == ("ib.housing.y",)
    np.testing.assert_array_equal(old.h_m_per_n, new.h_m_per_n)
    # the improved model names the same point the same way
    imp = rotormj.frf(outputs="ib.support.y", lines=30)
    assert imp.outputs == ("ib.housing.y",)
