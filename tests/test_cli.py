"""The command line and the scenarios end to end."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from planing.checks import DefinitionError
from planing.scenario import load_scenario, scenario_from_dict
from planing.studies import run_scenario

ROOT = Path(__file__).resolve().parents[1]


def test_default_scenario_end_to_end(tmp_path):
    out = tmp_path / "rao"
    p = subprocess.run([sys.executable, "-m", "planing.cli", "run", str(ROOT / "scenarios" / "fridsma_b_rao.toml"),
                        "-o", str(out)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    s = json.loads((out / "summary.json").read_text())
    for f in ("rao.nc", "rao.csv", "rao.png", "summary.json"):
        assert (out / f).stat().st_size > 0
    assert s["kind"] == "rao" and s["hull"] == "FridsmaB"
    rao = {r["wavelength_over_length"]: r for r in s["rao"]}
    assert set(rao) == {1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0}
    # regression values (this code, Ns 80, dt 0.002 s, RK4; 2% / 5% tolerance)
    assert rao[3.0]["heave_rao"] == pytest.approx(1.383, rel=0.02)
    assert rao[3.0]["pitch_rao"] == pytest.approx(2.009, rel=0.02)
    assert rao[3.0]["a_cg_peak_g"] == pytest.approx(0.801, rel=0.05)
    # long waves: the hull follows the wave (RAO -> 1 from above as lambda/L grows past resonance)
    assert 0.8 < rao[6.0]["heave_rao"] < 2.0
    assert rao[1.0]["heave_rao"] < 0.5   # short waves: the hull does not follow
    assert 3.0 < s["running_attitude"]["trim_deg"] < 6.0


def test_bad_scenario_exits_2_naming_the_field(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('[scenario]\nkind = "rao"\nhull = "FridsmaB"\n[model]\nns = 5\n')
    p = subprocess.run([sys.executable, "-m", "planing.cli", "run", str(f), "-o", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "model.ns" in p.stderr


@pytest.mark.parametrize("table,key", [("model", "nss"), ("sea", "heigth"), ("nonsense", "x")])
def test_unknown_keys_are_refused(table, key):
    d = {"scenario": {"kind": "regular", "hull": "FridsmaB"}, table: {key: 1}}
    with pytest.raises(DefinitionError, match=key if table != "nonsense" else "table"):
        scenario_from_dict(d)


@pytest.mark.parametrize("d,field", [
    ({"scenario": {"kind": "sail", "hull": "FridsmaB"}}, "scenario.kind"),
    ({"scenario": {"kind": "rao", "hull": "FridsmaB"}, "model": {"dt": 0.5}}, "model.dt"),
    ({"scenario": {"kind": "rao", "hull": "FridsmaB"}, "model": {"integrator": "euler"}}, "model.integrator"),
    ({"scenario": {"kind": "rao", "hull": "FridsmaB"}, "model": {"speed": -3.0}}, "model.speed"),
    ({"scenario": {"kind": "rao", "hull": "FridsmaB"}, "model": {"cdc": float("nan")}}, "model.cdc"),
])
def test_bad_values_are_refused(d, field):
    with pytest.raises(DefinitionError, match=field.replace(".", r"\.")):
        scenario_from_dict(d)


def test_calm_sweep_scenario(tmp_path):
    sc = scenario_from_dict({"scenario": {"kind": "calm_sweep", "hull": "FridsmaB"},
                             "calm": {"v_over_sqrtL": [5.0, 6.0], "porpoising_duration": 8.0}})
    s = run_scenario(sc, tmp_path)
    rows = s["calm_water"]
    assert len(rows) == 2
    for r in rows:
        assert abs(r["trim_deg"] - r["savitsky_trim_deg"]) < 1.0
        assert r["porpoising"] == 0.0
    assert (tmp_path / "calm_water.png").exists() and (tmp_path / "calm_water.nc").exists()


def test_irregular_scenario(tmp_path):
    sc = load_scenario(ROOT / "scenarios" / "irregular_run1_zarnick10.toml")
    sc.raw["run"]["duration"] = 30.0
    s = run_scenario(sc, tmp_path)
    assert s["waves"]["components"] == 10
    assert s["waves"]["significant_height_m"] == pytest.approx(0.222 * sc.hull.beam, rel=1e-3)
    st = s["statistics"]
    b = st["a_bow"]
    assert b["impacts"] > 10 and b["impact_tenth_highest_g"] >= b["impact_significant_g"] >= b["impact_mean_g"]
    # one impact per encounter at most twice over (30 s at the peak encounter period), far fewer than
    # the local maxima of the sampled record
    assert b["impacts"] <= 2 * 30.0 / b["encounter_period_s"] < b["all_maxima"]["peaks"]
    assert b["impact_mean_g"] > b["all_maxima"]["mean_g"]
    assert (tmp_path / "time_history.csv").exists() and (tmp_path / "load_distribution.png").exists()
    lines = (tmp_path / "load_distribution.csv").read_text().splitlines()
    assert lines[0].startswith("x_from_transom_m") and len(lines) == sc.ns + 1


@pytest.mark.parametrize("name", sorted(p.name for p in (ROOT / "scenarios").glob("*.toml")))
def test_every_shipped_scenario_parses(name):
    load_scenario(ROOT / "scenarios" / name)
