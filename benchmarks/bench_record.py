"""Write/read throughput of rotormj.record against the plain mcap approaches.

Run: python benchmarks/bench_record.py [n_samples]

The data imitate a run-up: 40 smooth signals (sines of slowly rising frequency, distinct
amplitudes and phases) plus float64 round-off noise, 10,000 samples per simulated second,
written in blocks of 1,000 samples as the simulator would.  Each figure is the best of 3 runs.  "cost @10k/s" is the share of one
wall second spent recording when the simulator produces 10,000 samples per wall second
(the budget is 15 %).
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from mcap.writer import Writer

from rotormj.record import Recorder, read_log
from rotormj.record.schema import StateLayout

RATE = 10_000
N_FIELDS = 40
BLOCK = 1_000


def make_data(n):
    rng = np.random.default_rng(1)
    t = np.arange(n) / RATE
    phase = rng.uniform(0, 2 * np.pi, N_FIELDS)
    amp = 10.0 ** rng.uniform(-6, 3, N_FIELDS)
    # speed rising from 0 to 3000 rpm over 60 s: spin angle grows like t^2
    angle = 2 * np.pi * 50.0 * t**2 / (2 * 60.0)
    v = amp * np.sin(np.outer(angle, 1 + np.arange(N_FIELDS) / 7) + phase)
    v *= 1 + 1e-12 * rng.standard_normal(v.shape)  # solver round-off: not exactly smooth
    return t, v


NAMES = ["speed_rpm", "speed_rad_s", "spin_angle_rad"] + [
    f"{st}.{q}" for st in ("impeller", "coupling", "ib", "ob", "n3", "n5", "n7", "n9")
    for q in ("y", "z", "vy", "vz", "force_y")
][: N_FIELDS - 3]


def bench_recorder(path, t, v, **kw):
    t0 = time.perf_counter()
    with Recorder(path, NAMES, **kw) as rec:
        for lo in range(0, len(t), BLOCK):
            rec.write_block(t[lo : lo + BLOCK], v[lo : lo + BLOCK])
    return time.perf_counter() - t0


def bench_mcap_protobuf_objects(path, t, v):
    """The naive way: one google.protobuf message object a sample, mcap.Writer."""
    layout = StateLayout(tuple(NAMES))
    cls = layout.message_class(batch=False)
    names = ("t_s", *layout.proto_names)
    t0 = time.perf_counter()
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        sid = w.register_schema("rotormj.RotorState", "protobuf", layout.file_descriptor_set(False))
        cid = w.register_channel("/rotor/state", "protobuf", sid)
        for lo in range(0, len(t), BLOCK):
            tb, vb = t[lo : lo + BLOCK], v[lo : lo + BLOCK].tolist()
            for i, ti in enumerate(tb.tolist()):
                msg = cls(**dict(zip(names, [ti, *vb[i]])))
                ns = round(ti * 1e9)
                w.add_message(cid, ns, msg.SerializeToString(), ns)
        w.finish()
    return time.perf_counter() - t0


def bench_mcap_json(path, t, v):
    """One JSON message a sample, mcap.Writer."""
    t0 = time.perf_counter()
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        schema = {"type": "object", "properties": {n: {"type": "number"} for n in ["t_s", *NAMES]}}
        sid = w.register_schema("rotormj.RotorState", "jsonschema", json.dumps(schema).encode())
        cid = w.register_channel("/rotor/state", "json", sid)
        for lo in range(0, len(t), BLOCK):
            tb, vb = t[lo : lo + BLOCK], v[lo : lo + BLOCK].tolist()
            for i, ti in enumerate(tb.tolist()):
                ns = round(ti * 1e9)
                obj = dict(zip(NAMES, vb[i]))
                obj["t_s"] = ti
                w.add_message(cid, ns, json.dumps(obj).encode(), ns)
        w.finish()
    return time.perf_counter() - t0


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200_000
    n_slow = min(n, 30_000)
    t, v = make_data(n)
    print(f"{n} samples ({n / RATE:.0f} s simulated at {RATE} samples/s), {N_FIELDS} fields, "
          f"blocks of {BLOCK}")
    print(f"{'method':52s} {'samples/s':>11s} {'cost @10k/s':>12s} {'MB/10k samples':>15s}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cases = [
            ("Recorder: per-sample protobuf + batched (default)", "both.mcap", n,
             lambda p, t, v: bench_recorder(p, t, v)),
            ("Recorder: per-sample protobuf only", "ps.mcap", n,
             lambda p, t, v: bench_recorder(p, t, v, batched=False)),
            ("Recorder: batched only", "batch.mcap", n,
             lambda p, t, v: bench_recorder(p, t, v, per_sample=False)),
            ("Recorder: default, zstd level 3", "l3.mcap", n,
             lambda p, t, v: bench_recorder(p, t, v, compression_level=3)),
            ("mcap.Writer + protobuf message objects (naive)", "naive.mcap", n_slow,
             bench_mcap_protobuf_objects),
            ("mcap.Writer + per-sample JSON", "json.mcap", n_slow, bench_mcap_json),
        ]
        for label, name, m, fn in cases:
            path = tmp / name
            # best of 3: the machine is shared, the minimum is the least disturbed run
            dt = min(fn(path, t[:m], v[:m]) for _ in range(3))
            rate = m / dt
            size = path.stat().st_size / m * 10_000 / 1e6
            print(f"{label:52s} {rate:11,.0f} {100 * RATE / rate:11.1f}% {size:15.2f}")
        for label, name, source in [
            ("read_log, batched channel", "both.mcap", "auto"),
            ("read_log, per-sample channel (file with both)", "both.mcap", "per_sample"),
            ("read_log, per-sample channel (per-sample only)", "ps.mcap", "per_sample"),
        ]:
            dt = np.inf
            for _ in range(3):
                t0 = time.perf_counter()
                log = read_log(tmp / name, source=source)
                dt = min(dt, time.perf_counter() - t0)
            assert np.array_equal(log.t_s, t) and np.array_equal(log[NAMES[-1]], v[:, -1])
            print(f"{label:52s} {n / dt:11,.0f} samples/s read ({dt:.3f} s for {n})")


if __name__ == "__main__":
    main()
