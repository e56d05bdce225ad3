"""planing animate OUT_DIR: a GIF of a run from what it wrote, for a ditching and a hull run."""
import math
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

from planing.app.cli import main as cli

ROOT = Path(__file__).resolve().parents[1]


def _frames(gif: Path) -> int:
    with Image.open(gif) as im:
        return im.n_frames


def test_a_ditching_run_is_animated(tmp_path):
    sc = tmp_path / "rig.toml"
    sc.write_text((ROOT / "scenarios" / "ditching" / "rig_theta8_u3.toml").read_text()
                  .replace("ns = 100", "ns = 40").replace("duration = 0.45 ", "duration = 0.3  "))
    out = tmp_path / "out"
    assert cli(["run", str(sc), "-o", str(out)]) == 0
    assert cli(["animate", str(out), "--frames", "8"]) == 0
    assert _frames(out / "animation.gif") == 8


def test_a_hull_run_is_animated_and_a_folder_without_a_run_refused(tmp_path):
    sc = tmp_path / "reg.toml"
    sc.write_text('[scenario]\nkind = "regular"\nhull = "FridsmaB"\n[model]\nns = 40\nramp_time = 0.5\n[sea]\n'
                  'kind = "regular"\nheight_over_beam = 0.111\nwavelength_over_length = 3.0\n[run]\nduration = 3.5\n')
    out = tmp_path / "out"
    assert cli(["run", str(sc), "-o", str(out)]) == 0
    assert cli(["animate", str(out), "--frames", "6"]) == 0
    assert _frames(out / "animation.gif") == 6
    p = subprocess.run([sys.executable, "-m", "planing.app.cli", "animate", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 2 and "OUT_DIR" in p.stderr and "Traceback" not in p.stderr
    p = subprocess.run([sys.executable, "-m", "planing.app.cli", "animate", str(out), "--frames", "1"], capture_output=True,
                       text=True)
    assert p.returncode == 2 and "--frames = 1: must be an integer in [2, 2000]" in p.stderr, p.stderr


def test_an_rao_is_animated_at_its_peak_in_the_studys_own_wave():
    """The wave of the animation is the study's: height H (the amplitude H/2), at the wavelength of
    the largest heave RAO (it was half the study's height)."""
    from planing.app.animate import rao_peak_wave
    from planing.app.scenario import load_scenario
    sc = load_scenario(ROOT / "scenarios" / "fridsma_b_rao.toml")
    s = {"wave_height_m": 0.0254, "rao": [{"wavelength_over_length": 2.0, "heave_rao": 0.7},
                                          {"wavelength_over_length": 4.0, "heave_rao": 1.2}]}
    peak, w = rao_peak_wave(sc, s)
    assert peak["wavelength_over_length"] == 4.0
    assert w.a[0] == pytest.approx(0.0127, rel=1e-12) and w.k[0] == pytest.approx(2 * math.pi / (4.0 * sc.hull.length))
