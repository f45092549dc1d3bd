"""Shared fixtures: the repository, the CLI binary built by `cargo test --release`, helpers."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
CLI = REPO / "target" / "release" / ("sinsrot.exe" if os.name == "nt" else "sinsrot")


@pytest.fixture(scope="session")
def repo() -> Path:
    """The repository root (from this file's path: crates/sins-py/tests/)."""
    return REPO


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `sinsrot` binary of this checkout (built by `cargo test --release`)."""
    if not CLI.is_file():
        pytest.fail(
            f"the sinsrot CLI is missing: {CLI} does not exist; build it first with "
            "`cargo build --release -p sins-cli` (scripts/test.sh does it in its "
            "`cargo test --release` step)",
            pytrace=False,
        )
    return CLI
