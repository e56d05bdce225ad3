"""The floating attitude (planing.app.analysis.hydrostatics) against the circle's analytic segments and
a cylinder's equilibrium, and the strip kernel's buoyancy against it: at the hydrostatic attitude
the kernel's fuselage has no acceleration; the low-speed tail switch (low_speed_tail) in the
native run and the Fuselage FMU."""
import math

import numpy as np
import pytest

from planing.app.analysis.hydrostatics import BodyHydrostatics, segment
from planing.core.checks import DefinitionError
from planing.core import fuselage as F
from planing.core.kernel.layout import SURGE_HEAVE_PITCH
from planing.core.dynamics.model import Model
from planing.core.geometry import load_hull
from planing.core.hydro.laws import tail_attachment, volume_froude
from planing.core.options import ModelOptions
from planing.core.sea import WaveComponents

from harness import Slave

OPTS = ModelOptions(**F.FUSELAGE_DEFAULTS)


def test_the_circle_segment_is_the_analytic_one():
    R = 1.3
    a, below = segment(np.array([0.0, R, 2 * R, 3 * R]), np.full(4, R), np.full(4, R))
    assert a == pytest.approx([0.0, math.pi * R * R / 2, math.pi * R * R, math.pi * R * R], rel=1e-12)
    assert below[1] == pytest.approx(4 * R / (3 * math.pi), rel=1e-12) and abs(below[2]) < 1e-12
    # a quarter-depth segment: t = acos(1/2) = pi/3, A = R^2 (t - sin t cos t)
    t = math.pi / 3
    a2, b2 = segment(np.array([R / 2]), np.array([R]), np.array([R]))
    assert a2[0] == pytest.approx(R * R * (t - math.sin(t) * math.cos(t)), rel=1e-12)
    assert b2[0] == pytest.approx(4 * R * math.sin(t) ** 3 / (3 * (2 * t - math.sin(2 * t))), rel=1e-12)


def _cylinder(tmp_path, lcg_from_nose=5.0):
    f = tmp_path / "Cyl.toml"
    f.write_text(f'''name = "Cyl"
[geometry]
kind = "fuselage"
section_law = "circle"
[geometry.stations]
x = [0, 10]
radius = [1, 1]
bottom_height = [0, 0]
[mass]
mass = 1000
lcg = {lcg_from_nose}
vcg = 1.0
pitch_gyradius = 3.0
[water]
density = 1025.0
''')
    return load_hull(f)


@pytest.mark.parametrize("lever", ["strip", "exact"])
def test_a_cylinder_floats_level_half_submerged_at_half_its_displacement(tmp_path, lever):
    hull = _cylinder(tmp_path)
    half = 1025.0 * math.pi * 1.0 * 10.0 / 2
    eq = BodyHydrostatics(hull, lever=lever).floating(half)
    assert eq.zG == pytest.approx(0.0, abs=1e-9) and eq.theta == pytest.approx(0.0, abs=1e-9)   # the axis at the water
    assert eq.volume == pytest.approx(math.pi * 10.0 / 2, rel=1e-9)
    with pytest.raises(DefinitionError, match="mass"):
        BodyHydrostatics(hull).floating(2.1 * half)


def test_a_cylinder_with_its_cg_aft_trims_by_the_shifted_centre_of_buoyancy(tmp_path):
    """CG 1 m aft of the middle: the buoyancy's centre moves aft by 1 m; the exact lever (the slice
    centroids' height) and the strip lever give trims that differ, the exact one more nose-up."""
    hull = _cylinder(tmp_path, lcg_from_nose=6.0)
    half = 1025.0 * math.pi * 10.0 / 2
    s, e = (BodyHydrostatics(hull, lever=lv).floating(half) for lv in ("strip", "exact"))
    assert 0.0 < s.theta < e.theta < math.radians(20.0)
    # the strip lever: the buoyancy's x'-moment vanishes (its centroid along the axis at the CG)
    b = BodyHydrostatics(hull, lever="strip")
    assert b.loads(s.zG, s.theta)[1] == pytest.approx(0.0, abs=1e-6 * half * 9.81 * 10)


@pytest.mark.parametrize("tail", ["separated", "attached"])
def test_the_kernel_fuselage_is_at_rest_at_the_hydrostatic_attitude(tail):
    """The compiled kernel's buoyancy (circle law, exact segments, a_bf 1) and the numpy
    hydrostatics agree: at the equilibrium with no motion the kernel's heave and pitch
    accelerations are below 0.3 % of g (and 5 cm deeper it is pushed up), with the tail separated
    (the body file's level 4: no tail strips) and attached (low_speed_tail at rest: every strip)."""
    hull = load_hull("FuselageGlobal5000")
    eq = BodyHydrostatics(hull, from_x=0.0 if tail == "attached" else None).floating(hull.mass)
    m = Model(hull, 400, 0.0, WaveComponents.calm(), OPTS.replaced(low_speed_tail=tail), SURGE_HEAVE_PITCH)
    g = hull.water.gravity
    for dz, acc_lo in ((0.0, None), (0.05, 0.02 * g)):
        yd = m.derivatives(0.0, np.array([0.0, eq.zG + dz, eq.theta, 0.0, 0.0, 0.0]))
        zdd, tdd = yd[4], yd[5]
        if acc_lo is None:
            assert abs(zdd) < 3e-3 * g and abs(tdd) * hull.length < 3e-3 * g, (zdd, tdd)
        else:        # 5 cm deeper: pushed up (z down +)
            assert zdd < -acc_lo
    assert (math.degrees(eq.theta) > 10.0) == (tail == "separated")   # 13-15 deg nose-up, or about 3.4


def test_the_tail_attaches_across_the_semi_displacement_regime():
    assert [tail_attachment(f) for f in (0.5, 1.0, 2.0, 2.5, 3.0, 4.0)] == [1.0, 1.0, 0.5, 0.25, 0.0, 0.0]
    hull = load_hull("FuselageGlobal5000")
    assert volume_froude(F.displacement_speed(hull.mass, hull.water), hull.mass, 1025.0, 9.80665) == \
        pytest.approx(1.0, rel=1e-12)
    y = np.array([0.0, 0.3, math.radians(8.0), 0.0, 0.0, 0.0])

    def Fz(tail, U):
        m = Model(hull, 200, U, WaveComponents.calm(), OPTS.replaced(low_speed_tail=tail), SURGE_HEAVE_PITCH)
        y[3] = U
        r = m.prescribed_loads(0.0, y, 0.0, 0.0, 0.0)
        return {k: r[k] for k in ("F_z", "M_y")}, m
    sep, _ = Fz("separated", 20.0)
    att, m = Fz("attached", 20.0)              # planing (Fn_Vol 3.6): the tail's strips weigh nothing
    assert m.tail_attachment == 0.0
    assert {k: att[k] for k in sep} == pytest.approx(sep, rel=0.02)
    y[3] = 20.0
    f = m.sectional_loads(0.0, y, [0.0, 0.0, 0.0])     # (the segment loads' distribution): none on the tail
    tail = m.x < hull.strips_from
    assert np.all(f[tail] == 0.0) and np.any(f[~tail] != 0.0)
    slow_sep, _ = Fz("separated", 4.0)
    slow_att, m = Fz("attached", 4.0)          # displacement (Fn_Vol 0.7): the whole tail carries loads
    assert m.tail_attachment == 1.0
    assert m.update_tail(11.2) == pytest.approx(tail_attachment(volume_froude(11.2, hull.mass, 1025.0, 9.80665)))
    assert slow_att["F_z"] > 1.2 * slow_sep["F_z"], (slow_att, slow_sep)
    with pytest.raises(DefinitionError, match="low_speed_tail"):
        m.update(low_speed_tail="separated")
    with pytest.raises(DefinitionError, match="model.dmdx"):
        Model(hull, 60, 4.0, WaveComponents.calm(), OPTS.replaced(low_speed_tail="attached", dmdx="by_parts"),
              SURGE_HEAVE_PITCH)


def test_the_fuselage_fmu_weighs_its_tail_by_the_speed_and_a_state_gives_the_same_loads(fmus):
    motion = {"motion.zG": 0.3, "motion.theta": math.radians(8.0), "motion.xG_dot": 4.0}
    loads = {}
    for tail in ("separated", "attached"):
        sl = Slave(fmus["FuselageGlobal5000"], tail, mode="prescribed", Ns=60, low_speed_tail=tail)
        for k, v in motion.items():
            sl.set(k, v)
        sl.init()
        loads[tail] = sl.get("F_z")
        if tail == "attached":
            state = sl.s.getFMUstate()
            sl.s.doStep(0.0, 0.01)
            sl.set("motion.xG_dot", 30.0)       # planing: the tail separated
            sl.s.doStep(0.01, 0.01)
            fast = sl.get("F_z")
            sl.s.setFMUstate(state)             # back at 4 m/s: the attached tail's loads again
            assert sl.get("F_z") == pytest.approx(loads[tail], rel=1e-12) and fast != loads[tail]
        sl.free()
    assert loads["attached"] > loads["separated"] * 1.2       # the sunk tail cone's buoyancy at 4 m/s


# the fuselage FMU's new input from outside: a value no run can have, refused by name
BAD_TAILS = ["sometimes", "", "Attached"]


@pytest.mark.parametrize("value", BAD_TAILS)
def test_a_bad_low_speed_tail_is_refused_by_name(fmus, value):
    sl = Slave(fmus["FuselageGlobal5000"], "bad", low_speed_tail=value)
    assert sl.set_status["low_speed_tail"] == 3
    assert any("low_speed_tail" in m and "refused" in m for _, _, m in sl.log)
    sl.free()


def test_the_native_free_ditching_weighs_the_tail_by_its_speed():
    """The native free run calls the same update as the FMU: at 4 m/s (Fn_Vol 0.7) the tail is
    attached and the floating body is pushed up harder than on its constant section alone."""
    hull = load_hull("FuselageGlobal5000")
    mo = F.Motion("free", math.radians(8.0), 4.0, 0.0, 0.0, -0.3, 0.2, stop_speed=0.0)
    out = {}
    for tail in ("separated", "attached"):
        model = F.ditching_model(hull, 60, OPTS.replaced(low_speed_tail=tail), mo)
        r = F.run_ditching(model, mo, 0.002, 0.01)
        out[tail] = r.rows[-1, 1 + [c[0] for c in r.columns].index("zG")]
        assert model.update_tail(4.0) == 1.0      # (1: the whole tail attached, or no weighted tail)
    assert out["attached"] < out["separated"] - 0.01      # (z down +): higher with the tail's buoyancy
