"""The batched engine of a study with run-ups: MuJoCo steps the points' run-ups together.

Each point is split in two parts.  Its run-up goes to a background thread that builds the
point's model (:func:`rotormj.sim.runup.plan_run`), groups the points by model structure
(:func:`rotormj.sim.batch.structure_key`: sizes, segment count, topology, RK4 steps per
sample) and steps each group, up to :data:`BATCH_POINTS` points at a time, with
``mujoco.rollout`` on ``workers`` threads (:func:`rotormj.sim.batch.run_batch`), writing every
point's MCAP log as the single run does.  Its other analyses (modal, Campbell, unbalance,
coupling) run meanwhile on the process pool (:data:`ANALYSES_IN_THREAD`), so the cores stay
busy with the linear algebra and the stepping.  When both parts of a point are back its row is assembled exactly as
:func:`rotormj.sweep.run.evaluate_point` would (same columns, same order, same numbers:
tests/sweep/test_batched.py) and written.

Run-ups that cannot batch go to the process pool instead, one task each, and the sweep says
why (``SweepRun.notes``): a point whose model structure no other point shares (a different
``segments`` or automatic step, a support of another topology), general bearings where the
batch callback cannot be compiled (:mod:`rotormj.sim.batch_forces`), or a model that could
not be built (the pool then reports the point's error as the single run would).

Ctrl-C (and SIGTERM, see :func:`rotormj.sweep.run.run_study`): no new part starts, the
running batch stops after its current block, its logs are closed with what they recorded
(and an "interrupted" warning), finished points are kept; the interrupted points are computed
again when the study is resumed.
"""

from __future__ import annotations

import queue
import threading
import time
from collections import OrderedDict
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path

from rotormj.sweep.run import (INTERRUPT_GRACE_S, POINT_ERRORS, RESULT_VERSION, _stop_pool, linear_analyses,
                               point_error, point_setup, run_task, runup_request, runup_results, verdict)

#: The linear analyses in a thread of this process (True) or on the process pool (False, the
#: default: in a thread their Python work competes for the GIL with the recording of the batch
#: and stalls the rollout; measured with benchmarks/bench_sweep.py, 16 points: 7.8-8.5 s on the
#: pool against 7.8-10.8 s in a thread, load average 2).
ANALYSES_IN_THREAD = False

#: Points stepped together: at least the thread count keeps every thread busy; a Ctrl-C loses
#: at most one batch's run-ups (they are computed again on resume).
BATCH_POINTS = 8


class _Flag:
    """A threading.Event with truthiness (what run_batch's ``stop_flag`` expects)."""

    def __init__(self):
        self.event = threading.Event()

    def __bool__(self):
        return self.event.is_set()


@dataclass
class _Part:
    """What is known of a point so far."""

    task: dict
    analysis: dict | None = None      # the pool's record of the analyses part (None: pending)
    runup: dict | None = None         # {"ok": bool, "results" or "error", "wall_s"} (None: pending)
    needs_analysis: bool = True
    wall_s: float = 0.0
    curves: dict = field(default_factory=dict)


def has_linear_analyses(options: dict) -> bool:
    return any(a != "runup" for a in options["analyses"])


def _part_task(task: dict, part: str) -> dict:
    """The pool task of one part: ``"analyses"`` (no run-up, no log) or ``"runup"`` (only)."""
    opts = dict(task["options"])
    an = list(opts["analyses"])
    opts["analyses"] = [a for a in an if a != "runup"] if part == "analyses" else ["runup"]
    return dict(task, options=opts, mcap_path=task["mcap_path"] if part == "runup" else None, write=False,
                part=part)


class _Stepper(threading.Thread):
    """The background thread: plan every run-up, batch the groups, report each point."""

    def __init__(self, tasks: list[dict], nthread: int, out_q: queue.Queue, stop: _Flag):
        super().__init__(name="rotormj-batched-runups", daemon=True)
        self.tasks, self.nthread, self.q, self.stop = tasks, nthread, out_q, stop
        self.error: BaseException | None = None
        self.plan_error: BaseException | None = None
        self.stop_planner = False
        self.batches = 0
        self.batched = 0

    def run(self):
        try:
            self._run()
        except BaseException as e:  # noqa: BLE001 - handed to the main thread
            self.error = e
        finally:
            self.q.put(("done", None, None))

    def _run(self):
        # the planner builds the next points' models while a batch steps
        plans: queue.Queue = queue.Queue(maxsize=BATCH_POINTS)
        planner = threading.Thread(target=self._plan_all, args=(plans,), name="rotormj-batch-planner", daemon=True)
        planner.start()
        groups: OrderedDict = OrderedDict()
        try:
            while True:
                item = plans.get()
                if item is None:
                    break
                key, entry = item
                g = groups.setdefault(key, [])
                g.append(entry)
                if len(g) >= BATCH_POINTS:
                    self._batch(groups.pop(key))
                if self.stop:
                    return
        finally:
            self.stop_planner = True
            while planner.is_alive():  # let a planner blocked on the full queue see the stop
                try:
                    plans.get(timeout=0.1)
                except queue.Empty:
                    pass
        if self.plan_error is not None:
            raise self.plan_error
        for g in groups.values():
            if self.stop:
                return
            if len(g) == 1:
                self.q.put(("pool", g[0][0]["key"], "its model structure (segments, topology or RK4 steps per sample) "
                                                    "is shared by no other point"))
            else:
                self._batch(g)

    def _plan_all(self, plans: queue.Queue):
        from rotormj.sim.batch import batch_refusal, structure_key
        from rotormj.sim.runup import plan_run

        try:
            for t in self.tasks:
                if self.stop or self.stop_planner:
                    return
                t0 = time.perf_counter()
                try:
                    case, opts, stations = point_setup(t["case_toml"], t["options"], t.get("base_dir"))
                    prof, kw, out = runup_request(case, opts, t["mcap_path"])
                    plan = plan_run(case, prof, **kw)
                except POINT_ERRORS:
                    # the pool runs it and reports the error as the single run does
                    self.q.put(("pool", t["key"], "the model could not be built here"))
                    continue
                why = batch_refusal(plan)
                if why:
                    self.q.put(("pool", t["key"], why))
                    continue
                curves = None if has_linear_analyses(t["options"]) else linear_analyses(case, opts, stations)[1]
                item = (structure_key(plan), (t, plan, out, stations, curves, time.perf_counter() - t0))
                while not (self.stop or self.stop_planner):
                    try:
                        plans.put(item, timeout=0.1)
                        break
                    except queue.Full:
                        pass
        except BaseException as e:  # noqa: BLE001 - raised by the stepper
            self.plan_error = e
        finally:
            while True:
                try:
                    plans.put(None, timeout=0.1)
                    return
                except queue.Full:
                    if self.stop or self.stop_planner:
                        return

    def _batch(self, group):
        from rotormj.errors import SimulationError
        from rotormj.sim.batch import run_batch

        t0 = time.perf_counter()
        res = run_batch([g[1] for g in group], [g[2] for g in group], nthread=self.nthread, keep_arrays=True,
                        stop_flag=self.stop)
        self.batches += 1
        wall = time.perf_counter() - t0
        steps = sum((r.result if isinstance(r, SimulationError) else r).steps for r in res) or 1
        for (t, plan, out, stations, curves, prep_s), r in zip(group, res):
            rr = r.result if isinstance(r, SimulationError) else r
            share = prep_s + wall * (rr.steps / steps)
            if rr.status == "interrupted":
                continue  # computed again on resume; its log keeps what was recorded
            self.batched += 1
            if isinstance(r, SimulationError):
                self.q.put(("runup", t["key"], {"ok": False, "error": point_error(r), "wall_s": share, "curves": curves}))
            else:
                try:
                    rres = runup_results(r, stations, out)
                except POINT_ERRORS as e:
                    self.q.put(("runup", t["key"], {"ok": False, "error": point_error(e), "wall_s": share,
                                                    "curves": curves}))
                    continue
                self.q.put(("runup", t["key"], {"ok": True, "results": rres, "wall_s": share, "curves": curves}))


def _merge(p: _Part) -> dict:
    """The point's record from its two parts, as :func:`rotormj.sweep.run.run_task` makes it."""
    t = p.task
    rec = {"version": RESULT_VERSION, "key": t["key"], "status": "ok", "error": None, "results": {}, "curves": {}}
    a, r = p.analysis, p.runup
    if a is not None and a["status"] != "ok":
        # the analyses come first in a single run: their error wins and no run-up is logged
        rec.update(status="failed", error=a["error"])
        if "traceback" in a:
            rec["traceback"] = a["traceback"]
        if t.get("mcap_path") and r is not None and "results" in r:
            Path(t["mcap_path"]).unlink(missing_ok=True)
    elif not r["ok"]:
        rec.update(status="failed", error=r["error"])
    else:
        res = dict(a["results"]) if a is not None else {}
        res.pop("api684_pass", None)
        res.update(r["results"])
        rec["results"] = verdict(res)
        rec["curves"] = a["curves"] if a is not None else r["curves"]
    rec["wall_s"] = (a["wall_s"] if a is not None else 0.0) + r["wall_s"]
    return rec


def run_batched(todo: list[dict], finished, workers: int, messages=None) -> dict:
    """Run ``todo`` (tasks of a study with run-ups) with batched run-ups; ``finished(rec)`` per
    point.  Returns counts: ``batched`` run-ups, ``batches``, ``pooled`` run-ups, ``notes``."""
    import os

    from rotormj.sweep.run import _mp_context, _worker_init

    parts: dict[str, _Part] = {}
    pool_q: list[dict] = []     # run-ups that cannot batch: process pool
    lin_q: list[dict] = []      # the linear analyses: a thread of this process
    for t in todo:
        if t.get("error"):
            finished(run_task(t))  # a point that could not be built: recorded at once
            continue
        p = parts[t["key"]] = _Part(t, needs_analysis=has_linear_analyses(t["options"]))
        if p.needs_analysis:
            (lin_q if ANALYSES_IN_THREAD else pool_q).append(_part_task(t, "analyses"))
    q: queue.Queue = queue.Queue()
    stop = _Flag()
    stepper = _Stepper([p.task for p in parts.values()], workers, q, stop)
    stepper.start()
    ex = None
    # with ANALYSES_IN_THREAD the analyses run beside the batch in one thread of this process
    lin = ThreadPoolExecutor(1, thread_name_prefix="rotormj-analyses")
    pending: set = set()
    lin_pending: set = set()
    pooled: dict[str, str] = {}
    stepper_done = False

    def complete(key):
        p = parts[key]
        if (p.analysis is not None or not p.needs_analysis) and p.runup is not None:
            del parts[key]
            finished(_merge(p))

    def take(rec):
        """A part's record (run_task): the analyses, or a run-up computed on the pool."""
        p = parts.get(rec["key"])
        if p is None:
            return
        if rec["part"] == "analyses":
            p.analysis = rec
        else:
            ok = rec["status"] == "ok"
            p.runup = {"ok": ok, "wall_s": rec["wall_s"], "curves": rec["curves"]}
            if ok:
                p.runup["results"] = {k: v for k, v in rec["results"].items() if k != "api684_pass"}
            else:
                p.runup["error"] = rec["error"]
        complete(rec["key"])

    def handle(msg):
        nonlocal stepper_done
        kind, key, val = msg
        if kind == "done":
            stepper_done = True
        elif kind == "pool":
            pooled[key] = val
            pool_q.append(_part_task(parts[key].task, "runup"))
        elif kind == "runup" and key in parts:
            parts[key].runup = val
            complete(key)

    try:
        while True:
            for msg in _drain(q):
                handle(msg)
            if pool_q and ex is None:
                from concurrent.futures import ProcessPoolExecutor

                ex = ProcessPoolExecutor(max_workers=workers, mp_context=_mp_context(), initializer=_worker_init,
                                         initargs=(os.getpid(),))
            # as many parts in flight as workers: a queued call would still run after Ctrl-C
            while pool_q and len(pending) < workers:
                pending.add(ex.submit(run_task, pool_q.pop(0)))
            while lin_q and not lin_pending:
                lin_pending.add(lin.submit(run_task, lin_q.pop(0)))
            if stepper_done and not pending and not pool_q and not lin_pending and not lin_q:
                break
            if pending or lin_pending:
                fin, _ = wait(pending | lin_pending, timeout=0.2, return_when=FIRST_COMPLETED)
                for f in fin:
                    pending.discard(f)
                    lin_pending.discard(f)
                    take(f.result())
            else:
                try:
                    handle(q.get(timeout=0.5))
                except queue.Empty:
                    pass
        if stepper.error is not None:
            raise stepper.error
    except BaseException:
        stop.event.set()
        if ex is not None:
            _stop_pool(ex, pending, take)
            ex = None
        # the running analysis gets the pool's grace to finish (a thread cannot be ended)
        fin, _ = wait(lin_pending, timeout=INTERRUPT_GRACE_S)
        for f in fin:
            if not f.cancelled() and f.exception() is None:
                take(f.result())
        stepper.join()
        # points whose parts both finished before the stop are kept
        for msg in _drain(q):
            if msg[0] == "runup":
                handle(msg)
        raise
    finally:
        if ex is not None:
            ex.shutdown(wait=True)
        lin.shutdown(wait=False, cancel_futures=True)
    notes = []
    if stepper.batched:
        notes.append(f"{stepper.batched} run-ups batched in {stepper.batches} batches (mujoco.rollout, {workers} threads)")
    if pooled:
        whys: dict[str, int] = {}
        for w in pooled.values():
            whys[w] = whys.get(w, 0) + 1
        notes += [f"{n} run-up{'s' if n > 1 else ''} on the process pool: {w}" for w, n in whys.items()]
    if messages is not None:
        for n in notes:
            messages(n)
    return {"batched": stepper.batched, "batches": stepper.batches, "pooled": len(pooled), "notes": tuple(notes)}


def _drain(q: queue.Queue):
    out = []
    while True:
        try:
            out.append(q.get_nowait())
        except queue.Empty:
            return out
