"""A wedge hull entering calm water flat (theta = 0) at constant velocity: every section is the
same 2D wedge, so the strip integral must be Wagner's sectional force with pile-up times the
length, exactly (layer 1: analytic)."""
import math

import pytest

from planing.core.kernel import layout as L
from planing.core.dynamics.model import Model, ModelOptions
from planing.core.geometry import hull_from_dict
from planing.core.hydro.laws import pile_up_factor
from planing.core.sea import WaveComponents

from conftest import wedge_hull_dict

BETA = 20.0
V = 1.5  # m/s downward


def _model(dmdx="continuous", cm_law="zarnick", beta=BETA, **opts):
    hull = hull_from_dict(wedge_hull_dict(beta))
    # no drag, no buoyancy, no transom correction: the pure momentum force
    return Model(hull, 41, 1e-3, WaveComponents.calm(),
                 ModelOptions(cm_law=cm_law, cdc=0.0, abf=0.0, abf_law="constant", transom_correction=False, dmdx=dmdx,
                              **opts))


def _state(model, h):
    zk = model.hull.vcg  # keel depth below the CG
    return model.layout.state(zG=h - zk, zG_dot=V)


@pytest.mark.parametrize("dmdx", ["continuous", "by_parts"])
@pytest.mark.parametrize("cm_law", ["zarnick", "payne"])
def test_constant_velocity_entry_is_wagner_with_pile_up(dmdx, cm_law):
    m = _model(dmdx, cm_law)
    beta = math.radians(BETA)
    cpu = pile_up_factor(beta)
    cm = m.st[L.S_CM, 0]
    rho = m.hull.water.density
    for h in (0.005, 0.01, 0.02):
        out = m.prescribed_loads(0.0, _state(m, h), 0.0, 0.0)
        # Wagner: f = d(m_a V)/dt = m_a_dot V, m_a = Cm pi/2 rho (Cpu h / tan b)^2, h_dot = V
        f_wagner = cm * math.pi * rho * (cpu / math.tan(beta)) ** 2 * h * V * V
        assert out["F_h"] == pytest.approx(f_wagner * m.hull.length, rel=1e-12)
        assert out["M_h"] == pytest.approx(0.0, abs=1e-9 * f_wagner)


def test_zone_logic_at_the_chine():
    m = _model()
    beta = math.radians(BETA)
    cpu = pile_up_factor(beta)
    a = 0.5 * m.hull.beam * math.tan(beta)   # chine height above the keel
    h_chine = a / cpu                        # pile-up reaches the chine
    below = m.prescribed_loads(0.0, _state(m, h_chine * (1 - 1e-6)), 0.0, 0.0)
    above = m.prescribed_loads(0.0, _state(m, h_chine * (1 + 1e-6)), 0.0, 0.0)
    # m_a is continuous through the chine: the added mass is frozen at its chine value
    assert above["A_zz"] == pytest.approx(below["A_zz"], rel=1e-5)
    assert above["A_zz"] == pytest.approx(m.st[L.S_CM, 0] * math.pi / 2 * m.hull.water.density
                                          * (0.5 * m.hull.beam) ** 2 * m.hull.length, rel=1e-9)
    # ... while m_a_dot (the slamming force) drops to zero once the chine is wet (zone C)
    assert below["F_h"] > 0.1
    assert above["F_h"] == pytest.approx(0.0, abs=1e-9)
    # a dry keel (zone A) carries nothing
    dry = m.prescribed_loads(0.0, _state(m, -0.01), 0.0, 0.0)
    assert dry["F_h"] == 0.0 and dry["A_zz"] == 0.0 and dry["L_k"] == 0.0


def test_added_mass_force_of_an_accelerating_section():
    """With an acceleration the force gains m_a zG_ddot (the V_dot term) and the mass matrix
    holds exactly that coefficient."""
    m = _model()
    h = 0.01
    acc = 3.0
    a0 = m.prescribed_loads(0.0, _state(m, h), 0.0, 0.0)
    a1 = m.prescribed_loads(0.0, _state(m, h), acc, 0.0)
    assert a1["F_h"] - a0["F_h"] == pytest.approx(a0["A_zz"] * acc, rel=1e-12)
    # generalised heave force is minus the normal force at theta = 0 (z down, force up)
    assert a1["Q_z"] == pytest.approx(-a1["F_h"], rel=1e-12)


@pytest.mark.parametrize("beta_deg, z_max", [(10.0, 0.5556), (20.0, 0.5087), (30.0, 0.4243)])
def test_the_similarity_pile_up_wets_the_similarity_solutions_width_and_its_force_follows(beta_deg, z_max):
    """pile_up = similarity: the strips' added mass is Wagner's on the wetted half-width
    c = (1 + z_max/Vt) V t / tan(beta) of Zhao & Faltinsen's similarity solution (Faltinsen 2005
    Table 8.3, the spray-root heights z_max/Vt), read back from the body's added mass, and the
    slamming force is its rate d(m_a)/dt V."""
    m = _model(pile_up="similarity", beta=beta_deg)
    beta = math.radians(beta_deg)
    rho, length = m.hull.water.density, m.hull.length
    h_chine = 0.5 * m.hull.beam * math.tan(beta) / (1 + z_max)       # (the spray root at the chine)
    for h in (0.1 * h_chine, 0.4 * h_chine, 0.9 * h_chine):     # h = V t: a constant-speed entry's
        out = m.prescribed_loads(0.0, _state(m, h), 0.0, 0.0)
        c = math.sqrt(out["A_zz"] / (0.5 * math.pi * rho * length))       # Cm = 1 (zarnick)
        assert c * math.tan(beta) / h - 1.0 == pytest.approx(z_max, rel=1e-9)
        f = math.pi * rho * c * ((1 + z_max) / math.tan(beta)) * V * V * length
        assert out["F_h"] == pytest.approx(f, rel=1e-9)
