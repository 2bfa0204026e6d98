"""Defaults come from the case, not from the reference pump (issue 16, item 6)."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

from rotormj.case.defaults import default_station, top_speed_rpm
from rotormj.case.loader import loads_case
from rotormj.case.writer import case_to_toml
from rotormj.cli import _expand_multi, cli
from tests.conftest import uniform_case_text

# A 9000 rpm machine whose disk is not called "impeller".
RATED = 9000.0


def _case_text(extra_case=""):
    t = uniform_case_text(1.0, 0.06, bearings=[("de", 0.1, 1e8), ("nde", 0.9, 1e8)],
                          disks=[("wheel", 0.5, 20.0, 0.1, 0.05)])
    t = t.replace("rated_speed_rpm = 3000.0", f"rated_speed_rpm = {RATED}{extra_case}")
    return t + '[[unbalance]]\nname = "u"\nposition_m = 0.5\nmagnitude_kg_m = 1e-4\n'


def run(*args):
    return CliRunner().invoke(cli, _expand_multi([str(a) for a in args]), catch_exceptions=False)


def test_runup_covers_api684_range_and_is_not_written_back():
    """Without [runup] the stop speed is 1.25 x the maximum continuous speed (API 684's range
    of the critical speeds of interest), not the pump's 6000 rpm; the writer does not freeze
    the derived value into the user's file."""
    c = loads_case(_case_text())
    assert c.runup.stop_rpm == pytest.approx(1.25 * RATED)
    c2 = loads_case(_case_text("\nmax_continuous_speed_rpm = 9450.0"))
    assert c2.runup.stop_rpm == pytest.approx(1.25 * 9450.0) and top_speed_rpm(c2) == pytest.approx(11812.5)
    text = case_to_toml(c2)
    assert "[runup]" not in text and "max_continuous_speed_rpm = 9450.0" in text
    assert loads_case(text) == c2


def test_frf_and_campbell_defaults_follow_the_case(tmp_path):
    p = tmp_path / "m.toml"
    p.write_text(_case_text())
    assert default_station(loads_case(p.read_text())) == "wheel"
    r = run("frf", p, "--lines", "50", "--json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["pairs"][0]["output"] == "wheel.y"
    r = run("campbell", p, "--speeds", "4", "--modes", "2", "--json")
    assert r.exit_code == 0, r.output
    assert max(json.loads(r.stdout)["speeds_rpm"]) == pytest.approx(1.25 * RATED)


def test_fit_support_frf_without_case_uses_the_file_stations(tmp_path):
    """A support FRF with stations n1, n2 (a UFF file's nodes) fits chains n1.y ... without a
    case, instead of failing on the pump's bearing names."""
    from rotormj.frf.core import FRF
    from rotormj.frf.io import write_csv
    from rotormj.supports.chains import Chain, chain_receptance

    f = np.linspace(1.0, 400.0, 400)
    labs = ("n1.y", "n2.y", "n1.z", "n2.z")
    ch = Chain([50.0], [2e8], [2e3])
    h = np.zeros((f.size, 4, 4), complex)
    for i in range(4):
        h[:, i, i] = chain_receptance(ch, f)
    write_csv(FRF(f, h, labs, labs), tmp_path / "s.csv")
    r = run("fit-support", "--frf", tmp_path / "s.csv", "--combine", "driving", "--json")
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert set(doc["chains"]) == set(labs)
    np.testing.assert_allclose(doc["chains"]["n2.z"]["stiffness_n_per_m"], [2e8], rtol=1e-3)
