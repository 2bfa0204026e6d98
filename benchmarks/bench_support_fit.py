"""Benchmark: support fits from FRF data, the new path against the previous one in the same run.

Cases (issue 13):
  1. a 4-port support file (the reference pump's pedestal, ib/ob x y/z, 2000 lines 1-800 Hz),
     every chain fitted (coupled, eq. 12) as `rotormj fit-support --frf` does;
  2. a 30-mass graded chain from its driving-point FRF (2000 lines, 2 % modal damping);
  3. the same with 1 % proportional noise.
Paths (switches in rotormj.supports.polefit / chains, left in for this comparison):
  new      = variable projection by Levenberg-Marquardt on the normal equations (FIT_METHOD "lm"),
             staged vector-fit stabilisation ("staged": a cheap order triple first, ending the
             search when it fits exactly), analytic damper Jacobian;
  previous = the same problem through scipy's trust-region solver ("varpro"), both order
             triples always ("triples") -- the path before this change;
  earliest = full-parameter nonlinear fit, vector fits at every order, finite-difference
             damper Jacobian (only with --earliest: about a minute).

Run: python benchmarks/bench_support_fit.py [--quick] [--earliest]
     (--quick: without the noisy 30-mass fit)
"""

import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

import rotormj.supports.chains as C
import rotormj.supports.polefit as P


def use(path: str):
    early = path == "earliest"
    P.FIT_METHOD = {"new": "lm", "previous": "varpro", "earliest": "full"}[path]
    P.STABILISATION = {"new": "staged", "previous": "triples", "earliest": "all"}[path]
    P.VF_TOL = 0.0 if early else 1e-7
    P.VF_MAX_LINES = 10**9 if early else 1000
    C.DAMPER_JACOBIAN = "2-point" if early else "analytic"


def graded_chain(n):
    """Light and stiff at the driving point (like real supports: every mode visible)."""
    i = np.arange(n)
    return C.Chain(20.0 * 1.15**i, 4e8 * 0.93**i)


def chain_err(a, b):
    if a.n_dof != b.n_dof:
        return float("inf")
    return max(np.max(np.abs(a.mass_kg / b.mass_kg - 1)), np.max(np.abs(a.stiffness_n_per_m / b.stiffness_n_per_m - 1)))


def main(quick=False, earliest=False):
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
    use("new")
    fit_support_chains(frf, ["ib", "ob"], "coupled", None, True)   # warm-up (imports), not timed
    paths = ("new", "previous") + (("earliest",) if earliest else ())
    for path in paths:
        t = time.perf_counter()
        use(path)
        t, c = time.perf_counter(), time.process_time()
        fit = fit_support_chains(frf, ["ib", "ob"], "coupled", None, True)
        t4, c4 = time.perf_counter() - t, time.process_time() - c
        modes = sum(len(r) for r in [fit.chains[k].mass_kg for k in fit.chains])
        print(f"[{path}] 4-port 2000 lines: {t4:.2f} s (CPU {c4:.2f} s), chains {', '.join(f'{k} {v.n_dof}' for k, v in fit.chains.items())} "
              f"({modes} masses)", flush=True)
        t, c = time.perf_counter(), time.process_time()
        r30 = C.fit_chain((f, h0), drop_unrealizable=True)
        t30, c30 = time.perf_counter() - t, time.process_time() - c
        print(f"[{path}] 30-mass chain, exact data: {t30:.2f} s (CPU {c30:.2f} s), {r30.chain.n_dof} masses, max rel. error in m, k "
              f"{chain_err(r30.chain, ch30):.1e}", flush=True)
        t30n = float("nan")
        if not quick:
            t = time.perf_counter()
            r30n = C.fit_chain((f, hn), drop_unrealizable=True)
            t30n = time.perf_counter() - t
            print(f"[{path}] 30-mass chain, 1 % noise: {t30n:.2f} s, {r30n.chain.n_dof} masses "
                  f"({len(r30n.dropped_modes)} modes dropped), m1 error {abs(r30n.chain.mass_kg[0] / ch30.mass_kg[0] - 1):.1e}",
                  flush=True)
        rows[path] = (t4, t30, t30n)
    use("new")
    # a second command on the same case: the stored fit (new process = empty memory memo)
    import tempfile
    from pathlib import Path

    import rotormj.supports.cache as cache
    from rotormj.case.loader import load_case, reference_rotor_case_text
    from rotormj.frf.io import write_csv
    from rotormj.supports.fitting import support_chains

    with tempfile.TemporaryDirectory() as d:
        os.environ["ROTORMJ_CACHE_DIR"] = str(Path(d) / "cache")
        write_csv(frf, Path(d) / "support.csv")
        (Path(d) / "case.toml").write_text(reference_rotor_case_text() + '\n[support]\nsource = "frf"\n'
                                           'file = "support.csv"\ndrop_unrealizable = true\n')
        t = time.perf_counter()
        support_chains(load_case(Path(d) / "case.toml"))
        t_first = time.perf_counter() - t
        cache._MEMO.clear()
        cache._DIGESTS.clear()
        c = load_case(Path(d) / "case.toml")
        t = time.perf_counter()
        support_chains(c)
        t_second = time.perf_counter() - t
        t = time.perf_counter()
        for _ in range(20):
            support_chains(c)
        t_again = (time.perf_counter() - t) / 20
        # the same case's default equivalent: the multi-port network (the CSV has transfer terms)
        from rotormj.supports.equivalent import equivalent_kind, support_equivalent

        c = load_case(Path(d) / "case.toml")
        kind = equivalent_kind(c)
        t = time.perf_counter()
        support_equivalent(c)
        n_first = time.perf_counter() - t
        cache._MEMO.clear()
        t = time.perf_counter()
        support_equivalent(load_case(Path(d) / "case.toml"))
        n_second = time.perf_counter() - t
        # a second command is a new process: time the support in one (the model-building imports
        # every command makes are done before the clock starts)
        import subprocess

        code = ("import time, rotormj.coupling.improved\n"
                "from rotormj.case.loader import load_case\n"
                "from rotormj.supports.equivalent import support_equivalent\n"
                f"c = load_case({str(Path(d) / 'case.toml')!r})\n"
                "t, p = time.perf_counter(), time.process_time()\n"
                "support_equivalent(c)\n"
                "print(time.perf_counter() - t, time.process_time() - p)\n")
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=dict(os.environ), check=True).stdout.split()
        p_wall, p_cpu = float(out[-2]), float(out[-1])
    print(f"case with the 4-port CSV, chains: first command {t_first:.2f} s on the support (fit + store), second "
          f"command {t_second * 1e3:.1f} ms (stored fit read), later model builds in the same process "
          f"{t_again * 1e3:.2f} ms")
    print(f"same case, its default equivalent ({kind}): first command {n_first:.2f} s (fit + store), second command "
          f"{n_second * 1e3:.1f} ms (stored network read, same process); in a new process (a real second command) "
          f"{p_wall * 1e3:.0f} ms wall, {p_cpu * 1e3:.0f} ms CPU (target < 0.2 s)")
    a = rows["new"]
    for old in paths[1:]:
        b = rows[old]
        print(f"speed-up ({old} / new): 4-port {b[0] / a[0]:.1f}x, 30-mass exact {b[1] / a[1]:.1f}x"
              + ("" if quick else f", 30-mass noisy {b[2] / a[2]:.1f}x"))


if __name__ == "__main__":
    main(quick="--quick" in sys.argv, earliest="--earliest" in sys.argv)
