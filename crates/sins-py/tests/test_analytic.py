"""sinsrot.predict, run(analytic=True) and sweep(analytic=True) against `--analytic` of the CLI."""

from __future__ import annotations

import json
import math
import threading
import time
import warnings

import numpy as np
import pytest

import sinsrot
from sinsrot import Scenario

from support import (
    assert_row_matches_csv,
    assert_same_row,
    assert_same_table,
    cli_error,
    load_csv,
    load_json,
    records,
    run_cli,
)

QUANTITIES = [
    ("roll", "deg"),
    ("pitch", "deg"),
    ("heading", "deg"),
    ("lat", "deg"),
    ("lon", "deg"),
    ("north", "m"),
    ("east", "m"),
    ("up", "m"),
    ("horiz", "m"),
    ("vel_east", "mps"),
    ("vel_north", "mps"),
    ("vel_up", "mps"),
]
MEANS = [f"{q}_err_{u}" for q, u in QUANTITIES]
SIGMAS = [f"{m}_sigma" for m in MEANS]
COLUMNS = ["time_s", *MEANS, *SIGMAS]
# Prediction.entries(): the 48 statistics of the mean, then final and largest 1σ.
N_PRED = 48 + 12 + 12


def static(duration_s: float = 120) -> Scenario:
    return Scenario.shipped("static").with_overrides({"duration_s": duration_s})


def assert_same_bits(a: np.ndarray, b: np.ndarray, what: str) -> None:
    """Equal arrays bit for bit (so 0.0 is not -0.0), NaN equal to NaN whatever its bits."""
    assert a.dtype == b.dtype == np.float64 and a.shape == b.shape, what
    nan = np.isnan(a)
    np.testing.assert_array_equal(nan, np.isnan(b), err_msg=what)
    np.testing.assert_array_equal(a[~nan].view(np.uint64), b[~nan].view(np.uint64), err_msg=what)


@pytest.fixture(scope="module")
def cli_static(cli, tmp_path_factory):
    """`sinsrot run static --set duration_s=120 --analytic` (its output directory)."""
    out = tmp_path_factory.mktemp("cli_static_analytic")
    run_cli(
        cli,
        ["run", "static", "--set", "duration_s=120", "--analytic", "--out", str(out), "--force"],
        out,
    )
    return out


def test_predict_equals_the_cli_analytic_channel(cli_static):
    p = sinsrot.predict(static())
    m = sinsrot.read_mcap(cli_static / "static.mcap")["/analytic"]
    # Log times are whole nanoseconds of simulation time; the timestamps are those of /errors.
    np.testing.assert_allclose(m["log_time_s"], p["time_s"], rtol=0, atol=1e-9)
    errors = sinsrot.read_mcap(cli_static / "static.mcap")["/errors"]
    np.testing.assert_array_equal(m["timestamp.sec"], errors["timestamp.sec"])
    np.testing.assert_array_equal(m["timestamp.nsec"], errors["timestamp.nsec"])
    for c in MEANS + SIGMAS:
        assert_same_bits(m[c], p[c], c)
    assert sorted(m) == sorted(["log_time_s", "timestamp.sec", "timestamp.nsec", *MEANS, *SIGMAS])


def test_predict_summary_is_the_cli_pred_columns(cli_static):
    want = load_json(cli_static / "summary.json")
    pred = {k: v for k, v in want.items() if k.startswith("pred_")}
    assert len(pred) == N_PRED
    assert_same_row(sinsrot.predict(static())["summary"], pred)


def test_run_analytic_equals_the_cli_summary_and_predict(cli_static):
    r = sinsrot.run(static(), analytic=True)
    assert_same_row(r.summary, load_json(cli_static / "summary.json"))
    keys = list(r.summary)
    assert all(k.startswith("pred_") for k in keys[-N_PRED:])
    assert not any(k.startswith("pred_") for k in keys[:-N_PRED])
    # The prediction over the run's truth is the prediction on its own, at the same instants.
    p = sinsrot.predict(static())
    assert list(r.prediction) == list(p) == [*COLUMNS, "summary"]
    for c in COLUMNS:
        assert_same_bits(r.prediction[c], p[c], c)
    assert_same_bits(r.prediction["time_s"], r.series["time_s"], "time_s")
    assert_same_row(r.prediction["summary"], p["summary"])
    # Without the flag: the plain run, no prediction.
    plain = sinsrot.run(static())
    assert plain.prediction is None
    assert list(plain.summary) == keys[:-N_PRED]
    assert_same_row(plain.summary, {k: r.summary[k] for k in keys[:-N_PRED]})
    for c in sinsrot.series_columns():
        assert_same_bits(plain.series[c], r.series[c], c)


def test_predict_columns_units_and_log_rate():
    p = sinsrot.predict(static(), log_rate_hz=1)
    assert list(p) == [*sinsrot.prediction_columns(), "summary"] == [*COLUMNS, "summary"]
    for c in COLUMNS:
        assert isinstance(p[c], np.ndarray) and p[c].shape == (121,), c
    assert p["time_s"][0] == 0.0 and p["time_s"][-1] == 120.0
    assert set(p["summary"]) >= {"pred_max_horiz_err_m", "pred_sigma_final_horiz_err_m"}
    # None is the CLI's default --log-rate of 10 Hz, and the instants are run()'s.
    default = sinsrot.predict(static())
    ten = sinsrot.predict(static(), 10.0)
    for c in COLUMNS:
        assert_same_bits(default[c], ten[c], c)
    assert_same_bits(default["time_s"], sinsrot.run(static()).series["time_s"], "time_s")
    # The prediction does not depend on the seed.
    other = sinsrot.predict(static().with_overrides({"seed": 7}))
    for c in COLUMNS:
        assert_same_bits(other[c], ten[c], c)
    assert_same_row(other["summary"], ten["summary"])


def test_read_mcap_fills_a_left_out_prediction_with_nan(repo, tmp_path):
    """A JSON log of an earlier version left a non-finite prediction out of its message: it
    reads back as NaN."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    # The JSON schema those versions wrote, from such a log (tests/data/mcap/).
    with open(repo / "tests/data/mcap/v0.1.0-json.mcap", "rb") as f:
        schemas = make_reader(f).get_summary().schemas.values()
    schema = next(s.data for s in schemas if s.name == "sinsrot.Analytic")
    path = tmp_path / "nan.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        sid = w.register_schema("sinsrot.Analytic", "jsonschema", schema)
        cid = w.register_channel("/analytic", "json", sid)
        msgs = [
            {"timestamp": {"sec": 0, "nsec": 0}, "roll_err_deg": 1.5, "roll_err_deg_sigma": 0.5},
            {"timestamp": {"sec": 1, "nsec": 0}, "roll_err_deg_sigma": 0.25},
        ]
        for i, m in enumerate(msgs):
            w.add_message(cid, log_time=i * 10**9, data=json.dumps(m).encode(), publish_time=0)
        w.finish()
    a = sinsrot.read_mcap(path)["/analytic"]
    np.testing.assert_array_equal(a["roll_err_deg"], [1.5, np.nan])
    np.testing.assert_array_equal(a["roll_err_deg_sigma"], [0.5, 0.25])
    # Declared by the schema, in no message: a NaN column all the same.
    for c in MEANS[1:] + SIGMAS[1:]:
        assert a[c].dtype == np.float64 and np.isnan(a[c]).all(), c


SWEEP_ARGS = ["--motion", "static", "--gyro", "0.1,1", "--tilt", "1.2,1.3,1.5", "--runs", "2"]
SWEEP = dict(motion="static", gyro=[0.1, 1.0], tilt=[[1.2, 1.3, 1.5]], runs=2, duration_s=60)


@pytest.fixture(scope="module")
def analytic_rows():
    return sinsrot.sweep(analytic=True, **SWEEP)


def test_sweep_rows_equal_the_cli(cli, tmp_path, analytic_rows):
    out = tmp_path / "sweep"
    run_cli(
        cli,
        ["sweep", *SWEEP_ARGS, "--duration", "60", "--analytic", "--no-mcap", "--out", str(out)],
        tmp_path,
    )
    cells = load_csv(out / "summary.csv")
    rows = records(analytic_rows)
    assert len(rows) == len(cells) == 4
    for row, want in zip(rows, cells):
        assert_row_matches_csv(row, want)
    for row, want in zip(rows, load_json(out / "summary.json")["runs"]):
        assert_same_row(row, want)
    # The plain sweep's rows, then the prediction, shared by the two seeds of a combination.
    plain = records(sinsrot.sweep(**SWEEP))
    for row, p in zip(rows, plain):
        assert list(row)[: len(p)] == list(p) and len(row) == len(p) + N_PRED
        assert_same_row({k: row[k] for k in p}, p)

    def predicted(row):
        return {k: v for k, v in row.items() if k.startswith("pred_")}

    for a, b in (rows[0:2], rows[2:4]):
        assert (a["seed"], b["seed"]) == (0, 1)
        assert_same_row(predicted(a), predicted(b))
    assert_same_table(sinsrot.sweep(analytic=True, jobs=1, **SWEEP), analytic_rows)


def test_dask_cluster_equals_local_with_analytic(analytic_rows):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        processes=True, n_workers=2, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        with distributed.Client(cluster) as client:
            assert_same_table(sinsrot.sweep(client=client, analytic=True, **SWEEP), analytic_rows)
            # The same runs without the prediction are other tasks, not the cached ones.
            assert_same_table(sinsrot.sweep(client=client, **SWEEP), sinsrot.sweep(**SWEEP))


def test_bad_arguments():
    s = static(10)
    with pytest.raises(TypeError, match=r"predict\(\) expects a sinsrot.Scenario"):
        sinsrot.predict("static")
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="log_rate_hz: .* expected a finite number > 0 Hz"):
            sinsrot.predict(s, log_rate_hz=bad)
    with pytest.raises(TypeError, match="log_rate_hz"):
        sinsrot.predict(s, log_rate_hz="fast")
    with pytest.raises(TypeError, match="analytic: expected True or False, got 'yes'"):
        sinsrot.run(s, analytic="yes")
    with pytest.raises(TypeError, match="analytic: expected True or False, got 1"):
        sinsrot.sweep(analytic=1, **SWEEP)
    long = Scenario.shipped("static").with_overrides({"duration_s": 2_592_000})
    with pytest.raises(ValueError, match="lower log_rate_hz"):
        sinsrot.predict(long, log_rate_hz=1.0)


def test_run_limit_is_the_clis_message(cli, tmp_path):
    args = ["--set", "duration_s=2592000", "--set", "imu.rate_hz=1000"]
    out = ["--out", str(tmp_path / "o")]
    msg = cli_error(cli, ["run", "static", "--analytic", *args, *out], tmp_path)
    s = Scenario.shipped("static").with_overrides({"duration_s": 2_592_000, "imu.rate_hz": 1000})
    for call in (lambda: sinsrot.predict(s), lambda: sinsrot.run(s, analytic=True)):
        with pytest.raises(ValueError) as e:
            call()
        assert str(e.value) == msg


def test_cli_refuses_analytic_where_it_has_no_meaning(cli, tmp_path):
    msg = cli_error(cli, ["plot", "x.mcap", "--analytic", "--out", str(tmp_path / "o")], tmp_path)
    assert "--analytic" in msg


def test_predict_releases_the_gil():
    """A 10 h air prediction in one thread; another Python thread keeps running meanwhile."""
    air = Scenario.shipped("air").with_overrides({"duration_s": 36000})
    span = {}

    def work():
        span["t0"] = time.perf_counter()
        span["p"] = sinsrot.predict(air, log_rate_hz=0.1)
        span["t1"] = time.perf_counter()

    th = threading.Thread(target=work)
    ticks = []
    th.start()
    while th.is_alive():
        ticks.append(time.perf_counter())
    th.join()
    t0, t1 = span["t0"], span["t1"]
    during = [t for t in ticks if t0 <= t <= t1]
    assert len(span["p"]["time_s"]) == 3601
    assert t1 - t0 > 0.02, "the prediction was too short to tell"
    assert len(during) > 1000, f"{len(during)} ticks in {t1 - t0:.3f} s"


def test_an_uncalibrated_physical_computer_is_flagged_with_the_clis_note(cli, tmp_path):
    physical = static(10).with_overrides({"nav.mode": "physical"})
    with pytest.warns(UserWarning, match="linear model's regime") as caught:
        sinsrot.predict(physical)
    # The same text as the CLI's note.
    out = tmp_path / "p"
    _, err = run_cli(
        cli,
        [
            "run",
            "static",
            "--set",
            "duration_s=10",
            "--set",
            "nav.mode=physical",
            "--analytic",
            "--no-mcap",
            "--out",
            str(out),
        ],
        tmp_path,
    )
    assert f"sinsrot: note: {caught[0].message}" in err
    with pytest.warns(UserWarning, match="linear model's regime"):
        sinsrot.run(physical, analytic=True)
    # The equivalent mode, or a calibrated computer, stays inside the regime: no warning.
    calibrated = physical.with_overrides({"nav.assumed_geometry": "true"})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sinsrot.predict(static(10))
        sinsrot.predict(calibrated)


def test_the_warning_points_at_the_callers_line():
    physical = static(10).with_overrides({"nav.mode": "physical"})
    for call in (lambda: sinsrot.predict(physical), lambda: sinsrot.run(physical, analytic=True)):
        with pytest.warns(UserWarning, match="linear model's regime") as caught:
            call()
        assert caught[0].filename == __file__


def test_statistics_that_are_not_finite_stay_floats(cli, tmp_path):
    """A predicted statistic that overflows is inf in Python, null in summary.json."""
    # A free vertical channel with a 1 g vertical accelerometer bias: the predicted height
    # error is about (R/4)·exp(t/τ), τ = √(R/2g) ≈ 570 s, so the sum of its squares passes
    # the largest float64, exp(709.8), once 2t/τ + 2 ln(R/4) ≈ 709.8, i.e. t ≈ 194 000 s;
    # 250 000 s leaves a margin.
    cli_keys = {
        "imu.accel.bias_ug": "[0.0, 0.0, 1000000.0]",
        "nav.vertical": "free",
        "duration_s": "250000",
        "imu.rate_hz": "1",
        "output.log_rate_hz": "1",
    }
    out = tmp_path / "run"
    sets = [a for k, v in cli_keys.items() for a in ("--set", f"{k}={v}")]
    run_cli(cli, ["run", "static", *sets, "--analytic", "--no-mcap", "--out", str(out)], tmp_path)
    s = Scenario.shipped("static").with_overrides(
        {
            "imu.accel.bias_ug": [0.0, 0.0, 1e6],
            "nav.vertical": "free",
            "duration_s": 250000,
            "imu.rate_hz": 1,
            "output.log_rate_hz": 1,
        }
    )
    # A prediction that overflows is past any linear regime, and says so.
    with pytest.warns(UserWarning, match="reach inf°"):
        r = sinsrot.run(s, log_rate_hz=0.001, analytic=True)
    want = load_json(out / "summary.json")
    assert_same_row(r.summary, want)
    (cells,) = load_csv(out / "summary.csv")
    assert_row_matches_csv(r.summary, cells)
    nulls = [k for k, v in want.items() if v is None]
    assert "pred_rms_up_err_m" in nulls
    assert all(r.summary[k] == math.inf for k in nulls)
    with pytest.warns(UserWarning, match="reach inf°"):
        p = sinsrot.predict(s, log_rate_hz=0.001)
    assert_same_row(p["summary"], r.prediction["summary"])
