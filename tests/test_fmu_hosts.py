"""The FMUs as a host receives them: several different FMUs in one process, in a Python without
this project installed, each running its own bundled copy of the package (issue: FMUs that drop into
any FMI host)."""
import json
import subprocess
import sys

import numpy as np
import pytest

from planing.core.dynamics.model import Model
from harness import live_processes
from planing.fmi.build import FMI2_HEADERS
from planing.core.geometry import load_hull
from planing.core.sea import WaveComponents
from planing.core.simulate import running_attitude

# runs in a fresh interpreter in which `import planing` fails
HOST = r"""
import json, sys
sys.modules["planing"] = None                     # the project is not installed here
import fmpy
d, names, libcosim = sys.argv[1], sys.argv[2].split(","), sys.argv[3] == "1"
out = []
for name in names:
    r = fmpy.simulate_fmu(f"{d}/{name}.fmu", stop_time=0.05, output_interval=0.01,
                          start_values={"xG_dot": 4.0} if name == "PrescribedMotion" else {})
    col = "zG" if "zG" in r.dtype.names else r.dtype.names[1]
    out.append([name, col, float(r[col][0]), len(r)])
if libcosim:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_step_size(step_size=int(0.01 * 1e9))
    i = ex.add_local_slave(CosimLocalSlave(fmu_path=f"{d}/{names[-1]}.fmu", instance_name="hull"))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    vr = {(v.name.decode() if isinstance(v.name, bytes) else v.name): v.reference for v in ex.slave_variables(i)}
    assert ex.step(5)
    out.append([names[-1] + "@libcosim", "zG", obs.last_real_values(i, [vr["zG"]])[0], 5])
print("RESULT " + json.dumps(out), flush=True)
# (and the process exits as any Python does: the FMUs' binary leaves nothing to crash at exit)
"""


def _host(fmus, names, libcosim=False):
    p = subprocess.run([sys.executable, "-c", HOST, str(fmus["FridsmaB"].parent), ",".join(names),
                        "1" if libcosim else "0"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, (p.returncode, p.stderr[-3000:])      # a crash at exit is a crash
    return json.loads(next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))[len("RESULT "):])


def _rest_zG(name):
    h = load_hull(name)
    return running_attitude(Model(h, 80, h.design_speed, WaveComponents.calm())).zG


@pytest.mark.parametrize("names", [("RegularWave", "FridsmaB"), ("PrescribedMotion", "IrregularSea"),
                                   ("FridsmaB", "FridsmaC"), ("FridsmaC", "RosenGarme", "FridsmaB")])
def test_different_fmus_in_one_process_without_the_project_installed(fmus, names):
    out = _host(fmus, names)
    assert [o[0] for o in out] == list(names) and all(o[3] == 6 for o in out)
    for name, col, v, _ in out:
        if col == "zG":      # each hull its own: the running attitude of its own file
            assert v == pytest.approx(_rest_zG(name), abs=1e-9), name


def test_fmpy_then_libcosim_in_one_process(fmus):
    out = _host(fmus, ("FridsmaC", "FridsmaB"), libcosim=True)
    assert out[0][2] == pytest.approx(_rest_zG("FridsmaC"), abs=1e-9)
    assert out[1][2] == pytest.approx(_rest_zG("FridsmaB"), abs=1e-9)
    assert abs(out[2][2] - _rest_zG("FridsmaB")) < 1e-3     # libcosim, 0.05 s into the calm run of B


def test_the_fmus_bundle_their_own_copy_under_a_name_of_the_build(fmus):
    import zipfile
    from planing.fmi.build import bundled_name
    name = bundled_name()
    assert name.startswith("planing_") and len(name) == len("planing_") + 16
    with zipfile.ZipFile(fmus["FridsmaB"]) as z:
        script = z.read("resources/FridsmaB.py").decode()
        assert f"resources/vendor/{name}/fmi/hull.py" in z.namelist()
    assert f'_PKG = "{name}"' in script and 'importlib.import_module(_PKG + ".fmi.hull").HullSlave' in script
    import re
    assert not re.search(r"\b(from|import) planing\b(?!_)", script)      # never imports an installed planing
    from planing import SOURCE_HASH      # it shares a host's copy only when that is these very sources
    assert f'getattr(_HOST, "SOURCE_HASH", None) == "{SOURCE_HASH}"' in script


def _c_host(tmp_path):
    import shutil
    from pathlib import Path
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler on this machine")
    host = tmp_path / "fmi2_host"
    subprocess.run([cc, "-O1", f"-I{FMI2_HEADERS}", "-o", str(host), str(Path(__file__).parent / "hosts" / "fmi2_host.c"),
                    "-ldl"], check=True)
    return host


def _hull_push():
    h = load_hull("FridsmaB")
    return {"F_ext": 0.3 * h.mass * h.water.gravity}


# (FMU, Real start values, the output compared): each kind of FMU the project builds
C_HOST_CASES = [
    ("FridsmaB", _hull_push, "zG"),                                       # a hull pushed off its equilibrium
    ("Fuselage23", lambda: {"h0": 0.5, "zG_dot0": 3.0, "xG_dot0": 40.0}, "F_z"),   # a fuselage meeting the water
    ("RegularWave", lambda: {"height": 0.4, "wavelength": 12.0}, "eta_probe"),
    ("Aircraft", lambda: {"altitude0": 30.0, "airspeed0": 60.0}, "motion.zG"),    # JSBSim in the embedded Python
]


# the same in a worker process (PLANING_FMU_PROCESS=out): a hull and JSBSim
C_HOST_RUNS = [c + ("auto",) for c in C_HOST_CASES] + [c + ("out",) for c in C_HOST_CASES if c[0] in ("FridsmaB", "Aircraft")]


@pytest.mark.parametrize("name, starts, output, process", C_HOST_RUNS, ids=[f"{c[0]}-{c[3]}" for c in C_HOST_RUNS])
def test_a_plain_c_host_runs_the_fmu_as_fmpy_does(fmus, tmp_path, name, starts, output, process):
    """A C FMI 2.0 host (tests/hosts/fmi2_host.c: dlopen, instantiate, setup, initialise, doStep,
    getReal, free, dlclose, exit) runs the FMU to fmpy's values to 1e-12 (relative to their range),
    three times in a row, each exiting 0.  The host's environment names no Python (no PYTHONHOME,
    no PYTHONPATH): the binary starts the Python that built the FMU (resources/python.txt), in the
    host's process or (PLANING_FMU_PROCESS=out) in a worker process, which has ended when the host
    exits (the host's process group holds no process after it)."""
    import os
    import re
    import zipfile
    import fmpy
    host = _c_host(tmp_path)
    fmu = fmus[name]
    unz = tmp_path / "unz"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unz)
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    start = starts()
    env = {"PATH": "/usr/bin:/bin", "PLANING_FMU_PROCESS": process,
           **{k: v for k, v in os.environ.items() if k in ("HOME", "XDG_CACHE_HOME", "NUMBA_CACHE_DIR")}}
    # fmpy first: it fills the compiled cache, so that the C host starts from it
    r = fmpy.simulate_fmu(str(fmu), stop_time=0.2, output_interval=0.01, start_values=start, output=[output])
    sets = [x for k, v in start.items() for x in (str(vr[k]), repr(float(v)))]
    for _ in range(3):
        p = subprocess.Popen([str(host), str(unz / "binaries" / "linux64" / f"{name}.so"),
                              (unz / "resources").as_uri(), md.guid, str(vr[output]), "0.01", "20", *sets],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, start_new_session=True)
        p.stdout_text, p.stderr = p.communicate(timeout=600)
        # every call returned OK through dlclose ("closed"), and the process exited 0
        assert "closed" in p.stderr and p.returncode == 0, (p.returncode, p.stderr[-3000:])
        assert live_processes(group=p.pid) == [], "a process of the host outlived it"
    c = [tuple(map(float, line.split())) for line in p.stdout_text.split("\n") if re.fullmatch(r"\S+ \S+", line)]
    assert len(c) == len(r) == 21
    x_c = np.array([x for _, x in c])
    scale = np.ptp(r[output])
    assert scale > 1e-6 * max(1.0, np.max(np.abs(r[output])))       # the output moved: not a trivial comparison
    assert np.max(np.abs(x_c - r[output])) <= 1e-12 * max(scale, np.max(np.abs(r[output])))


# instantiates an FMU in a fresh interpreter whose Python lacks a module (sys.argv[2], none: '-')
MISSING = r"""
import json, sys
if sys.argv[2] != "-":
    sys.modules[sys.argv[2]] = None               # this host's Python lacks it
import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
md = read_model_description(sys.argv[1])
log = []
cb = fmi2CallbackFunctions()
cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: log.append([status, msg.decode()]))
cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
cb.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(sys.argv[1]), modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="x")
try:
    s.instantiate(callbacks=cb, loggingOn=False)     # errors reach the logger with logging off
    ok = True
except Exception:
    ok = False
print("RESULT " + json.dumps([ok, log]), flush=True)
import os
os._exit(0)
"""


@pytest.mark.parametrize("name, missing, needle", [
    ("FridsmaB", "numba", "the package numba (>= 0.59) is not installed"),
    ("Aircraft", "jsbsim", "the package jsbsim (>= 1.2) is not installed"),
    ("RegularWave", "jsbsim", None),                   # a wave generator does not need JSBSim
])
def test_an_instantiation_in_a_host_without_a_package_says_which(fmus, name, missing, needle):
    """The slave script checks the host's Python before importing the package: in process only
    (PLANING_FMU_PROCESS=in; by default the FMU then runs in a worker, tests/test_fmu_out_of_process.py)
    the instantiation fails (NULL) with a message naming the package, the least version and this
    Python, through the FMI logger at status error (with logging off: FMI 2.0 lets an FMU report
    errors at any time)."""
    import os
    p = subprocess.run([sys.executable, "-c", MISSING, str(fmus[name]), missing], capture_output=True, text=True,
                       timeout=600, env={**os.environ, "PLANING_FMU_PROCESS": "in"})
    ok, log = json.loads(next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))[len("RESULT "):])
    if needle is None:
        assert ok, log
        return
    assert not ok
    msg = f"{name}.fmu cannot start in this host's Python"
    assert any(status == 3 and msg in m and needle in m and "requirements.txt" in m for status, m in log), log
    assert msg in p.stderr and needle in p.stderr


def test_the_host_check_names_an_old_python_or_package(monkeypatch):
    from planing.fmi import host
    assert host._release("2024.1.0rc1") == (2024, 1, 0) and host._release("1.26") < host._release("1.26.4")
    assert host.problems({"numpy": "1.0"}) == []
    monkeypatch.setattr(sys, "version_info", (3, 10, 12, "final", 0))
    monkeypatch.setattr(host.platform, "python_version", lambda: "3.10.12")
    assert host.problems({}) == ["it needs CPython >= 3.11, this is 3.10.12"]
    monkeypatch.undo()
    from importlib import metadata
    monkeypatch.setattr(metadata, "version", lambda dist: "1.2.0")
    assert host.problems({"numpy": "1.26"}) == ["the package numpy is 1.2.0, older than the 1.26 needed"]
    with pytest.raises(ImportError, match="X.fmu cannot start .* older than the 1.26 needed"):
        host.check("X", {"numpy": "1.26"})
    assert "the package no_such_package_here (>= 1) is not installed" in host.problems({"no_such_package_here": "1"})[0]


def test_the_host_check_remembers_what_this_python_has_not_what_it_lacks(monkeypatch):
    """Needs once met are not looked up again in this process (the metadata search costs each
    instantiation about 40 ms); what was lacking is (it may have been installed since)."""
    from importlib import metadata
    from planing.fmi import host
    monkeypatch.setattr(host, "_MET", set())
    looked = []
    real = metadata.version
    monkeypatch.setattr(metadata, "version", lambda dist: looked.append(dist) or real(dist))
    assert host.problems({"numpy": "1.0", "scipy": "1.0"}) == [] and looked == ["numpy", "scipy"]
    assert host.problems({"scipy": "1.0", "numpy": "1.0"}) == [] and looked == ["numpy", "scipy"]
    assert host.problems({"numpy": "99"}) and host.problems({"numpy": "99"}) and looked[2:] == ["numpy", "numpy"]
    monkeypatch.setattr(sys, "version_info", (3, 10, 12, "final", 0))     # an old Python is always named
    assert host.problems({"numpy": "1.0", "scipy": "1.0"})[0].startswith("it needs CPython >= 3.11")


ANNOUNCE = r"""
import json, sys
import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from planing.fmi.cosim.master import _logger_callbacks
md = read_model_description(sys.argv[1])
log = []
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(sys.argv[1]), modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="x")
s.instantiate(callbacks=_logger_callbacks(log), loggingOn=False)
s.freeInstance()
print("RESULT " + json.dumps(log), flush=True)
"""


def test_a_first_use_on_a_machine_is_announced_at_instantiation(fmus, tmp_path):
    """With an empty compile cache (a new machine), the instantiation warns, with logging off, that the
    initialisation will compile the kernel; with the cache filled it says nothing."""
    import os
    from planing.fmi.build import prepare
    for cache, expected in ((tmp_path / "empty", True), (None, False)):
        if cache is None:
            prepare([fmus["FridsmaB"]], echo=lambda *_: None)     # (this machine's cache, filled)
        env = dict(os.environ)
        env.pop("NUMBA_CACHE_DIR", None)
        if cache is not None:
            env["XDG_CACHE_HOME"] = str(cache)
        p = subprocess.run([sys.executable, "-c", ANNOUNCE, str(fmus["FridsmaB"])], capture_output=True, text=True,
                           env=env, timeout=600)
        log = json.loads(next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))[len("RESULT "):])
        warned = any(st == 1 and "compiles it once" in m for st, _, m in log)
        assert warned == expected, log


def test_fmu_prepare_runs_the_body_fmus_and_refuses_what_is_not_an_fmu(fmus, tmp_path):
    from planing.core.checks import DefinitionError
    from planing.fmi.build import prepare
    from planing.app.fmu_commands import prepare_main
    ready = prepare([fmus["FridsmaB"], fmus["RegularWave"]], echo=lambda *_: None)
    assert list(ready) == ["FridsmaB"] and ready["FridsmaB"] < 120      # (the cache filled by the session)
    (tmp_path / "x.fmu").write_text("not a zip")
    with pytest.raises(DefinitionError, match=r"fmu prepare = .*x.fmu': must be an FMU \(a zip archive\)"):
        prepare_main([str(tmp_path / "x.fmu")])
    with pytest.raises(DefinitionError, match=r"fmu prepare = .*nothing-here': must be an FMU file \(it was not found"):
        prepare_main([str(tmp_path / "nothing-here")])
    (tmp_path / "empty").mkdir()
    with pytest.raises(DefinitionError, match="is not an FMU or a folder holding FMUs"):
        prepare_main([str(tmp_path / "empty")])


@pytest.mark.parametrize("process, after", [("in", "after: doStep 3 terminate 3"),
                                            ("out", "after: doStep 0 terminate 0")])
def test_every_call_after_the_hosts_python_has_ended_returns_cleanly(fmus, tmp_path, process, after):
    """A C host that embeds Python, runs the hull FMU in it, ends its Python (Py_FinalizeEx), then
    steps, terminates and frees the FMU (issue 41, item 2: OMSimulator's static destructors do so):
    in process, each call returns an error status without calling the ended interpreter; out of
    process (PLANING_FMU_PROCESS=out) the model lives in its worker, which the host's Python never
    was, and the calls succeed.  The process exits 0, three times in a row."""
    import os
    import shutil
    import sysconfig
    import zipfile
    from pathlib import Path
    import fmpy
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None or not sysconfig.get_config_var("Py_ENABLE_SHARED"):
        pytest.skip("no C compiler or no shared libpython to embed")
    libdir = sysconfig.get_config_var("LIBDIR")
    ver = sysconfig.get_config_var("LDVERSION")
    host = tmp_path / "fmi2_finalised_host"
    subprocess.run([cc, "-O1", f"-I{FMI2_HEADERS}", "-o", str(host), str(Path(__file__).parent / "hosts" / "fmi2_finalised_host.c"),
                    f"-I{sysconfig.get_paths()['include']}", f"-L{libdir}", f"-lpython{ver}", "-ldl",
                    f"-Wl,-rpath,{libdir}"], check=True)
    fmu = fmus["FridsmaB"]
    unz = tmp_path / "unz"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unz)
    md = fmpy.read_model_description(str(fmu))
    env = {"PATH": "/usr/bin:/bin", "PYTHONHOME": sys.base_prefix,      # (the embedded Python's own home)
           "PLANING_FMU_PROCESS": process,
           **{k: v for k, v in os.environ.items() if k in ("HOME", "XDG_CACHE_HOME", "NUMBA_CACHE_DIR")}}
    for _ in range(3):
        p = subprocess.run([str(host), str(unz / "binaries" / "linux64" / "FridsmaB.so"), (unz / "resources").as_uri(),
                            md.guid, sysconfig.get_paths()["purelib"]], capture_output=True, text=True, env=env,
                           timeout=600)
        assert p.returncode == 0, (p.returncode, p.stdout[-2000:], p.stderr[-3000:])
        assert p.stdout.split("\n")[:4] == ["stepped", "finalised", after, "closed"], p.stdout


HOLDING = r"""
import sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
fmu = sys.argv[1]
md = read_model_description(fmu)
keep = []
for k in range(2):          # two live instances, never terminated nor freed: the script just ends
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=f"held{k}")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    keep.append(s)
print("ending")
if sys.argv[2] == "raise":
    raise SystemExit("an exception ends the script")
"""


def _ended_within(pids, seconds):
    """The processes pids (not our children) have ended within the bound: waited on by their pidfds."""
    import os
    import select
    import time
    end = time.monotonic() + seconds
    for pid in pids:
        try:
            fd = os.pidfd_open(pid)
        except ProcessLookupError:
            continue
        try:
            if not select.select([fd], [], [], max(0.0, end - time.monotonic()))[0]:
                return False
        finally:
            os.close(fd)
    return True


@pytest.mark.parametrize("process", ["auto", "out"])
@pytest.mark.parametrize("how", ["end", "raise"])
def test_a_python_host_that_ends_holding_live_instances_exits_cleanly(fmus, tmp_path, how, process):
    """A Python script (plain fmpy) that ends, or is ended by an exception, holding two initialised
    hull instances it never terminates or frees: the interpreter's own end takes them down, and the
    process exits with the script's status (0, or 1 for the exception), three times in a row.  Out
    of process (PLANING_FMU_PROCESS=out) each instance's worker reads the end of its socket and
    exits: within 30 s no process of the host's is left."""
    import os
    for _ in range(3):
        p = subprocess.Popen([sys.executable, "-c", HOLDING, str(fmus["FridsmaB"]), how], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, start_new_session=True,
                             env={**os.environ, "PLANING_FMU_PROCESS": process})
        out, err = p.communicate(timeout=600)
        assert out.strip() == "ending", err[-2000:]
        assert p.returncode == (0 if how == "end" else 1), (p.returncode, err[-2000:])
        assert "Segmentation" not in err and "Fatal Python error" not in err, err[-2000:]
        assert _ended_within(live_processes(group=p.pid), 30.0), "a worker outlived its host"


KILLED = r"""
import sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
fmu = sys.argv[1]
md = read_model_description(fmu)
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="killed")
s.instantiate()
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.exitInitializationMode()
s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
print("ready", flush=True)
sys.stdin.read()            # (blocks until the test kills this host)
"""


def test_a_host_killed_holding_an_out_of_process_instance_leaves_no_worker(fmus):
    """A Python host killed (SIGKILL: no clean-up of its own runs) while it holds an initialised
    instance out of process: the worker reads the end of its socket and exits, within 30 s."""
    import os
    import signal
    p = subprocess.Popen([sys.executable, "-c", KILLED, str(fmus["RegularWave"])], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                         env={**os.environ, "PLANING_FMU_PROCESS": "out"})
    try:
        assert p.stdout.readline().strip() == "ready", p.stderr.read()[-2000:]
        workers = [pid for pid in live_processes(group=p.pid) if pid != p.pid]
        assert workers, "no worker process"
        os.kill(p.pid, signal.SIGKILL)
        p.wait(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert _ended_within(workers, 30.0), "a worker outlived its killed host"
