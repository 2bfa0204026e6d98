"""Review time of a measured 60 s run-up at 10 kHz read through a probe map, against the review
of the same run recorded by rotormj itself (the reference path: 0.41 s measured before probe
maps), in the same run.

The measured log is written with the Foxglove SDK (foxglove-sdk, the `test` extra), as a DAQ
would: one protobuf message per sample on /daq/proximity with four probes in mils (45 degrees
left and right of top at two stations) and the keyphasor voltage, a Jeffcott rotor through a
3000 rpm critical, 2 % noise, runout, one missing keyphasor pulse.  The keyphasor-on-JSON
variant (a second topic, one JSON message per sample) is timed too, with the JSON messages cut
out of their chunks and parsed the new way (`rotormj.record.topics._bodies`: record heads read
with numpy; `msgspec` decoding only the wanted field) and the old way (`_messages`: a struct unpack
per message, then the standard `json` module building every object: the path before), in the
same run.

Run: python benchmarks/bench_review_probes.py [duration_s]
"""

import math
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

warnings.simplefilter("ignore", DeprecationWarning)
import foxglove  # noqa: E402

import rotormj.record.topics as topics  # noqa: E402
from rotormj.record.reader import _messages  # noqa: E402
from rotormj.review import review_log  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from bench_review import synthesise  # noqa: E402

RPM = math.pi / 30
MIL = 25.4e-6
FIELDS = ("disk_x_mil", "disk_y_mil", "ob_x_mil", "ob_y_mil", "kp_volts")

PROBES = """
[machine]
rotation = "cw"
[[probe]]
name = "disk X"
station = "disk"
topic = "/daq/proximity"
field = "disk_x_mil"
angle_deg = 45
angle_convention = "right_of_top"
units = "mil"
[[probe]]
name = "disk Y"
station = "disk"
topic = "/daq/proximity"
field = "disk_y_mil"
angle_deg = 45
angle_convention = "left_of_top"
units = "mil"
[[probe]]
name = "ob X"
station = "ob"
topic = "/daq/proximity"
field = "ob_x_mil"
angle_deg = 45
angle_convention = "right_of_top"
units = "mil"
[[probe]]
name = "ob Y"
station = "ob"
topic = "/daq/proximity"
field = "ob_y_mil"
angle_deg = 45
angle_convention = "left_of_top"
units = "mil"
[keyphasor]
topic = "KP_TOPIC"
field = "KP_FIELD"
edge = "falling"
threshold = -14.0
hysteresis = 1.0
[slow_roll]
auto = true
"""


def _fds():
    from google.protobuf import descriptor_pb2

    fdp = descriptor_pb2.FileDescriptorProto(name="daq.proto", package="daq", syntax="proto3")
    m = fdp.message_type.add(name="Proximity")
    for i, n in enumerate(FIELDS, 1):
        m.field.add(name=n, number=i, type=descriptor_pb2.FieldDescriptorProto.TYPE_DOUBLE,
                    label=descriptor_pb2.FieldDescriptorProto.LABEL_OPTIONAL)
    return descriptor_pb2.FileDescriptorSet(file=[fdp]).SerializeToString()


def write_measured(path, duration_s, fs=10_000.0, json_kp=False):
    t = np.arange(int(duration_s * fs)) / fs
    r0, r1 = 150.0, 4500.0
    rate = (r1 - r0) / duration_s
    rpm = r0 + rate * t
    th = RPM * (r0 * t + rate * t**2 / 2)
    r = rpm / 3000.0
    x = 5e-6 * r**2 / (1 - r**2 + 0.1j * r)
    e = np.exp(1j * th)
    rng = np.random.default_rng(3)
    cols = []
    for g in (1.0, 0.35):
        y, z = (g * x * e).real, (-1j * g * x * e).real  # cw machine: +y left, z up
        right, up = -y, z
        for b in (math.radians(45), -math.radians(45)):
            s = (right * math.sin(b) + up * math.cos(b)) / MIL
            cols.append(s + (0.3 * e).real + rng.normal(0, 0.02 * np.abs(s).max(), t.size))
    ph = np.mod(th, 2 * np.pi)
    notch = np.where(ph < 0.35, 0.5 * (1 - np.cos(2 * np.pi * ph / 0.35)), 0.0)
    notch[np.floor(th / (2 * np.pi)) == 500] = 0.0
    cols.append(-10.0 - 8.0 * notch + rng.normal(0, 0.05, t.size))
    # protobuf bytes built with numpy: tag (field << 3 | 1) + little-endian double per field
    n_f = len(FIELDS) - (1 if json_kp else 0)
    rec = np.zeros((t.size, 9 * n_f), np.uint8)
    for i in range(n_f):
        rec[:, 9 * i] = ((i + 1) << 3) | 1
        rec[:, 9 * i + 1:9 * i + 9] = np.ascontiguousarray(cols[i], "<f8").view(np.uint8).reshape(-1, 8)
    ctx = foxglove.Context()
    w = foxglove.open_mcap(str(path), allow_overwrite=True, context=ctx)
    ch = foxglove.Channel("/daq/proximity", schema=foxglove.Schema(name="daq.Proximity", encoding="protobuf",
                                                                   data=_fds()), message_encoding="protobuf", context=ctx)
    kp = foxglove.Channel("/daq/kp", schema={"type": "object"}, message_encoding="json", context=ctx) if json_kp else None
    ns = (np.rint(t * 1e9) + 1.7e18).astype(np.int64).tolist()
    for i in range(t.size):
        ch.log(rec[i].tobytes(), log_time=ns[i])
        if kp is not None:
            kp.log(b'{"volts": %.4f}' % cols[4][i], log_time=ns[i])
    w.close()
    return t.size


def _bodies_old(pieces):
    """The JSON path before: every record head unpacked with struct (reader._messages)."""
    msgs = _messages(pieces)
    return np.array([m[0] for m in msgs], np.uint64), [b",".join(m[1] for m in msgs)]


def best_of(f, k=3):
    """(result, best wall s, best CPU s of this process): CPU time is the steadier figure on a
    shared machine."""
    out, best, cpu = None, math.inf, math.inf
    for _ in range(k):
        t0, c0 = time.perf_counter(), time.process_time()
        out = f()
        best, cpu = min(best, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    return out, best, cpu


def main(duration_s=60.0):
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        own = d / "own.mcap"
        synthesise(own, duration_s)
        _, t_own, c_own = best_of(lambda: review_log(own))
        res = {}
        for json_kp in (False, True):
            p = d / f"measured_{json_kp}.mcap"
            t0 = time.perf_counter()
            n = write_measured(p, duration_s, json_kp=json_kp)
            t_w = time.perf_counter() - t0
            pm = d / f"probes_{json_kp}.toml"
            pm.write_text(PROBES.replace("KP_TOPIC", "/daq/kp" if json_kp else "/daq/proximity")
                          .replace("KP_FIELD", "volts" if json_kp else "kp_volts"))
            r, t_rev, c_rev = best_of(lambda: review_log(p, probes=pm))
            res[json_kp] = (t_rev, c_rev)
            if json_kp:
                new = topics._bodies
                topics._bodies, topics.JSON_PARSER = _bodies_old, "json"
                try:
                    r_old, t_old, c_old = best_of(lambda: review_log(p, probes=pm))
                finally:
                    topics._bodies, topics.JSON_PARSER = new, "msgspec"
                assert r_old.critical_speeds[0].speed_rpm == r.critical_speeds[0].speed_rpm
            g = r.critical_speeds
            kpd = r.summary["keyphasor"]
            print(f"measured log ({'keyphasor on a JSON topic' if json_kp else 'one protobuf topic'}): {n} samples "
                  f"({duration_s:g} s at 10 kHz), {p.stat().st_size / 1e6:.1f} MB, written with the Foxglove SDK in {t_w:.1f} s")
            print(f"  review with the probe map (no plots): {t_rev:.2f} s wall, {c_rev:.2f} s CPU, best of 3; critical "
                  f"{g[0].speed_rpm:.0f} rpm AF {g[0].amplification_factor:.2f}; keyphasor {kpd['pulses']} pulses, "
                  f"{kpd['missing']} missing; slow roll {r.slow_roll.from_rpm:.0f}-{r.slow_roll.to_rpm:.0f} rpm")
            if json_kp:
                print(f"  the same the old way (struct per message, json): {t_old:.2f} s wall, "
                      f"{c_old:.2f} s CPU; old / new: {t_old / t_rev:.2f} (wall), {c_old / c_rev:.2f} (CPU)")
        print(f"rotormj's own log of the same length (batched channel): review {t_own:.2f} s wall, {c_own:.2f} s CPU")
        print(f"ratio probe-map review / own-log review (wall): {res[False][0] / t_own:.2f} (protobuf), "
              f"{res[True][0] / t_own:.2f} (keyphasor on JSON); (CPU): {res[False][1] / c_own:.2f}, "
              f"{res[True][1] / c_own:.2f}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
