"""A co-simulation system as data: components (an FMU and its parameters), connections, the
communication step and stop time, what to record.  Read from a scenario's [cosim] table:

    [cosim]
    step = 0.01                 # communication step (s)
    stop_time = 100.0           # s
    algorithm = "gauss_seidel"  # or "jacobi" (the fmpy master); libcosim runs fixedStep
    fmu_dir = "build/fmus"      # where the FMUs are (built there when missing)
    record = ["hull.zG", "hull.theta", "hull.a_cg", "hull.a_bow", "waves.eta_probe"]

    [[cosim.components]]
    name = "waves"
    fmu = "RegularWave"         # an FMU name in fmu_dir, or a path to a .fmu
    parameters = { height = 0.0254, wavelength = 3.429 }

    [[cosim.connections]]
    from = "waves"
    to = "hull"
    variables = "wave.*"        # equal names, glob; or a list of names, or "out_name -> in_name" pairs
"""
from __future__ import annotations

import fnmatch
import re
from dataclasses import dataclass, field
from pathlib import Path

from ...core.checks import DefinitionError, Key, check_folder, check_table, keys_of, require

ALGORITHMS = ("gauss_seidel", "jacobi")
MAX_COMMUNICATION_STEPS = 10_000_000   # stop_time / step: the records are kept in memory
MAX_RECORD_BYTES = 2 * 1024 ** 3        # one master's record (steps x recorded variables x 8 bytes), as a native run's
DEFAULT_RECORDED = 50                   # variables recorded when cosim.record is empty (the first 50 Real outputs)
# a system's table ([cosim] of a scenario), declared once (planing.core.checks.Key; the lists and tables
# are checked by system_from_dict)
SYSTEM_KEYS = keys_of(
    Key("step", "real", 0.01, "s", 0.0, None, True, description="the communication step"),
    Key("stop_time", "real", 10.0, "s", 0.0, None, True, description="a whole number of steps"),
    Key("algorithm", "string", "gauss_seidel", choices=ALGORITHMS, description="the master's exchange"),
    Key("fmu_dir", "path", "build/fmus", description="the FMUs (built when missing)"),
    Key("record", "list", [], description="component.variable names (none: the first 50 Real outputs)"),
    Key("components", "tables", None, description="[[cosim.components]]: name, fmu, parameters"),
    Key("connections", "tables", [], description="[[cosim.connections]]: from, to, variables"))
COMPONENT_FIELDS = ("name", "fmu", "parameters")      # a [[cosim.components]] table's keys
# a component's name: an identifier every SSP importer takes (OMSimulator refuses "planing-system"
# as "not a valid ident"), at most 64 characters
IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}")
CONNECTION_FIELDS = ("from", "to", "variables")       # a [[cosim.connections]] table's


def enumeration_code(where: str, items, value) -> int:
    """The code of an FMI Enumeration's item ``value``: its name, the choice it describes (the
    text the project's scenarios write, e.g. "heave-pitch" for the item heave_pitch) or its code;
    ``items``: (name, code, description) of each.  Any other value is refused naming them all."""
    for name, code, text in items:
        if isinstance(value, str) and value in (name, text):
            return int(code)
        if isinstance(value, int) and not isinstance(value, bool) and value == int(code):
            return int(code)
    raise DefinitionError(f"{where} = {value!r}: must be one of " + ", ".join(
        f"{text or name!r} ({code})" for name, code, text in items))


@dataclass
class Component:
    name: str
    fmu: str
    parameters: dict = field(default_factory=dict)


@dataclass
class Connection:
    src: str
    dst: str
    variables: list[str] | str  # glob pattern, list of names, or list of "a -> b"


@dataclass
class System:
    components: list[Component]
    connections: list[Connection]
    step: float
    stop_time: float
    algorithm: str = "gauss_seidel"
    fmu_dir: Path = Path("build/fmus")
    record: list[str] = field(default_factory=list)

    @staticmethod
    def names_a_file(comp: Component) -> bool:
        """Whether the component's ``fmu`` is a path (a .fmu file, or any name with a folder or a
        suffix: a device or a link is then refused as the file it names) rather than an FMU's name."""
        p = Path(comp.fmu)
        return bool(p.suffix) or len(p.parts) > 1

    def fmu_path(self, comp: Component) -> Path:
        return Path(comp.fmu) if self.names_a_file(comp) else self.fmu_dir / f"{comp.fmu}.fmu"

    def pairs(self, conn: Connection, outputs: list[str], inputs: list[str]) -> list[tuple[str, str]]:
        """The (output name, input name) pairs of a connection, given the two FMUs' variables."""
        v = conn.variables
        if isinstance(v, str):
            out = [(n, n) for n in outputs if fnmatch.fnmatchcase(n, v) and n in inputs]
        else:
            out = []
            for item in v:
                a, _, b = item.partition("->")
                a, b = a.strip(), (b.strip() or a.strip())
                require(a in outputs, f"cosim.connections {conn.src}->{conn.dst}", a, f"an output of {conn.src}")
                require(b in inputs, f"cosim.connections {conn.src}->{conn.dst}", b, f"an input of {conn.dst}")
                out.append((a, b))
        require(bool(out), f"cosim.connections {conn.src}->{conn.dst}", v, "matching at least one output/input pair")
        return out


def system_from_dict(d: dict, base: Path | None = None) -> System:
    require(isinstance(d, dict), "cosim", d, "a table")
    for k in d:
        require(k in SYSTEM_KEYS, f"cosim.{k}", d[k], f"a known key of [cosim]: {sorted(SYSTEM_KEYS)}")
    check_table(d, SYSTEM_KEYS, "cosim")        # (the folder, record, components, connections: below)
    step, stop = float(SYSTEM_KEYS["step"].get(d)), float(SYSTEM_KEYS["stop_time"].get(d))
    require(step <= stop, "cosim.step", step, f"<= cosim.stop_time = {stop} s (at least one communication step)")
    require(stop / step <= MAX_COMMUNICATION_STEPS, "cosim.stop_time", stop,
            f"at most {MAX_COMMUNICATION_STEPS:.0e} communication steps of {step} s (the record is kept in memory)")
    n = round(stop / step)
    require(abs(n * step - stop) <= 1e-9 * stop, "cosim.stop_time", stop,
            f"a whole number of communication steps of {step} s (the run would end at {n * step:.12g} s, not at it)")
    alg = SYSTEM_KEYS["algorithm"].get(d)
    comps = []
    for i, c in enumerate(d.get("components", [])):
        require(isinstance(c, dict) and isinstance(c.get("name"), str) and isinstance(c.get("fmu"), str),
                f"cosim.components[{i}]", c, "a table with name and fmu")
        for k in c:
            require(k in COMPONENT_FIELDS, f"cosim.components[{i}].{k}", c[k], f"one of {list(COMPONENT_FIELDS)}")
        require(IDENTIFIER.fullmatch(c["name"]) is not None, f"cosim.components[{i}].name", c["name"],
                "an identifier: a letter or _, then letters, digits or _ (at most 64; SSP importers take no other)")
        require(isinstance(c.get("parameters", {}), dict), f"cosim.components[{i}].parameters", c.get("parameters"),
                "a table")
        comps.append(Component(c["name"], c["fmu"], dict(c.get("parameters", {}))))
    require(bool(comps), "cosim.components", d.get("components"), "at least one component")
    names = [c.name for c in comps]
    require(len(set(names)) == len(names), "cosim.components", names, "unique names")
    conns = []
    for i, c in enumerate(SYSTEM_KEYS["connections"].get(d)):
        require(isinstance(c, dict) and c.get("from") in names and c.get("to") in names, f"cosim.connections[{i}]", c,
                f"a table with from/to naming components {names}")
        for k in c:
            require(k in CONNECTION_FIELDS, f"cosim.connections[{i}].{k}", c[k], f"one of {list(CONNECTION_FIELDS)}")
        conns.append(Connection(c["from"], c["to"], c.get("variables", "*")))
    fmu_dir = SYSTEM_KEYS["fmu_dir"].get(d)
    require(isinstance(fmu_dir, str) and fmu_dir, "cosim.fmu_dir", fmu_dir, "a folder name")
    fmu_dir = Path(fmu_dir)
    if base is not None and not fmu_dir.is_absolute():
        fmu_dir = (base / fmu_dir) if (base / fmu_dir).exists() or (base / fmu_dir).is_symlink() else fmu_dir
    check_folder(fmu_dir, "cosim.fmu_dir")     # (a device, a FIFO or a link loop refused by name)
    rec = SYSTEM_KEYS["record"].get(d)
    require(isinstance(rec, list), "cosim.record", rec, "a list of 'component.variable'")
    size = (int(stop / step) + 1) * max(len(rec) or DEFAULT_RECORDED, 1) * 8
    require(size <= MAX_RECORD_BYTES, "cosim.record", f"{len(rec) or DEFAULT_RECORDED} variables x "
            f"{int(stop / step) + 1} communication points", f"a record of at most {MAX_RECORD_BYTES / 1024 ** 3:g} GiB "
            f"(this one would take {size / 1024 ** 3:.3g} GiB before the first step): record fewer variables or "
            "take longer steps")
    return System(comps, conns, float(step), float(stop), alg, fmu_dir, list(rec))
