"""Hull definitions: every model file loads; bad definitions are refused naming the field."""
import math
from pathlib import Path

import numpy as np
import pytest

from planing.core.checks import DefinitionError
from planing.core.geometry import hull_from_dict, load_hull, models_dir

from conftest import wedge_hull_dict

MODELS = sorted(p.stem for p in models_dir().glob("*.toml"))


def test_all_fridsma_models_and_rosen_garme_exist():
    assert {f"Fridsma{c}" for c in "ABCDEFGHIJKLMNOP"} <= set(MODELS)
    assert "RosenGarme" in MODELS


@pytest.mark.parametrize("name", MODELS)
def test_model_loads_and_samples(name):
    h = load_hull(name)
    for ns in (10, 80, 201):
        st = h.stations(ns)
        # the strips run from the aft end (a fuselage's tail-separation line) to the bow
        assert st["x"][0] == h.strips_from and st["x"][-1] == pytest.approx(h.length)
        assert np.all(np.diff(st["x"]) > 0)
        assert st["weight"].sum() == pytest.approx(h.length - h.strips_from)
        if h.is_fuselage:     # circular sections: radius, and the section's height its diameter
            assert np.all(st["radius"] >= 0) and st["radius"].max() == pytest.approx(h.beam / 2, rel=1e-6)
            assert np.allclose(st["depth"], 2 * st["radius"]) and np.all(st["half_beam"] == st["radius"])
        else:
            assert np.all((st["beta"] > 0) & (st["beta"] < math.radians(60)))
    assert 0 < h.lcg < h.length
    assert h.mass > 0 and h.iyy > 0


def test_fridsma_b_particulars():
    h = load_hull("FridsmaB")
    assert h.beam == pytest.approx(0.2286)
    assert h.length == pytest.approx(5 * 0.2286)
    # C_Delta = Delta/(rho g B^3) = 0.608 in fresh water
    assert h.mass / (h.water.density * h.beam ** 3) == pytest.approx(0.608)
    assert h.lcg == pytest.approx(h.length * (1 - 0.62))
    assert h.pitch_gyradius == pytest.approx(0.255 * h.length)
    assert h.bow_accelerometer == pytest.approx(0.9 * h.length)
    assert h.design_speed == pytest.approx(5.99, abs=0.02)
    st = h.stations(81)
    # prismatic aft of the bow, elliptic bow closing to the stem
    assert np.allclose(st["half_beam"][st["x"] <= h.length - h.beam], 0.5 * h.beam)
    assert st["half_beam"][-1] == pytest.approx(0.0, abs=1e-12)
    assert st["keel_depth"][-1] == pytest.approx(h.vcg - 0.5 * h.beam)


def _bad(mutate):
    d = wedge_hull_dict()
    mutate(d)
    return d


BAD = [
    ("geometry.beam", lambda d: d["geometry"].__setitem__("beam", -0.2)),
    ("geometry.beam", lambda d: d["geometry"].__setitem__("beam", 0.0)),
    ("geometry.length", lambda d: d["geometry"].__setitem__("length", float("inf"))),
    ("geometry.deadrise_deg", lambda d: d["geometry"].__setitem__("deadrise_deg", 0.0)),
    ("geometry.deadrise_deg", lambda d: d["geometry"].__setitem__("deadrise_deg", 60.0)),
    ("geometry.deadrise_deg", lambda d: d["geometry"].__setitem__("deadrise_deg", float("nan"))),
    ("mass.lcg", lambda d: d["mass"].__setitem__("lcg", 1.5)),
    ("mass.lcg", lambda d: d["mass"].__setitem__("lcg", -0.1)),
    ("mass.vcg", lambda d: d["mass"].__setitem__("vcg", -0.1)),
    ("mass.mass", lambda d: d["mass"].__setitem__("mass", float("nan"))),
    ("mass.pitch_gyradius", lambda d: d["mass"].__setitem__("pitch_gyradius", 0.0)),
    ("water.density", lambda d: d.__setitem__("water", {"density": -1000.0})),
    ("geometry.kind", lambda d: d["geometry"].__setitem__("kind", "catamaran")),
    ("geometry.bow_length", lambda d: d["geometry"].__setitem__("bow_length", 2.0)),
]


@pytest.mark.parametrize("field,mutate", BAD, ids=[f"{b[0]}-{i}" for i, b in enumerate(BAD)])
def test_bad_definition_names_the_field(field, mutate):
    with pytest.raises(DefinitionError, match=field.replace(".", r"\.")):
        hull_from_dict(_bad(mutate))


def _stations(**over):
    t = {"x": [0.0, 0.5, 1.0], "deadrise_deg": [20.0, 25.0, 40.0], "chine_half_beam": [0.1, 0.1, 0.02],
         "keel_height": [0.0, 0.0, 0.05]}
    t.update(over)
    return {"name": "v", "geometry": {"kind": "stations", "stations": t},
            "mass": {"mass": 5.0, "lcg": 0.4, "vcg": 0.08, "pitch_gyradius": 0.25}}


@pytest.mark.parametrize("field,over", [
    ("stations.x", {"x": [0.0, 0.6, 0.5]}),
    ("stations.x", {"x": [0.0, 0.5, float("nan")]}),
    ("stations.deadrise_deg", {"deadrise_deg": [20.0, 70.0, 40.0]}),
    ("stations.chine_half_beam", {"chine_half_beam": [-0.1, 0.1, 0.02]}),
    ("stations", {"keel_height": [0.0, 0.0]}),
])
def test_bad_station_table(field, over):
    with pytest.raises(DefinitionError, match=field.replace(".", r"\.")):
        hull_from_dict(_stations(**over))


def test_station_hull_interpolates():
    h = hull_from_dict(_stations())
    st = h.stations(21)
    assert st["beta"][10] == pytest.approx(math.radians(25.0))
    assert st["keel_depth"][-1] == pytest.approx(0.08 - 0.05)


def test_ns_below_ten_is_refused(fridsma_b):
    with pytest.raises(DefinitionError, match="Ns"):
        fridsma_b.stations(5)


def test_unknown_model_lists_the_known_ones():
    with pytest.raises(DefinitionError, match="FridsmaB"):
        load_hull("NoSuchHull")


def test_the_fridsma_model_files_match_seed_table_3_10():
    """The shipped Fridsma body files against seed Table 3.10 (data/regular_wave_configs_table_3_10.csv):
    design speed, VCG, LCG, pitch gyradius, displacement volume.  Model A's LCG follows Fridsma's own
    59 % L aft of the stem (Table 2.1, the development data's model): 0.469 m from the transom, where
    Table 3.10 lists 0.44 m, the value of model B (a difference of 2.5 % L, stated in models/README.md)."""
    import pandas as pd
    from planing.core.constants import v_over_sqrtL
    t = pd.read_csv(Path(__file__).resolve().parents[1] / "data" / "regular_wave_configs_table_3_10.csv", comment="#")
    for r in t.itertuples():
        h = load_hull(f"Fridsma{r.model}")
        assert v_over_sqrtL(h.design_speed, h.length) == pytest.approx(r.v_over_sqrtL, rel=1e-6)
        assert float(np.degrees(h.beta_table[0])) == pytest.approx(r.beta_deg)
        assert h.vcg == pytest.approx(0.06)
        assert h.mass / h.water.density == pytest.approx(0.0074, rel=0.03)
        assert h.pitch_gyradius == pytest.approx(r.kyy_m, rel=0.02)
        if r.model == "A":
            assert h.lcg == pytest.approx(0.41 * h.length, abs=1e-4) and h.lcg - r.lcg_m_from_transom == pytest.approx(
                0.029, abs=0.002)
        else:
            assert h.lcg == pytest.approx(r.lcg_m_from_transom, abs=0.01)
