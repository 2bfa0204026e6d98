"""read_fields on JSON and protobuf topics written with the mcap library (not rotormj's recorder):
scalars, arrays per message, nested paths and stamps; the msgspec path against the standard json
module's, and the errors naming the request, the field and the message."""

import json

import numpy as np
import pytest
from mcap.writer import Writer

import rotormj.record.topics as topics
from rotormj.record.schema import RecordError
from rotormj.record.topics import FieldRequest, read_fields

N_MSG, BLOCK, RATE = 50, 8, 1000.0


def _write_json(path, messages, t_ns):
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        sid = w.register_schema("daq.Block", "jsonschema", b'{"type": "object"}')
        cid = w.register_channel("/daq/json", "json", sid)
        for t, m in zip(t_ns, messages):
            w.add_message(cid, log_time=int(t), data=m if isinstance(m, bytes) else json.dumps(m).encode(),
                          publish_time=int(t))
        w.finish()


def _blocks():
    rng = np.random.default_rng(5)
    start_ns = 2_000_000_000 + np.arange(N_MSG) * int(BLOCK / RATE * 1e9)
    values = rng.normal(size=(N_MSG, BLOCK))
    msgs = [{"hdr": {"stamp": {"sec": int(s // 10**9), "nsec": int(s % 10**9)}, "seq": i},
             "probe.a": values[i].tolist(), "scalar": float(values[i, 0]), "n": i, "label": "x"}
            for i, s in enumerate(start_ns)]
    return start_ns, values, msgs


@pytest.mark.parametrize("parser", ["msgspec", "json"])
def test_json_arrays_stamps_and_nested_paths(tmp_path, monkeypatch, parser):
    monkeypatch.setattr(topics, "JSON_PARSER", parser)
    start_ns, values, msgs = _blocks()
    path = tmp_path / "j.mcap"
    log_ns = start_ns + int((BLOCK - 1) / RATE * 1e9)  # logged at the block's last sample
    _write_json(path, msgs, log_ns)
    got = read_fields(path, [
        FieldRequest("by stamp", "/daq/json", "probe.a", RATE, "hdr.stamp"),
        FieldRequest("by log time", "/daq/json", "probe.a", RATE, block_time="last_sample"),
        FieldRequest("scalar", "/daq/json", "scalar"),
        FieldRequest("int", "/daq/json", "n", time_field="hdr.stamp"),
    ])
    t_ref = (start_ns[:, None] / 1e9 + np.arange(BLOCK) / RATE).ravel()
    for k in ("by stamp", "by log time"):
        np.testing.assert_array_equal(got[k].values, values.ravel())
        np.testing.assert_allclose(got[k].t_s, t_ref, rtol=0, atol=1e-12)
        assert got[k].per_message == BLOCK
    np.testing.assert_array_equal(got["scalar"].values, values[:, 0])
    np.testing.assert_array_equal(got["scalar"].t_s, log_ns / 1e9)
    np.testing.assert_array_equal(got["int"].values, np.arange(N_MSG))
    np.testing.assert_allclose(got["int"].t_s, start_ns / 1e9, rtol=0, atol=1e-12)


@pytest.mark.parametrize("parser", ["msgspec", "json"])
@pytest.mark.parametrize("change, request_, match", [
    ((7, "probe.a", "oops"), FieldRequest("probe 'P'", "/daq/json", "probe.a", RATE),
     r"probe 'P': field 'probe.a' in message 7 on /daq/json is \"oops\", expected a array as in message 0"),
    ((3, "probe.a", [1.0, 2.0]), FieldRequest("probe 'P'", "/daq/json", "probe.a", time_field="t"),
     r"probe 'P': time_field 't' missing in message 0 on /daq/json \(keys: hdr, probe.a, scalar, n, label\)"),
    ((0, "scalar", 1.0), FieldRequest("probe 'P'", "/daq/json", "label"),
     r"probe 'P': field 'label' in message 0 on /daq/json is \"x\", expected a number or an array of numbers"),
    ((0, "scalar", 1.0), FieldRequest("probe 'P'", "/daq/json", "hdr.stamp"),
     r"probe 'P': field 'hdr.stamp' in message 0 on /daq/json is .*expected a number or an array"),
])
def test_json_errors_name_the_request_field_and_message(tmp_path, monkeypatch, parser, change, request_, match):
    monkeypatch.setattr(topics, "JSON_PARSER", parser)
    start_ns, _, msgs = _blocks()
    i, key, v = change
    msgs[i][key] = v
    path = tmp_path / "j.mcap"
    _write_json(path, msgs, start_ns)
    with pytest.raises(RecordError, match=match):
        read_fields(path, [request_])


def test_protobuf_repeated_field_with_a_time_array(tmp_path):
    """rotormj's own batched channel read as arrays with their `t_s` times equals the per-sample
    channel read as scalars."""
    from rotormj.record import Recorder

    t = np.arange(3000) / 1000.0
    v = np.column_stack([np.sin(t), np.cos(3 * t)])
    path = tmp_path / "own.mcap"
    with Recorder(path, ["a", "b.y"], batch_size=128) as rec:
        rec.write_block(t, v)
    got = read_fields(path, [FieldRequest("arr", "/rotor/state_batch", "b_y", time_field="t_s"),
                             FieldRequest("one", "/rotor/state", "b_y")])
    assert got["arr"].per_message == 128 and got["one"].per_message == 1
    np.testing.assert_array_equal(got["arr"].values, v[:, 1])
    np.testing.assert_array_equal(got["arr"].values, got["one"].values)
    np.testing.assert_allclose(got["arr"].t_s, got["one"].t_s, rtol=0, atol=1e-12)
    # sin(t) as the time array: it turns back in the second block
    with pytest.raises(RecordError, match=r"'arr': the sample times of field 'b_y' on /rotor/state_batch do not "
                                          r"increase at message \d+ .*: the time arrays must increase"):
        read_fields(path, [FieldRequest("'arr'", "/rotor/state_batch", "b_y", time_field="a")])
