"""``rotormj demo``: the method on a case, stage by stage, into a folder of plots and a report.

Stages that exist so far: the rotor's modal table at rest and at the rated speed, the
Campbell diagram with critical speeds and API 684 separation margins, and the unbalance
response.  Each later stage (supports, coupling, MuJoCo run-up, review) adds itself here.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

RPM = math.pi / 30


def separation_margin_pct(critical_rpm: float, rated_rpm: float) -> float:
    """API 684 separation margin of a critical from the rated speed, % of rated speed."""
    return abs(critical_rpm - rated_rpm) / rated_rpm * 100.0


def run_demo(case_path, out_dir: Path, quick: bool = False, console=None) -> dict:
    """Run every available stage; write PNGs, ``summary.json`` and ``report.md`` into ``out_dir``."""
    from rotormj.analysis.campbell import campbell
    from rotormj.analysis.modal import modal_analysis
    from rotormj.analysis.unbalance import unbalance_response
    from rotormj.case.loader import load_case
    from rotormj.models import build_system
    from rotormj.plots import plot_campbell, plot_unbalance

    say = console.print if console is not None else (lambda *a, **k: None)
    out_dir.mkdir(parents=True, exist_ok=True)
    case = load_case(case_path)
    system = build_system(case, elements_per_shaft=16 if quick else 24)
    rated = case.rated_speed_rpm or 1800.0
    summary: dict = {"case": case.name, "model": system.name, "stages": {}}

    say(f"[bold]rotormj demo[/bold]: {case.name}  ({system.n} DOFs)")
    modes = {s: modal_analysis(system, s * RPM, n_modes=8) for s in (0.0, rated)}
    summary["stages"]["modal"] = {f"{s:g} rpm": m.as_dicts() for s, m in modes.items()}
    say(f"modal: first natural frequency at rest {modes[0.0].frequency_hz[0]:.2f} Hz")

    top = 2 * 3600.0 if not quick else 6000.0
    cb = campbell(system, np.linspace(0, top, 20 if quick else 60) * RPM, n_modes=8)
    png = plot_campbell(cb, out_dir / "campbell.png", rated, f"{case.name}: Campbell diagram")
    crit = [{**c.as_dict(), "separation_margin_pct": separation_margin_pct(c.speed_rpm, rated)} for c in cb.critical_speeds]
    summary["stages"]["campbell"] = {"critical_speeds": crit, "plot": png.name}
    say("critical speeds: " + (", ".join(f"{c['speed_rpm']:.0f} rpm ({c['whirl']}, SM {c['separation_margin_pct']:.0f} %)" for c in crit) or "none"))

    if case.unbalances:
        st = [d.name for d in case.disks][:1] or [case.unbalances[0].name]
        ur = unbalance_response(system, case.unbalances, np.linspace(top / 400, top, 400) * RPM, st)
        y, z = ur.at(st[0])
        png2 = plot_unbalance([(f"{st[0]}.y", ur.speeds_rpm, y), (f"{st[0]}.z", ur.speeds_rpm, z)], out_dir / "unbalance.png",
                              f"{case.name}: unbalance response at {st[0]}", [c["speed_rpm"] for c in crit], rated)
        summary["stages"]["unbalance"] = {"station": st[0], "peak_y_m": float(np.abs(y).max()),
                                          "peak_z_m": float(np.abs(z).max()), "plot": png2.name}

    (out_dir / "summary.json").write_text(json.dumps(summary, indent=1))
    lines = [f"# rotormj demo: {case.name}", "", f"Model: {system.name}, {system.n} DOFs.", "",
             "## Natural frequencies", "", "| mode | at rest (Hz) | whirl | at rated (Hz) | whirl |", "|---|---|---|---|---|"]
    m0, m1 = modes[0.0], modes[rated]
    for k in range(min(m0.frequency_hz.size, m1.frequency_hz.size)):
        lines.append(f"| {k} | {m0.frequency_hz[k]:.2f} | {m0.whirl[k]} | {m1.frequency_hz[k]:.2f} | {m1.whirl[k]} |")
    lines += ["", "## Critical speeds (1x) and API 684 separation margins", "",
              "| speed (rpm) | whirl | separation margin (% of rated) |", "|---|---|---|"]
    lines += [f"| {c['speed_rpm']:.0f} | {c['whirl']} | {c['separation_margin_pct']:.1f} |" for c in crit]
    lines += ["", "![Campbell diagram](campbell.png)", ""]
    if "unbalance" in summary["stages"]:
        lines += ["## Unbalance response", "", "![unbalance response](unbalance.png)", ""]
    (out_dir / "report.md").write_text("\n".join(lines))
    say(f"report: {out_dir / 'report.md'}")
    return summary
