"""The log's `.proto` files are enough to decode it: classes generated from them by Google's
protobuf compiler (grpcio-tools), not by prost, read every message of a fresh log and give
the topics, schema names, fields and values that ``sinsrot.read_mcap`` gives."""

from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

import sinsrot

from support import run_cli

PROTO = Path(__file__).resolve().parents[2] / "sins-mcap" / "proto"


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """The Python classes of every `.proto` file, generated into a temporary package path."""
    grpc_tools = pytest.importorskip("grpc_tools")
    from grpc_tools import protoc

    out = tmp_path_factory.mktemp("generated")
    well_known = Path(grpc_tools.__file__).parent / "_proto"
    files = sorted(str(p.relative_to(PROTO)) for p in PROTO.rglob("*.proto"))
    code = protoc.main(["protoc", f"-I{PROTO}", f"-I{well_known}", f"--python_out={out}", *files])
    assert code == 0, files
    sys.path.insert(0, str(out))
    try:
        classes = {
            name: getattr(importlib.import_module(f"foxglove.{name}_pb2"), name)
            for name in ["LocationFix", "FrameTransform", "FrameTransforms"]
        }
        # The package `sinsrot` is this project's Python package: its generated modules
        # (which import only the timestamp) are loaded by path.
        for name in ["Errors", "Turntable", "ImuIncrements", "Analytic"]:
            path = out / "sinsrot" / f"{name}_pb2.py"
            spec = importlib.util.spec_from_file_location(f"sinsrot_proto_{name}_pb2", path)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            classes[name] = getattr(module, name)
        yield classes
    finally:
        sys.path.remove(str(out))


@pytest.fixture(scope="module")
def log(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("proto_log")
    args = ["run", "land", "--set", "duration_s=20", "--analytic", "--out", str(out), "--force"]
    run_cli(cli, args, out)
    return out / "land.mcap"


def _repeated(f):
    """Whether field descriptor `f` is repeated (protobuf 6 has `is_repeated`, older `label`)."""
    if hasattr(f, "is_repeated"):
        return f.is_repeated
    return f.label == f.LABEL_REPEATED


def flatten(msg, prefix=""):
    """{dotted field: value} of the fields a message has (set, or proto3 scalars)."""
    out = {}
    for f in msg.DESCRIPTOR.fields:
        v = getattr(msg, f.name)
        key = prefix + f.name
        if f.message_type is not None and not _repeated(f):
            if msg.HasField(f.name):
                if f.message_type.full_name == "google.protobuf.Timestamp":
                    out[key + ".sec"], out[key + ".nsec"] = v.seconds, v.nanos
                else:
                    out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def test_the_proto_files_decode_a_fresh_log_as_read_mcap_does(generated, log):
    from mcap.reader import make_reader

    m = sinsrot.read_mcap(log)
    decoded = {}
    with open(log, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(log_time_order=True):
            assert schema.encoding == "protobuf" and channel.message_encoding == "protobuf"
            cls = generated[schema.name.split(".")[1]]
            assert cls.DESCRIPTOR.full_name == schema.name
            decoded.setdefault(channel.topic, []).append(cls.FromString(message.data))
    assert sorted(decoded) == sorted(m)
    assert set(decoded) >= {"/errors", "/analytic", "/turntable", "/imu", "/tf", "/nav/fix"}
    for topic, msgs in decoded.items():
        if topic == "/tf":
            continue  # a list of messages: checked below
        cols = m[topic]
        rows = [flatten(x) for x in msgs]
        assert len(rows) == len(cols["log_time_s"]), topic
        for key in rows[0]:
            got = [r[key] for r in rows]
            if isinstance(got[0], str):
                assert list(cols[key]) == got, f"{topic} {key}"
            elif hasattr(got[0], "__len__"):
                if len(got[0]):
                    np.testing.assert_array_equal(np.array(got), cols[key], err_msg=topic + key)
                else:
                    assert key not in cols, f"{topic} {key}"  # an empty list: left out
            else:
                # Bit for bit: both decoders read the same doubles.
                want = np.asarray(cols[key])
                assert np.array_equal(np.array(got, dtype=want.dtype), want, equal_nan=True), (
                    f"{topic} {key}"
                )
    # Every quantity of /errors is a field of the .proto, in the order read_mcap gives them.
    fields = [f.name for f in generated["Errors"].DESCRIPTOR.fields]
    quantities = [
        k for k in m["/errors"] if k not in ("log_time_s", "timestamp.sec", "timestamp.nsec")
    ]
    assert fields == ["timestamp", *quantities]
    # /tf: every frame id the chain needs, in every message.
    tf = decoded["/tf"]
    want = [
        ("truth_body", "table_fixed"),
        ("table_fixed", "table_rotating"),
        ("table_rotating", "imu"),
    ]
    for x, row in zip(tf, m["/tf"]["transforms"]):
        assert [(t.parent_frame_id, t.child_frame_id) for t in x.transforms] == want
        assert [t.rotation.w for t in x.transforms] == [r["rotation"]["w"] for r in row]
