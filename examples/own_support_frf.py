"""Your own support FRFs (measured or from an FE model of the foundation), from CSV or UFF.

1. read the support receptances at the bearings, ``<bearing>.<y|z>`` (CSV, UFF58 or npz);
2. couple them with the rotor by impedance coupling (eq. 24): the rotor-on-support FRF at the
   impeller, with no model of the support at all;
3. fit the equivalent spring-mass chains (eqs. 12, 25-28) and write the case with them: the
   improved rotor model, which modal/campbell/unbalance and the MuJoCo run-up use;
4. check the improved model's resonances against the coupled FRF.

    python examples/own_support_frf.py support.csv
    python examples/own_support_frf.py support.uff --uff-nodes 1=ib 2=ob --case pump.toml
"""

import argparse

import numpy as np

import rotormj


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("frf_file", help="support FRFs at <bearing>.<y|z> (.csv, .uff/.unv, .npz)")
    ap.add_argument("--case", help="case file (default: the built-in reference pump; its own [support] is not used)")
    ap.add_argument("--uff-nodes", nargs="+", default=(), metavar="N=BEARING", help="UFF node -> bearing, e.g. 1=ib 2=ob")
    ap.add_argument("--lines", type=int, default=600, help="frequency lines of the FRFs compared")
    ap.add_argument("--write-case", default="pump_on_own_support.toml", help="the case with the fitted chains")
    ap.add_argument("--plot", help="also plot the coupled and improved-model FRFs here (PNG)")
    ap.add_argument("--force", action="store_true", help="overwrite existing outputs (as the CLI's --force)")
    a = ap.parse_args(argv)

    kw = {}
    if a.uff_nodes:
        kw["node_labels"] = {int(n): lab for n, lab in (s.split("=", 1) for s in a.uff_nodes)}
    support = rotormj.read_frf(a.frf_file, **kw)
    print(f"{a.frf_file}: {support.freq_hz.size} lines {support.freq_hz[0]:g}-{support.freq_hz[-1]:g} Hz, "
          f"DOFs {', '.join(support.outputs)}")
    case = rotormj.load_case(a.case)
    to_hz = float(min(300.0, support.freq_hz[-1]))
    lines = a.lines
    # the frequency lines of the comparison must lie inside the file's band
    lo = support.freq_hz[0]
    if to_hz / lines < lo:
        lines = int(to_hz / lo)
    dofs = [f"{case.disks[0].name}.y", f"{case.disks[0].name}.z"]

    coupled = rotormj.couple(case, support_frf=support, outputs=dofs, inputs=dofs, to_hz=to_hz, lines=lines)
    # the paper's chains (one per bearing direction); equivalent="network" fits the multi-port network
    fit = rotormj.fit_support(case, frf=support, drop_unrealizable=True, write_case=a.write_case, equivalent="chains", force=a.force)
    for lab, ch in fit.chains.items():
        e = fit.fit_error_db[lab]
        print(f"chain {lab}: {ch.mass_kg.size} masses; fit error max {e['max']:.2f} dB, rms {e['rms']:.2f} dB")
    for m in fit.dropped_modes:
        print(f"not carried by the chains: {m['dof']} mode at {m['frequency_hz']:.1f} Hz ({m['reason']})")
    print(f"case with the chains: {a.write_case}")

    improved = rotormj.frf(a.write_case, outputs=dofs, inputs=dofs, to_hz=to_hz, lines=lines, model="improved")
    for d in dofs:
        pc = [p["frequency_hz"] for p in coupled.peaks(d, d)]
        pi = [p["frequency_hz"] for p in improved.peaks(d, d)]
        print(f"{d}: resonances coupled {', '.join(f'{f:.1f}' for f in pc)} Hz; "
              f"improved model {', '.join(f'{f:.1f}' for f in pi)} Hz")
        h_c, h_i = np.abs(coupled.values(d, d)), np.abs(improved.values(d, d))
        print(f"{d}: improved vs coupled |H| max difference {np.max(np.abs(20 * np.log10(h_i / h_c))):.2f} dB")
    if a.plot:
        from rotormj.plots import plot_frfs

        curves = [(f"{lab} {d}", r.freq_hz, r.values(d, d)) for lab, r in (("coupled", coupled), ("improved", improved))
                  for d in dofs]
        plot_frfs(curves, a.plot, f"{case.name} on {a.frf_file}")
        print(f"plot: {a.plot}")


if __name__ == "__main__":
    main()
