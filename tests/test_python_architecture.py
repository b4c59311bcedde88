"""The Python package has no import cycle: every import of one of its modules by another, at the top
of a module or inside a function (lazy), absolute or relative, is an edge of a graph that must be
acyclic. Imports under ``if TYPE_CHECKING:`` are left out (they never run), and so is the implicit
import of a parent package that every ``import a.b`` does (the parent is always already loading).
"""

from __future__ import annotations

import ast
import textwrap
from collections.abc import Iterable, Mapping
from pathlib import Path

import pytest

import multigoal

PACKAGE = Path(multigoal.__file__).resolve().parent


def module_files(root: Path) -> dict[str, Path]:
    """``{dotted name: file}`` of every module of the package at ``root``: sources, and the
    compiled extension (a module too, with nothing to parse) or its stub."""
    modules: dict[str, Path] = {}
    for path in sorted(root.rglob("*")):
        if "__pycache__" in path.parts or not path.is_file():
            continue
        if path.suffix in (".py", ".pyi", ".so", ".pyd"):
            parts = list(path.relative_to(root.parent).parts)
            parts[-1] = parts[-1].split(".")[0]
            if parts[-1] == "__init__":
                parts.pop()
            name = ".".join(parts)
            if path.suffix == ".py" or name not in modules:
                modules[name] = path
    return modules


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST) -> Iterable[ast.Import | ast.ImportFrom]:
    """Every import statement, at any depth, except in ``if TYPE_CHECKING:`` bodies."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            stack.extend(node.orelse)
            continue
        stack.extend(ast.iter_child_nodes(node))


def import_graph(root: Path) -> dict[str, set[str]]:
    """``{module: modules of the same package it imports}`` for the package at ``root``."""
    modules = module_files(root)
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        if path.suffix != ".py":
            continue
        is_package = path.name == "__init__.py"
        package = name if is_package else name.rpartition(".")[0]
        for node in _imports(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            else:
                if node.level:
                    base_parts = package.split(".")
                    base_parts = base_parts[:len(base_parts) - (node.level - 1)]
                    base = ".".join(base_parts + ([node.module] if node.module else []))
                else:
                    base = node.module or ""
                # "from pkg import name": the submodule pkg.name if there is one, else pkg itself
                targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base
                           for alias in node.names]
            graph[name].update(t for t in targets if t in modules and t != name)
    return graph


def find_cycle(graph: Mapping[str, Iterable[str]]) -> list[str] | None:
    """One cycle of ``graph`` as ``[a, b, ..., a]``, or None if it is acyclic (depth-first search)."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state and (cycle := visit(nxt)) is not None:
                return cycle
        path.pop()
        state[node] = 2
        return None

    for start in sorted(graph):
        if start not in state and (cycle := visit(start)) is not None:
            return cycle
    return None


def test_the_package_has_no_import_cycle() -> None:
    graph = import_graph(PACKAGE)
    assert "multigoal.grid" in graph and "multigoal.io.maps" in graph and "multigoal._core" in graph
    assert "multigoal.io.maps" in graph["multigoal.grid"]  # function-level and relative imports are seen
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle or [])


def test_the_cycle_finder_finds_cycles() -> None:
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None
    assert find_cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None  # a diamond is no cycle
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"x": {"y"}, "y": {"y"}}) == ["y", "y"]
    assert find_cycle({"r": {"s"}, "s": {"t"}, "t": {"s"}}) == ["s", "t", "s"]


def _write(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))


@pytest.mark.parametrize("lazy_import", [
    "from .io.maps import load",  # relative, inside a function
    "from pkg.io import maps",  # absolute, the submodule by name
    "import pkg.io.maps",
])
def test_a_lazy_import_cycle_is_found(tmp_path: Path, lazy_import: str) -> None:
    _write(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/grid.py": f"""
            from typing import TYPE_CHECKING
            if TYPE_CHECKING:
                from .plot import draw  # type-only: not an edge
            def load():
                {lazy_import}
            """,
        "pkg/io/__init__.py": "",
        "pkg/io/maps.py": "from ..grid import load\n",
        "pkg/plot.py": "from .grid import load\n",
    })
    graph = import_graph(tmp_path / "pkg")
    assert graph["pkg.plot"] == {"pkg.grid"} and graph["pkg.io.maps"] == {"pkg.grid"}
    assert graph["pkg.grid"] == {"pkg.io.maps"}
    assert find_cycle(graph) == ["pkg.grid", "pkg.io.maps", "pkg.grid"]


def test_from_package_import_name_is_an_edge_to_the_package(tmp_path: Path) -> None:
    _write(tmp_path, {"pkg/__init__.py": "from .a import f\n__version__ = '1'\n",
                      "pkg/a.py": "def f():\n    from . import __version__\n"})
    graph = import_graph(tmp_path / "pkg")
    assert graph == {"pkg": {"pkg.a"}, "pkg.a": {"pkg"}}
    assert find_cycle(graph) == ["pkg", "pkg.a", "pkg"]
