"""Benchmark: chain synthesis and FRF fit (times and recovery errors).

Run: python benchmarks/bench_chains.py
"""

import time

import numpy as np

from rotormj.supports.chains import (
    Chain, chain_matrices, chain_modes, fit_chain, modal_damping_matrix, receptance_from_matrices,
    synthesize_chain,
)

TABLE4_Y = Chain([36, 311, 793, 868, 3650, 16760], [6.24e8, 6.23e8, 2.07e9, 1.23e9, 9.64e9, 4.68e10])


def graded(n, rng):
    return Chain(np.sort(10 ** rng.uniform(0, 3, n)), np.sort(10 ** rng.uniform(6, 9, n))[::-1])


def err(a, b):
    return max(np.max(np.abs(a.mass_kg / b.mass_kg - 1)),
               np.max(np.abs(a.stiffness_n_per_m / b.stiffness_n_per_m - 1)))


def timed(fn, reps):
    t = time.perf_counter()
    for _ in range(reps):
        out = fn()
    return (time.perf_counter() - t) / reps, out


def main():
    rng = np.random.default_rng(0)
    rows = {}
    for n in (6, 40):
        c = TABLE4_Y if n == 6 else graded(n, rng)
        f, r = chain_modes(c)
        dt, s = timed(lambda: synthesize_chain(f, r), 200 if n == 6 else 50)
        rows[n] = dt
        print(f"synthesis N={n:2d}: {dt * 1e3:8.3f} ms  max relative error {err(s, c):.2e}")
    print(f"synthesis time ratio N=40 / N=6: {rows[40] / rows[6]:.1f}")

    fq = np.linspace(0.4, 800.0, 2000)
    M, _, K = chain_matrices(TABLE4_Y)
    h0 = receptance_from_matrices(M, modal_damping_matrix(TABLE4_Y, 0.02), K, fq)
    g = np.random.default_rng(0)
    h = h0 * (1 + 0.01 * (g.standard_normal(fq.size) + 1j * g.standard_normal(fq.size)) / np.sqrt(2))
    dt, res = timed(lambda: fit_chain((fq, h)), 3)
    hm = res.frf_modal.h[:, 0, 0]
    hd = res.frf.h[:, 0, 0]
    print(f"noisy fit N=6 (2000 lines, 1 % proportional noise, 2 % damping): {dt:.2f} s")
    print(f"  max relative error in m, k vs Table 4 y: {err(res.chain, TABLE4_Y):.2e}")
    print(f"  relative L2 of FRF vs noise-free: modal damping {np.linalg.norm(hm - h0) / np.linalg.norm(h0):.2e}, "
          f"chain dampers {np.linalg.norm(hd - h0) / np.linalg.norm(h0):.2e}")
    print(f"  fit error vs data (chain dampers): max {res.fit_error_db['max']:.2f} dB, rms {res.fit_error_db['rms']:.3f} dB")
    print(f"  fit time / synthesis time: {dt / rows[6]:.0f}")


def pedestal_frf_data():
    """Chains of the pedestal from its combined FRFs as data (the FRF-only path) against the
    exact modal path (structure_chains: poles and residues from the model's modes)."""
    from rotormj.case.loader import load_reference_case
    from rotormj.supports.fitting import fit_support_chains, structure_chains
    from rotormj.supports.sources import support_frf, support_structure
    from rotormj.supports.structure import structure_modes

    case = load_reference_case()
    st = support_structure(case)
    fr, phi = structure_modes(st)
    fq = np.linspace(1.0, 800.0, 2000)
    data = support_frf(case, fq)
    dt, fit = timed(lambda: fit_support_chains(data, ["ib", "ob"], drop_unrealizable=True), 1)
    dt_exact, ex = timed(lambda: structure_chains(st, ["ib", "ob"]), 1)
    print(f"pedestal FRF data (1-800 Hz, 2000 lines, 2 % damping, noise-free): fit {dt:.2f} s, "
          f"exact modal path {dt_exact:.3f} s (ratio {dt / dt_exact:.0f})")
    for lab in ("ib.y", "ob.y", "ib.z", "ob.z"):
        b, d = lab.split(".")
        o = "ob" if b == "ib" else "ib"
        pb, po = phi[st.index([lab])[0]], phi[st.index([f"{o}.{d}"])[0]]
        r = pb * (pb + po)
        from rotormj.supports.chains import fit_chain
        pr = fit_chain((fq, data.values(lab, lab) + data.values(lab, f"{o}.{d}")), drop_unrealizable=True).poles
        worst_f = worst_r = 0.0
        for k, fk in enumerate(pr.natural_freq_hz):
            if fk > fq[-1]:
                continue
            j = int(np.argmin(np.abs(fr - fk)))
            worst_f = max(worst_f, abs(fk / fr[j] - 1))
            worst_r = max(worst_r, abs(pr.residues_per_kg[k] / r[j] - 1))
        e, x = fit.fit_error_db[lab], ex.fit_error_db[lab]
        drops = ", ".join(f"{m['frequency_hz']:.1f}" for m in fit.dropped_modes if m["dof"] == lab) or "-"
        print(f"  {lab}: in-band modes {', '.join(f'{v:.2f}' for v in pr.natural_freq_hz if v <= fq[-1])} Hz, "
              f"max rel. error vs exact: f {worst_f:.1e}, r {worst_r:.1e}; dropped {drops} Hz; "
              f"0-300 Hz error max {e['max']:.2f} dB rms {e['rms']:.2f} (exact path {x['max']:.2f} / {x['rms']:.2f})")


if __name__ == "__main__":
    main()
    pedestal_frf_data()
