"""`rotormj sweep` and signals: a sweep that inherited SIGINT ignored (started in the background
by a shell, or under nohup) keeps it ignored, as POSIX means it; SIGTERM stops any sweep as
Ctrl-C does: the finished points kept, the table written, nothing left running (docs/sweeps.md)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.test_hostile import REPO, SWEEP_STUDY, _group, _points


def _ignore_sigint():
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # what `cmd &` in a script or nohup gives


def _start(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(SWEEP_STUDY)
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(REPO), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "rotormj.cli", "sweep", str(study), "--workers", "2", "--out",
                             str(out), "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                            start_new_session=True, preexec_fn=_ignore_sigint)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 120:
        if (out / "points").exists() and list((out / "points").glob("*.json")):
            return proc, out
        if proc.poll() is not None:
            pytest.fail(f"sweep ended early: {proc.stderr.read().decode()}")
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)
    pytest.fail("no sweep point after 120 s")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_background_sweep_keeps_ignored_sigint_and_stops_on_sigterm(tmp_path):
    proc, out = _start(tmp_path)
    os.kill(proc.pid, signal.SIGINT)
    time.sleep(1.5)
    n1 = len(_points(out))
    assert proc.poll() is None, "an inherited ignored SIGINT must stay ignored"
    before = _points(out)
    os.kill(proc.pid, signal.SIGTERM)
    try:
        _, err = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        pytest.fail("SIGTERM: the sweep did not stop within 20 s")
    for _ in range(40):
        if not _group(proc.pid):
            break
        time.sleep(0.1)
    left = _group(proc.pid)
    if left:
        os.killpg(proc.pid, signal.SIGKILL)
    assert not left, f"processes left running: {left}"
    after = _points(out)
    assert proc.returncode == 143, (proc.returncode, err.decode())
    assert b"Traceback" not in err and b"interrupted (SIGTERM):" in err, err.decode()
    assert all(after[k] == v for k, v in before.items())      # nothing recorded is lost
    assert len(after) <= len(before) + 2 and len(after) < 70   # no queued point ran after the stop
    assert (out / "results.csv").exists()
    print(f"\nbackground sweep: SIGINT ignored ({n1} points, running), SIGTERM stopped it at {len(after)} of 70")
