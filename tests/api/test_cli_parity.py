"""Command by command: the API result's ``to_dict()`` is the CLI's ``--json`` document on the
same case and options (the CLI runs in-process through click's runner)."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

import rotormj
from rotormj.cli import _expand_multi, cli


def cli_json(*args):
    r = CliRunner().invoke(cli, _expand_multi(list(args) + ["--json"]), catch_exceptions=False)
    assert r.exit_code == 0, r.output
    return json.loads(r.stdout)


def same(api_doc, cli_doc):
    # to_dict() is plain JSON data: equal after a JSON round trip, and to the CLI's document
    assert json.loads(json.dumps(api_doc, allow_nan=False)) == api_doc
    assert api_doc == cli_doc


@pytest.fixture(scope="module")
def table4_file(tmp_path_factory):
    from tests.conftest import table4_case_text

    p = tmp_path_factory.mktemp("case") / "t4.toml"
    p.write_text(table4_case_text(beta_s=3e-4))
    return p


def test_modal():
    same(rotormj.modal(speed_rpm=[0, 3600], modes=3).to_dict(),
         cli_json("modal", "--speed-rpm", "0", "3600", "--modes", "3"))


def test_modal_other_case_and_model(table4_file):
    same(rotormj.modal(table4_file, modes=2, model="rotor").to_dict(),
         cli_json("modal", str(table4_file), "--modes", "2", "--model", "rotor"))


def test_campbell_with_plot(tmp_path):
    api = rotormj.campbell(to_rpm=4000, speeds=6, modes=3, plot=tmp_path / "a.png")
    cli_doc = cli_json("campbell", "--to-rpm", "4000", "--speeds", "6", "--modes", "3", "--plot", str(tmp_path / "a.png"), "--force")
    same(api.to_dict(), cli_doc)
    assert (tmp_path / "a.png").stat().st_size > 10_000


def test_frf_with_csv(tmp_path):
    api = rotormj.frf(outputs=["impeller.y", "impeller.z"], inputs="impeller.y", lines=120, speed_rpm=1800,
                      csv=tmp_path / "h.csv")
    same(api.to_dict(), cli_json("frf", "--out", "impeller.y", "--out", "impeller.z", "--lines", "120",
                                 "--speed-rpm", "1800", "--csv", str(tmp_path / "h.csv"), "--force"))
    assert api.h_m_per_n.shape == (120, 2, 1)


def test_frf_synchronous():
    same(rotormj.frf(lines=60, synchronous=True, model="rotor").to_dict(),
         cli_json("frf", "--lines", "60", "--synchronous", "--model", "rotor"))


def test_couple_case_support_and_support_file(tmp_path):
    same(rotormj.couple(lines=80, to_hz=200).to_dict(), cli_json("couple", "--lines", "80", "--to-hz", "200"))
    # the support's own FRF written to CSV and read back through --support-frf
    from rotormj.case.loader import load_case
    from rotormj.frf.io import write_csv
    from rotormj.supports.sources import support_frf

    write_csv(support_frf(load_case(None), np.linspace(0.5, 250, 500)), tmp_path / "s.csv")
    api = rotormj.couple(lines=80, to_hz=200, support_frf=tmp_path / "s.csv", outputs="ib.housing.y")
    same(api.to_dict(), cli_json("couple", "--lines", "80", "--to-hz", "200", "--support-frf", str(tmp_path / "s.csv"),
                                 "--out", "ib.housing.y"))


def test_unbalance_with_plot(tmp_path):
    api = rotormj.unbalance(speeds=40, at=["impeller", "ib"], plot=tmp_path / "u.png")
    same(api.to_dict(), cli_json("unbalance", "--speeds", "40", "--at", "impeller", "--at", "ib",
                                 "--plot", str(tmp_path / "u.png"), "--force"))
    np.testing.assert_allclose(api.amplitude_m("impeller", "z"), np.abs(api.z_m[:, 0]))


def test_fit_support_and_write_case(tmp_path):
    api = rotormj.fit_support(write_case=tmp_path / "a.toml", equivalent="chains")
    same(api.to_dict(), cli_json("fit-support", "--equivalent", "chains", "--write-case", str(tmp_path / "a.toml"),
                                 "--force"))
    # the written case holds the chains it reports
    c = rotormj.load_case(tmp_path / "a.toml")
    assert c.support.source == "chains"
    for ch in c.support.chains:
        np.testing.assert_array_equal(ch.stiffness_n_per_m, api.chains[ch.label].stiffness_n_per_m)
    # (fitting to FRF data, fit-support --frf, costs 10-20 s per call: tests/supports covers it)


def test_fit_support_network_and_write_case(tmp_path):
    """The default on the pedestal is the network; --write-case writes it as source = "network",
    which reads back to the same network (and so the same receptance)."""
    api = rotormj.fit_support(write_case=tmp_path / "n.toml")
    doc = api.to_dict()
    same(doc, cli_json("fit-support", "--write-case", str(tmp_path / "n.toml"), "--force"))
    assert doc["equivalent"] == "network"
    assert set(doc["fit_error_db"]) >= {"ib.y/ib.y", "ib.y/ob.y", "ob.y/ob.y", "ib.z/ib.z", "ib.z/ob.z", "ob.z/ob.z"}
    assert all(e["stiffness_n_per_m"] >= 0 and e["damping_n_s_per_m"] >= 0 for e in doc["network"]["elements"])
    c = rotormj.load_case(tmp_path / "n.toml")
    assert c.support.source == "network" and c.support.equivalent == "network"
    from rotormj.supports.equivalent import support_equivalent
    from rotormj.supports.network import network_receptance

    net = support_equivalent(c)
    np.testing.assert_array_equal(net.mass_kg, doc["network"]["mass_kg"])
    f = np.linspace(1, 300, 50)
    np.testing.assert_allclose(network_receptance(net, f).h, network_receptance(api.network, f).h, rtol=1e-12, atol=0)


def test_compare():
    same(rotormj.compare(lines=60, to_rpm=3000).to_dict(), cli_json("compare", "--lines", "60", "--to-rpm", "3000"))


def test_mjcf(table4_file, tmp_path):
    api = rotormj.mjcf(table4_file, segments=6, output=tmp_path / "a.xml")
    cli_doc = cli_json("mjcf", str(table4_file), "--segments", "6", "-o", str(tmp_path / "a.xml"), "--force")
    same(api.to_dict(), cli_doc)
    assert api.model().nbody == api.nbody


@pytest.fixture(scope="module")
def runup_logs(table4_file, tmp_path_factory):
    d = tmp_path_factory.mktemp("runup")
    opts = dict(from_rpm=2000, to_rpm=2600, rate_rpm_per_s=3000, segments=6)
    api = rotormj.run_up(table4_file, output=d / "api.mcap", **opts)
    cli_doc = cli_json("run-up", str(table4_file), "--from-rpm", "2000", "--to-rpm", "2600", "--rate-rpm-per-s", "3000",
                       "--segments", "6", "-o", str(d / "cli.mcap"))
    return api, cli_doc, d


def test_run_up(runup_logs):
    api, cli_doc, d = runup_logs
    from rotormj.api.run_up import TIMING_KEYS

    a = api.to_dict()
    for k in TIMING_KEYS:  # wall-clock measurements differ between two runs
        assert a.pop(k) > 0 and cli_doc.pop(k) > 0
    assert a.pop("log") == str(d / "api.mcap") and cli_doc.pop("log") == str(d / "cli.mcap")
    same(a, cli_doc)
    assert a["status"] == "completed"
    # the kept samples are the log's
    log = api.read_log()
    np.testing.assert_array_equal(log.t_s, api.t_s)
    np.testing.assert_array_equal(log["impeller.y"], api.signal("impeller.y"))


def test_review(runup_logs, tmp_path):
    _, _, d = runup_logs
    log = str(d / "api.mcap")
    # (no --plot-dir: its ~20 PNGs cost 10 s; tests/test_cli.py covers the plots)
    api = rotormj.review(log, orbit_rpm=2300, predict=True, extract_case=tmp_path / "x.toml")
    cli_doc = cli_json("review", log, "--quiet", "--orbit-rpm", "2300", "--predict", "--extract-case", str(tmp_path / "x.toml"), "--force")
    same(api.to_dict(), cli_doc)
    assert api.speed_rpm.shape == api.order("impeller", "y").shape


def test_sweep(tmp_path):
    study = tmp_path / "s.toml"
    study.write_text('[study]\nname = "tiny"\n[vary]\n"bearing[ib].k_yy_n_per_m" = {scale = [0.5, 2]}\n'
                     '[run]\nanalyses = ["modal"]\nmodes = 2\nmodel = "rotor"\n')
    api = rotormj.sweep(study, workers=1, out=tmp_path / "a")
    cli_doc = cli_json("sweep", str(study), "--workers", "1", "--out", str(tmp_path / "b"), "--quiet")
    a = api.to_dict()

    def strip(doc, out):
        # wall-clock times differ between runs; paths differ by the output directory
        doc = json.loads(json.dumps(doc).replace(str(out), "OUT"))
        doc.pop("wall_s")
        for r in doc["rows"]:
            r.pop("wall_s")
        return doc

    same(strip(a, tmp_path / "a"), strip(cli_doc, tmp_path / "b"))
    assert a["computed"] == 2 and a["failed"] == 0
    cols = api.columns()
    assert cols["mode1_hz"].shape == (2,) and cols["mode1_hz"][1] > cols["mode1_hz"][0]  # stiffer: higher


def test_demo_cli_prints_the_api_document(monkeypatch, tmp_path):
    # the demo costs a minute (tests/test_demo.py runs it once): here its stages are replaced
    # by a canned result, so this checks that the command prints the API result's document
    import rotormj.demo as _unused  # noqa: F401  (the attribute is the API function; patch the module)
    import sys

    from rotormj.demo import Check, DemoResult

    def fake(case, out_dir, quick=False, console=None, mjcf_dir=None, stage_progress=None):
        r = DemoResult(out_dir, stages={"campbell": {"critical_speeds": []}, "quick": quick},
                       checks=[Check("c", 1.0, 2.0, "%")], plots={"p": "p.png"}, timings_s={"all": 1.0})
        return r

    monkeypatch.setattr(sys.modules["rotormj.demo"], "run_demo", fake)
    api = rotormj.demo(out=tmp_path / "d", quick=True)
    same(api.to_dict(), cli_json("demo", "--out", str(tmp_path / "d"), "--quick"))
    assert api.ok and api.to_dict()["stages"]["quick"] is True
