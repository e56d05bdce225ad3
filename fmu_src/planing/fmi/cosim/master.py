"""A co-simulation master on fmpy's low-level FMU2Slave API.

Fixed communication step; Gauss-Seidel (each component gets its sources' newest outputs before
it steps, in the order the components are listed) or Jacobi (every component steps on the
outputs of the previous communication point).  Connected values are transferred only when they
changed (wave components are constant in time: a hull with 64 x 5 connected wave inputs then
costs nothing per step).  A component that refuses a step (fmi2Discard / fmi2Error) stops the
run with the FMU's own logged reason.
"""
from __future__ import annotations

import sys

import time as _time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr
from fmpy import read_model_description
from fmpy.fmi2 import (FMU2Slave, calloc, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Real, fmi2ValueReference, free)

from ...core.checks import DefinitionError, require
from ..archive import check_fmus
from .system import System, enumeration_code

_EXTRACTED: dict[Path, str] = {}


class CosimError(RuntimeError):
    """A component refused a step or an input; the message holds the FMU's logged reason."""


def _extract(path: Path, field: str) -> str:
    """The FMU unpacked once per process and per content (a file rebuilt at the same path, a new
    GUID, is unpacked again) by the guarded unpacker (planing.fmi.archive.extract_fmu: every entry
    inside its folder, sizes bounded), into a folder removed when the process ends."""
    from ..archive import extract_fmu
    path = path.resolve()
    st = path.stat()
    key = (path, st.st_mtime_ns, st.st_size)
    if key not in _EXTRACTED:
        _EXTRACTED[key] = str(extract_fmu(path, field))
    return _EXTRACTED[key]


@dataclass
class Link:
    """One connection's variables of one type: the source's outputs into the destination's inputs
    (value references in pair order), with the values last sent (a transfer sends the changed ones)."""
    src: "Instance"
    dst: "Instance"
    type: str                   # "Real" | "Integer" | "Boolean" | "String"
    src_refs: list
    dst_refs: list
    last: list | None = None


@dataclass
class Instance:
    name: str
    md: object
    slave: FMU2Slave
    vars: dict = field(default_factory=dict)     # name -> ScalarVariable
    log: list = field(default_factory=list)


def _logger_callbacks(log: list):
    def logger(env, instance, status, category, message):
        log.append((status, (category or b"").decode(errors="replace"), (message or b"").decode(errors="replace")))
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    return cb


def _set(inst: Instance, name: str, value):
    v = inst.vars.get(name)
    if v is None:
        raise DefinitionError(f"{inst.name}: no variable {name!r} in {inst.md.modelName}")
    vr = [v.valueReference]
    s = inst.slave
    n_log = len(inst.log)
    try:
        if v.type == "Real":
            s.setReal(vr, [float(value)])
        elif v.type == "Enumeration":
            s.setInteger(vr, [enumeration_code(f"{inst.name}.{name}", items_of(v), value)])
        elif v.type == "Integer":
            s.setInteger(vr, [int(value)])
        elif v.type == "Boolean":
            s.setBoolean(vr, [bool(value)])
        else:
            s.setString(vr, [str(value)])
    except Exception as e:  # fmpy raises FMICallException on fmi2Error
        raise DefinitionError(f"{inst.name}.{name} = {value!r} refused: {_last(inst) or e}") from None
    errors = [m for st, _, m in inst.log[n_log:] if st >= 3]   # our FMUs log a refusal (see planing.fmi.base)
    if errors:    # a parameter the FMU refuses is bad input (exit 2), not a run that failed
        raise DefinitionError(errors[-1])


def items_of(v) -> list[tuple[str, str, str]]:
    """An fmpy Enumeration variable's items as (name, code, description)."""
    return [(i.name, i.value, i.description or "") for i in v.declaredType.items]


def _last(inst: Instance) -> str:
    return inst.log[-1][2] if inst.log else ""


class FmpyMaster:
    """Run a :class:`System` with fmpy.  ``run()`` returns an xarray Dataset of the records."""

    def __init__(self, system: System):
        self.system = system
        self.instances: list[Instance] = []
        self.links: list[Link] = []
        self._callbacks = []

    def setup(self):
        sysm = self.system
        check_fmus(sysm)
        for comp in sysm.components:
            path = sysm.fmu_path(comp)
            md = read_model_description(str(path))
            inst = Instance(comp.name, md, None)
            cb = _logger_callbacks(inst.log)
            self._callbacks.append(cb)
            slave = FMU2Slave(guid=md.guid, unzipDirectory=_extract(path, f"cosim.components[{comp.name}].fmu"),
                              modelIdentifier=md.coSimulation.modelIdentifier, instanceName=comp.name)
            slave.instantiate(callbacks=cb, loggingOn=True)
            inst.slave = slave
            inst.vars = {v.name: v for v in md.modelVariables}
            slave.setupExperiment(startTime=0.0)
            for k, v in comp.parameters.items():
                _set(inst, k, v)
            self.instances.append(inst)
        by_name = {i.name: i for i in self.instances}
        for conn in sysm.connections:
            src, dst = by_name[conn.src], by_name[conn.dst]
            outs = [n for n, v in src.vars.items() if v.causality == "output"]
            ins = [n for n, v in dst.vars.items() if v.causality == "input"]
            groups: dict[str, tuple[list, list]] = {}
            for a, b in sysm.pairs(conn, outs, ins):
                ta, tb = src.vars[a].type, dst.vars[b].type
                require(ta == tb, f"cosim.connections {conn.src}.{a} -> {conn.dst}.{b}", (ta, tb), "equal types")
                g = groups.setdefault(ta, ([], []))
                g[0].append(src.vars[a].valueReference)
                g[1].append(dst.vars[b].valueReference)
            for typ, (va, vb) in groups.items():
                self.links.append(Link(src, dst, typ, va, vb))
        for inst in self.instances:
            try:
                inst.slave.enterInitializationMode()
            except Exception:
                raise CosimError(f"{inst.name}: enterInitializationMode failed: {_last(inst)}") from None
        for inst in self.instances:  # sources first: components are listed in dependency order
            self._transfer_into(inst)
            try:
                inst.slave.exitInitializationMode()
            except Exception:
                raise CosimError(f"{inst.name}: initialisation failed: {_last(inst)}") from None
        for inst in self.instances:
            self._transfer_into(inst)

    def _get(self, inst, typ, vrs):
        s = inst.slave
        return {"Real": s.getReal, "Integer": s.getInteger, "Boolean": s.getBoolean}.get(typ, s.getString)(vrs)

    def _put(self, inst, typ, vrs, vals):
        s = inst.slave
        {"Real": s.setReal, "Integer": s.setInteger, "Boolean": s.setBoolean}.get(typ, s.setString)(vrs, vals)

    def _transfer(self, link: Link, vals=None):
        dst, typ, vb, last = link.dst, link.type, link.dst_refs, link.last
        if vals is None:
            vals = self._get(link.src, typ, link.src_refs)
        if last is not None and vals == last:
            return
        if last is None:
            sel_b, sel_v = vb, list(vals)
        else:
            idx = [i for i, (x, y) in enumerate(zip(vals, last)) if x != y]
            sel_b, sel_v = [vb[i] for i in idx], [vals[i] for i in idx]
        try:
            self._put(dst, typ, sel_b, sel_v)
        except Exception:
            raise CosimError(f"{dst.name}: input from {link.src.name} refused: {_last(dst)}") from None
        link.last = list(vals)

    def _transfer_into(self, inst):
        for link in self.links:
            if link.dst is inst:
                self._transfer(link)

    def run(self, progress: bool = False) -> xr.Dataset:
        if not self.instances:
            self.setup()
        sysm = self.system
        rec = self._record_plan()
        n = int(round(sysm.stop_time / sysm.step))
        out = np.full((n + 1, len(rec)), np.nan)
        times = np.arange(n + 1) * sysm.step
        self._sample(rec, out[0])
        clock = _time.perf_counter
        cpu = _time.thread_time      # (the FMUs run in this thread: their CPU time, whatever else runs)
        in_step = [0.0] * len(self.instances)   # wall time inside each component's doStep calls
        in_step_cpu = [0.0] * len(self.instances)   # and this thread's CPU time there
        t0 = clock()
        done = n
        error = None
        bar = progress_bar(sysm, "fmpy", progress)
        for k in range(n):
            t = k * sysm.step
            if sysm.algorithm == "jacobi":
                snap = [(link, self._get(link.src, link.type, link.src_refs)) for link in self.links]
                for link, vals in snap:
                    self._transfer(link, vals)
            for j, inst in enumerate(self.instances):
                if sysm.algorithm == "gauss_seidel":
                    self._transfer_into(inst)
                c0 = clock()
                p0 = cpu()
                try:
                    inst.slave.fmi2DoStep(inst.slave.component, t, sysm.step, 1)   # raises on non-OK
                except Exception:
                    error = CosimError(f"{inst.name} refused the step at t = {t:.6g} s: {_last(inst)}")
                    break
                finally:
                    in_step_cpu[j] += cpu() - p0
                    in_step[j] += clock() - c0
            if error:
                done = k
                break
            self._sample(rec, out[k + 1])
            bar.update()
        bar.close()
        wall = clock() - t0
        ds = self._dataset(rec, times[: done + 1], out[: done + 1])
        # wall_s: the stepping loop; doStep_wall_s_<component>: the time inside that component's
        # doStep calls (its model's computation time); master_overhead_s: the rest (transfers,
        # records, the loop itself); doStep_cpu_s_<component>: this thread's CPU time inside them (the
        # model's cost free of what else the machine runs: the verification's Tc)
        ds.attrs.update({"master": "fmpy", "algorithm": sysm.algorithm, "step_s": sysm.step, "wall_s": wall,
                         "master_overhead_s": wall - sum(in_step),
                         **{f"doStep_wall_s_{inst.name}": w for inst, w in zip(self.instances, in_step)},
                         **{f"doStep_cpu_s_{inst.name}": w for inst, w in zip(self.instances, in_step_cpu)}})
        if error:
            error.dataset = ds
            raise error
        return ds

    def _record_plan(self):
        """[(instance, type, [vrs], [column indices])] grouped per instance and type, so that one
        get call per FMU and type samples a communication point; and the column descriptions."""
        plan = []
        by_name = {i.name: i for i in self.instances}
        names = self.system.record or [f"{i.name}.{n}" for i in self.instances for n, v in i.vars.items()
                                       if v.causality == "output" and v.type == "Real"][:50]
        for full in names:
            comp, _, var = full.partition(".")
            require(comp in by_name and var in by_name[comp].vars, "cosim.record", full, "'component.variable' of the system")
            v = by_name[comp].vars[var]
            plan.append((by_name[comp], v, full))
        groups = {}
        for j, (inst, v, _) in enumerate(plan):
            g = groups.setdefault((inst.name, v.type), (inst, v.type, [], []))
            g[2].append(v.valueReference)
            g[3].append(j)
        self._groups = []
        for inst, typ, vrs, cols in groups.values():
            if typ == "Real":   # the hot path: raw fmi2GetReal into buffers allocated once
                cvr = (fmi2ValueReference * len(vrs))(*vrs)
                buf = (fmi2Real * len(vrs))()
                self._groups.append((inst, typ, (cvr, buf, np.frombuffer(buf, dtype=np.float64)), cols))
            else:
                self._groups.append((inst, typ, vrs, cols))
        return plan

    def _sample(self, plan, row):
        for inst, typ, vrs, cols in self._groups:
            if typ == "Real":
                cvr, buf, view = vrs
                inst.slave.fmi2GetReal(inst.slave.component, cvr, len(cvr), buf)
                row[cols] = view
            else:
                row[cols] = self._get(inst, typ, vrs)

    def _dataset(self, plan, times, data):
        ds = xr.Dataset(coords={"time": ("time", times, {"units": "s"})})
        for j, (inst, v, full) in enumerate(plan):
            ds[full] = ("time", data[:, j], {"units": v.unit or "", "long_name": v.description or ""})
        return ds

    def terminate(self):
        for inst in self.instances:
            try:
                inst.slave.terminate()
            except Exception:
                pass
            # free the instance but keep the shared library loaded: unloading a pythonfmu binary
            # while the interpreter lives on leaves dangling pointers, and a later host in the
            # same process (libcosim loading the same FMU) then crashes
            inst.slave.fmi2FreeInstance(inst.slave.component)
        self.instances = []
        self.links = []


def run_fmpy(system: System, progress: bool = False) -> xr.Dataset:
    """The system in the fmpy master; ``progress``: its simulated time as a bar on stderr (a terminal's)."""
    m = FmpyMaster(system)
    try:
        m.setup()
        return m.run(progress)
    finally:
        m.terminate()


def progress_bar(system: System, master: str, show: bool):
    """A master's simulated time as a tqdm bar on stderr, shown when asked and stderr is a terminal
    (a co-simulation's run: the verification's many short runs ask for none)."""
    import sys
    from tqdm import tqdm
    n = int(round(system.stop_time / system.step))
    return tqdm(total=n, desc=f"{master} co-simulation", unit_scale=system.step, file=sys.stderr,
                disable=None if show else True,     # (counted in steps, shown in simulated seconds)
                bar_format="{desc}: {n:.4g}/{total:.4g} simulated s |{bar}| {elapsed}<{remaining}")


def recorded_units(system: System) -> dict[str, str]:
    """The unit of each recorded variable ('comp.var' -> its FMU's unit, '' where it declares none),
    read from the components' model descriptions (libcosim's and Ecos's records carry none; the
    archives were checked when the run began, planing.fmi.archive.check_fmus)."""
    units = {}
    by_comp = {c.name: c for c in system.components}
    descriptions = {}
    for full in system.record:
        comp, _, var = full.partition(".")
        if comp not in by_comp:
            continue
        if comp not in descriptions:
            descriptions[comp] = {v.name: v.unit or "" for v in
                                  read_model_description(str(system.fmu_path(by_comp[comp]))).modelVariables}
        units[full] = descriptions[comp].get(var, "")
    return units
