"""Section laws against their closed forms (layer 1: analytic)."""
import math

import pytest

from planing.hydro.laws import (CM_LAWS, added_mass_coefficient, ittc57_friction, pile_up_factor,
                                transom_factor)


def test_pile_up_limits():
    assert pile_up_factor(0.0) == pytest.approx(math.pi / 2)      # Wagner's flat plate
    assert pile_up_factor(math.pi / 2) == pytest.approx(1.0)      # a vertical wall: no pile-up
    assert pile_up_factor(math.radians(20)) == pytest.approx(math.pi / 2 - math.radians(20) * (1 - 2 / math.pi))


@pytest.mark.parametrize("law", sorted(CM_LAWS))
def test_cm_tends_to_wagner_at_small_deadrise(law):
    assert added_mass_coefficient(1e-4, CM_LAWS[law], 0.0) == pytest.approx(1.0, abs=2e-3)


def test_cm_values():
    b = math.radians(30)
    assert added_mass_coefficient(b, CM_LAWS["payne"], 0) == pytest.approx((1 - b / (2 * math.pi)) ** 2)
    # Faltinsen's similarity solution at 30 deg, evaluated by hand from the gamma-function form
    assert added_mass_coefficient(b, CM_LAWS["faltinsen"], 0) == pytest.approx(0.8276, abs=2e-4)
    assert added_mass_coefficient(b, CM_LAWS["vorus"], 1.0) == pytest.approx(1.0)   # K_AR = 1: Wagner
    assert added_mass_coefficient(b, CM_LAWS["vorus"], 0.0) == pytest.approx(1 - 0.4 / 3)
    # all laws give a reduction (0.6 .. 1) over the planing range
    for law in CM_LAWS.values():
        for deg in (5, 10, 20, 30, 40):
            assert 0.6 <= added_mass_coefficient(math.radians(deg), law, 0.0) <= 1.0 + 1e-12


def test_ittc57_line():
    assert ittc57_friction(1e6) == pytest.approx(0.075 / 16)
    assert ittc57_friction(1e7) == pytest.approx(0.075 / 25)
    assert ittc57_friction(10.0) == 0.0


def test_transom_factor_and_derivative():
    B, U, g = 0.2286, 6.0, 9.80665
    c0, _ = transom_factor(0.0, B, U, g)
    assert c0 == 0.0
    assert transom_factor(1.0, B, U, g)[0] == pytest.approx(1.0, abs=1e-6)
    x, e = 0.05, 1e-6
    num = (transom_factor(x + e, B, U, g)[0] - transom_factor(x - e, B, U, g)[0]) / (2 * e)
    assert transom_factor(x, B, U, g)[1] == pytest.approx(num, rel=1e-6)
    # seed 3.9: the argument is 2.5 (x' - x'_tr) / (0.34 B C_v)
    cv = U / math.sqrt(g * B)
    assert transom_factor(x, B, U, g)[0] == pytest.approx(math.tanh(2.5 * x / (0.34 * B * cv)))
