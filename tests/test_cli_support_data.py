"""Support data as users bring it, through the CLI only: node maps, single-channel files,
files written by rotormj and by a test system (pyuff), missing pairs."""

import json

import numpy as np
from click.testing import CliRunner

from rotormj.cli import cli
from rotormj.frf.core import FRF
from rotormj.frf.io import write_csv, write_uff
from rotormj.supports.chains import Chain, chain_matrices, modal_damping_matrix, receptance_from_matrices
from tests.impact_files import write_test_system_uff


def run(*args):
    r = CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)
    return r


CHAIN = Chain([20.0, 60.0, 150.0], [3e7, 6e7, 2e8])   # modes 108.2, 204.5, 257.6 Hz


def test_single_channel_uff_gives_its_chain(tmp_path):
    """One accelerance record (node 7, transducer in -y, mm/s^2/N with a dataset 164, lines from
    2 Hz, a coherence beside it): its chain without a case, named by the node map. Reference:
    the chain the data were computed from (2 % modal damping); noise-free data, so the masses
    and springs come back to the 12 digits ASCII UFF stores, well inside 1e-6."""
    f = 2.0 + 1.2 * np.arange(290)
    M, _, K = chain_matrices(CHAIN)
    h = receptance_from_matrices(M, modal_damping_matrix(CHAIN, 0.02), K, f)
    frf = FRF(f, h[:, None, None], ("n7.y",), ("n7.y",))
    write_test_system_uff(tmp_path / "one.uff", frf, {"n7": 7}, negative=("n7.y",))
    r = run("fit-support", "--frf", tmp_path / "one.uff", "--json")
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert list(doc["chains"]) == ["n7.y"]
    np.testing.assert_allclose(doc["chains"]["n7.y"]["mass_kg"], CHAIN.mass_kg, rtol=1e-6)
    np.testing.assert_allclose(doc["chains"]["n7.y"]["stiffness_n_per_m"], CHAIN.stiffness_n_per_m, rtol=1e-6)
    assert doc["data"]["skipped_records"][0]["function"] == "coherence"
    r = run("fit-support", "--frf", tmp_path / "one.uff", "--node-map", "7=de", "--json")
    assert list(json.loads(r.stdout)["chains"]) == ["de.y"]


def test_coupled_without_transfer_term_is_an_error(tmp_path):
    f = 2.0 + 1.2 * np.arange(40)
    h1 = receptance_from_matrices(*chain_matrices(CHAIN), f)
    for k, lab in enumerate(("de.y", "pe.y")):
        write_csv(FRF(f, h1[:, None, None], (lab,), (lab,)), tmp_path / f"{k}.csv")
    r = run("fit-support", "--frf", tmp_path / "0.csv", "--frf", tmp_path / "1.csv", "--combine", "coupled")
    assert r.exit_code == 2
    assert "transfer FRF de.y/pe.y" in r.output and "--combine driving" in r.output


def test_couple_from_own_and_test_system_uff_equals_the_case_support(tmp_path):
    """The pedestal support written by rotormj (names recorded) and by a test system (node
    numbers 11/12, same-direction pairs only, upper triangle, accelerance in mm/s^2/N, ob.z
    transducer reversed) couple to the same receptance as the case's own support model: the
    pedestal is symmetric about x-z (no y-z terms) and reciprocal, so filling is exact; the
    file grid is the coupling grid, so no interpolation error. Tolerance 1e-9: ASCII UFF
    stores 12 digits."""
    from rotormj.case.loader import load_reference_case
    from rotormj.supports.sources import support_frf

    c = load_reference_case()
    freq = 3.0 * np.arange(1, 101)                      # couple's grid for --to-hz 300 --lines 100
    sup = support_frf(c, freq)
    write_uff(sup, tmp_path / "own.uff")
    labels = sup.outputs
    pairs = [(o, i) for a, o in enumerate(labels) for i in labels[a:] if o[-1] == i[-1]]
    write_test_system_uff(tmp_path / "ts.uff", sup, {"ib": 11, "ob": 12}, pairs=pairs, negative=("ob.z",))
    common = ("--to-hz", 300, "--lines", 100, "--out", "impeller.y", "--in", "impeller.y", "--json")
    ref = json.loads(run("couple", *common).stdout)["pairs"][0]
    for extra in (("--support-frf", tmp_path / "own.uff"),
                  ("--support-frf", tmp_path / "ts.uff", "--node-map", "11=ib,12=ob")):
        r = run("couple", *common, *extra)
        assert r.exit_code == 0, r.output
        got = json.loads(r.stdout)["pairs"][0]
        np.testing.assert_allclose(np.array(got["real"]) + 1j * np.array(got["imag"]),
                                   np.array(ref["real"]) + 1j * np.array(ref["imag"]), rtol=1e-9)
    # without the map the stations are n11/n12 and the coupling says what it lacks
    r = run("couple", *common, "--support-frf", tmp_path / "ts.uff")
    assert r.exit_code == 2 and "no FRF for ib.y" in r.output and "--node-map" in r.output


# ------------------------------------------------------------------ impact test, 1 % noise
FREQ_HZ = [110.0, 230.0, 420.0, 150.0, 300.0, 520.0]
SHAPES = [[0.05, 0.04, 0, 0], [0.06, -0.015, 0, 0], [0.03, 0.05, 0, 0],
          [0, 0, 0.04, 0.035], [0, 0, 0.05, -0.01], [0, 0, 0.02, 0.045]]


def test_impact_test_files_through_the_cli(tmp_path):
    """A 2-bearing support (modal model: 3 y and 3 z modes, 2 % damping, mass-normalised shapes)
    measured as an impact test: same-direction pairs both ways with independent 1 % noise,
    written by pyuff as a test system does (nodes 11/12, ob.z reversed, accelerance in mm/s^2/N
    with a dataset 164, lines from 2 Hz, a coherence per FRF), and the same noisy receptances as
    a named SI CSV. Through the CLI only:
    - the UFF gives the chains and couplings of the CSV (same numbers after conversion: 1e-6);
    - the identified modes match the model within 5 of their standard errors;
    - the coupling matches the exact modal support within the noise (rms 2.5 %, noise 1 %);
    - the reported reciprocity error is the noise's sqrt(2) x 1 % (20 % tolerance, 700 lines)."""
    from rotormj.case.loader import loads_case, reference_rotor_case_text
    from rotormj.supports.sources import support_frf
    from tests.impact_files import noisy

    text = reference_rotor_case_text() + (
        f'\n[support]\nsource = "modal"\ndrop_unrealizable = true\n[support.modal]\nfrequency_hz = {FREQ_HZ}\n'
        f'damping_ratio = 0.02\ndofs = ["ib.y", "ob.y", "ib.z", "ob.z"]\nshapes = {SHAPES}\n')
    (tmp_path / "modal.toml").write_text(text)
    f = 2.0 + 1.0 * np.arange(699)
    exact = support_frf(loads_case(text), f)
    nz = FRF(f, noisy(np.array(exact.h), 0.01, np.random.default_rng(7)), exact.outputs, exact.inputs)
    write_csv(nz, tmp_path / "imp.csv")
    same = [(o, i) for o in nz.outputs for i in nz.inputs if o[-1] == i[-1]]
    write_test_system_uff(tmp_path / "imp.uff", nz, {"ib": 11, "ob": 12}, pairs=same, negative=("ob.z",))
    uff = ("--frf", tmp_path / "imp.uff", "--node-map", "11=ib,12=ob")
    a = json.loads(run("fit-support", *uff, "--drop-unrealizable", "--equivalent", "chains", "--json").stdout)
    b = json.loads(run("fit-support", "--frf", tmp_path / "imp.csv", "--drop-unrealizable", "--equivalent", "chains",
                       "--json").stdout)
    assert set(a["chains"]) == {"ib.y", "ob.y", "ib.z", "ob.z"} == set(b["chains"])
    for lab in a["chains"]:
        for key in ("mass_kg", "stiffness_n_per_m"):
            np.testing.assert_allclose(a["chains"][lab][key], b["chains"][lab][key], rtol=1e-6)
    rec = a["data"]["reciprocity_error"]["ib.y/ob.y"]["rms"]
    np.testing.assert_allclose(rec, np.sqrt(2) * 0.01, rtol=0.2)
    assert a["data"]["uncoupled_yz"] and a["data"]["skipped_records"]
    # every model mode is identified in the driving-point-plus-transfer FRF of some bearing,
    # within 5 standard errors in frequency and damping
    for lab, fr in (("y", FREQ_HZ[:3]), ("z", FREQ_HZ[3:])):
        found = [m for k, ms in a["modes"].items() if k.endswith("." + lab) for m in ms]
        for f0 in fr:
            m = min(found, key=lambda m: abs(m["frequency_hz"] - f0))
            assert abs(m["frequency_hz"] - f0) < 5 * m["frequency_std_hz"] + 1e-9 * f0, (lab, f0, m)
            assert abs(m["damping_ratio"] - 0.02) < 5 * m["damping_ratio_std"], (lab, f0, m)
    assert set(a["entry_fit_error_db"]) >= {"ib.y/ob.y", "ob.z/ob.z"}
    assert all(e["rms"] < 0.2 for e in a["entry_fit_error_db"].values())   # 1 % noise is 0.09 dB
    # couplings: on the data's lines (no interpolation), impeller driving point
    common = (tmp_path / "modal.toml", "--to-hz", 300, "--lines", 150, "--json")
    ref = json.loads(run("couple", *common).stdout)["pairs"][0]
    hu = json.loads(run("couple", *common, "--support-frf", tmp_path / "imp.uff", "--node-map", "11=ib,12=ob")
                    .stdout)["pairs"][0]
    hc = json.loads(run("couple", *common, "--support-frf", tmp_path / "imp.csv").stdout)["pairs"][0]
    z = {k: np.array(p["real"]) + 1j * np.array(p["imag"]) for k, p in (("ref", ref), ("uff", hu), ("csv", hc))}
    np.testing.assert_allclose(z["uff"], z["csv"], rtol=1e-9)
    rel = np.abs(z["uff"] - z["ref"]) / np.abs(z["ref"])
    assert np.sqrt(np.mean(rel**2)) < 0.025
