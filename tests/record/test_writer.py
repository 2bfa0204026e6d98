"""Recorder -> MCAP -> read_log round trips, and the file checked with mcap's own readers."""

import json
import shutil

import numpy as np
import pytest
import zstandard
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from mcap.reader import make_reader
from mcap.records import Chunk, MessageIndex
from mcap.stream_reader import StreamReader

from rotormj.record import (
    LogData,
    Recorder,
    RecordError,
    list_channels,
    read_log,
    recover,
)
from rotormj.record.schema import message_class_from_schema, proto_safe_name

NAMES = ["speed_rpm", "speed_rad_s", "spin_angle_rad", "impeller.y", "impeller.z", "ib.force_y"]


def bits(a):
    return np.asarray(a, np.float64).view(np.uint64)


def write(path, t, v, names=NAMES, **kw):
    with Recorder(path, names, **kw) as rec:
        for lo in range(0, len(t), 700):
            rec.write_block(t[lo : lo + 700], v[lo : lo + 700])
    return path


def sample_data(n=5_000, nf=len(NAMES), seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 10_000.0
    return t, rng.standard_normal((n, nf))


# -- round trip --------------------------------------------------------------------------------
finite_or_not = st.floats(allow_nan=True, allow_infinity=True, width=64)


@st.composite
def blocks(draw):
    nf = draw(st.integers(1, 12))
    names = draw(
        st.lists(
            st.text("abcxyz._0123", min_size=1, max_size=6), min_size=nf, max_size=nf,
            unique_by=proto_safe_name,
        )
    )
    sizes = draw(st.lists(st.integers(0, 400), min_size=1, max_size=5))
    n = sum(sizes)
    dt = draw(st.lists(st.floats(0, 0.3), min_size=n, max_size=n))
    t = np.cumsum(np.asarray(dt, float)) if n else np.empty(0)
    v = draw(hnp.arrays(np.float64, (n, nf), elements=finite_or_not))
    return names, sizes, t, v


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=blocks(), batched=st.booleans(), batch_size=st.integers(1, 300))
def test_round_trip_bit_for_bit(tmp_path, data, batched, batch_size):
    names, sizes, t, v = data
    path = tmp_path / "rt.mcap"
    md = {"case": {"name": "pump", "ü": "ß"}, "solver": {"dt_s": "1e-4"}}
    att = {"case.toml": b"[rotor]\n", "blob.bin": bytes(range(256))}
    with Recorder(path, names, metadata=md, attachments=att, batched=batched,
                  batch_size=batch_size, chunk_size=20_000, flush_interval_s=0.5) as rec:
        lo = 0
        for s in sizes:
            rec.write_block(t[lo : lo + s], v[lo : lo + s])
            lo += s
    for source in (["auto", "per_sample"] if batched else ["auto"]):
        log = read_log(path, source=source)
        assert list(log.fields) == names
        np.testing.assert_array_equal(bits(log.t_s), bits(t))
        for j, name in enumerate(names):
            np.testing.assert_array_equal(bits(log[name]), bits(v[:, j]))
        # plus the recorder's own record of when the run was made
        assert dict(log.metadata) == {**md, "recording": log.metadata["recording"]}
        assert log.attachments == att


def test_arrays_are_read_only_and_logdata_validates(tmp_path):
    t, v = sample_data(100)
    log = read_log(write(tmp_path / "a.mcap", t, v))
    assert isinstance(log, LogData)
    with pytest.raises(ValueError):
        log.t_s[0] = 1.0
    with pytest.raises(ValueError):
        log["impeller.y"][0] = 1.0
    with pytest.raises(RecordError, match="no signal 'nope'"):
        log["nope"]
    with pytest.raises(RecordError, match="shape"):
        LogData(t_s=np.zeros(3), fields={"a": np.zeros(2)})


def test_events_and_errors(tmp_path):
    path = tmp_path / "ev.mcap"
    t, v = sample_data(3_000)
    with Recorder(path, NAMES) as rec:
        rec.write_block(t, v)
        for k in range(5):
            rec.write_event(0.05 * k + 1e-5 / 3, "keyphasor", {"revolution": k, "speed_rpm": 1.5 * k})
        rec.write_event(0.2, "trip", {"reason": "vibration"})
        rec.write_error(0.25, "bearing ib overload", level="WARNING")
        rec.write_error(0.26, "diverged")
    log = read_log(path)
    np.testing.assert_array_equal(log.keyphasor_t_s, 0.05 * np.arange(5) + 1e-5 / 3)
    assert log.events["keyphasor"][3].fields == {"revolution": 3, "speed_rpm": 4.5}
    assert log.events["trip"][0].fields["reason"] == "vibration"
    assert [(e.level, e.message) for e in log.errors] == [
        ("WARNING", "bearing ib overload"), ("ERROR", "diverged")]
    assert log.errors[1].t_s == pytest.approx(0.26, abs=1e-9)
    topics = {c.topic: c for c in list_channels(path)}
    assert set(topics) == {"/rotor/state", "/rotor/state_batch", "/rotor/keyphasor",
                           "/rotor/trip", "/rotor/log"}
    assert topics["/rotor/state"].message_count == 3_000
    assert topics["/rotor/log"].schema_name == "foxglove.Log"
    assert json.loads(topics["/rotor/state"].metadata["rotormj.fields"]) == NAMES
    with pytest.raises(RecordError, match="reserved"):
        Recorder(tmp_path / "x.mcap", NAMES).write_event(0.0, "k", {"t_s": 1})


def test_exception_in_with_block_still_finishes(tmp_path):
    path = tmp_path / "exc.mcap"
    t, v = sample_data(1_000)
    with pytest.raises(ZeroDivisionError):
        with Recorder(path, NAMES) as rec:
            rec.write_block(t, v)
            1 / 0
    log = read_log(path)
    assert log.n_samples == 1_000
    assert "ZeroDivisionError" in log.errors[-1].message


# -- the file, seen by mcap and google.protobuf -------------------------------------------------
def test_mcap_reader_and_protobuf_agree(tmp_path):
    t, v = sample_data(2_000, nf=40)
    names = [f"n{j}.y" for j in range(40)]  # field numbers up to 41: two-byte keys from 16
    path = write(tmp_path / "pb.mcap", t, v, names=names, batch_size=300, chunk_size=100_000)
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        # blocks of 700 samples, batches of at most 300: 3 + 3 + 2 batch messages
        assert summary.statistics.channel_message_counts == {1: 2_000, 2: 8}
        rows, batches = [], []
        for schema, channel, msg in reader.iter_messages():
            cls = message_class_from_schema(schema.data, schema.name)
            m = cls.FromString(msg.data)
            if channel.topic == "/rotor/state":
                rows.append([m.t_s] + [getattr(m, f"n{j}_y") for j in range(40)])
                assert msg.log_time == msg.publish_time == round(m.t_s * 1e9)
            else:
                batches.append(np.array([m.t_s] + [list(getattr(m, f"n{j}_y")) for j in range(40)]))
    rows = np.array(rows)
    np.testing.assert_array_equal(rows[:, 0], t)
    np.testing.assert_array_equal(rows[:, 1:], v)
    np.testing.assert_array_equal(np.concatenate(batches, axis=1).T, np.column_stack([t, v]))


def test_message_indexes_point_at_their_messages(tmp_path):
    t, v = sample_data(3_000)
    path = write(tmp_path / "idx.mcap", t, v, chunk_size=50_000)
    n_checked = 0
    with open(path, "rb") as f:
        chunk = None
        for rec in StreamReader(f, emit_chunks=True, validate_crcs=True).records:
            if isinstance(rec, Chunk):
                chunk = rec
                raw = zstandard.ZstdDecompressor().decompress(
                    chunk.data, max_output_size=chunk.uncompressed_size
                )
            elif isinstance(rec, MessageIndex):
                for log_time, offset in rec.records:
                    assert raw[offset] == 0x05
                    ch = int.from_bytes(raw[offset + 9 : offset + 11], "little")
                    lt = int.from_bytes(raw[offset + 15 : offset + 23], "little")
                    assert (ch, lt) == (rec.channel_id, log_time)
                    assert chunk.message_start_time <= lt <= chunk.message_end_time
                    n_checked += 1
    # every per-sample message, and the batches (blocks of 700 = 500 + 200; 4 blocks + 200)
    assert n_checked == 3_000 + 4 * 2 + 1


def test_chunks_close_at_flush_interval_boundaries(tmp_path):
    """With a huge chunk size, chunks end exactly where t crosses k * flush_interval_s, and
    after the first block (flushed at once so that a run killed early leaves samples)."""
    path = tmp_path / "fl.mcap"
    t = np.arange(25_000) / 10_000.0  # 2.5 s
    v = np.zeros((len(t), 2))
    with Recorder(path, ["a", "b"], chunk_size=1 << 30, flush_interval_s=1.0, flush_wall_s=None) as rec:
        for lo in range(0, len(t), 3_333):
            rec.write_block(t[lo : lo + 3_333], v[lo : lo + 3_333])
            # Everything before the last boundary is on disk already: a copy recovers it.
            snap = tmp_path / "snap.mcap"
            shutil.copy(path, snap)
            report = recover(snap, tmp_path / "snap_fixed.mcap")
            t_last = t[min(lo + 3_333, len(t)) - 1]
            assert report.samples == max(3_333, int(np.sum(t < np.floor(t_last))))
    with open(path, "rb") as f:
        chunks = make_reader(f).get_summary().chunk_indexes
    # per-sample channel 1 and batched channel 2 have chunks of their own, closed together
    for channel_id in (1, 2):
        ranges = [
            (c.message_start_time / 1e9, c.message_end_time / 1e9)
            for c in chunks
            if channel_id in c.message_index_offsets
        ]
        assert [(np.floor(a), np.floor(b)) for a, b in ranges] == [(0, 0), (0, 0), (1, 1), (2, 2)]
        if channel_id == 1:
            assert ranges == [(0.0, 0.3332), (0.3333, 0.9999), (1.0, 1.9999), (2.0, 2.4999)]
        else:  # batches are logged at the end of their per-sample chunk: the file stays in time order
            assert ranges == [(0.3332, 0.3332), (0.9999, 0.9999), (1.9999, 1.9999), (2.4999, 2.4999)]


def test_recover_of_a_complete_file_keeps_everything(tmp_path):
    t, v = sample_data(2_000)
    path = write(tmp_path / "ok.mcap", t, v, metadata={"m": {"k": "v"}}, attachments={"a.txt": b"hi"})
    report = recover(path, tmp_path / "copy.mcap")
    assert not report.truncated and report.samples == 2_000
    a, b = read_log(path), read_log(tmp_path / "copy.mcap")
    np.testing.assert_array_equal(a.t_s, b.t_s)
    assert a.metadata == b.metadata and a.attachments == b.attachments
    with pytest.raises(RecordError, match="not an MCAP file"):
        (tmp_path / "junk").write_bytes(b"nope")
        recover(tmp_path / "junk", tmp_path / "j2.mcap")


# -- validation --------------------------------------------------------------------------------
def test_bad_input_is_reported(tmp_path):
    with pytest.raises(RecordError, match="'a_b'.*clashes with 'a.b'"):
        Recorder(tmp_path / "x.mcap", ["a.b", "a_b"])
    with pytest.raises(RecordError, match="reserved for the time"):
        Recorder(tmp_path / "x.mcap", ["t.s"])
    with Recorder(tmp_path / "x.mcap", ["a", "b"]) as rec:
        with pytest.raises(RecordError, match=r"values shape \(3, 3\)"):
            rec.write_block(np.zeros(3), np.zeros((3, 3)))
        rec.write_block([0.0, 1.0], np.zeros((2, 2)))
        with pytest.raises(RecordError, match="non-decreasing"):
            rec.write_block([0.5], np.zeros((1, 2)))
        with pytest.raises(RecordError, match="finite"):
            rec.write_block([np.nan], np.zeros((1, 2)))
    with pytest.raises(RecordError, match="already finished"):
        rec.write_block([2.0], np.zeros((1, 2)))
    with pytest.raises(RecordError, match="recover"):
        (tmp_path / "trunc.mcap").write_bytes((tmp_path / "x.mcap").read_bytes()[:200])
        read_log(tmp_path / "trunc.mcap")
