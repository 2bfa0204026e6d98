"""Run-up 1x against the FE prediction as a function of the ramp rate (issue 5).

Reference pump on the Table 4 chains with the damping of tests/sim/test_runup_vs_frf.py
(chain dampers c = 3e-4 k, bearing dashpots 5e5 N s/m: vertical rotor mode 100.4 Hz at
1.84 %, horizontal 89.1 Hz at 5.4 %), constant-rate run-ups 4450 -> 6700 rpm, 1x at the impeller
order-tracked in 4-revolution windows, against the synchronous unbalance response of the FE
improved model without shear (same chains).  Per rate and direction: the largest off-resonance
error (outside each FE peak's half-power band doubled about the peak, after 0.4 s of start
transient), the peak amplitude error and the peak speed error (parabolic vertices, FE on a 1 rpm
grid), and the wall time.  sweep = alpha / (zeta w)^2 of the vertical mode.

Run: python benchmarks/bench_runup_rate.py [segments] [rates_hz_s, comma separated]
Default: 20 segments, rates 2,5,10,20,50 Hz/s (~1 min 45 s on one core).

Measured (20 segments, 2 shared cores; off-res / peak amplitude / peak speed, %):
  rate Hz/s  sweep |  y: off-res  peak amp  peak rpm |  z: off-res  peak amp  peak rpm | wall s
     50      2.33  |       -       -1.63     +2.95   |   +121.1     -21.12    +4.24    |   2.2
     20      0.93  |       -       +0.02     +1.33   |    +64.5      -9.38    +2.23    |   5.8
     10      0.47  |     -1.26     +0.18     +0.69   |    -6.93      -4.22    +1.31    |  11.4
      5      0.23  |     -0.69     +0.12     +0.35   |    -3.72      -1.58    +0.73    |  22.8
      2      0.09  |     -0.35     +0.01     +0.14   |    -1.55      -0.35    +0.31    |  58.5
(y off-res "-": the 0.4 s start transient covers the whole region below the y band.  The large
z off-res errors at 20 and 50 Hz/s are just above the band, where the free vibration left by
the fast passage beats with the 1x.)
"""

import sys
import time

import numpy as np

from rotormj.analysis.unbalance import unbalance_response
from rotormj.mjcf.generator import build_spec
from rotormj.review.critical import find_criticals
from rotormj.review.orders import track_orders
from rotormj.sim.cases import table4_case
from rotormj.sim.profile import RPM, SpeedProfile
from rotormj.sim.reference import fe_system
from rotormj.sim.runup import run_profile

START_RPM, END_RPM = 4450.0, 6700.0
SKIP_S = 0.4
ZETA_W_VERTICAL = 0.0184 * 2 * np.pi * 100.4


def main(segments: int = 20, rates=(2.0, 5.0, 10.0, 20.0, 50.0)):
    case = table4_case(3e-4, bearing_c_n_s_per_m=5e5)
    fe = fe_system(case)
    fine = np.arange(START_RPM - 500, END_RPM + 1000.0, 1.0)
    u = unbalance_response(fe, case.unbalances, fine * RPM, ["impeller"])
    crit = {d: find_criticals(fine, x, "impeller", d) for d, x in zip("yz", u.at("impeller"))}
    model = build_spec(case, segments).compile()
    print(f"segments {segments}; FE peaks: " + ", ".join(f"{d} {c.speed_rpm:.0f} rpm" for d in "yz" for c in crit[d]))
    print(f"{'rate':>6} {'sweep':>6} | {'y off-res':>9} {'y peak amp':>10} {'y peak rpm':>10} | "
          f"{'z off-res':>9} {'z peak amp':>10} {'z peak rpm':>10} | {'sim s':>6} {'wall s':>7}")
    for rate in rates:
        w0 = time.perf_counter()
        res = run_profile(case, SpeedProfile.ramp(START_RPM, END_RPM, rate * 60), segments=segments,
                          record_rate_hz=END_RPM / 60 * 20, model=model)
        wall = time.perf_counter() - w0
        t, sp, ph = track_orders(res["spin_angle_rad"], np.column_stack([res["impeller.y"], res["impeller.z"]]),
                                 res.t_s, res["speed_rpm"], orders=(1,), revs_per_window=4)
        ue = unbalance_response(fe, case.unbalances, sp * RPM, ["impeller"])
        cols = []
        for k, d in enumerate("yz"):
            x = ph[:, 0, k]
            ref = np.abs(ue.at("impeller")[k])
            off = t > t[0] + SKIP_S
            for c in crit[d]:
                off &= ~((sp > c.speed_rpm - 2 * (c.speed_rpm - c.n1_rpm)) & (sp < c.speed_rpm + 2 * (c.n2_rpm - c.speed_rpm)))
            err = np.abs(x)[off] / ref[off] - 1
            off_s = f"{100 * err[np.argmax(np.abs(err))]:+8.2f}%" if off.any() else f"{'-':>9}"
            c = max((q for q in crit[d] if sp.min() < q.n1_rpm and q.n2_rpm < sp.max()), key=lambda q: q.amplitude_m)
            sim = [s for s in find_criticals(sp, x, "impeller", d) if abs(s.speed_rpm / c.speed_rpm - 1) < 0.08]
            if sim:
                s = min(sim, key=lambda q: abs(q.speed_rpm - c.speed_rpm))
                cols.append(f"{off_s} {100 * (s.amplitude_m / c.amplitude_m - 1):+9.2f}% {100 * (s.speed_rpm / c.speed_rpm - 1):+9.2f}%")
            else:
                cols.append(f"{off_s} {'-':>10} {'-':>10}")
        sweep = 2 * np.pi * rate / ZETA_W_VERTICAL**2
        print(f"{rate:6g} {sweep:6.2f} | {cols[0]} | {cols[1]} | {res.duration_s:6.2f} {wall:7.1f}", flush=True)


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    r = tuple(float(v) for v in sys.argv[2].split(",")) if len(sys.argv) > 2 else (2.0, 5.0, 10.0, 20.0, 50.0)
    main(n, r)
