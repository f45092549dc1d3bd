"""sinsrot.run against the CLI's `sinsrot run`, the series, the GIL and Ctrl-C."""

from __future__ import annotations

import pickle
import shutil
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import sinsrot
from sinsrot import Scenario

from support import assert_same_row, load_json, run_cli

# The shipped static scenario: 50 Hz IMU, continuous 6 °/s rotation, start at 20°N 110°E.
DURATION_S = 120.0
IMU_HZ = 50.0
TABLE_RATE_DPS = 6.0

ERROR_COLUMNS = [
    "roll_err_deg",
    "pitch_err_deg",
    "heading_err_deg",
    "lat_err_deg",
    "lon_err_deg",
    "north_err_m",
    "east_err_m",
    "up_err_m",
    "horiz_err_m",
    "vel_east_err_mps",
    "vel_north_err_mps",
    "vel_up_err_mps",
]
STATE = [
    "lat_deg",
    "lon_deg",
    "height_m",
    "roll_deg",
    "pitch_deg",
    "heading_deg",
    "vel_east_mps",
    "vel_north_mps",
    "vel_up_mps",
]
COLUMNS = (
    ["time_s"]
    + ERROR_COLUMNS
    + [f"truth_{c}" for c in STATE]
    + [f"nav_{c}" for c in STATE]
    + ["table_angle_deg", "table_rate_dps", "encoder_deg"]
    + ["outer_angle_deg", "outer_rate_dps", "outer_encoder_deg"]
)


@pytest.fixture(scope="module")
def static_120(cli, tmp_path_factory):
    """`sinsrot run static --set duration_s=120` (CLI output dir) and the same run in Python."""
    out = tmp_path_factory.mktemp("cli_static")
    run_cli(cli, ["run", "static", "--set", "duration_s=120", "--out", str(out), "--force"], out)
    result = sinsrot.run(Scenario.shipped("static").with_overrides({"duration_s": 120}))
    return out, result


def test_summary_equals_cli_summary_json(static_120):
    out, result = static_120
    want = load_json(out / "summary.json")
    assert_same_row(result.summary, want)
    assert result.summary["motion"] == "static"
    assert result.summary["run_id"].startswith("static-")


def test_file_scenario_is_labelled_by_its_stem(cli, repo, tmp_path):
    path = tmp_path / "my_land.toml"
    shutil.copy(repo / "scenarios" / "land.toml", path)
    out = tmp_path / "out"
    run_cli(cli, ["run", str(path), "--set", "duration_s=60", "--out", str(out)], tmp_path)
    got = sinsrot.run(Scenario.from_file(path).with_overrides({"duration_s": 60})).summary
    assert_same_row(got, load_json(out / "summary.json"))
    assert got["motion"] == "my_land"
    assert got["run_id"].startswith("my_land-")


def test_toml_scenario_is_labelled_by_its_name(repo):
    text = (repo / "scenarios" / "static.toml").read_text(encoding="utf-8")
    s = Scenario.from_toml(text.replace('name = "static"', 'name = "bench_a"'))
    assert s.name == "bench_a" and s.label == "bench_a"
    r = sinsrot.run(s.with_overrides({"duration_s": 10}))
    assert r.summary["motion"] == "bench_a"
    assert r.summary["run_id"].startswith("bench_a-")
    # Renaming a from_toml scenario renames its label; a shipped one keeps its name.
    assert s.with_overrides({"name": "bench_b"}).label == "bench_b"
    assert Scenario.shipped("static").with_overrides({"name": "x"}).label == "static"


def test_series_shapes_and_units(static_120):
    _, r = static_120
    s = r.series
    assert list(s) == COLUMNS == sinsrot.series_columns()
    # sins_core::log_decimation: round(50 Hz / 10 Hz) = 5 intervals per sample; the
    # 6000 intervals give t = 0 plus 1200 samples, the last at the end.
    steps = int(DURATION_S * IMU_HZ)
    decim = 5
    n = 1 + steps // decim + (1 if steps % decim else 0)
    assert n == 1201 == len(r)
    for name, a in s.items():
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,), name
    t = s["time_s"]
    assert t[0] == 0.0 and t[-1] == DURATION_S
    np.testing.assert_allclose(np.diff(t), 0.1, rtol=1e-9)
    # The start: 20°N 110°E 500 m, level, heading north, at rest (degrees, not radians).
    assert s["truth_lat_deg"][0] == pytest.approx(20.0, abs=1e-12)
    assert s["truth_lon_deg"][0] == pytest.approx(110.0, abs=1e-12)
    assert s["truth_height_m"][0] == pytest.approx(500.0, abs=1e-9)
    assert np.all(s["truth_vel_north_mps"] == 0.0)
    # Continuous rotation at 6 °/s from 0: the true angle (unwrapped) is 6·t degrees.
    np.testing.assert_allclose(s["table_angle_deg"], TABLE_RATE_DPS * t, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(s["table_rate_dps"], TABLE_RATE_DPS, rtol=1e-12)
    # The last logged errors are the summary's final values, exactly.
    for c in ERROR_COLUMNS:
        assert s[c][-1] == r.summary[f"final_{c}"], c
        # The statistics see every IMU interval, the series every fifth.
        assert np.abs(s[c]).max() <= abs(r.summary[f"max_{c}"]), c


def test_series_equal_the_cli_mcap(static_120):
    """The CLI's MCAP holds the same samples: its JSON numbers round-trip exactly."""
    out, r = static_120
    m = sinsrot.read_mcap(out / "static.mcap")
    # Log times are whole nanoseconds of simulation time.
    np.testing.assert_allclose(m["/errors"]["log_time_s"], r.series["time_s"], rtol=0, atol=1e-9)
    for c in ERROR_COLUMNS:
        np.testing.assert_array_equal(m["/errors"][c], r.series[c], err_msg=c)
    # The fixes are logged once a second and at the last instant (docs/mcap.md): 0, 1, ...,
    # 120 s of the 10 Hz series, at the same instants and with the same values.
    t = np.asarray(r.series["time_s"])
    for who in ("truth", "nav"):
        fix = m[f"/{who}/fix"]
        kept = np.searchsorted(t, np.asarray(fix["log_time_s"]) - 1e-9)
        assert len(kept) == 121, who
        np.testing.assert_allclose(t[kept], fix["log_time_s"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(t[kept], np.arange(121.0), rtol=0, atol=1e-9)
        for field, column in [
            ("latitude", f"{who}_lat_deg"),
            ("longitude", f"{who}_lon_deg"),
            ("altitude", f"{who}_height_m"),
            ("velocity.y", f"{who}_vel_north_mps"),
        ]:
            np.testing.assert_array_equal(fix[field], np.asarray(r.series[column])[kept], field)
    tt = m["/turntable"]
    np.testing.assert_array_equal(tt["angle_deg"], r.series["table_angle_deg"])
    np.testing.assert_array_equal(tt["rate_dps"], r.series["table_rate_dps"])
    np.testing.assert_array_equal(tt["encoder_deg"], r.series["encoder_deg"])


@pytest.mark.parametrize("log_rate_hz, n", [(1.0, 121), (7.0, 859), (50.0, 6001), (1000.0, 6001)])
def test_log_rate(log_rate_hz, n):
    # round(50/7) = 7: 6000 // 7 = 857 samples after t = 0, plus the end (6000 % 7 = 1).
    r = sinsrot.run(
        Scenario.shipped("static").with_overrides({"duration_s": 120}), log_rate_hz=log_rate_hz
    )
    assert len(r) == n
    assert r.series["time_s"][-1] == 120.0


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_log_rate(bad):
    with pytest.raises(ValueError, match="log_rate_hz"):
        sinsrot.run(Scenario.shipped("static"), log_rate_hz=bad)


def test_run_limits_are_value_errors():
    s = Scenario.shipped("static").with_overrides({"duration_s": 2_592_000, "imu.rate_hz": 1000})
    with pytest.raises(ValueError, match="more than the limit of 1000000000 per run"):
        sinsrot.run(s)
    s = Scenario.shipped("static").with_overrides({"duration_s": 2_592_000})
    with pytest.raises(ValueError, match="lower log_rate_hz"):
        sinsrot.run(s, log_rate_hz=1.0)
    with pytest.raises(TypeError, match="Scenario"):
        sinsrot.run("static")


def test_to_pandas(static_120, monkeypatch):
    _, r = static_120
    pd = pytest.importorskip("pandas")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert df.index.name == "time_s" and len(df) == len(r)
    assert list(df.columns) == COLUMNS[1:]
    np.testing.assert_array_equal(df["heading_err_deg"].to_numpy(), r.series["heading_err_deg"])
    # Without pandas: an ImportError that says what to install.
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="pip install pandas"):
        r.to_pandas()


def test_scenario_value_semantics(repo):
    s = Scenario.shipped("air")
    assert s.name == "air" and s.duration_s == 3600.0 and s.imu_rate_hz == 50.0
    assert Scenario.from_toml(s.to_toml()).to_toml() == s.to_toml()
    assert pickle.loads(pickle.dumps(s)) == s
    assert pickle.loads(pickle.dumps(s)).label == "air"
    assert s == Scenario.shipped("air") and s != Scenario.shipped("land")
    assert len({s, Scenario.shipped("air")}) == 1
    assert repr(s) == "Scenario(name='air', label='air', duration_s=3600.0)"
    params = s.parameters()
    assert params["turntable.rate_dps"] == "6" and params["turntable.schedule"] == "continuous"
    assert Scenario.shipped_names() == ["static", "land", "air"]


def test_run_releases_the_gil():
    """A 1 h air run in one thread; another Python thread keeps running meanwhile."""
    air = Scenario.shipped("air")  # 1 h at 50 Hz: 180 000 IMU intervals
    span = {}

    def work():
        span["t0"] = time.perf_counter()
        span["result"] = sinsrot.run(air)
        span["t1"] = time.perf_counter()

    th = threading.Thread(target=work)
    ticks = []
    th.start()
    while th.is_alive():
        ticks.append(time.perf_counter())  # pure Python: needs the GIL for every tick
    th.join()
    t0, t1 = span["t0"], span["t1"]
    during = [t for t in ticks if t0 <= t <= t1]
    assert len(span["result"]) == 36001
    assert t1 - t0 > 0.02, "the run was too short to tell"
    # Holding the GIL would freeze this thread for the whole run: no tick inside it.
    assert len(during) > 1000, f"{len(during)} ticks in {t1 - t0:.3f} s"
    gaps = np.diff([t0, *during, t1])
    assert gaps.max() < 0.5 * (t1 - t0), f"longest stall {gaps.max():.3f} s of {t1 - t0:.3f} s"


INTERRUPTED = {
    "run": """
        s = sinsrot.Scenario.shipped("air").with_overrides({"duration_s": 2000000})
        print("started", flush=True)
        sinsrot.run(s, log_rate_hz=0.01)
    """,
    "predict": """
        s = sinsrot.Scenario.shipped("air").with_overrides({"duration_s": 2000000})
        print("started", flush=True)
        sinsrot.predict(s, log_rate_hz=0.01)
    """,
    "sweep": """
        print("started", flush=True)
        sinsrot.sweep(motion="air", gyro=[0.1, 0.2, 0.3], tilt=[1.2, 1.3, 1.5],
                      duration_s=2000000, yes=True)
    """,
}


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child is POSIX")
@pytest.mark.parametrize("what", sorted(INTERRUPTED))
def test_ctrl_c_interrupts(what):
    """SIGINT stops a long run, prediction or sweep quickly with KeyboardInterrupt."""
    code = "import sinsrot\n" + textwrap.dedent(INTERRUPTED[what]) + "print('finished')\n"
    p = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert p.stdout.readline().strip() == "started"
        time.sleep(0.5)
        t = time.perf_counter()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=20)
        took = time.perf_counter() - t
    finally:
        if p.poll() is None:
            p.kill()
    assert "KeyboardInterrupt" in err, err
    assert "finished" not in out
    assert p.returncode != 0
    assert took < 5.0, f"took {took:.1f} s to stop"
