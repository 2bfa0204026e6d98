"""`rotormj demo --quick` end to end: every stage runs and every check between stages holds."""

import json

from click.testing import CliRunner

from rotormj.cli import cli


def test_demo_quick(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the demo writes mjcf/ beside the logs
    r = CliRunner().invoke(cli, ["demo", "--out", "logs/demo", "--quick", "--json"], catch_exceptions=False)
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    checks = {c["name"]: c for c in doc["checks"]}
    # each check compares two independent paths (coupling vs direct assembly, chains vs
    # coupling, MuJoCo vs coupled FRFs); all must hold
    assert len(checks) >= 8
    failed = [c for c in checks.values() if not c["ok"]]
    assert not failed, failed
    assert any(n.startswith("simulated vs coupled 1x") for n in checks)
    assert any(n.startswith("simulated vs coupled peak speed") for n in checks)
    out = tmp_path / "logs" / "demo"
    report = (out / "report.md").read_text()
    for png in doc["plots"].values():
        assert (out / png).stat().st_size > 5_000, png
        assert png in report
    assert (tmp_path / "mjcf").is_dir() and any((tmp_path / "mjcf").glob("*.xml"))
    assert doc["stages"]["runup"]["status"] == "completed"


def test_demo_quick_compressor(tmp_path, monkeypatch):
    """The second built-in case end to end (issue 16 acceptance): its support is FRF data only
    (a UFF file with numbered nodes), so there is no full system and no check may pretend
    one; every check compares two different paths and holds."""
    monkeypatch.chdir(tmp_path)
    r = CliRunner().invoke(cli, ["demo", "compressor", "--out", "logs/demo", "--quick", "--json"], catch_exceptions=False)
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert doc["stages"]["compare"]["reference"] == "coupled" and doc["stages"]["compare"]["paths"]["full"] is None
    names = [c["name"] for c in doc["checks"]]
    assert len(names) >= 7 and not any("full" in n for n in names)
    assert any(n.startswith("improved vs coupled, wheel2.y") for n in names)
    assert any(n.startswith("simulated vs coupled 1x at wheel2") for n in names)
    failed = [c for c in doc["checks"] if not c["ok"]]
    assert not failed, failed
    assert doc["stages"]["runup"]["status"] == "completed"
    assert doc["stages"]["runup"]["to_rpm"] > doc["stages"]["runup"]["from_rpm"]
