"""An install that is not editable (issue 42): the package carries its data (the body files, the
FMUs' binary source and the FMI headers), so a hull, a ditching and a co-simulation scenario run
from a folder that is not the checkout, with the installed copy, not the checkout's sources."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The checkout installed as a wheel would be (pip, no dependencies: the rest from this
    environment) into a folder of its own, put first on the path."""
    site = tmp_path_factory.mktemp("site")
    p = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(site), str(ROOT)],
                       capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        pytest.skip(f"pip could not build the package here: {p.stderr[-500:]}")
    return site


def _planing(args, cwd, site):
    env = dict(os.environ, PYTHONPATH=str(site))
    return subprocess.run([sys.executable, "-m", "planing.app.cli", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=900)


def test_the_installed_package_has_its_data_and_is_the_one_imported(installed, tmp_path):
    env = dict(os.environ, PYTHONPATH=str(installed))
    code = ("import planing, planing.core.geometry as g, planing.fmi.build as b; print(planing.__file__); "
            "print(g.models_dir()); print(g.load_hull('FridsmaB').name); print(b.BINARY_SOURCE.is_file(), "
            "(b.FMI2_HEADERS / 'fmi2Functions.h').is_file())")
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    where, models, name, sources = p.stdout.splitlines()
    assert Path(where).is_relative_to(installed) and Path(models).is_relative_to(installed)
    assert name == "FridsmaB" and sources == "True True"


@pytest.mark.parametrize("scenario, shorter", [
    ("fridsma_b_regular.toml", ["--duration", "5"]),
    ("ditching/rig_theta8_u3.toml", ["--duration", "0.3"]),
    ("cosim_fridsma_b_regular.toml", ["--stop-time", "0.5"]),
])
def test_an_install_that_is_not_editable_runs_scenarios_from_another_folder(installed, tmp_path, scenario, shorter):
    """The scenario copied into a user's folder (a co-simulation builds its FMUs there, from the
    installed package), run from another one."""
    mine = tmp_path / "mine" / "scenarios"
    mine.mkdir(parents=True)
    shutil.copy2(ROOT / "scenarios" / scenario, mine / Path(scenario).name)
    here = tmp_path / "elsewhere"
    here.mkdir()
    p = _planing(["run", str(mine / Path(scenario).name), *shorter, "-o", "out"], here, installed)
    assert p.returncode == 0, p.stderr[-3000:]
    assert (here / "out" / "summary.json").is_file()
