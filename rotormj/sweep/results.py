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
               "seed": study.seed, "combine": study.combine, "run": study.run.as_dict(), "base_case": study.base_path or "<built-in reference>"}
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


def make_plots(study: Study, points, done, rows, out: Path) -> list[Path]:
    from rotormj.plots import _save, plt

    ok = [r for r in rows if r["status"] == "ok"]
    paths = []
    rated = _rated(study)
    # -- unbalance envelope
    curves = [done[pt.key]["curves"] for pt in points if pt.key in done and done[pt.key]["status"] == "ok"]
    curves = [c for c in curves if "speed_rpm" in c and len(c) > 1]
    if curves:
        sp = np.asarray(curves[0]["speed_rpm"])
        names = [k for k in curves[0] if k != "speed_rpm"]
        shown = names[:4]
        fig, axes = plt.subplots(len(shown), 1, figsize=(8, 2.6 * len(shown) + 0.6), sharex=True, squeeze=False)
        for ax, name in zip(axes[:, 0], shown):
            a = np.array([np.interp(sp, c["speed_rpm"], c[name]) for c in curves if name in c])
            ax.fill_between(sp, a.min(0), a.max(0), color="C0", alpha=0.3, label=f"band over {a.shape[0]} points")
            ax.semilogy(sp, np.median(a, 0), "C0-", lw=1.2, label="median")
            ax.axvline(rated, color="grey", ls="-.", lw=0.8, label=f"rated {rated:.0f} rpm")
            ax.set_ylabel(f"{name}\nsemi-major (um)")
            ax.grid(alpha=0.3, which="both")
        axes[0, 0].legend(fontsize=7)
        axes[-1, 0].set_xlabel("spin speed (rpm)")
        axes[0, 0].set_title(f"{study.name}: unbalance response envelope")
        paths.append(_save(fig, out / "envelope.png"))
    crit = _crit_cols(ok)
    if crit and study.parameters:
        # -- critical speeds against each varied parameter
        ps = study.parameters
        fig, axes = plt.subplots(len(ps), 1, figsize=(8, 3 * len(ps) + 0.6), squeeze=False)
        for ax, p in zip(axes[:, 0], ps):
            x = np.array([_f(r[p.name]) for r in ok])
            for i, c in enumerate(crit):
                y = np.array([_f(r.get(c)) for r in ok])
                ax.plot(x, y, "o", ms=4, color=f"C{i % 10}", label=c.replace("_rpm", ""))
            ax.axhline(rated, color="grey", ls="-.", lw=0.8, label="rated")
            if _is_log(x):
                ax.set_xscale("log")
            ax.set_xlabel(p.name + (" (factor)" if p.mode == "scale" or p.relative else ""))
            ax.set_ylabel("critical speed (rpm)")
            ax.grid(alpha=0.3, which="both")
        axes[0, 0].legend(fontsize=7, ncol=4)
        axes[0, 0].set_title(f"{study.name}: critical speeds")
        paths.append(_save(fig, out / "criticals.png"))
        # -- critical speed map against bearing stiffness
        p = stiffness_parameter(study)
        if p is not None:
            pts = {pt.index: pt for pt in points}
            xs = []
            for r in ok:
                pt = pts[r["point"]]
                v = [val for cp, val in pt.applied.items() if cp.startswith("bearing") and ".k_" in cp]
                xs.append(_f(_scalar(v[0])) if v else np.nan)
            xs = np.array(xs)
            order = np.argsort(xs)
            fig, ax = plt.subplots(figsize=(7, 5))
            for i, c in enumerate(crit):
                y = np.array([_f(r.get(c)) for r in ok])
                ax.loglog(xs[order], y[order], "o-", ms=4, color=f"C{i % 10}", label=c.replace("_rpm", ""))
            ax.axhline(rated, color="grey", ls="-.", lw=0.8, label=f"rated {rated:.0f} rpm")
            ax.set_xlabel("bearing stiffness (N/m)")
            ax.set_ylabel("critical speed (rpm)")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
            ax.set_title(f"{study.name}: critical speed map")
            paths.append(_save(fig, out / "critical_speed_map.png"))
    return paths
