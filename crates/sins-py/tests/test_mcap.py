"""read_mcap and read_mcap_metadata on files the CLI writes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import sinsrot
from sinsrot import Scenario

from support import run_cli

# crates/sins-mcap/src/channels.rs TOPICS
TOPICS = [
    "/errors",
    "/truth/fix",
    "/nav/fix",
    "/truth/pose",
    "/nav/pose",
    "/turntable",
    "/imu",
    "/tf",
]


@pytest.fixture(scope="module")
def land_mcap(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_land")
    run_cli(cli, ["run", "land", "--set", "duration_s=30", "--out", str(out), "--force"], out)
    return out / "land.mcap"


def test_every_topic_and_field(land_mcap):
    m = sinsrot.read_mcap(land_mcap)
    assert sorted(m) == sorted(TOPICS)
    n = 1 + 30 * 10  # t = 0 and 10 Hz for 30 s
    # The fixes and /tf are once a second, at t = 0, 1, ..., 30 s (docs/mcap.md).
    once_a_second = {"/truth/fix", "/nav/fix", "/tf"}
    for topic, fields in m.items():
        t = fields["log_time_s"]
        assert list(fields)[0] == "log_time_s"
        want = 31 if topic in once_a_second else n
        assert t.shape == (want,) and t.dtype == np.float64, topic
        assert t[0] == 0.0 and t[-1] == 30.0 and np.all(np.diff(t) > 0), topic
        if topic == "/tf":
            continue  # its timestamps are in each transform: below
        # Every message's timestamp is its log time.
        sec, nsec = fields["timestamp.sec"], fields["timestamp.nsec"]
        assert sec.dtype == np.int64 and nsec.dtype == np.int64
        np.testing.assert_allclose(sec + nsec * 1e-9, t, rtol=0, atol=1e-9)
    # /tf: one foxglove.FrameTransforms a second, the table's chain under the truth's body.
    tf = m["/tf"]
    assert list(tf) == ["log_time_s", "transforms"]
    assert tf["transforms"].shape == (31,) and tf["transforms"].dtype == object
    for row, t in zip(tf["transforms"], tf["log_time_s"]):
        assert [(x["parent_frame_id"], x["child_frame_id"]) for x in row] == [
            ("truth_body", "table_fixed"),
            ("table_fixed", "table_rotating"),
            ("table_rotating", "imu"),
        ]
        for x in row:
            assert x["timestamp"]["sec"] + x["timestamp"]["nsec"] * 1e-9 == pytest.approx(t)
            q = [x["rotation"][k] for k in "xyzw"]
            assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-14)
    fix = m["/truth/fix"]
    assert fix["latitude"][0] == 20.0 and fix["longitude"][0] == 110.0
    assert fix["frame_id"].dtype == object and set(fix["frame_id"]) == {"wgs84"}
    # The all-zero covariance is left out (empty, type UNKNOWN), as Foxglove's schema allows.
    assert "position_covariance" not in fix
    assert set(fix["position_covariance_type"]) == {0}
    # Land motion: 10 m/s due north (ENU velocity in m/s).
    np.testing.assert_allclose(fix["velocity.y"], 10.0, rtol=1e-12)
    pose = m["/truth/pose"]
    for k in (
        "translation.x",
        "translation.y",
        "translation.z",
        "rotation.x",
        "rotation.y",
        "rotation.z",
        "rotation.w",
    ):
        assert pose[k].shape == (n,), k
    np.testing.assert_allclose(pose["translation.y"][-1], 300.0, rtol=1e-3)  # 30 s × 10 m/s
    assert set(pose["child_frame_id"]) == {"truth_body"}
    assert m["/imu"]["delta_theta_rad"].shape == (n, 3)
    assert m["/imu"]["delta_v_mps"].shape == (n, 3)
    assert "heading_err_deg" in m["/errors"]
    np.testing.assert_allclose(
        m["/turntable"]["angle_deg"], 6.0 * m["/turntable"]["log_time_s"], rtol=1e-12, atol=1e-9
    )


def test_metadata_gives_back_the_scenario(land_mcap):
    meta = sinsrot.read_mcap_metadata(land_mcap)
    assert set(meta) == {"scenario", "sinsrot"}
    assert meta["scenario"]["name"] == "land"
    assert meta["sinsrot"]["imu_full_rate"] == "false"
    s = Scenario.from_toml(meta["scenario"]["toml"])
    assert s.to_toml() == Scenario.shipped("land").with_overrides({"duration_s": 30}).to_toml()


def test_not_an_mcap_file(tmp_path):
    p = tmp_path / "x.mcap"
    p.write_bytes(b"not an mcap file at all")
    with pytest.raises(ValueError, match="not a complete MCAP file"):
        sinsrot.read_mcap(p)
    with pytest.raises(OSError):
        sinsrot.read_mcap(tmp_path / "missing.mcap")


def test_some_topics_read_as_in_the_whole_file(land_mcap):
    whole = sinsrot.read_mcap(land_mcap)
    assert list(whole) == TOPICS
    some = sinsrot.read_mcap(land_mcap, topics=["/tf", "/errors"])
    # In the file's order, whatever the order asked.
    assert list(some) == ["/errors", "/tf"]
    for t in some:
        assert list(some[t]) == list(whole[t])
        for k, col in some[t].items():
            if col.dtype == object:
                assert list(col) == list(whole[t][k]), (t, k)
            else:
                np.testing.assert_array_equal(col, whole[t][k], err_msg=f"{t} {k}")
    assert sinsrot.read_mcap(land_mcap, topics=[]) == {}


def test_a_topic_the_file_lacks_is_refused_naming_it_and_the_topics_it_has(land_mcap):
    with pytest.raises(ValueError, match=r"topics: .* has no topic `/erors`; it has /errors, "):
        sinsrot.read_mcap(land_mcap, topics=["/erors"])
    with pytest.raises(TypeError, match="topics: expected a list"):
        sinsrot.read_mcap(land_mcap, topics="/errors")


def encodings(path):
    """{topic: (schema encoding, message encoding)} of a file, read with the mcap package."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    return {
        c.topic: (summary.schemas[c.schema_id].encoding, c.message_encoding)
        for c in summary.channels.values()
    }


OLD_LOGS = Path(__file__).resolve().parents[3] / "tests" / "data" / "mcap"


def test_the_previous_versions_logs_still_read_alike():
    """The logs of one 5 s run written by the version before the .proto files, protobuf and
    JSON (``tests/data/mcap/``), read back as the same arrays: the same topics, fields in the
    same order, dtypes and every double's bits."""
    pb = sinsrot.read_mcap(OLD_LOGS / "v0.1.0-protobuf.mcap")
    js = sinsrot.read_mcap(OLD_LOGS / "v0.1.0-json.mcap")
    assert set(encodings(OLD_LOGS / "v0.1.0-json.mcap").values()) == {("jsonschema", "json")}
    assert list(pb) == list(js)
    for topic in pb:
        assert list(pb[topic]) == list(js[topic]), topic
        for k, a in pb[topic].items():
            b = js[topic][k]
            assert a.dtype == b.dtype and a.shape == b.shape, f"{topic} {k}"
            if a.dtype == object:
                assert list(a) == list(b), f"{topic} {k}"
            else:
                assert a.tobytes() == b.tobytes(), f"{topic} {k}"


def test_the_json_encoding_is_refused_naming_the_flag(cli, tmp_path):
    """--mcap-encoding json is retired: exit 2, one line naming the flag, the value and why."""
    out = tmp_path / "js"
    args = ["run", "land", "--set", "duration_s=5", "--out", str(out), "--mcap-encoding", "json"]
    _, err = run_cli(cli, args, tmp_path, expect=2)
    assert "--mcap-encoding json" in err and ".proto" in err
    assert not out.exists()


def test_a_protobuf_log_decodes_with_googles_protobuf(land_mcap):
    """An independent decoder, the one Python's MCAP tooling uses (mcap-protobuf-support over
    Google's protobuf runtime), reads every message through the file's descriptor sets and
    gets the values read_mcap gives."""
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    m = sinsrot.read_mcap(land_mcap)
    got = {t: [] for t in m}
    with open(land_mcap, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, _, proto in reader.iter_decoded_messages(log_time_order=True):
            assert type(proto).DESCRIPTOR.full_name == schema.name
            got[channel.topic].append(proto)
    errors = got["/errors"]
    assert len(errors) == len(m["/errors"]["log_time_s"])
    np.testing.assert_array_equal(
        [e.heading_err_deg for e in errors], m["/errors"]["heading_err_deg"]
    )
    np.testing.assert_array_equal(
        [e.timestamp.nanos for e in errors], m["/errors"]["timestamp.nsec"]
    )
    fixes = got["/nav/fix"]
    np.testing.assert_array_equal([f.latitude for f in fixes], m["/nav/fix"]["latitude"])
    np.testing.assert_array_equal([f.velocity.y for f in fixes], m["/nav/fix"]["velocity.y"])
    assert {f.frame_id for f in fixes} == {"wgs84"}
    poses = got["/truth/pose"]
    np.testing.assert_array_equal([p.rotation.w for p in poses], m["/truth/pose"]["rotation.w"])
    imu = got["/imu"]
    np.testing.assert_array_equal([list(i.delta_v_mps) for i in imu], m["/imu"]["delta_v_mps"])
