"""No import cycles between the project's modules.

Every module of the project's packages is parsed with :mod:`ast` (nothing is
imported), and each ``import`` statement, at module level or inside a function
(a lazy import is still a dependency), becomes an edge of a module graph. A
package's ``__init__.py`` is the module named after the package; a submodule
depends on its parent package only when it imports the package itself
(``import worlds``, ``from worlds import World``), not when it imports a sibling
by its full path. ``from pkg import name`` depends on ``pkg.name`` when that is a
submodule, else on ``pkg``. A cycle is a strongly connected component of more
than one module, or a module importing itself.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable, Mapping
from pathlib import Path

__all__ = ["PACKAGES", "module_graph", "strongly_connected_components", "cycles"]

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("worlds", "render", "s3g", "experiments", "common")


def _module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _resolve_relative(module: str | None, level: int, current: str, is_package: bool) -> str:
    """The absolute module path of ``from <level dots><module> import ...`` inside ``current``."""
    base = current.split(".")
    # A package's own __init__ is the package: one dot means the package itself.
    drop = level - 1 if is_package else level
    if drop:
        base = base[:-drop]
    return ".".join(base + ([module] if module else []))


def module_graph(root: Path, packages: Iterable[str]) -> dict[str, set[str]]:
    """Import edges between the modules of ``packages`` under ``root``.

    Returns:
        ``{module: {imported module, ...}}``; only modules of ``packages`` appear,
        as nodes and as targets.
    """
    files: dict[str, Path] = {}
    for pkg in packages:
        for f in sorted((root / pkg).rglob("*.py")):
            files[_module_name(f, root)] = f
    known = set(files)

    def target(name: str) -> str | None:
        # ``import a.b.c`` of a name that is not a module (rare): fall back to the longest module prefix.
        while name and name not in known:
            name = name.rpartition(".")[0]
        return name or None

    graph: dict[str, set[str]] = {m: set() for m in files}
    for mod, path in files.items():
        is_package = path.name == "__init__.py"
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    base = _resolve_relative(node.module, node.level, mod, is_package)
                for a in node.names:
                    sub = f"{base}.{a.name}"
                    names.append(sub if sub in known else base)
            for n in names:
                t = target(n)
                if t is not None:
                    graph[mod].add(t)
    return graph


def strongly_connected_components(graph: Mapping[str, Iterable[str]]) -> list[list[str]]:
    """Tarjan's algorithm, iterative (no recursion limit); components in sorted order each."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    out: list[list[str]] = []
    counter = 0
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.get(start, ()))))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on_stack.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    out.append(sorted(comp))
    return out


def cycles(graph: Mapping[str, Iterable[str]]) -> list[list[str]]:
    """The components that hold a cycle: more than one module, or a module importing itself."""
    return [c for c in strongly_connected_components(graph) if len(c) > 1 or c[0] in set(graph.get(c[0], ()))]


def test_cycle_finder_on_hand_made_graphs():
    dag = {"a": {"b", "c"}, "b": {"d"}, "c": {"d"}, "d": set()}
    assert cycles(dag) == []
    assert sorted(map(tuple, strongly_connected_components(dag))) == [("a",), ("b",), ("c",), ("d",)]
    # one cycle b -> c -> d -> b, entered from a, with a tail d -> e
    one = {"a": {"b"}, "b": {"c"}, "c": {"d"}, "d": {"b", "e"}, "e": set()}
    assert cycles(one) == [["b", "c", "d"]]
    assert cycles({"x": {"x"}}) == [["x"]]


def test_module_graph_resolves_relative_and_submodule_imports(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("from .a import f\n")
    (pkg / "a.py").write_text("def f():\n    from pkg.sub import b\n")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "b.py").write_text("from .. import a\nfrom pkg.sub import c\n")
    (pkg / "sub" / "c.py").write_text("import pkg\n")
    g = module_graph(tmp_path, ["pkg"])
    assert g == {
        "pkg": {"pkg.a"},
        "pkg.a": {"pkg.sub.b"},
        "pkg.sub": set(),
        "pkg.sub.b": {"pkg.a", "pkg.sub.c"},
        "pkg.sub.c": {"pkg"},
    }
    assert cycles(g) == [["pkg", "pkg.a", "pkg.sub.b", "pkg.sub.c"]]


def test_no_import_cycles():
    present = [p for p in PACKAGES if (ROOT / p / "__init__.py").exists()]
    assert {"worlds", "render", "s3g", "experiments"} <= set(present)
    found = cycles(module_graph(ROOT, present))
    assert not found, "import cycles: " + "; ".join(" <-> ".join(c) for c in found)
