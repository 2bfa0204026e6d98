"""Cost of MCAP recording on a MuJoCo run-up (issue 6): the same run with and without a log.

Prints wall time of each, the slowdown (target <= 15 % at 10 kHz record rate) and the file
size per simulated second.  Both runs sample the same signals at the same rate; the
difference is the writer (protobuf per sample + batched channel, zstd, chunk flushes).

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_recording_overhead.py [segments] [seconds]
"""

import os
import sys
import tempfile
import time

from rotormj.sim.cases import table4_case
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.runup import run_profile


def main():
    segments = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
    case = table4_case(chain_beta_s=3e-4)
    profile = SpeedProfile.ramp(1000.0, 1000.0 + 600.0 * seconds, 600.0)
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for rep in range(2):  # interleaved, best of two: the machine is shared
            for label, out in (("no log", None), ("MCAP log", os.path.join(d, f"r{rep}.mcap"))):
                t0 = time.perf_counter()
                r = run_profile(case, profile, out=out, segments=segments, record_rate_hz=10_000.0, keep_arrays=False)
                rows.append((label, time.perf_counter() - t0, r, out))
        best = {}
        for label, wall, r, out in rows:
            if label not in best or wall < best[label][0]:
                best[label] = (wall, r, out)
        w0, r0, _ = best["no log"]
        w1, r1, out = best["MCAP log"]
        size = os.path.getsize(out)
    print(f"reference pump on Table 4 chains, {segments} segments, {seconds:g} s simulated, record rate 10 kHz, "
          f"step {r0.timestep_s:.3g} s ({r0.steps} steps)")
    print(f"without log: {w0:7.2f} s wall (realtime factor {r0.duration_s / w0:.2f})")
    print(f"with log   : {w1:7.2f} s wall (realtime factor {r1.duration_s / w1:.2f})")
    print(f"slowdown   : {100 * (w1 / w0 - 1):6.1f} %   (target <= 15 %)")
    print(f"file size  : {size / 1e6 / r1.duration_s:6.2f} MB per simulated second")


if __name__ == "__main__":
    main()
