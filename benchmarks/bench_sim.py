"""Step cost and realtime factor of the MuJoCo run loop (reference pump on the Table 4 chains,
dwell at the rated speed, automatic RK4 step, 10 kHz recording in memory).

Side by side in one run: the same rotor on its plain bearings (constant, uncoupled: tendon
springs, no callback) and on cross-coupled, speed-dependent bearing tables (the forces set in
every RK4 stage by the control callback, rotormj.sim.bearing_forces), at 20 segments.  The
runs alternate and each figure is the best of ``repeats`` (the machine is shared); wall time
and process CPU time are both reported.

Run: python benchmarks/bench_sim.py [duration_s] [repeats]
Targets: realtime factor >= 0.3 at 20 segments; with cross-coupled bearings no more than 20 %
below the plain bearings' (ratio >= 0.8).
"""

import sys
import time

from rotormj.sim.cases import table4_case, table4_cross_coupled_case
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.runup import run_profile


def _run(case, n, duration_s):
    c0 = time.process_time()
    r = run_profile(case, SpeedProfile.dwell(1800, duration_s), segments=n, record_rate_hz=10000)
    cpu = time.process_time() - c0
    return r, cpu


def main(duration_s: float = 0.5, repeats: int = 3):
    plain = table4_case(3e-4, bearing_c_n_s_per_m=3e5)
    cross = table4_cross_coupled_case(3e-4)
    best = {}
    for _ in range(repeats):
        for label, case in (("plain bearings", plain), ("cross-coupled tables", cross)):
            r, cpu = _run(case, 20, duration_s)
            rtf_cpu = r.duration_s / cpu
            b = best.get(label)
            if b is None or r.realtime_factor > b[0].realtime_factor:
                best[label] = (r, max(rtf_cpu, b[1] if b else 0.0))
            elif rtf_cpu > b[1]:
                best[label] = (b[0], rtf_cpu)
    for label, (r, rtf_cpu) in best.items():
        print(f"segments 20, {label:21s}: step {r.timestep_s * 1e6:6.2f} us (auto), {r.us_per_step:7.1f} us per step "
              f"(recording included), realtime factor {r.realtime_factor:5.3f} (wall), {rtf_cpu:5.3f} (CPU), "
              f"max speed tracking error {r.max_speed_error_rpm:.2e} rpm")
    (rp, cp), (rc, cc) = best["plain bearings"], best["cross-coupled tables"]
    print(f"cross-coupled / plain realtime factor: {rc.realtime_factor / rp.realtime_factor:.3f} (wall), "
          f"{cc / cp:.3f} (CPU); cost per step {rc.us_per_step / rp.us_per_step:.3f}x")
    r, _ = _run(plain, 40, duration_s)
    print(f"segments 40, plain bearings       : step {r.timestep_s * 1e6:6.2f} us (auto), {r.us_per_step:7.1f} us per step, "
          f"realtime factor {r.realtime_factor:5.3f}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 0.5, int(sys.argv[2]) if len(sys.argv) > 2 else 3)
