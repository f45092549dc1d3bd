"""sinsrot.tolerance against `sinsrot tolerance`: the same rows, the same refusals."""

from __future__ import annotations

import json
import math

import pandas
import pytest

import sinsrot
from sinsrot import Scenario

from support import cli_error, run_cli

SET = {"nav.mode": "physical", "duration_s": 600}
BUDGET = "heading_err_deg=0.005"


def test_the_rows_are_the_clis(cli, tmp_path):
    out = tmp_path / "t"
    args = ["tolerance", "static", "--budget", BUDGET, "--out", str(out)]
    for k, v in SET.items():
        args += ["--set", f"{k}={v}"]
    run_cli(cli, args, tmp_path)
    doc = json.loads((out / "tolerance.json").read_text())
    frame = sinsrot.tolerance(Scenario.shipped("static").with_overrides(SET), BUDGET, jobs=1)
    assert isinstance(frame, pandas.DataFrame) and isinstance(frame.index, pandas.RangeIndex)
    assert list(frame["label"]) == [a["label"] for a in doc["angles"]] + ["worst direction"]
    expected = doc["angles"] + [doc["worst_direction"]]
    for i, want in enumerate(expected):
        for col in ("tolerance_arcsec", "simulated"):
            got = frame[col][i]
            if want[col] is None:
                assert math.isnan(got), (i, col, got)
            else:
                # The same computation on any number of threads: bit for bit.
                assert got == want[col], (i, col, got, want[col])
    assert frame.attrs["limit"] == 0.005 and frame.attrs["quantity"] == "heading_err_deg"
    # At a tolerance the simulated cost equals the budget within 5% (tests/cli.rs derives it).
    ratio = frame["simulated_over_budget"].dropna()
    assert len(ratio) >= 6 and ((ratio - 1).abs() <= 0.05).all(), ratio


@pytest.mark.parametrize(
    "budget, overrides",
    [
        ("heading_err_dg=1", SET),
        ("rms_heading_err_deg=1", SET),
        ("heading_err_deg=-1", SET),
        ("heading_err_deg=1", {"duration_s": 600}),
    ],
)
def test_refusals_carry_the_clis_message(cli, tmp_path, budget, overrides):
    args = ["tolerance", "static", "--budget", budget, "--out", str(tmp_path / "x")]
    for k, v in overrides.items():
        args += ["--set", f"{k}={v}"]
    message = cli_error(cli, args, tmp_path)
    with pytest.raises(ValueError) as e:
        sinsrot.tolerance(Scenario.shipped("static").with_overrides(overrides), budget)
    # The CLI prefixes clap's flag context to a bad --budget; the core's sentence is the same.
    core = message.split("'--budget <KEY=MAX>': ")[-1]
    assert core in str(e.value), (core, str(e.value))
