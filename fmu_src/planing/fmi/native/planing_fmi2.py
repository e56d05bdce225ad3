"""The Python side of the project's FMI 2.0 binary (fmi2_python.c): one :class:`Instance` per
fmi2Instantiate, holding the FMU's slave (a pythonfmu ``Fmi2Slave`` subclass of the slave script
in resources/).  Standard library only; shipped in every FMU's resources/ and run by the binary.

What it adds to the slave, for every FMU alike:
- the FMI 2.0 status of each call: the worst of what the slave returned and of the messages it
  logged during the call (a refused value logged at error makes the setter return fmi2Error), an
  exception is fmi2Error with its message;
- the FMI 2.0 call sequence (doStep only after initialisation and before terminate, a step that
  starts where the last one ended unless a state was set, finite times and a positive step);
- the slave's states behind integer handles, serialised with the slave's own serialiser;
- the messages, handed to the binary one by one (``pop_log``): status digit, category, NUL, text.

The binary passes value references and values as memoryviews over the host's arrays (read-only
for the inputs, writable for the outputs), valid for the call only.
"""
import importlib.util
import json
import math
import os
import struct
import sys
import traceback

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
# What every call of this adapter returns to the binary, one integer: the FMI status in the low bits
# (STATUS_BITS), HAS_LOGS when messages wait (pop_log), the bit INTERRUPTED_BIT when a
# KeyboardInterrupt stopped the call; a state's handle in the bits from HANDLE_SHIFT up.  The binary
# is compiled with these very numbers (planing.fmi.build writes them as its planing_abi.h).
ABI = {"STATUS_BITS": 3, "HAS_LOGS": 8, "HANDLE_SHIFT": 4, "INTERRUPTED_BIT": 40}
HAS_LOGS = ABI["HAS_LOGS"]
HANDLE_SHIFT = ABI["HANDLE_SHIFT"]
INTERRUPTED = 1 << ABI["INTERRUPTED_BIT"]     # the binary hands a KeyboardInterrupt back to the host
MAX_TIME = 1e9            # s (32 years): a simulation time beyond it leaves a wave's phase omega t without digits
STARTED, INITIALISING, STEPPING, TERMINATED = "instantiated", "initialisation mode", "stepping", "terminated"
_STRUCTS = {"I": {}, "i": {}, "d": {}}   # struct.Struct of n values, per type code and count


def _fmt(code, n):
    cache = _STRUCTS[code]
    f = cache.get(n)
    if f is None:
        f = cache[n] = struct.Struct("=%d%s" % (n, code))
    return f


def _slave_class(resources, module):
    """Execute the slave script resources/<module>.py anew (its loader points the FMU's bundled
    package at this unpacked folder) and return its deepest Fmi2Slave subclass."""
    if resources not in sys.path:
        sys.path.insert(0, resources)
    spec = importlib.util.spec_from_file_location(module, os.path.join(resources, module + ".py"))
    mod = importlib.util.module_from_spec(spec)
    sys.modules[module] = mod
    spec.loader.exec_module(mod)
    base = sys.modules["pythonfmu"].Fmi2Slave
    found = [v for v in vars(mod).values() if isinstance(v, type) and issubclass(v, base) and v.__module__ == module]
    if not found:
        raise ImportError("%s.py defines no Fmi2Slave subclass" % module)
    return max(found, key=lambda c: len(c.__mro__))


class Instance:
    """One FMU instance behind the binary's calls."""

    def __init__(self, resources, instance_name, guid, name, visible, logging_on):
        self.logs = []
        self.strbuf = b""
        self.blob = b""
        self.states = {}
        self.next_state = 1
        self.logging_on = bool(logging_on)
        self.phase = STARTED
        self.time = None          # where the next step must start (None: anywhere, after a state was set)
        self.last_good = 0.0
        self.failed = ""
        self.lacks = False        # the instantiation failed for want of a package or a newer Python
        self.discarded = False
        self.interrupt = False
        self.resources = resources
        self.name = instance_name
        self.slave = None
        try:
            with open(os.path.join(resources, "planing_fmu.json")) as f:
                about = json.load(f)
            if guid != about["guid"]:
                raise ValueError("the GUID %r is not this FMU's (%s, GUID %s): the host read another "
                                 "modelDescription.xml" % (guid, about["model"], about["guid"]))
            self.kwargs = dict(instance_name=instance_name, resources=resources, visible=bool(visible))
            self.cls = _slave_class(resources, about["module"])
            self.slave = self.cls(**self.kwargs)
            self._collect()
            self._apply_start_values()
        except Exception as e:   # the reason reaches the host; fmi2Instantiate returns NULL
            self.lacks = isinstance(e, ImportError)
            self.failed = "%s could not be instantiated: %s" % (instance_name, _text(e))
            self._log(ERROR, "logStatusError", self.failed)
            if self.logging_on:
                self._log(OK, "logAll", traceback.format_exc())

    def _apply_start_values(self):
        """resources/start_values.json (a configured copy of the FMU, e.g. a component of an exported
        co-simulation): its {variable: value} set through the slave's setters at every instantiation,
        so that a host that sets no start values (Ecos's plain init) runs the configured case.  A
        refused value fails the instantiation with the slave's reason."""
        path = os.path.join(self.resources, "start_values.json")
        if not os.path.exists(path):
            return
        with open(path) as f:
            values = json.load(f)
        by_name = {v.name: v for v in self.slave.vars.values()}
        for name, value in values.items():
            var = by_name.get(name)
            if var is None:
                raise ValueError("start_values.json names %r, not a variable of this FMU" % name)
            kind = type(var).__name__.lower()        # Real, Integer, Boolean, String (pythonfmu's classes)
            convert = {"real": float, "integer": int, "boolean": bool, "string": str}[kind]
            getattr(self.slave, "set_" + kind)([var.value_reference], [convert(value)])
            if self._collect() >= ERROR:
                raise ValueError("start_values.json: %s = %r refused (%s)" % (name, value, self.logs[-1][2]))

    # --- messages -----------------------------------------------------------------------------------
    def _log(self, status, category, msg):
        self.logs.append((int(status), category or "logAll", str(msg)))

    def _collect(self):
        """Move the slave's messages to the log; the worst status among them."""
        worst = OK
        for st, category, msg in self.slave.take_log():
            worst = max(worst, st)
            self._log(st, category, msg)
        return worst

    def _done(self, status):
        status = max(int(status), self._collect()) if self.slave is not None else int(status)
        out = min(status, FATAL) | (HAS_LOGS if self.logs else 0)
        if self.interrupt:
            self.interrupt = False
            out |= INTERRUPTED
        return out

    def _refuse(self, status, msg):
        self._log(status, "logStatusError" if status >= ERROR else "logStatusDiscard", "%s: %s" % (self.name, msg))
        return self._done(status)

    def _interrupted(self, what):
        """A SIGINT (KeyboardInterrupt) raised inside the slave: the call did not finish.  It is
        fmi2Error, and the binary hands the interrupt back to the host's Python once the call has
        returned (PyErr_SetInterrupt: the host raises KeyboardInterrupt), so that a host's Ctrl-C stops
        the host instead of being taken for a failed step (a sweep would store the case)."""
        self.interrupt = True
        self._log(ERROR, "logStatusError", "%s: %s interrupted (SIGINT): the call did not finish" % (self.name, what))
        return ERROR

    def _call(self, what, fn, *args):
        """Run a slave call; an exception is fmi2Error with its message."""
        try:
            return fn(*args), OK
        except KeyboardInterrupt:
            return None, self._interrupted(what)
        except Exception as e:
            self._log(ERROR, "logStatusError", "%s: %s failed: %s" % (self.name, what, _text(e)))
            if self.logging_on:
                self._log(OK, "logAll", traceback.format_exc())
            return None, ERROR

    def pop_log(self):
        if not self.logs:
            return b""
        st, cat, msg = self.logs.pop(0)
        return ("%d%s\0%s" % (st, cat, msg)).encode("utf-8", "replace")

    def status(self):
        return self._done(ERROR if self.failed else OK)

    def host_lacks(self):
        """1 when this Python cannot run the FMU (a package missing or too old, an old Python: the
        slave script's check, an ImportError): the binary may then run it out of process."""
        return 1 if self.lacks else 0

    def set_logging(self, on):
        self.logging_on = bool(on)
        return self._done(OK)

    # --- the call sequence --------------------------------------------------------------------------
    def setup_experiment(self, tol_defined, tol, start, stop_defined, stop):
        if self.phase != STARTED:
            return self._refuse(ERROR, "fmi2SetupExperiment after initialisation (FMI 2.0: instantiated state only)")
        if not abs(start) <= MAX_TIME or (stop_defined and not (abs(stop) <= MAX_TIME and stop >= start)):
            return self._refuse(ERROR, "fmi2SetupExperiment: start time %r, stop time %r: the start must be finite "
                                "and the stop, when defined, finite and not before it, both within +-%g s"
                                % (start, stop, MAX_TIME))
        self.time = self.last_good = float(start)
        _, st = self._call("setup_experiment", self.slave.setup_experiment, start, stop if stop_defined else None,
                           tol if tol_defined else None)
        return self._done(st)

    def enter_initialization_mode(self):
        if self.phase != STARTED:
            return self._refuse(ERROR, "fmi2EnterInitializationMode twice, or after initialisation")
        if self.time is None:
            self.time = self.last_good = 0.0
        self.phase = INITIALISING
        _, st = self._call("enter_initialization_mode", self.slave.enter_initialization_mode)
        return self._done(st)

    def exit_initialization_mode(self):
        if self.phase != INITIALISING:
            return self._refuse(ERROR, "fmi2ExitInitializationMode outside initialisation mode")
        self.phase = STEPPING
        _, st = self._call("exit_initialization_mode", self.slave.exit_initialization_mode)
        return self._done(st)

    def do_step(self, t, h):
        if self.phase is not STEPPING:
            return self._refuse(ERROR, "fmi2DoStep in the %s state (only after fmi2ExitInitializationMode and before "
                                "fmi2Terminate)" % self.phase)
        if not (0.0 < h < math.inf and abs(t) <= MAX_TIME and abs(t + h) <= MAX_TIME):
            return self._refuse(ERROR, "fmi2DoStep at t = %r with a step of %r: the time must be finite and the step "
                                "finite and positive, both within +-%g s" % (t, h, MAX_TIME))
        last = self.time
        if last is not None and abs(t - last) > 1e-9 * max(1.0, abs(last)):
            return self._refuse(ERROR, "fmi2DoStep at t = %r: the last step ended at %r (FMI 2.0: a step starts where "
                                "the last one ended, unless a state was set)" % (t, last))
        slave = self.slave
        try:
            ok = slave.do_step(t, h)
        except KeyboardInterrupt:
            self.discarded = True
            return self._done(self._interrupted("doStep"))
        except Exception as e:
            self.discarded = True
            self._log(ERROR, "logStatusError", "%s: doStep failed: %s" % (self.name, _text(e)))
            if self.logging_on:
                self._log(OK, "logAll", traceback.format_exc())
            return self._done(ERROR)
        if ok:
            self.time = self.last_good = t + h
            self.discarded = False
            return self._done(OK) if (slave.has_log() or self.logs) else OK
        self.discarded = True
        return self._done(DISCARD)

    def last_successful_time(self):
        return self.last_good

    def terminated(self):
        """fmi2Terminated: 1 after a discarded step (the slave cannot go on from its last good point)."""
        return 1 if self.discarded else 0

    def terminate(self):
        if self.phase == STARTED:      # nothing to end (hosts terminate before freeing, whatever happened)
            self.phase = TERMINATED
            return self._done(OK)
        if self.phase == TERMINATED:
            return self._done(OK)
        self.phase = TERMINATED
        _, st = self._call("terminate", self.slave.terminate)
        return self._done(st)

    def reset(self):
        self._collect()
        slave, st = self._call("fmi2Reset", lambda: self.cls(**self.kwargs))
        if slave is not None:
            self.slave = slave
            self.phase, self.time, self.last_good = STARTED, None, 0.0
            self.states.clear()
        return self._done(st)

    def free(self):
        self.states.clear()
        self.slave = None
        return OK

    # --- values -------------------------------------------------------------------------------------
    def _vrs(self, vrs):
        n = len(vrs) // 4
        refs = list(_fmt("I", n).unpack_from(vrs)) if n else []
        known = self.slave.vars
        bad = [r for r in refs if r not in known]
        return refs, bad

    def _get(self, kind, getter, code, vrs, out):
        n = len(vrs) >> 2
        try:      # the hot path: no check before the call, the reason found when it fails
            refs = _fmt("I", n).unpack_from(vrs)
            _fmt(code, n).pack_into(out, 0, *getter(refs))
        except KeyboardInterrupt:
            return self._done(self._interrupted("fmi2Get" + kind))
        except Exception as e:
            refs = _fmt("I", n).unpack_from(vrs)
            bad = [r for r in refs if r not in self.slave.vars]
            if bad:
                return self._refuse(ERROR, "fmi2Get%s: value references %s are not variables of this FMU"
                                    % (kind, bad[:5]))
            return self._refuse(ERROR, "fmi2Get%s failed: %s" % (kind, _text(e)))
        return self._done(OK) if (self.slave.has_log() or self.logs) else OK

    def _settable(self):
        """The value references a host may set: inputs and parameters that are not constants (FMI 2.0,
        2.2.7: an output, a local, a calculated parameter or a constant is the FMU's to compute)."""
        slave = self.slave
        if getattr(slave, "_planing_settable", None) is None:
            def name(x):
                return getattr(x, "name", str(x))
            slave._planing_settable = {vr for vr, v in slave.vars.items()
                                       if name(v.causality) in ("input", "parameter")
                                       and name(getattr(v, "variability", "")) != "constant"}
        return slave._planing_settable

    def _refuse_unsettable(self, kind, refs):
        settable = self._settable()
        bad = [r for r in refs if r not in settable]
        if not bad:
            return None
        v = self.slave.vars[bad[0]]
        name = lambda x: getattr(x, "name", str(x))
        return self._refuse(ERROR, "fmi2Set%s: %s has causality %s and variability %s: the FMU computes it, a host "
                            "sets only inputs and parameters that are not constants"
                            % (kind, v.name, name(v.causality), name(v.variability)))

    def _set(self, kind, code, vrs, values, convert):
        refs, bad = self._vrs(vrs)
        if bad:
            return self._refuse(ERROR, "fmi2Set%s: value references %s are not variables of this FMU" % (kind, bad[:5]))
        refused = self._refuse_unsettable(kind, refs)
        if refused is not None:
            return refused
        vals = [convert(v) for v in _fmt(code, len(refs)).unpack_from(values)] if refs else []
        _, st = self._call("fmi2Set" + kind, getattr(self.slave, "set_" + kind.lower()), refs, vals)
        return self._done(st)

    def get_real(self, vrs, out):
        return self._get("Real", self.slave.get_real, "d", vrs, out)

    def get_integer(self, vrs, out):
        return self._get("Integer", self.slave.get_integer, "i", vrs, out)

    def get_boolean(self, vrs, out):     # (fmi2Boolean is a C int: 1 or 0)
        return self._get("Boolean", lambda refs: [1 if v else 0 for v in self.slave.get_boolean(refs)], "i", vrs, out)

    def set_real(self, vrs, values):
        return self._set("Real", "d", vrs, values, float)

    def set_integer(self, vrs, values):
        return self._set("Integer", "i", vrs, values, int)

    def set_boolean(self, vrs, values):
        return self._set("Boolean", "i", vrs, values, bool)

    def get_string(self, vrs):
        refs, bad = self._vrs(vrs)
        if bad:
            return self._refuse(ERROR, "fmi2GetString: value references %s are not variables of this FMU" % bad[:5])
        values, st = self._call("fmi2GetString", self.slave.get_string, refs)
        if st == OK:
            self.strbuf = b"\0".join(str(v).encode("utf-8") for v in values) + b"\0"
        return self._done(st)

    def set_string(self, vrs, buf):
        refs, bad = self._vrs(vrs)
        if bad:
            return self._refuse(ERROR, "fmi2SetString: value references %s are not variables of this FMU" % bad[:5])
        refused = self._refuse_unsettable("String", refs)
        if refused is not None:
            return refused
        parts = bytes(buf).split(b"\0")[:len(refs)]
        try:
            vals = [p.decode("utf-8") for p in parts]
        except UnicodeDecodeError as e:
            return self._refuse(ERROR, "fmi2SetString: a value that is not UTF-8 (%s)" % e)
        _, st = self._call("fmi2SetString", self.slave.set_string, refs, vals)
        return self._done(st)

    # --- states ---------------------------------------------------------------------------------------
    def get_state(self, handle):
        state, st = self._call("fmi2GetFMUstate", self.slave.fmu_state)
        if st != OK:
            return self._done(st)
        if handle not in self.states:
            handle = self.next_state
            self.next_state += 1
        self.states[handle] = (state, self.time, self.phase)
        self._collect()
        return (handle << HANDLE_SHIFT) | (HAS_LOGS if self.logs else 0)

    def set_state(self, handle):
        if self.states.get(handle) is None:
            return self._refuse(ERROR, "fmi2SetFMUstate: not a state of this instance (freed, or never taken)")
        state, t, phase = self.states[handle]
        _, st = self._call("fmi2SetFMUstate", self.slave.set_fmu_state, state)
        st = max(st, self._collect())
        if st < ERROR:
            self.time = None     # the next step starts at the state's time, which the slave knows
            self.phase = phase if phase != TERMINATED else STEPPING
        return self._done(st)

    def free_state(self, handle):
        self.states.pop(handle, None)
        return self._done(OK)

    def serialize_state(self, handle):
        if self.states.get(handle) is None:
            return self._refuse(ERROR, "fmi2SerializeFMUstate: not a state of this instance")
        state, t, phase = self.states[handle]
        data, st = self._call("fmi2SerializeFMUstate", self.slave.fmu_state_to_bytes, state)
        if st == OK:
            self.blob = bytes(data)
        return self._done(st)

    def deserialize_state(self, buf):
        state, st = self._call("fmi2DeSerializeFMUstate", self.slave.fmu_state_from_bytes, bytes(buf))
        if st != OK:
            return self._done(st)
        handle = self.next_state
        self.next_state += 1
        self.states[handle] = (state, None, STEPPING)
        self._collect()
        return (handle << HANDLE_SHIFT) | (HAS_LOGS if self.logs else 0)


def _text(e):
    s = str(e)
    return "%s: %s" % (type(e).__name__, s) if s else type(e).__name__
