"""Bad command-line input: exit 2 with the field named and no traceback; summaries that strict JSON
parsers read (no NaN).  Table-driven."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# (command-line arguments, text the message must hold)
BAD_COMMANDS = [
    (["fmu", "build", "--only", "Nope"], "fmu build --only ['Nope']: not FMUs of this project"),
    (["fmu", "build", "--sections", "-3"], "fmu build --sections = -3: must be an integer in [1, 64]"),
    (["bench", "--duration", "nan"], "bench --duration = nan: must be a number in (0, 1e4] s"),
    (["bench", "--duration", "-1"], "bench --duration = -1.0: must be a number in (0, 1e4] s"),
]


@pytest.mark.parametrize("args, text", BAD_COMMANDS)
def test_bad_commands_exit_2_naming_the_field(tmp_path, args, text):
    p = subprocess.run([sys.executable, "-m", "planing.cli", *args, *(["-o", str(tmp_path)] if args[0] == "fmu"
                                                                       else [])],
                       capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 2, p.stderr
    assert text in p.stderr and "Traceback" not in p.stderr, p.stderr


def _strict(text):
    def refuse(c):
        raise ValueError(f"not strict JSON: {c}")
    return json.loads(text, parse_constant=refuse)


def test_a_summary_with_a_quantity_that_does_not_exist_is_strict_json(tmp_path):
    """Fridsma B does not porpoise: its porpoising period does not exist and is written null."""
    from planing.scenario import scenario_from_dict
    from planing.studies import run_scenario
    sc = scenario_from_dict({"scenario": {"kind": "calm_sweep", "hull": "FridsmaB"}, "model": {"ns": 40},
                             "calm": {"speeds": [5.98], "porpoising_duration": 3.0}})
    run_scenario(sc, tmp_path)
    s = _strict((tmp_path / "summary.json").read_text())
    row = s["calm_water"][0]
    assert row["porpoising"] == 0.0 and row["porpoising_period_s"] is None


# (scenario tables to merge into a valid regular scenario, the field the refusal must name)
BAD_SCENARIOS = [
    ({"run": {"duration": 1.0}}, "run.duration = 1.0"),
    ({"run": {"duration": "x"}}, "run.duration = 'x': must be a number"),
    ({"model": {"record_dt": 1e6}}, "model.record_dt = 1000000.0"),
    ({"model": {"integrator": ["rk4"]}}, "model.integrator = ['rk4']"),
    ({"sea": {"kind": "calm"}}, "sea.kind = 'calm'"),
    ({"sea": {"kind": "regular", "heading_deg": 180.0}}, "sea.heading_deg = 180.0"),
    ({"sea": {"kind": "regular", "seed": -1}}, "sea.seed = -1"),
    ({"rao": {"periods": 0}}, "rao.periods = 0"),
    ({"rao": {"periods": -1}}, "rao.periods = -1"),
    ({"rao": {"wavelengths_over_length": []}}, "rao.wavelengths_over_length = []"),
    ({"rao": {"wavelengths_over_length": [3.0, 3.0]}}, "distinct values"),
    ({"rao": {"wavelengths_over_length": 3.0}}, "rao.wavelengths_over_length = 3.0"),
    ({"rao": {"headings_deg": [0, "x"]}}, "rao.headings_deg"),
    ({"calm": {"speeds": []}}, "calm.speeds = []"),
    ({"calm": {"porpoising": "no"}}, "calm.porpoising = 'no'"),
    ({"run": {"seeds": 5}}, "run.seeds = 5"),
    ({"run": {"duration": 100.0, "settle": 200.0}}, "run.settle = 200.0"),
]


@pytest.mark.parametrize("extra, text", BAD_SCENARIOS)
def test_bad_scenarios_are_refused_naming_the_field(tmp_path, extra, text):
    from planing.checks import DefinitionError
    from planing.scenario import scenario_from_dict
    from planing.studies import run_scenario
    d = {"scenario": {"kind": "regular", "hull": "FridsmaB"}, "model": {"ns": 40},
         "sea": {"kind": "regular", "height_over_beam": 0.1, "wavelength_over_length": 3.0}}
    for k, v in extra.items():
        d[k] = dict(d.get(k, {}), **v)
    with pytest.raises(DefinitionError, match=text.replace("[", r"\[").replace("]", r"\]").replace("(", r"\(")
                       .replace(")", r"\)")):
        run_scenario(scenario_from_dict(d), tmp_path)


def test_bad_files_are_refused_naming_them(tmp_path):
    from planing.checks import DefinitionError
    from planing.geometry import load_hull
    from planing.scenario import load_scenario
    (tmp_path / "bin.toml").write_bytes(b"\x00\xff\xfe\x00garbage")
    (tmp_path / "utf16.toml").write_bytes('[scenario]\nkind = "rao"\n'.encode("utf-16"))
    (tmp_path / "dir.toml").mkdir()
    for f, text in (("bin.toml", "must be UTF-8 text"), ("utf16.toml", "must be UTF-8 text"),
                    ("dir.toml", "must be a file"), ("none.toml", "not found")):
        with pytest.raises(DefinitionError, match=text):
            load_scenario(tmp_path / f)
    hull = (ROOT / "models" / "FridsmaB.toml").read_text()
    (tmp_path / "typo.toml").write_text(hull.replace("lcg = ", "lcgg = 0.9\nlcg = "))
    with pytest.raises(DefinitionError, match=r"mass.lcgg = 0.9: must be a known key of \[mass\]"):
        load_hull(tmp_path / "typo.toml")
    (tmp_path / "table.toml").write_text(hull + "\n[engine]\npower = 1.0\n")
    with pytest.raises(DefinitionError, match=r"engine = .*must be a known key or table"):
        load_hull(tmp_path / "table.toml")


def test_an_output_folder_that_is_a_file_is_refused(tmp_path):
    f = tmp_path / "result.txt"
    f.write_text("a user's file")
    p = subprocess.run([sys.executable, "-m", "planing.cli", "run", str(ROOT / "scenarios" / "fridsma_b_calm.toml"),
                        "-o", str(f)], capture_output=True, text=True)
    assert p.returncode == 2 and "must be a folder" in p.stderr and "Traceback" not in p.stderr, p.stderr
    assert f.read_text() == "a user's file"          # nothing a user wrote is overwritten


def test_a_record_too_large_for_memory_is_refused_before_it_is_allocated():
    from planing.checks import DefinitionError
    from planing.geometry import load_hull
    from planing.dynamics.model import Model
    from planing.sea import WaveComponents
    from planing.simulate import run
    h = load_hull("FridsmaB")
    with pytest.raises(DefinitionError, match=r"run.duration = 1000000000.0: must be a run whose record fits in 2 GiB"):
        run(Model(h, 40, h.design_speed, WaveComponents.calm()), 1e9, dt=0.002)
