"""Run a study: one task per point, on a local process pool or a Dask cluster.

Each point's result is a JSON file ``out/points/<key>.json`` written as soon as the point
finishes (``<key>.mcap`` next to it when run-ups are asked for); a point whose file exists is
skipped, so re-running a study (or resuming after Ctrl-C) only computes what is missing.  The
table is assembled from those files at the end (:mod:`rotormj.sweep.results`).

Per-point analyses (``[run] analyses``)
---------------------------------------
``modal``     natural frequencies and damping ratios at ``modal_speed_rpm``.
``campbell``  critical speeds: the synchronous roots (where a Campbell branch crosses 1x)
              up to ``to_rpm``, with whirl and damping ratio from the modes at that speed;
              AF from the damping ratio (1 / (2 zeta)) and API 684 separation margins.
``unbalance`` synchronous unbalance response of ``model``: peak orbit semi-major axis per
              station, amplification factors by the half-power bandwidth of the peaks
              nearest each critical speed, amplitude limit check.
``coupling``  the same response by impedance coupling (rotor FRF + support FRF).
``runup``     a MuJoCo run-up (``[run.runup]``), logged to ``<key>.mcap``: peak radial
              displacement per station and the speed where it occurs.
"""

from __future__ import annotations

import json
import math
import os
import time
import traceback
from contextlib import contextmanager
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from rotormj.api684 import amplitude_limit_um as api684_amplitude_limit_um
from rotormj.api684 import half_power
from rotormj.api684 import required_margin_pct as api684_required_margin_pct
from rotormj.errors import RotormjError
from rotormj.sweep.study import Point, Study

RPM = math.pi / 30
RESULT_VERSION = 2  # 2: API 684 margins from rotormj.api684 (the review's rule)
# Damping ratios below this are round-off of an undamped system: AF = inf.
ZETA_UNDAMPED = 1e-9


# ----------------------------------------------------------------------------- API 684 rules
def half_power_af(speed_rpm: np.ndarray, amp: np.ndarray, i: int) -> float:
    """Half-power AF of the peak at index ``i`` (:func:`rotormj.api684.half_power`); NaN
    unless at least 3 grid speeds lie inside the band (an undamped or too sharp peak)."""
    return half_power(speed_rpm, amp, i, min_band_points=3)[4]


# ----------------------------------------------------------------------------- one point
def _num(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else (None if math.isnan(x) else x)


def _speed_grid(opts: dict, lo_rpm: float, hi_rpm: float) -> np.ndarray:
    n = opts["speeds"]
    lo = max(lo_rpm, hi_rpm / n)  # no 0 rpm line (no response there)
    return np.linspace(lo, hi_rpm, n)


def _response_summary(resp, stations, speeds_rpm, crits, opts, prefix, res, curves):
    from rotormj.analysis.unbalance import orbit_ellipse

    n_min, n_max = opts["_min_op"], opts["_mcs"]
    in_op = (speeds_rpm >= n_min * (1 - 1e-9)) & (speeds_rpm <= n_max * (1 + 1e-9))
    amps = {}
    for i, s in enumerate(stations):
        e = orbit_ellipse(resp.Y[:, i], resp.Z[:, i])
        a = np.asarray(e.semi_major_m)
        amps[s] = a
        k = int(np.argmax(a))
        res[f"{prefix}peak_{s}_um"] = _num(1e6 * a[k])
        res[f"{prefix}peak_{s}_rpm"] = _num(speeds_rpm[k])
        # at the operating speed(s): the nearest grid line if the range is a single speed
        if in_op.any():
            op = float(np.max(a[in_op]))
        else:
            op = float(np.interp(n_max, speeds_rpm, a))
        res[f"{prefix}op_{s}_um"] = _num(1e6 * op)
        curves[f"{prefix}{s}"] = (1e6 * a).tolist()
    # amplification factors by half-power bandwidth: the largest response peak near each critical
    from scipy.signal import find_peaks

    for c, crit in enumerate(crits):
        best = None
        for s, a in amps.items():
            pk, _ = find_peaks(np.r_[0.0, a, 0.0])
            pk = pk - 1
            near = [p for p in pk if abs(speeds_rpm[p] - crit) <= max(0.05 * crit, 2 * (speeds_rpm[1] - speeds_rpm[0]))]
            for p in near:
                if best is None or a[p] > best[1][best[0]]:
                    best = (p, a)
        af = half_power_af(speeds_rpm, best[1], best[0]) if best is not None else float("nan")
        res[f"{prefix}crit{c + 1}_af_hp"] = _num(af)
    # API peak-to-peak limit against 2 x semi-major in the operating range
    lim = opts["_amp_limit"]
    worst = max((res[f"{prefix}op_{s}_um"] or 0.0) for s in stations) * 2 if stations else 0.0
    res[f"{prefix}op_pp_max_um"] = _num(worst)
    res[f"{prefix}amplitude_pass"] = bool(worst <= lim)


def _margins(res, crits, afs, opts):
    n_min, n_max = opts["_min_op"], opts["_mcs"]
    ok = True
    for c, (nc, af) in enumerate(zip(crits, afs)):
        below = nc < n_min
        if below:
            sm = 100.0 * (n_min - nc) / n_min
        elif nc > n_max:
            sm = 100.0 * (nc - n_max) / n_max
        else:
            sm = -100.0 * min(nc - n_min, n_max - nc) / n_max if n_max > 0 else 0.0  # inside the range: negative
        req = api684_required_margin_pct(af, below)
        res[f"crit{c + 1}_sm_pct"] = _num(sm)
        res[f"crit{c + 1}_sm_required_pct"] = _num(req)
        res[f"crit{c + 1}_sm_pass"] = bool(sm >= req)
        ok &= sm >= req
    res["separation_pass"] = bool(ok)


def point_setup(case_toml: str, opts: dict, base_dir: str | None = None):
    """The point's case, its options with the defaults resolved (``_mcs``, ``_min_op``, ``to_rpm``,
    ``_amp_limit``) and the stations of its responses and run-ups."""
    import tomllib

    from rotormj.case.loader import case_from_dict

    case = case_from_dict(tomllib.loads(case_toml), base_dir=Path(base_dir) if base_dir else None).replace(source_text=case_toml)
    rated = case.rated_speed_rpm
    opts = dict(opts)
    opts["_mcs"] = opts["max_continuous_rpm"] if opts["max_continuous_rpm"] is not None else rated
    opts["_min_op"] = opts["min_operating_rpm"] if opts["min_operating_rpm"] is not None else opts["_mcs"]
    opts["to_rpm"] = opts["to_rpm"] if opts["to_rpm"] is not None else max(2.0 * opts["_mcs"], 1000.0)
    opts["_amp_limit"] = opts["amplitude_limit_um"] if opts["amplitude_limit_um"] is not None else api684_amplitude_limit_um(opts["_mcs"])
    stations = list(opts["stations"] or [d.name for d in case.disks] + [b.name for b in case.bearings])
    return case, opts, stations


def linear_analyses(case, opts: dict, stations: list[str]) -> tuple[dict, dict]:
    """The analyses of ``opts`` but the run-up (opts from :func:`point_setup`): results and curves."""
    from rotormj.analysis.campbell import synchronous_roots
    from rotormj.analysis.modal import modal_analysis
    from rotormj.models import build_system

    to_rpm = opts["to_rpm"]
    an = opts["analyses"]
    res: dict = {}
    curves: dict = {}
    system = None
    if any(a in an for a in ("modal", "campbell", "unbalance")):
        system = build_system(case, opts["model"])
    crits: list[float] = []
    if "modal" in an:
        r = modal_analysis(system, opts["modal_speed_rpm"] * RPM, n_modes=opts["modes"])
        for i in range(opts["modes"]):
            res[f"mode{i + 1}_hz"] = _num(r.frequency_hz[i]) if i < r.frequency_hz.size else None
            res[f"mode{i + 1}_zeta"] = _num(r.damping_ratio[i]) if i < r.frequency_hz.size else None
    afs: list[float] = []
    if "campbell" in an or "unbalance" in an or "coupling" in an:
        if system is None:
            system = build_system(case, opts["model"])
        roots = synchronous_roots(system, to_rpm * RPM)
        roots = roots[roots >= opts["from_rpm"] * RPM]
        crits = [float(w / RPM) for w in roots[: opts["criticals"]]]
    if "campbell" in an:
        for c in range(opts["criticals"]):
            if c < len(crits):
                nc = crits[c]
                m = modal_analysis(system, nc * RPM, n_modes=min(4 * opts["criticals"] + 8, system.n))
                j = int(np.argmin(np.abs(m.frequency_hz - nc / 60.0)))
                z = float(m.damping_ratio[j])
                af = 1.0 / (2.0 * z) if z > ZETA_UNDAMPED else math.inf
                res[f"crit{c + 1}_rpm"] = nc
                res[f"crit{c + 1}_whirl"] = m.whirl[j]
                res[f"crit{c + 1}_zeta"] = _num(z)
                res[f"crit{c + 1}_af_modal"] = _num(af)
                afs.append(af)
            else:
                for k in ("rpm", "whirl", "zeta", "af_modal"):
                    res[f"crit{c + 1}_{k}"] = None
        res["n_criticals"] = len(crits)
    sp = _speed_grid(opts, opts["from_rpm"], to_rpm)
    curves["speed_rpm"] = sp.tolist()
    if "unbalance" in an:
        from rotormj.analysis.unbalance import unbalance_response

        resp = unbalance_response(system, case.unbalances, sp * RPM, stations)
        _response_summary(resp, stations, sp, crits, opts, "", res, curves)
        # the AF for the margins: half-power where resolved, else the modal one
        afs = [res.get(f"crit{c + 1}_af_hp") if res.get(f"crit{c + 1}_af_hp") is not None else (afs[c] if c < len(afs) else math.inf)
               for c in range(len(crits))]
    if "coupling" in an:
        from rotormj.coupling.paths import coupled_unbalance_response

        resp = coupled_unbalance_response(case, sp * RPM, stations)
        _response_summary(resp, stations, sp, crits, opts, "coupled_", res, curves)
    if crits and ("campbell" in an or "unbalance" in an):
        for c, af in enumerate(afs):
            res[f"crit{c + 1}_af"] = _num(af)
        _margins(res, crits, afs, opts)
    return res, curves


def runup_request(case, opts: dict, mcap_path: str | None) -> tuple:
    """The point's run-up: (profile, keyword arguments of run_profile / plan_run, log path or None)."""
    from rotormj.sim.profile import SpeedProfile

    ro = opts["runup"]
    r0 = case.runup
    prof = SpeedProfile.ramp(float(ro.get("start_rpm", r0.start_rpm)), float(ro.get("stop_rpm", r0.stop_rpm)),
                             float(ro.get("rate_rpm_per_s", r0.rate_rpm_per_s)), float(ro.get("dwell_s", r0.dwell_s)))
    out = mcap_path if ro.get("keep_log", True) else None
    if out:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
    return prof, {"segments": ro.get("segments"), "timestep_s": ro.get("timestep_s"),
                  "record_rate_hz": ro.get("record_rate_hz")}, out


def runup_results(rr, stations: list[str], out: str | None) -> dict:
    """The table columns of a finished run-up (:class:`rotormj.sim.runup.RunResult`)."""
    res = {"runup_status": rr.status, "runup_wall_s": _num(rr.wall_s), "runup_timestep_s": _num(rr.timestep_s),
           "runup_segments": int(rr.segments)}
    spd = rr["speed_rpm"]
    for s in stations:
        rad = np.hypot(rr[f"{s}.y"], rr[f"{s}.z"])
        k = int(np.argmax(rad))
        res[f"runup_peak_{s}_um"] = _num(1e6 * rad[k])
        res[f"runup_peak_{s}_rpm"] = _num(spd[k])
    if out:
        res["log"] = f"points/{Path(out).name}"
    return res


def verdict(res: dict) -> dict:
    """``api684_pass`` (the last column) from the separation and amplitude checks."""
    res.pop("api684_pass", None)
    ok = [res[k] for k in ("separation_pass", "amplitude_pass") if k in res]
    res["api684_pass"] = bool(all(ok)) if ok else None
    return res


def evaluate_point(case_toml: str, opts: dict, base_dir: str | None = None, mcap_path: str | None = None) -> tuple[dict, dict]:
    """Run the analyses of ``opts`` (RunOptions.as_dict()) on one point's case.

    Returns (results: flat dict of numbers, bools and strings; curves: speed -> amplitude
    lists for the envelope plots).  Raises on failure (the caller records the error).
    """
    case, opts, stations = point_setup(case_toml, opts, base_dir)
    res, curves = linear_analyses(case, opts, stations)
    if "runup" in opts["analyses"]:
        from rotormj.sim.runup import run_profile

        prof, kw, out = runup_request(case, opts, mcap_path)
        res.update(runup_results(run_profile(case, prof, out=out, **kw), stations, out))
    return verdict(res), curves


#: What makes a point fail (recorded in its row; the sweep goes on).
POINT_ERRORS = (RotormjError, ValueError, ArithmeticError, np.linalg.LinAlgError, RuntimeError, KeyError, IndexError)


def point_error(e: BaseException) -> str:
    """The ``error`` column of a failed point."""
    return str(e) if isinstance(e, RotormjError) else f"{type(e).__name__}: {e}"


def run_task(task: dict) -> dict:
    """Worker entry point (picklable): evaluate one point, never raise; optionally write its JSON."""
    t0 = time.perf_counter()
    rec = {"version": RESULT_VERSION, "key": task["key"], "status": "ok", "error": None, "results": {}, "curves": {}}
    if task.get("error"):
        rec.update(status="failed", error=task["error"])
    else:
        try:
            res, curves = evaluate_point(task["case_toml"], task["options"], task.get("base_dir"), task.get("mcap_path"))
            rec["results"], rec["curves"] = res, curves
        except POINT_ERRORS as e:
            rec.update(status="failed", error=point_error(e))
            rec["traceback"] = traceback.format_exc(limit=4)
    rec["wall_s"] = time.perf_counter() - t0
    if task.get("part"):
        rec["part"] = task["part"]  # one part of a batched point (rotormj.sweep.batched)
    if task.get("write") and task.get("json_path"):
        write_point(rec, task["json_path"])
    return rec


def write_point(rec: dict, path) -> None:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(rec, allow_nan=True))
    os.replace(tmp, p)


def read_point(path) -> dict | None:
    try:
        rec = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    return rec if rec.get("version") == RESULT_VERSION else None


# ----------------------------------------------------------------------------- engines
@dataclass(frozen=True)
class SweepRun:
    """What :func:`run_study` did: the table and files written, counts."""

    out_dir: Path
    table_path: Path
    parquet_path: Path | None
    plots: tuple
    total: int
    computed: int
    skipped: int
    failed: int
    interrupted: bool
    wall_s: float
    rows: list
    batched_runups: int = 0
    batches: int = 0
    pooled_runups: int = 0
    notes: tuple = ()


def _tasks(study: Study, points: list[Point], out: Path, write: bool) -> dict[str, dict]:
    opts = study.run.as_dict()
    runup = "runup" in study.run.analyses
    tasks = {}
    for p in points:
        if p.key in tasks:
            continue
        tasks[p.key] = {"key": p.key, "case_toml": p.case_toml, "error": p.error, "options": opts, "base_dir": study.base_dir,
                        "mcap_path": str(out / "points" / f"{p.key}.mcap") if runup else None,
                        "json_path": str(out / "points" / f"{p.key}.json"), "write": write}
    return tasks


#: How long a Ctrl-C waits for the running points to finish before ending their workers, s.
INTERRUPT_GRACE_S = 2.0
_WATCH_PERIOD_S = 0.5


def _parent_alive(pid: int) -> bool:
    try:
        # a killed parent stays a zombie until its own parent reaps it: that counts as dead
        with open(f"/proc/{pid}/stat", "rb") as f:
            if f.read().rsplit(b")", 1)[-1].split()[0] in (b"Z", b"X"):
                return False
    except FileNotFoundError:
        return False
    except OSError:
        pass  # no /proc: signal 0 below
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else (pid reused): treat as gone
        return False
    return True


def _watch_parent(pid: int):
    """Worker side: exit as soon as the process that started the sweep is gone (SIGKILLed
    parents run no cleanup; without this the workers would finish the queue and then wait
    forever on it, holding the parent's stdout and stderr)."""
    import threading

    def loop():
        while True:
            time.sleep(_WATCH_PERIOD_S)
            if not _parent_alive(pid) or os.getppid() == 1:
                os._exit(3)

    threading.Thread(target=loop, name="rotormj-parent-watch", daemon=True).start()


def _worker_init(parent_pid: int | None = None):
    import signal

    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides what happens on Ctrl-C
    if parent_pid is not None:
        _watch_parent(parent_pid)


def default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


class _Progress:
    def __init__(self, cb, total, done0):
        self.cb, self.total, self.done, self.t0, self.n0 = cb, total, done0, time.perf_counter(), done0
        if cb:
            cb(done0, total, None)

    def step(self):
        self.done += 1
        if self.cb:
            rate = (self.done - self.n0) / max(time.perf_counter() - self.t0, 1e-9)
            self.cb(self.done, self.total, (self.total - self.done) / rate if rate > 0 else None)


def run_study(study: Study, out: str | Path, *, workers: int | None = None, scheduler: str | None = None,
              client=None, progress: Callable[[int, int, float | None], None] | None = None,
              retry_failed: bool = False, plots: bool = True, batch: bool | None = None,
              messages: Callable[[str], None] | None = None) -> SweepRun:
    """Run every point of ``study`` not yet in ``out/points`` and assemble the table.

    Parameters
    ----------
    out : directory (``points/`` holds one JSON, and MCAP for run-ups, per point key)
    workers : local processes (default: the usable cores); 1 runs in this process.
    scheduler : ``tcp://host:8786``: run on that Dask distributed cluster instead.
    client : a ``dask.distributed.Client`` to use (instead of ``scheduler``).
    progress : callable(done, total, eta_s) after every point (eta None until known).
    retry_failed : compute failed points again (default: they count as done).
    batch : step the run-ups of points that share a model structure together with
        ``mujoco.rollout`` (:mod:`rotormj.sweep.batched`); None (default): when the study has
        run-ups and more than one worker; False: one process per point.
    messages : callable(str), optional
        What the engine wants shown (which run-ups were batched, which went to the pool and why).

    On KeyboardInterrupt (and SIGTERM, while a local engine runs in the main thread) the
    finished points are kept, the table is written from them, and the interrupt is raised again.
    """
    from rotormj.sweep.results import write_results

    t0 = time.perf_counter()
    out = Path(out)
    (out / "points").mkdir(parents=True, exist_ok=True)
    points = study.points()
    remote = scheduler is not None or client is not None
    tasks = _tasks(study, points, out, write=not remote)
    done: dict[str, dict] = {}
    for key in tasks:
        rec = read_point(out / "points" / f"{key}.json")
        if rec is not None and (rec["status"] == "ok" or not retry_failed):
            done[key] = rec
    todo = [t for k, t in tasks.items() if k not in done]
    skipped = len(done)
    prog = _Progress(progress, len(tasks), len(done))
    interrupted = False

    def finished(rec):
        if remote or not Path(tasks[rec["key"]]["json_path"]).exists():
            write_point(rec, tasks[rec["key"]]["json_path"])
        done[rec["key"]] = rec
        prog.step()

    info: dict = {}
    has_runup = "runup" in study.run.analyses
    if batch and not has_runup and messages is not None:
        messages("batch: the study has no run-ups; nothing to batch")
    try:
        if not todo:
            pass
        elif remote:
            _run_dask(todo, finished, scheduler, client)
        else:
            with _sigterm_as_interrupt():
                n = min(workers or default_workers(), len(todo))
                if has_runup and (batch if batch is not None else n > 1):
                    from rotormj.sweep.batched import run_batched

                    info = run_batched(todo, finished, max(1, workers or default_workers()), messages)
                elif n <= 1:
                    for t in todo:
                        finished(run_task(t))
                else:
                    _run_pool(todo, finished, n)
    except KeyboardInterrupt:
        interrupted = True
        # points that were running finished after the interrupt and wrote their own files
        for key in tasks:
            if key not in done:
                rec = read_point(out / "points" / f"{key}.json")
                if rec is not None:
                    done[key] = rec
    computed = len(done) - skipped
    table, parquet, plot_paths, rows = write_results(study, points, done, out, plots=plots and not interrupted)
    run = SweepRun(out, table, parquet, tuple(plot_paths), len(tasks), computed, skipped,
                   sum(1 for r in done.values() if r["status"] != "ok"), interrupted, time.perf_counter() - t0, rows,
                   info.get("batched", 0), info.get("batches", 0), info.get("pooled", 0), info.get("notes", ()))
    if interrupted:
        raise KeyboardInterrupt(run)
    return run


def _mp_context():
    import multiprocessing as mp

    if "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        # workers fork from a server that has imported the analyses once (MuJoCo, scipy)
        ctx.set_forkserver_preload(["rotormj.sweep.run", "rotormj.models", "rotormj.sim.runup", "rotormj.analysis.unbalance"])
        return ctx
    return mp.get_context("spawn")


@contextmanager
def _sigterm_as_interrupt():
    """SIGTERM stops a local sweep as Ctrl-C does (finished points and the logs written so far
    are kept), when the sweep runs in the main thread and nobody else handles SIGTERM."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread() or signal.getsignal(signal.SIGTERM) != signal.SIG_DFL:
        yield
        return

    seen = []

    def handler(signum, frame):
        if not seen:  # the first one interrupts; a second during the clean-up is ignored
            seen.append(signum)
            raise KeyboardInterrupt("SIGTERM")

    signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _run_pool(todo, finished, n):
    ex = ProcessPoolExecutor(max_workers=n, mp_context=_mp_context(), initializer=_worker_init, initargs=(os.getpid(),))
    queue = list(todo)
    pending: set = set()
    try:
        # Only as many points in flight as workers: the executor queues submitted calls ahead
        # of the workers, and a queued call would still run after Ctrl-C.
        while queue or pending:
            while queue and len(pending) < n:
                pending.add(ex.submit(run_task, queue.pop(0)))
            fin, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in fin:
                finished(f.result())
    except BaseException:
        _stop_pool(ex, pending, finished)
        raise
    ex.shutdown(wait=True)


def _stop_pool(ex, pending, finished):
    """Ctrl-C (or an error): no new point starts; the running ones get `INTERRUPT_GRACE_S` to
    finish (their files are kept), then their workers are ended (those points are computed
    again when the sweep is resumed)."""
    for f in pending:
        f.cancel()
    running = {f for f in pending if not f.cancelled()}
    if running:
        fin, running = wait(running, timeout=INTERRUPT_GRACE_S)
        for f in fin:
            try:
                finished(f.result())
            except BaseException:  # noqa: BLE001 - a point that failed while stopping is not kept
                pass
    procs = list(getattr(ex, "_processes", {}).values())
    if running:
        for p in procs:
            if p.is_alive():
                p.terminate()
    ex.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        p.join(timeout=5)


def _run_dask(todo, finished, scheduler, client):
    try:
        from dask.distributed import Client, as_completed
    except ImportError as e:
        raise RotormjError("--scheduler needs dask.distributed: pip install 'rotormj[dask]'") from e
    own = client is None
    if own:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as e:
            raise RotormjError(f"--scheduler {scheduler}: cannot connect ({e})") from None
    futs = []
    try:
        futs = client.map(run_task, todo, key=[f"rotormj-point-{t['key']}" for t in todo], pure=False)
        for f in as_completed(futs):
            finished(f.result())
    except BaseException:
        for f in futs:
            f.cancel()
        raise
    finally:
        if own:
            client.close()
