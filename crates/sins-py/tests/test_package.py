"""The package itself: its public names, typing files, optional imports, the example."""

from __future__ import annotations

import py_compile
import subprocess
import sys
from pathlib import Path

import sinsrot

PKG = Path(__file__).resolve().parents[1]


def test_public_api():
    for name in (
        "Scenario",
        "ScenarioError",
        "Result",
        "run",
        "sweep",
        "read_mcap",
        "read_mcap_metadata",
        "series_columns",
        "equivalent",
        "__version__",
    ):
        assert hasattr(sinsrot, name), name
    assert sinsrot.__version__ == "0.1.0"
    assert sinsrot.Scenario.__module__ == "sinsrot"
    assert sinsrot.ScenarioError.__module__ == "sinsrot"
    installed = Path(sinsrot.__file__).parent
    assert (installed / "py.typed").is_file()
    assert (installed / "_core.pyi").is_file()
    for f in (
        sinsrot.run,
        sinsrot.sweep,
        sinsrot.read_mcap,
        sinsrot.equivalent.case1,
        sinsrot.Scenario.with_overrides,
        sinsrot.Scenario.from_file,
    ):
        assert f.__doc__ and len(f.__doc__) > 40, f


def test_import_needs_no_optional_package():
    """dask, pandas and mcap are imported only when used."""
    code = (
        "import sys, sinsrot; "
        "print(sorted(m for m in ('dask', 'distributed', 'pandas', 'mcap') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_examples_compile(tmp_path):
    examples = sorted((PKG / "examples").glob("*.py"))
    assert examples
    for e in examples:
        py_compile.compile(str(e), cfile=str(tmp_path / (e.stem + ".pyc")), doraise=True)
