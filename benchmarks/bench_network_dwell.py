"""Acceptance 3 of issue 12: MuJoCo dwell orbits on the support network against impedance
coupling with the support FRF, at five speeds including near the criticals.

Case: the overhung rotor on the coupled bearing frame (rotormj.supports.frame), support as an
FRF file only, bearing dashpots 3e4 N s/m so that a dwell settles; the MuJoCo model is the
case's default (network equivalent, shear in the shaft).  Reference: impedance coupling of the
Timoshenko rotor FE with the support FRF file (the exact path for FRF data).  Also printed:
the MuJoCo model's own linearisation (what the time run converges to) and the FE improved
model on the network (the network's own error), to separate the time-domain transient, the
hinge-chain discretisation and the network.

Run: python benchmarks/bench_network_dwell.py [SEGMENTS|auto] [DWELL_S]

Where the error comes from (issue 12 acceptance 3, measured with this script and the
linearisation; the test that asserts the acceptance is tests/sim/test_orbits_network.py, on
the pump's pedestal network):
- (a) the shaft: until the disks got their own tilt hinges (shear on), the impeller turned
  with the segment's slope, not its section, a speed-dependent error that does not shrink with
  N (modes at 4250 rpm 0.1 % low at N = 40) and partly cancelled the chain's own +0.1 %
  (N = 20) at some speeds.  Now the chain converges to the FE improved model: 70.75 Hz mode
  +0.095 % at N = 20, +0.034 % at N = 40 (zig-zag spring included).
- (b) the network: the FE improved model on the network against coupling with the FRF file
  within 0.16 % / 0.13 degrees at these speeds; the MJCF carries the same network (its modes
  converge to the FE network's with N, the static 1x at 2000 rpm -0.36 % at N = 20 -> -0.13 %
  at 40): no residual-flexibility mass is missing.
- (c) the dwell: the least-damped modes are 0.8 % (70.75 Hz, tau = 0.29 s) and 1.3 %
  (62.9 Hz, 0.20 s): 1.2 s leaves ~1.6 % of the start transient.
- (d) the speeds: 3780 and 4250 rpm sit 0.6 % from the coupled criticals (3757 and 4222 rpm,
  peak of a 0.8 %-damped mode), where 1 % / 1 degree needs the natural frequency within
  ~0.01 %: more than 40 segments of this chain.  At 3 % from the criticals (the orbit
  tests' distance) 1 % needs ~0.02 %, N ~ 40 here (the automatic choice says so, best effort).
"""

import dataclasses
import sys
import tempfile
import time

import numpy as np

from rotormj.analysis.unbalance import unbalance_response
from rotormj.case.loader import load_case
from rotormj.coupling.improved import improved_system
from rotormj.coupling.paths import coupled_unbalance_response
from rotormj.mjcf.generator import build_spec
from rotormj.sim.linearize import unbalance_phasors
from rotormj.sim.orders import fit_1x
from rotormj.sim.profile import SpeedProfile
from rotormj.sim.runup import run_profile
from rotormj.sim.segments import segment_choice
from rotormj.supports.frame import write_overhung_frame_case

N_ARG = sys.argv[1] if len(sys.argv) > 1 else "20"
DWELL_S = float(sys.argv[2]) if len(sys.argv) > 2 else 1.2
# first 1x criticals of this case near 3780 and 4250 rpm (coupled FRF peaks 62.8 / 70.8 Hz)
SPEEDS_RPM = [2000.0, 3000.0, 3780.0, 4250.0, 6000.0]

with tempfile.TemporaryDirectory() as d:
    case = load_case(write_overhung_frame_case(d, bearing_c_n_s_per_m=3e4))
    case = case.replace(runup=dataclasses.replace(case.runup, stop_rpm=max(SPEEDS_RPM)))  # the choice covers them
    if N_ARG == "auto":
        N, why = segment_choice(case)
        print(why)
    else:
        N = int(N_ARG)
    m = build_spec(case, N).compile()
    w = np.array(SPEEDS_RPM) * np.pi / 30
    uc = coupled_unbalance_response(case, w, ["impeller"])
    un = unbalance_response(improved_system(case), case.unbalances, w, ["impeller"])
    print(f"{case.name}: {N} segments, dwell {DWELL_S} s, last 10 revolutions fitted; errors against coupling")
    for i, rpm in enumerate(SPEEDS_RPM):
        t = time.perf_counter()
        res = run_profile(case, SpeedProfile.dwell(rpm, DWELL_S), segments=N, record_rate_hz=rpm / 60 * 40, model=m)
        a = res["spin_angle_rad"]
        Y, Z = fit_1x(a, res["impeller.y"], 10), fit_1x(a, res["impeller.z"], 10)
        Yl, Zl = unbalance_phasors(m, case, [w[i]], "impeller")
        row = []
        for lab, got, ref, lin, net in (("y", Y, uc.Y[i, 0], Yl[0], un.Y[i, 0]), ("z", Z, uc.Z[i, 0], Zl[0], un.Z[i, 0])):
            row.append(f"{lab}: MuJoCo {100 * (abs(got) / abs(ref) - 1):+.2f} % {np.degrees(np.angle(got / ref)):+.2f} deg"
                       f" (its linearisation {100 * (abs(lin) / abs(ref) - 1):+.2f} %, FE network "
                       f"{100 * (abs(net) / abs(ref) - 1):+.3f} %)")
        print(f"{rpm:6.0f} rpm ({time.perf_counter() - t:.0f} s): " + "; ".join(row), flush=True)
