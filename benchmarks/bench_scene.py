"""Cost of the Foxglove scene and orbit channels (/rotor/scene, /rotor/orbit at 5 frames per
simulated second, the default, and 10): recording time and file size with and without them, same
samples, same run.  The load average is printed: on a shared machine the CPU time is the steadier
figure; the median of the paired ratios of neighbouring runs is the steadiest, and the frame work
timed inside the recorder a direct measure.

Two measures: (1) the Recorder alone writing a synthetic 20 s run of the reference pump's
recorded fields at 10 kHz (the strictest: no simulation time to hide in); (2) with --sim, a real
MuJoCo run-up recorded with and without the scene (what `rotormj run-up` costs).

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_scene.py [seconds] [--sim]
"""

import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rotormj.case.loader import reference_case_text, loads_case
from rotormj.record import Recorder
from rotormj.record.scene import scene_geometry

RPM = math.pi / 30


def fields_and_data(case, seconds, fs=10_000.0):
    t = np.arange(int(seconds * fs)) / fs
    rpm = 1000 + 200 * t
    th = RPM * (1000 * t + 100 * t**2)
    fields, cols = ["speed_rpm", "speed_rad_s", "speed_target_rpm", "spin_angle_rad"], [rpm, rpm * RPM, rpm, th]
    rng = np.random.default_rng(0)
    for st in [*(d.name for d in case.disks), *(b.name for b in case.bearings), *(u.name for u in case.unbalances)]:
        a = 1e-5 * (1 + rng.random())
        for k in ("y", "z", "vy", "vz"):
            cols.append(a * np.cos(th + rng.random()) + 1e-7 * rng.standard_normal(t.size))
            fields.append(f"{st}.{k}")
    for b in case.bearings:
        for d in ("y", "z"):
            fields += [f"{b.name}.force_{d}"]
            cols.append(1e3 * np.cos(th))
    for b in case.bearings:
        for d in ("y", "z"):
            fields += [f"{b.name}.housing.{d}", f"{b.name}.housing.v{d}"]
            cols += [2e-6 * np.cos(th), 1e-4 * np.sin(th)]
    return fields, t, np.column_stack(cols)


def record(path, fields, t, v, scene, block=500, fps=5.0):
    c0, t0 = time.process_time(), time.perf_counter()
    with Recorder(path, fields, scene=scene, scene_fps=fps, fsync=False) as rec:
        for lo in range(0, t.size, block):
            rec.write_block(t[lo:lo + block], v[lo:lo + block])
    return time.perf_counter() - t0, time.process_time() - c0, os.path.getsize(path)


def main(seconds=20.0, sim=False, reps=9):
    import statistics

    import rotormj.record.writer as W

    case = loads_case(reference_case_text())
    geom = scene_geometry(case)
    fields, t, v = fields_and_data(case, seconds)
    # the frame work done inside the recorder (scene + orbit messages, the orbit's samples), timed
    # where it happens: a direct measure beside the with/without difference
    frame_cpu = [0.0]
    orig_frame = W.Recorder._write_frame

    def timed_frame(self, *a):
        c = time.process_time()
        try:
            return orig_frame(self, *a)
        finally:
            frame_cpu[0] += time.process_time() - c

    W.Recorder._write_frame = timed_frame
    cases = (("without scene", None, 5.0), ("with scene, 5 fps (default)", geom, 5.0), ("with scene, 10 fps", geom, 10.0))
    runs = {label: [] for label, _, _ in cases}
    frames = {label: [] for label, _, _ in cases}
    with tempfile.TemporaryDirectory() as d:
        for rep in range(reps):  # interleaved, the order turned every repetition: the machine is shared
            order = cases if rep % 2 == 0 else cases[::-1]
            for label, sc, fps in order:
                frame_cpu[0] = 0.0
                w, c, size = record(Path(d) / f"{rep}.mcap", fields, t, v, sc, fps=fps)
                runs[label].append((w, c, size))
                frames[label].append(frame_cpu[0])
    W.Recorder._write_frame = orig_frame
    base = runs["without scene"]
    w0, c0, s0 = min(r[0] for r in base), min(r[1] for r in base), base[0][2]
    print(f"load average {os.getloadavg()[0]:.1f} (2 cores)")
    print(f"Recorder alone: {seconds:g} s at 10 kHz, {len(fields)} fields ({reps} repetitions, interleaved; "
          "best wall and CPU, and the median of the paired CPU ratios of neighbouring runs)")
    print(f"  {'without scene':28s}: {w0:.2f} s wall, {c0:.2f} s CPU, {s0 / 1e6:.2f} MB")
    for label, _, fps in cases[1:]:
        r = runs[label]
        w1, c1, s1 = min(x[0] for x in r), min(x[1] for x in r), r[0][2]
        paired = statistics.median(x[1] / y[1] for x, y in zip(r, base))
        fr = statistics.median(frames[label])
        print(f"  {label:28s}: {w1:.2f} s wall, {c1:.2f} s CPU, {s1 / 1e6:.2f} MB; added {100 * (w1 / w0 - 1):+.1f} % wall, "
              f"{100 * (c1 / c0 - 1):+.1f} % CPU (best), {100 * (paired - 1):+.1f} % CPU (median paired), "
              f"{100 * (s1 / s0 - 1):+.1f} % file size (target <= 10 %); frame work in the recorder "
              f"{1e3 * fr:.0f} ms = {100 * fr / c0:.1f} % of the recording without scene")
    if sim:
        import rotormj.sim.runup as ru
        from rotormj.sim.cases import table4_case
        from rotormj.sim.profile import SpeedProfile

        c = table4_case(chain_beta_s=3e-4)
        prof = SpeedProfile.ramp(1000.0, 2200.0, 600.0)
        out = {}
        real = ru.scene_geometry if hasattr(ru, "scene_geometry") else None
        with tempfile.TemporaryDirectory() as d:
            import rotormj.record.scene as rs

            for rep in range(2):
                for label in ("without scene", "with scene"):
                    orig = rs.scene_geometry
                    if label == "without scene":
                        rs.scene_geometry = lambda case, scale=None: None
                    try:
                        p = Path(d) / f"{label}{rep}.mcap"
                        t0 = time.perf_counter()
                        r = ru.run_profile(c, prof, out=p, segments=12, record_rate_hz=10_000.0, keep_arrays=False)
                        w = time.perf_counter() - t0
                    finally:
                        rs.scene_geometry = orig
                    b = out.get(label)
                    out[label] = (min(w, b[0]) if b else w, os.path.getsize(p), r.duration_s)
        (w0, s0, dur), (w1, s1, _) = out["without scene"], out["with scene"]
        print(f"MuJoCo run-up ({dur:g} s simulated, 12 segments, 10 kHz): {w0:.2f} s without scene, {w1:.2f} s with "
              f"({100 * (w1 / w0 - 1):+.1f} %); file {s0 / 1e6:.2f} -> {s1 / 1e6:.2f} MB ({100 * (s1 / s0 - 1):+.1f} %)")
        del real


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(float(args[0]) if args else 20.0, "--sim" in sys.argv)
