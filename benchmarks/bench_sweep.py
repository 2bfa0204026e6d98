"""Throughput of `rotormj sweep` on a 16-point run-up study: points per minute with 1 worker
(in process) and with all cores (process pool), and the parallel efficiency.

Study: the reference pump, both bearings' stiffness scaled over 4 factors x 4 unbalance
phases; per point a short coarse MuJoCo run-up (6 segments, 0 -> 3000 rpm at 1500 rpm/s,
2 s simulated, 2 kHz recording, MCAP log) plus the linear critical speeds.

Run: python benchmarks/bench_sweep.py [workers]
"""

import os
import sys
import tempfile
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


def bench(workers: int) -> tuple[float, float]:
    study = loads_study(STUDY)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        r = run_study(study, d, workers=workers, plots=False)
        wall = time.perf_counter() - t0
    assert r.computed == 16 and r.failed == 0, (r.computed, r.failed)
    return wall, 16 / wall * 60


def main(workers: int | None = None):
    n = workers or default_workers()
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores (other work on the machine skews the figures)")
    w1, p1 = bench(1)
    print(f"1 worker (in process): {w1:6.2f} s for 16 points, {p1:6.1f} points/min")
    wn, pn = bench(n)
    print(f"{n} workers (process pool, start-up included): {wn:6.2f} s, {pn:6.1f} points/min")
    print(f"speed-up {pn / p1:.2f}x, parallel efficiency {pn / p1 / n:.0%}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else None)
