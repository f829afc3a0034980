"""The harness's modules as a graph with arrows one way: no import circle among its modules nor among its
packages (run/, study/, calibrate/, report/, each top-level module on its own), no module imports the command
line (cli.py only parses and dispatches), and no function imports a module of the harness or of the
standard library (deferred imports are kept for third-party libraries a command may not need: matplotlib,
Dask distributed, pymoo, SALib, plotly, pyarrow, FMPy's SSP reader). Checked on the source, without
importing it."""

import ast
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "dht_harness"
ROOT = "dht_harness"
CLI = f"{ROOT}.cli"


def dotted(path: Path) -> str:
    """``dht_harness.study.spec`` of src/dht_harness/study/spec.py, ``dht_harness.study`` of its __init__.py."""
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules():
    """Every module of the harness (subpackages included): dotted name -> (AST, is a package's __init__)."""
    return {
        dotted(p): (ast.parse(p.read_text(), str(p)), p.name == "__init__.py") for p in sorted(PACKAGE.rglob("*.py"))
    }


def targets(node, name: str, is_package: bool, names) -> list:
    """The harness modules an import statement of module ``name`` names (relative imports of any level and
    absolute ``dht_harness...`` ones; ``from P import x`` names P.x where that is a module, else P)."""

    def best(candidate: str):
        return candidate if candidate in names else None

    if isinstance(node, ast.Import):
        found = []
        for a in node.names:
            parts = a.name.split(".")
            if parts[0] == ROOT:
                # `import a.b.c` loads the deepest of them that is a module of ours
                found += [m for m in (".".join(parts[: k + 1]) for k in reversed(range(len(parts)))) if m in names][:1]
        return found
    if not isinstance(node, ast.ImportFrom):
        return []
    if node.level:
        package = name.split(".") if is_package else name.split(".")[:-1]
        base = package[: len(package) - (node.level - 1)]
        if not base:
            return []
        base = ".".join(base + ([node.module] if node.module else []))
    elif (node.module or "").split(".")[0] == ROOT:
        base = node.module
    else:
        return []
    out = [best(f"{base}.{a.name}") or best(base) for a in node.names]
    return sorted({m for m in out if m})


def ancestors(name: str) -> list:
    """The packages a module's import loads first: ``dht_harness.study`` for ``dht_harness.study.spec``."""
    parts = name.split(".")
    return [".".join(parts[:k]) for k in range(1, len(parts))]


def graph(mods=None):
    """Module -> the harness modules it imports (at module level or in a function), with the packages an
    import of a module in another package loads first (its __init__)."""
    mods = modules() if mods is None else mods
    edges = {m: set() for m in mods}
    for m, (tree, is_package) in mods.items():
        mine = set(ancestors(m)) | ({m} if is_package else set())
        for node in ast.walk(tree):
            for t in targets(node, m, is_package, mods):
                edges[m].add(t)
                edges[m].update(p for p in ancestors(t) if p in mods and p not in mine)
        edges[m].discard(m)
    return edges


def unit(name: str) -> str:
    """The node of the package graph a module belongs to: its subpackage (``dht_harness.study``), else the
    top-level module itself (``dht_harness.master``, ``dht_harness`` for the package's __init__)."""
    parts = name.split(".")
    return ".".join(parts[:2])


def package_graph(edges):
    """The module graph contracted to packages: an arrow between two packages where a module of one imports
    a module of the other."""
    out = {unit(m): set() for m in edges}
    for m, e in edges.items():
        out[unit(m)].update(unit(t) for t in e if unit(t) != unit(m))
    return out


def cycle(edges):
    """One import circle as a list of modules, or None."""
    state, stack = {}, []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for n in sorted(edges.get(m, ())):
            if state.get(n) == "open":
                return stack[stack.index(n) :] + [n]
            if n not in state:
                found = visit(n)
                if found:
                    return found
        state[m] = "done"
        stack.pop()
        return None

    for m in sorted(edges):
        if m not in state:
            found = visit(m)
            if found:
                return found
    return None


def test_no_import_circle():
    edges = graph()
    assert cycle(edges) is None, " -> ".join(cycle(edges))


def test_no_import_circle_among_packages():
    edges = package_graph(graph())
    assert {"dht_harness.run", "dht_harness.study", "dht_harness.calibrate", "dht_harness.report"} <= set(edges)
    assert cycle(edges) is None, " -> ".join(cycle(edges))


def test_the_graph_check_finds_a_circle():
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle({"a": {"b"}, "b": set()}) is None


def synthetic(sources, packages):
    """A module set from source texts: dotted name -> (AST, is a package's __init__)."""
    return {n: (ast.parse(src), n in packages) for n, src in sources.items()}


def test_the_graph_check_resolves_relative_imports_and_finds_a_circle_between_packages():
    # no circle among the modules, but study/ imports report/ and report/ imports study/
    mods = synthetic(
        {
            "dht_harness": "",
            "dht_harness.study": "",
            "dht_harness.study.spec": "from ..report import outputs\nfrom . import engines\n",
            "dht_harness.study.engines": "from .. import master\n",
            "dht_harness.report": "",
            "dht_harness.report.outputs": "",
            "dht_harness.report.html": "from ..study.engines import run_task\nimport dht_harness.master\n",
            "dht_harness.master": "",
        },
        packages={"dht_harness", "dht_harness.study", "dht_harness.report"},
    )
    edges = graph(mods)
    assert edges["dht_harness.study.spec"] == {
        "dht_harness.report",
        "dht_harness.report.outputs",
        "dht_harness.study.engines",
    }
    assert edges["dht_harness.study.engines"] == {"dht_harness.master"}
    assert edges["dht_harness.report.html"] == {"dht_harness.study", "dht_harness.study.engines", "dht_harness.master"}
    assert cycle(edges) is None
    assert cycle(package_graph(edges)) == ["dht_harness.report", "dht_harness.study", "dht_harness.report"]


def test_no_module_imports_the_command_line():
    edges = graph()
    assert CLI in edges
    assert [m for m, e in edges.items() if CLI in e and m != f"{ROOT}.__main__"] == []


def test_functions_import_only_third_party_libraries():
    std = set(sys.stdlib_module_names)
    found = []
    for m, (tree, _) in modules().items():
        for f in ast.walk(tree):
            if not isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for node in ast.walk(f):
                if isinstance(node, ast.ImportFrom) and (
                    node.level or (node.module or "").split(".")[0] in std | {ROOT}
                ):
                    found.append(f"{m}:{node.lineno}")
                elif isinstance(node, ast.Import) and any(a.name.split(".")[0] in std | {ROOT} for a in node.names):
                    found.append(f"{m}:{node.lineno}")
    # vehicle.py's tomllib (Python 3.11) with the tomli fallback of older versions is the one optional one
    assert [x for x in found if not x.startswith(f"{ROOT}.vehicle:")] == []
