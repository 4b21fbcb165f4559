"""The architecture, checked: no module imports one that imports it back (Python and Rust alike), and
the simulation side never imports the viewer."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from conftest import ROOT


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def python_imports() -> dict[str, set[str]]:
    root = ROOT / "python" / "cleansweep"
    mods: dict[str, Path] = {}
    for p in root.rglob("*.py"):
        name = ".".join(p.relative_to(root.parent).with_suffix("").parts)
        mods[name.removesuffix(".__init__")] = p
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for m, p in mods.items():
        for node in ast.walk(ast.parse(p.read_text())):
            targets: list[str] = []
            if isinstance(node, ast.ImportFrom) and node.module and not node.level:
                targets += [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                targets += [a.name for a in node.names]
            for t in targets:
                # importing from a parent package (`from cleansweep import _core`) is not a dependency on it
                if t in mods and t != m and not m.startswith(t + "."):
                    graph[m].add(t)
    return graph


def rust_modules(src: Path) -> dict[str, set[str]]:
    mods: dict[str, Path] = {}
    for p in src.rglob("*.rs"):
        parts = list(p.relative_to(src).with_suffix("").parts)
        if parts and parts[0] == "bin":
            continue
        if parts[-1] in ("lib", "main", "mod"):
            parts = parts[:-1]
        mods["::".join(parts)] = p
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for m, p in mods.items():
        text = re.sub(r"#\[cfg\(test\)\]\s*mod tests \{.*", "", p.read_text(), flags=re.S)
        text = re.sub(r"//.*", "", text)
        for ref in set(re.findall(r"crate::([a-z_]+(?:::[a-z_]+)*)", text)):
            parts = ref.split("::")
            for k in range(len(parts), 0, -1):
                cand = "::".join(parts[:k])
                if cand in mods:
                    # a module may use its own ancestors and descendants (the tree is one unit)
                    if cand != m and not m.startswith(cand + "::") and not cand.startswith(m + "::") and cand:
                        graph[m].add(cand)
                    break
    return graph


def test_the_python_package_has_no_import_circles():
    assert _cycles(python_imports()) == []


def test_no_rust_crate_has_module_circles():
    crates = sorted((ROOT / "crates").iterdir())
    assert len(crates) >= 5
    for crate in crates:
        graph = rust_modules(crate / "src")
        assert graph, crate
        assert _cycles(graph) == [], crate.name


def test_the_simulation_side_never_imports_the_viewer():
    graph = python_imports()
    viewer = {m for m in graph if m == "cleansweep.viewer" or m.startswith("cleansweep.viewer.")}

    def reaches(start: str) -> set[str]:
        seen, todo = set(), [start]
        while todo:
            m = todo.pop()
            for n in graph[m]:
                if n not in seen:
                    seen.add(n)
                    todo.append(n)
        return seen

    for m in (
        "cleansweep.api",
        "cleansweep.records",
        "cleansweep.rundir",
        "cleansweep.verify",
        "cleansweep.figure",
        "cleansweep.sweep.runner",
        "cleansweep.reproduce",
    ):
        assert not (reaches(m) & viewer), m


def test_the_checker_finds_a_circle_when_there_is_one():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []
