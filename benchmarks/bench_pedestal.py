"""Benchmark of the built-in pedestal support: build, modes, FRF at 1000 lines; tuned figures.

Run: ``python benchmarks/bench_pedestal.py``.  Prints timings (best of repeats) and the
tuned resonances and compliances against the Table 4 chains.
"""

import time

import numpy as np

from rotormj.supports.pedestal import pedestal_support
from rotormj.supports.structure import structure_modes, structure_receptance

K_Y = [6.24e8, 6.23e8, 2.07e9, 1.23e9, 9.64e9, 4.68e10]
K_Z = [1.40e9, 7.21e9, 1.79e10, 7.98e10, 9.90e11, 1.55e13]


def best(fn, n=20):
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return min(ts), out


def main():
    t_build, m = best(pedestal_support, 10)
    f, phi = structure_modes(m)
    fr = np.linspace(0.3, 300.0, 1000)
    structure_receptance(m, fr)  # warm the mode cache, as any repeated use would
    t_frf, H = best(lambda: structure_receptance(m, fr))
    t_frf_cold, _ = best(lambda: structure_receptance(pedestal_support(), fr), 5)
    print(f"DOFs: {m.n_dof}")
    print(f"build (incl. damping eigensolve): {t_build * 1e3:.1f} ms")
    print(f"FRF 4x4 ports x 1000 lines, cached modes: {t_frf * 1e3:.2f} ms")
    print(f"build + FRF from scratch:                  {t_frf_cold * 1e3:.2f} ms")
    print("first natural frequencies, Hz:", np.round(f[:8], 1))
    fine = np.arange(1.0, 300.0, 0.02)
    Hf = structure_receptance(m, fine)
    for d, ks, f_ref in (("y", K_Y, 101.7), ("z", K_Z, 212.0)):
        c = Hf.values(f"ob.{d}", f"ob.{d}") + Hf.values(f"ob.{d}", f"ib.{d}")
        fp = fine[np.argmax(np.abs(c))]
        h0 = structure_receptance(m, [0.0])
        s0 = (h0.values(f"ob.{d}", f"ob.{d}") + h0.values(f"ob.{d}", f"ib.{d}"))[0].real
        s_ref = sum(1 / k for k in ks)
        print(f"{d}: combined-FRF peak {fp:.2f} Hz (target {f_ref}, ratio {fp / f_ref:.4f}); "
              f"static {s0:.3e} m/N (chains {s_ref:.3e}, ratio {s0 / s_ref:.3f})")


if __name__ == "__main__":
    main()
