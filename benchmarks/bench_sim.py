"""Step cost and realtime factor of the MuJoCo run loop (reference pump on the Table 4 chains,
dwell at the rated speed, automatic RK4 step, 10 kHz recording in memory).

Side by side in one run, at 20 segments:
- the chain without shear on plain bearings (`[simulation] shear = false`: the code path before
  issue 11; constant, uncoupled bearings as tendon springs, no callback);
- the shaft with shear (the default: the condensed Timoshenko hinge stiffness in fixed
  tendons) on the same plain bearings;
- the shaft with shear on cross-coupled, speed-dependent bearing tables (the forces set in
  every RK4 stage by the control callback, rotormj.sim.bearing_forces: compiled C when a
  compiler is available, else Python; ROTORMJ_PYTHON_BEARING_FORCES=1 forces Python), with
  the plain case's bearing dashpots (3e5 N s/m) so that the automatic step is the same.
The runs alternate and each figure is the best of ``repeats`` (the machine is shared); wall
time and process CPU time are both reported.  Then 40 segments, without and with shear.

Run: python benchmarks/bench_sim.py [duration_s] [repeats]
Targets: realtime factor >= 0.3 at 20 segments; with shear, and with cross-coupled bearings,
no more than 20 % below the no-shear plain-bearing figure (ratio >= 0.8).
"""

import sys
import time
from dataclasses import replace

from rotormj.sim.cases import table4_case, table4_cross_coupled_case
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.runup import run_profile


def _run(case, n, duration_s):
    c0 = time.process_time()
    r = run_profile(case, SpeedProfile.dwell(1800, duration_s), segments=n, record_rate_hz=10000)
    cpu = time.process_time() - c0
    return r, cpu


def _no_shear(case):
    return replace(case, simulation=replace(case.simulation, shear=False))


def main(duration_s: float = 0.5, repeats: int = 3):
    plain = table4_case(3e-4, bearing_c_n_s_per_m=3e5)
    runs = (("no shear, plain bearings", _no_shear(plain)), ("shear, plain bearings", plain),
            ("shear, cross-coupled tables", table4_cross_coupled_case(3e-4, direct_damping_n_s_per_m=3e5)))
    best = {}
    for _ in range(repeats):
        for label, case in runs:
            r, cpu = _run(case, 20, duration_s)
            rtf_cpu = r.duration_s / cpu
            b = best.get(label)
            if b is None or r.realtime_factor > b[0].realtime_factor:
                best[label] = (r, max(rtf_cpu, b[1] if b else 0.0))
            elif rtf_cpu > b[1]:
                best[label] = (b[0], rtf_cpu)
    for label, (r, rtf_cpu) in best.items():
        print(f"segments 20, {label:28s}: step {r.timestep_s * 1e6:6.2f} us (auto), {r.us_per_step:7.1f} us per step "
              f"(recording included), realtime factor {r.realtime_factor:5.3f} (wall), {rtf_cpu:5.3f} (CPU), "
              f"max speed tracking error {r.max_speed_error_rpm:.2e} rpm")
    r0, c0 = best["no shear, plain bearings"]
    for label in ("shear, plain bearings", "shear, cross-coupled tables"):
        r, c = best[label]
        print(f"{label} / no shear, plain bearings: realtime factor {r.realtime_factor / r0.realtime_factor:.3f} (wall), "
              f"{c / c0:.3f} (CPU); cost per step {r.us_per_step / r0.us_per_step:.3f}x")
    for label, case in (("no shear, plain bearings", _no_shear(plain)), ("shear, plain bearings", plain)):
        r, _ = _run(case, 40, duration_s)
        print(f"segments 40, {label:28s}: step {r.timestep_s * 1e6:6.2f} us (auto), {r.us_per_step:7.1f} us per step, "
              f"realtime factor {r.realtime_factor:5.3f}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 0.5, int(sys.argv[2]) if len(sys.argv) > 2 else 3)
