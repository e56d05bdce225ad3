"""The FMU's model out of the host's process (issue 41, item 1): when the host's Python cannot run
the FMU (a Python host without the FMU's packages) or when PLANING_FMU_PROCESS=out asks, the binary
runs the adapter in a worker process of the Python the FMU records, every FMI call forwarded over a
socket.  The same calls give the same statuses, values, states and messages as in process."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from harness import Slave, live_processes, set_wave, venv_with_only
from planing.core.geometry import load_hull
from planing.core.sea import regular_wave


def _children():
    """This process's live child processes (the FMUs' workers among them)."""
    return live_processes(parent=os.getpid())


def _close(a, b, rel=1e-12):
    """a and b alike: equal statuses and texts, numbers within rel of their size.  (The kernel freshly
    compiled in a process rounds a few outputs differently, ~1e-15 relative, from the same kernel
    loaded from the compiled cache: a worker that compiles first is not bit-identical to a host that
    loaded it.)"""
    if isinstance(a, float) or isinstance(b, float):
        return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)
    if isinstance(a, (list, tuple)):
        return type(a) is type(b) and len(a) == len(b) and all(_close(x, y, rel) for x, y in zip(a, b))
    return a == b


def _columns_close(got, ref, rel=1e-12):
    """Every column of a result within rel of the column's scale."""
    for col in ref.dtype.names:
        g = np.asarray(got[col], dtype=float)
        scale = max(float(np.max(np.abs(ref[col]))), 1e-300)
        assert g.shape == ref[col].shape and float(np.max(np.abs(g - ref[col]))) <= rel * scale, col


def _status(call):
    try:
        r = call()
        return 0, r
    except FMICallException as e:
        return e.status, None


def _sequence(fmu):
    """Every kind of FMI call a host makes, on the hull FMU: a refused value, initialisation,
    steps, outputs, a state taken, restored, serialised and read back, a bad step, the last
    successful time, terminate; what each returned and what was logged."""
    h = load_hull("FridsmaB")
    wave = regular_wave(0.111 * h.beam, wavelength=3 * h.length)
    sl = Slave(fmu, "seq", ramp_time=1.0)
    rec = [("integrator", sl.try_set("integrator", "rk4"))]
    set_wave(sl, wave)
    sl.init()
    rec.append(("speed refused after initialisation", sl.try_set("speed", 3.0)))
    outs = [sl.v[n].valueReference for n in ("zG", "theta", "a_cg", "a_bow")]

    def run(n, t0):
        for k in range(n):
            sl.s.doStep(currentCommunicationPoint=t0 + 0.01 * k, communicationStepSize=0.01)
        return list(sl.s.getReal(outs))

    rec.append(("steps", run(5, 0.0)))
    state = sl.s.getFMUstate()
    a = run(5, 0.05)
    sl.s.setFMUstate(state)
    rec.append(("restored", run(5, 0.05) == a, a))
    blob = sl.s.serializeFMUstate(state)
    back = sl.s.deSerializeFMUstate(blob)
    sl.s.setFMUstate(back)
    rec.append(("deserialised", run(5, 0.05) == a, len(blob)))
    sl.s.freeFMUstate(state)
    sl.s.freeFMUstate(back)
    rec.append(("bad step", _status(lambda: sl.s.doStep(currentCommunicationPoint=0.1,
                                                         communicationStepSize=float("nan")))[0]))
    rec.append(("integer", list(sl.s.getInteger([sl.v["steps_taken"].valueReference]))))
    rec.append(("boolean", list(sl.s.getBoolean([sl.v["start_at_equilibrium"].valueReference]))))
    rec.append(("last good", sl.s.getRealStatus(2)))           # fmi2LastSuccessfulTime
    rec.append(("unknown reference", _status(lambda: sl.s.getReal([999999]))[0]))
    sl.free()
    return rec, [(st, m) for st, _, m in sl.log if "kernel ready in" not in m]      # (a time taken)


def test_every_call_out_of_process_answers_as_in_process(fmus, monkeypatch):
    """The hull FMU driven through the same sequence of calls in this process (fmpy, the project's
    Python) and in a worker (PLANING_FMU_PROCESS=out): the same statuses, the same values (to 1e-12
    of their size: see _close), the same messages; the worker has ended when the instance is freed."""
    before = set(_children())
    monkeypatch.setenv("PLANING_FMU_PROCESS", "in")
    here, log_here = _sequence(fmus["FridsmaB"])
    monkeypatch.setenv("PLANING_FMU_PROCESS", "out")
    there, log_there = _sequence(fmus["FridsmaB"])
    assert _close(here, there)
    assert here[0] == ("integrator", 0) and here[1] == ("speed refused after initialisation", 3)
    assert here[3][1] and here[4][1] and here[5] == ("bad step", 3)       # states restore exactly
    assert here[-1] == ("unknown reference", 3)
    assert log_here == log_there
    assert any("speed" in m and st == 3 for st, m in log_there)
    assert set(_children()) == before                      # the worker ended with its instance


def test_a_string_parameter_out_of_process(fmus, monkeypatch):
    """fmi2GetString and fmi2SetString through the worker (the JSBSim Aircraft's aircraft name)."""
    monkeypatch.setenv("PLANING_FMU_PROCESS", "out")
    sl = Slave(fmus["Aircraft"], "strings")
    vr = sl.v["aircraft"].valueReference
    assert sl.s.getString([vr]) == [b"global5000"]
    sl.s.setString([vr], ["no-such-aircraft"])
    assert sl.s.getString([vr]) == [b"no-such-aircraft"]
    assert sl.try_init() == 3                                   # JSBSim has no such aircraft
    assert any("no-such-aircraft" in m for _, _, m in sl.log), sl.log[-3:]
    sl.s.fmi2FreeInstance(sl.s.component)


# instantiates an FMU in a fresh interpreter whose Python lacks a module (sys.argv[2]) and runs it
LACKING = r"""
import json, os, sys
sys.modules[sys.argv[2]] = None                   # this host's Python lacks it
import fmpy
log = []
r = fmpy.simulate_fmu(sys.argv[1], stop_time=0.1, output_interval=0.01, debug_logging=True,
                      logger=lambda env, name, status, cat, msg: log.append([status, msg.decode()]),
                      start_values=json.loads(sys.argv[3]))
kids = [d for d in os.listdir("/proc") if d.isdigit() and open(f"/proc/{d}/stat").read().rsplit(")", 1)[1].split()[1] == str(os.getpid())]
print("RESULT " + json.dumps([{n: r[n].tolist() for n in r.dtype.names}, log, kids]), flush=True)
"""


@pytest.mark.parametrize("name, missing, starts", [("FridsmaB", "numba", {}), ("Aircraft", "jsbsim", {}),
                                                   ("Fuselage23", "scipy", {"h0": 0.5, "zG_dot0": 3.0})])
def test_a_python_host_that_lacks_a_package_runs_the_fmu_out_of_process(fmus, name, missing, starts):
    """A Python host (plain fmpy) without numba, JSBSim or scipy: the FMU says, with logging on, that
    it runs out of process and why, and gives the values it gives in the project's Python (to 1e-12
    of each column's scale); the worker has ended when simulate_fmu returns."""
    import fmpy
    p = subprocess.run([sys.executable, "-c", LACKING, str(fmus[name]), missing, json.dumps(starts)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    got, log, kids = json.loads(next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))[len("RESULT "):])
    assert any(f"{name} runs out of process" in m and missing in m for _, m in log), log[:5]
    assert kids == []
    ref = fmpy.simulate_fmu(str(fmus[name]), stop_time=0.1, output_interval=0.01, start_values=starts)
    _columns_close(got, ref)


# (setting, value, what the host's logger is told): a bad setting is refused by name, with its range
BAD_SETTINGS = [
    ({"PLANING_FMU_PROCESS": "sideways"}, "PLANING_FMU_PROCESS=sideways: allowed are auto"),
    ({"PLANING_FMU_PROCESS": "OUT"}, "allowed are auto (the default"),
    ({"PLANING_FMU_PROCESS": "out", "PLANING_FMU_PYTHON": "/nonexistent/python3"},
     "/nonexistent/python3 is not a Python that answers"),
    ({"PLANING_FMU_PROCESS": "out", "PLANING_FMU_PYTHON": "/bin/false"}, "/bin/false is not a Python that answers"),
] + [({"PLANING_FMU_PROCESS": "out", "PLANING_FMU_CALL_TIMEOUT": v},
      f"PLANING_FMU_CALL_TIMEOUT={v}: must be a number of seconds in [0.1, 86400]")
     for v in ("0", "-1", "nan", "inf", "1e9", "ten", "5s")]


@pytest.mark.parametrize("env, text", BAD_SETTINGS, ids=[json.dumps(e) for e, _ in BAD_SETTINGS])
def test_a_bad_process_setting_is_refused_at_instantiation_naming_it(fmus, monkeypatch, env, text):
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    log = []
    from planing.fmi.cosim.master import _logger_callbacks
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    fmu = fmus["RegularWave"]
    md = read_model_description(str(fmu))
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="bad")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate(callbacks=_logger_callbacks(log), loggingOn=False)
    assert any(st == 3 and text in m for st, _, m in log), log


def _stepped_out_of_process(fmus, name):
    """A RegularWave instance out of process, initialised and stepped once; (it, its worker's pid,
    the children this process had before it)."""
    before = set(_children())
    sl = Slave(fmus["RegularWave"], name)
    sl.init()
    sl.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    (worker,) = set(_children()) - before
    return sl, worker, before


def test_a_worker_that_dies_mid_run_is_an_error_the_host_survives(fmus, monkeypatch):
    """The worker killed between two steps: the next call is fmi2Error with a message naming the
    worker's end (its signal), every later call too, and freeing the instance is clean."""
    import signal
    monkeypatch.setenv("PLANING_FMU_PROCESS", "out")
    sl, worker, before = _stepped_out_of_process(fmus, "doomed")
    os.kill(worker, signal.SIGKILL)
    assert _status(lambda: sl.s.doStep(currentCommunicationPoint=0.01, communicationStepSize=0.01))[0] == 3
    assert any("worker process" in m and "signal 9" in m for _, _, m in sl.log), sl.log[-3:]
    assert _status(lambda: sl.s.getReal([sl.v["eta_probe"].valueReference]))[0] == 3
    sl.s.fmi2FreeInstance(sl.s.component)
    assert set(_children()) == before


def test_plain_fmpy_in_a_venv_of_its_own_runs_each_kind_of_fmu(fmus, tmp_path):
    """A virtual environment with fmpy and what it needs, nothing else (no numpy-based science stack
    beyond fmpy's numpy, no scipy, numba, xarray, tqdm, pythonfmu or JSBSim): one FMU of each kind
    runs its defaults (a fuselage and the prescribed motion given their start) for 0.2 s to the
    values it gives in the project's environment (to 1e-12 of each column's scale), and the process
    exits 0."""
    import fmpy
    py = venv_with_only(tmp_path / "venv", "fmpy")
    cases = {"FridsmaB": {}, "Fuselage23": {"h0": 0.5, "zG_dot0": 3.0}, "RegularWave": {}, "IrregularSea": {},
             "PrescribedMotion": {"xG_dot": 4.0}, "RigidAircraft": {}, "Aircraft": {}}
    script = ("import json, sys, fmpy\nout = {}\nfor name, starts in json.loads(sys.argv[2]).items():\n"
              "    r = fmpy.simulate_fmu(sys.argv[1] + '/' + name + '.fmu', stop_time=0.2, output_interval=0.02, "
              "start_values=starts)\n    out[name] = {n: r[n].tolist() for n in r.dtype.names}\n"
              "print('RESULT ' + json.dumps(out))\n")
    p = subprocess.run([str(py), "-c", script, str(fmus["FridsmaB"].parent), json.dumps(cases)], capture_output=True,
                       text=True, timeout=900, env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
    assert p.returncode == 0, p.stderr[-3000:]
    got = json.loads(next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))[len("RESULT "):])
    probe = subprocess.run([str(py), "-c", "import scipy"], capture_output=True)
    assert probe.returncode != 0                            # (the venv really lacks the FMUs' packages)
    for name, starts in cases.items():
        ref = fmpy.simulate_fmu(str(fmus[name]), stop_time=0.2, output_interval=0.02, start_values=starts)
        _columns_close(got[name], ref)


def test_a_worker_that_stops_answering_is_ended_after_its_timeout(fmus, monkeypatch):
    """The worker stopped (SIGSTOP: it hangs) between two steps, PLANING_FMU_CALL_TIMEOUT=5: the next
    call waits no longer than that, is fmi2Error with a message naming the timeout, the worker is
    ended, and freeing the instance is clean (every wait for the worker is bounded)."""
    import signal
    import time
    monkeypatch.setenv("PLANING_FMU_PROCESS", "out")
    monkeypatch.setenv("PLANING_FMU_CALL_TIMEOUT", "5")
    sl, worker, before = _stepped_out_of_process(fmus, "hung")
    os.kill(worker, signal.SIGSTOP)
    t0 = time.monotonic()
    assert _status(lambda: sl.s.doStep(currentCommunicationPoint=0.01, communicationStepSize=0.01))[0] == 3
    assert 4.5 <= time.monotonic() - t0 <= 60.0
    assert any("did not answer do_step within 5 s" in m for _, _, m in sl.log), sl.log[-3:]
    sl.s.fmi2FreeInstance(sl.s.component)
    assert set(_children()) == before
