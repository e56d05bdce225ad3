
import pytest

from planing.core.dynamics.model import Model, ModelOptions
from planing.core.geometry import hull_from_dict, load_hull
from planing.core.sea import WaveComponents


def wedge_hull_dict(beta_deg=20.0, length=1.0, beam=0.3, **mass):
    """A purely prismatic wedge (no bow) for analytic checks."""
    m = {"mass": 10.0, "lcg": 0.5 * length, "vcg": 0.05, "pitch_gyradius": 0.25 * length}
    m.update(mass)
    return {"name": "wedge", "geometry": {"kind": "prismatic", "length": length, "beam": beam,
                                          "deadrise_deg": beta_deg},
            "mass": m, "water": {"density": 1025.0, "kinematic_viscosity": 1.19e-6}}


@pytest.fixture(scope="session")
def fridsma_b():
    return load_hull("FridsmaB")


@pytest.fixture(scope="session")
def wedge():
    return hull_from_dict(wedge_hull_dict())


def calm(hull, ns=80, speed=None, **opts):
    return Model(hull, ns, speed or hull.design_speed, WaveComponents.calm(), ModelOptions(**opts))


@pytest.fixture(scope="session")
def fmus(tmp_path_factory):
    """Every FMU of the project, built once per test session (planing.fmi.build)."""
    from planing.fmi.build import build_all
    d = tmp_path_factory.mktemp("fmus")
    return {p.stem: p for p in build_all(d)}


class CliResult:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


def run_cli(args, cwd):
    """``planing ARGS`` in this process (the console script's ``planing.app.cli:main``), from ``cwd``:
    its exit code and what it printed, as a subprocess would give them.  An exception the command
    does not turn into a message propagates (and fails the test), so "no traceback" holds at least
    as strictly as in a subprocess; tests/test_cli.py keeps the subprocess path."""
    import contextlib
    import io
    import os
    from planing.app.cli import main
    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main([str(a) for a in args])
            except SystemExit as e:       # argparse's own refusals
                code = e.code if isinstance(e.code, int) else 2
    finally:
        os.chdir(here)
    if code == 0 and str(args[0]) in ("run", "verify", "experiment"):     # every figure it printed has its unit
        from headline_units import figures_without_units
        assert figures_without_units(out.getvalue()) == [], out.getvalue()
    return CliResult(code, out.getvalue(), err.getvalue())


# --- the compiled kernels every worker needs first, compiled once before the workers start --------
_WARM = r"""
import sys
from planing.app.scenario import load_scenario
if sys.argv[1] == "hull":
    from planing.core.geometry import load_hull
    from planing.core.dynamics.model import Model
    from planing.core.sea import WaveComponents
    from planing.core.simulate import run
    h = load_hull("FridsmaB")
    run(Model(h, 20, h.design_speed, WaveComponents.calm()), 0.004, dt=0.002)
else:
    from planing.core import fuselage as F
    for name in ("table_6_4_accelerated_drop_forward_theta10_u50_w4_a2", "free_global5000"):
        sc = load_scenario(sys.argv[2] + "/scenarios/ditching/" + name + ".toml")
        F.run_ditching(F.ditching_model(sc.hull, 20, sc.options, sc.motion), sc.motion, sc.dt, sc.record_dt)
"""


def pytest_sessionstart(session):
    """With pytest-xdist, compile the two body kernels (the wedge hull's, the circle fuselage's)
    before the workers start, one per core, into the shared compile cache: otherwise every
    worker's first tests compile the same kernel at the same moment (about 10-20 s each on this
    2-core machine, the work done twice).  A warm cache makes this a load (about 3 s).  Runs
    nothing of the tests; a failure here is left to the tests to report."""
    import subprocess
    import sys
    from pathlib import Path
    cfg = session.config
    if hasattr(cfg, "workerinput") or not getattr(cfg.option, "numprocesses", None):
        return
    root = str(Path(__file__).resolve().parents[1])
    procs = [subprocess.Popen([sys.executable, "-c", _WARM, kind, root], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL) for kind in ("hull", "fuselage")]
    for p in procs:
        p.wait()
