
import pytest

from planing.dynamics.model import Model, ModelOptions
from planing.geometry import hull_from_dict, load_hull
from planing.sea import WaveComponents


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
    """Every FMU of the project, built once per test session (planing.fmus.build)."""
    from planing.fmus.build import build_all
    d = tmp_path_factory.mktemp("fmus")
    return {p.stem: p for p in build_all(d)}


class CliResult:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


def run_cli(args, cwd):
    """``planing ARGS`` in this process (the console script's ``planing.cli:main``), from ``cwd``:
    its exit code and what it printed, as a subprocess would give them.  An exception the command
    does not turn into a message propagates (and fails the test), so "no traceback" holds at least
    as strictly as in a subprocess; tests/test_cli.py keeps the subprocess path."""
    import contextlib
    import io
    import os
    from planing.cli import main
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
    return CliResult(code, out.getvalue(), err.getvalue())
