"""The results table (CSV, and Parquet when pyarrow is installed) and the envelope plots.

One row per point, in point order: ``point``, ``key``, ``status``, ``error``, the varied
parameters (as written: factors for ``scale``), ``value:<case key>`` for every case value a
``scale`` or ``relative`` parameter set, then the results of the analyses (names in
docs/sweeps.md).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from rotormj.sweep.study import Point, Study

TABLE = "results.csv"
PARQUET = "results.parquet"


def _scalar(v):
    if isinstance(v, list):
        return v[0] if len(v) == 1 else json.dumps(v)
    return v


def build_rows(study: Study, points: list[Point], done: dict[str, dict]) -> list[dict]:
    """Table rows of the points that have a result (the others are left out)."""
    scaled = {p.name for p in study.parameters if p.mode == "scale" or p.relative}
    rows = []
    for pt in points:
        rec = done.get(pt.key)
        if rec is None:
            continue
        row = {"point": pt.index, "key": pt.key[:16], "status": rec["status"], "error": rec.get("error") or ""}
        for p in study.parameters:
            row[p.name] = pt.params.get(p.name)
        if scaled:
            for cpath, v in pt.applied.items():
                row[f"value:{cpath}"] = _scalar(v)
        row["wall_s"] = rec.get("wall_s")
        row.update(rec.get("results", {}))
        rows.append(row)
    return rows


def _columns(rows: list[dict]) -> list[str]:
    cols: dict[str, None] = {}
    for r in rows:
        for k in r:
            cols.setdefault(k, None)
    return list(cols)


def _csv_value(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else "nan"
    return v


def write_table(rows: list[dict], path) -> Path:
    p = Path(path)
    cols = _columns(rows)
    tmp = p.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([_csv_value(r.get(c)) for c in cols])
    tmp.replace(p)
    return p


def read_table(path) -> list[dict]:
    """Rows of a results CSV as dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_parquet(rows: list[dict], path) -> Path | None:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    cols = _columns(rows)
    data = {}
    for c in cols:
        vals = [r.get(c) for r in rows]
        kinds = {type(v) for v in vals if v is not None}
        if kinds <= {int, float} and kinds:
            data[c] = pa.array([None if v is None else float(v) for v in vals], type=pa.float64()) if float in kinds else pa.array(vals, type=pa.int64())
        elif kinds == {bool}:
            data[c] = pa.array(vals, type=pa.bool_())
        else:
            data[c] = pa.array([None if v is None else str(v) for v in vals], type=pa.string())
    pq.write_table(pa.table(data), str(path))
    return Path(path)


def write_results(study: Study, points: list[Point], done: dict[str, dict], out: Path, plots: bool = True):
    rows = build_rows(study, points, done)
    table = write_table(rows, out / TABLE)
    parquet = write_parquet(rows, out / PARQUET) if rows else None
    summary = {"study": study.name, "points": len(points), "with_results": len(rows),
               "failed": [{"point": r["point"], "error": r["error"]} for r in rows if r["status"] != "ok"],
               "parameters": [{"name": p.name, "mode": p.mode, "paths": list(p.paths), "values": list(p.values)} for p in study.parameters],
               "seed": study.seed, "combine": study.combine, "run": study.run.as_dict(), "base_case": study.base_path or "<built-in reference>",
               "plot_parameters": parameter_info(study), "rated_speed_rpm": _rated(study)}
    (out / "study.json").write_text(json.dumps(summary, indent=1, allow_nan=True))
    plot_paths = []
    if plots and rows:
        plot_paths = make_plots(study, points, done, rows, out)
    return table, parquet, plot_paths, rows


# ----------------------------------------------------------------------------- plots
def _crit_cols(rows):
    n = 0
    while any(f"crit{n + 1}_rpm" in r for r in rows):
        n += 1
    return [f"crit{i + 1}_rpm" for i in range(n)]


def _f(v):
    return np.nan if v is None or v == "" else float(v)


def _rated(study: Study) -> float:
    return study.base_case().rated_speed_rpm


def _is_log(vals) -> bool:
    v = np.asarray([x for x in vals if x is not None and np.isfinite(x)], float)
    return v.size > 1 and np.all(v > 0) and v.max() / v.min() >= 50


def stiffness_parameter(study: Study):
    """The first varied parameter that sets a bearing stiffness, or None."""
    for p in study.parameters:
        if any(path.startswith("bearing") and ".k_" in path for path in p.paths):
            return p
    return None


def parameter_info(study: Study) -> list[dict]:
    """The varied parameters as the plots need them (also stored in study.json)."""
    from rotormj.sweep.study import MODES_RANDOM

    return [{"name": p.name, "mode": p.mode, "paths": list(p.paths), "relative": bool(p.relative),
             "random": p.mode in MODES_RANDOM} for p in study.parameters]


def sweep_figures(name: str, rows: list[dict], parameters: list[dict], rated_rpm: float | None,
                  curves: list[dict]) -> dict:
    """The sweep's figures: ``{key: (file name, Figure)}`` for ``envelope``, ``criticals`` and
    ``critical_speed_map`` (``<key>.png``) when their data exist.  ``curves``: the points' response curves
    (``{"speed_rpm": [...], "<station>": [...um]}``)."""
    from rotormj.plots import critical_speed_map_figure, crit_columns, criticals_figure, envelope_figure

    ok = [r for r in rows if r.get("status") == "ok"]
    figs = {}
    curves = [c for c in curves if "speed_rpm" in c and len(c) > 1]
    if curves:
        sp = np.asarray(curves[0]["speed_rpm"], float)
        names = [k for k in curves[0] if k != "speed_rpm"]
        bands = {n: np.array([np.interp(sp, c["speed_rpm"], c[n]) for c in curves if n in c]) for n in names}
        figs["envelope"] = ("envelope.png", envelope_figure(sp, bands, rated_rpm, f"{name}: unbalance response envelope"))
    if crit_columns(ok) and parameters:
        figs["criticals"] = ("criticals.png", criticals_figure(ok, parameters, rated_rpm, f"{name}: critical speeds"))
        p = next((q for q in parameters if any(path.startswith("bearing") and ".k_" in path for path in q["paths"])), None)
        if p is not None:
            # the stiffness each point set (value:<path> for factors); a speed table scaled: the factor
            kpath = next(path for path in p["paths"] if path.startswith("bearing") and ".k_" in path)
            vcols = [c for c in (ok[0] if ok else {}) if c.startswith("value:") and c[6:].startswith("bearing")
                     and ".k_" in c]
            x_key, x_label = p["name"], "bearing stiffness (N/m)"
            if vcols and all(_is_number(r.get(vcols[0])) for r in ok):
                x_key = vcols[0]
                x_label = f"bearing stiffness (N/m; {vcols[0][6:]})"
            elif p["mode"] == "scale" or p["relative"]:
                x_label = f"{kpath} (factor on the case's values)"
            others = [q["name"] for q in parameters if q["name"] != p["name"] and not q["random"]]
            figs["critical_speed_map"] = ("critical_speed_map.png", critical_speed_map_figure(
                ok, p, x_key, x_label, others, rated_rpm, f"{name}: critical speed map"))
    return figs


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def make_plots(study: Study, points, done, rows, out: Path) -> list[Path]:
    from rotormj.plots import save

    curves = [done[pt.key]["curves"] for pt in points if pt.key in done and done[pt.key]["status"] == "ok"]
    figs = sweep_figures(study.name, rows, parameter_info(study), _rated(study), curves)
    paths = []
    for fname, fig in figs.values():
        save(fig, out / fname)
        paths.append(out / fname)
    return paths
