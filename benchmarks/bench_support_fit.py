"""Benchmark: support fits from FRF data, the fast path against the earlier one in the same run.

Cases (issue 13):
  1. a 4-port support file (the reference pump's pedestal, ib/ob x y/z, 2000 lines 1-800 Hz),
     every chain fitted (coupled, eq. 12) as `rotormj fit-support --frf` does;
  2. a 30-mass graded chain from its driving-point FRF (2000 lines, 2 % modal damping);
  3. the same with 1 % proportional noise.
Earlier path = full-parameter nonlinear fit, vector fits at every order, finite-difference
damper Jacobian (switches in rotormj.supports.polefit / chains, left in for this comparison).

Run: python benchmarks/bench_support_fit.py [--quick]
"""

import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

import rotormj.supports.chains as C
import rotormj.supports.polefit as P


def use(path: str):
    fast = path == "fast"
    P.FIT_METHOD = "varpro" if fast else "full"
    P.STABILISATION = "triples" if fast else "all"
    P.VF_TOL = 1e-7 if fast else 0.0
    P.VF_MAX_LINES = 1000 if fast else 10**9
    C.DAMPER_JACOBIAN = "analytic" if fast else "2-point"


def graded_chain(n):
    """Light and stiff at the driving point (like real supports: every mode visible)."""
    i = np.arange(n)
    return C.Chain(20.0 * 1.15**i, 4e8 * 0.93**i)


def chain_err(a, b):
    if a.n_dof != b.n_dof:
        return float("inf")
    return max(np.max(np.abs(a.mass_kg / b.mass_kg - 1)), np.max(np.abs(a.stiffness_n_per_m / b.stiffness_n_per_m - 1)))


def main(quick=False):
    from rotormj.case.loader import load_reference_case
    from rotormj.supports.fitting import FIT_BAND_HZ, FIT_LINES, fit_support_chains
    from rotormj.supports.sources import support_frf

    print(f"load average: {os.getloadavg()[0]:.1f} (2 cores; figures scale with load)")
    frf = support_frf(load_reference_case(), np.linspace(*FIT_BAND_HZ, FIT_LINES))
    ch30 = graded_chain(30)
    fn, rn = C.chain_modes(ch30)
    f = np.linspace(2.0, 1.1 * fn[-1], 2000)
    M, _, K = C.chain_matrices(ch30)
    h0 = C.receptance_from_matrices(M, C.modal_damping_matrix(ch30, 0.02), K, f)
    g = np.random.default_rng(0)
    hn = h0 * (1 + 0.01 * (g.standard_normal(f.size) + 1j * g.standard_normal(f.size)) / np.sqrt(2))
    print(f"30-mass chain: modes {fn[0]:.1f} .. {fn[-1]:.1f} Hz, lines {f[0]:g} .. {f[-1]:.1f} Hz")

    rows = {}
    for path in ("fast", "earlier"):
        use(path)
        t = time.perf_counter()
        fit = fit_support_chains(frf, ["ib", "ob"], "coupled", None, True)
        t4 = time.perf_counter() - t
        modes = sum(len(r) for r in [fit.chains[k].mass_kg for k in fit.chains])
        t = time.perf_counter()
        r30 = C.fit_chain((f, h0))
        t30 = time.perf_counter() - t
        if quick and path == "earlier":
            t30n, r30n = float("nan"), None
        else:
            t = time.perf_counter()
            r30n = C.fit_chain((f, hn), drop_unrealizable=True)
            t30n = time.perf_counter() - t
        rows[path] = (t4, t30, t30n)
        print(f"[{path}] 4-port 2000 lines: {t4:.2f} s, chains {', '.join(f'{k} {v.n_dof}' for k, v in fit.chains.items())} "
              f"({modes} masses)")
        print(f"[{path}] 30-mass chain, exact data: {t30:.2f} s, {r30.chain.n_dof} masses, max rel. error in m, k "
              f"{chain_err(r30.chain, ch30):.1e}")
        if r30n is not None:
            print(f"[{path}] 30-mass chain, 1 % noise: {t30n:.2f} s, {r30n.chain.n_dof} masses "
                  f"({len(r30n.dropped_modes)} modes dropped), m1 error {abs(r30n.chain.mass_kg[0] / ch30.mass_kg[0] - 1):.1e}")
    use("fast")
    a, b = rows["fast"], rows["earlier"]
    print(f"speed-up (earlier / fast): 4-port {b[0] / a[0]:.1f}x, 30-mass exact {b[1] / a[1]:.1f}x"
          + ("" if quick else f", 30-mass noisy {b[2] / a[2]:.1f}x"))


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
