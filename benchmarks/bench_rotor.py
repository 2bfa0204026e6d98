"""Rotor FE analyses on the reference pump: receptance, Campbell, unbalance response.

Prints wall times (best of 5) and the ratio to ROSS 2.3's figures on this machine class
(../shared/reference/findings.md: run_freq_response 1000 frequencies 9.5 s, run_campbell 50
speeds 4.5 s, run_unbalance_response 1000 speeds 9.7 s) and, measured in the same run, to
the batched direct solve the modal method replaces.  Targets: 0.05 s, 0.3 s, 0.05 s.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_rotor.py [--campbell]

The first lines (issue 17, target 0.09 s) time ``campbell`` on the reference case's rotor
model and its default improved model against ``method="general"`` (the previous path).
"""

import time

import numpy as np

from rotormj.analysis.campbell import campbell
from rotormj.analysis.frf import receptance
from rotormj.analysis.unbalance import unbalance_response
from rotormj.case.loader import load_reference_case
from rotormj.models import build_system
from rotormj.rotor.assembly import rotor_system

RPM = np.pi / 30


def best(fn, n=5):
    t = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def campbell_paths(n=5):
    """Issue 17: today's Campbell path (method="general": a general eigensolve per speed, all
    synchronous roots from the full pencil) against the fast one, same run, both models."""
    case = load_reference_case()
    print("Campbell, 50 speeds 0-6000 rpm, 8 modes (target 0.09 s); general = the previous path")
    for model in ("rotor", "auto"):
        s = build_system(case, model)
        sp = np.linspace(0, 6000, 50) * RPM
        t = best(lambda: campbell(s, sp), n)
        tg = best(lambda: campbell(s, sp, method="general"), n)
        print(f"  {s.name:60s} n={s.n:4d}  fast {t:7.4f} s  general {tg:7.4f} s  ratio {tg / t:5.2f}  "
              f"{'OK' if t <= 0.09 else 'MISSED'}")


def main():
    case = load_reference_case()
    s = rotor_system(case)
    si = build_system(case, "auto")
    f = np.linspace(0.3, 300, 1000)
    speeds = np.linspace(6, 6000, 1000) * RPM
    out = ["impeller.y", "impeller.z"]
    rows = [
        ("receptance, 1000 frequencies, at 1800 rpm", 0.05, 9.5,
         lambda: receptance(s, f, out, out, speed_rad_s=1800 * RPM),
         lambda: receptance(s, f, out, out, speed_rad_s=1800 * RPM, method="direct")),
        ("Campbell, 50 speeds, 8 modes", 0.3, 4.5,
         lambda: campbell(s, np.linspace(0, 6000, 50) * RPM, n_modes=8),
         lambda: campbell(s, np.linspace(0, 6000, 50) * RPM, n_modes=8, n_basis=0)),
        ("Campbell, 50 speeds, 8 modes, improved model", 0.3, 4.5,
         lambda: campbell(si, np.linspace(0, 6000, 50) * RPM, n_modes=8),
         lambda: campbell(si, np.linspace(0, 6000, 50) * RPM, n_modes=8, method="general")),
        ("unbalance response, 1000 speeds, 3 stations", 0.05, 9.7,
         lambda: unbalance_response(s, case.unbalances, speeds, ["impeller", "ib", "ob"]),
         lambda: unbalance_response(s, case.unbalances, speeds, ["impeller", "ib", "ob"], method="direct")),
    ]
    print(f"reference pump rotor: {s.n} DOFs")
    print(f"{'work':48s} {'time s':>8s} {'target':>7s} {'alt s':>8s} {'alt/us':>7s} {'ROSS/us':>8s}")
    for name, target, ross, fast, alt in rows:
        t = best(fast)
        ta = best(alt, 2)
        print(f"{name:48s} {t:8.4f} {target:7.2f} {ta:8.3f} {ta / t:7.1f} {ross / t:8.0f}   "
              f"{'OK' if t <= target else 'MISSED'}")
    print("alt = the same result by batched direct solves (receptance, unbalance) or the full-size "
          "eigenproblem at every speed (Campbell), the previous method='general' path (improved model); ROSS figures from findings.md, not rerun here")


if __name__ == "__main__":
    import sys

    campbell_paths()
    if "--campbell" not in sys.argv:
        main()
