"""Helpers shared by the tests: running the CLI, reading its outputs, exact comparisons."""

from __future__ import annotations

import csv
import json
import math
import struct
import subprocess
from pathlib import Path
from typing import Any, Dict, List, Sequence, Tuple


def run_cli(cli: Path, args: Sequence[str], cwd: Path, expect: int = 0) -> Tuple[str, str]:
    """Runs the CLI; returns (stdout, stderr) after checking the exit status."""
    p = subprocess.run([str(cli), *args], cwd=cwd, capture_output=True, text=True, timeout=600)
    assert p.returncode == expect, (
        f"sinsrot {' '.join(args)} exited {p.returncode}, expected {expect}\n"
        f"stdout: {p.stdout}\nstderr: {p.stderr}"
    )
    return p.stdout, p.stderr


def cli_error(cli: Path, args: Sequence[str], cwd: Path) -> str:
    """The one-line message of a CLI user error (exit 2) without its `sinsrot: ` prefix."""
    _, err = run_cli(cli, args, cwd, expect=2)
    lines = err.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {err!r}"
    assert lines[0].startswith("sinsrot: "), lines[0]
    return lines[0][len("sinsrot: ") :]


def load_json(path: Path) -> Any:
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def load_csv(path: Path) -> List[Dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def bits(x: float) -> bytes:
    return struct.pack("<d", x)


def records(table: Any) -> List[Dict[str, Any]]:
    """The rows of a sweep table, a DataFrame or the plain ``{column: array}``, as dicts of
    Python values (str, int, float) in column order."""
    if isinstance(table, dict):
        n = len(next(iter(table.values()))) if table else 0
        return [{k: _plain(col[i]) for k, col in table.items()} for i in range(n)]
    return table.to_dict("records")


def _plain(x: Any) -> Any:
    """A NumPy scalar as its Python value (str stays str)."""
    return x.item() if hasattr(x, "item") else x


def assert_same_row(got: Dict[str, Any], want: Dict[str, Any]) -> None:
    """Same keys in the same order; same types; floats bit for bit (NaN, ±0 included).

    A JSON null in ``want`` (how summary.json writes a statistic that is not finite) stands
    for a float NaN or ±inf in ``got``.
    """
    assert list(got) == list(want), "keys or their order differ"
    for k in want:
        a, b = got[k], want[k]
        if b is None:
            assert isinstance(a, float) and not math.isfinite(a), f"{k}: {a!r} for null"
            continue
        assert type(a) is type(b), f"{k}: {type(a).__name__} != {type(b).__name__}"
        if isinstance(a, float):
            assert bits(a) == bits(b), f"{k}: {a!r} != {b!r}"
        else:
            assert a == b, f"{k}: {a!r} != {b!r}"


def assert_row_matches_csv(row: Dict[str, Any], cells: Dict[str, str]) -> None:
    """A Python sweep row against a parsed summary.csv row, every number exactly."""
    assert list(row) == list(cells), "columns or their order differ"
    for k, text in cells.items():
        v = row[k]
        if isinstance(v, str):
            assert v == text, f"{k}: {v!r} != {text!r}"
        elif isinstance(v, bool):
            raise AssertionError(f"{k}: unexpected bool")
        elif isinstance(v, int):
            assert v == int(text), f"{k}: {v} != {text}"
        elif math.isnan(v):
            # Any NaN: its sign and payload do not survive the CSV text.
            assert math.isnan(float(text)), f"{k}: {v!r} != {text}"
        else:
            assert bits(v) == bits(float(text)), f"{k}: {v!r} != {text}"


def assert_same_table(got: Any, want: Any) -> None:
    """Two sweep tables (DataFrames or plain columns): same columns in the same order, same
    column types, the same rows (floats bit for bit)."""
    if isinstance(want, dict):
        assert isinstance(got, dict), type(got).__name__
        assert list(got) == list(want), "columns or their order differ"
        assert [c.dtype for c in got.values()] == [c.dtype for c in want.values()]
    else:
        assert list(got.columns) == list(want.columns), "columns or their order differ"
        assert list(got.dtypes) == list(want.dtypes), "column types differ"
    a, b = records(got), records(want)
    assert len(a) == len(b), f"{len(a)} rows != {len(b)}"
    for x, y in zip(a, b):
        assert_same_row(x, y)
