"""Bearing-stiffness study in a loop: critical speeds, separation margins and peak response.

Scales the horizontal and vertical stiffness of both bearings of a case (default: the built-in
reference pump on its pedestal support), runs a Campbell diagram and an unbalance response for
each factor, and prints one row per factor; ``--csv`` also writes the table.

    python examples/bearing_stiffness_study.py --factors 0.5 1 2 4
    python examples/bearing_stiffness_study.py my_pump.toml --csv study.csv
"""

import argparse
import csv

import rotormj
from rotormj.api684 import separation_margin_pct


def study(case, factors, speeds=60, to_rpm=6000.0, station=None):
    """One row per stiffness factor: critical speeds (rpm), margin to rated (%), peak 1x response (um)."""
    base = rotormj.load_case(case)
    station = station or base.disks[0].name
    rows = []
    for f in factors:
        c = rotormj.with_values(base, scale={"bearing[*].k_yy_n_per_m": f, "bearing[*].k_zz_n_per_m": f})
        camp = rotormj.campbell(c, to_rpm=to_rpm, speeds=speeds, modes=6)
        resp = rotormj.unbalance(c, to_rpm=to_rpm, speeds=4 * speeds, at=station)
        crit = camp.critical_speeds_rpm
        peak_y = resp.amplitude_m(station, "y").max()
        peak_z = resp.amplitude_m(station, "z").max()
        margin = min((abs(separation_margin_pct(x, c.rated_speed_rpm)) for x in crit), default=float("nan"))
        rows.append({"k_factor": f, "first_critical_rpm": crit[0] if crit.size else float("nan"),
                     "n_criticals": int(crit.size), "min_margin_pct": margin,
                     f"peak_{station}_y_um": peak_y * 1e6, f"peak_{station}_z_um": peak_z * 1e6})
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", nargs="?", help="case file (default: the built-in reference pump)")
    ap.add_argument("--factors", type=float, nargs="+", default=[0.25, 0.5, 1.0, 2.0, 4.0])
    ap.add_argument("--speeds", type=int, default=60, help="Campbell speeds (the response uses 4x as many)")
    ap.add_argument("--to-rpm", type=float, default=6000.0)
    ap.add_argument("--csv", help="also write the table here")
    a = ap.parse_args(argv)
    rows = study(a.case, a.factors, a.speeds, a.to_rpm)
    cols = list(rows[0])
    print("  ".join(f"{c:>20s}" for c in cols))
    for r in rows:
        print("  ".join(f"{r[c]:>20.6g}" for c in cols))
    if a.csv:
        with open(a.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols)
            w.writeheader()
            w.writerows(rows)
        print(f"table: {a.csv}")


if __name__ == "__main__":
    main()
