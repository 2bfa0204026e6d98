"""Step cost and realtime factor of the MuJoCo run loop (reference pump on the Table 4 chains,
dwell at the rated speed, automatic RK4 step, 10 kHz recording in memory), the shaft with
shear (default, `[simulation] shear = true`) side by side with the chain without shear
(`shear = false`, the code path before issue 11), in the same run.

Run: python benchmarks/bench_sim.py [duration_s]
Targets: realtime factor >= 0.3 at 20 segments; issue 11: with shear no more than 20 % below
the no-shear chain.
"""

import sys

from rotormj.mjcf.generator import build_spec
from rotormj.sim.cases import table4_case
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.runup import run_profile


def main(duration_s: float = 0.5, repeats: int = 2):
    case = table4_case(3e-4, bearing_c_n_s_per_m=3e5)
    for n in (20, 40):
        rtf = {}
        for shear in (False, True):
            model = build_spec(case, n, shear=shear).compile()
            best = None
            for _ in range(repeats):  # best of a few: the machine is shared
                r = run_profile(case, SpeedProfile.dwell(1800, duration_s), segments=n, record_rate_hz=10000, model=model)
                best = r if best is None or r.realtime_factor > best.realtime_factor else best
            rtf[shear] = best.realtime_factor
            print(f"segments {n:3d} shear {str(shear):5}: {model.nv} DOFs, {model.ntendon} tendons, step "
                  f"{best.timestep_s * 1e6:6.2f} us (auto), {best.us_per_step:7.1f} us per step (recording included), "
                  f"realtime factor {best.realtime_factor:5.3f}", flush=True)
        print(f"segments {n:3d}: realtime factor with shear / without = {rtf[True] / rtf[False]:.3f}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 0.5)
