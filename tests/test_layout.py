"""The package's layout: the import graph of ``app/`` read from the source (AST only, no import).

Three rules, each one a test:

- no import circle: a module never imports, directly or through others, a module that imports it
  (a submodule importing its own package, ``from app.dynamics import x`` inside
  ``app/dynamics/foo.py`` while ``app/dynamics/__init__.py`` imports ``foo``, is a circle);
- no ``from X import _name`` where X is another module of ``app/`` (nor ``X._name`` through a
  module imported by name, ``from app.dynamics import library; library._EXTRAS``): a kernel
  another module needs is public (no leading underscore, with a docstring);
- the engine (``app/dynamics/``) imports neither viser nor the web framework.

Imports inside functions count (a lazy import is still a dependency); imports under
``if TYPE_CHECKING:`` do not (they never run). ``from pkg import name`` is an edge to the
submodule ``pkg.name`` when there is one, else to ``pkg/__init__.py``.
"""

from __future__ import annotations

import ast
import functools
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
APP = ROOT / "app"

ENGINE_FORBIDDEN = ("viser", "fastapi", "starlette")


@dataclass(frozen=True)
class Edge:
    """One import statement of ``source`` that reaches ``target`` (both module names)."""

    source: str
    target: str
    names: tuple[str, ...]  # the names taken by ``from target import ...`` (empty for ``import``)
    line: int

    def where(self) -> str:
        return f"{path_of(self.source)}:{self.line}"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES: dict[str, Path] = {module_name(p): p for p in sorted(APP.rglob("*.py"))}


def path_of(module: str) -> str:
    return MODULES[module].relative_to(ROOT).as_posix()


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST):
    """Every Import/ImportFrom node, in functions too, skipping ``if TYPE_CHECKING:`` bodies."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            stack.extend(node.orelse)
            continue
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        stack.extend(ast.iter_child_nodes(node))


def _known(name: str) -> str | None:
    """The longest prefix of the dotted ``name`` that is a module of ``app/`` (or None)."""
    parts = name.split(".")
    while parts:
        candidate = ".".join(parts)
        if candidate in MODULES:
            return candidate
        parts.pop()
    return None


def _absolute(module: str, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    package = module.split(".")
    if MODULES[module].name != "__init__.py":
        package.pop()
    if node.level > 1:
        package = package[: -(node.level - 1)]
    return ".".join(package + ([node.module] if node.module else []))


@functools.cache
def _parse(module: str) -> ast.Module:
    return ast.parse(MODULES[module].read_text(encoding="utf-8"), str(MODULES[module]))


@functools.cache
def _imports_of(module: str) -> tuple[ast.Import | ast.ImportFrom, ...]:
    return tuple(_imports(_parse(module)))


def edges_of(module: str, source: str | None = None) -> list[Edge]:
    """The module's import edges into ``app/`` (other packages are left out); ``source``: parse
    this text as if it were the module's (for the tests of the rules themselves)."""
    edges = []
    for node in _imports_of(module) if source is None else _imports(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                target = _known(alias.name)
                if target and target != module:
                    edges.append(Edge(module, target, (), node.lineno))
            continue
        base = _absolute(module, node)
        package = _known(base) if base else None
        if package is None:
            continue
        plain = []
        for alias in node.names:
            sub = f"{base}.{alias.name}"
            if package == base and sub in MODULES:
                edges.append(Edge(module, sub, (), node.lineno))
            else:
                plain.append(alias.name)
        if plain and package != module:
            edges.append(Edge(module, package, tuple(plain), node.lineno))
    return edges


EDGES: list[Edge] = [
    edge for module in MODULES for edge in sorted(edges_of(module), key=lambda e: e.line)
]


def _strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """Tarjan's strongly connected components, iteratively; only those that form a circle."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: list[list[str]] = []
    counter = 0
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1 or node in graph[node]:
                    found.append(sorted(component))
    return found


def import_cycles(excused: frozenset[str] = frozenset()) -> list[str]:
    """One report per circle: its modules and the import lines that close it.

    Edges leaving an ``excused`` file are left out, so a circle through one of those files is not
    reported (any circle through a file has an edge leaving it).
    """
    graph: dict[str, set[str]] = {module: set() for module in MODULES}
    for edge in EDGES:
        if path_of(edge.source) not in excused:
            graph[edge.source].add(edge.target)
    reports = []
    for component in _strongly_connected(graph):
        members = set(component)
        lines = [
            f"    {edge.where()}: {edge.source} -> {edge.target}"
            for edge in EDGES
            if edge.source in members
            and edge.target in members
            and path_of(edge.source) not in excused
        ]
        reports.append("circle " + " <-> ".join(component) + "\n" + "\n".join(lines))
    return reports


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _private_attributes(module: str) -> list[tuple[int, str, str]]:
    """(line, module, name) of each ``alias._name`` where ``alias`` is bound to a module of
    ``app/`` by an import of ``module`` (``from app.dynamics import library``, ``import a.b as
    c``)."""
    tree = _parse(module)
    bound = {}
    for node in _imports_of(module):
        if isinstance(node, ast.ImportFrom):
            base = _absolute(module, node)
            for alias in node.names:
                if f"{base}.{alias.name}" in MODULES:
                    bound[alias.asname or alias.name] = f"{base}.{alias.name}"
        else:
            for alias in node.names:
                if alias.asname and alias.name in MODULES:
                    bound[alias.asname] = alias.name
    return [
        (node.lineno, bound[node.value.id], node.attr)
        for node in ast.walk(tree)
        if isinstance(node, ast.Attribute)
        and isinstance(node.value, ast.Name)
        and node.value.id in bound
        and _is_private(node.attr)
    ]


def private_imports(excused: frozenset[str] = frozenset()) -> list[str]:
    """``from X import _name`` or ``X._name`` with X another module of ``app/`` (neither side
    ``excused``)."""
    found = [
        f"{edge.where()}: from {edge.target} import {name}"
        for edge in EDGES
        if path_of(edge.source) not in excused and path_of(edge.target) not in excused
        for name in edge.names
        if _is_private(name)
    ]
    for module in MODULES:
        if path_of(module) in excused:
            continue
        found += [
            f"{path_of(module)}:{line}: {target}.{name}"
            for line, target, name in _private_attributes(module)
            if target != module and path_of(target) not in excused
        ]
    return found


def engine_web_imports() -> list[str]:
    found = []
    for module in MODULES:
        if not module.startswith("app.dynamics"):
            continue
        for node in _imports_of(module):
            names = (
                [alias.name for alias in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
                if not node.level
                else []
            )
            for name in names:
                if name.split(".")[0] in ENGINE_FORBIDDEN:
                    found.append(f"{path_of(module)}:{node.lineno}: import {name}")
    return found


def test_the_graph_sees_the_engine():
    """The parser finds the edges it should (guards against a test that checks nothing)."""
    pairs = {(edge.source, edge.target) for edge in EDGES}
    assert ("app.dynamics", "app.dynamics.rnea") in pairs
    assert ("app.dynamics.rnea", "app.dynamics.model") in pairs
    assert len(MODULES) > 50


def test_the_rules_read_imports_as_python_runs_them():
    """Edges of a made-up app/dynamics/rnea.py: ``from pkg import submodule`` goes to the
    submodule, ``from pkg import name`` to the package (a circle with its __init__), imports in
    functions count, ``if TYPE_CHECKING:`` ones do not; circles are found with their members."""
    source = """
from typing import TYPE_CHECKING
from . import model
from app.dynamics import mass_matrix
from .lagrange import _gravity
if TYPE_CHECKING:
    from .aba import AbaTrace
def f():
    from ..lab import scene
"""
    edges = edges_of("app.dynamics.rnea", source)
    got = {(edge.target, edge.names, edge.line) for edge in edges}
    assert got == {
        ("app.dynamics.model", (), 3),
        ("app.dynamics", ("mass_matrix",), 4),
        ("app.dynamics.lagrange", ("_gravity",), 5),
        ("app.lab.scene", (), 9),
    }
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"d"}, "e": {"a"}}
    assert sorted(_strongly_connected(graph)) == [["a", "b", "c"], ["d"]]


def test_no_import_circle():
    cycles = import_cycles()
    assert not cycles, "import circles in app/:\n" + "\n".join(cycles)


def test_no_private_name_imported_from_another_module():
    found = private_imports()
    assert not found, "private names imported across modules (make them public):\n" + "\n".join(
        found
    )


def test_the_engine_imports_no_gui_or_web_framework():
    found = engine_web_imports()
    assert not found, "app/dynamics must stay numpy-only:\n" + "\n".join(found)


if __name__ == "__main__":  # python3 tests/test_layout.py: the full report
    print("\n".join(import_cycles() + private_imports() + engine_web_imports()))


def lab_direction() -> list[str]:
    """The lab's one-way imports: server → tab → {actions, state, run, views}. A view imports
    no other view (``views.context`` is their shared way in, not a view), nor the tab, the run
    or the server; the tab imports no server; state and actions import no GUI part of the lab;
    nothing outside the lab imports the tab or a view."""
    views = {m for m in MODULES if m.startswith("app.lab.views.")} - {"app.lab.views.context"}
    gui = views | {"app.lab.tab", "app.lab.server", "app.lab.run", "app.lab.scene"}
    found = []
    for edge in EDGES:
        s, t = edge.source, edge.target
        if s in views and (t in views or t in {"app.lab.tab", "app.lab.server"}) and t != s:
            found.append(f"{edge.where()}: the view {s} imports {t}")
        if s == "app.lab.tab" and t == "app.lab.server":
            found.append(f"{edge.where()}: the tab imports the server")
        if s in {"app.lab.state", "app.lab.actions"} and (t in gui or t.startswith("viser")):
            found.append(f"{edge.where()}: {s} (pure) imports {t}")
        if not s.startswith("app.lab") and (t in views or t == "app.lab.tab"):
            found.append(f"{edge.where()}: {s} reaches into the lab's {t}")
    return found


def test_the_labs_imports_flow_one_way():
    assert any(e.source == "app.lab.tab" and e.target == "app.lab.state" for e in EDGES)
    found = lab_direction()
    assert not found, "\n".join(found)
