"""sinsrot.budget against `sinsrot budget`: the same rows, the same refusals."""

from __future__ import annotations

import csv
import math

import pandas
import pytest

import sinsrot
from sinsrot import Scenario

from support import cli_error, run_cli

SET = {"duration_s": 300}


def test_the_rows_are_the_clis(cli, tmp_path):
    out = tmp_path / "b"
    args = ["budget", "static", "--out", str(out), "--sort", "heading"]
    for k, v in SET.items():
        args += ["--set", f"{k}={v}"]
    run_cli(cli, args, tmp_path)
    with open(out / "budget.csv", newline="") as f:
        want = list(csv.DictReader(f))
    frame = sinsrot.budget(Scenario.shipped("static"), sort="heading", **SET)
    assert isinstance(frame, pandas.DataFrame) and isinstance(frame.index, pandas.RangeIndex)
    assert list(frame["source"]) == [r["source"] for r in want]
    assert frame.attrs["sort"] == "heading_err_deg" and frame.attrs["at_s"] == 300.0
    for i, row in enumerate(want):
        for col in ("max_heading_err_deg", "at_horiz_err_m", "share_north_err_m"):
            got = frame[col][i]
            # The CLI writes the shortest round-trip form: equal bit for bit.
            assert got == float(row[col]), (i, col, got, row[col])
        assert math.isnan(frame["sim_at_heading_err_deg"][i])
    # The gyro z bias (on the fixed layer, unmodulated) dominates the heading: 0.1 °/h
    # for 300 s is 0.00833° of heading, to the model's first order (|Ω|·t ≪ 1 rad).
    top = frame.iloc[0]
    assert top["source"] == "gyro z bias"
    assert abs(top["max_heading_err_deg"] - 0.1 * 300 / 3600) < 0.01 * 0.1 * 300 / 3600


@pytest.mark.parametrize(
    "flags, kwargs",
    [
        (["--sort", "altitude"], {"sort": "altitude"}),
        (["--at", "301"], {"at_s": 301.0}),
        (["--at=-1"], {"at_s": -1.0}),
    ],
)
def test_refusals_carry_the_clis_message(cli, tmp_path, flags, kwargs):
    args = ["budget", "static", "--out", str(tmp_path / "x"), "--set", "duration_s=300"]
    message = cli_error(cli, args + flags, tmp_path)
    with pytest.raises(ValueError) as e:
        sinsrot.budget(Scenario.shipped("static"), **kwargs, **SET)
    # The CLI prefixes clap's flag context to a bad --sort; the core's sentence is the same.
    core = message.split("': ")[-1]
    assert core in str(e.value), (core, str(e.value))


def test_runs_below_two_are_refused_with_verify():
    with pytest.raises(ValueError, match="--runs: 1; allowed: an integer >= 2"):
        sinsrot.budget(Scenario.shipped("static"), verify=True, runs=1, **SET)
