"""read_mcap and read_mcap_metadata on files the CLI writes."""

from __future__ import annotations

import numpy as np
import pytest

import sinsrot
from sinsrot import Scenario

from support import run_cli

# crates/sins-cli/src/mcap/channels.rs TOPICS
TOPICS = ["/errors", "/truth/fix", "/nav/fix", "/truth/pose", "/nav/pose", "/turntable", "/imu"]


@pytest.fixture(scope="module")
def land_mcap(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_land")
    run_cli(cli, ["run", "land", "--set", "duration_s=30", "--out", str(out), "--force"], out)
    return out / "land.mcap"


def test_every_topic_and_field(land_mcap):
    m = sinsrot.read_mcap(land_mcap)
    assert sorted(m) == sorted(TOPICS)
    n = 1 + 30 * 10  # t = 0 and 10 Hz for 30 s
    for topic, fields in m.items():
        t = fields["log_time_s"]
        assert list(fields)[0] == "log_time_s"
        assert t.shape == (n,) and t.dtype == np.float64, topic
        assert t[0] == 0.0 and t[-1] == 30.0 and np.all(np.diff(t) > 0), topic
        # Every message's timestamp is its log time.
        sec, nsec = fields["timestamp.sec"], fields["timestamp.nsec"]
        assert sec.dtype == np.int64 and nsec.dtype == np.int64
        np.testing.assert_allclose(sec + nsec * 1e-9, t, rtol=0, atol=1e-9)
    fix = m["/truth/fix"]
    assert fix["latitude"][0] == 20.0 and fix["longitude"][0] == 110.0
    assert fix["frame_id"].dtype == object and set(fix["frame_id"]) == {"wgs84"}
    assert fix["position_covariance"].shape == (n, 9)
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
