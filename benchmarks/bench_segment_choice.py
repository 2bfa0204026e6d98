"""The automatic segment count: the 0.2 % natural-frequency bar alone (the choice before
issue 11's orbit gap was closed) against the orbit-aware choice (rotormj.sim.segments,
tighter on lightly damped modes in the speed range), on the built-in and test cases.

For each count: the linearised MJCF's steady 1x at the unbalance against impedance coupling of
the Timoshenko rotor with the support (the `couple` path; the FE model itself on rigid
bearings), at 0.5x and 1x the top speed and 3 % either side of every mode in the speed range
(worst amplitude error, worst phase error), and what a simulated second costs: the automatic
RK4 step, CPU time per step (mj_step, 2000 steps) and CPU time per simulated second; their
ratio is printed.  CPU times, not wall (shared machine).

Run: python benchmarks/bench_segment_choice.py [CASE ...]   (cases: see CASES)
"""

import sys
import time

import mujoco
import numpy as np

from rotormj.analysis.unbalance import unbalance_response
from rotormj.case.loader import load_reference_case, load_reference_rotor_case
from rotormj.coupling.paths import coupled_unbalance_response
from rotormj.mjcf.generator import build_spec
from rotormj.sim.cases import short_thick_rotor_case, table4_case, table4_cross_coupled_case
from rotormj.sim.linearize import stable_timestep, unbalance_phasors
from rotormj.sim.reference import fe_system
from rotormj.sim.segments import case_top_speed_rpm, choose_segments, reference_poles

CASES = {"pump": load_reference_case, "pump-rigid": load_reference_rotor_case, "short-thick": short_thick_rotor_case,
         "table4-3e5": lambda: table4_case(3e-4, bearing_c_n_s_per_m=3e5), "table4-cross": table4_cross_coupled_case}


def orbit_errors(case, n, speeds_rad_s, ref, st):
    m = build_spec(case, n).compile()
    Y, Z = unbalance_phasors(m, case, speeds_rad_s, st)
    e_amp = max(np.max(np.abs(np.abs(Y) / np.abs(ref[0]) - 1)), np.max(np.abs(np.abs(Z) / np.abs(ref[1]) - 1)))
    e_ph = max(np.max(np.abs(np.angle(Y / ref[0]))), np.max(np.abs(np.angle(Z / ref[1]))))
    return e_amp, np.degrees(e_ph)


def cost(case, n):
    m = build_spec(case, n).compile()
    h = stable_timestep(m, case_top_speed_rpm(case) * np.pi / 30)
    m.opt.timestep = h
    d = mujoco.MjData(m)
    d.ctrl[:] = 100.0
    t = time.process_time()
    for _ in range(2000):
        mujoco.mj_step(m, d)
    per_step = (time.process_time() - t) / 2000
    return h, per_step, per_step / h


for name in sys.argv[1:] or CASES:
    case = CASES[name]()
    top = case_top_speed_rpm(case)
    st = case.unbalances[0].name if case.unbalances[0].name in case.named_positions() else case.disks[0].name
    t0 = time.process_time()
    n_old, w_old = choose_segments(case, orbit=False, best_effort=True)
    t1 = time.process_time()
    n_new, w_new = choose_segments(case, best_effort=True)
    t2 = time.process_time()
    f_top, _ = reference_poles(case)[top * np.pi / 30]
    fm = f_top[f_top * 60 < top * 1.0]
    speeds = np.unique(np.r_[0.5 * top, top, 0.97 * fm * 60, 1.03 * fm * 60]) * np.pi / 30
    speeds = speeds[speeds <= top * np.pi / 30 * (1 + 1e-9)]
    if case.support is None:  # rigid bearings: the FE model is the reference
        u = unbalance_response(fe_system(case, elements_per_shaft=80), case.unbalances, speeds, [st])
        ref = (u.Y[:, 0], u.Z[:, 0])
    else:
        ref = coupled_unbalance_response(case, speeds, [st]).at(st)
    print(f"{name}: top {top:.0f} rpm, modes in the range {np.round(fm, 1)} Hz; 1x compared at "
          f"{np.round(speeds * 30 / np.pi)} rpm")
    rows = []
    for label, n, w, ts in (("frequency bar", n_old, w_old, t1 - t0), ("orbit-aware", n_new, w_new, t2 - t1)):
        ea, ep = orbit_errors(case, n, speeds, ref, st)
        h, ps, sec = cost(case, n)
        rows.append(sec)
        print(f"  {label:13s}: N = {n:2d} ({w:.2f}x its tolerance, search {ts:.1f} s CPU); 1x worst {100 * ea:.2f} % "
              f"{ep:.2f} deg; step {h * 1e6:.1f} us, {ps * 1e6:.0f} us CPU per step, {sec:.1f} s CPU per simulated s", flush=True)
    print(f"  cost ratio orbit-aware / frequency bar: {rows[1] / rows[0]:.1f}x")
