"""The READMEs' and docs pages' Python sessions print what they show.

Every ```pycon block of README.md, scenarios/README.md and docs/*.md is run as a doctest, in the
repository root (the sessions name `scenarios/static.toml`), each block in a fresh namespace
holding only what its own lines import. Numbers are compared as printed, so a change of the
engine that moves a shown value fails here until the README shows the real output again —
the Python twin of tests/readme.rs, which checks the `$ sinsrot` commands.
"""

from __future__ import annotations

import doctest
import re

import pytest
from conftest import REPO

READMES = ["README.md", "scenarios/README.md"] + sorted(
    str(p.relative_to(REPO)) for p in (REPO / "docs").glob("*.md")
)
BLOCK = re.compile(r"^```pycon\n(.*?)^```", re.S | re.M)


def blocks() -> list[tuple[str, int, str]]:
    """(file, line of the block's opening fence, text) of every pycon block."""
    out = []
    for name in READMES:
        text = (REPO / name).read_text(encoding="utf-8")
        for m in BLOCK.finditer(text):
            out.append((name, text.count("\n", 0, m.start()) + 1, m.group(1)))
    return out


def test_the_readmes_have_python_sessions() -> None:
    # A parser that finds nothing would let every session go unchecked.
    assert len(blocks()) >= 6, blocks()


@pytest.mark.parametrize("name,line,text", blocks(), ids=lambda v: str(v)[:40])
def test_session_prints_what_the_readme_shows(
    name: str, line: int, text: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(REPO)
    # A block may go on from an earlier one of the same section (`sinsrot` imported there).
    globs: dict[str, object] = {}
    exec("import sinsrot", globs)
    test = doctest.DocTestParser().get_doctest(text, globs, f"{name}:{line}", name, line)
    flags = doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS
    runner = doctest.DocTestRunner(optionflags=flags)
    report: list[str] = []
    runner.run(test, out=report.append)
    assert runner.failures == 0, f"{name}, block at line {line}:\n" + "".join(report)
