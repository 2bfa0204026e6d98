"""Damaged MCAP data: verifying chunks, describing what was lost.

A chunk record carries the CRC-32 of its uncompressed records; `open_chunk` decompresses a
chunk (with the size bounded by the header, so that a corrupted size cannot exhaust memory) and
verifies that CRC, so a flipped bit anywhere in the compressed bytes or the header's size/CRC
fields is detected before a single value of the chunk is used.  Records outside chunks that
rotormj reads (schemas, channels, metadata, message indexes) carry no CRC; the readers check
them for consistency instead (opcodes, lengths, channel ids at the indexed offsets).
"""

from __future__ import annotations

import math
import struct
import zlib
from dataclasses import dataclass

import numpy as np
import zstandard

from .schema import RecordError

__all__ = ["BadChunk", "ChunkDamage", "open_chunk", "sample_gaps", "format_bad", "format_gaps"]

_CHUNK_HEAD = struct.Struct("<BQQQQII")  # opcode, length, start, end, uncompressed size, crc, clen
#: Largest uncompressed chunk accepted, bytes (rotormj writes ~1 MiB chunks; mcap's default is 4 MiB).
MAX_CHUNK_BYTES = 1 << 30


class ChunkDamage(RecordError):
    """A chunk that fails its checks (raised by `open_chunk`; the readers turn it into a
    `BadChunk` that names the chunk)."""


@dataclass(frozen=True)
class BadChunk:
    """A damaged part of a log that was skipped (or refused).

    Attributes
    ----------
    offset : int
        Byte offset of the damaged record (or byte range) in the file.
    length : int
        Its length, bytes (``0`` if unknown).
    t_start_s, t_end_s : float
        Time range the chunk header declares, s (``nan`` if the header itself is not credible).
    reason : str
        What is wrong (``"CRC mismatch"``, ``"zstd: ..."``, ``"unparseable bytes"``, ...).
    """

    offset: int
    length: int
    t_start_s: float
    t_end_s: float
    reason: str

    def describe(self) -> str:
        where = f"bytes {self.offset}-{self.offset + self.length}" if self.length else f"byte {self.offset}"
        when = (f", t = {self.t_start_s:.6g}-{self.t_end_s:.6g} s"
                if math.isfinite(self.t_start_s) and math.isfinite(self.t_end_s) else "")
        return f"chunk at {where}{when}: {self.reason}"

    def to_dict(self) -> dict:
        return {"offset": self.offset, "length": self.length,
                "t_start_s": self.t_start_s if math.isfinite(self.t_start_s) else None,
                "t_end_s": self.t_end_s if math.isfinite(self.t_end_s) else None, "reason": self.reason}


def chunk_times(raw: bytes) -> tuple[float, float]:
    """Start and end times (s) a chunk header declares, ``nan`` if not credible."""
    if len(raw) < _CHUNK_HEAD.size:
        return math.nan, math.nan
    _, _, t0, t1, *_ = _CHUNK_HEAD.unpack_from(raw, 0)
    if t0 > t1 or t1 >= 2**63:
        return math.nan, math.nan
    return t0 / 1e9, t1 / 1e9


def open_chunk(raw: bytes, dctx: zstandard.ZstdDecompressor | None = None) -> bytes:
    """The verified, uncompressed records of one chunk record.

    Parameters
    ----------
    raw : bytes
        The whole chunk record, from its opcode byte.
    dctx : zstandard.ZstdDecompressor, optional
        A decompressor to reuse.

    Returns
    -------
    bytes
        The records inside the chunk.

    Raises
    ------
    ChunkDamage
        On a wrong opcode or length, an unknown compression, a decompression error, a size or a
        CRC mismatch (the message says which).
    """
    if len(raw) < _CHUNK_HEAD.size:
        raise ChunkDamage(f"{len(raw)} bytes: too short for a chunk header")
    op, length, _t0, _t1, usize, crc, clen = _CHUNK_HEAD.unpack_from(raw, 0)
    if op != 0x06:
        raise ChunkDamage(f"opcode 0x{op:02x} where a chunk (0x06) was expected")
    if 9 + length != len(raw):
        raise ChunkDamage(f"record length {length} does not match the indexed length {len(raw) - 9}")
    pos = _CHUNK_HEAD.size
    if clen > 16 or pos + clen + 8 > len(raw):
        raise ChunkDamage(f"compression name of {clen} bytes")
    try:
        compression = raw[pos : pos + clen].decode("ascii")
    except UnicodeDecodeError:
        raise ChunkDamage("compression name is not ASCII") from None
    pos += clen
    (rlen,) = struct.unpack_from("<Q", raw, pos)
    pos += 8
    if pos + rlen != len(raw):
        raise ChunkDamage(f"records length {rlen} does not fit the chunk")
    if usize > MAX_CHUNK_BYTES:
        raise ChunkDamage(f"uncompressed size {usize} bytes is beyond {MAX_CHUNK_BYTES}")
    body = raw[pos:]
    if compression == "zstd":
        try:
            data = (dctx or zstandard.ZstdDecompressor()).decompress(body, max_output_size=usize)
        except zstandard.ZstdError as exc:
            raise ChunkDamage(f"zstd: {exc}") from None
    elif compression == "lz4":
        try:
            import lz4.frame  # optional: only for files written by other tools
        except ImportError:
            raise ChunkDamage("lz4 chunk and the lz4 package is not installed") from None
        try:
            data = lz4.frame.decompress(body)
        except RuntimeError as exc:
            raise ChunkDamage(f"lz4: {exc}") from None
    elif compression == "":
        data = bytes(body)
    else:
        raise ChunkDamage(f"unknown compression {compression!r}")
    if len(data) != usize:
        raise ChunkDamage(f"{len(data)} bytes uncompressed, the header says {usize}")
    if crc != 0 and zlib.crc32(data) != crc:
        raise ChunkDamage(f"CRC mismatch (stored 0x{crc:08x}, computed 0x{zlib.crc32(data):08x})")
    return data


def sample_gaps(t_s: np.ndarray, factor: float = 1.5) -> list[tuple[float, float]]:
    """Time ranges with no sample inside a record of (nearly) uniform rate.

    Parameters
    ----------
    t_s : ndarray, shape (n,)
        Sample times, s, increasing.
    factor : float
        A step longer than ``factor`` times the median step is a gap.

    Returns
    -------
    list of (float, float)
        ``(last sample before, first sample after)`` of each gap, s; the lost samples lie
        strictly between.
    """
    t = np.asarray(t_s, float)
    if t.size < 3:
        return []
    dt = np.diff(t)
    pos = dt[dt > 0]
    if pos.size == 0:
        return []
    step = float(np.median(pos))
    k = np.flatnonzero(dt > factor * step)
    return [(float(t[i]), float(t[i + 1])) for i in k]


def format_bad(bad, limit: int = 5) -> str:
    """A one-line list of damaged chunks (the first ``limit``)."""
    bad = list(bad)
    s = "; ".join(b.describe() for b in bad[:limit])
    if len(bad) > limit:
        s += f"; and {len(bad) - limit} more"
    return s


def format_gaps(gaps, limit: int = 8) -> str:
    """``"2.5-3.5 s, 7-8 s"`` for a list of (start, end) time ranges."""
    gaps = list(gaps)
    s = ", ".join(f"{a:.6g}-{b:.6g} s" for a, b in gaps[:limit])
    if len(gaps) > limit:
        s += f" and {len(gaps) - limit} more"
    return s


#: Metadata key holding the CRC-32 of a metadata record's name and other entries (MCAP metadata
#: records carry no CRC of their own; rotormj adds this one, and the reader checks it if present).
METADATA_CRC_KEY = "rotormj.crc32"


def metadata_crc(name: str, entries) -> str:
    """CRC-32 (8 hex digits) of a metadata record's name and entries, the CRC key left out."""
    items = sorted((str(k), str(v)) for k, v in dict(entries).items() if k != METADATA_CRC_KEY)
    import json

    return f"{zlib.crc32(json.dumps([name, items]).encode()):08x}"
