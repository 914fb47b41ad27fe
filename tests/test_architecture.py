"""The shape of the package, read from the source with ``ast``:

- No import cycle between fuzzyarm modules. Every ``import`` statement counts, at module level
  or inside a function, except those under ``if TYPE_CHECKING:``. A package's ``__init__`` is a
  module of its own: ``import a.b.c`` and ``from a.b import c`` (``c`` a submodule) depend on
  ``a.b.c`` only, not on the ancestors' ``__init__`` that Python runs on the way;
  ``from a.b import name`` (not a submodule) depends on ``a.b``. Imports by a computed name
  (``importlib.import_module``) are not seen.
- No module of ``fuzzyarm.teleop`` imports ``fuzzyarm.friction``: teleoperation drives plants,
  it does not reach into the friction study.
- No source file over 800 lines.
- Errors raised outside ``fuzzyarm.cli`` name Python parameters, never CLI flags (the CLI
  spells the parameters as its flags when it prints an error).
"""

from __future__ import annotations

import ast
import re
from functools import cache
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "fuzzyarm"
MAX_LINES = 800


@cache
def modules() -> dict[str, Path]:
    """Dotted module name → file, for every module of the package (``__init__`` as the
    package's name)."""
    out = {}
    for path in sorted((SRC / PACKAGE).rglob("*.py")):
        parts = path.relative_to(SRC).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST):
    """Every Import and ImportFrom node, at any depth, outside ``if TYPE_CHECKING:`` bodies
    (their ``else`` branches count)."""
    todo = [tree]
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            todo.extend(node.orelse)
        else:
            todo.extend(ast.iter_child_nodes(node))


def _known(name: str) -> str | None:
    """The longest prefix of ``name`` that is a fuzzyarm module (``a.b.C`` → ``a.b``)."""
    known = modules()
    while name and name not in known:
        name = name.rpartition(".")[0]
    return name or None


def _targets(node: ast.Import | ast.ImportFrom, module: str, is_package: bool) -> set[str]:
    """The fuzzyarm modules one import statement of ``module`` depends on."""
    if isinstance(node, ast.Import):
        found = {_known(alias.name) for alias in node.names}
    else:
        base = node.module or ""
        if node.level:  # relative: from the module's package, one level up per extra dot
            anchor = module.split(".") if is_package else module.split(".")[:-1]
            anchor = anchor[:len(anchor) - (node.level - 1)]
            base = ".".join([*anchor, base] if base else anchor)
        known = modules()
        found = {f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else _known(base)
                 for alias in node.names}
    return {t for t in found if t is not None and t != module}


@cache
def import_graph() -> dict[str, frozenset[str]]:
    """Module → the fuzzyarm modules it imports."""
    graph = {}
    for module, path in modules().items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        is_package = path.name == "__init__.py"
        graph[module] = frozenset(t for node in _imports(tree)
                                  for t in _targets(node, module, is_package))
    return graph


def cycles(graph: dict[str, frozenset[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm,
    iterative), each sorted: every module of one lies on an import cycle with the others."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                component = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    component.append(w)
                    if w == v:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return sorted(found)


def _path(graph: dict[str, frozenset[str]], start: str, within: set[str]) -> list[str]:
    """A shortest import chain from ``start`` back to itself inside one component."""
    previous = {start: None}
    frontier = [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph[v] & within):
                if w == start:
                    chain = [v]
                    while previous[chain[-1]] is not None:
                        chain.append(previous[chain[-1]])
                    return [*reversed(chain), start]
                if w not in previous:
                    previous[w] = v
                    nxt.append(w)
        frontier = nxt
    return [start]


def _within(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def test_the_graph_reader_sees_the_imports_it_should():
    graph = import_graph()
    assert "fuzzyarm.infra.errors" in graph["fuzzyarm.teleop.clock"]  # module level
    assert "fuzzyarm.teleop.clock" in graph["fuzzyarm.teleop.session"]  # inside a function
    assert "fuzzyarm.teleop" not in graph["fuzzyarm.teleop.clock"]  # no ancestor edge
    snippet = ast.parse("import a\nif TYPE_CHECKING:\n    import b\nelse:\n    import c\n"
                        "def f():\n    from d import e\n")
    assert sorted(n.names[0].name for n in _imports(snippet)) == ["a", "c", "e"]
    graph_of = {"a": frozenset({"b"}), "b": frozenset({"c"}), "c": frozenset({"a"}),
                "d": frozenset({"a"})}
    assert cycles(graph_of) == [["a", "b", "c"]]
    assert _path(graph_of, "a", {"a", "b", "c"}) == ["a", "b", "c", "a"]


def test_no_import_cycle_between_modules():
    graph = import_graph()
    found = cycles(graph)
    described = [" -> ".join(_path(graph, c[0], set(c))) + f"  (component: {', '.join(c)})"
                 for c in found]
    assert not found, "import cycles:\n  " + "\n  ".join(described)


def test_teleop_does_not_import_friction():
    graph = import_graph()
    bad = sorted(f"{m} imports {t}" for m, targets in graph.items() for t in targets
                 if _within(m, "fuzzyarm.teleop") and _within(t, "fuzzyarm.friction"))
    assert not bad, "teleop reaches into friction:\n  " + "\n  ".join(bad)


def test_no_source_file_over_800_lines():
    sizes = {path: len(path.read_text(encoding="utf-8").splitlines())
             for path in (SRC / PACKAGE).rglob("*.py")}
    big = sorted(f"{path.relative_to(SRC)}: {n} lines" for path, n in sizes.items()
                 if n > MAX_LINES)
    assert not big, f"files over {MAX_LINES} lines:\n  " + "\n  ".join(big)


FLAG = re.compile(r"(?<![\w-])--[a-z]")


def test_library_errors_name_parameters_not_flags():
    found = []
    for module, path in modules().items():
        if _within(module, "fuzzyarm.cli"):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Raise) and node.exc is not None:
                texts = [c.value for c in ast.walk(node.exc)
                         if isinstance(c, ast.Constant) and isinstance(c.value, str)]
                if any(FLAG.search(text) for text in texts):
                    found.append(f"{path.relative_to(SRC)}:{node.lineno}")
    assert not found, "errors that name a CLI flag (name the parameter, `name`):\n  " + \
        "\n  ".join(found)


def test_every_source_folder_is_a_regular_package():
    """A folder of modules without ``__init__.py`` is left out of the wheel by setuptools'
    package finder (a namespace package works from the checkout only)."""
    folders = {path.parent for path in (SRC / PACKAGE).rglob("*.py")}
    missing = sorted(str(f.relative_to(SRC)) for f in folders if not (f / "__init__.py").exists())
    assert not missing, "folders without __init__.py:\n  " + "\n  ".join(missing)
