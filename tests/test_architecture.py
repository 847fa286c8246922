"""The package's layers, read from its source (ast): no import runs up a floor,
no modules import each other in a circle (DESIGN.md, "Layers").

Floors, bottom up: the root modules (errors, logs, bags, urdf, assets) ← systems ←
effects ← diagrams ← optimisation, learning ← cli. Imports inside functions count
as much as those at the top of a module.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FLOORS = {"systems": 1, "effects": 2, "diagrams": 3, "optimisation": 4, "learning": 4,
          "cli": 5}
OUTSIDE = {"tests", "benchmarks", "build", "dist", ".venv", "docs", "examples", "out"}


def _Modules() -> dict[str, Path]:
    modules = {}
    for path in ROOT.rglob("*.py"):
        relative = path.relative_to(ROOT)
        if relative.parts[0] in OUTSIDE or relative.parts[0].startswith("."):
            continue
        parts = ("drakeloop", *relative.with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        modules[".".join(parts)] = path
    return modules


def _Resolve(name, modules):
    while name not in modules and "." in name:
        name = name.rsplit(".", 1)[0]
    return name if name in modules else None


def ImportGraph() -> dict[str, set[str]]:
    """module → the drakeloop modules it imports (ancestor packages left out:
    Python imports them anyway, and they import nothing of their children)."""
    modules = _Modules()
    graph = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        targets = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                candidates = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = package.split(".")[:len(package.split(".")) - node.level + 1]
                    base = ".".join(up + ([node.module] if node.module else []))
                # `from pkg import sub` imports the module pkg.sub if there is one
                candidates = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in
                              modules else base for alias in node.names]
            else:
                continue
            for candidate in candidates:
                target = _Resolve(candidate, modules) if candidate.startswith(
                    "drakeloop") else None
                if target and target != name and not name.startswith(target + "."):
                    targets.add(target)
        graph[name] = targets
    return graph


def Floor(module: str) -> int:
    parts = module.split(".")
    return FLOORS.get(parts[1], 0) if len(parts) > 1 else 0


def _Cycles(graph):
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def Visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                Visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            Visit(v)
    return out


def test_the_graph_is_read_from_the_source():
    graph = ImportGraph()
    # known edges, one per floor boundary, seen in the files themselves
    assert "drakeloop.effects" in graph["drakeloop.diagrams.joint.joint_loop"]
    assert "drakeloop.systems.effects.joint_friction" in graph[
        "drakeloop.effects.friction"]
    assert "drakeloop.errors" in graph["drakeloop.logs"]
    assert len(graph) > 100


def test_no_import_runs_up_a_floor():
    upward = [f"{a} -> {b}" for a, targets in ImportGraph().items() for b in targets
              if Floor(b) > Floor(a)]
    assert upward == []


def test_no_modules_import_each_other_in_a_circle():
    assert _Cycles(ImportGraph()) == []


def test_the_circle_finder_finds_a_circle():
    assert _Cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [
        ["a", "b", "c"]]


@pytest.mark.parametrize("module", ["drakeloop.systems.controllers.force_regulator",
                                    "drakeloop.effects.friction"])
def test_floors_are_named_by_the_top_folder(module):
    assert Floor(module) == FLOORS[module.split(".")[1]]
