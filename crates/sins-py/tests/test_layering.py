"""The package's Python modules import one another one way: no module imports a module that
imports it back, directly or through others (the Rust side: tests/layering.rs).

The graph is read from the sources with ``ast``: every ``import`` and ``from … import`` of a
module of the package, at the top of a file or inside a function, under ``TYPE_CHECKING`` or
not (an import that is deferred is still a knot)."""

from __future__ import annotations

import ast
from pathlib import Path
from typing import Dict, List, Optional, Set

import sinsrot

PACKAGE = "sinsrot"
SOURCES = Path(__file__).resolve().parents[1] / "python" / PACKAGE


def _module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports_of(source: str, module: str, is_package: bool, known: Set[str]) -> Set[str]:
    """The modules of ``known`` that ``source`` (the text of ``module``) imports."""
    # What a relative import is relative to: the package itself for __init__.
    base = module.split(".") if is_package else module.split(".")[:-1]
    out: Set[str] = set()
    for node in ast.walk(ast.parse(source)):
        names: List[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                up = base[: len(base) - (node.level - 1)]
                stem = ".".join(up + ([node.module] if node.module else []))
            else:
                stem = node.module or ""
            names = [stem] + [f"{stem}.{a.name}" for a in node.names]
        for n in names:
            # `from . import equivalent` names the module sinsrot.equivalent.
            while n and n not in known:
                n = n.rpartition(".")[0]
            if n and n != module:
                out.add(n)
    return out


def graph(root: Path) -> Dict[str, Set[str]]:
    files = sorted(root.rglob("*.py"))
    known = {_module_name(f, root) for f in files}
    # The native module has no Python source but is a module of the package all the same.
    known.add(f"{root.name}._core")
    out: Dict[str, Set[str]] = {m: set() for m in known}
    for f in files:
        m = _module_name(f, root)
        deps = imports_of(f.read_text(encoding="utf-8"), m, f.name == "__init__.py", known)
        # Every module imports its package's __init__ on the way: that edge is no knot.
        out[m] = {d for d in deps if d != root.name}
    return out


def find_cycle(g: Dict[str, Set[str]]) -> Optional[List[str]]:
    """A cycle of ``g`` as the path of module names, if there is one."""
    state: Dict[str, int] = {}  # 1 open, 2 done
    path: List[str] = []

    def visit(m: str) -> Optional[List[str]]:
        state[m] = 1
        path.append(m)
        for d in sorted(g.get(m, ())):
            if state.get(d) == 1:
                return path[path.index(d) :] + [d]
            if d not in state:
                c = visit(d)
                if c:
                    return c
        path.pop()
        state[m] = 2
        return None

    for m in sorted(g):
        if m not in state:
            c = visit(m)
            if c:
                return c
    return None


def test_the_package_modules_form_no_cycle():
    g = graph(SOURCES)
    # The checker sees the package's modules and their imports.
    assert {"sinsrot._sweep", "sinsrot._frame", "sinsrot.equivalent"} <= set(g), sorted(g)
    assert "sinsrot._frame" in g["sinsrot._budget"], g["sinsrot._budget"]
    assert "sinsrot.equivalent" in g["sinsrot"], g["sinsrot"]
    cycle = find_cycle(g)
    assert cycle is None, "modules import each other back: " + " → ".join(cycle or [])


def test_the_sources_checked_are_the_installed_ones():
    installed = Path(sinsrot.__file__).parent
    names = {p.name for p in SOURCES.glob("*.py")}
    assert names == {p.name for p in installed.glob("*.py")}, (names, installed)


def test_the_checker_finds_a_planted_cycle():
    known = {"p", "p.a", "p.b", "p.c"}
    # `from . import a` imports the package too (graph() drops that edge: no knot).
    got = imports_of("from . import a\nfrom .b import X", "p.c", False, known)
    assert got == {"p", "p.a", "p.b"}
    assert imports_of("def f():\n    import p.c.x", "p.a", False, known) == {"p.c"}
    assert imports_of("from .a import f", "p", True, known) == {"p.a"}
    g = {"p.a": {"p.b"}, "p.b": {"p.c"}, "p.c": set()}
    assert find_cycle(g) is None
    g["p.c"].add("p.a")
    assert find_cycle(g) == ["p.a", "p.b", "p.c", "p.a"]
