"""sinsrot.sweep against `sinsrot sweep`, on threads and on a Dask cluster; its errors."""

from __future__ import annotations

import math
import pickle
import shutil
import sys
import time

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
    rows = records(small_local)
    assert len(rows) == len(cells) == 2
    for row, want in zip(rows, cells):
        assert_row_matches_csv(row, want)
    # summary.json's rows as well: same types (seed int, text str), floats bit for bit.
    for row, want in zip(rows, load_json(out / "summary.json")["runs"]):
        assert_same_row(row, want)
    assert [r["gyro_dph"] for r in rows] == [0.1, 1.0]
    assert len(rows[0]) == 16 + 48 + 48  # parameters, statistics, deltas


def test_scheme_sweep_equals_the_cli(cli, tmp_path):
    """`--scheme continuous,reciprocating` as ``scheme=[...]``: the same rows, a ``scheme``
    column naming each run's scheme (the default rate_dps gives way to it)."""
    out = tmp_path / "schemes"
    run_cli(
        cli,
        [
            "sweep",
            "--motion",
            "static",
            "--gyro",
            "0.1",
            "--tilt",
            "1.2,1.3,1.5",
            "--scheme",
            "continuous,reciprocating",
            "--duration",
            "60",
            "--no-mcap",
            "--out",
            str(out),
        ],
        tmp_path,
    )
    table = sinsrot.sweep(
        motion="static",
        gyro=0.1,
        tilt=[1.2, 1.3, 1.5],
        scheme=["continuous", "reciprocating"],
        duration_s=60,
    )
    rows = records(table)
    cells = load_csv(out / "summary.csv")
    assert len(rows) == len(cells) == 2
    for row, want in zip(rows, cells):
        assert_row_matches_csv(row, want)
    assert [r["scheme"] for r in rows] == ["continuous", "reciprocating"]
    with pytest.raises(ValueError, match="4-stag"):
        sinsrot.sweep(motion="static", gyro=0.1, tilt=None, scheme="4-stag", duration_s=60)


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
    rows = records(
        sinsrot.sweep(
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
    )
    cells = load_csv(out / "summary.csv")
    assert len(rows) == len(cells) == 2 * 2 * 2 * 2
    for row, want in zip(rows, cells):
        assert_row_matches_csv(row, want)
    assert {r["motion"] for r in rows} == {"my_land"}
    assert {r["rotation_rate_dps"] for r in rows} == {0.0, 6.0}
    assert [r["seed"] for r in rows[:2]] == [5, 6]


VARY = {"turntable.rate_dps": [3, 6.0], "imu.accel.bias_ug": [[10, 10, 10], [100, 100, 100]]}


def test_vary_equals_the_cli(cli, tmp_path):
    """`vary=` gives the rows of `--vary`, the varied keys as columns after the parameters."""
    out = tmp_path / "sweep"
    run_cli(
        cli,
        [
            "sweep",
            "--motion",
            "land",
            "--gyro",
            "0.5",
            "--tilt",
            "1.2,1.3,1.5",
            "--duration",
            "30",
            "--vary",
            "turntable.rate_dps=3;6",
            "--vary",
            "imu.accel.bias_ug=[10,10,10];[100,100,100]",
            "--no-mcap",
            "--out",
            str(out),
        ],
        tmp_path,
    )
    # The default rate list gives way to a vary of the rate.
    table = sinsrot.sweep(motion="land", gyro=0.5, tilt=[1.2, 1.3, 1.5], duration_s=30, vary=VARY)
    rows = records(table)
    cells = load_csv(out / "summary.csv")
    assert len(rows) == len(cells) == 4
    for row, want in zip(rows, cells):
        assert_row_matches_csv(row, want)
    for row, want in zip(rows, load_json(out / "summary.json")["runs"]):
        assert_same_row(row, want)
    assert list(rows[0])[16:18] == ["turntable.rate_dps", "imu.accel.bias_ug"]
    assert [r["turntable.rate_dps"] for r in rows] == [3.0, 3.0, 6.0, 6.0]
    assert rows[1]["imu.accel.bias_ug"] == "[100.0, 100.0, 100.0]"
    assert str(table["turntable.rate_dps"].dtype) == "float64"
    # A cluster's tasks carry the varied keys: each task rebuilds its row.
    plan = sinsrot._core.plan_sweep(
        gyro=[0.5],
        tilt=[[1.2, 1.3, 1.5]],
        tilt_sf=[],
        motion=["land"],
        rate_dps=[],
        duration_s=30.0,
        runs=1,
        seed=0,
        overrides=None,
        mode=[],
        structure=[],
        imu_rate_hz=None,
        scenario=None,
        vary=VARY,
    )
    for task, want in zip(plan.tasks(), rows):
        assert task[5] == ["turntable.rate_dps", "imu.accel.bias_ug"]
        assert_same_row(sinsrot._core.simulate_row_toml(*task), want)


def test_vary_errors_name_the_key():
    base = dict(motion="static", gyro=0.1, tilt=[1.2, 1.3, 1.5], duration_s=10)
    cases = [
        ({"turntable.rate_dpz": [3]}, "turntable.rate_dpz", "did you mean `rate_dps`"),
        ({"turntable.rate_dps": [3, 1e9]}, "turntable.rate_dps", "[-360, 360]"),
        ({"turntable.rate_dps": []}, "turntable.rate_dps", "one or more values"),
        ({"imu.gyro.bias_dph": [[1, 1, 1]]}, "imu.gyro.bias_dph", "gyro="),
        ({"seed": [1, 2]}, "seed", "runs="),
    ]
    for vary, key, allowed in cases:
        with pytest.raises(sinsrot.ScenarioError) as e:
            sinsrot.sweep(vary=vary, **base)
        assert e.value.key == key and allowed in e.value.allowed, str(e.value)
    # An explicit rate list and a vary of the rate: refused, as on the command line.
    with pytest.raises(sinsrot.ScenarioError, match="rate_dps="):
        sinsrot.sweep(vary={"turntable.rate_dps": [3]}, rate_dps=[6], **base)
    # The same key in `overrides` and `vary`.
    with pytest.raises(sinsrot.ScenarioError, match="overrides="):
        sinsrot.sweep(vary={"nav.mode": ["physical"]}, overrides={"nav.mode": "physical"}, **base)
    with pytest.raises(TypeError, match="list or tuple"):
        sinsrot.sweep(vary={"turntable.rate_dps": 3}, **base)


def test_threads_do_not_change_the_rows(small_local):
    assert_same_table(sinsrot.sweep(jobs=1, **SMALL), small_local)
    # A run whose twin is itself (no tilt) has zero deltas.
    (row,) = records(sinsrot.sweep(motion="static", gyro=[0.1], tilt=[0, 0, 0], duration_s=30))
    assert all(v == 0.0 for k, v in row.items() if k.startswith("delta_"))


def test_dask_cluster_equals_local(small_local):
    distributed = pytest.importorskip("distributed")
    t = time.perf_counter()
    with distributed.LocalCluster(
        processes=True, n_workers=2, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        with distributed.Client(cluster) as client:
            rows = sinsrot.sweep(client=client, **SMALL)
            assert_same_table(rows, small_local)
            # Empty lists keep the scenario's values there too.
            keep = dict(motion=["land", "air"], gyro=[], tilt=[], duration_s=5, rate_dps=[])
            assert_same_table(sinsrot.sweep(client=client, **keep), sinsrot.sweep(**keep))
            # An error in a worker's task comes back as the core's ValueError, pickled as a
            # ScenarioError with its attributes.
            bad = client.submit(sinsrot._sweep._simulate_task, "x = = 1", "", "id", "static")
            with pytest.raises(sinsrot.ScenarioError, match="TOML syntax error") as e:
                bad.result()
            assert (e.value.key, e.value.value) == ("", None) and e.value.allowed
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
    assert len(plan) == 2 and plan.run_ids() == list(small_local["run_id"])
    for task, want in zip(plan.tasks(), records(small_local)):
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
    # A tilt, a mode and a structure are read by the scenario reader of the key they go to:
    # the same message as the same value set on the scenario.
    for kwargs, key, value in [
        (dict(tilt=[[1.0, 2.0]]), "turntable.tilt_gs_deg", [1.0, 2.0]),
        (dict(tilt_sf=[[1.0, 2.0, 3.0, 4.0]]), "turntable.tilt_sf_deg", [1.0, 2.0, 3.0, 4.0]),
        (dict(mode="fast"), "nav.mode", "fast"),
        (dict(structure=["sideways"]), "turntable.structure", "sideways"),
    ]:
        args = dict(gyro=[0.1], **base)
        args.update(kwargs)
        with pytest.raises(sinsrot.ScenarioError) as e:
            sinsrot.sweep(**args)
        with pytest.raises(sinsrot.ScenarioError) as direct:
            Scenario.shipped("static").with_overrides({key: value})
        assert str(e.value) == str(direct.value)
        assert e.value.key == key
    for kwargs, match in [
        (dict(runs=0), r"runs.*\[1, 10000\]"),
        (dict(seed=-1), "seed"),
        (dict(mode="fast"), '"equivalent", "physical"'),
        (dict(structure=["sideways"]), '"modified", "traditional"'),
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


TEXT_COLUMNS = ["run_id", "motion", "structure", "mode", "scheme"]


def test_sweep_is_a_dataframe(small_local):
    import pandas as pd

    assert isinstance(small_local, pd.DataFrame)
    # One row per run in expansion order (the CSV's column order is checked against the CLI
    # above), under a default index.
    assert isinstance(small_local.index, pd.RangeIndex) and list(small_local.index) == [0, 1]
    assert small_local["seed"].dtype == np.int64
    for c in small_local.columns:
        if c in TEXT_COLUMNS:
            assert all(isinstance(x, str) for x in small_local[c]), c
        elif c != "seed":
            assert small_local[c].dtype == np.float64, c


def test_sweep_without_pandas_says_what_to_install(monkeypatch):
    # pandas is a dependency (test_package.py); should it be missing all the same, the
    # error says so instead of a bare ImportError from inside the package.
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` raises ImportError
    with pytest.raises(ImportError, match="sinsrot needs pandas.*pip install pandas"):
        sinsrot.sweep(**SMALL)


def test_scenario_errors_carry_key_value_and_allowed():
    base = dict(motion="static", tilt=[1.2, 1.3, 1.5], duration_s=10)
    with pytest.raises(sinsrot.ScenarioError) as e:
        sinsrot.sweep(gyro=[-1], **base)
    assert isinstance(e.value, ValueError)
    assert (e.value.key, e.value.value) == ("gyro", "-1")
    assert e.value.allowed == "a number in [0, 3600] °/h (a gyro grade is a non-negative bias)"
    assert str(e.value) == f"key `gyro`: value -1 is not allowed: expected {e.value.allowed}"
    # A value the scenario reader refuses names the key (or element) it went to.
    with pytest.raises(sinsrot.ScenarioError) as e:
        sinsrot.sweep(gyro=[0.1], rate_dps=[400], **base)
    assert (e.value.key, e.value.value) == ("turntable.rate_dps", "400.0")
    with pytest.raises(sinsrot.ScenarioError) as e:
        sinsrot.sweep(gyro=[0.1], motion="static", tilt=[1.0, 11.0, 0.0])
    assert (e.value.key, e.value.value) == ("turntable.tilt_gs_deg[1]", "11.0")
    # The sweep's own arguments, in the same form.
    with pytest.raises(sinsrot.ScenarioError) as e:
        sinsrot.sweep(gyro=[0.1], runs=0, **base)
    assert (e.value.key, e.value.value, e.value.allowed) == (
        "runs",
        "0",
        "an integer in [1, 10000]",
    )
    # It pickles with its attributes (a cluster sends it back to the client).
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is sinsrot.ScenarioError and str(back) == str(e.value)
    assert (back.key, back.value, back.allowed) == (e.value.key, e.value.value, e.value.allowed)
    # A limit that is not about one key stays a plain ValueError.
    with pytest.raises(ValueError) as e:
        sinsrot.sweep(gyro=[0.1] * 400, runs=300, **base)
    assert type(e.value) is ValueError


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(gyro=["abc"]), r"^gyro: expected numbers \(°/h\), got 'abc'$"),
        (dict(gyro=True), r"^gyro: expected numbers \(°/h\), got True$"),
        (dict(tilt="abc"), r"^tilt: expected triples \[x, y, z\] of angles in degrees"),
        (dict(tilt=[[1, 2, "x"]]), r"^tilt: expected numbers \(°\), got 'x'$"),
        (dict(rate_dps="6"), r"^rate_dps: expected numbers"),
        (dict(duration_s=[60, 70]), r"^duration_s: expected a number \(s\) or None"),
        (dict(mode=5), r"^mode: expected a word \(str\) or a list of words, got 5$"),
        (dict(structure=["modified", 1]), r"^structure: expected words \(str\), got 1$"),
        (dict(runs=1.5), r"^runs: expected an integer, got 1.5$"),
        (dict(jobs="2"), r"^jobs: expected an integer, got '2'$"),
        (dict(scenario="static", motion=("static", "land", "air")), r"^scenario: expected a"),
        (dict(overrides={1: 2.0}), "keys are dotted key paths"),
    ],
)
def test_arguments_of_the_wrong_kind_are_type_errors_naming_them(kwargs, match):
    args = dict(gyro=[0.1], motion="static", tilt=[1, 1, 1], duration_s=10)
    args.update(kwargs)
    with pytest.raises(TypeError, match=match):
        sinsrot.sweep(**args)
