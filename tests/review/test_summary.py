"""The log's case (rotormj.review.summary.log_case): `review LOG --predict` finds the case's
support data from any working directory (issue 16)."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from rotormj.case.loader import load_case
from rotormj.case.writer import log_text
from rotormj.cli import cli
from rotormj.record import Recorder
from rotormj.supports.frame import write_overhung_frame_case

RPM = math.pi / 30


def _log(path, case_text):
    """A short synthetic run-up 1000 -> 3000 rpm at the case's disk, with the case attached
    (the numbers need not match the model: the property is that --predict runs)."""
    fs, t = 1000.0, np.arange(0, 4.0, 1e-3)
    rpm = 1000 + 500 * t
    theta = RPM * (1000 * t + 250 * t**2)
    y, z = 1e-5 * np.cos(theta), 1e-5 * np.sin(theta)
    with Recorder(path, ["speed_rpm", "spin_angle_rad", "impeller.y", "impeller.z"], per_sample=False,
                  attachments={"case.toml": case_text.encode()}) as rec:
        rec.write_block(t, np.column_stack([rpm, theta, y, z]))
    return path


@pytest.fixture()
def frame_case(tmp_path, monkeypatch):
    """The overhung frame case (``[support] source = "frf"``, ``file = "frame_frf.csv"``,
    relative to the case) loaded by a relative path from tmp_path."""
    p = write_overhung_frame_case(tmp_path / "cases", lines=400, top_hz=400.0)
    monkeypatch.chdir(tmp_path)
    return load_case("cases/" + p.name)


def _predict(log, where, monkeypatch):
    monkeypatch.chdir(where)
    r = CliRunner().invoke(cli, ["review", str(log), "--predict", "--json", "--quiet"])
    return r


def test_predict_from_another_directory(frame_case, tmp_path, monkeypatch):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (tmp_path / "logs").mkdir()
    log = _log(tmp_path / "logs" / "run.mcap", log_text(frame_case))   # what run-up attaches
    r = _predict(log, elsewhere, monkeypatch)
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert doc["prediction"]["method"].startswith("coupled FRF")
    assert "impeller" in doc["prediction"]["stations"]


def test_old_log_with_a_relative_path_beside_its_case(frame_case, tmp_path, monkeypatch):
    # an older log attached the text as written (file = "frame_frf.csv"): found beside the log
    log = _log(tmp_path / "cases" / "old.mcap", frame_case.source_text)
    assert 'file = "frame_frf.csv"' in frame_case.source_text
    r = _predict(log, tmp_path / "cases" / "..", monkeypatch)
    assert r.exit_code == 0, r.output
    # and where it cannot be found, the error names the file (no traceback)
    moved = tmp_path / "moved.mcap"
    log.rename(moved)
    r = _predict(moved, tmp_path, monkeypatch)
    assert r.exit_code == 2 and "frame_frf.csv" in r.stderr and "Traceback" not in r.output


def test_bearing_outer_end_is_one_name():
    """Issue 16 item 10: the bearing's outer end was `ib.housing` in frf/couple and MJCF but
    `ib.support` in logs and the review.  Logs now say `ib.housing.y`; an older log's
    `ib.support.y` is reviewed as station `ib.housing` (and `--stations ib.support` finds it)."""
    from rotormj.review.signals import find_stations

    new = find_stations(["speed_rpm", "ib.y", "ib.z", "ib.housing.y", "ib.housing.z"])
    old = find_stations(["speed_rpm", "ib.y", "ib.z", "ib.support.y", "ib.support.z"])
    assert [s for s, _, _ in new] == [s for s, _, _ in old] == ["ib", "ib.housing"]
    assert old[1][1:] == ("ib.support.y", "ib.support.z")


def test_run_up_log_reviewed_from_another_directory(tmp_path, monkeypatch):
    """End to end, as the issue reports it: `rotormj run-up` in the case's directory, then
    `rotormj review LOG --predict` from elsewhere."""
    from rotormj.record import read_log

    write_overhung_frame_case(tmp_path / "cases", lines=400, top_hz=400.0)
    monkeypatch.chdir(tmp_path / "cases")
    r = CliRunner().invoke(cli, ["run-up", "overhung_frame.toml", "--dwell-rpm", "2000", "--duration-s", "0.3",
                                 "--segments", "12", "-o", "run.mcap", "--json"])
    assert r.exit_code == 0, r.output
    text = read_log(tmp_path / "cases" / "run.mcap").attachments["case.toml"].decode()
    assert f'file = "{tmp_path / "cases" / "frame_frf.csv"}"' in text
    (tmp_path / "elsewhere").mkdir()
    r = _predict(tmp_path / "cases" / "run.mcap", tmp_path / "elsewhere", monkeypatch)
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["prediction"]["method"].startswith("coupled FRF")
