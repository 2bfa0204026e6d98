"""Review time of a 60 s run-up recorded at 10 kHz (600,000 samples).

The log is synthesised with Recorder (batched channel only, as read_log uses it): a slow ramp
600 -> 6600 rpm through a single-DOF critical at 3000 rpm (zeta 0.05), 1x + 2x + noise at three
stations (y and z), spin angle and speed fields, keyphasor events, a case attachment.

Run: python benchmarks/bench_review.py [duration_s] [--plots]
"""

import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rotormj.case.loader import reference_case_text
from rotormj.record import Recorder
from rotormj.review import review_log

RPM = math.pi / 30


def synthesise(path, duration_s=60.0, fs=10_000.0):
    t = np.arange(int(duration_s * fs)) / fs
    r0, r1 = 600.0, 6600.0
    rate = (r1 - r0) / duration_s
    rpm = r0 + rate * t
    theta = RPM * (r0 * t + rate * t**2 / 2)
    w, wn, zeta = rpm * RPM, 3000 * RPM, 0.05
    x = 14e-6 * w**2 / (wn**2 - w**2 + 2j * zeta * wn * w)
    rng = np.random.default_rng(1)
    fields, cols = ["speed_rpm", "speed_rad_s", "spin_angle_rad"], [rpm, w, theta]
    for k, st in enumerate(("impeller", "ib", "ob")):
        g = (1.0, 0.3, 0.25)[k]
        e = np.exp(1j * theta)
        fields += [f"{st}.y", f"{st}.z"]
        cols += [(g * x * e).real + (1e-6 * e**2).real + rng.normal(0, 2e-7, t.size),
                 (-1j * g * x * e).real + rng.normal(0, 2e-7, t.size)]
    data = np.column_stack(cols)
    with Recorder(path, fields, per_sample=False, attachments={"case.toml": reference_case_text().encode()},
                  flush_interval_s=None) as rec:
        for i in range(0, t.size, 50_000):
            rec.write_block(t[i:i + 50_000], data[i:i + 50_000])
        # keyphasor at theta = 2 pi n
        w0, a = r0 * RPM, rate * RPM
        n = np.arange(1, int(theta[-1] / (2 * np.pi)) + 1)
        for k, tk in zip(n, (-w0 + np.sqrt(w0**2 + 4 * np.pi * a * n)) / a):
            rec.write_event(float(tk), "keyphasor", {"revolution": int(k)})
    return t.size


def main(duration_s=60.0, plots=False):
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "runup.mcap"
        t0 = time.perf_counter()
        n = synthesise(p, duration_s)
        t_syn = time.perf_counter() - t0
        best, best_plots = math.inf, math.inf
        for _ in range(3):
            t0 = time.perf_counter()
            r = review_log(p, orbit_rpm=(1800, 5900))
            best = min(best, time.perf_counter() - t0)
        if plots:
            t0 = time.perf_counter()
            r = review_log(p, plot_dir=Path(d) / "plots", orbit_rpm=(1800, 5900))
            best_plots = time.perf_counter() - t0
        c = [c for c in r.criticals if c.station == "impeller" and c.direction == "y"]
        print(f"log: {n} samples ({duration_s:g} s at 10 kHz), {p.stat().st_size / 1e6:.1f} MB, synthesised in {t_syn:.1f} s")
        print(f"review_log (no plots): {best:.2f} s best of 3 = {best / duration_s:.3f} s per s of run; "
              f"{r.track.t_s.size} windows, {len(r.track.stations)} stations")
        if plots:
            print(f"review_log with {len(r.plots)} PNG plots: {best_plots:.2f} s")
        if c:
            print(f"impeller.y critical: {c[0].speed_rpm:.1f} rpm (exact {3000 / math.sqrt(1 - 2 * 0.05**2):.1f}), "
                  f"AF {c[0].amplification_factor:.2f}")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(float(args[0]) if args else 60.0, "--plots" in sys.argv)
