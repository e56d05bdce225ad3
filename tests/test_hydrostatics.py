"""The floating attitude (planing.analysis.hydrostatics) against the circle's analytic segments and
a cylinder's equilibrium, and the strip kernel's buoyancy against it: at the hydrostatic attitude
the kernel's fuselage has no acceleration; the low-speed tail switch (low_speed_tail) in the
native run and the Fuselage FMU."""
import math

import numpy as np
import pytest

from planing.analysis.hydrostatics import BodyHydrostatics, segment
from planing.checks import DefinitionError
from planing.ditching import fuselage as F
from planing.dynamics.layout import SURGE_HEAVE_PITCH
from planing.dynamics.model import Model
from planing.geometry import load_hull
from planing.options import ModelOptions
from planing.sea import WaveComponents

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


@pytest.mark.parametrize("attached", [False, True])
def test_the_kernel_fuselage_is_at_rest_at_the_hydrostatic_attitude(attached):
    """The compiled kernel's buoyancy (circle law, exact segments, a_bf 1) and the numpy
    hydrostatics agree: at the equilibrium with no motion the kernel's heave and pitch
    accelerations are below 0.3 % of g (and 1 %/m-level off it), on the separated-tail body and the
    attached one."""
    hull = load_hull("FuselageGlobal5000")
    body = F.TailRegime.attached_hull(hull) if attached else hull
    eq = BodyHydrostatics(body).floating(hull.mass)
    m = Model(body, 400, 0.0, WaveComponents.calm(), OPTS, SURGE_HEAVE_PITCH)
    g = hull.water.gravity
    for dz, acc_lo in ((0.0, None), (0.05, 0.02 * g)):
        yd = m.derivatives(0.0, np.array([0.0, eq.zG + dz, eq.theta, 0.0, 0.0, 0.0]))
        zdd, tdd = yd[4], yd[5]
        if acc_lo is None:
            assert abs(zdd) < 3e-3 * g and abs(tdd) * hull.length < 3e-3 * g, (zdd, tdd)
        else:        # 5 cm deeper: pushed up (z down +)
            assert zdd < -acc_lo
    assert (math.degrees(eq.theta) > 10.0) != attached      # separated: 14-15 deg nose-up; attached: about 3


def _free(U, tail):
    mo = F.Motion("free", math.radians(3.5), U, 0.0, 0.0, -0.25, 0.05, stop_speed=0.0)
    model = F.ditching_model(load_hull("FuselageGlobal5000"), 60, OPTS.replaced(low_speed_tail=tail), mo)
    return F.run_ditching(model, mo, 0.002, 0.01)


def test_the_tail_attaches_below_the_displacement_boundary_in_the_native_run():
    hull = load_hull("FuselageGlobal5000")
    Ub = F.displacement_speed(hull.mass, hull.water)
    assert Ub == pytest.approx(math.sqrt(9.80665 * (34000 / 1025.0) ** (1 / 3)), rel=1e-6)
    assert _free(Ub - 0.5, "attached").tail_attached_s == 0.0
    assert _free(Ub - 0.5, "separated").tail_attached_s is None
    assert _free(Ub + 2.0, "attached").tail_attached_s is None      # above it: the body file's tail


def test_the_fuselage_fmu_attaches_its_tail_at_low_speed_and_keeps_it_in_its_state(fmus):
    motion = {"motion.zG": 0.3, "motion.theta": math.radians(8.0), "motion.xG_dot": 4.0}
    loads = {}
    for tail in ("separated", "attached"):
        sl = Slave(fmus["FuselageGlobal5000"], tail, mode="prescribed", Ns=60, low_speed_tail=tail)
        for k, v in motion.items():
            sl.set(k, v)
        sl.init()
        before = sl.get("F_z")
        sl.s.doStep(0.0, 0.01)
        loads[tail] = (before, sl.get("F_z"))
        if tail == "attached":
            assert any("tail's flow attached" in m for _, _, m in sl.log)
            state = sl.s.getFMUstate()
            sl.s.doStep(0.01, 0.01)
            sl.s.setFMUstate(state)           # the attached regime comes back with the state
            assert sl.get("F_z") == pytest.approx(loads[tail][1], rel=1e-12)
        sl.free()
    assert loads["separated"][0] == pytest.approx(loads["attached"][0], rel=1e-12)     # before the step: alike
    assert loads["attached"][1] > loads["separated"][1] * 1.2       # the sunk tail cone's buoyancy, after it


# the fuselage FMU's new inputs from outside: a value no run can have, refused by name
BAD_TAIL_INPUTS = [("parameter", "sometimes"), ("parameter", ""), ("state", "yes"), ("state", 1)]


@pytest.mark.parametrize("where, value", BAD_TAIL_INPUTS)
def test_a_bad_low_speed_tail_is_refused_by_name(fmus, where, value):
    import json
    if where == "parameter":
        sl = Slave(fmus["FuselageGlobal5000"], "bad", low_speed_tail=value)
        assert sl.set_status["low_speed_tail"] == 3
        assert any("low_speed_tail" in m and "refused" in m for _, _, m in sl.log)
        sl.free()
        return
    sl = Slave(fmus["FuselageGlobal5000"], "bad", mode="prescribed", Ns=60, low_speed_tail="attached")
    sl.set("motion.xG_dot", 4.0)
    sl.init()
    blob = json.loads(bytes(sl.s.serializeFMUstate(sl.s.getFMUstate())).decode())
    assert blob["tail_attached"] is False
    blob["tail_attached"] = value
    from fmpy.fmi1 import FMICallException
    bad = sl.s.deSerializeFMUstate(json.dumps(blob).encode())
    with pytest.raises(FMICallException):
        sl.s.setFMUstate(bad)
    assert any("tail_attached" in m and "refused" in m for _, _, m in sl.log)
    sl.free()
