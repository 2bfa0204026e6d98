"""Reading rotormj MCAP logs back into numpy: `read_log`, `list_channels`.

``mcap``'s readers parse every record of a chunk in Python (~3 us each) even when only one topic
is wanted, which for a per-sample log is most of the time.  `read_log` instead uses the message
indexes written after each chunk: it decompresses the chunk once and slices out just the
messages of the wanted channels; the per-sample channel (fixed-size records) is gathered with
one numpy fancy index per chunk.
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np
import zstandard
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.reader import make_reader

from .schema import (
    BATCH_SCHEMA,
    EVENT_SCHEMA,
    LOG_LEVELS,
    LOG_SCHEMA,
    STATE_SCHEMA,
    RecordError,
    StateLayout,
    layout_from_schema,
    message_class_from_schema,
)
from rotormj.arrays import readonly_float as _readonly

__all__ = ["LogData", "Event", "LogEntry", "ChannelInfo", "read_log", "list_channels"]

_MSG_HEAD = struct.Struct("<BQHIQQ")
_LEVEL_NAMES = {v: k for k, v in LOG_LEVELS.items()}


@dataclass(frozen=True)
class Event:
    """A discrete event (e.g. a keyphasor pulse).

    Attributes
    ----------
    t_s : float
        Simulated time, s.
    name : str
        Event name (topic ``/rotor/<name>``).
    fields : Mapping
        The extra values written with it.
    """

    t_s: float
    name: str
    fields: Mapping = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "fields", MappingProxyType(dict(self.fields)))


@dataclass(frozen=True)
class LogEntry:
    """One entry of the log channel.

    Attributes
    ----------
    t_s : float
        Simulated time, s (from the ns timestamp).
    level : str
        ``"DEBUG"``, ``"INFO"``, ``"WARNING"``, ``"ERROR"``, ``"FATAL"`` or ``"UNKNOWN"``.
    message : str
        Text.
    """

    t_s: float
    level: str
    message: str


@dataclass(frozen=True)
class ChannelInfo:
    """A channel of an MCAP file.

    Attributes
    ----------
    topic, schema_name, message_encoding : str
        As in the MCAP channel / schema records.
    message_count : int
        Messages on the channel (from the file statistics).
    metadata : Mapping of str to str
        Channel metadata.
    """

    topic: str
    schema_name: str
    message_encoding: str
    message_count: int
    metadata: Mapping[str, str]


@dataclass(frozen=True)
class LogData:
    """The content of a rotormj log.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
        Simulated time of each sample, s (read-only).
    fields : Mapping of str to ndarray, shape (n,)
        Signal name -> values (read-only), in recording order.
    metadata : Mapping of str to Mapping of str to str
        MCAP metadata records.
    attachments : Mapping of str to bytes
        Embedded files.
    keyphasor_t_s : ndarray, shape (k,)
        Times of the ``keyphasor`` events, s.
    events : Mapping of str to tuple of Event
        All events by name (``keyphasor`` included).
    errors : tuple of LogEntry
        Entries of the log channel, in time order.
    source : str
        Topic the samples were read from.
    """

    t_s: np.ndarray
    fields: Mapping[str, np.ndarray]
    metadata: Mapping[str, Mapping[str, str]] = field(default_factory=dict)
    attachments: Mapping[str, bytes] = field(default_factory=dict)
    keyphasor_t_s: np.ndarray = field(default_factory=lambda: np.empty(0))
    events: Mapping[str, tuple[Event, ...]] = field(default_factory=dict)
    errors: tuple[LogEntry, ...] = ()
    source: str = ""

    def __post_init__(self):
        t = _readonly(self.t_s)
        if t.ndim != 1:
            raise RecordError(f"LogData.t_s: shape {t.shape}, expected (n,)")
        fields = {}
        for name, values in self.fields.items():
            a = _readonly(values)
            if a.shape != t.shape:
                raise RecordError(f"LogData.fields[{name!r}]: shape {a.shape}, expected {t.shape}")
            fields[name] = a
        object.__setattr__(self, "t_s", t)
        object.__setattr__(self, "fields", MappingProxyType(fields))
        object.__setattr__(
            self,
            "metadata",
            MappingProxyType({k: MappingProxyType(dict(v)) for k, v in self.metadata.items()}),
        )
        object.__setattr__(self, "attachments", MappingProxyType(dict(self.attachments)))
        object.__setattr__(self, "keyphasor_t_s", _readonly(self.keyphasor_t_s))
        object.__setattr__(
            self, "events", MappingProxyType({k: tuple(v) for k, v in self.events.items()})
        )
        object.__setattr__(self, "errors", tuple(self.errors))

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return len(self.t_s)

    def __getitem__(self, name: str) -> np.ndarray:
        """``log["impeller.y"]`` is ``log.fields["impeller.y"]``."""
        try:
            return self.fields[name]
        except KeyError:
            raise RecordError(
                f"no signal {name!r} in the log (has {', '.join(self.fields)})"
            ) from None


# --------------------------------------------------------------------------------------------
class _Index:
    """Summary of an indexed MCAP file plus chunk access by message index."""

    def __init__(self, f, path):
        self.f = f
        self.path = path
        try:
            self.reader = make_reader(f)
            self.summary = self.reader.get_summary()
        except (McapError, struct.error, ValueError, EOFError) as exc:
            raise RecordError(
                f"{path}: not a readable MCAP file ({exc}); if the recording was killed, "
                "run rotormj.record.recover() on it"
            ) from exc
        if self.summary is None:
            raise RecordError(
                f"{path}: no summary/index (recording killed?); run rotormj.record.recover() on it"
            )
        self._dctx = zstandard.ZstdDecompressor()

    def channels_by_role(self) -> dict[str, list]:
        out: dict[str, list] = {}
        for ch in self.summary.channels.values():
            schema = self.summary.schemas.get(ch.schema_id)
            name = schema.name if schema else ""
            out.setdefault(name, []).append(ch)
        return out

    def _read_at(self, offset: int, size: int) -> bytes:
        self.f.seek(offset)
        data = self.f.read(size)
        if len(data) != size:
            raise RecordError(f"{self.path}: truncated record at byte {offset}")
        return data

    def scan(self, channel_ids: set[int]) -> dict[int, list[tuple[np.ndarray, np.ndarray]]]:
        """For each wanted channel: a list of (decompressed chunk as uint8, message offsets)."""
        out: dict[int, list] = {c: [] for c in channel_ids}
        for ci in sorted(self.summary.chunk_indexes, key=lambda c: c.chunk_start_offset):
            wanted = [c for c in channel_ids if c in ci.message_index_offsets]
            if not wanted:
                continue
            offsets = {}
            for c in wanted:
                head = self._read_at(ci.message_index_offsets[c], 15)
                op, _, ch, n_bytes = struct.unpack("<BQHI", head)
                if op != Opcode.MESSAGE_INDEX or ch != c:
                    raise RecordError(f"{self.path}: bad message index for channel {c}")
                entries = np.frombuffer(
                    self._read_at(ci.message_index_offsets[c] + 15, n_bytes), "<u8"
                ).reshape(-1, 2)
                offsets[c] = np.sort(entries[:, 1])
            buf = self._chunk(ci)
            for c in wanted:
                out[c].append((buf, offsets[c]))
        return out

    def _chunk(self, ci) -> np.ndarray:
        raw = self._read_at(ci.chunk_start_offset, ci.chunk_length)
        pos = 9 + 8 + 8
        usize, _crc, clen = struct.unpack_from("<QII", raw, pos)
        pos += 16
        compression = raw[pos : pos + clen].decode()
        pos += clen
        (rlen,) = struct.unpack_from("<Q", raw, pos)
        pos += 8
        data = raw[pos : pos + rlen]
        if compression == "zstd":
            data = self._dctx.decompress(data, max_output_size=usize)
        elif compression == "lz4":
            import lz4.frame  # optional: only for files written by other tools

            data = lz4.frame.decompress(data)
        elif compression:
            raise RecordError(f"{self.path}: unsupported chunk compression {compression!r}")
        return np.frombuffer(data, np.uint8)


def _messages(pieces) -> list[tuple[int, bytes]]:
    """(log_time, data) of every message, for variable-size messages."""
    out = []
    for buf, offsets in pieces:
        mv = memoryview(buf)
        for off in offsets.tolist():
            _, length, _, _, log_time, _ = _MSG_HEAD.unpack_from(mv, off)
            out.append((log_time, bytes(mv[off + 31 : off + 9 + length])))
    return out


def _read_per_sample(pieces, layout: StateLayout, schema_data: bytes) -> np.ndarray:
    """Samples (m, n_fields + 1) from the per-sample channel; column 0 is t_s."""
    size = layout.sample_dtype.itemsize
    blocks = []
    for buf, offsets in pieces:
        if len(offsets) == 0:
            continue
        lengths = buf[offsets[:, None].astype(np.intp) + np.arange(1, 9)].copy().view("<u8")
        if np.all(lengths == 22 + size):
            idx = offsets.astype(np.intp)[:, None] + (31 + np.arange(size))
            decoded = layout.decode_samples(buf[idx])
            if decoded is not None:
                blocks.append(decoded)
                continue
        # Not in the fixed layout (written by another tool): parse with google.protobuf.
        cls = message_class_from_schema(schema_data, STATE_SCHEMA)
        rows = []
        names = ("t_s", *layout.proto_names)
        for _, data in _messages([(buf, offsets)]):
            msg = cls.FromString(data)
            rows.append([getattr(msg, n) for n in names])
        blocks.append(np.array(rows, dtype=np.float64).reshape(-1, len(names)))
    if not blocks:
        return np.empty((0, len(layout.fields) + 1))
    return np.concatenate(blocks)


def read_log(path, *, source: str = "auto") -> LogData:
    """Read a rotormj MCAP log.

    Parameters
    ----------
    path : str or Path
        An indexed MCAP file (a killed recording must go through `recover` first).
    source : {"auto", "batch", "per_sample"}
        Which channel to read the samples from; ``"auto"`` takes the batched channel if there is
        one (fast), else the per-sample one.

    Returns
    -------
    LogData
        Samples, metadata, attachments, events and log entries.

    Raises
    ------
    RecordError
        If the file is not an indexed MCAP file or has no rotormj state channel.
    """
    path = Path(path)
    if source not in ("auto", "batch", "per_sample"):
        raise RecordError(f"read_log: source {source!r} is not 'auto', 'batch' or 'per_sample'")
    try:
        f = open(path, "rb")
    except OSError as exc:
        raise RecordError(f"{path}: {exc.strerror}") from exc
    with f:
        idx = _Index(f, path)
        by_schema = idx.channels_by_role()
        batch_chs = by_schema.get(BATCH_SCHEMA, [])
        state_chs = by_schema.get(STATE_SCHEMA, [])
        if source == "batch" or (source == "auto" and batch_chs):
            if not batch_chs:
                raise RecordError(f"{path}: no {BATCH_SCHEMA} channel")
            ch, batch = batch_chs[0], True
        else:
            if not state_chs:
                raise RecordError(f"{path}: no {STATE_SCHEMA} channel")
            ch, batch = state_chs[0], False
        schema = idx.summary.schemas[ch.schema_id]
        layout = layout_from_schema(schema.data, schema.name, ch.metadata)
        event_chs = by_schema.get(EVENT_SCHEMA, [])
        log_chs = by_schema.get(LOG_SCHEMA, [])
        wanted = {ch.id} | {c.id for c in event_chs} | {c.id for c in log_chs}
        scanned = idx.scan(wanted)

        if batch:
            cols = [layout.decode_batch(data)[1] for _, data in _messages(scanned[ch.id])]
            table = (
                np.concatenate(cols, axis=1).T if cols else np.empty((0, len(layout.fields) + 1))
            )
        else:
            table = _read_per_sample(scanned[ch.id], layout, schema.data)
        order = np.argsort(table[:, 0], kind="stable")
        if np.any(order != np.arange(len(order))):
            table = table[order]

        events: dict[str, list[Event]] = {}
        for c in event_chs:
            for _, data in _messages(scanned[c.id]):
                obj = json.loads(data)
                t = float(obj.pop("t_s"))
                name = obj.pop("name", c.topic.rsplit("/", 1)[-1])
                events.setdefault(name, []).append(Event(t, name, obj))
        for name in events:
            events[name].sort(key=lambda e: e.t_s)
        errors = []
        for c in log_chs:
            for log_time, data in _messages(scanned[c.id]):
                obj = json.loads(data)
                errors.append(
                    LogEntry(
                        log_time / 1e9,
                        _LEVEL_NAMES.get(obj.get("level", 0), "UNKNOWN"),
                        obj.get("message", ""),
                    )
                )
        errors.sort(key=lambda e: e.t_s)
        metadata = {m.name: dict(m.metadata) for m in idx.reader.iter_metadata()}
        attachments = {a.name: bytes(a.data) for a in idx.reader.iter_attachments()}

    return LogData(
        t_s=table[:, 0],
        fields={name: table[:, j + 1] for j, name in enumerate(layout.fields)},
        metadata=metadata,
        attachments=attachments,
        keyphasor_t_s=np.array([e.t_s for e in events.get("keyphasor", [])], dtype=np.float64),
        events={k: tuple(v) for k, v in events.items()},
        errors=tuple(errors),
        source=ch.topic,
    )


def list_channels(path) -> list[ChannelInfo]:
    """List the channels of an indexed MCAP file.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    list of ChannelInfo
        In channel-id order.
    """
    path = Path(path)
    with open(path, "rb") as f:
        idx = _Index(f, path)
        counts = idx.summary.statistics.channel_message_counts if idx.summary.statistics else {}
        out = []
        for cid in sorted(idx.summary.channels):
            ch = idx.summary.channels[cid]
            schema = idx.summary.schemas.get(ch.schema_id)
            out.append(
                ChannelInfo(
                    topic=ch.topic,
                    schema_name=schema.name if schema else "",
                    message_encoding=ch.message_encoding,
                    message_count=int(counts.get(cid, 0)),
                    metadata=MappingProxyType(dict(ch.metadata)),
                )
            )
    return out
