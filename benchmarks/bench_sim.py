"""Step cost and realtime factor of the MuJoCo run loop (reference pump on the Table 4 chains,
dwell at the rated speed, automatic RK4 step, 10 kHz recording in memory).

Run: python benchmarks/bench_sim.py [duration_s]
Target: realtime factor >= 0.3 at 20 segments.
"""

import sys

from rotormj.sim.cases import table4_case
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.runup import run_profile


def main(duration_s: float = 0.5):
    case = table4_case(3e-4, bearing_c_n_s_per_m=3e5)
    for n in (20, 40):
        r = run_profile(case, SpeedProfile.dwell(1800, duration_s), segments=n, record_rate_hz=10000)
        print(f"segments {n:3d}: step {r.timestep_s * 1e6:6.2f} us (auto), {r.us_per_step:7.1f} us per step "
              f"(recording included), realtime factor {r.realtime_factor:5.2f}, "
              f"max speed tracking error {r.max_speed_error_rpm:.2e} rpm")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 0.5)
