"""Numeric fields of any MCAP channel (protobuf or JSON) as numpy arrays: `read_fields`.

For logs written by other tools (data acquisition systems, the Foxglove SDK, ...): a request
names a topic and a field, the answer is the message log times (s) and the field's values.

Protobuf messages whose fields are fixed-width numbers (``double``, ``float``, ``fixed64``,
...) serialise to the same bytes layout every time as long as every field is present; such
chunks are decoded with one numpy gather per field (checked: equal lengths and equal tag bytes
at the field positions in every message).  Anything else (absent proto3 zeros, varints, nested
messages, JSON) is decoded message by message with ``google.protobuf`` or ``json``.  A field
may be a dotted path into nested messages or JSON objects (``"probes.ib_x"``).
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from .reader import _Index, _messages
from .damage import format_bad
from .schema import RecordError, message_class_from_schema

__all__ = ["FieldRequest", "FieldData", "read_fields", "log_metadata"]

_MSG_HEAD = struct.Struct("<BQHIQQ")
# protobuf wire types of fixed-width scalars, and the numpy dtype of each field type
_FIXED = {1: ("<f8", 1), 2: ("<f4", 5), 6: ("<u8", 1), 7: ("<u4", 5), 15: ("<i4", 5), 16: ("<i8", 1)}


@dataclass(frozen=True)
class FieldRequest:
    """One wanted field: ``label`` names it in errors (e.g. ``"probe 'ib x'"``)."""

    label: str
    topic: str
    field: str


@dataclass(frozen=True)
class FieldData:
    """Log times (s, float64) and values (float64) of one requested field, in time order."""

    t_s: np.ndarray
    values: np.ndarray


def _varint(b: bytes, i: int) -> tuple[int, int]:
    v = shift = 0
    while True:
        c = b[i]
        i += 1
        v |= (c & 0x7F) << shift
        shift += 7
        if not c & 0x80:
            return v, i


def _layout(data: bytes) -> dict[int, tuple[int, int, int]] | None:
    """field number -> (tag start, value start, wire type) of a message's top-level fields."""
    out, i = {}, 0
    try:
        while i < len(data):
            t0 = i
            key, i = _varint(data, i)
            num, wt = key >> 3, key & 7
            out.setdefault(num, (t0, i, wt))
            if wt == 0:
                _, i = _varint(data, i)
            elif wt == 1:
                i += 8
            elif wt == 5:
                i += 4
            elif wt == 2:
                n, i = _varint(data, i)
                i += n
            else:
                return None
    except IndexError:
        return None
    return out if i == len(data) else None


def _repeated(fd) -> bool:
    rep = getattr(fd, "is_repeated", None)  # protobuf >= 5.28; `label` is gone in 7
    return bool(rep) if rep is not None else fd.label == 3


class _ProtoDecoder:
    def __init__(self, schema, topic: str):
        self.cls = message_class_from_schema(schema.data, schema.name)
        self.desc = self.cls.DESCRIPTOR
        self.topic = topic

    def check(self, req: FieldRequest):
        d = self.desc
        parts = req.field.split(".")
        for k, p in enumerate(parts):
            f = d.fields_by_name.get(p)
            if f is None:
                raise RecordError(f"{req.label}: field {req.field!r} is not in {self.desc.full_name} on {self.topic} "
                                  f"(fields: {', '.join(x.name for x in d.fields)})")
            if k < len(parts) - 1:
                if f.message_type is None:
                    raise RecordError(f"{req.label}: field {req.field!r}: {p!r} is not a message")
                d = f.message_type
            elif f.message_type is not None or f.type in (9, 12) or _repeated(f):
                raise RecordError(f"{req.label}: field {req.field!r} on {self.topic} is not a number "
                                  f"(protobuf type {f.type}{', repeated' if _repeated(f) else ''})")
        return parts

    def decode(self, pieces, fields: Sequence[str]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        times, cols = [], {f: [] for f in fields}
        for buf, offsets in pieces:
            if len(offsets) == 0:
                continue
            fast = self._fast(buf, offsets, fields)
            if fast is not None:
                t, vals = fast
            else:
                msgs = _messages([(buf, offsets)])
                t = np.array([m[0] for m in msgs], np.uint64)
                objs = [self.cls.FromString(m[1]) for m in msgs]
                vals = {}
                for f in fields:
                    parts = f.split(".")
                    col = np.empty(len(objs))
                    for i, o in enumerate(objs):
                        for p in parts:
                            o = getattr(o, p)
                        col[i] = o
                    vals[f] = col
            times.append(t)
            for f in fields:
                cols[f].append(vals[f])
        return _concat(times, cols, fields)

    def _fast(self, buf, offsets, fields):
        if any("." in f for f in fields):
            return None
        o = offsets.astype(np.intp)
        step = int(o[1] - o[0]) if o.size > 1 else 0
        if o.size > 1 and step > 31 and np.all(np.diff(o) == step) and o[0] + o.size * step <= buf.size:
            # equally spaced records (the usual case): strided 2D views, no gathers
            recs = buf[o[0]: o[0] + o.size * step].reshape(o.size, step)
            lengths = np.ascontiguousarray(recs[:, 1:9]).view("<u8").ravel()
            if np.any(lengths != step - 9):
                return None
            n = step - 31
            body = recs[:, 31:]
            t = np.ascontiguousarray(recs[:, 15:23]).view("<u8").ravel()
        else:
            lengths = buf[o[:, None] + np.arange(1, 9)].copy().view("<u8").ravel()
            if np.any(lengths != lengths[0]):
                return None
            n = int(lengths[0]) - 22
            body = buf[(o + 31)[:, None] + np.arange(n)]
            t = buf[o[:, None] + np.arange(15, 23)].copy().view("<u8").ravel()
        first = bytes(body[0])
        lay = _layout(first)
        if lay is None:
            return None
        # every tag of the first message must sit at the same place in every message
        for num, (t0, v0, wt) in lay.items():
            tag = np.frombuffer(first[t0:v0], np.uint8)
            if np.any(body[:, t0:v0] != tag):
                return None
        vals = {}
        for f in fields:
            fd = self.desc.fields_by_name[f]
            spec = _FIXED.get(fd.type)
            if spec is None or fd.number not in lay or lay[fd.number][2] != spec[1]:
                return None
            dt = np.dtype(spec[0])
            v0 = lay[fd.number][1]
            vals[f] = np.ascontiguousarray(body[:, v0:v0 + dt.itemsize]).view(dt).ravel().astype(np.float64)
        return t, vals


class _JsonDecoder:
    def __init__(self, topic: str):
        self.topic = topic

    def check(self, req: FieldRequest):
        return req.field

    @staticmethod
    def _get(obj, path: str):
        if path in obj:
            return obj[path]
        for p in path.split("."):
            obj = obj[p]
        return obj

    def decode(self, pieces, fields: Sequence[str], labels) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        msgs = _messages(pieces)
        t = np.array([m[0] for m in msgs], np.uint64)
        try:  # one parse of all messages as a JSON array: ~10x faster than a loads() per message
            objs = json.loads(b"[" + b",".join(m[1] for m in msgs) + b"]")
        except ValueError:
            objs = None
        if objs is None or len(objs) != len(msgs):
            objs = []
            for i, (_, data) in enumerate(msgs):
                try:
                    objs.append(json.loads(data))
                except ValueError:
                    raise RecordError(f"{labels[fields[0]]}: message {i} on {self.topic} is not JSON") from None
        cols = {}
        for f in fields:
            try:
                cols[f] = np.array([o[f] for o in objs], dtype=float)
                continue
            except (KeyError, TypeError, ValueError):
                pass
            col = np.empty(len(objs))
            for i, obj in enumerate(objs):
                try:
                    col[i] = float(self._get(obj, f))
                except (KeyError, TypeError, ValueError):
                    keys = ", ".join(obj) if isinstance(obj, dict) else type(obj).__name__
                    raise RecordError(f"{labels[f]}: field {f!r} missing or not a number in message {i} on "
                                      f"{self.topic} (keys: {keys})") from None
            cols[f] = col
        return _concat([t], {f: [cols[f]] for f in fields}, fields)


def _concat(times, cols, fields):
    if not times:
        return np.empty(0), {f: np.empty(0) for f in fields}
    t = np.concatenate(times)
    if np.all(t[1:] >= t[:-1]):
        return t.astype(np.float64) / 1e9, {f: np.concatenate(cols[f]) for f in fields}
    order = np.argsort(t, kind="stable")
    return t[order].astype(np.float64) / 1e9, {f: np.concatenate(cols[f])[order] for f in fields}


def read_fields(path, requests: Sequence[FieldRequest]) -> dict[str, FieldData]:
    """Read the requested numeric fields of an indexed MCAP file.

    Returns
    -------
    dict label -> FieldData
        Log times (message log_time, s) and values, sorted by time.

    Raises
    ------
    RecordError
        Naming the request's label: a topic not in the log, a field not in the message, a value
        that is not a number, an encoding other than protobuf or JSON, or a damaged chunk.
    """
    path = Path(path)
    try:
        f = open(path, "rb")
    except OSError as exc:
        raise RecordError(f"{path}: {exc.strerror}") from exc
    out: dict[str, FieldData] = {}
    with f:
        idx = _Index(f, path)
        by_topic = {}
        for ch in idx.summary.channels.values():
            by_topic.setdefault(ch.topic, ch)
        groups: dict[int, list[FieldRequest]] = {}
        for r in requests:
            ch = by_topic.get(r.topic)
            if ch is None:
                raise RecordError(f"{r.label}: topic {r.topic!r} is not in {path.name} "
                                  f"(topics: {', '.join(sorted(by_topic))})")
            groups.setdefault(ch.id, []).append(r)
        scanned, bad = idx.scan(set(groups))
        if bad:
            raise RecordError(f"{path}: {len(bad)} damaged chunk(s): {format_bad(bad)}")
        for cid, reqs in groups.items():
            ch = idx.summary.channels[cid]
            schema = idx.summary.schemas.get(ch.schema_id)
            fields = list(dict.fromkeys(r.field for r in reqs))
            labels = {}
            for r in reqs:
                labels.setdefault(r.field, r.label)
            if ch.message_encoding == "protobuf":
                if schema is None:
                    raise RecordError(f"{reqs[0].label}: topic {ch.topic!r} has no schema")
                dec = _ProtoDecoder(schema, ch.topic)
                for r in reqs:
                    dec.check(r)
                t, vals = dec.decode(scanned[cid], fields)
            elif ch.message_encoding == "json":
                t, vals = _JsonDecoder(ch.topic).decode(scanned[cid], fields, labels)
            else:
                raise RecordError(f"{reqs[0].label}: topic {ch.topic!r} has message encoding "
                                  f"{ch.message_encoding!r}; protobuf and json are supported")
            if t.size == 0:
                raise RecordError(f"{reqs[0].label}: topic {ch.topic!r} has no messages")
            for r in reqs:
                out[r.label] = FieldData(t, vals[r.field])
    return out


def log_metadata(path) -> tuple[dict, dict]:
    """(metadata by record name, attachments by name) of an indexed MCAP file."""
    path = Path(path)
    with open(path, "rb") as f:
        idx = _Index(f, path)
        md, att, _ = idx.metadata_and_attachments()
    return md, att
