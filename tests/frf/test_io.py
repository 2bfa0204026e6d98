"""Tests of rotormj.frf.io: CSV, UFF dataset 58 and .npz readers/writers, and dispatch.

Round trips are exact where the format is (CSV re/im written with repr, npz, binary UFF);
ASCII UFF stores 12 significant digits (E20.11 -> rtol 1e-11) and magnitude/phase CSV goes
through exp(j*phase) (rtol 1e-13 of the largest magnitude). Every rejection checks that the
message names the line, record or DOF pair.
"""

import tempfile
from pathlib import Path

import numpy as np
import pyuff
import pytest
from hypothesis import given, settings, strategies as st

from rotormj.errors import FRFError
from rotormj.frf.core import FRF
from rotormj.frf.io import (
    read_csv, read_frf, read_npz, read_uff, write_csv, write_frf, write_npz, write_uff,
)

F = np.array([0.0, 5.0, 10.0, 20.0])
LABS = ("ib.y", "ob.z")


def make(f=F, kind="receptance", outs=LABS, ins=LABS, seed=0):
    rng = np.random.default_rng(seed)
    h = rng.normal(size=(len(f), len(outs), len(ins))) + 1j * rng.normal(size=(len(f), len(outs), len(ins)))
    return FRF(np.asarray(f, float), h * 1e-9, outs, ins, kind)


def put(tmp_path, text, name="f.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


# ------------------------------------------------------------------------------- hypothesis data

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
label = st.builds(lambda s, d: f"{s}.{d}",
                  st.text(alphabet="abcdefghijklmnopqrstuvwxyz0123456789_.-", min_size=1, max_size=6),
                  st.sampled_from(["y", "z", "ry", "rz"]))


@st.composite
def frfs(draw, bound=None):
    nf = draw(st.integers(1, 6))
    f = sorted(draw(st.sets(st.floats(0, 1e5, allow_nan=False), min_size=nf, max_size=nf)))
    outs = draw(st.lists(label, min_size=1, max_size=3, unique=True))
    ins = draw(st.lists(label, min_size=1, max_size=3, unique=True))
    n = nf * len(outs) * len(ins)
    val = finite if bound is None else st.floats(-bound, bound)
    re = draw(st.lists(val, min_size=n, max_size=n))
    im = draw(st.lists(val, min_size=n, max_size=n))
    h = (np.array(re) + 1j * np.array(im)).reshape(nf, len(outs), len(ins))
    return FRF(np.array(f), h, tuple(outs), tuple(ins))


# ------------------------------------------------------------------------------------------ CSV

@settings(max_examples=40, deadline=None)
@given(frfs())
def test_csv_round_trip_exact(frf):
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "x.csv"
        write_csv(frf, p)
        g = read_csv(p)
    assert g.outputs == frf.outputs and g.inputs == frf.inputs and g.kind == "receptance"
    np.testing.assert_array_equal(g.freq_hz, frf.freq_hz)
    np.testing.assert_array_equal(g.h, frf.h)


@settings(max_examples=25, deadline=None)
@given(frfs(bound=1e300))
def test_csv_round_trip_magphase(frf):
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "x.csv"
        write_csv(frf, p, form="magphase")
        g = read_csv(p)
    np.testing.assert_array_equal(g.freq_hz, frf.freq_hz)
    np.testing.assert_allclose(g.h, frf.h, rtol=0, atol=1e-13 * np.max(np.abs(frf.h)))


def test_csv_layout_and_comments(tmp_path):
    p = put(tmp_path, "\ufeff# a free comment\n# source = FE model v3\n\n"
                      "freq_hz, ib.y/ib.y.re, ib.y/ib.y.im\n1, 2e-9, -1e-9\n# mid comment\n2, 3e-9, 0\n\n")
    g = read_csv(p)
    assert g.h.shape == (2, 1, 1) and g.outputs == ("ib.y",)
    np.testing.assert_array_equal(g.h[:, 0, 0], [2e-9 - 1e-9j, 3e-9])
    assert g.meta["source"] == "FE model v3"


def test_csv_magphase_values(tmp_path):
    p = put(tmp_path, "freq_hz, a.y/a.y.mag, a.y/a.y.phase_deg\n1, 2, 90\n2, 1, -180\n")
    np.testing.assert_allclose(read_csv(p).h[:, 0, 0], [2j, -1], atol=1e-15)


@pytest.mark.parametrize("units, factor", [("m/N", 1.0), ("mm/N", 1e-3), ("um/N", 1e-6)])
def test_csv_length_units_to_si(tmp_path, units, factor):
    p = put(tmp_path, f"# units = {units}\nfreq_hz, a.y/a.y.re, a.y/a.y.im\n1, 3, 4\n")
    np.testing.assert_allclose(read_csv(p).h[0, 0, 0], (3 + 4j) * factor, rtol=1e-15)


@pytest.mark.parametrize("kind, units", [("mobility", "m/s/N"), ("accelerance", "m/s^2/N"),
                                         ("mobility", "mm/s/N"), ("accelerance", "mm/s2/N")])
def test_csv_mobility_accelerance_to_receptance(tmp_path, kind, units):
    frf = make(f=[1.0, 7.0, 30.0])
    src = frf.to(kind)
    factor = 1e-3 if units.startswith("mm") else 1.0
    rows = "\n".join(f"{float(f)!r}, " + ", ".join(f"{float(v.real / factor)!r}, {float(v.imag / factor)!r}"
                                            for v in src.h[k].ravel()) for k, f in enumerate(src.freq_hz))
    head = "freq_hz, " + ", ".join(f"{o}/{i}.re, {o}/{i}.im" for o in LABS for i in LABS)
    g = read_csv(put(tmp_path, f"# kind = {kind}\n# units = {units}\n{head}\n{rows}\n"))
    assert g.kind == "receptance" and g.meta["file_kind"] == kind
    np.testing.assert_allclose(g.h, frf.h, rtol=1e-14)


def test_csv_writes_mobility_and_reads_receptance(tmp_path):
    frf = make(f=[1.0, 2.0, 4.0])
    write_csv(frf.to("mobility"), tmp_path / "m.csv")
    assert "# units = m/s/N" in (tmp_path / "m.csv").read_text()
    np.testing.assert_allclose(read_csv(tmp_path / "m.csv").h, frf.h, rtol=1e-14)


def test_csv_zero_hz_mobility(tmp_path):
    text = "# kind = mobility\nfreq_hz, a.y/a.y.re, a.y/a.y.im\n0, 0, 0\n1, 0, 6.283185307179586\n"
    with pytest.raises(FRFError, match=r"line 3: a 0 Hz line in a mobility.*drop_zero_hz"):
        read_csv(put(tmp_path, text))
    g = read_csv(put(tmp_path, text), drop_zero_hz=True)
    np.testing.assert_array_equal(g.freq_hz, [1.0])
    np.testing.assert_allclose(g.h[0, 0, 0], 1.0, rtol=1e-15)
    # a receptance keeps its 0 Hz (static) line
    assert read_csv(put(tmp_path, text.replace("mobility", "receptance")), drop_zero_hz=True).nf == 2


def test_csv_symmetric_completion(tmp_path):
    text = ("freq_hz, a.y/a.y.re, a.y/a.y.im, a.y/b.y.re, a.y/b.y.im, b.y/b.y.re, b.y/b.y.im\n"
            "1, 1, 0, 2, 0, 3, 0\n")
    with pytest.raises(FRFError, match=r"missing DOF pair\(s\) b.y/a.y .*symmetric=True"):
        read_csv(put(tmp_path, text))
    g = read_csv(put(tmp_path, text), symmetric=True)
    np.testing.assert_array_equal(g.h[0].real, [[1, 2], [2, 3]])


BAD_CSV = [
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n2, nan, 0\n", r"line 3, column 2 \(a.y/a.y.re\): not finite"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n2, 1, inf\n", r"line 3, column 3 .*not finite"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n2, 1,\n", r"line 3, column 3 .*not a number: ''"),
    ("#c\nfreq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n2, abc, 0\n", r"line 4, column 2 .*not a number: 'abc'"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n1, 1, 0\n", r"line 3: frequencies must be strictly increasing"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n2, 1, 0\n\n1, 1, 0\n", r"line 4: frequencies must be strictly increasing"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n-1, 1, 0\n", r"line 2: negative frequency"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n2, 1, 0, 5\n", r"line 3: expected 3 columns .*got 4"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1\n", r"line 2: expected 3 columns .*got 2"),
    ("# units = in/N\nfreq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n", r"line 1: unknown units 'in/N'"),
    ("# kind = impedance\nfreq_hz, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n", r"line 1: unknown kind 'impedance'"),
    ("# kind = receptance\n# units = m/s/N\nfreq_hz, a.y/a.y.re\n", r"line 2: units 'm/s/N' are a mobility.*line 1"),
    ("freq_hz, a.y/a.y.real, a.y/a.y.im\n1, 1, 0\n", r"line 1, column 2: 'a.y/a.y.real' has an unknown suffix 'real'"),
    ("freq_hz, a.y.re, a.y.im\n1, 1, 0\n", r"line 1, column 2: 'a.y.re' is not <out>/<in>"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.phase_deg\n1, 1, 0\n", r"line 1: DOF pair a.y/a.y needs exactly"),
    ("freq_hz, a.y/a.y.re\n1, 1\n", r"line 1: DOF pair a.y/a.y needs exactly the columns a.y/a.y.re and a.y/a.y.im"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.re\n1, 1, 0\n", r"line 1: duplicate column 'a.y/a.y.re'"),
    ("#x\nfrequency, a.y/a.y.re, a.y/a.y.im\n1, 1, 0\n", r"line 2: first column must be 'freq_hz'"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im\n", r"no data lines after the header \(line 1\)"),
    ("# only comments\n", r"no header row"),
    ("freq_hz, a.y/a.y.re, a.y/a.y.im, b.y/b.y.re, b.y/b.y.im\n1, 1, 0, 1, 0\n",
     r"missing DOF pair\(s\) a.y/b.y, b.y/a.y"),
    ("freq_hz, a.y/a.y.mag, a.y/a.y.phase_deg\n1, 1, 0\n2, -1, 0\n", r"line 3, column 2 .*negative magnitude"),
    ("# units = mm/N\nfreq_hz, a.ry/a.y.re, a.ry/a.y.im\n1, 1, 0\n", r"line 1: scaled units 'mm/N' .*a.ry/a.y"),
]


@pytest.mark.parametrize("text, msg", BAD_CSV)
def test_csv_rejections_name_the_line(tmp_path, text, msg):
    with pytest.raises(FRFError, match=msg):
        read_csv(put(tmp_path, text))


def test_csv_message_names_the_file(tmp_path):
    with pytest.raises(FRFError, match=r"bad\.csv, line 2"):
        read_csv(put(tmp_path, "freq_hz, a.y/a.y.re, a.y/a.y.im\n1, x, 0\n", "bad.csv"))


def test_csv_writer_rejects_magnitude_overflow(tmp_path):
    frf = FRF([1.0], np.full((1, 1, 1), 1.5e308 + 1.5e308j), ("a.y",), ("a.y",))
    with pytest.raises(FRFError, match=r"DOF pair a.y/a.y: magnitude overflows"):
        write_csv(frf, tmp_path / "x.csv", form="magphase")


def test_csv_writer_rejects_bad_labels_and_form(tmp_path):
    with pytest.raises(FRFError, match=r"'a/b.y' cannot be written"):
        write_csv(FRF([1.0], np.ones((1, 1, 1)), ("a/b.y",), ("a.y",)), tmp_path / "x.csv")
    with pytest.raises(FRFError, match="form"):
        write_csv(make(), tmp_path / "x.csv", form="polar")


# ------------------------------------------------------------------------------------------ UFF

def rec58(rsp_node, rsp_dir, ref_node, ref_dir, data, x, func_type=4, ordinate=8, **kw):
    """A dataset 58 record built directly with pyuff (independent of write_uff)."""
    if np.iscomplexobj(np.asarray(data)) or not all(isinstance(v, float) for v in data):
        data = np.asarray(data, complex)
    return pyuff.prepare_58(func_type=func_type, rsp_node=rsp_node, rsp_dir=rsp_dir, ref_node=ref_node,
                            ref_dir=ref_dir, data=np.asarray(data), x=np.asarray(x, float),
                            abscissa_spacing=0, abscissa_spec_data_type=18, ordinate_spec_data_type=ordinate,
                            orddenom_spec_data_type=13, id1="test", rsp_ent_name="NONE",
                            ref_ent_name="NONE", **kw)


def pyuff_file(path, sets):
    pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
    return path


def test_uff_round_trip_ascii(tmp_path):
    frf = make(f=[0.0, 12.5, 25.0, 37.5, 50.0], outs=("ib.y", "ob.z", "ob.rz"), ins=("ib.y", "ob.z"))
    nodes = write_uff(frf, tmp_path / "a.uff")
    assert nodes == {1: "ib", 2: "ob"}
    g = read_uff(tmp_path / "a.uff", nodes)
    assert g.outputs == frf.outputs and g.inputs == frf.inputs
    np.testing.assert_array_equal(g.freq_hz, frf.freq_hz)
    np.testing.assert_allclose(g.h, frf.h, rtol=1e-11)


def test_uff_round_trip_binary_exact(tmp_path):
    frf = make(f=[0.1, 1.23456789, 2.0, 1000.000001])
    nodes = write_uff(frf, tmp_path / "a.uff", {10: "ib", 20: "ob"}, binary=True)
    assert nodes == {10: "ib", 20: "ob"}
    g = read_uff(tmp_path / "a.uff", nodes)
    np.testing.assert_array_equal(g.freq_hz, frf.freq_hz)
    np.testing.assert_array_equal(g.h, frf.h)


def test_uff_ascii_writer_refuses_colliding_frequencies(tmp_path):
    with pytest.raises(FRFError, match="6 significant digits.*binary=True"):
        write_uff(make(f=[1000.0001, 1000.0002]), tmp_path / "a.uff")


def test_uff_mobility_written_and_default_labels(tmp_path):
    frf = FRF([1.0, 2.0, 3.0], make(f=[1.0, 2.0, 3.0]).h, ("n3.y", "n7.z"), ("n3.y", "n7.z"))
    write_uff(frf.to("mobility"), tmp_path / "m.unv")
    g = read_uff(tmp_path / "m.unv")  # no map: "n<node>"
    assert g.outputs == ("n3.y", "n7.z") and g.kind == "receptance"
    np.testing.assert_allclose(g.h, frf.h, rtol=1e-10)


def test_uff_written_by_pyuff_directly(tmp_path):
    """Velocity records, negative directions, default and mapped labels, 2x1 matrix."""
    x = np.array([2.0, 4.0, 8.0])
    w = 2 * np.pi * x
    r11 = np.array([1 + 1j, 2 - 1j, 0.5j]) * 1e-8   # receptance ib.y/ib.y
    r21 = np.array([3 + 0j, -1j, 1 + 1j]) * 1e-8    # receptance ob.z/ib.y
    p = pyuff_file(tmp_path / "d.uff", [
        rec58(1, 2, 1, 2, 1j * w * r11, x, ordinate=11),
        rec58(2, -3, 1, 2, -1j * w * r21, x, ordinate=11),   # response along -Z: sign flips
    ])
    g = read_uff(p, {1: "ib", 2: "ob"})
    assert g.outputs == ("ib.y", "ob.z") and g.inputs == ("ib.y",) and g.h.shape == (3, 2, 1)
    np.testing.assert_allclose(g.h[:, 0, 0], r11, rtol=1e-11)
    np.testing.assert_allclose(g.h[:, 1, 0], r21, rtol=1e-11)
    assert read_uff(p).outputs == ("n1.y", "n2.z")


def test_uff_both_directions_negative_cancel(tmp_path):
    x = [1.0, 2.0]
    p = pyuff_file(tmp_path / "d.uff", [rec58(1, -2, 1, -2, [1 + 2j, 3 + 4j], x)])
    np.testing.assert_allclose(read_uff(p).h[:, 0, 0], [1 + 2j, 3 + 4j], rtol=1e-12)


def test_uff_accelerance_and_units_164(tmp_path):
    x = np.array([1.0, 2.0])
    w = 2 * np.pi * x
    r = np.array([1e-6 + 2e-6j, 3e-6 + 0j])  # m/N
    units = {"type": 164, "units_code": 5, "units_description": "mm (milli newton)", "temp_mode": 1,
             "length": 1000.0, "force": 1000.0, "temp": 1.0, "temp_offset": 273.15}
    # mm/mN == m/N: the factors cancel
    p = pyuff_file(tmp_path / "u.uff", [units, rec58(1, 2, 1, 2, -(w**2) * r, x, ordinate=12)])
    np.testing.assert_allclose(read_uff(p).h[:, 0, 0], r, rtol=1e-11)
    # mm and N: file value in mm/N (factor 1000 on length only)
    units_mmN = dict(units, units_code=9, force=1.0)
    p = pyuff_file(tmp_path / "v.uff", [units_mmN, rec58(1, 2, 1, 2, r * 1e3, x)])
    np.testing.assert_allclose(read_uff(p).h[:, 0, 0], r, rtol=1e-11)


def test_uff_unknown_ordinate_needs_kind(tmp_path):
    x = [1.0, 2.0]
    p = pyuff_file(tmp_path / "k.uff", [rec58(1, 2, 1, 2, [1j, 2j], x, ordinate=0)])
    with pytest.raises(FRFError, match=r"record 0: ordinate specific data type 0 .*pass kind="):
        read_uff(p)
    assert read_uff(p, kind="receptance").h[1, 0, 0] == 2j
    p2 = pyuff_file(tmp_path / "k2.uff", [rec58(1, 2, 1, 2, [1j, 2j], x, ordinate=11)])
    with pytest.raises(FRFError, match=r"record 0: the record is a mobility .*kind='receptance'"):
        read_uff(p2, kind="receptance")


def test_uff_zero_hz_accelerance(tmp_path):
    p = pyuff_file(tmp_path / "z.uff", [rec58(1, 2, 1, 2, [0j, -1 + 0j], [0.0, 1.0], ordinate=12)])
    with pytest.raises(FRFError, match=r"record 0: a 0 Hz line in a accelerance.*drop_zero_hz"):
        read_uff(p)
    g = read_uff(p, drop_zero_hz=True)
    np.testing.assert_allclose(g.h[:, 0, 0], [1 / (2 * np.pi) ** 2], rtol=1e-11)


def test_uff_skip_other_functions(tmp_path):
    x = [1.0, 2.0]
    p = pyuff_file(tmp_path / "c.uff", [rec58(1, 2, 1, 2, [1j, 2j], x),
                                        rec58(1, 2, 1, 2, [1.0 + 0j, 1.0 + 0j], x, func_type=6)])
    with pytest.raises(FRFError, match=r"record 1: unsupported function type 6 \(coherence\)"):
        read_uff(p)
    assert read_uff(p, skip_other_functions=True).h.shape == (2, 1, 1)


def _bad_uff_cases():
    x = [1.0, 2.0, 3.0]
    d = [1j, 2j, 3j]
    return [
        ([rec58(1, 2, 1, 2, d, x, func_type=1)], {}, r"record 0: unsupported function type 1 \(time response\)"),
        ([rec58(1, 2, 1, 2, d, x), rec58(2, 2, 2, 2, d, x)], {},
         r"missing DOF pair\(s\) n1.y/n2.y, n2.y/n1.y"),
        ([rec58(1, 2, 1, 2, d, x), rec58(1, 3, 1, 2, d, [1.0, 2.0, 3.5])], {},
         r"record 1: frequency axis does not match record 0 \(sample 2"),
        ([rec58(1, 2, 1, 2, d, x), rec58(1, 3, 1, 2, d[:2], x[:2])], {},
         r"record 1: frequency axis has 2 lines, record 0 has 3"),
        ([rec58(1, 2, 1, 2, d, x), rec58(1, 2, 1, -2, d, x)], {}, r"record 1: duplicate DOF pair n1.y/n1.y \(also record 0\)"),
        ([rec58(1, 1, 1, 2, d, x)], {}, r"record 0 \(response\): direction 1 \(X \(axial\)\)"),
        ([rec58(1, 2, 4, 2, d, x)], {"node_labels": {1: "ib"}}, r"record 0 \(reference\): node 4 not in node_labels"),
        ([rec58(1, 2, 1, 2, [1.0, 2.0, 3.0], x)], {}, r"record 0: ordinate data type 4 is real"),
        ([rec58(1, 2, 1, 2, d, x, ordinate=2)], {}, r"record 0: ordinate specific data type 2"),
        ([rec58(1, 2, 1, 2, d, [3.0, 2.0, 1.0])], {}, r"record 0: frequencies must be strictly increasing"),
    ]


@pytest.mark.parametrize("case", range(len(_bad_uff_cases())))
def test_uff_rejections_name_the_record(tmp_path, case):
    sets, kw, msg = _bad_uff_cases()[case]
    p = pyuff_file(tmp_path / "bad.uff", sets)
    with pytest.raises(FRFError, match=msg):
        read_uff(p, **kw)


def test_uff_nan_names_record_and_sample(tmp_path):
    # pyuff does not write NaN itself: patch one value of a valid file into "nan"
    p = pyuff_file(tmp_path / "n.uff", [rec58(1, 2, 1, 2, [1j, 2j, 3j], [1.0, 2.0, 3.0]),
                                        rec58(1, 3, 1, 2, [1j, 7.5 + 2j, 3j], [1.0, 2.0, 3.0])])
    text = p.read_text()
    assert text.count("%20.11e" % 7.5) == 1
    p.write_text(text.replace("%20.11e" % 7.5, "%20s" % "nan"))
    with pytest.raises(FRFError, match=r"record 1, DOF pair n1.z/n1.y: sample 1 \(2 Hz\) is not finite"):
        read_uff(p)


def test_uff_record_index_counts_all_datasets(tmp_path):
    units = {"type": 164, "units_code": 1, "units_description": "SI", "temp_mode": 1,
             "length": 1.0, "force": 1.0, "temp": 1.0, "temp_offset": 273.15}
    p = pyuff_file(tmp_path / "b.uff", [units, rec58(1, 2, 1, 2, [1j, 2j], [1.0, 2.0], func_type=6)])
    with pytest.raises(FRFError, match=r"b\.uff, record 1: unsupported function type 6"):
        read_uff(p)


def test_uff_no_records_and_bad_labels(tmp_path):
    (tmp_path / "e.uff").write_text("nothing here\n")
    with pytest.raises(FRFError, match="no dataset 58"):
        read_uff(tmp_path / "e.uff")
    with pytest.raises(FRFError, match=r"'ib.x' is not <station>"):
        write_uff(FRF([1.0, 2.0], np.ones((2, 1, 1)), ("ib.x",), ("ib.y",)), tmp_path / "w.uff")
    with pytest.raises(FRFError, match=r"station 'ob' not in node_labels"):
        write_uff(make(), tmp_path / "w.uff", {1: "ib"})


# ------------------------------------------------------------------------------------------ npz

@settings(max_examples=40, deadline=None)
@given(frfs())
def test_npz_round_trip_bit_exact(frf):
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "x.npz"
        write_npz(frf, p)
        g = read_npz(p)
    assert g.outputs == frf.outputs and g.inputs == frf.inputs and g.kind == frf.kind
    assert g.freq_hz.tobytes() == frf.freq_hz.tobytes()
    assert g.h.tobytes() == frf.h.tobytes()


def test_npz_mobility_converted(tmp_path):
    frf = make(f=[1.0, 2.0])
    write_npz(frf.to("mobility"), tmp_path / "m.npz")
    np.testing.assert_allclose(read_npz(tmp_path / "m.npz").h, frf.h, rtol=1e-14)
    write_npz(make(kind="mobility"), tmp_path / "z.npz")  # F starts at 0 Hz
    with pytest.raises(FRFError, match=r"key 'freq_hz': a 0 Hz line"):
        read_npz(tmp_path / "z.npz")
    assert read_npz(tmp_path / "z.npz", drop_zero_hz=True).nf == 3


def test_npz_rejections_name_the_key(tmp_path):
    np.savez(tmp_path / "a.npz", freq_hz=F, h=make().h, outputs=np.array(LABS))
    with pytest.raises(FRFError, match=r"missing key\(s\) \['inputs', 'kind'\]"):
        read_npz(tmp_path / "a.npz")
    np.savez(tmp_path / "b.npz", freq_hz=F, h=make().h, outputs=np.array(LABS, dtype=object),
             inputs=np.array(LABS), kind=np.array("receptance"))
    with pytest.raises(FRFError, match="Python objects"):
        read_npz(tmp_path / "b.npz")
    np.savez(tmp_path / "c.npz", freq_hz=F, h=make().h, outputs=np.array(LABS), inputs=np.array(LABS),
             kind=np.array("stiffness"))
    with pytest.raises(FRFError, match=r"key 'kind': .*'stiffness'"):
        read_npz(tmp_path / "c.npz")
    np.savez(tmp_path / "d.npz", freq_hz=F, h=make().h[:, :1], outputs=np.array(LABS), inputs=np.array(LABS),
             kind=np.array("receptance"))
    with pytest.raises(FRFError, match=r"d\.npz: h: expected shape"):
        read_npz(tmp_path / "d.npz")


# ------------------------------------------------------------------------------------- dispatch

@pytest.mark.parametrize("suffix", [".csv", ".CSV", ".uff", ".unv", ".npz"])
def test_read_frf_dispatch(tmp_path, suffix):
    frf = make(f=[1.0, 2.0, 3.0])
    p = tmp_path / f"x{suffix}"
    nodes = write_frf(frf, p)
    kw = {"node_labels": nodes} if suffix in (".uff", ".unv") else {}
    g = read_frf(p, **kw)
    np.testing.assert_allclose(g.h, frf.h, rtol=1e-11)
    assert g.outputs == frf.outputs


def test_read_frf_unknown_suffix_and_keyword(tmp_path):
    with pytest.raises(FRFError, match=r"x\.mat: unknown FRF file type '.mat'; expected .csv, .uff, .unv or .npz"):
        read_frf(tmp_path / "x.mat")
    write_csv(make(), tmp_path / "x.csv")
    with pytest.raises(FRFError, match="node_labels"):
        read_frf(tmp_path / "x.csv", node_labels={1: "a"})
