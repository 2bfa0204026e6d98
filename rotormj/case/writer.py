"""Write a Case back to TOML (``--write-case``, ``--extract-case``).

Numbers are written with ``repr`` so that a written case parses back to the same floats.
A case derived from a user's file (``fit-support --write-case``) is written over that file's
own text (:func:`case_text`): only the tables that changed are replaced, so the user's
comments, key order and number spellings (``2.07e11``) survive.  tomlkit does this (a
style-preserving TOML editor); the standard library only reads TOML.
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


def _same_case(text: str, case: Case, base_dir: Path | None) -> bool:
    import copy
    import tomllib

    from rotormj.case.loader import case_from_dict
    from rotormj.errors import CaseError

    try:
        return case_from_dict(copy.deepcopy(tomllib.loads(text)), base_dir=base_dir) == case
    except (tomllib.TOMLDecodeError, CaseError):
        return False


def case_text(case: Case, base: Case | None = None, base_dir: str | Path | None = None) -> str:
    """TOML text of ``case``, written over ``base``'s own file text where it can be.

    The top-level tables (``[support]``, ``[[bearing]]``, ...) in which ``case`` differs from
    ``base`` are replaced by :func:`case_to_toml`'s; every other line of ``base.source_text``
    (comments, key order, number formatting) is kept as the user wrote it.

    Parameters
    ----------
    case : Case
        What the text must describe.
    base : Case, optional
        The case ``case`` was derived from (default: ``case`` itself, i.e. its own source text).
    base_dir : path, optional
        Where relative paths of the written text start (the directory of the file it goes to);
        default the base file's directory.

    Returns
    -------
    str
        Text that loads back to ``case``; :func:`case_to_toml` when the base text cannot be
        edited into it (no source text, or a layout the edit cannot keep).
    """
    import tomllib

    import tomlkit

    base = case if base is None else base
    canonical = case_to_toml(case)
    src = base.source_text
    sp = base.source_path
    if base_dir is None and sp and not sp.startswith("<"):
        base_dir = Path(sp).parent
    bd = Path(base_dir) if base_dir is not None else None
    if not src:
        return canonical
    try:
        doc = tomlkit.parse(src)
        old, new = tomllib.loads(case_to_toml(base)), tomllib.loads(canonical)
        new_doc = tomlkit.parse(canonical)
        if not _same_case(src, base, bd if sp is None or sp.startswith("<") else Path(sp).parent):
            return canonical   # the text no longer describes its case (Case.replace keeps stale text)
        for key in sorted(set(old) | set(new)):
            if old.get(key) == new.get(key):
                continue
            if key in new:
                doc[key] = new_doc[key]
                if isinstance(doc[key], tomlkit.items.Table):
                    doc[key].comment("written by rotormj (the rest of the file is as it was)")
            elif key in doc:
                del doc[key]
        text = tomlkit.dumps(doc)
    except Exception:  # noqa: BLE001 - tomlkit raises many types; the canonical text is always right
        return canonical
    return text if _same_case(text, case, bd) else canonical


def write_case(case: Case, path: str | Path, base: Case | None = None) -> Path:
    """Write ``case`` to ``path``: over ``base``'s own text (:func:`case_text`) if given."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(case_text(case, base, base_dir=p.parent) if base is not None else case_to_toml(case))
    return p


def log_text(case: Case) -> str:
    """The case text a run-up attaches to its log: the user's own text, with the ``[support]
    file`` path(s) made absolute so that ``rotormj review LOG --predict`` finds the support
    data from any working directory (a relative path means: relative to the case file, which
    the log does not hold).  Comments and formatting are kept (tomlkit)."""
    import os

    text = case.source_text or case_to_toml(case)
    sp = case.support
    if sp is None or sp.source != "frf":
        return text
    import tomlkit

    files = [os.path.abspath(f) for f in sp.files]
    try:
        doc = tomlkit.parse(text)
        if "support" not in doc or "file" not in doc["support"]:
            return text
        doc["support"]["file"] = files if isinstance(doc["support"]["file"], list) or len(files) > 1 else files[0]
        out = tomlkit.dumps(doc)
    except Exception:  # noqa: BLE001 - tomlkit raises many types; then the text as it was
        return text
    return out if _same_case(out, case.replace(support=_with_files(sp, files)), None) else text


def _with_files(sp, files):
    from dataclasses import replace

    return replace(sp, frf_file=files[0], frf_files=tuple(files[1:]))
