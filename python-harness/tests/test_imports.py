"""The harness's modules as a graph with arrows one way: no import circle among them, no module imports the
command line (cli.py only parses and dispatches), and no function imports a module of the harness or of the
standard library (deferred imports are kept for third-party libraries a command may not need: matplotlib,
Dask distributed, pymoo, SALib, plotly, pyarrow, FMPy's SSP reader). Checked on the source, without
importing it."""

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "dht_harness"


def modules():
    return {p.stem: ast.parse(p.read_text(), str(p)) for p in sorted(PACKAGE.glob("*.py"))}


def imported(node, names):
    """The harness modules a relative import statement names."""
    if not isinstance(node, ast.ImportFrom) or node.level != 1:
        return []
    if node.module:
        return [node.module.split(".")[0]] if node.module.split(".")[0] in names else []
    return [a.name for a in node.names if a.name in names]


def graph():
    mods = modules()
    edges = {m: set() for m in mods}
    for m, tree in mods.items():
        for node in ast.walk(tree):
            edges[m].update(imported(node, mods))
    return edges


def cycle(edges):
    """One import circle as a list of modules, or None."""
    state, stack = {}, []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for n in sorted(edges[m]):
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


def test_the_graph_check_finds_a_circle():
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle({"a": {"b"}, "b": set()}) is None


def test_no_module_imports_the_command_line():
    edges = graph()
    assert [m for m, e in edges.items() if "cli" in e and m != "__main__"] == []


def test_functions_import_only_third_party_libraries():
    std = set(sys.stdlib_module_names)
    found = []
    for m, tree in modules().items():
        for f in ast.walk(tree):
            if not isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for node in ast.walk(f):
                if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").split(".")[0] in std):
                    found.append(f"{m}.py:{node.lineno}")
                elif isinstance(node, ast.Import) and any(a.name.split(".")[0] in std for a in node.names):
                    found.append(f"{m}.py:{node.lineno}")
    # vehicle.py's tomllib (Python 3.11) with the tomli fallback of older versions is the one optional one
    assert [x for x in found if not x.startswith("vehicle.py")] == []
