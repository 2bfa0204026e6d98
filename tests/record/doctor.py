"""A doctor-style check of an MCAP file with mcap's non-seeking stream reader.

The rules follow the MCAP CLI's ``doctor`` command (foxglove/mcap, rust/cli/src/commands/doctor.rs,
as summarised in the project's findings): every record parses and every CRC matches; a message's
channel, and a channel's schema, are defined before use; a chunk's message start/end times are
the min/max log times of the messages in it; a message index entry points at a message of its
channel with its log time; the statistics' counts and time range match the messages; and, the
rule rotormj's logs used to break, each message's log time is not less than the latest log time
seen before it in the file (streaming readers then see every channel in time order).
"""

from __future__ import annotations

from mcap.reader import breakup_chunk
from mcap.records import Channel, Chunk, ChunkIndex, Message, MessageIndex, Schema, Statistics
from mcap.stream_reader import StreamReader


def doctor(path) -> tuple[list[str], dict]:
    """(problems, facts) of the file; facts: message counts per topic, first/last log time."""
    problems: list[str] = []
    schemas, channels = {0}, {}
    counts: dict[int, int] = {}
    latest = -1
    t_min, t_max = None, None
    stats = None
    chunk_msgs: dict[int, dict] = {}  # chunk start time, end time -> {(channel, offset): log_time}
    last_chunk = None
    out_of_order = 0
    chunk_indexes = []
    with open(path, "rb") as f:
        for rec in StreamReader(f, skip_magic=False, emit_chunks=True, validate_crcs=True).records:
            if isinstance(rec, Schema):
                schemas.add(rec.id)
            elif isinstance(rec, Channel):
                if rec.schema_id not in schemas:
                    problems.append(f"channel {rec.topic!r} uses schema {rec.schema_id} before it is defined")
                channels[rec.id] = rec
            elif isinstance(rec, Chunk):
                inner = breakup_chunk(rec, validate_crc=True)
                msgs = [m for m in inner if isinstance(m, Message)]
                for m in inner:
                    if isinstance(m, Schema):
                        schemas.add(m.id)
                    elif isinstance(m, Channel):
                        channels[m.id] = m
                if msgs:
                    lo, hi = min(m.log_time for m in msgs), max(m.log_time for m in msgs)
                    if (lo, hi) != (rec.message_start_time, rec.message_end_time):
                        problems.append(f"chunk says {rec.message_start_time}-{rec.message_end_time} ns, "
                                        f"its messages {lo}-{hi} ns")
                # offsets of the messages inside the uncompressed chunk, for the message indexes
                offs, pos = {}, 0
                for m in inner:
                    size = _record_size(m)
                    if isinstance(m, Message):
                        offs[(m.channel_id, pos)] = m.log_time
                    pos += size
                last_chunk = offs
                for m in msgs:
                    _message(m, channels, problems, counts)
                    if m.log_time < latest:
                        out_of_order += 1
                    latest = max(latest, m.log_time)
                    t_min = m.log_time if t_min is None else min(t_min, m.log_time)
                    t_max = m.log_time if t_max is None else max(t_max, m.log_time)
            elif isinstance(rec, MessageIndex):
                if last_chunk is not None:
                    for log_time, off in rec.records:
                        if last_chunk.get((rec.channel_id, off)) != log_time:
                            problems.append(f"message index of channel {rec.channel_id}: no message at offset "
                                            f"{off} with log time {log_time}")
                            break
            elif isinstance(rec, Message):
                _message(rec, channels, problems, counts)
                if rec.log_time < latest:
                    out_of_order += 1
                latest = max(latest, rec.log_time)
                t_min = rec.log_time if t_min is None else min(t_min, rec.log_time)
                t_max = rec.log_time if t_max is None else max(t_max, rec.log_time)
            elif isinstance(rec, Statistics):
                stats = rec
            elif isinstance(rec, ChunkIndex):
                chunk_indexes.append(rec)
    if out_of_order:
        problems.append(f"{out_of_order} message(s) with a log time less than the latest log time before them")
    if stats is not None:
        if stats.message_count != sum(counts.values()):
            problems.append(f"statistics: {stats.message_count} messages, the file has {sum(counts.values())}")
        for cid, n in stats.channel_message_counts.items():
            if counts.get(cid, 0) != n:
                problems.append(f"statistics: channel {cid} has {n} messages, the file {counts.get(cid, 0)}")
        if counts and (stats.message_start_time, stats.message_end_time) != (t_min, t_max):
            problems.append("statistics: message time range does not match the messages")
    starts = [c.message_start_time for c in chunk_indexes]
    if starts != sorted(starts):
        problems.append("chunk indexes are not in time order")
    topics = {channels[c].topic: n for c, n in counts.items() if c in channels}
    return problems, {"messages": topics, "t_min_ns": t_min, "t_max_ns": t_max}


def _message(m, channels, problems, counts):
    if m.channel_id not in channels:
        problems.append(f"message on channel {m.channel_id} before the channel is defined")
    counts[m.channel_id] = counts.get(m.channel_id, 0) + 1


def _record_size(rec) -> int:
    from mcap.data_stream import RecordBuilder

    b = RecordBuilder()
    rec.write(b)
    return len(b.end())
