"""What a command prints: every figure with its unit, a height above or below the water, a sweep's
speeds as a range, a load that changes sign by both extremes (planing.app.headline)."""
import math
import re

import numpy as np
import pytest

from headline_units import figures_without_units
from planing.app.analysis.statistics import signed_extremes
from planing.app.headline import headline, height, number, quantity, span


@pytest.mark.parametrize("v,unit,text", [
    (1125.3, "m", "1125 m"), (0.035277, "m", "0.03528 m"), (4.36, "deg", "4.36 deg"), (0.0005, "s", "0.0005 s"),
    (-430123.0, "N", "-430.1 kN"), (21390070.6, "N m", "21.39 MN m"), (9999.0, "N", "9999 N"), (2592080.9, "N/m", "2592 kN/m"),
    (0.0, "g", "0 g"), (3.2e-6, "m", "3.200e-06 m"), (None, "m", "-"), (float("nan"), "g", "-"), (7, "", "7")])
def test_a_quantity_prints_four_digits_and_its_unit_scaled_from_N_to_kN_and_MN(v, unit, text):
    assert quantity(v, unit) == text


def test_a_height_says_above_or_below_the_water_and_a_range_prints_as_a_range():
    assert height(-1.683) == "1.683 m above the water" and height(0.2) == "0.2 m below the water"
    assert height(float("nan")) == "-"
    assert span(2.99, 6.97, "m/s") == "2.99 m/s .. 6.97 m/s" and span(3.0, 3.0, "m/s") == "3 m/s"
    assert number(1e6) == "1.000e+06" and number(-0.001234) == "-0.001234"


def test_the_unit_check_finds_a_bare_figure():
    """The check the other tests apply to every command's output can fail."""
    good = "regular: FridsmaB at 5.977 m/s\n  running trim  4.376 deg\n  segment 8  segment 8: -430 kN at 1.2 s"
    assert figures_without_units(good) == []
    assert figures_without_units("t\n  heave pp cv  2.567e-04") == ["  heave pp cv  2.567e-04"]
    assert figures_without_units("t\n  max hull.theta 0.1098") != []
    assert figures_without_units("t\n  deepest CG  -1.683 m") == []      # (the unit check: the sign is _ditching's)


def test_each_kinds_headline_carries_units_and_the_right_sense():
    """Summaries of each kind as the studies write them (their keys): every figure with its unit, a
    calm sweep titled by its speed range, the free ditching's lowest CG above the water, a segment
    carrying only a negative load reported by it (not as 0 N), a co-simulation's angle in degrees."""
    calm = {"kind": "calm_sweep", "hull": "FridsmaB", "speed_mps": 5.98,
            "calm_water": [{"speed_mps": 2.99, "trim_deg": 5.1, "resistance_N": 12.0, "zG_m": -0.01},
                           {"speed_mps": 6.97, "trim_deg": 3.9, "resistance_N": 14.2, "zG_m": -0.04}]}
    text = headline(calm)
    assert text.splitlines()[0] == "calm_sweep: FridsmaB, 2 speeds 2.99 m/s .. 6.97 m/s" and "5.98" not in text
    t = np.linspace(0.0, 2.0, 201)
    seg = {f"segment {i}": (-430e3 if i == 8 else 1e5) * np.sin(math.pi * t / 2.0) ** 2 for i in range(1, 10)}
    loads = signed_extremes(seg, t, "N")
    assert loads["segment 8"]["min_N"] == pytest.approx(-430e3) and loads["segment 8"]["max_N"] == 0.0
    assert loads["segment 8"]["min_time_s"] == pytest.approx(1.0)
    free = {"kind": "ditching", "hull": "FuselageGlobal5000", "speed_mps": 65.0, "first_contact_time_s": 0.0,
            "peak_F_z_N": 4.703e5, "peak_F_z_time_s": 0.1, "peak_F_x_N": -7.1e4, "peak_M_y_Nm": -1.479e6,
            "peak_vertical_load_factor_cg_g": 1.306, "peak_vertical_acceleration_time_s": 0.1,
            "max_depth_cg_m": -1.683, "segment_loads": loads, "time_to_stop_s": 61.6, "distance_to_stop_m": 1125.3}
    text = headline(free)
    assert "lowest CG" in text and "1.683 m above the water" in text and "segment 8: -430 kN at 1 s" in text
    assert "1125 m" in text
    cosim = {"kind": "cosim", "masters": {"fmpy": {"algorithm": "Gauss-Seidel"}},
             "fmpy": {"max": {"hull.theta": 0.1098, "hull.a_cg": 5.873}, "units": {"hull.theta": "rad",
                                                                                  "hull.a_cg": "m/s2"}}}
    text = headline(cosim)
    assert f"largest hull.theta {math.degrees(0.1098):.4g} deg" in text and "5.873 m/s2" in text
    regular = {"kind": "regular", "hull": "FridsmaB", "speed_mps": 5.977,
               "running_attitude": {"zG_m": -0.0353, "trim_deg": 4.38, "resistance_N": 13.55},
               "response": {"heave_rao": 1.35, "pitch_rao": 1.637, "a_cg_peak_g": 0.587, "a_bow_peak_g": 2.155,
                            "heave_pp_m": 0.0343, "pitch_pp_deg": 4.36, "heave_pp_cv": 1.7e-4, "periods": 4,
                            "encounter_period_s": 0.4136}}
    verify = {"kind": "verify", "recommendation": {"Ns": 80, "dt_s": 0.002, "tcs": 1.2, "cost": 1.5, "rmse": 1e-4,
                                                   "meets_target": True}, "tc_s": [[1.0, 2.0]], "grid_wall_s": 60.0,
              "cases": 25, "diverged": [], "normalisation": "heave / H, pitch / (2 pi H / lambda), accelerations / g"}
    rig = dict(verify, normalisation="heave / R, pitch / 1 rad, accelerations / g")
    assert "0.0001 x the wave height H (heave / H)" in headline(verify)
    assert "0.0001 x the section radius R (heave / R)" in headline(rig)
    assert "cost 1.5 x the cheapest case in evaluations x strips, measured Tcs 1.2 x the cheapest" in headline(verify)
    experiment = {"kind": "experiment", "first_impact_time_s": 0.3, "max_impact_time_s": 0.31, "max_derived_g": 5.0,
                  "max_filtered_g": 4.2, "cutoff_Hz": 40.0, "impact_velocity_mps": 2.8, "peak_F_h_N": 900.0,
                  "mean_friction_before_impact_N": 8.0}
    rao = {"kind": "rao", "hull": "FridsmaB", "speed_mps": 5.977, "wave_height_m": 0.0254,
           "running_attitude": {"zG_m": -0.0353, "trim_deg": 4.38},
           "rao": [{"wavelength_over_length": 3.0, "heave_rao": 1.3, "pitch_rao": 1.6, "a_cg_peak_g": 0.6,
                    "a_bow_peak_g": 2.1}]}
    for s in (calm, free, cosim, regular, verify, experiment, rao):
        text = headline(s)
        assert figures_without_units(text) == [], text
        raw = [w for line in text.splitlines()[1:] if "hull." not in line for w in re.findall(r"\b[a-z]+_[a-z_]+\b", line)]
        assert raw == [], text       # no raw key names (a_cg_peak_g, heave_pp_cv)
