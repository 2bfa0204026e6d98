"""Probe maps: review any MCAP log of proximity probes (`load_probe_map`, `read_probe_log`).

The file format is documented in docs/probe-maps.md.  A probe map says, per probe, where its
values are (topic and field, protobuf or JSON), its mounting angle and the convention that
angle is given in, its units and sign; per keyphasor, a once-per-turn pulse signal (edge,
threshold) or an event channel; per machine, the rotation direction seen from the driver.

Frame.  The review works in rotormj's frame: x along the shaft away from the driver, z up, y
horizontal, the spin positive about +x, forward whirl from +y towards +z.  Seen from the driver
(looking along +x), +x points away and +y to the LEFT, and a positive spin turns clockwise.  A
machine that turns counter-clockwise seen from the driver is reviewed in that frame turned half
a revolution about z (x towards the driver, y to the right), so that its spin is still about
+x and "forward" still means with the rotation.

Probe readings.  A probe at unit direction n (from the shaft centre towards the probe, in the
y-z plane) reads ``sign * (n . d) / unit`` for a shaft displacement d: ``sign = 1`` when the
reading grows as the shaft moves towards the probe (API 670 practice for displacement
readouts), -1 when it grows with the gap.  Two probes at a station with non-parallel directions
give d = (y, z) by solving that 2x2 system at each sample.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rotormj.review.signals import ReviewError

UNITS_M = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "mil": 25.4e-6}
ANGLE_CONVENTIONS = ("right_of_top", "left_of_top", "y_to_z")
ROTATIONS = ("cw", "ccw")
KEYPHASOR_KINDS = ("pulse", "events")
MIN_SIN = 0.2  # two probes closer than ~11.5 deg (or anti-parallel) do not resolve an orbit

_TIMING_KEYS = {"rate_hz", "time_field", "time_units", "block_time"}
_PROBE_KEYS = {"name", "station", "topic", "field", "angle_deg", "angle_convention", "units", "sign"} | _TIMING_KEYS
_KP_KEYS = {"kind", "topic", "field", "edge", "threshold", "hysteresis", "tolerance_rev"} | _TIMING_KEYS
_MACHINE_KEYS = {"name", "rotation", "rated_speed_rpm"}
_SLOW_ROLL_KEYS = {"from_rpm", "to_rpm", "auto", "orders"}
_TOP_KEYS = {"machine", "probe", "keyphasor", "slow_roll"}


class ProbeMapError(ReviewError):
    """A probe map that cannot be used (names the probe and the key)."""


@dataclass(frozen=True)
class Timing:
    """Where the sample times of a field are (docs/probe-maps.md, "Arrays"): the message log
    time (all defaults), ``time_field`` (per-sample times, or a block's time with ``rate_hz``),
    ``rate_hz`` for an array field, ``time_units`` of a numeric time field, and ``block_time``:
    which sample of an array the message's time belongs to."""

    rate_hz: float | None = None
    time_field: str | None = None
    time_units: str = "s"
    block_time: str = "first_sample"

    def to_dict(self) -> dict:
        return {"rate_hz": self.rate_hz, "time_field": self.time_field, "time_units": self.time_units,
                "block_time": self.block_time}


@dataclass(frozen=True)
class Probe:
    """One proximity probe.  ``direction_rad``: angle of n from +y towards +z in the review frame."""

    name: str
    station: str
    topic: str
    field: str
    angle_deg: float
    angle_convention: str
    units: str
    sign: float
    direction_rad: float
    timing: Timing = Timing()

    def to_dict(self) -> dict:
        return {"name": self.name, "station": self.station, "topic": self.topic, "field": self.field,
                "angle_deg": self.angle_deg, "angle_convention": self.angle_convention, "units": self.units,
                "sign": self.sign, "direction_deg_from_y_to_z": math.degrees(self.direction_rad),
                **self.timing.to_dict()}


@dataclass(frozen=True)
class Keyphasor:
    kind: str                  # "pulse" or "events"
    topic: str
    field: str = ""
    edge: str = "rising"
    threshold: float = 0.0
    hysteresis: float = 0.0
    tolerance_rev: float = 0.25
    timing: Timing = Timing()


@dataclass(frozen=True)
class SlowRoll:
    """Slow-roll band: ``from_rpm``/``to_rpm``, or ``auto``; ``orders`` compensated."""

    from_rpm: float | None = None
    to_rpm: float | None = None
    auto: bool = False
    orders: tuple = (1, 2)


@dataclass(frozen=True)
class ProbeMap:
    probes: tuple
    keyphasor: Keyphasor | None
    rotation: str = "cw"
    machine_name: str = ""
    rated_speed_rpm: float | None = None
    slow_roll: SlowRoll | None = None
    source: str = ""
    stations: tuple = field(default=())

    def to_dict(self) -> dict:
        kp = None
        if self.keyphasor is not None:
            k = self.keyphasor
            kp = {"kind": k.kind, "topic": k.topic, "field": k.field or None, "edge": k.edge,
                  "threshold": k.threshold, "hysteresis": k.hysteresis, "tolerance_rev": k.tolerance_rev,
                  **k.timing.to_dict()}
        return {"source": self.source, "machine": self.machine_name or None, "rotation_seen_from_driver": self.rotation,
                "probes": [p.to_dict() for p in self.probes], "keyphasor": kp, "stations": list(self.stations)}


def _unknown(where: str, got, allowed):
    extra = sorted(set(got) - set(allowed))
    if extra:
        import difflib

        hints = []
        for k in extra:
            m = difflib.get_close_matches(k, sorted(allowed), n=1)
            hints.append(f"{k!r}" + (f" (did you mean {m[0]!r}?)" if m else ""))
        raise ProbeMapError(f"{where}: unknown key(s) {', '.join(hints)}; expected {', '.join(sorted(allowed))}")


def _num(where: str, d: dict, key: str, default=None, *, positive=False):
    if key not in d:
        if default is None:
            raise ProbeMapError(f"{where}.{key}: required")
        return default
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ProbeMapError(f"{where}.{key}: expected a finite number, got {v!r}")
    if positive and not v > 0:
        raise ProbeMapError(f"{where}.{key}: must be > 0, got {v!r}")
    return float(v)


def _str(where: str, d: dict, key: str, default=None, choices=None):
    if key not in d:
        if default is None:
            raise ProbeMapError(f"{where}.{key}: required")
        return default
    v = d[key]
    if not isinstance(v, str) or not v:
        raise ProbeMapError(f"{where}.{key}: expected a non-empty string, got {v!r}")
    if choices is not None and v not in choices:
        raise ProbeMapError(f"{where}.{key}: {v!r} is not one of {', '.join(choices)}")
    return v


def _timing(where: str, d: dict) -> Timing:
    from rotormj.record.topics import LOG_TIME_AT, TIME_UNITS_S

    rate = _num(where, d, "rate_hz", 0.0, positive="rate_hz" in d) or None
    tf = _str(where, d, "time_field", "") or None
    units = _str(where, d, "time_units", "s", tuple(TIME_UNITS_S))
    block = _str(where, d, "block_time", "first_sample", LOG_TIME_AT)
    if "time_units" in d and tf is None:
        raise ProbeMapError(f"{where}.time_units: only with time_field (log times are ns on the MCAP clock)")
    if "block_time" in d and rate is None:
        raise ProbeMapError(f"{where}.block_time: only with rate_hz (an array field's sample rate)")
    return Timing(rate, tf, units, block)


def direction_rad(angle_deg: float, convention: str, rotation: str) -> float:
    """Angle of the probe's direction from +y towards +z in the review frame (module docstring)."""
    a = math.radians(angle_deg)
    if convention == "y_to_z":  # given in the review frame itself
        return math.atan2(math.sin(a), math.cos(a))
    right, up = (math.sin(a), math.cos(a)) if convention == "right_of_top" else (-math.sin(a), math.cos(a))
    # seen from the driver +y is to the left for a clockwise machine, to the right for a ccw one
    y = -right if rotation == "cw" else right
    return math.atan2(up, y)


def parse_probe_map(data: dict, source: str = "<probe map>") -> ProbeMap:
    """Validate a probe map given as the dict of its TOML (errors name the probe and the key)."""
    _unknown(source, data, _TOP_KEYS)
    m = data.get("machine", {})
    if not isinstance(m, dict):
        raise ProbeMapError(f"{source}: [machine] must be a table")
    _unknown("machine", m, _MACHINE_KEYS)
    rotation = _str("machine", m, "rotation", "cw", ROTATIONS)
    rated = _num("machine", m, "rated_speed_rpm", 0.0) or None
    raw = data.get("probe")
    if not isinstance(raw, list) or not raw:
        raise ProbeMapError(f"{source}: no [[probe]] entries (each: station, topic, field, angle_deg, "
                            "angle_convention, units)")
    probes, names = [], set()
    for i, p in enumerate(raw):
        where = f"probe[{i}]"
        if not isinstance(p, dict):
            raise ProbeMapError(f"{where}: must be a table")
        name = _str(where, p, "name", f"{p.get('station', '?')}:{p.get('field', i)}")
        where = f"probe {name!r}"
        _unknown(where, p, _PROBE_KEYS)
        if name in names:
            raise ProbeMapError(f"{where}: name used twice")
        names.add(name)
        station = _str(where, p, "station")
        if any(c in station for c in " ,;="):
            raise ProbeMapError(f"{where}.station: {station!r} may not contain spaces, ',', ';' or '='")
        conv = _str(where, p, "angle_convention", choices=ANGLE_CONVENTIONS)
        units = _str(where, p, "units", choices=tuple(UNITS_M))
        sign = _num(where, p, "sign", 1.0)
        if sign not in (1.0, -1.0):
            raise ProbeMapError(f"{where}.sign: expected 1 (reading grows towards the probe) or -1, got {sign:g}")
        ang = _num(where, p, "angle_deg")
        probes.append(Probe(name, station, _str(where, p, "topic"), _str(where, p, "field"), ang, conv, units, sign,
                            direction_rad(ang, conv, rotation), _timing(where, p)))
    stations = list(dict.fromkeys(p.station for p in probes))
    for s in stations:
        ps = [p for p in probes if p.station == s]
        if len(ps) != 2:
            raise ProbeMapError(f"station {s!r}: {len(ps)} probe(s) ({', '.join(p.name for p in ps)}); "
                                "two non-parallel probes give a station's orbit")
        if abs(math.sin(ps[1].direction_rad - ps[0].direction_rad)) < MIN_SIN:
            raise ProbeMapError(f"station {s!r}: probes {ps[0].name!r} and {ps[1].name!r} are "
                                f"{math.degrees(abs(ps[1].direction_rad - ps[0].direction_rad)) % 360:.0f} deg apart: "
                                "(nearly) parallel probes do not resolve an orbit")
    kp = None
    if "keyphasor" in data:
        k = data["keyphasor"]
        if isinstance(k, list):
            if len(k) != 1:
                raise ProbeMapError(f"{source}: {len(k)} [[keyphasor]] entries; one is used as the phase reference")
            k = k[0]
        if not isinstance(k, dict):
            raise ProbeMapError(f"{source}: [keyphasor] must be a table")
        _unknown("keyphasor", k, _KP_KEYS)
        kind = _str("keyphasor", k, "kind", "pulse", KEYPHASOR_KINDS)
        tol = _num("keyphasor", k, "tolerance_rev", 0.25)
        if not 0 < tol < 0.5:
            raise ProbeMapError(f"keyphasor.tolerance_rev: expected a fraction in (0, 0.5), got {tol:g}")
        if kind == "pulse":
            kp = Keyphasor("pulse", _str("keyphasor", k, "topic"), _str("keyphasor", k, "field"),
                           _str("keyphasor", k, "edge", "rising", ("rising", "falling")),
                           _num("keyphasor", k, "threshold"), abs(_num("keyphasor", k, "hysteresis", 0.0)), tol,
                           _timing("keyphasor", k))
        else:
            for key in ("field", "edge", "threshold", "hysteresis", *sorted(_TIMING_KEYS)):
                if key in k:
                    raise ProbeMapError(f"keyphasor.{key}: only for kind = \"pulse\" (events are message times)")
            kp = Keyphasor("events", _str("keyphasor", k, "topic"), tolerance_rev=tol)
    sr = None
    if "slow_roll" in data:
        s = data["slow_roll"]
        if not isinstance(s, dict):
            raise ProbeMapError(f"{source}: [slow_roll] must be a table")
        _unknown("slow_roll", s, _SLOW_ROLL_KEYS)
        orders = s.get("orders", [1, 2])
        if not isinstance(orders, list) or not orders or not all(isinstance(o, int) and o >= 1 for o in orders):
            raise ProbeMapError(f"slow_roll.orders: expected a list of positive integers, got {orders!r}")
        auto = s.get("auto", False)
        if not isinstance(auto, bool):
            raise ProbeMapError(f"slow_roll.auto: expected true or false, got {auto!r}")
        if auto and ("from_rpm" in s or "to_rpm" in s):
            raise ProbeMapError("slow_roll: give from_rpm and to_rpm, or auto = true, not both")
        if auto:
            sr = SlowRoll(auto=True, orders=tuple(orders))
        else:
            lo, hi = _num("slow_roll", s, "from_rpm"), _num("slow_roll", s, "to_rpm")
            if not 0 <= lo < hi:
                raise ProbeMapError(f"slow_roll: expected 0 <= from_rpm < to_rpm, got {lo:g}, {hi:g}")
            sr = SlowRoll(lo, hi, False, tuple(orders))
    return ProbeMap(tuple(probes), kp, rotation, _str("machine", m, "name", ""), rated, sr, source, tuple(stations))


def load_probe_map(path) -> ProbeMap:
    """Read and validate a probe map TOML file (docs/probe-maps.md)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ProbeMapError(f"{path}: {exc.strerror}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ProbeMapError(f"{path}: not valid TOML ({exc})") from None
    return parse_probe_map(data, str(path))


def _same_clock(label, t, base_label, t_base):
    """Refuse sample times that cover less than half of the time base's span: two clocks
    (a time field in another unit or epoch than the log times) rather than a shorter record."""
    if label == base_label or t.size == 0:
        return
    lo, hi = max(t[0], t_base[0]), min(t[-1], t_base[-1])
    span = t_base[-1] - t_base[0]
    if span > 0 and (hi - lo) < 0.5 * span:
        raise ProbeMapError(f"{label}: its samples ({t[0]:.9g} to {t[-1]:.9g} s) cover "
                            f"{max(hi - lo, 0) / span:.0%} of {base_label}'s ({t_base[0]:.9g} to {t_base[-1]:.9g} s): "
                            "check time_field, time_units and rate_hz (all on one clock)")


def _on_base(t_base, t, v, label):
    if t.size == t_base.size and np.array_equal(t, t_base):
        return v
    if t.size < 2:
        raise ProbeMapError(f"{label}: {t.size} message(s)")
    return np.interp(t_base, t, v)


def read_probe_log(path, pmap: ProbeMap):
    """Read a log through a probe map into the `LogData` the review uses, and a keyphasor report.

    The time base is the first probe's message times; other topics are interpolated onto it.
    Fields made: ``<station>.y``, ``<station>.z`` (m, review frame), and with a keyphasor
    ``spin_angle_rad`` and ``speed_rpm`` (samples outside the first and last pulse dropped).

    Returns
    -------
    (LogData, PulseReport or None)
    """
    from rotormj.record import LogData
    from rotormj.record.schema import RecordError
    from rotormj.record.topics import FieldRequest, log_metadata, read_fields
    from rotormj.review.keyphasor import angle_from_pulses, clean_pulses, pulse_edges

    def request(label, topic, fld, tm: Timing):
        return FieldRequest(label, topic, fld, tm.rate_hz, tm.time_field, tm.time_units, tm.block_time)

    reqs = [request(f"probe {p.name!r}", p.topic, p.field, p.timing) for p in pmap.probes]
    kp = pmap.keyphasor
    if kp is not None and kp.kind == "pulse":
        reqs.append(request("keyphasor", kp.topic, kp.field, kp.timing))
    try:
        data = read_fields(path, reqs)
        events_t = None
        if kp is not None and kp.kind == "events":
            events_t = _event_times(path, kp.topic)
        metadata, attachments = log_metadata(path)
    except RecordError as exc:
        raise ProbeMapError(str(exc)) from None
    first = data[reqs[0].label]
    t = first.t_s
    if t.size < 16:
        raise ProbeMapError(f"probe {pmap.probes[0].name!r}: {t.size} samples on {pmap.probes[0].topic}: too few")
    reading = {}
    for p, r in zip(pmap.probes, reqs):
        fd = data[r.label]
        _same_clock(r.label, fd.t_s, reqs[0].label, t)
        reading[p.name] = _on_base(t, fd.t_s, fd.values, r.label) * (p.sign * UNITS_M[p.units])
        if not np.all(np.isfinite(reading[p.name])):
            raise ProbeMapError(f"probe {p.name!r}: field {p.field!r} has non-finite values")
    fields = {}
    for s in pmap.stations:
        a, b = [p for p in pmap.probes if p.station == s]
        A = np.array([[math.cos(a.direction_rad), math.sin(a.direction_rad)],
                      [math.cos(b.direction_rad), math.sin(b.direction_rad)]])
        yz = np.linalg.solve(A, np.vstack([reading[a.name], reading[b.name]]))
        fields[f"{s}.y"], fields[f"{s}.z"] = yz[0], yz[1]
    report = None
    if kp is not None:
        if kp.kind == "pulse":
            fd = data["keyphasor"]
            _same_clock("keyphasor", fd.t_s, reqs[0].label, t)
            edges = pulse_edges(fd.t_s, fd.values, kp.threshold, kp.edge, kp.hysteresis)
            source = f"pulses on {kp.topic} {kp.field} ({kp.edge} edge at {kp.threshold:g})"
        else:
            edges = events_t
            source = f"events on {kp.topic}"
        try:
            report = clean_pulses(edges, kp.tolerance_rev, source)
        except ReviewError as exc:
            raise ProbeMapError(f"keyphasor ({source}): {exc}") from None
        keep, angle, speed = angle_from_pulses(t, report)
        if keep.sum() < 16:
            raise ProbeMapError(f"keyphasor ({source}): fewer than 16 probe samples between its first and last pulse")
        t = t[keep]
        fields = {k: v[keep] for k, v in fields.items()}
        fields["spin_angle_rad"] = angle[keep]
        fields["speed_rpm"] = speed[keep]
    if pmap.rated_speed_rpm:
        metadata = {**metadata, "probe_map": {"rated_speed_rpm": str(pmap.rated_speed_rpm)}}
    log = LogData(t_s=t, fields=fields, metadata=metadata, attachments=attachments,
                  keyphasor_t_s=report.t_s if report is not None else np.empty(0), source=pmap.probes[0].topic)
    return log, report


def _event_times(path, topic: str) -> np.ndarray:
    """Log times (s) of every message on ``topic``, whatever its encoding."""
    from rotormj.record.reader import _Index
    from rotormj.record.schema import RecordError

    path = Path(path)
    with open(path, "rb") as f:
        idx = _Index(f, path)
        ids = [c.id for c in idx.summary.channels.values() if c.topic == topic]
        if not ids:
            raise RecordError(f"keyphasor: topic {topic!r} is not in {path.name}")
        scanned, bad = idx.scan(set(ids))
        if bad:
            raise RecordError(f"keyphasor: {len(bad)} damaged chunk(s) on {topic}")
        ts = []
        for c in ids:
            for buf, offsets in scanned[c]:
                o = offsets.astype(np.intp)
                ts.append(buf[o[:, None] + np.arange(15, 23)].copy().view("<u8").ravel())
    return np.sort(np.concatenate(ts)).astype(float) / 1e9 if ts else np.empty(0)


__all__ = ["Probe", "Timing", "Keyphasor", "SlowRoll", "ProbeMap", "ProbeMapError", "load_probe_map", "parse_probe_map",
           "read_probe_log", "direction_rad", "UNITS_M"]
