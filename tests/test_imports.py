"""No import cycle between the package's modules: each module's top-level imports form a graph
without a cycle (a law's module imports the registry, the registry no law; the kernel's stages
import the layout, never the model).  Counting the deferred imports inside functions too, the
package's rooms (its sub-packages and top-level modules) import each other without a cycle, and
the kernel package is the ground floor: the hydro stages import it, never dynamics."""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "fmu_src" / "planing"


def _modules():
    mods = {}
    for f in ROOT.rglob("*.py"):
        if "native" in f.relative_to(ROOT).parts:      # (the FMU binary's Python side: standard library only)
            continue
        parts = f.relative_to(ROOT.parent).with_suffix("").parts
        mods[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return mods


def _imports(name, path, mods, deferred=False):
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = set()
    tree = ast.parse(path.read_text())
    for node in (ast.walk(tree) if deferred else tree.body):      # the module's top level only, or all
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            out |= {target} & set(mods)
            out |= {f"{target}.{a.name}" for a in node.names} & set(mods)
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names} & set(mods)
    return out - {name}


def _cycle(graph):
    """One import cycle of the graph, as a list of modules, or None."""
    state = {}

    def visit(v, path):
        state[v] = 1
        for w in sorted(graph[v]):
            if state.get(w) == 1:
                return path[path.index(w):] + [w]
            if w not in state:
                found = visit(w, path + [w])
                if found:
                    return found
        state[v] = 2
        return None

    for v in sorted(graph):
        if v not in state:
            found = visit(v, [v])
            if found:
                return found
    return None


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_no_import_cycle_between_the_packages_modules():
    mods = _modules()
    assert "planing.hydro.sections" in mods and "planing.dynamics.eom" in mods
    graph = {m: _imports(m, f, mods) for m, f in mods.items()}
    assert "planing.hydro.sections" in graph["planing.hydro.circle"]      # (the finder reads relative imports)
    assert _cycle(graph) is None, " -> ".join(_cycle(graph))


def _room(module):
    """planing.hydro.forces -> planing.hydro; planing.scenario -> planing.scenario."""
    return ".".join(module.split(".")[:2])


def test_no_cycle_between_the_packages_rooms_counting_deferred_imports():
    mods = _modules()
    rooms = {}
    for m, f in mods.items():
        rooms.setdefault(_room(m), set()).update(_room(t) for t in _imports(m, f, mods, deferred=True))
    graph = {r: deps - {r} for r, deps in rooms.items()}
    assert "planing.studies" in graph["planing.cli"]
    assert _cycle(graph) is None, " -> ".join(_cycle(graph))


def test_the_kernel_package_is_the_ground_floor_and_hydro_sits_under_dynamics():
    mods = _modules()
    deps = {m: {_room(t) for t in _imports(m, f, mods, deferred=True)} - {_room(m)} for m, f in mods.items()}
    for m, d in deps.items():
        if m.startswith("planing.kernel"):
            assert d <= {"planing.checks"}, (m, d)
        if m.startswith("planing.hydro"):
            assert d <= {"planing.kernel", "planing.checks", "planing.constants"}, (m, d)
    assert "planing.hydro" in deps["planing.dynamics.eom"] and "planing.kernel" in deps["planing.hydro.forces"]
