"""Test helpers: a thin FMU harness over fmpy's FMU2Slave (variables by name, captured log)
and an in-process slave instance (the slave class itself, no FMU binary in between)."""
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from planing.fmi.cosim.master import _logger_callbacks


class Slave:
    """A thin test harness over fmpy's FMU2Slave with variables by name and a captured log."""

    _dirs = {}

    def __init__(self, path, name="inst", **params):
        self.md = read_model_description(str(path))
        if path not in Slave._dirs:
            Slave._dirs[path] = extract(str(path))
        self.log = []
        self.cb = _logger_callbacks(self.log)
        self.s = FMU2Slave(guid=self.md.guid, unzipDirectory=Slave._dirs[path],
                           modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.s.instantiate(callbacks=self.cb, loggingOn=True)
        self.v = {v.name: v for v in self.md.modelVariables}
        self.s.setupExperiment(startTime=0.0)
        # the statuses of setting the parameters (3: refused, fmi2Error), for the tests of refusals
        self.set_status = {k: self.try_set(k, val) for k, val in params.items()}

    def set(self, name, value):
        """Set by name; an Enumeration by its item's name, the choice it describes, or any code as
        given (a text of no item sends the code 0: the refusal is the FMU's)."""
        v = self.v[name]
        if v.type == "Enumeration" and not isinstance(value, int):
            from planing.fmi.cosim.master import items_of
            from planing.fmi.cosim.system import enumeration_code
            from planing.core.checks import DefinitionError
            try:
                value = enumeration_code(name, items_of(v), value)
            except DefinitionError:
                value = 0
        f = {"Real": self.s.setReal, "Integer": self.s.setInteger, "Boolean": self.s.setBoolean,
             "String": self.s.setString, "Enumeration": self.s.setInteger}[v.type]
        f([v.valueReference], [value])

    def try_set(self, name, value) -> int:
        """set, returning the FMI status (0 OK, 3 fmi2Error for a refused value) instead of raising."""
        from fmpy.fmi1 import FMICallException
        try:
            self.set(name, value)
            return 0
        except FMICallException as e:
            return e.status

    def try_init(self) -> int:
        """init, returning the FMI status of the failing call (0: initialised)."""
        from fmpy.fmi1 import FMICallException
        try:
            self.init()
            return 0
        except FMICallException as e:
            return e.status

    def get_any(self, name):
        """Any variable's value (Real, Integer, Boolean or String) by name."""
        v = self.v[name]
        if v.type == "Enumeration":         # (the choice its item describes)
            code = self.s.getInteger([v.valueReference])[0]
            return next(i.description or i.name for i in v.declaredType.items if int(i.value) == code)
        f = {"Real": self.s.getReal, "Integer": self.s.getInteger, "Boolean": self.s.getBoolean,
             "String": self.s.getString}[v.type]
        return f([v.valueReference])[0]

    def get(self, *names):
        out = []
        for n in names:
            v = self.v[n]
            f = {"Real": self.s.getReal, "Integer": self.s.getInteger}[v.type]
            out.append(f([v.valueReference])[0])
        return out if len(out) > 1 else out[0]

    def init(self):
        self.s.enterInitializationMode()
        self.s.exitInitializationMode()
        return self

    def free(self):
        self.s.terminate()
        self.s.fmi2FreeInstance(self.s.component)


def set_wave(sl, w):
    sl.set("wave.n", w.n)
    for i in range(w.n):
        for f in ("a", "omega", "k", "phase", "heading"):
            sl.set(f"wave.{f}[{i + 1}]", float(getattr(w, f)[i]))


def python_slave(cls, resources, name="py", **params):
    """An instance of a slave class as pythonfmu would make it, its parameters set by name
    through the same setters the FMU's fmi2Set* calls reach."""
    inst = cls(instance_name=name, resources=str(resources))
    by_name = {v.name: v for v in inst.vars.values()}
    for k, value in params.items():
        by_name[k].setter(value)
    return inst


def distributions_needed(dist: str) -> list[str]:
    """dist and every distribution it needs (its requirements without extras, transitively), as
    installed in this Python."""
    import re
    from importlib import metadata
    seen, todo = [], [dist]
    while todo:
        d = todo.pop()
        if d.lower() in (s.lower() for s in seen):
            continue
        try:
            reqs = metadata.requires(d) or []
        except metadata.PackageNotFoundError:
            continue          # (a requirement for another platform or Python, not installed here)
        seen.append(d)
        for r in reqs:
            if "extra ==" in r:
                continue
            marker = r.split(";", 1)[1] if ";" in r else ""
            if marker and not _marker_holds(marker):
                continue
            todo.append(re.match(r"[A-Za-z0-9._-]+", r).group(0))
    return seen


def _marker_holds(marker: str) -> bool:
    """A requirement's environment marker, for the markers fmpy's requirements carry (python and
    platform versions); an unknown one is taken as holding."""
    try:
        from packaging.markers import Marker
        return Marker(marker).evaluate()
    except Exception:
        return True


def venv_with_only(dest, dist: str):
    """A virtual environment at dest whose Python finds dist and what it needs, and nothing else of
    this environment: made without pip, the distributions' installed files linked into one folder
    named by a .pth (no network, about a second).  Its python executable."""
    import os
    import subprocess
    import sys
    import sysconfig
    from importlib import metadata
    from pathlib import Path
    dest = Path(dest)
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(dest)], check=True)
    only = dest / "only"
    only.mkdir()
    site = Path(sysconfig.get_paths()["purelib"])
    for d in distributions_needed(dist):
        for f in metadata.distribution(d).files or []:
            top = f.parts[0]
            if top in ("..", "__pycache__") or top.endswith(".pth"):      # (scripts, caches, path hooks)
                continue
            target = only / top
            if not target.exists() and (site / top).exists():
                os.symlink(site / top, target)
    py = dest / "bin" / "python"
    purelib = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    Path(purelib, "only.pth").write_text(str(only) + "\n")
    return py


def live_processes(*, parent: int | None = None, group: int | None = None) -> list[int]:
    """The live (not zombie) processes whose parent is ``parent`` or whose process group is ``group``,
    from /proc (the FMUs' workers among them)."""
    import os
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    state, ppid, pgrp = f.read().rsplit(")", 1)[1].split()[:3]
            except (OSError, ValueError):
                continue
            if state != "Z" and (int(ppid) == parent or int(pgrp) == group):
                out.append(int(d))
    return out
