"""Support matrices from measured files: node maps, unmeasured pairs, reciprocity (rotormj.frf.assemble)."""

import numpy as np
import pytest

from rotormj.errors import CaseError, FRFError
from rotormj.frf.assemble import parse_node_map, read_support_frf
from rotormj.frf.core import FRF
from rotormj.frf.io import read_uff, write_csv, write_uff
from tests.impact_files import noisy, write_test_system_uff

LABELS = ("de.y", "pe.y", "de.z", "pe.z")


def symmetric_support(f, seed=0):
    """A reciprocal 4x4 receptance from a random modal model, uncoupled in y and z (m/N)."""
    rng = np.random.default_rng(seed)
    w = 2 * np.pi * np.asarray(f)[:, None]
    h = np.zeros((len(f), 4, 4), complex)
    for blk in ((0, 1), (2, 3)):
        wn = 2 * np.pi * np.array([90.0, 160.0, 240.0]) * (1 + 0.1 * blk[0])
        phi = rng.uniform(0.05, 0.2, (3, 2))
        den = wn**2 - w**2 + 2j * 0.02 * wn * w
        h[np.ix_(range(len(f)), blk, blk)] = np.einsum("mi,fm,mj->fij", phi, 1 / den, phi)
    return FRF(f, h, LABELS, LABELS)


F = 2.0 + 2.0 * np.arange(150)


def test_own_uff_reads_back_with_its_names(tmp_path):
    """write_uff records the station names (record line 1); read_uff without a map restores them."""
    frf = symmetric_support(F)
    nodes = write_uff(frf, tmp_path / "own.uff")
    assert sorted(nodes.values()) == ["de", "pe"]          # other readers see node numbers
    g = read_uff(tmp_path / "own.uff")
    assert g.outputs == LABELS and g.inputs == LABELS
    np.testing.assert_allclose(g.h, frf.h, rtol=1e-11)     # ASCII stores 12 digits
    assert g.meta["node_numbers"] == {v: k for k, v in nodes.items()}


def test_same_direction_pairs_one_triangle_filled(tmp_path):
    """Upper triangle of same-direction pairs only: transposes by reciprocity, y-z cross terms zero;
    the result equals the full symmetric matrix and the notes say both."""
    frf = symmetric_support(F)
    pairs = [(o, i) for a, o in enumerate(LABELS) for i in LABELS[a:] if o[-1] == i[-1]]
    write_test_system_uff(tmp_path / "t.uff", frf, {"de": 11, "pe": 12}, pairs=pairs, negative=("pe.z",),
                          coherence=True)
    d = read_support_frf(tmp_path / "t.uff", {11: "de", 12: "pe"})
    assert d.labels == LABELS and d.uncoupled_yz and d.missing == ()
    np.testing.assert_allclose(d.frf.h, frf.h, rtol=1e-10, atol=1e-12 * np.abs(frf.h).max())
    text = " ".join(d.notes)
    assert "reciprocity" in text and "uncoupled" in text and "coherence" in text
    assert len(d.skipped) == len(pairs)
    # strict: the same file leaves the transposes and the y-z terms missing
    s = read_support_frf(tmp_path / "t.uff", {11: "de", 12: "pe"}, pairs="strict")
    assert "pe.y/de.y" in s.missing and "de.y/de.z" in s.missing
    with pytest.raises(FRFError, match=r"de\.y/pe\.y.*not measured"):
        s.require(LABELS, "couple")


def test_driving_points_only_leave_transfers_missing(tmp_path):
    frf = symmetric_support(F)
    for lab in ("de.y", "pe.y"):
        write_csv(frf.select(lab, lab), tmp_path / f"{lab}.csv")
    d = read_support_frf([tmp_path / "de.y.csv", tmp_path / "pe.y.csv"])
    assert d.driving_points() == ("de.y", "pe.y") and d.is_missing("de.y", "pe.y")
    np.testing.assert_array_equal(d.frf.values("pe.y", "pe.y"), frf.values("pe.y", "pe.y"))


def test_multi_reference_noise_reciprocity_error_and_symmetric_part(tmp_path):
    """H_ab and H_ba with independent 1 % noise: the reported error is sqrt(2) x 1 % (the rms of
    the difference of two independent 1 % errors, relative to the rms level), and the symmetric
    part is closer to the truth than either measurement (by sqrt(2) on average)."""
    f = np.linspace(2.0, 400.0, 4000)
    frf = symmetric_support(f)
    rng = np.random.default_rng(3)
    write_csv(FRF(f, noisy(np.array(frf.h), 0.01, rng), LABELS, LABELS), tmp_path / "n.csv")
    d = read_support_frf(tmp_path / "n.csv")
    e = d.reciprocity_error["de.y/pe.y"]["rms"]
    np.testing.assert_allclose(e, np.sqrt(2) * 0.01, rtol=0.05)   # 4000 lines: ~1.1 % sampling error
    assert "de.y/de.z" not in d.reciprocity_error                # zero both ways: left out
    true = frf.values("de.y", "pe.y")
    err_sym = np.sqrt(np.mean(np.abs(d.frf.values("de.y", "pe.y") - true) ** 2))
    raw = read_support_frf(tmp_path / "n.csv", pairs="strict").frf.values("de.y", "pe.y")
    err_raw = np.sqrt(np.mean(np.abs(raw - true) ** 2))
    assert err_sym < err_raw / 1.3


def test_g_units_and_node_map_errors(tmp_path):
    frf = symmetric_support(F)
    write_test_system_uff(tmp_path / "g.uff", frf, {"de": 1, "pe": 2}, pairs=[("de.y", "de.y")], g_units=True,
                          coherence=False)
    d = read_support_frf(tmp_path / "g.uff", {1: "de"})
    np.testing.assert_allclose(d.frf.values("de.y", "de.y"), frf.values("de.y", "de.y"), rtol=1e-10)
    with pytest.raises(FRFError, match=r"node\(s\) \[7\] not in"):
        read_support_frf(tmp_path / "g.uff", {1: "de", 7: "pe"})
    assert parse_node_map("11=de, 12=pe") == {11: "de", 12: "pe"}
    with pytest.raises(FRFError, match="NODE=STATION"):
        parse_node_map("11:de")
    with pytest.raises(FRFError, match="already node 11"):
        parse_node_map("11=de,12=de")
    with pytest.raises(FRFError, match="integers"):
        parse_node_map("x=de")


def test_case_support_nodes_key(tmp_path):
    from rotormj.case.loader import load_case, loads_case, reference_rotor_case_text
    from rotormj.case.writer import case_to_toml

    text = reference_rotor_case_text() + '\n[support]\nsource = "frf"\nfile = "s.uff"\nnodes = {11 = "ib", 12 = "ob"}\n'
    (tmp_path / "c.toml").write_text(text)
    c = load_case(tmp_path / "c.toml")
    assert c.support.nodes == {11: "ib", 12: "ob"} and c.support.pairs == "fill"
    again = loads_case(case_to_toml(c))
    assert again.support.nodes == c.support.nodes
    with pytest.raises(CaseError, match=r"support\.nodes\.x: node numbers must be integers"):
        loads_case(text.replace("11 = ", "x = "))
    with pytest.raises(CaseError, match=r"support\.pairs"):
        loads_case(text + 'pairs = "guess"\n')
