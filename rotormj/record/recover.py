"""Recovering a recording that was killed before its footer was written."""

from __future__ import annotations

import struct
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import zstandard
from mcap.exceptions import McapError
from mcap.records import Attachment, Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

from .schema import STATE_SCHEMA, RecordError

__all__ = ["recover", "RecoveryReport"]


@dataclass(frozen=True)
class RecoveryReport:
    """What `recover` found.

    Attributes
    ----------
    samples : int
        Messages recovered on the per-sample state channel(s) (``rotormj.RotorState``).
    messages : Mapping of str to int
        Messages recovered, by topic.
    last_t_s : float
        Simulated time of the last recovered message, s (``nan`` if none).
    truncated : bool
        ``True`` if the input ended in an incomplete record (the usual case after SIGKILL);
        ``False`` if it was read to its footer.
    bytes_read : int
        Size of the input file, bytes.
    problem : str
        What stopped the reading (empty if the footer was reached).
    """

    samples: int
    messages: Mapping[str, int] = field(default_factory=dict)
    last_t_s: float = float("nan")
    truncated: bool = False
    bytes_read: int = 0
    problem: str = ""


def recover(broken_path, fixed_path, *, chunk_size: int = 4 * 1024 * 1024) -> RecoveryReport:
    """Rewrite the readable part of an MCAP file as a complete, indexed file.

    Every record up to the first incomplete one is kept: schemas, channels, metadata,
    attachments and the messages of every complete chunk (an incomplete chunk is dropped as a
    whole; chunk CRCs are checked so that a torn chunk is never half-read).

    Parameters
    ----------
    broken_path : str or Path
        The damaged file (e.g. a recording killed with SIGKILL).
    fixed_path : str or Path
        Output; overwritten.  Must differ from ``broken_path``.
    chunk_size : int
        Chunk size of the rewritten file, bytes.

    Returns
    -------
    RecoveryReport

    Raises
    ------
    RecordError
        If the input is not an MCAP file at all, or the paths are the same.
    """
    broken_path, fixed_path = Path(broken_path), Path(fixed_path)
    if broken_path.resolve() == fixed_path.resolve():
        raise RecordError(f"recover: output {fixed_path} must differ from the input")
    try:
        src = open(broken_path, "rb")
    except OSError as exc:
        raise RecordError(f"{broken_path}: {exc.strerror}") from exc
    size = broken_path.stat().st_size
    schema_ids: dict[int, int] = {}
    channel_ids: dict[int, int] = {}
    topics: dict[int, str] = {}
    state_channels: set[int] = set()
    pending_channels: dict[int, Channel] = {}
    counts: Counter = Counter()
    last_ns = None
    truncated, problem = False, ""
    with src, open(fixed_path, "wb") as dst:
        writer = Writer(dst, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        writer.start(profile="", library="rotormj recover")
        started = False
        schemas: dict[int, Schema] = {}

        def register_channel(ch: Channel):
            schema_id = schema_ids.get(ch.schema_id, 0) if ch.schema_id else 0
            channel_ids[ch.id] = writer.register_channel(
                topic=ch.topic,
                message_encoding=ch.message_encoding,
                schema_id=schema_id,
                metadata=dict(ch.metadata),
            )
            topics[ch.id] = ch.topic
            if ch.schema_id in schemas and schemas[ch.schema_id].name == STATE_SCHEMA:
                state_channels.add(ch.id)

        try:
            for rec in StreamReader(src, validate_crcs=True).records:
                started = True
                if isinstance(rec, Schema):
                    if rec.id not in schema_ids:
                        schemas[rec.id] = rec
                        schema_ids[rec.id] = writer.register_schema(rec.name, rec.encoding, rec.data)
                elif isinstance(rec, Channel):
                    if rec.id not in channel_ids:
                        if rec.schema_id and rec.schema_id not in schema_ids:
                            pending_channels[rec.id] = rec  # schema comes later
                        else:
                            register_channel(rec)
                elif isinstance(rec, Message):
                    if rec.channel_id not in channel_ids and rec.channel_id in pending_channels:
                        register_channel(pending_channels.pop(rec.channel_id))
                    if rec.channel_id not in channel_ids:
                        continue  # a message of an unknown channel cannot be decoded anyway
                    writer.add_message(
                        channel_id=channel_ids[rec.channel_id],
                        log_time=rec.log_time,
                        data=rec.data,
                        publish_time=rec.publish_time,
                        sequence=rec.sequence,
                    )
                    counts[topics[rec.channel_id]] += 1
                    if rec.channel_id in state_channels:
                        counts[_STATE_KEY] += 1
                    last_ns = rec.log_time if last_ns is None else max(last_ns, rec.log_time)
                elif isinstance(rec, Metadata):
                    writer.add_metadata(rec.name, dict(rec.metadata))
                elif isinstance(rec, Attachment):
                    writer.add_attachment(
                        rec.create_time, rec.log_time, rec.name, rec.media_type, rec.data
                    )
        except (McapError, EOFError, struct.error, ValueError, zstandard.ZstdError) as exc:
            # The tail is torn (or the file is not MCAP at all: checked below).
            truncated, problem = True, f"{type(exc).__name__}: {exc}"
        if not started:
            dst.close()
            fixed_path.unlink(missing_ok=True)
            raise RecordError(f"{broken_path}: not an MCAP file ({problem})")
        writer.finish()
    samples = counts.pop(_STATE_KEY, 0)
    return RecoveryReport(
        samples=samples,
        messages=dict(counts),
        last_t_s=float("nan") if last_ns is None else last_ns / 1e9,
        truncated=truncated,
        bytes_read=size,
        problem=problem,
    )


_STATE_KEY = "\0state-samples"
