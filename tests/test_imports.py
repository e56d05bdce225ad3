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
    assert "planing.core.hydro.sections" in mods and "planing.core.dynamics.eom" in mods
    graph = {m: _imports(m, f, mods) for m, f in mods.items()}
    assert "planing.core.hydro.sections" in graph["planing.core.hydro.circle"]      # (the finder reads relative imports)
    assert _cycle(graph) is None, " -> ".join(_cycle(graph))


def _room(module):
    """planing.core.hydro.forces -> planing.core.hydro; planing.app.scenario -> planing.app.scenario
    (a sub-package or a module of one of the three rooms)."""
    parts = module.split(".")
    return ".".join(parts[:3] if len(parts) > 2 and parts[1] in FLOORS else parts[:2])


# the package's three rooms, from the ground up: an import points down or sideways, never up
FLOORS = {"core": 1, "fmi": 2, "app": 3}


def _floor(module):
    parts = module.split(".")
    return FLOORS.get(parts[1], 0) if len(parts) > 1 else 0


def test_the_package_is_three_rooms_whose_imports_point_down():
    """planing/ holds the core (the compiled model and what it reads), the FMI shell (the FMU slaves,
    the binary, the build, the masters) and the application (scenarios, studies, plots, the command
    line), and beside them only the package's __init__ (its hashes and compiled cache) and its body
    files.  Counting deferred imports, the core imports neither the shell nor the application, the
    shell not the application, and the root nothing."""
    assert sorted(p.name for p in ROOT.iterdir() if p.name != "__pycache__") == [
        "__init__.py", "app", "core", "fmi", "models"]
    mods = _modules()
    up = [(m, t) for m, f in mods.items() for t in _imports(m, f, mods, deferred=True)
          if _floor(t) > _floor(m) or (m == "planing" and t != m)]
    assert up == [], "imports pointing up: " + ", ".join(f"{m} -> {t}" for m, t in up)
    assert any(t.startswith("planing.core") for t in _imports("planing.fmi.hull", mods["planing.fmi.hull"], mods))


def test_no_cycle_between_the_packages_rooms_counting_deferred_imports():
    mods = _modules()
    rooms = {}
    for m, f in mods.items():
        rooms.setdefault(_room(m), set()).update(_room(t) for t in _imports(m, f, mods, deferred=True))
    graph = {r: deps - {r} for r, deps in rooms.items()}
    assert "planing.app.studies" in graph["planing.app.cli"] and "planing.core.hydro" in graph["planing.core.dynamics"]
    assert _cycle(graph) is None, " -> ".join(_cycle(graph))


def test_the_kernel_package_is_the_ground_floor_and_hydro_sits_under_dynamics():
    mods = _modules()
    deps = {m: {_room(t) for t in _imports(m, f, mods, deferred=True)} - {_room(m)} for m, f in mods.items()}
    assert deps["planing"] == set()     # (the package's root: the compiled cache's place, importing nothing)
    for m, d in deps.items():
        if m.startswith("planing.core.kernel"):
            assert d <= {"planing.core.checks", "planing"}, (m, d)
        if m.startswith("planing.core.hydro"):
            assert d <= {"planing.core.kernel", "planing.core.checks", "planing.core.constants", "planing"}, (m, d)
    assert "planing.core.hydro" in deps["planing.core.dynamics.eom"] and "planing.core.kernel" in deps["planing.core.hydro.forces"]


# --- what a command loads before it refuses its input (issue 38: a refusal within a second) -------

HEAVY = ("numba", "scipy", "xarray", "matplotlib", "dask", "distributed", "jsbsim", "fmpy", "libcosimpy")

PROBE = r"""
import sys, contextlib, io
from planing.app.cli import main
with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
    try:
        code = main(sys.argv[1:])
    except SystemExit as e:     # (--help)
        code = e.code
print(code, *sorted({m.split(".")[0] for m in sys.modules} & set(sys.argv[0].split(","))))
"""


def test_a_refusal_or_a_help_text_loads_no_heavy_library(tmp_path):
    """--help, a missing scenario or signals file and an unknown key are answered before the compiled
    core, scipy, xarray, the plots, Dask, JSBSim or the FMI hosts load (each a few tenths of a second
    to seconds of a command's start), and `import planing` hashes no source."""
    import subprocess
    import sys
    bad = tmp_path / "bad.toml"
    bad.write_text('[scenario]\nkind = "regular"\nhull = "FridsmaB"\nbogus = 1\n')
    cases = [(["--help"], 0), (["run", "--help"], 0), (["run", str(tmp_path / "missing.toml")], 2),
             (["verify", str(tmp_path / "missing.toml")], 2), (["run", str(bad)], 2),
             (["experiment", str(tmp_path / "missing.csv"), "--model-mass", "1"], 2)]
    for argv, code in cases:
        r = subprocess.run([sys.executable, "-c", PROBE.replace("sys.argv[0]", repr(",".join(HEAVY))), *argv],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        assert r.stdout.split() == [str(code)], (argv, r.stdout)
    r = subprocess.run([sys.executable, "-c", "import planing, sys; print('SOURCE_HASH' in vars(planing), "
                        "'KERNEL_HASH' in vars(planing), 'numba' in sys.modules)"], capture_output=True, text=True,
                       timeout=60)
    assert r.stdout.split() == ["False", "False", "False"], r.stderr
    import planing
    assert len(planing.SOURCE_HASH) == len(planing.KERNEL_HASH) == 16


def test_every_compiled_function_is_cached_under_the_kernels_hash():
    """Every module that caches a compiled function is one of planing.KERNEL_FILES (its source and
    the globals numba freezes into the code key the cache: an edit of a row number serves no stale
    kernel) and imports kernel.fast before its first definition (which points numba's cache at the
    package's own place); a module outside the list caches nothing."""
    import re
    import planing
    listed = {f for p in planing.KERNEL_FILES for f in ROOT.glob(p)}
    assert ROOT / "core" / "kernel" / "layout.py" in listed and ROOT / "core" / "kernel" / "fast.py" in listed
    for f in ROOT.rglob("*.py"):
        src = f.read_text()
        first = re.search(r"@njit\([^)]*cache=True", src)
        if first is None:
            continue
        assert f in listed, f"{f.relative_to(ROOT)} caches compiled code but is not in KERNEL_FILES"
        if f.name != "fast.py":
            fast = re.search(r"from \.+(kernel\.)?fast import|from \.+kernel import fast", src)
            assert fast and fast.start() < first.start(), f"{f.relative_to(ROOT)} defines a cached function before " \
                                                          "importing kernel.fast"


def _relative_imports(f: Path) -> set[Path]:
    """The package's files a module imports (relative imports, top level or inside functions)."""
    out = set()
    for node in ast.walk(ast.parse(f.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level > 0:
            base = f.parent
            for _ in range(node.level - 1):
                base = base.parent
            target = base.joinpath(*node.module.split(".")) if node.module else base
            names = [target / a.name for a in node.names] if node.module is None else []
            for cand in [target, *names]:
                if cand.with_suffix(".py").exists():
                    out.add(cand.with_suffix(".py"))
                elif (cand / "__init__.py").exists():
                    out.add(cand / "__init__.py")
    return out


def test_what_the_compiled_kernel_can_read_at_compile_time_is_in_its_hashed_files():
    """numba freezes the globals a compiled function reads (row numbers, flags, the functions it
    calls) into its cached code: every module of planing.KERNEL_FILES imports only modules of that
    list (the import closure stays inside the hashed files), so no edit outside them can change a
    compiled kernel, and every edit inside them changes the cache's key."""
    import planing
    listed = {f for p in planing.KERNEL_FILES for f in ROOT.glob(p)}
    for f in sorted(listed):
        outside = sorted(str(g.relative_to(ROOT)) for g in _relative_imports(f) - listed)
        assert not outside, f"{f.relative_to(ROOT)} (hashed) imports {outside}, not among planing.KERNEL_FILES"


def test_an_edit_of_a_layout_row_changes_the_compiled_caches_key(tmp_path):
    """A copy of the package whose kernel/layout.py has one row number changed hashes to another
    KERNEL_HASH (its compiled cache is another folder); an edit of a file outside the kernel's
    (the command line) leaves the key as it is."""
    import re
    import shutil
    import subprocess
    import sys
    copy = tmp_path / "planing"
    shutil.copytree(ROOT, copy, ignore=shutil.ignore_patterns("__pycache__", "models"))
    probe = ("import sys; sys.path.insert(0, sys.argv[1]); import planing; "
             "print(planing.KERNEL_HASH, planing.SOURCE_HASH)")

    def hashes():
        r = subprocess.run([sys.executable, "-c", probe, str(tmp_path)], capture_output=True, text=True, timeout=60,
                           cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        return r.stdout.split()
    k0, s0 = hashes()
    cli = copy / "app" / "cli.py"
    cli.write_text(cli.read_text() + "\n# an edit outside the kernel\n")
    k1, s1 = hashes()
    assert k1 == k0 and s1 != s0
    layout = copy / "core" / "kernel" / "layout.py"
    text = layout.read_text()
    m = re.search(r"^(S_[A-Z_]+) = (\d+)", text, re.M)
    assert m, "no state row in kernel/layout.py"
    layout.write_text(text.replace(m.group(0), f"{m.group(1)} = {int(m.group(2)) + 100}", 1))
    k2, _ = hashes()
    assert k2 != k0
