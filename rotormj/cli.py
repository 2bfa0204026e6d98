"""Command-line interface: a thin layer over the library.

Every command takes an optional CASE file (default: the built-in reference pump).  With
``--json`` exactly one JSON document goes to stdout and nothing else; progress and messages
go to stderr.  Bad input exits with code 2 and a one-line message, no traceback.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import click
import numpy as np

from rotormj import __version__
from rotormj.errors import RotormjError

# Options that take several values after one flag (``--speed-rpm 0 1800 3600``); click takes
# one value per flag, so main() rewrites them to repeated flags before click parses.
MULTI_VALUE_OPTIONS = ("--speed-rpm", "--orbit-rpm")
RPM = math.pi / 30.0


def _expand_multi(argv: list[str]) -> list[str]:
    out, i = [], 0
    while i < len(argv):
        a = argv[i]
        out.append(a)
        if a in MULTI_VALUE_OPTIONS:
            i += 1
            first = True
            while i < len(argv):
                try:
                    float(argv[i])
                except ValueError:
                    break
                if not first:
                    out.append(a)
                out.append(argv[i])
                first = False
                i += 1
            continue
        i += 1
    return out


def _err(msg: str):
    click.echo(f"error: {msg}", err=True)
    sys.exit(2)


def _load(case_path):
    from rotormj.case.loader import load_case

    return load_case(case_path)


def _emit(doc: dict):
    click.echo(json.dumps(doc, indent=1, allow_nan=False, default=_json_default))


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _stderr_console():
    from rich.console import Console

    return Console(stderr=True)


def _progress(description: str, quiet: bool):
    """A rich progress bar on stderr, yielding a callback(done, total)."""
    from contextlib import contextmanager

    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    @contextmanager
    def cm():
        if quiet:
            yield lambda done, total: None
            return
        with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                      TimeRemainingColumn(), console=_stderr_console(), transient=True) as p:
            task = p.add_task(description, total=None)

            def cb(done, total):
                p.update(task, completed=done, total=total)

            yield cb

    return cm()


case_argument = click.argument("case", required=False, type=click.Path(dir_okay=False))
json_option = click.option("--json", "as_json", is_flag=True, help="Print one JSON document on stdout, nothing else.")
model_option = click.option("--model", default="auto", show_default=True,
                            type=click.Choice(["auto", "rotor", "improved", "full"]),
                            help="rotor: grounded bearings; improved: rotor + support chains; full: rotor + support FE model; "
                                 "auto: improved if the case has a [support], else rotor.")


def _frf_options(f):
    """The options ``frf`` and ``couple`` share: DOFs, frequency grid, spin speed."""
    for opt in reversed((
        click.option("--out", "outs", multiple=True, default=("impeller.y",), show_default=True, help="Output DOF label(s)."),
        click.option("--in", "ins", multiple=True, default=("impeller.y",), show_default=True, help="Input DOF label(s)."),
        click.option("--to-hz", default=300.0, show_default=True, type=click.FloatRange(min=0, min_open=True)),
        click.option("--lines", default=1000, show_default=True, type=click.IntRange(2)),
        click.option("--speed-rpm", default=0.0, show_default=True, type=float),
        click.option("--synchronous", is_flag=True, help="Rotor spin speed equal to the excitation frequency."),
    )):
        f = opt(f)
    return f


class _Group(click.Group):
    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except RotormjError as e:
            _err(str(e))


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="rotormj")
def cli():
    """rotormj: rotor vibration analysis on flexible supports.

    Every command defaults to the built-in reference pump case.
    """


# --------------------------------------------------------------------------- modal
@cli.command()
@case_argument
@click.option("--speed-rpm", multiple=True, type=float, help="Spin speeds, rpm (several after one flag: --speed-rpm 0 1800 3600).")
@click.option("--modes", default=8, show_default=True, type=click.IntRange(1))
@model_option
@json_option
def modal(case, speed_rpm, modes, model, as_json):
    """Damped natural frequencies, damping and whirl at spin speeds."""
    from rotormj.analysis.modal import modal_analysis
    from rotormj.models import build_system

    c = _load(case)
    sys_ = build_system(c, model)
    speeds = list(speed_rpm) or [0.0]
    results = [modal_analysis(sys_, s * RPM, n_modes=modes) for s in speeds]
    doc = {"case": c.name, "model": sys_.name, "speeds_rpm": speeds, "modes": [r.as_dicts() for r in results]}
    if as_json:
        _emit(doc)
        return
    from rich.table import Table

    from rich.console import Console

    t = Table(title=f"{c.name}: natural frequencies (Hz)")
    t.add_column("mode")
    for s in speeds:
        t.add_column(f"{s:g} rpm")
    for k in range(modes):
        row = [str(k)]
        for r in results:
            if k < r.frequency_hz.size:
                row.append(f"{r.frequency_hz[k]:.2f} {r.whirl[k][:3]} z={r.damping_ratio[k]:.3g}")
            else:
                row.append("")
        t.add_row(*row)
    Console().print(t)


# --------------------------------------------------------------------------- campbell
@cli.command()
@case_argument
@click.option("--to-rpm", default=6000.0, show_default=True, type=click.FloatRange(min=0, min_open=True))
@click.option("--from-rpm", default=0.0, show_default=True, type=click.FloatRange(min=0))
@click.option("--speeds", "n_speeds", default=50, show_default=True, type=click.IntRange(2))
@click.option("--modes", default=8, show_default=True, type=click.IntRange(1))
@click.option("--plot", type=click.Path(dir_okay=False), help="Write the Campbell diagram PNG here.")
@model_option
@json_option
def campbell(case, to_rpm, from_rpm, n_speeds, modes, plot, model, as_json):
    """Campbell diagram with tracked modes and 1x critical speeds."""
    from rotormj.analysis.campbell import campbell as run
    from rotormj.models import build_system

    c = _load(case)
    sys_ = build_system(c, model)
    with _progress("Campbell", as_json) as cb:
        r = run(sys_, np.linspace(from_rpm, to_rpm, n_speeds) * RPM, n_modes=modes, progress=cb)
    doc = {"case": c.name, "model": sys_.name, **r.to_dict()}
    if plot:
        from rotormj.plots import plot_campbell

        plot_campbell(r, plot, c.rated_speed_rpm, f"{c.name}: Campbell diagram")
        doc["plot"] = str(plot)
    if as_json:
        _emit(doc)
        return
    click.echo(f"critical speeds (1x): " + (", ".join(f"{x.speed_rpm:.1f} rpm ({x.whirl})" for x in r.critical_speeds) or "none in range"))
    if plot:
        click.echo(f"plot: {plot}")


# --------------------------------------------------------------------------- frf
def _freq_grid(to_hz: float, lines: int) -> np.ndarray:
    # no 0 Hz line: free-free substructures are singular there
    return np.linspace(to_hz / lines, to_hz, lines)


def _frf_doc(frf, speed_label):
    pairs = []
    for i, o in enumerate(frf.outputs):
        for j, n in enumerate(frf.inputs):
            h = frf.h[:, i, j]
            pairs.append({"output": o, "input": n, "real": h.real.tolist(), "imag": h.imag.tolist(),
                          "magnitude_m_per_n": np.abs(h).tolist(), "phase_deg": np.degrees(np.angle(h)).tolist(),
                          "peaks": _peaks(frf.freq_hz, np.abs(h), "frequency_hz", "magnitude_m_per_n")})
    return {"freq_hz": frf.freq_hz.tolist(), "speed_rpm": speed_label, "pairs": pairs}


def _peaks(x, y, xname, yname):
    from scipy.signal import find_peaks

    k, _ = find_peaks(y)
    return [{xname: float(x[i]), yname: float(y[i])} for i in k]


def _write_csv(frf, path):
    from rotormj.frf.io import write_csv

    write_csv(frf, path)


@cli.command()
@case_argument
@_frf_options
@click.option("--plot", type=click.Path(dir_okay=False))
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False))
@model_option
@json_option
def frf(case, outs, ins, to_hz, lines, speed_rpm, synchronous, plot, csv_path, model, as_json):
    """Receptance between DOFs (labels <station>.<y|z|ry|rz> or x=<m>.<dir>)."""
    from rotormj.analysis.frf import receptance
    from rotormj.models import build_system

    c = _load(case)
    sys_ = build_system(c, model)
    r = receptance(sys_, _freq_grid(to_hz, lines), list(outs), list(ins), speed_rad_s=speed_rpm * RPM, synchronous=synchronous)
    _report_frf(c, r, sys_.name, "synchronous" if synchronous else speed_rpm, csv_path, plot,
                f"{c.name}: receptance at {'synchronous speed' if synchronous else f'{speed_rpm:g} rpm'}", as_json)


def _report_frf(c, r, model_name, speed_label, csv_path, plot, title, as_json):
    """The shared tail of ``frf`` and ``couple``: CSV, plot, JSON or text."""
    doc = {"case": c.name, "model": model_name, **_frf_doc(r, speed_label)}
    if csv_path:
        _write_csv(r, csv_path)
        doc["csv"] = str(csv_path)
    if plot:
        from rotormj.plots import plot_frfs

        plot_frfs([(f"{o} / {n}", r.freq_hz, r.values(o, n)) for o in r.outputs for n in r.inputs], plot, title)
        doc["plot"] = str(plot)
    if as_json:
        _emit(doc)
        return
    for p in doc["pairs"]:
        pk = ", ".join(f"{q['frequency_hz']:.1f} Hz ({q['magnitude_m_per_n']:.3g} m/N)" for q in p["peaks"]) or "none"
        click.echo(f"{p['output']} / {p['input']}: static {p['magnitude_m_per_n'][0]:.4g} m/N; peaks: {pk}")


# --------------------------------------------------------------------------- unbalance
@cli.command()
@case_argument
@click.option("--to-rpm", default=6000.0, show_default=True, type=click.FloatRange(min=0, min_open=True))
@click.option("--from-rpm", default=0.0, show_default=True, type=click.FloatRange(min=0))
@click.option("--speeds", "n_speeds", default=1000, show_default=True, type=click.IntRange(2))
@click.option("--at", "stations", multiple=True, help="Station(s) to report (default: every disk and bearing).")
@click.option("--plot", type=click.Path(dir_okay=False))
@model_option
@json_option
def unbalance(case, to_rpm, from_rpm, n_speeds, stations, plot, model, as_json):
    """Synchronous unbalance response: amplitude, phase and orbit ellipse per station."""
    from rotormj.analysis.unbalance import unbalance_response
    from rotormj.models import build_system

    c = _load(case)
    sys_ = build_system(c, model)
    st = list(stations) or [d.name for d in c.disks] + [b.name for b in c.bearings]
    lo = max(from_rpm, to_rpm / n_speeds)
    speeds = np.linspace(lo, to_rpm, n_speeds) * RPM
    r = unbalance_response(sys_, c.unbalances, speeds, st)
    doc = {"case": c.name, "model": sys_.name, **r.to_dict()}
    doc["peaks"] = {s: {d: _peaks(r.speeds_rpm, np.abs(x), "speed_rpm", "amplitude_m")
                        for d, x in zip(("y", "z"), r.at(s))} for s in st}
    if plot:
        from rotormj.plots import plot_unbalance

        curves = []
        for s in st[:2]:
            y, z = r.at(s)
            curves += [(f"{s}.y", r.speeds_rpm, y), (f"{s}.z", r.speeds_rpm, z)]
        plot_unbalance(curves, plot, f"{c.name}: unbalance response", rated_speed_rpm=c.rated_speed_rpm)
        doc["plot"] = str(plot)
    if as_json:
        _emit(doc)
        return
    for s in st:
        for d in ("y", "z"):
            pk = doc["peaks"][s][d]
            txt = ", ".join(f"{p['speed_rpm']:.0f} rpm: {p['amplitude_m'] * 1e6:.2f} um" for p in pk) or "no peak in range"
            click.echo(f"{s}.{d}: {txt}")


# --------------------------------------------------------------------------- fit-support
@cli.command("fit-support")
@case_argument
@click.option("--frf", "frf_file", type=click.Path(dir_okay=False, exists=True),
              help="Support FRF file (CSV, UFF58, npz) at <bearing>.<y|z>; default: the case's [support].")
@click.option("--dof", "n_dof", type=click.IntRange(1), help="Chain size (default: one DOF per identified mode, "
              "plus one for the out-of-band residual).")
@click.option("--combine", type=click.Choice(["coupled", "driving"]), help="Eq. 12: coupled = H_driving + H_transfer "
              "(m = 1, default from the case), driving = H_driving (m = 0).")
@click.option("--drop-unrealizable", is_flag=True, default=None,
              help="Drop (and report) modes no chain can represent instead of failing.")
@click.option("--plot", type=click.Path(dir_okay=False), help="Support vs chain FRFs (the paper's Figure 3).")
@click.option("--write-case", "write_to", type=click.Path(dir_okay=False),
              help='Write the case with the fitted equivalent: [support] source = "network" (its masses and '
                   'matrices) or source = "chains".')
@click.option("--equivalent", type=click.Choice(["network", "chains"]),
              help="network: one passive mass-spring network keeping every mode at every bearing (default where "
                   "the support has transfer FRFs); chains: the paper's eq. 12 chains per bearing and direction.")
@json_option
def fit_support(case, frf_file, n_dof, combine, drop_unrealizable, plot, write_to, equivalent, as_json):
    """The support's equivalent: a multi-port network or chains per bearing and direction (eqs. 12, 25-28)."""
    from rotormj.supports.fitting import fit_case_support, fit_support_chains

    c = _load(case)
    if equivalent is None:
        equivalent = "network" if frf_file or (c.support is not None and c.support.source != "chains") else "chains"
    if equivalent == "network":
        _fit_support_network(c, frf_file, drop_unrealizable, plot, write_to, as_json)
        return
    if frf_file:
        from rotormj.frf.io import read_frf

        from rotormj.frf.core import FRF

        data = read_frf(frf_file)
        keep = data.freq_hz > 0  # a 0 Hz line carries no modal information
        data = FRF(data.freq_hz[keep], data.h[keep], data.outputs, data.inputs)
        fit = fit_support_chains(data, [b.name for b in c.bearings], combine or "coupled", n_dof, bool(drop_unrealizable))
    else:
        if c.support is None:
            _err("fit-support: the case has no [support]; give --frf FILE")
        if c.support.source == "chains":
            _err('fit-support: the case\'s support is already chains (source = "chains")')
        fit = fit_case_support(c, n_dof=n_dof, combine=combine, drop_unrealizable=drop_unrealizable)
    doc = {"case": c.name, "equivalent": "chains",
           "chains": {lab: {"mass_kg": ch.mass_kg.tolist(), "stiffness_n_per_m": ch.stiffness_n_per_m.tolist(),
                            "damping_n_s_per_m": ch.damping_n_s_per_m.tolist()} for lab, ch in fit.chains.items()},
           "fit_error_db": fit.fit_error_db, "dropped_modes": fit.dropped_modes}
    if plot:
        from rotormj.plots import plot_frfs

        curves = []
        for lab, (f, h, hf) in fit.data.items():
            curves += [(f"support {lab}", f, h), (f"chain {lab}", f, hf)]
        plot_frfs(curves, plot, f"{c.name}: support FRF (eq. 12) vs equivalent chains")
        doc["plot"] = str(plot)
    if write_to:
        from dataclasses import replace

        from rotormj.case.schema import ChainSpec, SupportSpec
        from rotormj.case.writer import write_case

        specs = tuple(ChainSpec(lab, ch.mass_kg, ch.stiffness_n_per_m, ch.damping_n_s_per_m) for lab, ch in fit.chains.items())
        write_case(replace(c, support=SupportSpec("chains", chains=specs)), write_to)
        doc["case_file"] = str(write_to)
    if as_json:
        _emit(doc)
        return
    for lab, ch in fit.chains.items():
        e = fit.fit_error_db.get(lab, {})
        click.echo(f"{lab}: {ch.mass_kg.size} masses, m1 = {ch.mass_kg[0]:.4g} kg, k1 = {ch.stiffness_n_per_m[0]:.4g} N/m; "
                   f"fit error max {e.get('max', float('nan')):.2f} dB, rms {e.get('rms', float('nan')):.2f} dB")
    for m in fit.dropped_modes:
        click.echo(f"dropped {m['dof']} mode at {m['frequency_hz']:.2f} Hz: {m['reason']}")
    if write_to:
        click.echo(f"case with the chains: {write_to}")


def _fit_support_network(c, frf_file, drop_unrealizable, plot, write_to, as_json):
    from rotormj.supports.network import fit_support_network, network_elements

    if frf_file:
        from rotormj.frf.io import read_frf
        from rotormj.supports.sources import port_labels

        data = read_frf(frf_file)
        ports = port_labels(c)
        fit = fit_support_network(data.select(ports, ports), ports, drop_unrealizable=bool(drop_unrealizable))
    else:
        if c.support is None:
            _err("fit-support: the case has no [support]; give --frf FILE")
        if c.support.source == "chains":
            _err('fit-support --equivalent network: a "chains" support has no transfer FRFs (use --equivalent chains)')
        from rotormj.supports.equivalent import fit_case_network

        fit = fit_case_network(c, drop_unrealizable=drop_unrealizable)
    net = fit.network
    doc = {"case": c.name, "equivalent": "network",
           "network": {"dofs": list(net.dofs), "ports": list(net.ports), "mass_kg": net.mass_kg.tolist(),
                       "stiffness_n_per_m": net.stiffness_n_per_m.tolist(), "damping_n_s_per_m": net.damping_n_s_per_m.tolist(),
                       "elements": network_elements(net), "modes": net.meta.get("modes", [])},
           "fit_error_db": fit.fit_error_db, "dropped_modes": fit.dropped_modes}
    if plot:
        from rotormj.plots import plot_frfs

        f, h, hn = fit.data["freq_hz"], fit.data["h_data"], fit.data["h_network"]
        curves = []
        for i, a in enumerate(net.ports):
            for j, b in enumerate(net.ports):
                if j >= i and f"{a}/{b}" in fit.fit_error_db:
                    curves += [(f"support {a}/{b}", f, h[:, i, j]), (f"network {a}/{b}", f, hn[:, i, j])]
        plot_frfs(curves, plot, f"{c.name}: support FRF matrix vs network")
        doc["plot"] = str(plot)
    if write_to:
        from dataclasses import replace

        from rotormj.case.schema import SupportSpec
        from rotormj.case.writer import write_case

        spec = {"dofs": net.dofs, "ports": net.ports, "mass_kg": tuple(net.mass_kg.tolist()),
                "stiffness_n_per_m": tuple(map(tuple, net.stiffness_n_per_m.tolist())),
                "damping_n_s_per_m": tuple(map(tuple, net.damping_n_s_per_m.tolist()))}
        write_case(replace(c, support=SupportSpec("network", network=spec, equivalent="network")), write_to)
        doc["case_file"] = str(write_to)
    if as_json:
        _emit(doc)
        return
    ne = len(doc["network"]["elements"])
    click.echo(f"network: {net.n_dof} masses ({len(net.ports)} housing points "
               f"{', '.join(f'{p} {m:.4g} kg' for p, m in zip(net.ports, net.mass_kg))}), {ne} spring-damper elements")
    for m in doc["network"]["modes"]:
        click.echo(f"  {m['kind']} {m['frequency_hz']:.2f} Hz, damping {100 * m['damping_ratio']:.2f} %")
    for k, e in fit.fit_error_db.items():
        click.echo(f"{k}: fit error max {e['max']:.3f} dB, rms {e['rms']:.3f} dB (0-{e['band_hz']:g} Hz, away from anti-resonances)")
    for m in fit.dropped_modes:
        click.echo(f"dropped mode at {m['frequency_hz']:.2f} Hz: {m['reason']}")
    if write_to:
        click.echo(f"case with the network: {write_to}")


# --------------------------------------------------------------------------- couple / compare
@cli.command()
@case_argument
@_frf_options
@click.option("--support-frf", type=click.Path(dir_okay=False, exists=True),
              help="Support FRF file (CSV, UFF58, npz) instead of the case's [support].")
@click.option("--plot", type=click.Path(dir_okay=False))
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False))
@json_option
def couple(case, outs, ins, to_hz, lines, speed_rpm, synchronous, support_frf, plot, csv_path, as_json):
    """Impedance coupling of the rotor with the support's FRFs (eq. 24, general form)."""
    from rotormj.coupling.paths import coupled_receptance

    c = _load(case)
    freq = _freq_grid(to_hz, lines)
    sup = None
    if support_frf:
        from rotormj.frf.io import read_frf
        from rotormj.supports.sources import port_labels

        data = read_frf(support_frf)
        ports = port_labels(c)
        sup = data.select(ports, ports).interpolate(freq)
    r = coupled_receptance(c, freq, list(outs), list(ins), speed_rad_s=speed_rpm * RPM, synchronous=synchronous, support=sup)
    _report_frf(c, r, "impedance coupling", "synchronous" if synchronous else speed_rpm, csv_path, plot,
                f"{c.name}: coupled receptance", as_json)


@cli.command()
@case_argument
@click.option("--plot-dir", type=click.Path(file_okay=False), help="Write the paper's Figures 3, 5, 6, 7 here.")
@click.option("--to-hz", default=300.0, show_default=True, type=click.FloatRange(min=0, min_open=True))
@click.option("--to-rpm", default=6000.0, show_default=True, type=click.FloatRange(min=0, min_open=True))
@click.option("--lines", default=1200, show_default=True, type=click.IntRange(10))
@json_option
def compare(case, plot_dir, to_hz, to_rpm, lines, as_json):
    """Full system, impedance coupling, the network and the chains side by side."""
    from rotormj.coupling.compare import compare_paths

    c = _load(case)
    if c.support is None:
        _err("compare: the case has no [support]; nothing to compare")
    with _progress("compare", as_json) as cb:
        res = compare_paths(c, to_hz=to_hz, to_rpm=to_rpm, lines=lines, plot_dir=plot_dir, progress=cb)
    if as_json:
        _emit(res)
        return
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"{c.name}: paths against {res['reference']}")
    for col in ("DOF", "path", "resonances (Hz)", "max |err| dB", "RMS err dB", "max rel err"):
        t.add_column(col)
    for dof, d in res["frf"].items():
        for name, p in d["paths"].items():
            t.add_row(dof, name, ", ".join(f"{q['frequency_hz']:.1f}" for q in p["peaks"]),
                      f"{p['max_abs_error_db']:.3g}", f"{p['rms_error_db']:.3g}", f"{p['max_rel_error']:.2g}")
    Console().print(t)
    for k, v in res.get("plots", {}).items():
        click.echo(f"{k}: {v}")


# --------------------------------------------------------------------------- mjcf / run-up
@cli.command("mjcf")
@case_argument
@click.option("--segments", type=click.IntRange(2), help="Shaft segments (default: automatic).")
@click.option("-o", "--output", "out", type=click.Path(dir_okay=False), help="MJCF file (default mjcf/<case>.xml).")
@click.option("--gravity/--no-gravity", default=None, help="Override [simulation] gravity.")
@json_option
def mjcf_cmd(case, segments, out, gravity, as_json):
    """Write the MuJoCo model (flexible-joint shaft on the support chains) as MJCF."""
    from rotormj.mjcf.generator import write_mjcf

    c = _load(case)
    path = Path(out) if out else Path("mjcf") / (_slug(c.name) + ".xml")
    write_mjcf(c, path, segments=segments, gravity=gravity)
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(path))
    doc = {"case": c.name, "mjcf": str(path), "nbody": m.nbody, "njnt": m.njnt, "nq": m.nq, "ntendon": m.ntendon,
           "segments": sum(1 for i in range(m.nbody) if m.body(i).name.startswith("seg"))}
    if as_json:
        _emit(doc)
    else:
        click.echo(f"wrote {path}: {doc['segments']} shaft segments, {m.nbody} bodies, {m.njnt} joints, {m.ntendon} tendons")


def _slug(name: str) -> str:
    import re

    return re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_").lower() or "case"


@cli.command("run-up")
@case_argument
@click.option("--from-rpm", type=click.FloatRange(min=0))
@click.option("--to-rpm", type=click.FloatRange(min=0))
@click.option("--rate-rpm-per-s", type=click.FloatRange(min=0, min_open=True))
@click.option("--dwell-rpm", type=click.FloatRange(min=0), help="Dwell at this speed instead of a ramp.")
@click.option("--duration-s", type=click.FloatRange(min=0, min_open=True), default=2.0, show_default=True,
              help="Dwell duration.")
@click.option("--coast-down", is_flag=True, help="Decelerate from [runup] stop_rpm to start_rpm.")
@click.option("--segments", type=click.IntRange(2))
@click.option("--timestep-s", type=click.FloatRange(min=0, min_open=True))
@click.option("--record-rate-hz", type=click.FloatRange(min=0, min_open=True))
@click.option("-o", "--output", "out", type=click.Path(dir_okay=False),
              help="MCAP log (default logs/<case>-<time>.mcap).")
@json_option
def run_up(case, from_rpm, to_rpm, rate_rpm_per_s, dwell_rpm, duration_s, coast_down, segments, timestep_s,
           record_rate_hz, out, as_json):
    """MuJoCo unbalance run-up (or dwell, coast-down) recorded to an MCAP log."""
    import time

    from rotormj.errors import SimulationError
    from rotormj.record import graceful_signals
    from rotormj.sim.profile import SpeedProfile
    from rotormj.sim.runup import run_profile

    c = _load(case)
    r = c.runup
    if coast_down:
        profile = SpeedProfile.coast_down(to_rpm if to_rpm is not None else r.stop_rpm, rate_rpm_per_s or r.rate_rpm_per_s,
                                          from_rpm if from_rpm is not None else r.start_rpm)
    elif dwell_rpm is not None:
        profile = SpeedProfile.dwell(dwell_rpm, duration_s)
    elif from_rpm is not None or to_rpm is not None or rate_rpm_per_s is not None:
        profile = SpeedProfile.ramp(from_rpm if from_rpm is not None else r.start_rpm,
                                    to_rpm if to_rpm is not None else r.stop_rpm,
                                    rate_rpm_per_s or r.rate_rpm_per_s, r.dwell_s)
    else:
        profile = SpeedProfile.from_case(c)
    path = Path(out) if out else Path("logs") / f"{_slug(c.name)}-{time.strftime('%Y%m%d-%H%M%S')}.mcap"
    path.parent.mkdir(parents=True, exist_ok=True)
    status, err = "completed", None
    with _sim_progress(profile.duration_s, as_json) as cb:
        try:
            with graceful_signals():
                res = run_profile(c, profile, out=path, segments=segments, timestep_s=timestep_s,
                                  record_rate_hz=record_rate_hz, keep_arrays=False, progress=cb)
            status = res.status
        except KeyboardInterrupt:
            status, res = "interrupted", None
        except SimulationError as e:
            status, res, err = "diverged", getattr(e, "result", None), str(e)
    doc = {"case": c.name, "log": str(path), "status": status}
    if res is not None:
        doc.update({"duration_s": res.duration_s, "timestep_s": res.timestep_s, "segments": res.segments,
                    "record_rate_hz": res.record_rate_hz, "steps": res.steps, "wall_s": res.wall_s,
                    "realtime_factor": res.realtime_factor, "us_per_step": res.us_per_step,
                    "max_speed_error_rpm": res.max_speed_error_rpm})
    if err:
        doc["error"] = err
    if as_json:
        _emit(doc)
    else:
        click.echo(f"{status}: {path}" + (f" ({res.duration_s:.2f} s simulated, realtime factor {res.realtime_factor:.2f}, "
                                          f"speed tracking error {res.max_speed_error_rpm:.3g} rpm)" if res else ""))
        if err:
            click.echo(f"error: {err}", err=True)
    if status == "diverged":
        sys.exit(1)
    if status == "interrupted":
        sys.exit(130)


def _sim_progress(duration_s: float, quiet: bool):
    from contextlib import contextmanager

    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    @contextmanager
    def cm():
        if quiet:
            yield lambda t, rpm, frac: None
            return
        with Progress(TextColumn("run-up"), BarColumn(), TextColumn("{task.fields[info]}"), TimeRemainingColumn(),
                      console=_stderr_console(), transient=True) as p:
            task = p.add_task("run-up", total=1.0, info="")

            def cb(t, rpm, frac):
                p.update(task, completed=frac, info=f"t = {t:.2f} / {duration_s:.2f} s, {rpm:.0f} rpm")

            yield cb

    return cm()


# --------------------------------------------------------------------------- review
@cli.command()
@click.argument("log", required=False, type=click.Path(dir_okay=False))
@click.option("--plot-dir", type=click.Path(file_okay=False), help="Write the PNG plots there.")
@click.option("--orbit-rpm", "orbit_rpm", multiple=True, type=click.FloatRange(min=0, min_open=True),
              help="Speed(s) for orbit plots (filtered 1x and raw), e.g. --orbit-rpm 1800 5900.")
@click.option("--predict", is_flag=True,
              help="Overlay the synchronous prediction (coupled FRFs) for the log's case, with differences in %.")
@click.option("--extract-case", "extract_to", type=click.Path(dir_okay=False),
              help="Write the case TOML attached to the log to this file.")
@click.option("--recover", "broken", type=click.Path(exists=True, dir_okay=False),
              help="Repair a killed recording first (with -o FIXED.mcap); LOG defaults to FIXED.")
@click.option("-o", "--output", "fixed", type=click.Path(dir_okay=False), help="Output of --recover.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@json_option
def review(log, plot_dir, orbit_rpm, predict, extract_to, broken, fixed, quiet, as_json):
    """Review a run-up log (MCAP): order tracking, critical speeds (API 684), orbits, spectrogram.

    The MCAP channels a log needs are in docs/mcap-channels.md.
    """
    from rotormj.review import extract_case, review_log

    extra = {}
    if broken:
        if not fixed:
            _err("--recover BROKEN.mcap needs -o FIXED.mcap")
        from rotormj.record import recover

        rep = recover(broken, fixed)
        extra["recovered"] = {"input": str(broken), "output": str(fixed), "samples": rep.samples,
                              "last_t_s": rep.last_t_s if math.isfinite(rep.last_t_s) else None,
                              "truncated": rep.truncated, "problem": rep.problem or None}
        click.echo(f"recovered {rep.samples} samples up to t = {rep.last_t_s:.6g} s from {broken} into {fixed}"
                   + (f" ({rep.problem})" if rep.problem else ""), err=True)
        log = log or fixed
    elif fixed:
        _err("-o is the output of --recover")
    if not log:
        _err("give a LOG file (or --recover BROKEN.mcap -o FIXED.mcap)")
    if extract_to:
        extra["extracted"] = extract_case(log, extract_to)
        click.echo(f"case written to {extract_to}", err=True)
    with _progress("review", quiet or as_json) as cb:
        r = review_log(log, plot_dir=plot_dir, orbit_rpm=tuple(orbit_rpm), predict=predict, progress=cb)
    doc = {**r.to_dict(), **extra}
    if as_json:
        _emit(doc)
        return
    s = doc["summary"]
    click.echo(f"{s['file']}: {s['samples']} samples, {s['duration_s']:.3f} s at {s['record_rate_hz']:.0f} Hz, "
               f"{s['speed_min_rpm']:.0f}-{s['speed_max_rpm']:.0f} rpm, phase from {s['phase_reference']}")
    c = s["case"]
    click.echo(f"case: {c['name'] or 'unknown'} (rated {c['rated_speed_rpm'] or '?'} rpm); "
               f"stations: {', '.join(s['stations'])}")
    peaks = doc["criticals"]["peaks"]
    if not peaks:
        click.echo("no critical speed in the run")
    for p in peaks:
        af = "n/a" if p["amplification_factor"] is None else f"{p['amplification_factor']:.2f}"
        click.echo(f"critical {p['station']}.{p['direction']}: {p['speed_rpm']:.0f} rpm, "
                   f"{p['amplitude_m'] * 1e6:.3g} um, AF {af}")
        if p["separation_margin_pct"] is not None:
            click.echo(f"  separation margin {p['separation_margin_pct']:.1f} % ({p['position']} rated), "
                       f"required {p['required_margin_pct']:.1f} %: {p['verdict']}")
        else:
            click.echo(f"  {p['verdict']}")
    if doc["prediction"]:
        for st, dd in doc["prediction"]["stations"].items():
            for d, v in dd.items():
                click.echo(f"prediction {st}.{d}: max |difference| {v['max_abs_difference_pct']:.2f} %, "
                           f"rms {v['rms_difference_pct']:.2f} %")
    for name, path in doc["plots"].items():
        click.echo(f"plot {name}: {path}")


# --------------------------------------------------------------------------- sweep
@cli.command()
@click.argument("study", type=click.Path(dir_okay=False, exists=True))
@click.option("--workers", type=click.IntRange(1), help="Local worker processes (default: the usable cores).")
@click.option("--scheduler", metavar="tcp://HOST:8786", help="Run on this Dask distributed scheduler instead.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), help="Output directory (default: logs/<study file stem>).")
@click.option("--retry-failed", is_flag=True, help="Compute the points that failed last time again.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
def sweep(study, workers, scheduler, out_dir, retry_failed, quiet):
    """Run a parameter study (docs/sweeps.md): one row per point in OUT/results.csv."""
    from rotormj.sweep import load_study, run_study

    if workers and scheduler:
        _err("give --workers or --scheduler, not both")
    st = load_study(study)
    out = Path(out_dir) if out_dir else Path("logs") / Path(study).stem
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    try:
        with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total} points"),
                      TimeRemainingColumn(), console=_stderr_console(), transient=True, disable=quiet) as p:
            task = p.add_task(f"sweep {st.name}", total=None)
            r = run_study(st, out, workers=workers, scheduler=scheduler, retry_failed=retry_failed,
                          progress=lambda done, total, eta_s: p.update(task, completed=done, total=total))
    except KeyboardInterrupt as e:
        r = e.args[0] if e.args else None
        if r is not None:
            click.echo(f"interrupted: {r.computed + r.skipped} of {r.total} points kept in {r.table_path}; "
                       "run the same command again to resume", err=True)
        sys.exit(130)
    click.echo(f"{r.total} points: {r.computed} computed, {r.skipped} already done, {r.failed} failed "
               f"({r.wall_s:.1f} s)")
    click.echo(f"table: {r.table_path}" + (f" (and {r.parquet_path.name})" if r.parquet_path else ""))
    for pth in r.plots:
        click.echo(f"plot: {pth}")


# --------------------------------------------------------------------------- demo
@cli.command()
@case_argument
@click.option("--out", "out_dir", default="logs/demo", show_default=True, type=click.Path(file_okay=False))
@click.option("--quick", is_flag=True, help="Coarser model and faster ramp (under a minute; used by the tests).")
@json_option
def demo(case, out_dir, quick, as_json):
    """The whole method on a case (default: the reference pump on its pedestal support)."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
    from rich.table import Table

    from rotormj.demo import run_demo

    err = _stderr_console()
    with Progress(TextColumn("{task.description:32s}"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                  TimeElapsedColumn(), console=err, disable=as_json) as p:
        tasks = {}

        def cb(name, done, total):
            if name not in tasks:
                tasks[name] = p.add_task(name, total=total)
            p.update(tasks[name], completed=done, total=total)

        res = run_demo(case, Path(out_dir), quick=quick, console=None if as_json else err, stage_progress=cb)
    if as_json:
        _emit(res.to_dict())
        return
    t = Table(title="rotormj demo: checks between stages")
    for col in ("check", "value", "bound", "ok"):
        t.add_column(col)
    for c in res.checks:
        t.add_row(c.name, f"{c.value:.3g} {c.unit}", f"{c.bound:g} {c.unit}", "[green]yes[/green]" if c.ok else "[red]NO[/red]")
    Console().print(t)
    crit = res.stages["campbell"]["critical_speeds"]
    click.echo("critical speeds (improved model): " + ", ".join(
        f"{c['speed_rpm']:.0f} rpm {c['whirl']} (SM {c['separation_margin_pct']:.0f} %)" for c in crit))
    click.echo(f"report: {Path(out_dir) / 'report.md'}")


def main(argv: list[str] | None = None):
    argv = list(sys.argv[1:] if argv is None else argv)
    cli.main(args=_expand_multi(argv), prog_name="rotormj", standalone_mode=True)


if __name__ == "__main__":
    main()
