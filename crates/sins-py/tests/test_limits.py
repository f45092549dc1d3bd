"""Issue #26 in Python: bounded reads (`sinsrot.InputLimitError`) and big work that needs
``yes=True`` (`sinsrot.WorkLimitError`)."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import sinsrot

# The child reads every hostile file and reports, per case, the exception's class and its
# `limit`, and how far its peak RSS rose above the one it had after `import sinsrot`.
CHILD = textwrap.dedent(
    r"""
    import json, os, resource, subprocess, sys
    import sinsrot

    tmp = sys.argv[1]
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    out = {}

    def attempt(name, f):
        try:
            f()
            out[name] = ["no error", ""]
        except sinsrot.InputLimitError as e:
            out[name] = ["InputLimitError", e.limit, str(e)]
        except ValueError as e:
            out[name] = [type(e).__name__, "", str(e)]

    def fifo(name, writer):
        path = os.path.join(tmp, name)
        os.mkfifo(path)
        # A writer process that writes forever (until the reader closes: SIGPIPE).
        p = subprocess.Popen(["sh", "-c", writer + ' > "$0"', path])
        return path, p

    big = os.path.join(tmp, "big.toml")
    with open(big, "wb") as f:
        line = b"# a comment line of a scenario file\n" * 1000
        for _ in range(100_000_000 // len(line)):
            f.write(line)

    for dev in ["/dev/zero", "/dev/urandom"]:
        attempt("scenario " + dev, lambda: sinsrot.Scenario.from_file(dev))
        attempt("read_mcap " + dev, lambda: sinsrot.read_mcap(dev))
        attempt("metadata " + dev, lambda: sinsrot.read_mcap_metadata(dev))
    attempt("scenario big", lambda: sinsrot.Scenario.from_file(big))
    attempt("read_mcap big", lambda: sinsrot.read_mcap(big))
    path, p = fifo("toml", "exec yes 'x = 1'")
    attempt("scenario fifo", lambda: sinsrot.Scenario.from_file(path))
    p.kill(); p.wait()
    path, p = fifo("mcap", r"{ printf '\211MCAP0\r\n'; exec cat /dev/zero; }")
    attempt("read_mcap fifo", lambda: sinsrot.read_mcap(path))
    p.kill(); p.wait()
    os.remove(big)
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - base
    print(json.dumps({"cases": out, "grown_kib": grown}))
    """
)


def test_hostile_files_raise_input_limit_error_within_64_mib(tmp_path: Path) -> None:
    # A generous timeout: each read ends within milliseconds, but the machine may be busy.
    p = subprocess.run(
        [sys.executable, "-c", CHILD, str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    report = json.loads(p.stdout.strip().splitlines()[-1])
    cases = report["cases"]
    expected = {
        "scenario /dev/zero": "MAX_SCENARIO_BYTES",
        "scenario /dev/urandom": "MAX_SCENARIO_BYTES",
        "read_mcap /dev/zero": "MAX_PIPED_MCAP_BYTES",
        "read_mcap /dev/urandom": "MAX_PIPED_MCAP_BYTES",
        "metadata /dev/zero": "MAX_PIPED_MCAP_BYTES",
        "metadata /dev/urandom": "MAX_PIPED_MCAP_BYTES",
        "scenario big": "MAX_SCENARIO_BYTES",
        "scenario fifo": "MAX_SCENARIO_BYTES",
        "read_mcap fifo": "MAX_PIPED_MCAP_BYTES",
    }
    for name, limit in expected.items():
        kind, got, *message = cases[name]
        assert (kind, got) == ("InputLimitError", limit), (name, cases[name])
        # The message names the limit too, and the file.
        assert limit in message[0], (name, message)
    # A regular file is an MCAP log only if it begins with the MCAP magic: the 100 MB text
    # file is refused after its first 8 bytes, without being read.
    kind, _, message = cases["read_mcap big"]
    assert kind == "ValueError" and "MCAP magic" in message, cases["read_mcap big"]
    # The largest read held is the 32 MiB of the piped MCAP log: within 64 MiB.
    assert report["grown_kib"] <= 64 * 1024, report["grown_kib"]


def test_input_limit_error_is_a_value_error_with_the_limit() -> None:
    assert issubclass(sinsrot.InputLimitError, ValueError)
    assert issubclass(sinsrot.WorkLimitError, ValueError)
    with pytest.raises(sinsrot.InputLimitError, match="a directory") as e:
        sinsrot.Scenario.from_file("/")
    assert e.value.limit == "MAX_SCENARIO_BYTES"
    assert e.value.path == "/"


def test_big_work_needs_yes() -> None:
    # 1,001 one-second runs: above MAX_RUNS_WITHOUT_YES = 1,000 runs.
    gyro = [i / 1000 for i in range(1001)]
    with pytest.raises(sinsrot.WorkLimitError, match="yes=True") as e:
        sinsrot.sweep(motion="static", gyro=gyro, tilt=None, duration_s=1)
    assert (e.value.limit, e.value.runs) == ("MAX_RUNS_WITHOUT_YES", 1001)
    # With yes=True they run.
    rows = sinsrot.sweep(motion="static", gyro=gyro, tilt=None, duration_s=1, yes=True, jobs=1)
    assert len(rows["run_id"]) == 1001
    # tolerance: 66 predictions and 11 pairs of simulations (88 runs) of one day each,
    # 2,112 run-hours: above MAX_RUN_HOURS_WITHOUT_YES = 1,000 (raised before any starts).
    day = sinsrot.Scenario.shipped("static").with_overrides(
        {"nav.mode": "physical", "duration_s": 86400}
    )
    with pytest.raises(sinsrot.WorkLimitError) as e:
        sinsrot.tolerance(day, "heading_err_deg=0.01")
    assert (e.value.limit, e.value.runs) == ("MAX_RUN_HOURS_WITHOUT_YES", 88)
    assert e.value.run_hours == pytest.approx(88 * 24)
    # budget(verify=True): 2,000 seeds per random source is far above 1,000 runs.
    with pytest.raises(sinsrot.WorkLimitError, match="budget"):
        sinsrot.budget(sinsrot.Scenario.shipped("static"), verify=True, runs=2000)
