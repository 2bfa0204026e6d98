"""Bearing-stiffness study in a loop: critical speeds, separation margins and peak response.

Scales the horizontal and vertical stiffness of both bearings of a case (default: the built-in
reference pump on its pedestal support) with ``rotormj.with_values``, runs a Campbell diagram
and the unbalance response at the rated speed for each factor, and prints one row per factor;
``--csv`` also writes the table.

    python examples/bearing_stiffness_study.py --factors 0.5 1 2 4
    python examples/bearing_stiffness_study.py my_pump.toml --csv study.csv
"""

import argparse
import csv

import rotormj
from rotormj.api684 import separation_margin_pct


def study(case, factors, speeds=60, to_rpm=6000.0, station=None):
    """One row per stiffness factor: the first two 1x critical speeds (rpm) with the damping of
    their modes, the smallest separation margin from the rated speed (%), and the 1x response
    at the rated speed (um)."""
    base = rotormj.load_case(case)
    station = station or base.disks[0].name
    rated = base.rated_speed_rpm
    rows = []
    for f in factors:
        c = rotormj.with_values(base, scale={"bearing[*].k_yy_n_per_m": f, "bearing[*].k_zz_n_per_m": f})
        camp = rotormj.campbell(c, to_rpm=to_rpm, speeds=speeds, modes=6)
        # two speeds ending at the rated one: the response there, not a grid-sampled peak
        resp = rotormj.unbalance(c, from_rpm=rated / 2, to_rpm=rated, speeds=2, at=station)
        crit = camp.critical_speeds
        row = {"k_factor": f}
        for i in (0, 1):
            row[f"crit{i + 1}_rpm"] = crit[i].speed_rpm if len(crit) > i else float("nan")
            row[f"crit{i + 1}_zeta"] = crit[i].damping_ratio if len(crit) > i else float("nan")
        row["min_margin_pct"] = min((separation_margin_pct(x.speed_rpm, rated) for x in crit), default=float("nan"))
        row[f"{station}_y_at_rated_um"] = resp.amplitude_m(station, "y")[-1] * 1e6
        row[f"{station}_z_at_rated_um"] = resp.amplitude_m(station, "z")[-1] * 1e6
        rows.append(row)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", nargs="?", help="case file (default: the built-in reference pump)")
    ap.add_argument("--factors", type=float, nargs="+", default=[0.25, 0.5, 1.0, 2.0, 4.0])
    ap.add_argument("--speeds", type=int, default=60, help="Campbell speeds")
    ap.add_argument("--to-rpm", type=float, default=6000.0)
    ap.add_argument("--csv", help="also write the table here")
    a = ap.parse_args(argv)
    rows = study(a.case, a.factors, a.speeds, a.to_rpm)
    cols = list(rows[0])
    w = [max(len(c), 10) for c in cols]
    print(" ".join(f"{c:>{n}s}" for c, n in zip(cols, w)))
    for r in rows:
        print(" ".join(f"{r[c]:>{n}.6g}" for c, n in zip(cols, w)))
    if a.csv:
        with open(a.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols)
            w.writeheader()
            w.writerows(rows)
        print(f"table: {a.csv}")


if __name__ == "__main__":
    main()
