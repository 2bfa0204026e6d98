"""A recording child process killed with SIGTERM (clean) or SIGKILL (recover)."""

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from rotormj.record import RecordError, read_log, recover

pytestmark = pytest.mark.skipif(os.name != "posix", reason="POSIX signals")

RATE = 10_000  # samples per simulated second
BLOCK = 1_000
N_FIELDS = 40
REPO = Path(__file__).resolve().parents[2]

# The child records a deterministic signal so that the parent can check the recovered values
# bit for bit (same numpy, same machine).
CHILD = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    from rotormj.record import Recorder, graceful_signals

    path, mode, chunk_size, flush = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
    RATE, BLOCK, NF = {RATE}, {BLOCK}, {NF}
    names = ["speed_rpm"] + [f"s{{j}}.y" for j in range(NF - 1)]

    def block(k):
        t = (k * BLOCK + np.arange(BLOCK)) / RATE
        return t, np.sin(np.outer(t, np.arange(1, NF + 1)))

    with graceful_signals(raise_interrupt=(mode != "flag")) as stop:
        try:
            with Recorder(path, names, chunk_size=chunk_size, flush_interval_s=flush,
                          metadata={{"run": {{"mode": mode}}}},
                          attachments={{"case.toml": b"x = 1"}}) as rec:
                k = 0
                while not stop.requested:
                    t, v = block(k)
                    rec.write_block(t, v)
                    rec.write_event(t[0], "keyphasor", {{"rev": k}})
                    k += 1
                    print(rec.n_samples, flush=True)
                    time.sleep(0.002)
        except KeyboardInterrupt:
            sys.exit(3)
    sys.exit(0)
    """
).format(RATE=RATE, BLOCK=BLOCK, NF=N_FIELDS)


def expected(n):
    t = np.arange(n) / RATE
    return t, np.sin(np.outer(t, np.arange(1, N_FIELDS + 1)))


def run_child(tmp_path, mode, chunk_size, flush, min_samples):
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    out = tmp_path / "run.mcap"
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen(
        [sys.executable, str(script), str(out), mode, str(chunk_size), str(flush)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    last = 0
    for line in proc.stdout:
        last = int(line)
        if last >= min_samples:
            break
    else:
        pytest.fail(f"child ended early: {proc.wait()} {proc.stderr.read()}")
    return proc, out, last




@pytest.mark.parametrize("mode", ["raise", "flag"])
def test_sigterm_gives_complete_indexed_file(tmp_path, mode):
    proc, out, last = run_child(tmp_path, mode, 1 << 20, 1.0, 25_000)
    proc.send_signal(signal.SIGTERM)
    tail = proc.stdout.read()
    code = proc.wait(timeout=30)
    assert code == (3 if mode == "raise" else 0), proc.stderr.read()
    printed = [int(x) for x in tail.split()] or [last]
    with open(out, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.chunk_indexes
    log = read_log(out)
    # The child may have written one more block after its last printed count.
    assert printed[-1] <= log.n_samples <= printed[-1] + BLOCK
    t, v = expected(log.n_samples)
    np.testing.assert_array_equal(log.t_s, t)
    np.testing.assert_array_equal(log["s38.y"], v[:, 39])
    assert log.metadata["run"]["mode"] == mode
    assert log.attachments["case.toml"] == b"x = 1"
    assert len(log.keyphasor_t_s) == log.n_samples // BLOCK
    if mode == "raise":
        assert "KeyboardInterrupt" in log.errors[-1].message


@pytest.mark.parametrize(
    "chunk_size, flush_s",
    [(1 << 20, 1.0), (256 << 20, 0.5)],  # size-triggered chunks; time-triggered only
    ids=["1MiB-1s", "time-only-0.5s"],
)
def test_sigkill_then_recover(tmp_path, chunk_size, flush_s):
    proc, out, last = run_child(tmp_path, "raise", chunk_size, flush_s, 32_000)
    os.kill(proc.pid, signal.SIGSTOP)  # freeze, so that the count read below is final
    os.kill(proc.pid, signal.SIGKILL)
    tail = proc.stdout.read()
    proc.wait(timeout=30)
    printed = [int(x) for x in tail.split()] or [last]
    written = printed[-1]  # (+ at most one block written but not yet printed)

    with pytest.raises(RecordError):
        read_log(out)
    fixed = tmp_path / "fixed.mcap"
    report = recover(out, fixed)
    assert report.truncated
    log = read_log(fixed)
    assert report.samples == log.n_samples
    lost = written - log.n_samples
    # What is lost is the open chunk: at most one flush interval of samples (plus the block
    # that crossed the boundary), and nothing recovered that was not written.
    assert -BLOCK <= lost <= flush_s * RATE + BLOCK, (written, log.n_samples)
    t, v = expected(log.n_samples)
    np.testing.assert_array_equal(log.t_s, t)
    np.testing.assert_array_equal(np.column_stack([log.fields[n] for n in log.fields]), v)
    np.testing.assert_array_equal(read_log(fixed, source="per_sample").t_s, t)
    assert log.attachments["case.toml"] == b"x = 1"
    assert log.metadata["run"]["mode"] == "raise"
    print(f"SIGKILL {chunk_size=} {flush_s=}: written {written}, recovered {log.n_samples}, "
          f"lost {lost}")
