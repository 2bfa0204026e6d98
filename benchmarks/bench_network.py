"""Benchmark and acceptance figures of the multi-port support network (issue 12).

Run: python benchmarks/bench_network.py [--quick]

Prints, each against the alternative measured in the same run:
- synthesis from modes (pedestal, modes given) against the chains' synthesis from the same modes;
- the network from a 4-port FRF file (the pedestal's receptance to 1200 Hz, 2000 lines, about
  10 modes) against the chains fitted to the same file;
- MuJoCo step cost on the reference case, network against chains, same segments and step,
  interleaved rounds (the machine is shared: the ratio is what counts);
- acceptance 1 (pedestal), 2 (overhung rotor on the coupled frame, FRF data only) and 4
  (1 % noise on 2000 lines) figures.
"""

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

QUICK = "--quick" in sys.argv


def med_time(fn, reps):
    ts = []
    out = None
    for _ in range(reps):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts)), out


def synthesis():
    from rotormj.case.loader import load_reference_case
    from rotormj.supports.fitting import structure_chains
    from rotormj.supports.network import network_from_structure
    from rotormj.supports.sources import support_structure
    from rotormj.supports.structure import structure_modes

    c = load_reference_case()
    s = support_structure(c)
    structure_modes(s)   # the FE eigenproblem is common to both and cached
    tn, net = med_time(lambda: network_from_structure(s), 20)
    tc, _ = med_time(lambda: structure_chains(s, ["ib", "ob"]), 5)
    print(f"synthesis from modes (pedestal, {net.n_dof} network DOFs): network {1e3 * tn:.2f} ms, "
          f"chains {1e3 * tc:.1f} ms (ratio network/chains {tn / tc:.2f}); target < 10 ms")


def frf_fit(d: Path):
    from rotormj.frf.core import FRF
    from rotormj.frf.io import read_frf, write_csv
    from rotormj.case.loader import load_reference_case
    from rotormj.supports.fitting import fit_support_chains
    from rotormj.supports.network import fit_support_network, network_fit_errors, network_receptance
    from rotormj.supports.sources import support_structure
    from rotormj.supports.structure import structure_receptance

    s = support_structure(load_reference_case())
    f = np.linspace(0.6, 1200, 2000)
    write_csv(structure_receptance(s, f), d / "pedestal_1200.csv")

    def net():
        data = read_frf(d / "pedestal_1200.csv")
        return fit_support_network(data, drop_unrealizable=True)

    import rotormj.supports.mimofit as MF

    fe = np.linspace(0.6, 300, 750)
    he = structure_receptance(s, fe).h
    res = {}
    net()                          # warm-up (imports, first file read), not timed
    for path, step, trial in (("new", "adaptive", "normal"), ("previous", 2, "qr")):
        # pole search on every k-th line (adaptive k <= 3, or every 2nd); line-search trials by
        # the semi-normal equations or by the full QR solve
        MF.SEARCH_STEP, MF.TRIAL_SSE = step, trial
        c0 = time.process_time()
        tn, nf = med_time(net, 3)
        cpu = (time.process_time() - c0) / 3
        res[path] = tn
        modes = [m for m in nf.modes]
        e = network_fit_errors(fe, he, network_receptance(nf.network, fe).h, s.ports)
        print(f"[{path}] network from a 4-port FRF file (2000 lines, 0.6-1200 Hz, {len(modes)} poles fitted, "
              f"{sum(m['in_band'] for m in modes)} in the band): {tn:.2f} s (CPU {cpu:.2f} s), worst entry 0-300 Hz "
              f"{max(v['max'] for v in e.values()):.3f} dB; target < 1 s")
    MF.SEARCH_STEP, MF.TRIAL_SSE = "adaptive", "normal"
    print(f"  speed-up (previous / new): {res['previous'] / res['new']:.1f}x")
    if not QUICK:
        data = read_frf(d / "pedestal_1200.csv")
        data = FRF(data.freq_hz, data.h, data.outputs, data.inputs)
        tc, _ = med_time(lambda: fit_support_chains(data, ["ib", "ob"], drop_unrealizable=True), 1)
        print(f"  chains fitted to the same file: {tc:.2f} s (ratio network/chains {tn / tc:.2f})")


def step_cost():
    import mujoco

    from rotormj.case.loader import load_reference_case
    from rotormj.mjcf.generator import build_spec
    from rotormj.sim.linearize import stable_timestep
    from rotormj.supports.equivalent import support_equivalent
    from rotormj.supports.fitting import support_chains

    c = load_reference_case()
    models = {}
    for name, eq in (("network", support_equivalent(c, "network")), ("chains", support_chains(c))):
        m = build_spec(c, 20, chains=eq).compile()
        models[name] = (m, stable_timestep(m))
    h = min(v[1] for v in models.values())
    times = {k: [] for k in models}
    n = 500 if QUICK else 2000
    for _ in range(3 if QUICK else 6):
        for name, (m, _) in models.items():
            m.opt.timestep = h
            d = mujoco.MjData(m)
            d.qvel[m.joint("spin").dofadr[0]] = 188.5
            t = time.perf_counter()
            for _ in range(n):
                mujoco.mj_step(m, d)
            times[name].append((time.perf_counter() - t) / n)
    tn, tc = np.median(times["network"]), np.median(times["chains"])
    print(f"MuJoCo step, reference case, 20 segments, RK4 h = {h:.3g} s: network {1e6 * tn:.0f} us "
          f"(nv {models['network'][0].nv}, {models['network'][0].ntendon} tendons), chains {1e6 * tc:.0f} us "
          f"(nv {models['chains'][0].nv}): ratio {tn / tc:.2f} (target <= 1.5); automatic step network "
          f"{models['network'][1]:.3g} s, chains {models['chains'][1]:.3g} s")


def acceptance(d: Path):
    from rotormj.analysis.frf import receptance
    from rotormj.case.loader import load_case, load_reference_case
    from rotormj.coupling.improved import full_system, improved_system
    from rotormj.coupling.paths import coupled_receptance, resonance_peaks
    from rotormj.frf.core import FRF
    from rotormj.supports.equivalent import fit_case_network
    from rotormj.supports.fitting import fit_case_support, support_chains
    from rotormj.supports.frame import write_overhung_frame_case
    from rotormj.supports.network import fit_support_network, network_fit_errors, network_receptance
    from rotormj.supports.sources import support_structure
    from rotormj.supports.structure import structure_modes, structure_receptance

    def db(a, b):
        return float(np.max(np.abs(20 * np.log10(np.abs(a) / np.abs(b)))))

    def shifts(f, a, ref):
        pa, pr = resonance_peaks(f, a), resonance_peaks(f, ref)
        return [100 * (min(pa, key=lambda q: abs(q["frequency_hz"] - p["frequency_hz"]))["frequency_hz"] / p["frequency_hz"] - 1)
                for p in pr] if pa else []

    # 1: pedestal
    c = load_reference_case()
    nf = fit_case_network(c)
    worst = max(nf.fit_error_db.items(), key=lambda kv: kv[1]["max"])
    print(f"[1] pedestal: support FRF, worst entry {worst[0]} {worst[1]['max']:.4f} dB over 0-300 Hz "
          "away from anti-resonances (bound 0.3 dB)")
    f = np.linspace(0.25, 300, 1200)
    dd = ["impeller.y", "impeller.z"]
    hf = receptance(full_system(c), f, dd, dd, method="direct").h
    hn = receptance(improved_system(c, chains=nf.network), f, dd, dd, method="direct").h
    hc = receptance(improved_system(c, chains=support_chains(c)), f, dd, dd, method="direct").h
    for k, lab in enumerate(dd):
        sn, sc = shifts(f, hn[:, k, k], hf[:, k, k]), shifts(f, hc[:, k, k], hf[:, k, k])
        print(f"    {lab} vs full system: network {db(hn[:, k, k], hf[:, k, k]):.4f} dB, shifts "
              f"{', '.join(f'{x:+.4f}' for x in sn)} %; chains {db(hc[:, k, k], hf[:, k, k]):.3f} dB, shifts "
              f"{', '.join(f'{x:+.3f}' for x in sc)} % (bounds 0.05 dB, 0.01 %)")
    # 2: overhung rotor on the coupled frame, FRF data only
    case = load_case(write_overhung_frame_case(d / "frame"))
    nf = fit_case_network(case)
    ch = fit_case_support(case, drop_unrealizable=True)
    fl = np.asarray(nf.data["freq_hz"])
    fl = fl[(fl > 0) & (fl <= 300)]          # the file's own lines: coupling without interpolation
    for rpm in (0.0, case.rated_speed_rpm):
        w = rpm * np.pi / 30
        hc_ = coupled_receptance(case, fl, dd, dd, speed_rad_s=w).h
        hn_ = receptance(improved_system(case, chains=nf.network), fl, dd, dd, speed_rad_s=w).h
        hch = receptance(improved_system(case, chains=ch.chains), fl, dd, dd, speed_rad_s=w).h
        for k, lab in enumerate(dd):
            sn, sc = shifts(fl, hn_[:, k, k], hc_[:, k, k]), shifts(fl, hch[:, k, k], hc_[:, k, k])
            print(f"[2] frame, {rpm:.0f} rpm, {lab} vs coupling: network {db(hn_[:, k, k], hc_[:, k, k]):.3f} dB, "
                  f"resonances {', '.join(f'{x:+.3f}' for x in sn)} %; chains {db(hch[:, k, k], hc_[:, k, k]):.1f} dB, "
                  f"resonances {', '.join(f'{x:+.1f}' for x in sc)} % (bounds 0.2 dB, 0.1 %)")
    # 4: 1 % noise on 2000 lines (pedestal FRF matrix, 0.4-800 Hz)
    s = support_structure(c)
    fn = np.linspace(0.4, 800, 2000)
    H = structure_receptance(s, fn)
    rng = np.random.default_rng(7)
    h = H.h * (1 + 0.01 * (rng.standard_normal(H.h.shape) + 1j * rng.standard_normal(H.h.shape)) / np.sqrt(2))
    t = time.perf_counter()
    nfit = fit_support_network(FRF(fn, h, H.outputs, H.inputs))
    dt = time.perf_counter() - t
    fr, phi = structure_modes(s)
    pp = phi[s.index(list(s.ports))]
    true = fr[(np.max(np.abs(pp), axis=0) > 1e-6 * np.abs(pp).max()) & (fr < 360)]
    got = np.array([m["frequency_hz"] for m in nfit.modes])
    ferr = [100 * float(np.min(np.abs(got / x - 1))) for x in true]
    fe = np.linspace(0.4, 300, 750)
    e = network_fit_errors(fe, structure_receptance(s, fe).h, network_receptance(nfit.network, fe).h, s.ports)
    print(f"[4] 1 % noise, 2000 lines: modes {', '.join(f'{x:.1f}' for x in true)} Hz found within "
          f"{max(ferr):.3f} % (bound 0.5 %); worst FRF entry {max(v['max'] for v in e.values()):.3f} dB "
          f"(bound 1 dB); fit {dt:.2f} s")


if __name__ == "__main__":
    import os

    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    print(f"load average {os.getloadavg()[0]:.1f} (2 cores; see findings on shared-machine timings)")
    synthesis()
    with tempfile.TemporaryDirectory() as td:
        frf_fit(Path(td))
        step_cost()
        acceptance(Path(td))
