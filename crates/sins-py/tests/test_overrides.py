"""Scenario.with_overrides: Python values as TOML literals, and errors in the CLI's words."""

from __future__ import annotations

import numpy as np
import pytest

import sinsrot
from sinsrot import Scenario

from support import assert_same_row, cli_error, load_json, run_cli


def test_python_values_become_toml_literals():
    s = Scenario.shipped("air").with_overrides(
        {
            "duration_s": 90,  # int for a float key
            "seed": 7,  # int
            "turntable.rate_dps": -4.5,  # float
            "nav.mode": "physical",  # str → TOML string
            "imu.gyro.bias_dph": [0.2, 0.3, 0.4],  # list
            "nav.init_att_err_deg": (0.001, -0.002, 0.0),  # tuple
            "segment[3].coordinated_turn": False,  # bool
            "imu.accel.bias_ug.2": np.float64(12.5),  # NumPy scalar, element by index
            "turntable.tilt_gs_deg": np.array([0.5, 0.25, -0.125]),  # NumPy array
        }
    )
    p = s.parameters()
    assert p["duration_s"] == "90"
    assert p["seed"] == "7"
    assert p["turntable.rate_dps"] == "-4.5"
    assert p["nav.mode"] == "physical"
    assert p["segment.3.coordinated_turn"] == "false"
    assert s.duration_s == 90.0
    toml = s.to_toml()
    assert "bias_dph = [0.2, 0.3, 0.4]" in toml
    assert "tilt_gs_deg = [0.5, 0.25, -0.125]" in toml
    assert "init_att_err_deg = [0.001, -0.002, 0.0]" in toml
    # Later keys win, in dict order, as repeated --set flags do.
    assert (
        Scenario.shipped("static").with_overrides([("seed", 1), ("seed", 2)]).parameters()["seed"]
        == "2"
    )


def test_a_str_is_always_a_toml_string():
    # `--set name=2024` would read 2024 as an integer; from Python a str is a string.
    assert Scenario.shipped("static").with_overrides({"name": "2024"}).name == "2024"
    # "true" is the word of nav.assumed_geometry here, True the TOML boolean (also accepted).
    a, b = (
        Scenario.shipped("static").with_overrides({"nav.assumed_geometry": v})
        for v in ("true", True)
    )
    assert a == b and 'assumed_geometry = "true"' in a.to_toml()


def test_overridden_run_equals_the_cli_with_the_same_set(cli, tmp_path):
    sets = {
        "duration_s": "60",
        "seed": "3",
        "turntable.rate_dps": "-4.5",
        "nav.mode": "physical",
        "imu.gyro.bias_dph": "[0.2, 0.3, 0.4]",
        "segment[3].coordinated_turn": "false",
    }
    args = ["run", "air", "--out", str(tmp_path / "o")]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    run_cli(cli, args, tmp_path)
    s = Scenario.shipped("air").with_overrides(
        {
            "duration_s": 60,
            "seed": 3,
            "turntable.rate_dps": -4.5,
            "nav.mode": "physical",
            "imu.gyro.bias_dph": [0.2, 0.3, 0.4],
            "segment[3].coordinated_turn": False,
        }
    )
    assert_same_row(sinsrot.run(s).summary, load_json(tmp_path / "o" / "summary.json"))


# (Python override, the same as a CLI --set): each is refused with one message.
BAD = [
    ({"imu.gyro.bias_dp": 1}, "imu.gyro.bias_dp=1"),  # unknown key, with a suggestion
    ({"duration": 60}, "duration=60"),  # unknown top-level key
    ({"duration_s": -1.0}, "duration_s=-1.0"),  # out of range
    ({"imu.gyro.bias_dph": [float("nan"), 0.0, 0.0]}, "imu.gyro.bias_dph=[nan, 0.0, 0.0]"),
    ({"imu.gyro.bias_dph": [0.1, 0.1]}, "imu.gyro.bias_dph=[0.1, 0.1]"),  # wrong length
    ({"nav.mode": "fast"}, 'nav.mode="fast"'),  # unknown word
    ({"nav.mode": 3}, "nav.mode=3"),  # wrong type
    ({"turntable.tilt_gs_deg": [11.0, 0.0, 0.0]}, "turntable.tilt_gs_deg=[11.0, 0.0, 0.0]"),
    ({"seed": -1}, "seed=-1"),
    ({"segment.5.duration_s": 1.0}, "segment.5.duration_s=1.0"),  # past the end
]


@pytest.mark.parametrize("override, cli_set", BAD, ids=[b[1] for b in BAD])
def test_errors_carry_the_cli_message(cli, tmp_path, override, cli_set):
    want = cli_error(
        cli, ["run", "static", "--set", cli_set, "--out", str(tmp_path / "o")], tmp_path
    )
    with pytest.raises(ValueError) as e:
        Scenario.shipped("static").with_overrides(override)
    assert str(e.value) == want


def test_file_errors_carry_the_cli_message(cli, repo, tmp_path):
    missing = tmp_path / "nope.toml"
    want = cli_error(cli, ["run", str(missing), "--out", str(tmp_path / "o")], tmp_path)
    with pytest.raises(ValueError) as e:
        Scenario.from_file(missing)
    assert str(e.value) == want
    assert "nope.toml" in want

    bad = tmp_path / "bad.toml"
    bad.write_text(
        (repo / "scenarios" / "static.toml")
        .read_text(encoding="utf-8")
        .replace("rate_hz = 50.0", "rate_hz = 50.0\nrate_hx = 1.0"),
        encoding="utf-8",
    )
    want = cli_error(cli, ["run", str(bad), "--out", str(tmp_path / "o")], tmp_path)
    with pytest.raises(ValueError) as e:
        Scenario.from_file(str(bad))
    assert str(e.value) == want
    assert want.startswith(str(bad)) and "rate_hx" in want


def test_toml_text_errors():
    with pytest.raises(ValueError, match="TOML syntax error at line 1"):
        Scenario.from_toml("duration_s = = 3")
    with pytest.raises(ValueError, match="unknown key"):
        Scenario.from_toml("durations = 3.0")
    with pytest.raises(ValueError, match="not a shipped scenario; allowed: static, land, air"):
        Scenario.shipped("sea")


def test_unsupported_values_are_type_errors():
    s = Scenario.shipped("static")
    with pytest.raises(TypeError, match="cannot be written as TOML"):
        s.with_overrides({"duration_s": object()})
    with pytest.raises(TypeError, match="keys are dotted key paths"):
        s.with_overrides({1: 2.0})
    deep: list = []
    deep.append(deep)  # a list that contains itself
    with pytest.raises(ValueError, match="nested"):
        s.with_overrides({"imu.gyro.bias_dph": deep})
    with pytest.raises(ValueError, match="TOML integer"):
        s.with_overrides({"seed": 2**70})


def test_scenario_errors_are_value_errors_with_key_value_and_allowed(tmp_path):
    assert issubclass(sinsrot.ScenarioError, ValueError)
    assert sinsrot.ScenarioError.__module__ == "sinsrot"
    s = Scenario.shipped("static")
    with pytest.raises(sinsrot.ScenarioError) as e:
        s.with_overrides({"duration_s": -1.0})
    assert (e.value.key, e.value.value) == ("duration_s", "-1.0")
    assert (
        str(e.value) == f"key `duration_s`: value -1.0 is not allowed: expected {e.value.allowed}"
    )
    # An element of an array is named by its index; the value is TOML text.
    with pytest.raises(sinsrot.ScenarioError) as e:
        s.with_overrides({"imu.gyro.bias_dph": [0.0, float("nan"), 0.0]})
    assert (e.value.key, e.value.value) == ("imu.gyro.bias_dph[1]", "nan")
    with pytest.raises(sinsrot.ScenarioError) as e:
        s.with_overrides({"nav.mode": "fast"})
    assert (e.value.key, e.value.value) == ("nav.mode", '"fast"')
    assert e.value.allowed == 'one of "equivalent", "physical"'
    # An unknown key has no value; what is allowed lists the keys.
    with pytest.raises(sinsrot.ScenarioError) as e:
        Scenario.from_toml("durations = 3.0")
    assert (e.value.key, e.value.value) == ("durations", None)
    assert "duration_s" in e.value.allowed
    # A syntax error or an unreadable file has no key: `allowed` holds the reason.
    with pytest.raises(sinsrot.ScenarioError) as e:
        Scenario.from_toml("duration_s = = 3")
    assert (e.value.key, e.value.value) == ("", None) and e.value.allowed
    with pytest.raises(sinsrot.ScenarioError) as e:
        Scenario.from_file(tmp_path / "nope.toml")
    assert (e.value.key, e.value.value) == ("", None) and e.value.allowed
    # A value checked before it reaches the reader, in the same form.
    with pytest.raises(sinsrot.ScenarioError) as e:
        s.with_overrides({"seed": 2**70})
    assert (e.value.key, e.value.value) == ("seed", str(2**70))
    # Raised by hand, it still has the attributes (their class defaults).
    mine = sinsrot.ScenarioError("by hand")
    assert (mine.key, mine.value, mine.allowed) == ("", None, "")
