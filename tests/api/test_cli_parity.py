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
