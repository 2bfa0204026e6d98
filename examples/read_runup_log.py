"""Read a run-up log (MCAP) into numpy arrays (and a pandas DataFrame, if pandas is installed)
for your own plots and post-processing.

    python examples/read_runup_log.py logs/pump-20260101-120000.mcap --npz runup.npz --plot runup.png

Every signal is SI (m, s) except ``speed_rpm``; the channels are described in
docs/mcap-channels.md.  Any MCAP viewer (Foxglove) opens the same file.
"""

import argparse

import numpy as np

import rotormj


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log", help="an MCAP log written by rotormj run-up / rotormj.run_up")
    ap.add_argument("--npz", help="save every signal (and t_s) as numpy arrays here")
    ap.add_argument("--csv", help="save the samples as CSV here (needs pandas)")
    ap.add_argument("--plot", help="plot the displacement of the first station against speed here (PNG)")
    a = ap.parse_args(argv)

    log = rotormj.read_log(a.log)
    t = log.t_s                               # s, shape (n,)
    speed = log["speed_rpm"]                  # rpm
    print(f"{a.log}: {log.n_samples} samples, t = {t[0]:.4f}-{t[-1]:.4f} s, "
          f"{speed.min():.0f}-{speed.max():.0f} rpm, {log.keyphasor_t_s.size} keyphasor events")
    print("signals: " + ", ".join(log.fields))
    case_toml = log.attachments.get("case.toml")
    if case_toml is not None:
        case = rotormj.load_case(case_toml.decode())  # the case the run was made from
        print(f"case: {case.name}, rated {case.rated_speed_rpm:g} rpm")
    stations = sorted({name.rsplit(".", 1)[0] for name in log.fields if name.endswith(".y")
                       and name.rsplit(".", 1)[0] + ".z" in log.fields})
    for s in stations:
        y, z = log[f"{s}.y"], log[f"{s}.z"]
        print(f"{s}: max |y| {np.abs(y).max() * 1e6:.3f} um, max |z| {np.abs(z).max() * 1e6:.3f} um, "
              f"max radius {np.hypot(y, z).max() * 1e6:.3f} um")
    if a.npz:
        np.savez(a.npz, t_s=t, **{name: log[name] for name in log.fields})
        print(f"arrays: {a.npz}")
    try:
        import pandas as pd
    except ImportError:
        pd = None
        print("pandas is not installed: numpy arrays only")
    if pd is not None:
        df = pd.DataFrame({"t_s": t, **{name: log[name] for name in log.fields}}).set_index("t_s")
        print(f"DataFrame: {df.shape[0]} rows x {df.shape[1]} columns")
        if a.csv:
            df.to_csv(a.csv)
            print(f"table: {a.csv}")
    elif a.csv:
        raise SystemExit("--csv needs pandas (pip install pandas); use --npz")
    if a.plot and stations:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        s = stations[0]
        fig, ax = plt.subplots(figsize=(8, 4))
        ax.plot(speed, log[f"{s}.y"] * 1e6, lw=0.5, label=f"{s}.y")
        ax.plot(speed, log[f"{s}.z"] * 1e6, lw=0.5, label=f"{s}.z")
        ax.set_xlabel("speed (rpm)")
        ax.set_ylabel("displacement (um)")
        ax.legend()
        fig.savefig(a.plot, dpi=110, bbox_inches="tight")
        print(f"plot: {a.plot}")


if __name__ == "__main__":
    main()
