"""Tests of the FRF container (rotormj.frf.core.FRF): slicing, conversions, interpolation,
validation. Exact checks where the operation is exact; conversions are round trips through
two complex multiplications/divisions, so rtol 1e-14 (a few ulps)."""

import numpy as np
import pytest

from rotormj.errors import DOFError, FRFError
from rotormj.frf.core import FRF

F = np.array([1.0, 10.0, 50.0, 100.0])
OUTS = ("ib.y", "ib.z", "ob.y")
INS = ("ib.y", "ob.y")


def make(f=F, kind="receptance", seed=0):
    rng = np.random.default_rng(seed)
    h = rng.normal(size=(f.size, 3, 2)) + 1j * rng.normal(size=(f.size, 3, 2))
    return FRF(f, h, OUTS, INS, kind)


def test_arrays_readonly_and_copied():
    h = np.ones((4, 3, 2), complex)
    frf = FRF(F, h, OUTS, INS)
    h[0, 0, 0] = 5
    assert frf.h[0, 0, 0] == 1
    with pytest.raises(ValueError):
        frf.h[0, 0, 0] = 2
    with pytest.raises(ValueError):
        frf.freq_hz[0] = 2


def test_select_single_labels_keeps_3d_shape():
    frf = make()
    s = frf["ob.y", "ib.y"]
    assert s.h.shape == (4, 1, 1)
    assert s.outputs == ("ob.y",) and s.inputs == ("ib.y",)
    np.testing.assert_array_equal(s.h[:, 0, 0], frf.h[:, 2, 0])
    np.testing.assert_array_equal(frf.values("ob.y", "ib.y"), frf.h[:, 2, 0])


def test_select_reorders():
    frf = make()
    s = frf[["ob.y", "ib.y"], ["ob.y", "ib.y"]]
    assert s.h.shape == (4, 2, 2)
    np.testing.assert_array_equal(s.h[:, 0, 1], frf.h[:, 2, 0])
    np.testing.assert_array_equal(s.h[:, 1, 0], frf.h[:, 0, 1])
    all_rows = frf.select(inputs="ob.y")
    assert all_rows.h.shape == (4, 3, 1) and all_rows.outputs == OUTS


def test_unknown_label_is_dof_error_naming_it():
    frf = make()
    with pytest.raises(DOFError, match=r"'nope.y' not in this FRF"):
        frf["nope.y", "ib.y"]
    with pytest.raises(DOFError, match="input DOF 'ib.z'"):
        frf.values("ib.y", "ib.z")
    with pytest.raises(DOFError, match="index an FRF by"):
        frf["ib.y"]


@pytest.mark.parametrize("start", ["receptance", "mobility", "accelerance"])
def test_conversion_round_trip(start):
    frf = make(kind=start)
    order = ["receptance", "mobility", "accelerance"]
    i = order.index(start)
    cycle = order[i + 1:] + order[:i + 1]
    g = frf
    for k in cycle:
        g = g.to(k)
        assert g.kind == k
    np.testing.assert_allclose(g.h, frf.h, rtol=1e-14, atol=0)


def test_conversion_values():
    frf = make()
    w = 2 * np.pi * F[:, None, None]
    np.testing.assert_allclose(frf.to("mobility").h, 1j * w * frf.h, rtol=1e-15)
    np.testing.assert_allclose(frf.to("accelerance").h, -(w**2) * frf.h, rtol=1e-15)


def test_conversion_zero_hz_mobility_rejected():
    frf = make(f=np.array([0.0, 1.0, 2.0, 3.0]), kind="mobility")
    with pytest.raises(FRFError, match="0 Hz"):
        frf.to("receptance")
    with pytest.raises(FRFError, match="kind"):
        make().to("impedance")


def test_interpolate_linear_in_re_im():
    f = np.array([0.0, 10.0])
    h = np.array([1 + 2j, 3 - 2j]).reshape(2, 1, 1)
    frf = FRF(f, h, ("a.y",), ("a.y",))
    g = frf.interpolate(np.array([0.0, 2.5, 5.0, 10.0]))
    np.testing.assert_allclose(g.h[:, 0, 0], [1 + 2j, 1.5 + 1j, 2 + 0j, 3 - 2j], rtol=0, atol=1e-15)
    assert g.h.shape == (4, 1, 1) and g.outputs == ("a.y",)
    same = make().interpolate(F)
    np.testing.assert_array_equal(same.h, make().h)


def test_interpolate_outside_band_rejected():
    with pytest.raises(FRFError, match="outside the data"):
        make().interpolate(np.array([0.5, 2.0]))
    with pytest.raises(FRFError, match="outside the data"):
        make().interpolate(np.array([101.0]))


@pytest.mark.parametrize("f, h, outs, ins, kind, msg", [
    ([], np.zeros((0, 1, 1)), ("a",), ("a",), "receptance", "non-empty"),
    ([1.0, np.nan], np.zeros((2, 1, 1)), ("a",), ("a",), "receptance", r"freq_hz\[1\]: not finite"),
    ([-1.0, 1.0], np.zeros((2, 1, 1)), ("a",), ("a",), "receptance", r"freq_hz\[0\]: must be >= 0"),
    ([1.0, 1.0], np.zeros((2, 1, 1)), ("a",), ("a",), "receptance", r"freq_hz\[1\]: .*strictly increasing"),
    ([1.0, 2.0], np.zeros((2, 2, 1)), ("a",), ("a",), "receptance", "expected shape"),
    ([1.0], np.zeros((1, 2, 1)), ("a", "a"), ("b",), "receptance", r"outputs: duplicate DOF labels \['a'\]"),
    ([1.0, 2.0], np.array([0, np.inf]).reshape(2, 1, 1), ("a.y",), ("b.y",), "receptance",
     r"h\[1\] \(2 Hz\), DOF pair \(a.y, b.y\): not finite"),
    ([1.0], np.zeros((1, 1, 1)), ("a",), ("a",), "compliance", "kind"),
])
def test_validation_errors(f, h, outs, ins, kind, msg):
    with pytest.raises(FRFError, match=msg):
        FRF(np.array(f, float), h, outs, ins, kind)
