"""A custom speed profile: run up to the rated speed, dwell there, run on to the top speed.

Builds a piecewise-linear profile with ``rotormj.SpeedProfile.table``, simulates it in MuJoCo
(``rotormj.run_up``, recorded to an MCAP log) and compares the 1x amplitude during the dwell
with the steady-state unbalance response of the FE model at the same speed.

    python examples/custom_speed_profile.py                       # the built-in pump, 2 s dwell
    python examples/custom_speed_profile.py my_pump.toml --dwell-s 5 --top-rpm 4000
"""

import argparse

import numpy as np

import rotormj


def profile_with_dwell(rated_rpm, start_rpm, top_rpm, rate_rpm_per_s, dwell_s):
    """start -> rated at rate, dwell_s at rated, rated -> top at rate (times in s, speeds in rpm)."""
    t1 = (rated_rpm - start_rpm) / rate_rpm_per_s
    t2 = t1 + dwell_s
    t3 = t2 + (top_rpm - rated_rpm) / rate_rpm_per_s
    return rotormj.SpeedProfile.table([0.0, t1, t2, t3], [start_rpm, rated_rpm, rated_rpm, top_rpm]), (t1, t2)


def dwell_amplitude_m(log, station, direction, t_from_s, t_to_s, rpm):
    """1x amplitude over [t_from_s, t_to_s) at constant speed: least squares on cos/sin of the spin angle."""
    t = log.t_s
    sel = (t >= t_from_s) & (t < t_to_s)
    phi = rpm * np.pi / 30 * t[sel]
    a = np.column_stack([np.cos(phi), np.sin(phi), np.ones_like(phi)])
    c, *_ = np.linalg.lstsq(a, log[f"{station}.{direction}"][sel], rcond=None)
    return float(np.hypot(c[0], c[1]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", nargs="?", help="case file (default: the built-in reference pump)")
    ap.add_argument("--start-rpm", type=float, default=600.0)
    ap.add_argument("--top-rpm", type=float, help="default: 1.2 x rated")
    ap.add_argument("--rate-rpm-per-s", type=float, default=1000.0)
    ap.add_argument("--dwell-s", type=float, default=2.0)
    ap.add_argument("--settle-s", type=float, default=0.5, help="dwell time left out (transient of the ramp)")
    ap.add_argument("--segments", type=int, help="shaft segments (default: automatic)")
    ap.add_argument("-o", "--output", default="logs/custom_profile.mcap")
    ap.add_argument("--force", action="store_true", help="overwrite an existing output (as the CLI's --force)")
    a = ap.parse_args(argv)

    case = rotormj.load_case(a.case)
    rated = case.rated_speed_rpm
    profile, (t_dwell, t_end_dwell) = profile_with_dwell(rated, a.start_rpm, a.top_rpm or 1.2 * rated,
                                                         a.rate_rpm_per_s, a.dwell_s)
    run = rotormj.run_up(case, profile=profile, segments=a.segments, output=a.output, messages=print, force=a.force)
    print(f"{run.status}: {run.log}, {run.duration_s:.2f} s simulated, {run.run.segments} segments, "
          f"speed tracking error {run.run.max_speed_error_rpm:.3g} rpm")
    log = run.read_log()
    # the sample at the dwell's last instant already feels the servo's feed-forward of the next ramp
    # (its input is held over the sample interval around it), so the window ends one sample before
    dwell = (log.t_s >= t_dwell + a.settle_s) & (log.t_s < t_end_dwell)
    print(f"dwell at {rated:g} rpm: {dwell.sum()} samples, speed {log['speed_rpm'][dwell].min():.2f}"
          f"-{log['speed_rpm'][dwell].max():.2f} rpm")
    # steady state of the FE model at the dwell speed (what the dwell settles to)
    station = case.disks[0].name
    steady = rotormj.unbalance(case, from_rpm=rated - 1, to_rpm=rated, speeds=2, at=station)
    for d in ("y", "z"):
        sim = dwell_amplitude_m(log, station, d, t_dwell + a.settle_s, t_end_dwell, rated)
        fe = steady.amplitude_m(station, d)[-1]
        print(f"{station}.{d}: simulated 1x {sim * 1e6:.3f} um, FE steady state {fe * 1e6:.3f} um, "
              f"difference {100 * (sim - fe) / fe:+.2f} %")


if __name__ == "__main__":
    main()
