"""Throughput of `rotormj sweep` on a 16-point run-up study, three engines side by side:
1 worker (in process, one point after the other), the process pool (`--no-batch`, one process
per point), and the batched engine (run-ups stepped together by mujoco.rollout on the worker
threads, the linear analyses on the process pool meanwhile).

Study: the reference pump, both bearings' stiffness scaled over 4 factors x 4 unbalance
phases; per point a short coarse MuJoCo run-up (6 segments, 0 -> 3000 rpm at 1500 rpm/s,
2 s simulated, 2 kHz recording, MCAP log) plus the linear critical speeds (Campbell).

Printed per engine: wall time, CPU time of the whole process tree (this process, its threads
and every worker process, sampled from /proc every 0.1 s), points per minute, and the
throughput ratio to the single worker.  On a machine shared with other work the wall ratio
understates what an idle machine gives: the "CPU bound" column is the ratio an idle machine
would reach if the engine's CPU work were spread over all cores without waiting
(single-worker CPU / (engine CPU / cores)); the "cores used" column shows how much of the
machine the engine got.

Run: python benchmarks/bench_sweep.py [workers] [--runup-only] [--repeat N]
(``--runup-only``: the same study without the Campbell analyses, the stepping alone;
``--repeat N``: every engine N times, interleaved, the fastest run of each shown: the load of
a shared machine comes in bursts.)
"""

import os
import sys
import tempfile
import threading
import time

from rotormj.sweep import default_workers, loads_study, run_study

STUDY = """
[study]
name = "bench"
[vary]
"bearing[*].k_yy_n_per_m" = {scale = [0.5, 1, 2, 4], with = ["bearing[*].k_zz_n_per_m"]}
"unbalance[0].phase_deg" = {values = [0, 90, 180, 270]}
[run]
analyses = ["campbell", "runup"]
to_rpm = 8000
[run.runup]
stop_rpm = 3000
rate_rpm_per_s = 1500
segments = 6
record_rate_hz = 2000
"""

_TICK = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def _tree_cpu(pid: int, seen: dict) -> None:
    """utime + stime (s) of ``pid`` and its descendants, into ``seen`` (pid -> largest value)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            st = f.read().rsplit(b")", 1)[1].split()
        seen[pid] = max(seen.get(pid, 0.0), (int(st[11]) + int(st[12])) / _TICK)
        kids = []
        for tid in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{tid}/children") as f:
                kids += [int(x) for x in f.read().split()]
    except (OSError, ValueError, IndexError):
        return
    for k in kids:
        _tree_cpu(k, seen)


class TreeCPU:
    """CPU seconds used by this process tree while the block runs (sampled every 0.1 s, so a
    worker that ends between two samples loses at most 0.1 s)."""

    def __enter__(self):
        self.base, self.seen, self.stop = {}, {}, threading.Event()
        _tree_cpu(os.getpid(), self.base)
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()
        return self

    def _loop(self):
        while not self.stop.wait(0.1):
            _tree_cpu(os.getpid(), self.seen)

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()
        _tree_cpu(os.getpid(), self.seen)
        self.cpu_s = sum(v - self.base.get(p, 0.0) for p, v in self.seen.items())
        return False


def bench(workers: int, batch: bool | None, runup_only: bool = False) -> dict:
    study = loads_study(STUDY.replace('["campbell", "runup"]', '["runup"]') if runup_only else STUDY)
    notes = []
    with tempfile.TemporaryDirectory() as d, TreeCPU() as cpu:
        t0 = time.perf_counter()
        r = run_study(study, d, workers=workers, plots=False, batch=batch, messages=notes.append)
        wall = time.perf_counter() - t0
    assert r.computed == 16 and r.failed == 0, (r.computed, r.failed)
    return {"wall_s": wall, "cpu_s": cpu.cpu_s, "ppm": 16 / wall * 60, "notes": notes, "batched": r.batched_runups}


def main(workers: int | None = None, runup_only: bool = False, repeat: int = 1):
    n = workers or default_workers()
    if runup_only:
        print("study: run-ups only (no Campbell analyses)")
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores (other work on the machine skews the wall figures)")
    engines = [("1 worker (in process)", 1, False), (f"{n} workers, process pool (--no-batch)", n, False),
               (f"{n} workers, batched (mujoco.rollout)", n, True)]
    best: dict = {}
    for _ in range(repeat):
        for name, w, batch in engines:
            r = bench(w, batch, runup_only)
            if name not in best or r["wall_s"] < best[name]["wall_s"]:
                best[name] = r
    rows = [(name, best[name]) for name, _, _ in engines]
    if repeat > 1:
        print(f"fastest of {repeat} runs per engine")
    s1 = rows[0][1]
    print(f"{'engine':42s} {'wall s':>7s} {'CPU s':>7s} {'points/min':>10s} {'ratio':>6s} {'CPU bound':>9s} {'cores used':>10s}")
    for name, r in rows:
        ratio = s1["wall_s"] / r["wall_s"]
        bound = s1["cpu_s"] / (r["cpu_s"] / (1 if r is s1 else n))
        print(f"{name:42s} {r['wall_s']:7.2f} {r['cpu_s']:7.2f} {r['ppm']:10.1f} {ratio:6.2f} {bound:9.2f} "
              f"{r['cpu_s'] / r['wall_s']:10.2f}")
    for note in rows[2][1]["notes"]:
        print(f"  batched engine: {note}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    argv = sys.argv[1:]
    rep = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 1
    args = [a for i, a in enumerate(argv) if not a.startswith("--") and (i == 0 or argv[i - 1] != "--repeat")]
    main(int(args[0]) if args else None, "--runup-only" in argv, rep)
