"""Hostile inputs, generated here: broken case, study and FRF files, unwritable and existing
outputs, damaged logs, killed and interrupted sweeps.

For every input: exit code 2 (130 for Ctrl-C), no traceback, and a message that names the
offending item (key path, file, output path); for outputs, the check happens before the work
(the command's library function is replaced by one that fails the test); for killed runs, no
process is left and nothing already recorded is lost.  The counts are printed (``pytest -s``)
for the closing note.
"""

import json
import os
import re
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from rotormj.case.loader import reference_case_text, reference_rotor_case_text
from rotormj.cli import cli

REPO = Path(__file__).resolve().parents[1]
REF = reference_case_text()
HOSTILE_VALUES = ("nan", "\"text\"", "[1, 2]", "1e300", "-1e300")


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def assert_clean_error(r, *names, code=2):
    """Exit ``code``, a one-line ``error:`` message naming each of ``names``, no traceback."""
    text = r.output + (r.stderr if r.stderr_bytes is not None else "")
    assert r.exit_code == code, f"exit {r.exit_code}: {text[-400:]}"
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in text and "Warning" not in text, text
    for n in names:
        assert str(n) in text, f"{n!r} not in {text!r}"


# ----------------------------------------------------------------------------- case files
def numeric_keys(text):
    """(line index, key) of every `key = number` line of the reference case."""
    out = []
    for i, line in enumerate(text.splitlines()):
        m = re.match(r"^([a-z_0-9]+) = -?[0-9.][0-9.e+-]*\s*(#.*)?$", line)
        if m:
            out.append((i, m.group(1)))
    return out


def mutate(text, line_no, value):
    lines = text.splitlines()
    key = lines[line_no].split("=")[0].strip()
    lines[line_no] = f"{key} = {value}"
    return "\n".join(lines) + "\n"


CASE_MUTATIONS = [(i, k, v) for i, k in numeric_keys(REF) for v in HOSTILE_VALUES]
STRUCTURAL = {
    "no [[bearing]], with [support]": (re.sub(r"\[\[bearing\]\][^\[]*", "", REF), "support"),
    "no [[shaft]]": (re.sub(r"\[\[shaft\]\][^\[]*", "", REF), "shaft"),
    "string in residual flexibility": (
        reference_rotor_case_text() + '\n[support]\nsource = "modal"\n[support.modal]\nfrequency_hz = [100.0]\n'
        'dofs = ["ib.y"]\nshapes = [[0.01]]\nresidual_flexibility_m_per_n = [["x"]]\n',
        "residual_flexibility_m_per_n"),
    "100,000 elements": (REF.replace('name = "impeller hub"', 'name = "impeller hub"\nelements = 100000'), "elements"),
    "10^9 elements": (REF.replace('name = "impeller hub"', 'name = "impeller hub"\nelements = 1000000000'), "elements"),
    "2000 sections": (REF.split("[[shaft]]")[0] + "".join(
        '[[shaft]]\nlength_m = 0.001\nouter_diameter_m = 0.1\nmaterial = "steel"\n' for _ in range(2000))
        + "[[disk]]" + REF.split("[[disk]]", 1)[1], "shaft"),
    "unknown key": (REF.replace("rated_speed_rpm = 1800.0", "rated_sped_rpm = 1800.0"), "rated_sped_rpm"),
    "duplicate key": (REF.replace("rated_speed_rpm = 1800.0", "rated_speed_rpm = 1800.0\nrated_speed_rpm = 1.0"), "TOML"),
    "cut in half": (REF[: len(REF) // 2] + "\n[[", "TOML"),
    "unknown material": (REF.replace('material = "steel"', 'material = "steal"', 1), "steal"),
    "bearing off the shaft": (REF.replace("position_m = 1.45", "position_m = 14.5"), "bearing[1].position_m"),
}


@pytest.mark.parametrize("line_no,key,value", CASE_MUTATIONS,
                         ids=[f"{k}={v}" for _, k, v in CASE_MUTATIONS])
def test_case_value_mutations(tmp_path, line_no, key, value):
    p = tmp_path / "case.toml"
    p.write_text(mutate(REF, line_no, value))
    assert_clean_error(invoke("modal", p, "--json"), key)


@pytest.mark.parametrize("name", list(STRUCTURAL))
def test_case_structural(tmp_path, name):
    text, needle = STRUCTURAL[name]
    p = tmp_path / "case.toml"
    p.write_text(text)
    assert_clean_error(invoke("modal", p, "--json"), needle)


def bad_file_cases(tmp_path, suffix):
    """Files no reader should accept: name -> path."""
    rng = np.random.default_rng(3)
    cases = {}

    def put(name, data):
        p = tmp_path / f"{name}{suffix}"
        p.write_bytes(data) if isinstance(data, bytes) else p.write_text(data)
        cases[name] = p

    put("random", rng.bytes(4000))
    put("random_no_nul", bytes(b for b in rng.bytes(4000) if b))
    put("latin1", "# café\n".encode("latin-1") * 3)
    put("empty", b"")
    d = tmp_path / f"dir{suffix}"
    d.mkdir()
    cases["directory"] = d
    fifo = tmp_path / f"fifo{suffix}"
    os.mkfifo(fifo)
    cases["fifo"] = fifo  # reading it would block forever
    return cases


def test_undecodable_case_and_study_files(tmp_path):
    n = 0
    for name, p in bad_file_cases(tmp_path, ".toml").items():
        r = invoke("modal", p)
        if name == "directory":  # click refuses it itself (dir_okay=False), naming the path
            assert r.exit_code == 2 and str(p) in r.output
        else:
            assert_clean_error(r, p)
        r = invoke("sweep", p, "--out", tmp_path / "o")
        if name == "directory":
            assert r.exit_code == 2 and str(p) in r.output
        else:
            assert_clean_error(r, p)
        n += 2
    print(f"\nundecodable/irregular case and study files: {n} exit 2")


# ----------------------------------------------------------------------------- study files
STUDIES = {
    "10^12 grid": ('[vary]\n"bearing[ib].k_yy_n_per_m" = {range = [1e8, 1e9, 1000000]}\n'
                   '"bearing[ob].k_yy_n_per_m" = {range = [1e8, 1e9, 1000000]}\n', "points"),
    "10^12 range": ('[vary]\n"bearing[ib].k_yy_n_per_m" = {range = [1e8, 1e9, 1000000000000]}\n', "range"),
    "10^9 samples": ('[vary]\n"bearing[ib].k_yy_n_per_m" = {uniform = [1e8, 1e9], samples = 1000000000}\n', "samples"),
    "unknown spec key": ('[vary]\n"bearing[ib].k_yy_n_per_m" = {valuez = [1e8]}\n', "valuez"),
    "unknown path": ('[vary]\n"bearing[zz].k_yy_n_per_m" = {values = [1e8]}\n', "zz"),
    "string values": ('[vary]\n"bearing[ib].k_yy_n_per_m" = {values = ["a"]}\n', "values"),
    "missing case": ('[study]\ncase = "nope.toml"\n[vary]\n"bearing[ib].k_yy_n_per_m" = {values = [1e8]}\n', "nope.toml"),
    "not TOML": ("[vary\n", "TOML"),
}


@pytest.mark.parametrize("name", list(STUDIES))
def test_broken_study_files(tmp_path, name):
    text, needle = STUDIES[name]
    p = tmp_path / "study.toml"
    p.write_text(text)
    assert_clean_error(invoke("sweep", p, "--out", tmp_path / "out", "--quiet"), needle)


# ----------------------------------------------------------------------------- FRF files
def frf_csv(lines):
    return "freq_hz, ib.y/ib.y.re, ib.y/ib.y.im\n" + "\n".join(lines) + "\n"


def broken_frf_files(tmp_path):
    files = {}
    good = [f"{f}, 1e-9, -1e-10" for f in (10, 20, 30)]

    def put(name, data):
        p = tmp_path / name
        p.write_bytes(data) if isinstance(data, bytes) else p.write_text(data)
        files[name] = p

    put("text_value.csv", frf_csv(good + ["40, abc, 0"]))
    put("nan.csv", frf_csv(good + ["40, nan, 0"]))
    put("negative_f.csv", frf_csv(["-1, 0, 0"] + good))
    put("decreasing.csv", frf_csv(good + ["5, 0, 0"]))
    put("columns.csv", frf_csv(good + ["40, 1"]))
    put("header_only.csv", frf_csv([]))
    put("bad_suffix.csv", "freq_hz, ib.y/ib.y.rx, ib.y/ib.y.im\n1, 0, 0\n")
    put("binary.csv", np.random.default_rng(1).bytes(3000))
    put("latin1.csv", ("# caf\xe9\n" + frf_csv(good)).encode("latin-1"))
    os.symlink("/etc/passwd", tmp_path / "passwd.csv")
    files["passwd.csv"] = tmp_path / "passwd.csv"
    put("garbage.uff", "    -1\n    58\nthis is no universal file\n    -1\n")
    put("random.uff", np.random.default_rng(2).bytes(2000))
    np.save(tmp_path / "array.npy", np.arange(5.0))
    (tmp_path / "array.npy").rename(tmp_path / "npy_as.npz")
    files["npy_as.npz"] = tmp_path / "npy_as.npz"
    with zipfile.ZipFile(tmp_path / "zip.npz", "w") as z:
        z.writestr("readme.txt", "not an npz")
    files["zip.npz"] = tmp_path / "zip.npz"
    put("garbage.npz", b"PK\x03\x04" + np.random.default_rng(3).bytes(500))
    np.savez(tmp_path / "keys.npz", freq_hz=np.arange(3.0))
    files["keys.npz"] = tmp_path / "keys.npz"
    np.savez(tmp_path / "trunc_src.npz", freq_hz=np.arange(300.0), h=np.ones((300, 1, 1), complex),
             outputs=np.array(["ib.y"]), inputs=np.array(["ib.y"]), kind=np.array("receptance"))
    put("truncated.npz", (tmp_path / "trunc_src.npz").read_bytes()[:700])
    return files


def test_broken_frf_files_name_the_file(tmp_path):
    files = broken_frf_files(tmp_path)
    for name, p in files.items():
        r = invoke("fit-support", "--frf", p, "--json")
        assert_clean_error(r, p.name)
        text = r.output + r.stderr
        if name == "passwd.csv":
            # a system file's content is echoed only as a short escaped excerpt
            assert "root:x:0:0:root:/root:/bin/bash" not in text and len(text) < 400, text
    print(f"\nbroken CSV/UFF/npz files: {len(files)} exit 2 naming the file")


# ----------------------------------------------------------------------------- outputs
def _commands(tmp_path, log):
    """(command args with {OUT} for the output path, api module, function) per output option."""
    case = tmp_path / "case.toml"
    case.write_text(REF)
    return case, [
        (["campbell", "--plot", "{OUT}"], "campbell", "campbell"),
        (["frf", "--csv", "{OUT}"], "frf", "frf"),
        (["frf", "--plot", "{OUT}"], "frf", "frf"),
        (["unbalance", "--plot", "{OUT}"], "unbalance", "unbalance"),
        (["couple", "--csv", "{OUT}"], "frf", "couple"),
        (["fit-support", str(case), "--write-case", "{OUT}"], "fit_support", "fit_support"),
        (["fit-support", "--plot", "{OUT}"], "fit_support", "fit_support"),
        (["mjcf", "-o", "{OUT}"], "mjcf", "mjcf"),
        (["run-up", "-o", "{OUT}"], "run_up", "run_up"),
        (["review", "--recover", str(log), "-o", "{OUT}"], "review", "review"),
        (["review", str(log), "--extract-case", "{OUT}"], "review", "review"),
    ], [
        (["review", str(log), "--plot-dir", "{OUT}"], "review", "review"),
        (["sweep", "{STUDY}", "--out", "{OUT}"], "sweep", "sweep"),
        (["demo", "--out", "{OUT}"], "demo", "demo"),
        (["compare", "--plot-dir", "{OUT}"], "compare", "compare"),
    ]


def test_outputs_checked_before_the_work(tmp_path, monkeypatch):
    import importlib

    log = tmp_path / "log.mcap"
    log.write_bytes(b"\x89MCAP0\r\n")  # never opened: the output check comes first
    study = tmp_path / "study.toml"
    study.write_text('[vary]\n"bearing[ib].k_yy_n_per_m" = {values = [1e8]}\n')
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    existing = tmp_path / "existing.out"
    existing.write_text("keep me")
    case, file_cmds, dir_cmds = _commands(tmp_path, log)

    def no_work(*a, **k):
        raise AssertionError("the work started before the output path was checked")

    n = 0
    bad_files = {"in /proc": (Path("/proc/rotormj_nowhere/out.x"), "cannot write"),
                 "under a file": (blocker / "out.x", "is not a directory"),
                 "existing": (existing, "--force")}
    for args, mod, fn in file_cmds:
        monkeypatch.setattr(importlib.import_module(f"rotormj.api.{mod}"), fn, no_work)
        for why, (out, needle) in bad_files.items():
            r = invoke(*[a.replace("{OUT}", str(out)) for a in args])
            assert_clean_error(r, out, needle)
            n += 1
    assert existing.read_text() == "keep me"
    # the input is never the output, even with --force
    r = invoke("fit-support", case, "--write-case", case, "--force")
    assert_clean_error(r, case, "input")
    r = invoke("review", log, "--extract-case", log, "--force")
    assert_clean_error(r, log, "input")
    n += 2
    for args, mod, fn in dir_cmds:
        monkeypatch.setattr(importlib.import_module(f"rotormj.api.{mod}"), fn, no_work)
        for out in (Path("/proc/rotormj_nowhere/dir"), blocker / "dir"):
            r = invoke(*[a.replace("{OUT}", str(out)).replace("{STUDY}", str(study)) for a in args])
            assert_clean_error(r, out)
            n += 1
    print(f"\nunwritable/existing/input outputs: {n} exit 2 before the work")


def test_damaged_logs_on_the_command_line(tmp_path):
    from tests.record.test_damage import write_log

    good = write_log(tmp_path / "good.mcap")
    data = good.read_bytes()
    from mcap.reader import make_reader

    with open(good, "rb") as f:
        summ = make_reader(f).get_summary()
    lane = {c.topic: c.id for c in summ.channels.values()}

    def flip_in(topic):
        ci = next(c for c in summ.chunk_indexes if lane[topic] in c.message_index_offsets)
        k = ci.chunk_start_offset + ci.chunk_length // 2
        return data[:k] + bytes([data[k] ^ 4]) + data[k + 1:]

    logs = {"truncated.mcap": data[: len(data) * 2 // 3], "garbage.mcap": np.random.default_rng(4).bytes(9000),
            "empty.mcap": b"", "header_only.mcap": data[:200], "flipped.mcap": flip_in("/rotor/state_batch")}
    # a damaged chunk of a channel the review does not read: reviewed, with a warning naming the cure
    p = tmp_path / "flipped_per_sample.mcap"
    p.write_bytes(flip_in("/rotor/state"))
    r = invoke("review", p, "--quiet")
    assert r.exit_code == 0 and "damaged chunk(s) in channels the review does not read" in r.stderr
    assert "--recover" in r.stderr
    for name, content in logs.items():
        p = tmp_path / name
        p.write_bytes(content)
        assert_clean_error(invoke("review", p, "--quiet"), p, "--recover")
    # recover keeps what is intact and says so; nothing recorded is lost from intact chunks
    r = invoke("review", "--recover", tmp_path / "truncated.mcap", "-o", tmp_path / "fixed.mcap", "--json", "--quiet")
    assert r.exit_code == 0, r.output
    rec = json.loads(r.stdout)["recovered"]
    assert rec["truncated"] and rec["samples"] > 0
    assert_clean_error(invoke("review", "--recover", tmp_path / "garbage.mcap", "-o", tmp_path / "g.mcap"),
                       "garbage.mcap", "not an MCAP file")
    print(f"\ndamaged logs: {len(logs) + 1} exit 2 naming the file")


# ----------------------------------------------------------------------------- processes
SWEEP_STUDY = """
[study]
name = "kill"
[vary]
"bearing[ib].k_yy_n_per_m" = {scale = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8]}
"bearing[ob].k_yy_n_per_m" = {scale = [0.8, 0.9, 1.0, 1.1, 1.2]}
[run]
analyses = ["modal", "campbell", "unbalance"]
model = "rotor"
to_rpm = 8000
speeds = 200
modes = 4
"""


def _group(pgid):
    """Live processes of a process group (zombies excluded)."""
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                head, tail = open(f"/proc/{d}/stat").read().rsplit(")", 1)
                st = tail.split()
                if int(st[2]) == pgid and st[0] not in ("Z", "X"):
                    out.append(int(d))
            except (OSError, ValueError, IndexError):
                pass
    return out


def _default_sigint():
    # A child inherits an ignored SIGINT (as under nohup or a non-interactive shell's `&`, and
    # as some library in this test process leaves it), and Python then keeps it ignored: the
    # Ctrl-C under test is that of a terminal, so the sweep starts with the default disposition.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start_sweep(tmp_path, name):
    study = tmp_path / "study.toml"
    study.write_text(SWEEP_STUDY)
    out = tmp_path / name
    env = dict(os.environ, PYTHONPATH=str(REPO), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "rotormj.cli", "sweep", str(study), "--workers", "2", "--out",
                             str(out), "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                            start_new_session=True, preexec_fn=_default_sigint)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 120:
        pts = list((out / "points").glob("*.json")) if (out / "points").exists() else []
        if pts:
            return proc, out
        if proc.poll() is not None:
            pytest.fail(f"sweep ended early: {proc.stderr.read().decode()}")
        time.sleep(0.1)
    proc.kill()
    pytest.fail("no sweep point after 120 s")


def _points(out):
    return {p.name: json.loads(p.read_text()) for p in (out / "points").glob("*.json")}


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
@pytest.mark.parametrize("how", ["SIGKILL", "SIGINT"])
def test_killed_and_interrupted_sweeps_leave_nothing_running(tmp_path, how):
    proc, out = _start_sweep(tmp_path, how)
    before = _points(out)
    t0 = time.monotonic()
    os.kill(proc.pid, getattr(signal, how))
    try:
        # a caller waiting on the pipes is released: every holder (workers, forkserver) is gone
        _, err = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        pytest.fail(f"{how}: stdout/stderr still held after 20 s")
    stop_s = time.monotonic() - t0
    for _ in range(40):
        if not _group(proc.pid):
            break
        time.sleep(0.1)
    left = _group(proc.pid)
    if left:
        os.killpg(proc.pid, signal.SIGKILL)
    assert not left, f"{how}: processes left running: {left}"
    after = _points(out)
    # nothing recorded is lost, and the recorded points are complete JSON
    assert all(after[k] == v for k, v in before.items())
    if how == "SIGINT":
        # 70 points: a sweep that ends before the signal (returncode 0, every point done) would
        # mean the test never interrupted it; say so rather than pass or fail obscurely
        assert proc.returncode == 130, f"returncode {proc.returncode}, points {len(before)} -> {len(after)} of 70: {err.decode()}"
        assert b"Traceback" not in err and b"interrupted:" in err, err.decode()
        # no queued point ran: at most the two running ones were added
        assert len(after) <= len(before) + 2, (len(before), len(after))
        assert (out / "results.csv").exists()
    print(f"\nsweep {how}: stopped in {stop_s:.2f} s, points {len(before)} -> {len(after)}, no process left")


# ----------------------------------------------------------------------------- messages
def test_messages_name_the_file_and_key(tmp_path):
    from rotormj.frf.core import FRF
    from rotormj.frf.io import write_csv

    labs = ("ib.y", "ob.y", "ib.z", "ob.z")
    narrow = tmp_path / "narrow.csv"
    write_csv(FRF(np.linspace(1, 100, 50), np.full((50, 4, 4), 1e-9, complex), labs, labs), narrow)
    # a support FRF that does not cover the asked band names the file and both bands
    assert_clean_error(invoke("couple", "--support-frf", narrow, "--to-hz", "300", "--lines", "20"),
                       narrow, "1..100 Hz", "15..300 Hz")
    # NaN in [support.modal] is named as such, not as a non-finite FRF value later
    case = tmp_path / "modal.toml"
    case.write_text(reference_rotor_case_text() + '\n[support]\nsource = "modal"\n[support.modal]\n'
                    'frequency_hz = [100.0]\ndofs = ["ib.y", "ob.y", "ib.z", "ob.z"]\nshapes = [[nan, 0.01, 0.01, 0.01]]\n')
    assert_clean_error(invoke("modal", case), "support.modal.shapes[0][0]", "finite")
    # reversed ranges
    assert_clean_error(invoke("campbell", "--from-rpm", "6000", "--to-rpm", "100"), "--from-rpm", "--to-rpm")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_killed_run_up_keeps_its_first_samples(tmp_path):
    """SIGKILL a `rotormj run-up` as soon as its log holds samples (the first block is flushed
    at once): nothing is left running and `recover` gives back at least those samples."""
    import shutil

    from rotormj.record import recover
    from tests.conftest import table4_case_text

    case = tmp_path / "t4.toml"
    case.write_text(table4_case_text(beta_s=1e-4))
    log = tmp_path / "run.mcap"
    env = dict(os.environ, PYTHONPATH=str(REPO), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "rotormj.cli", "run-up", str(case), "--from-rpm", "1000",
                             "--to-rpm", "6000", "--rate-rpm-per-s", "50", "--segments", "6", "-o", str(log), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, start_new_session=True)
    seen, t0 = 0, time.monotonic()
    try:
        while time.monotonic() - t0 < 120 and proc.poll() is None:
            time.sleep(0.3)
            if log.exists() and log.stat().st_size > 0:
                snap = tmp_path / "snap.mcap"
                shutil.copy(log, snap)
                try:
                    seen = recover(snap, tmp_path / "snap_fixed.mcap").samples
                except Exception:  # noqa: BLE001 - header not written yet
                    seen = 0
                if seen:
                    break
        assert seen > 0, f"no sample on disk after {time.monotonic() - t0:.0f} s: {proc.stderr.read1().decode()}"
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.communicate(timeout=20)
    for _ in range(40):
        if not _group(proc.pid):
            break
        time.sleep(0.1)
    assert not _group(proc.pid)
    rep = recover(log, tmp_path / "fixed.mcap")
    assert rep.samples >= seen and rep.truncated
    print(f"\nrun-up SIGKILL: {seen} samples on disk when killed, {rep.samples} recovered")
