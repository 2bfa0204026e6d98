"""``rotormj compare``: the paper's Figures 3, 5, 6, 7 and their numbers on one case."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rotormj.analysis.frf import receptance
from rotormj.analysis.unbalance import unbalance_response
from rotormj.case.schema import Case
from rotormj.coupling.improved import full_system, improved_system
from rotormj.coupling.paths import PathComparison, coupled_receptance, coupled_unbalance_response, resonance_peaks
from rotormj.rotor.assembly import rotor_system
from rotormj.supports.sources import case_chains, combined_frf, support_frf, support_structure

RPM = np.pi / 30


def compare_paths(case: Case, *, to_hz: float = 300.0, to_rpm: float | None = None, lines: int = 1200,
                  plot_dir: str | Path | None = None, progress=None, chains=None, figure_data: dict | None = None,
                  **mesh) -> dict:
    """Run every path available for ``case`` and compare them at :func:`compare_station`.

    Paths: ``full`` (rotor + the support's structural model, where there is one),
    ``coupled`` (impedance coupling with the support FRF), ``network`` (rotor + the
    multi-port network, :mod:`rotormj.supports.network`; not for a ``chains`` support),
    ``chains`` (rotor + the paper's eq. 12 chains), ``improved`` (the case's equivalent, the
    one every other command uses: ``improved_equivalent`` says which) and ``rigid supports``.

    Returns a JSON-ready dict: ``reference`` (``"full"`` if the support has a structural
    model, else ``"coupled"``), ``frf`` (per DOF: peaks, dB errors, resonance shifts of each
    path against the reference), ``unbalance`` (peaks per path and their differences from
    coupling), ``support_fit`` (Figure 3 errors of the chains), ``support_network_fit``
    (the network's error per support FRF entry), ``plots``.
    """
    from rotormj.supports.equivalent import equivalent_kind, fit_case_network

    step = (lambda k: progress(k, 5)) if progress else (lambda k: None)
    if to_rpm is None:
        from rotormj.case.defaults import top_speed_rpm

        to_rpm = top_speed_rpm(case)
    from rotormj.api._common import freq_grid
    from rotormj.supports.sources import support_low_hz

    freq = freq_grid(to_hz, lines, support_low_hz(case))   # inside a measured support's band
    station = compare_station(case)
    dofs = [f"{station}.y", f"{station}.z"]
    has_full = case.support.source == "chains" or support_structure(case) is not None
    fit = None
    given = chains is not None and not isinstance(chains, dict)
    if given:  # a network passed in
        net_fit, network, chains = None, chains, None
    else:
        # errors and the network only: a stored fit will do
        net_fit = fit_case_network(case, use_cache=True) if case.support.source != "chains" else None
        network = net_fit.network if net_fit is not None else None
    if chains is None:
        if case.support.source == "chains":
            chains = case_chains(case)
        else:
            from rotormj.supports.fitting import fit_case_support

            fit = fit_case_support(case, use_cache=True)  # chains only: a stored fit will do
            chains = fit.chains
        kind = "network" if given else equivalent_kind(case)
    else:
        kind = "chains"
    systems = {"chains": improved_system(case, chains=chains, **mesh)}
    if network is not None:
        systems["network"] = improved_system(case, chains=network, **mesh)
    imp = systems[kind]
    rigid = rotor_system(case, **mesh)
    # Which paths exist: a structural support has a full system (rotor + its FE model); for a
    # chains support the rotor on its chains IS the full system and the improved model, so
    # only coupling vs that assembly is a comparison; FRF data have no full system at all.
    improved_is_full = case.support.source == "chains"
    full = full_system(case, **mesh) if has_full and not improved_is_full else (imp if has_full else None)
    step(1)
    out: dict = {"case": case.name, "station": station, "reference": "full" if full is not None else "coupled",
                 "improved_equivalent": kind, "frf": {}, "plots": {},
                 "paths": _paths_available(case, full is not None, improved_is_full, kind)}
    hc = coupled_receptance(case, freq, dofs, dofs, **mesh)
    hs = {k: receptance(v, freq, dofs, dofs) for k, v in systems.items()}
    hi = hs[kind]
    hr = receptance(rigid, freq, dofs, dofs)
    hf = receptance(full, freq, dofs, dofs, method="direct") if full is not None else None
    step(2)
    comps = {}
    for k, dof in enumerate(dofs):
        curves = {"coupled": hc.h[:, k, k], "improved": hi.h[:, k, k]}
        curves.update({name: h.h[:, k, k] for name, h in hs.items()})
        curves["rigid supports"] = hr.h[:, k, k]
        if hf is not None:
            curves = {"full": hf.h[:, k, k], **curves}
        if improved_is_full:
            # the same system as "full": comparing it would be no check
            del curves["improved"]
            del curves["chains"]
        comps[dof] = PathComparison(freq, dof, curves)
        out["frf"][dof] = comps[dof].summary(out["reference"])
    if net_fit is not None:
        out["support_network_fit"] = {"fit_error_db": net_fit.fit_error_db, "dropped_modes": net_fit.dropped_modes,
                                      "n_dof": net_fit.network.n_dof}

    # Figure 3: support (combined, eq. 12) against the chain fitted to it, at each bearing
    sup = support_frf(case, freq)
    bear = [b.name for b in case.bearings]
    from rotormj.supports.chains import chain_receptance

    fig3 = {}
    for d in ("y", "z"):
        for lab, h in combined_frf(sup, bear, d, case.support.combine).items():
            hfit = chain_receptance(chains[lab], freq)
            e = 20 * np.log10(np.abs(hfit) / np.abs(h))
            fig3[lab] = {"max_abs_error_db": float(np.max(np.abs(e))), "rms_error_db": float(np.sqrt(np.mean(e**2))),
                         "support_peaks": resonance_peaks(freq, h), "chain_peaks": resonance_peaks(freq, hfit),
                         "_curves": (h, hfit)}
    out["support_fit"] = {k: {kk: vv for kk, vv in v.items() if kk != "_curves"} for k, v in fig3.items()}
    if fit is not None:
        out["support_fit_dropped_modes"] = fit.dropped_modes
    step(3)

    # Figure 7: unbalance responses, improved model against coupling
    lo_rpm = to_rpm / 600
    if case.support.source == "frf":
        # FRF data cannot be extrapolated below their first line
        from rotormj.supports.sources import support_data

        lo_rpm = max(lo_rpm, 60.0 * float(support_data(case).frf.freq_hz[0]) * (1 + 1e-9))
    speeds = np.linspace(lo_rpm, to_rpm, 600) * RPM
    us = {name: unbalance_response(sys_, case.unbalances, speeds, [station]) for name, sys_ in systems.items()}
    ui = us[kind]
    uc = coupled_unbalance_response(case, speeds, [station], **mesh)
    ub = {}
    for k, d in enumerate("yz"):
        a, b = ui.at(station)[k], uc.at(station)[k]
        pa = resonance_peaks(speeds * 30 / np.pi, a)
        pb = resonance_peaks(speeds * 30 / np.pi, b)
        rpm = speeds * 30 / np.pi
        off = np.ones(rpm.size, dtype=bool)
        # away from resonances and anti-resonances (+/- 5 %), where damping decides the
        # amplitude (at a trough the relative difference of two near-zero responses means little)
        troughs = resonance_peaks(rpm, 1 / a) + resonance_peaks(rpm, 1 / b)
        for p in pa + pb + troughs:
            off &= np.abs(rpm / p["frequency_hz"] - 1) > 0.05
        rel = np.abs(a - b) / np.abs(b)
        ub[d] = {"improved_peaks": [{"speed_rpm": p["frequency_hz"], "amplitude_m": p["magnitude_m_per_n"]} for p in pa],
                 "coupled_peaks": [{"speed_rpm": p["frequency_hz"], "amplitude_m": p["magnitude_m_per_n"]} for p in pb],
                 "max_rel_difference": float(np.max(np.abs(a - b)) / np.max(np.abs(b))),
                 "off_resonance_max_rel_difference": float(np.max(rel[off])) if np.any(off) else None,
                 # each equivalent against coupling (the exact path)
                 "paths": {name: {"peaks": [{"speed_rpm": p["frequency_hz"], "amplitude_m": p["magnitude_m_per_n"]}
                                            for p in resonance_peaks(rpm, u.at(station)[k])],
                                  "max_rel_difference": float(np.max(np.abs(u.at(station)[k] - b)) / np.max(np.abs(b)))}
                           for name, u in us.items()}}
    out["unbalance"] = ub
    step(4)

    if plot_dir is not None:
        out["plots"] = _plots(Path(plot_dir), case, freq, comps, fig3, speeds, ui, uc, station)
    if figure_data is not None:   # what compare_figures needs (CompareResult.plot)
        figure_data.update(case=case, freq=freq, comps=comps, fig3=fig3, speeds=speeds, ui=ui, uc=uc, station=station)
    step(5)
    return out


def compare_station(case: Case) -> str:
    """Where the paths are compared: the disk carrying the (first) unbalance, else the first
    disk, else the unbalance itself (the excitation point is where the response is largest)."""
    if case.disks and case.unbalances:
        x = case.unbalances[0].position_m
        return min(case.disks, key=lambda d: abs(d.position_m - x)).name
    return case.disks[0].name if case.disks else case.unbalances[0].name


def _paths_available(case: Case, has_full: bool, improved_is_full: bool, equivalent: str = "chains") -> dict:
    """What each path is for this case (the demo and ``compare`` say which comparisons exist)."""
    src = case.support.source
    if improved_is_full:
        full = "rotor + the given chains, assembled (the improved model is this same system)"
    elif has_full:
        full = f"rotor + the support's structural model ({src}), assembled"
    else:
        full = None
    return {"full": full,
            "coupled": f"impedance coupling of the rotor FRF with the support FRF ({src})",
            "improved": None if improved_is_full else f"rotor + the case's equivalent ({equivalent})",
            "network": None if improved_is_full else "rotor + the multi-port support network (every mode at every bearing)",
            "chains": None if improved_is_full else "rotor + equivalent chains fitted to the support (eq. 12)"}


def _plots(d: Path, case, freq, comps, fig3, speeds, ui, uc, station) -> dict:
    from rotormj.plots import save

    out = {}
    for k, (fname, fig) in compare_figures(case, freq, comps, fig3, speeds, ui, uc, station).items():
        save(fig, d / fname)
        out[k] = str(d / fname)
    return out


def compare_figures(case, freq, comps, fig3, speeds, ui, uc, station) -> dict:
    """The paper's Figures 3, 5, 6, 7 for this case: ``{key: (file name, Figure)}``.

    Figure 5 only with a full system (no coupling against itself); per direction the same
    colour for a support FRF and its chain (solid, dashed)."""
    from rotormj.plots import frf_figure, unbalance_figure

    p = {}
    for dr in ("y", "z"):
        curves = []
        for k, (lab, v) in enumerate((lab, v) for lab, v in fig3.items() if lab.endswith("." + dr)):
            c = f"C{k % 10}"
            curves += [(f"support {lab} (combined, eq. 12)", freq, v["_curves"][0], {"color": c, "ls": "-", "lw": 1.6}),
                       (f"chain {lab}", freq, v["_curves"][1], {"color": c, "ls": "--", "lw": 1.2})]
        p[f"figure3_{dr}"] = (f"figure3_support_vs_chain_{dr}.png",
                              frf_figure(curves, f"Fig. 3 ({dr}): support FRF vs equivalent chain"))
    ref = "full" if "full" in next(iter(comps.values())).curves else "coupled"
    ref_style = {"color": "k", "ls": "-", "lw": 2.2, "alpha": 0.5}
    rigid = {"color": "0.5", "ls": ":", "lw": 1.1}
    for dof, c in comps.items():
        dr = dof.rsplit(".", 1)[1]
        # only plots that compare two different paths (no coupling against itself)
        if ref == "full":
            p[f"figure5_{dr}"] = (f"figure5_coupled_vs_full_{dr}.png", frf_figure(
                [(ref, freq, c.curves[ref], ref_style), ("impedance coupling", freq, c.curves["coupled"], {"color": "C3", "ls": "--"}),
                 ("rigid supports", freq, c.curves["rigid supports"], rigid)],
                f"Fig. 5 ({dof}): impedance coupling vs full system"))
        eqs = [(f"improved model, {k}", freq, c.curves[k], {"color": f"C{i}", "ls": ("--", "-.")[i % 2]})
               for i, k in enumerate(k for k in ("network", "chains") if k in c.curves)]
        if eqs:
            p[f"figure6_{dr}"] = (f"figure6_improved_vs_{ref}_{dr}.png", frf_figure(
                [(ref, freq, c.curves[ref], ref_style), *eqs, ("rigid supports", freq, c.curves["rigid supports"], rigid)],
                f"Fig. 6 ({dof}): improved model vs {'full system' if ref == 'full' else 'impedance coupling'}"))
    rpm = speeds * 30 / np.pi
    y_i, z_i = ui.at(station)
    y_c, z_c = uc.at(station)
    p["figure7"] = ("figure7_unbalance_improved_vs_coupled.png", unbalance_figure(
        # one colour per direction: the improved model solid, coupling (exact) dashed over it
        [(f"{station}.y improved", rpm, y_i, {"color": "C0", "ls": "-", "lw": 2.0, "alpha": 0.6}),
         (f"{station}.y coupled", rpm, y_c, {"color": "C0", "ls": "--"}),
         (f"{station}.z improved", rpm, z_i, {"color": "C1", "ls": "-", "lw": 2.0, "alpha": 0.6}),
         (f"{station}.z coupled", rpm, z_c, {"color": "C1", "ls": "--"})],
        f"Fig. 7: unbalance response at {station}", rated_speed_rpm=case.rated_speed_rpm))
    return p