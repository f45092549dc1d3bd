"""sinsrot.sweep against `sinsrot sweep`, on threads and on a Dask cluster; its errors."""

from __future__ import annotations

import math
import shutil
import time

import pytest

import sinsrot
from sinsrot import Scenario

from support import assert_row_matches_csv, assert_same_row, cli_error, load_csv, load_json, run_cli

SMALL = dict(motion="static", gyro=[0.1, 1.0], tilt=[[1.2, 1.3, 1.5]], duration_s=60)


@pytest.fixture(scope="module")
def small_local():
    return sinsrot.sweep(**SMALL)


def test_small_sweep_equals_the_cli_summary_csv(cli, tmp_path, small_local):
    out = tmp_path / "sweep"
    run_cli(
        cli,
        [
            "sweep",
            "--motion",
            "static",
            "--gyro",
            "0.1,1",
            "--tilt",
            "1.2,1.3,1.5",
            "--duration",
            "60",
            "--no-mcap",
            "--out",
            str(out),
        ],
        tmp_path,
    )
    cells = load_csv(out / "summary.csv")
    assert len(small_local) == len(cells) == 2
    for row, want in zip(small_local, cells):
        assert_row_matches_csv(row, want)
    # summary.json's rows as well: same types (seed int, text str), floats bit for bit.
    for row, want in zip(small_local, load_json(out / "summary.json")["runs"]):
        assert_same_row(row, want)
    assert [r["gyro_dph"] for r in small_local] == [0.1, 1.0]
    assert len(small_local[0]) == 15 + 48 + 48  # parameters, statistics, deltas


def test_scenario_base_and_rates_equal_the_cli(cli, repo, tmp_path):
    """`--scenario FILE --rate 0,6 --runs 2 --seed 5 --mode ... --set ...` as keywords."""
    path = tmp_path / "my_land.toml"
    shutil.copy(repo / "scenarios" / "land.toml", path)
    out = tmp_path / "sweep"
    run_cli(
        cli,
        [
            "sweep",
            "--scenario",
            str(path),
            "--gyro",
            "0.5",
            "--tilt",
            "1,-1,0.5",
            "--tilt",
            "0,0,0",
            "--rate",
            "0,6",
            "--runs",
            "2",
            "--seed",
            "5",
            "--mode",
            "equivalent,physical",
            "--duration",
            "20",
            "--set",
            "imu.accel.bias_ug=[50.0, -50.0, 20.0]",
            "--no-mcap",
            "--out",
            str(out),
        ],
        tmp_path,
    )
    rows = sinsrot.sweep(
        scenario=Scenario.from_file(path),
        gyro=0.5,
        tilt=[[1, -1, 0.5], [0, 0, 0]],
        rate_dps=[0, 6],
        runs=2,
        seed=5,
        mode=["equivalent", "physical"],
        duration_s=20,
        overrides={"imu.accel.bias_ug": [50.0, -50.0, 20.0]},
    )
    cells = load_csv(out / "summary.csv")
    assert len(rows) == len(cells) == 2 * 2 * 2 * 2
    for row, want in zip(rows, cells):
        assert_row_matches_csv(row, want)
    assert {r["motion"] for r in rows} == {"my_land"}
    assert {r["rotation_rate_dps"] for r in rows} == {0.0, 6.0}
    assert [r["seed"] for r in rows[:2]] == [5, 6]


def test_threads_do_not_change_the_rows(small_local):
    assert sinsrot.sweep(jobs=1, **SMALL) == small_local
    # A run whose twin is itself (no tilt) has zero deltas.
    (row,) = sinsrot.sweep(motion="static", gyro=[0.1], tilt=[0, 0, 0], duration_s=30)
    assert all(v == 0.0 for k, v in row.items() if k.startswith("delta_"))


def test_dask_cluster_equals_local(small_local):
    distributed = pytest.importorskip("distributed")
    t = time.perf_counter()
    with distributed.LocalCluster(
        processes=True, n_workers=2, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        with distributed.Client(cluster) as client:
            rows = sinsrot.sweep(client=client, **SMALL)
            assert rows == small_local
            # Empty lists keep the scenario's values there too.
            keep = dict(motion=["land", "air"], gyro=[], tilt=[], duration_s=5, rate_dps=[])
            assert sinsrot.sweep(client=client, **keep) == sinsrot.sweep(**keep)
            # An error in a worker's task comes back as the core's ValueError.
            bad = client.submit(sinsrot._sweep._simulate_task, "x = = 1", "", "id", "static")
            with pytest.raises(ValueError, match="TOML syntax error"):
                bad.result()
    assert time.perf_counter() - t < 60


def test_simulate_row_toml_rebuilds_the_run(small_local):
    plan = sinsrot._core.plan_sweep(
        gyro=[0.1, 1.0],
        tilt=[[1.2, 1.3, 1.5]],
        tilt_sf=[],
        motion=["static"],
        rate_dps=[6.0],
        duration_s=60.0,
        runs=1,
        seed=0,
        overrides=None,
        mode=[],
        structure=[],
        imu_rate_hz=None,
        scenario=None,
    )
    assert len(plan) == 2 and plan.run_ids() == [r["run_id"] for r in small_local]
    for task, want in zip(plan.tasks(), small_local):
        assert_same_row(sinsrot._core.simulate_row_toml(*task), want)
    with pytest.raises(ValueError, match="TOML syntax error"):
        sinsrot._core.simulate_row_toml("x = = 1", "", "id", "static")


def test_validation_errors():
    base = dict(motion="static", tilt=[1.2, 1.3, 1.5], duration_s=10)
    # The core's sweep expansion checks the grade range (a grade is not a signed bias).
    with pytest.raises(ValueError) as e:
        sinsrot.sweep(gyro=[-1], **base)
    assert str(e.value) == (
        "key `gyro`: value -1 is not allowed: expected a number in "
        "[0, 3600] °/h (a gyro grade is a non-negative bias)"
    )
    # So is a NaN.
    with pytest.raises(ValueError, match=r"key `gyro`: value NaN"):
        sinsrot.sweep(gyro=[math.nan], **base)
    with pytest.raises(ValueError) as e:
        sinsrot.sweep(gyro=[0.1], motion="sea", tilt=[1, 1, 1])
    assert str(e.value) == (
        "key `motion`: value sea is not allowed: expected one of the "
        "shipped scenarios: static, land, air"
    )
    # Out of range in the core: the same message as the same value set on the scenario.
    with pytest.raises(ValueError) as e:
        sinsrot.sweep(gyro=[0.1], motion="static", tilt=[11.0, 0.0, 0.0])
    with pytest.raises(ValueError) as direct:
        Scenario.shipped("static").with_overrides({"turntable.tilt_gs_deg": [11.0, 0.0, 0.0]})
    assert str(e.value) == str(direct.value)
    for kwargs, match in [
        (dict(tilt=[[1.0, 2.0]]), "three angles"),
        (dict(runs=0), r"runs.*\[1, 10000\]"),
        (dict(seed=-1), "seed"),
        (dict(mode="fast"), "equivalent, physical"),
        (dict(structure=["sideways"]), "modified, traditional"),
        (dict(rate_dps=[400]), r"turntable\.rate_dps"),
        (dict(duration_s=-5), "duration_s"),
        (dict(overrides={"imu.gyro.bias_dp": 1}), "unknown key"),
        (dict(motion=[]), "motion"),
        (dict(jobs=0), "jobs"),
        (dict(gyro=[0.1] * 400, runs=300), "more than the limit of 100000"),
    ]:
        args = dict(gyro=[0.1], **base)
        args.update(kwargs)
        with pytest.raises(ValueError, match=match):
            sinsrot.sweep(**args)
    with pytest.raises(TypeError):
        sinsrot.sweep(gyro=["abc"], **base)
    with pytest.raises(TypeError, match="duration_s"):
        sinsrot.sweep(gyro=[0.1], motion="static", tilt=[1, 1, 1], duration_s=[60, 70])
    with pytest.raises(ValueError, match="either motion"):
        sinsrot.sweep(
            gyro=[0.1], tilt=[1, 1, 1], motion="land", scenario=Scenario.shipped("static")
        )


def test_cli_flag_message_for_gyro_is_the_same_idea(cli, tmp_path):
    # The CLI refuses --gyro -1 at the flag; the Python message names the same range.
    msg = cli_error(cli, ["sweep", "--gyro", "-1", "--out", str(tmp_path / "o")], tmp_path)
    assert "[0, 3600] °/h (a gyro grade is a non-negative bias)" in msg
