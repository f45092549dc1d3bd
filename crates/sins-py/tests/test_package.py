"""The package itself: its public names, typing files, optional imports, the example."""

from __future__ import annotations

import importlib.metadata
import py_compile
import re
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
    """dask, pandas and mcap are imported only when used (pandas is required, but importing
    it takes a while: it is imported when the first DataFrame is made)."""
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


def _requirement_name(req: str) -> str:
    """The project name of a ``Requires-Dist`` entry (``pandas>=1.3; extra == "x"`` →
    ``pandas``)."""
    return re.split(r"[\s;<>=!~\[(]", req.strip(), maxsplit=1)[0].lower()


def test_a_plain_install_brings_pandas_and_returns_dataframes():
    """``pip install ./crates/sins-py`` (no extras, as scripts/test.sh installs it) brings
    pandas, and then sweep, budget and tolerance return DataFrames.

    What pip installs for a plain install is the distribution's ``Requires-Dist`` entries
    without an ``extra`` marker: pandas and numpy must be among them. The functions are then
    called in a fresh interpreter."""
    requires = importlib.metadata.requires("sinsrot") or []
    plain = {_requirement_name(r) for r in requires if "extra" not in r.partition(";")[2]}
    assert {"numpy", "pandas"} <= plain, requires
    # The planted case: an entry behind an extra does not count as plain.
    assert _requirement_name('pandas>=1.3; extra == "pandas"') == "pandas"
    assert "extra" in 'pandas>=1.3; extra == "pandas"'.partition(";")[2]
    code = """
import pandas, sinsrot
s = sinsrot.Scenario.shipped("static").with_overrides({"duration_s": 20})
frames = [
    sinsrot.sweep(motion="static", gyro=[0.1], tilt=[[1, 1, 1]], duration_s=10, jobs=1),
    sinsrot.budget(s),
    sinsrot.tolerance(s.with_overrides({"nav.mode": "physical"}), "heading_err_deg=1", jobs=1),
]
print([type(f).__module__.split(".")[0] + "." + type(f).__name__ for f in frames])
print([len(f) > 0 for f in frames])
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[:2] == [
        "['pandas.DataFrame', 'pandas.DataFrame', 'pandas.DataFrame']",
        "[True, True, True]",
    ], out.stdout
