"""Write a Case back to TOML (``--write-case``, ``--extract-case``).

Numbers are written with ``repr`` so that a written case parses back to the same floats.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rotormj.case.schema import Case, RunupSpec


def _v(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        x = float(x)
        if x != 0 and math.isfinite(x) and not 1e-3 <= abs(x) < 1e5:
            # 2.07e11, not 207000000000.0: shortest round-trip digits in scientific form
            return np.format_float_scientific(x, unique=True, trim="0", exp_digits=1).replace("e+", "e")
        return repr(x)
    if isinstance(x, str):
        return '"' + x.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(x, dict):
        return "{" + ", ".join(f"{k} = {_v(v)}" for k, v in x.items()) + "}"
    if isinstance(x, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_v(e) for e in (x.tolist() if isinstance(x, np.ndarray) else x)) + "]"
    raise TypeError(f"cannot write {type(x).__name__} to TOML")


def _table(header: str, items: dict) -> list[str]:
    lines = [header]
    lines += [f"{k} = {_v(v)}" for k, v in items.items() if v is not None]
    return lines + [""]


def case_to_toml(case: Case) -> str:
    """TOML text of ``case``; ``loads_case(case_to_toml(c)) == c``."""
    out = _table("[case]", {"name": case.name, "rated_speed_rpm": case.rated_speed_rpm,
                            "max_continuous_speed_rpm": case.max_continuous_speed_rpm})
    for m in case.materials.values():
        out += _table(f"[materials.{m.name}]", {"density_kg_m3": m.density_kg_m3, "youngs_modulus_pa": m.youngs_modulus_pa,
                                                "poisson_ratio": m.poisson_ratio, "shear_modulus_pa": m.shear_modulus_pa})
    for s in case.shaft:
        out += _table("[[shaft]]", {"name": s.name, "length_m": s.length_m, "outer_diameter_m": s.outer_diameter_m,
                                    "inner_diameter_m": s.inner_diameter_m, "material": s.material.name, "elements": s.elements})
    for d in case.disks:
        out += _table("[[disk]]", {"name": d.name, "position_m": d.position_m, "mass_kg": d.mass_kg,
                                   "polar_inertia_kg_m2": d.polar_inertia_kg_m2, "diametral_inertia_kg_m2": d.diametral_inertia_kg_m2})
    for b in case.bearings:
        items = {"name": b.name, "position_m": b.position_m}
        k, c = b.k_n_per_m, b.c_n_s_per_m
        if b.speed_dependent:
            items["speeds_rpm"] = b.speeds_rpm if b.speeds_rpm is not None else b.speeds_rad_s * (30 / np.pi)
            items["outside_table"] = b.outside_table
        for name, a, unit in (("k", k, "n_per_m"), ("c", c, "n_s_per_m")):
            for i, r in enumerate("yz"):
                for j, q in enumerate("yz"):
                    v = a[..., i, j]
                    # a table column that does not vary is written as the scalar it was
                    items[f"{name}_{r}{q}_{unit}"] = float(v.flat[0]) if np.all(v == v.flat[0]) else v
        out += _table("[[bearing]]", items)
    for u in case.unbalances:
        out += _table("[[unbalance]]", {"name": u.name, "position_m": u.position_m, "magnitude_kg_m": u.magnitude_kg_m,
                                        "phase_deg": u.phase_deg if u.phase_deg is not None else math.degrees(u.phase_rad)})
    for s in case.stations:
        out += _table("[[station]]", {"name": s.name, "position_m": s.position_m})
    if case.damping.alpha_1_per_s or case.damping.beta_s:
        out += _table("[damping]", {"alpha_1_per_s": case.damping.alpha_1_per_s, "beta_s": case.damping.beta_s})
    sp = case.support
    if sp is not None:
        out += _table("[support]", {"source": sp.source, "combine": sp.combine, "n_dof": sp.n_dof,
                                    "file": (list(sp.files) if len(sp.files) > 1 else sp.frf_file),
                                    "drop_unrealizable": sp.drop_unrealizable,
                                    "nodes": sp.nodes or None, "pairs": sp.pairs if sp.source == "frf" else None,
                                    "equivalent": sp.equivalent})
        if sp.source == "network":
            n = sp.network
            out += _table("[support.network]", {"dofs": list(n["dofs"]), "mass_kg": np.asarray(n["mass_kg"]),
                                                "stiffness_n_per_m": np.asarray(n["stiffness_n_per_m"]).tolist(),
                                                "damping_n_s_per_m": np.asarray(n["damping_n_s_per_m"]).tolist()})
        for c in sp.chains:
            out += _table(f'[support.chains."{c.label}"]', {"mass_kg": c.mass_kg, "stiffness_n_per_m": c.stiffness_n_per_m,
                                                            "damping_n_s_per_m": c.damping_n_s_per_m})
        if sp.source == "modal":
            m = sp.modal
            items = {"frequency_hz": m["frequency_hz"], "damping_ratio": m["damping_ratio"], "dofs": list(m["dofs"]),
                     "shapes": [list(r) for r in np.asarray(m["shapes"]).tolist()]}
            if m.get("residual_flexibility_m_per_n") is not None:
                items["residual_flexibility_m_per_n"] = np.asarray(m["residual_flexibility_m_per_n"]).tolist()
            out += _table("[support.modal]", items)
        if sp.source == "pedestal" and sp.pedestal:
            out += _table("[support.pedestal]", sp.pedestal)
    # only what differs from the defaults, which follow the case's speeds (a copy of the
    # derived stop speed would go stale when the rated speed changes)
    from rotormj.case.loader import _default_stop_rpm

    r, r0 = case.runup, RunupSpec()
    items = {"start_rpm": r.start_rpm if r.start_rpm != r0.start_rpm else None,
             "stop_rpm": r.stop_rpm if r.stop_rpm != _default_stop_rpm(case.rated_speed_rpm, case.max_continuous_speed_rpm) else None,
             "rate_rpm_per_s": r.rate_rpm_per_s if r.rate_rpm_per_s != r0.rate_rpm_per_s else None,
             "dwell_s": r.dwell_s if r.dwell_s != r0.dwell_s else None}
    if any(v is not None for v in items.values()):
        out += _table("[runup]", items)
    s = case.simulation
    out += _table("[simulation]", {"segments": s.segments, "timestep_s": s.timestep_s, "record_rate_hz": s.record_rate_hz,
                                   "gravity": s.gravity, "shear": s.shear, "omit_shaft_damping": s.omit_shaft_damping or None,
                                   "zigzag_inertia": None if s.zigzag_inertia else False})
    return "\n".join(out)


def write_case(case: Case, path: str | Path) -> Path:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(case_to_toml(case))
    return p
