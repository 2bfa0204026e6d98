"""The batched engine of studies with run-ups: the same table and logs as one point at a time,
structure groups and the process-pool fallback, Ctrl-C in the middle of a batch."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from rotormj.record import read_log
from rotormj.case.loader import reference_case_text
from rotormj.sweep import load_study, loads_study, run_study
from rotormj.sweep.results import read_table
from tests.test_hostile import _default_sigint

# Four points (zipped): two sampled at 2 kHz (5 RK4 steps per sample: one batch), one at 1 kHz
# (10 steps per sample: alone in its structure, the process pool), one whose case the loader
# refuses (recorded as failed at once).
STUDY = """
[study]
name = "batched"
case = "pump.toml"
combine = "zip"
[vary]
"simulation.record_rate_hz" = {values = [2000, 2000, 1000, 2000]}
"unbalance[0].phase_deg" = {values = [0, 120, 240, 60]}
"bearing[ib].k_yy_n_per_m" = {values = [1e8, 2e8, 1e8, -1]}
[run]
analyses = ["campbell", "runup"]
to_rpm = 6000
criticals = 2
[run.runup]
start_rpm = 500
stop_rpm = 3000
rate_rpm_per_s = 25000
segments = 6
"""

_TIMING = ("wall_s", "runup_wall_s")
REPO = Path(__file__).resolve().parents[2]


def _table(path):
    return [{k: v for k, v in r.items() if k not in _TIMING} for r in read_table(path)]


def _study(tmp_path):
    # the built-in pump with a [simulation] table, so that the record rate can vary
    text = reference_case_text()
    (tmp_path / "pump.toml").write_text(text.replace("\n[support]", "\n[simulation]\nrecord_rate_hz = 2000\n\n[support]", 1))
    (tmp_path / "study.toml").write_text(STUDY)
    return load_study(tmp_path / "study.toml")


def test_batched_study_gives_the_single_worker_table_and_logs(tmp_path):
    notes = []
    serial = run_study(_study(tmp_path), tmp_path / "serial", workers=1, plots=False)
    batched = run_study(_study(tmp_path), tmp_path / "batched", workers=2, batch=True, plots=False,
                        messages=notes.append)
    assert serial.computed == batched.computed == 4 and serial.failed == batched.failed == 1
    rows = _table(batched.table_path)
    assert rows == _table(serial.table_path)
    assert [r["status"] for r in rows] == ["ok", "ok", "ok", "failed"]
    assert "bearing[0].k_yy_n_per_m" in rows[3]["error"]
    # two run-ups in one batch, the 1 kHz one on the pool, and the sweep says so
    assert (batched.batched_runups, batched.batches, batched.pooled_runups) == (2, 1, 1)
    assert any("2 run-ups batched in 1 batches" in n for n in notes), notes
    assert any("1 run-up on the process pool" in n and "structure" in n for n in notes), notes
    assert tuple(notes) == batched.notes
    for r in rows[:3]:
        a, b = read_log(tmp_path / "serial" / r["log"]), read_log(tmp_path / "batched" / r["log"])
        assert a.n_samples == b.n_samples == 0.1 * float(r["simulation.record_rate_hz"])
        for f in ("impeller.y", "impeller.z", "speed_rpm"):
            np.testing.assert_allclose(b[f], a[f], rtol=1e-12, atol=1e-18)
    # the two 6-segment points are different runs (not one result copied)
    assert rows[0]["runup_peak_impeller_um"] != rows[1]["runup_peak_impeller_um"]


# 15 s simulated per point at 1 kHz: long enough that the interrupt lands while the batch steps
# (at 1000 rpm/s, 3 s, an idle machine finished both points within the watcher's 0.3 s wait)
LONG_RATE_RPM_PER_S, LONG_STOP_RPM, LONG_RECORD_HZ = 200, 3000, 1000
LONG_SAMPLES = LONG_STOP_RPM // LONG_RATE_RPM_PER_S * LONG_RECORD_HZ
LONG = f"""
[study]
name = "long"
[vary]
"unbalance[0].phase_deg" = {{values = [0, 180]}}
[run]
analyses = ["runup"]
[run.runup]
stop_rpm = {LONG_STOP_RPM}
rate_rpm_per_s = {LONG_RATE_RPM_PER_S}
segments = 6
record_rate_hz = {LONG_RECORD_HZ}
"""


def _signal_sweep_while_logging(study, out, sig, preexec_fn=None):
    """Start `rotormj sweep STUDY --out OUT`, send ``sig`` once both point logs hold data,
    and return (pid, returncode, stderr)."""
    env = dict(os.environ, PYTHONPATH=str(REPO), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "rotormj.cli", "sweep", str(study), "--workers", "2", "--out",
                             str(out), "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                            start_new_session=True, preexec_fn=preexec_fn)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 120:
        ms = list((out / "points").glob("*.mcap")) if (out / "points").exists() else []
        if len(ms) == 2 and all(m.stat().st_size > 0 for m in ms):
            break
        if proc.poll() is not None:
            pytest.fail(f"sweep ended early: {proc.stderr.read().decode()}")
        time.sleep(0.05)
    time.sleep(0.3)
    os.kill(proc.pid, sig)
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        pytest.fail(f"{signal.Signals(sig).name}: the sweep did not stop within 30 s")
    return proc.pid, proc.returncode, err


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_ctrl_c_in_a_batch_keeps_the_logs_and_resumes(tmp_path):
    """Ctrl-C (SIGINT to `rotormj sweep`) while the batch steps (15 s simulated per point):
    exit 130, the logs hold what was recorded and say the run was interrupted, the points are
    not in the table; running the study again computes them.  (In a process of its own: an
    in-process interrupt_main() in the full suite was not delivered reliably.)"""
    study = tmp_path / "long.toml"
    study.write_text(LONG)
    _, code, err = _signal_sweep_while_logging(study, tmp_path, signal.SIGINT, preexec_fn=_default_sigint)
    assert code == 130, err.decode()
    assert b"Traceback" not in err, err.decode()
    logs = list((tmp_path / "points").glob("*.mcap"))
    assert len(logs) == 2
    for m in logs:
        log = read_log(m)
        assert 0 < log.n_samples < LONG_SAMPLES
        assert any("interrupted" in e.message for e in log.errors)
    again = run_study(loads_study(LONG), tmp_path, workers=2, batch=True, plots=False)
    assert again.computed == 2 and again.failed == 0
    for r in read_table(again.table_path):
        log = read_log(tmp_path / r["log"])
        assert log.n_samples == LONG_SAMPLES and not log.errors


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_sigterm_stops_a_batched_sweep_keeping_its_logs(tmp_path):
    """SIGTERM to `rotormj sweep` while its batch steps: exit 143 with the interrupt message (no
    traceback), every log readable with its samples and an "interrupted" warning, nothing left
    running in its process group."""
    study = tmp_path / "long.toml"
    study.write_text(LONG)
    out = tmp_path / "out"
    pid, code, err = _signal_sweep_while_logging(study, out, signal.SIGTERM)
    assert code == 143, err.decode()
    assert b"Traceback" not in err and b"interrupted (SIGTERM):" in err, err.decode()
    for m in (out / "points").glob("*.mcap"):
        log = read_log(m)
        assert 0 < log.n_samples < LONG_SAMPLES
        assert any("interrupted" in e.message for e in log.errors)
    time.sleep(0.5)
    left = [int(d) for d in os.listdir("/proc") if d.isdigit() and _pgid(int(d)) == pid]
    assert not left, left


def _pgid(pid):
    try:
        head, tail = open(f"/proc/{pid}/stat").read().rsplit(")", 1)
        st = tail.split()
        return int(st[2]) if st[0] not in ("Z", "X") else None
    except (OSError, ValueError, IndexError):
        return None
