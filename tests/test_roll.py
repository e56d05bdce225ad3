"""Heave, roll and pitch (seed ch. 5): symmetry, mirroring, reduction to the 2-DoF model,
hydrostatic GM and roll period against the analytic wedge, Wagner's centre of pressure,
Brown & Klosinski's formulas in two unit systems, oblique waves, bad input."""
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import integrate as quad

from planing.core.checks import DefinitionError
from planing.core.dynamics.integrators import METHODS
from planing.core.dynamics.model import Model, ModelOptions, SimulationInvalid
from planing.core.geometry import hull_from_dict
from planing.core.hydro.sections import centre_of_pressure, wagner_centre_of_pressure
from planing.core.sea import WaveComponents, regular_wave
from planing.core.simulate import run, running_attitude

from conftest import wedge_hull_dict

HRP = ("heave", "roll", "pitch")


def _fridsma_b():
    from planing.core.geometry import load_hull
    return load_hull("FridsmaB")


@pytest.mark.parametrize("method", sorted(METHODS))
def test_an_upright_symmetric_hull_in_head_seas_never_rolls(method):
    h = _fridsma_b()
    m = Model(h, 40, h.design_speed, regular_wave(0.111 * h.beam, wavelength=3 * h.length),
              ModelOptions(ramp_time=1.0), HRP)
    ds = run(m, 100.0, dt=0.004, method=method, record_dt=0.1)
    assert np.max(np.abs(ds.phi.values)) < 1e-12
    assert np.max(np.abs(ds.zG.values - ds.zG.values.mean())) > 1e-3      # while it heaves


def test_zero_heel_with_roll_reproduces_the_two_dof_model():
    h = _fridsma_b()
    w = regular_wave(0.111 * h.beam, wavelength=3 * h.length)
    m2 = Model(h, 80, h.design_speed, w, ModelOptions(ramp_time=1.0))
    m3 = Model(h, 80, h.design_speed, w, ModelOptions(ramp_time=1.0), HRP)
    a2, a3 = running_attitude(m2), running_attitude(m3)
    assert a3.zG == pytest.approx(a2.zG, abs=1e-12) and a3.theta == pytest.approx(a2.theta, abs=1e-12)
    d2 = run(m2, 10.0, attitude=a2, record_dt=0.01)
    d3 = run(m3, 10.0, attitude=a3, record_dt=0.01)
    assert np.max(np.abs(d2.zG.values - d3.zG.values)) < 1e-12
    assert np.max(np.abs(d2.theta.values - d3.theta.values)) < 1e-12
    assert np.max(np.abs(d2.a_bow.values - d3.a_bow.values)) < 1e-9


def test_mirroring_the_heel_mirrors_the_roll_moment():
    h = _fridsma_b()
    w = regular_wave(0.111 * h.beam, wavelength=3 * h.length, phase=0.7)
    att = running_attitude(Model(h, 80, h.design_speed, WaveComponents.calm()))
    y = [att.zG + 0.003, att.theta + 0.01, 0.05, -0.1]
    out = {}
    for sgn in (1, -1):
        m = Model(h, 80, h.design_speed, w, ModelOptions(heel=sgn * math.radians(6.0)))
        out[sgn] = m.prescribed_loads(0.4, y, 0.2, -0.5)
    scale = h.mass * 9.81 * h.beam
    assert abs(out[1]["M_roll"]) > 1e-3 * scale                   # a real moment ...
    assert out[1]["M_roll"] == pytest.approx(-out[-1]["M_roll"], abs=1e-12 * scale)   # ... mirrored
    for k in ("F_h", "M_h", "F_b", "Q_z", "Q_theta"):
        assert out[1][k] == pytest.approx(out[-1][k], rel=1e-12, abs=1e-12 * scale), k
    # and it rights the boat: a starboard-down heel gives a starboard-up (negative) moment
    assert out[1]["M_roll"] < 0


def _floating_wedge(beta_deg=20.0):
    """A long prismatic wedge, no bow, LCG amidships, VCG low: it floats upright, level."""
    d = wedge_hull_dict(beta_deg, length=2.0, beam=0.5, mass=20.0, vcg=0.03, roll_gyradius=0.12)
    d["geometry"]["depth"] = 0.4
    return hull_from_dict(d)


def _hydrostatic(hull, **kw):
    opts = dict(abf=1.0, cdc=0.0, transom_correction=False, roll_damping="none")
    opts.update(kw)
    return Model(hull, 41, 0.0, WaveComponents.calm(), ModelOptions(**opts), HRP)


def test_roll_restoring_at_zero_speed_is_the_wedge_gm():
    """Hydrostatics of a V-wedge floating at keel draft T below the chine (a_bf = 1):
    GM = KB + BM - KG = 2T/3 + 2T/(3 tan^2 beta) - VCG = (2T/3)/sin^2 beta - VCG, and the roll
    moment about the CG is -Delta GM phi for a small heel."""
    hull = _floating_wedge()
    m = _hydrostatic(hull)
    beta = math.radians(20.0)
    rho, g = hull.water.density, hull.water.gravity
    T = math.sqrt(hull.mass * math.tan(beta) / (rho * hull.length))      # Delta = rho T^2/tan(beta) L
    assert T < 0.5 * hull.beam * math.tan(beta)                            # below the chine
    zG = T - hull.vcg                                                      # keel at depth T, level
    eq = m.prescribed_loads(0.0, m.layout.state(zG=zG), 0.0, 0.0, 0.0)
    assert eq["F_b"] == pytest.approx(hull.mass * g, rel=1e-12)          # it floats there
    gm = (2 * T / 3) / math.sin(beta) ** 2 - hull.vcg
    err = []
    for deg in (0.1, 0.05):
        d = math.radians(deg)
        mom = [m.prescribed_loads(0.0, m.layout.state(zG=zG, phi=s * d), 0.0, 0.0, 0.0)["M_roll"] for s in (1, -1)]
        err.append((mom[0] - mom[1]) / (2 * d) / (-hull.mass * g * gm) - 1.0)
    # the central difference converges to the analytic slope as phi^2 (the wedge's GZ is nonlinear)
    assert abs(err[1]) < 2e-5 and err[0] / err[1] == pytest.approx(4.0, rel=0.01)


def test_small_roll_period_at_zero_speed():
    """Released from a small heel at zero speed, no damping: T = 2 pi sqrt(I / (Delta GM)), I the
    body's roll inertia plus the model's own roll added inertia (A_pp)."""
    hull = _floating_wedge()
    m = _hydrostatic(hull)
    beta = math.radians(20.0)
    rho, g = hull.water.density, hull.water.gravity
    T = math.sqrt(hull.mass * math.tan(beta) / (rho * hull.length))
    gm = (2 * T / 3) / math.sin(beta) ** 2 - hull.vcg
    y0 = m.layout.state(zG=T - hull.vcg, phi=math.radians(0.5))
    a_pp = m.outputs(0.0, y0)["A_pp"]
    period = 2 * math.pi * math.sqrt((hull.ixx + a_pp) / (hull.mass * g * gm))
    ds = run(m, 6 * period, dt=period / 400, y0=y0, record_dt=period / 400)
    phi = ds.phi.values
    t = ds.time.values
    up = np.nonzero((phi[:-1] < 0) & (phi[1:] >= 0))[0]
    tc = t[up] - phi[up] * (t[up + 1] - t[up]) / (phi[up + 1] - phi[up])
    assert len(tc) >= 4
    assert np.mean(np.diff(tc)) == pytest.approx(period, rel=0.01)


def test_wagner_centre_of_pressure():
    """Against the numerical integral of Wagner's pressure, and its limits (2/pi for a flat plate)."""
    for k in (0.3, 1.0, 4.0, 20.0):
        e0 = math.sqrt(1 - ((math.sqrt(k * k + 4) - k) / 2) ** 2)
        p = lambda e: k / math.sqrt(1 - e * e) - e * e / (1 - e * e)  # noqa: E731
        num = quad.quad(lambda e: p(e) * e, 0, e0, limit=200)[0]
        den = quad.quad(p, 0, e0, limit=200)[0]
        assert float(wagner_centre_of_pressure(k)) == pytest.approx(num / den, rel=1e-8)
        assert p(e0) == pytest.approx(0.0, abs=1e-9)
        assert centre_of_pressure(k) == pytest.approx(num / den, rel=1e-5)        # the kernel's table
    assert float(wagner_centre_of_pressure(1e7)) == pytest.approx(2 / math.pi, rel=1e-3)


def test_brown_klosinski_in_imperial_and_si_units():
    """Seed 2.11-2.12 are printed in slug, ft, lb: both are dimensionally homogeneous, so the SI
    evaluation the kernel uses equals the imperial one converted (1 slug ft^2 = 1.355818 kg m^2,
    1 lbf ft s = 1.355818 N m s)."""
    SLUG_FT2 = 14.593903 * 0.3048 ** 2
    LBF_FT = 4.4482216 * 0.3048
    rho, g, B, L, beta, phi, U = 999.1, 9.80665, 0.2286, 0.76, math.radians(20), math.radians(4), 5.98

    def inertia(rho, B, L):
        return 0.010237 * rho * B ** 5 * (L / B) * (1 - math.sin(beta))

    def damping(w, B, L, g, U):
        return w * B ** 4 * math.sqrt(B / g) * (1 - math.sin(beta)) * (
            0.134 * abs(math.sin(phi)) + 0.0290 * U / math.sqrt(g * B) + 0.0199 * L / B)
    rho_i = rho / (14.593903 / 0.3048 ** 3)          # slug/ft^3
    w_i = rho * g / (4.4482216 / 0.3048 ** 3)        # lbf/ft^3
    ft = 1 / 0.3048
    assert inertia(rho_i, B * ft, L * ft) * SLUG_FT2 == pytest.approx(inertia(rho, B, L), rel=1e-7)
    assert damping(w_i, B * ft, L * ft, g * ft, U * ft) * LBF_FT == pytest.approx(damping(rho * g, B, L, g, U),
                                                                                 rel=1e-7)
    # and the kernel applies exactly this damping: a rolling, heeled hull, no waves
    h = _fridsma_b()
    m = Model(h, 80, U, WaveComponents.calm(), ModelOptions(), HRP)
    mn = Model(h, 80, U, WaveComponents.calm(), ModelOptions(roll_damping="none"), HRP)
    att = running_attitude(mn)
    y = m.layout.state(zG=att.zG, theta=att.theta, phi=phi, phi_dot=0.3)
    a, b = m.outputs(0.0, y), mn.outputs(0.0, y)
    qa = m.prescribed_loads(0.0, y, 0.0, 0.0, 0.0)["M_roll"]
    qb = mn.prescribed_loads(0.0, y, 0.0, 0.0, 0.0)["M_roll"]
    assert qb - qa == pytest.approx(damping(rho * g, h.beam, a["L_k"], g, U) * 0.3, rel=1e-9)
    assert a["L_k"] == b["L_k"]


def test_heading_zero_of_the_oblique_path_is_the_head_sea_path():
    """heading 2 pi takes the oblique-sea code (sin(2 pi) is not exactly 0) and must give the head
    sea; headings +mu and -mu give mirrored roll."""
    h = _fridsma_b()
    res = {}
    for name, head in (("head", 0.0), ("oblique0", 2 * math.pi), ("+30", math.radians(30)),
                       ("-30", -math.radians(30))):
        m = Model(h, 40, h.design_speed, regular_wave(0.111 * h.beam, wavelength=3 * h.length, heading=head),
                  ModelOptions(ramp_time=1.0), HRP)
        res[name] = run(m, 6.0, dt=0.004, record_dt=0.02)
    assert np.max(np.abs(res["oblique0"].zG.values - res["head"].zG.values)) < 1e-12
    assert np.max(np.abs(res["oblique0"].phi.values)) < 1e-12
    assert np.max(np.abs(res["+30"].phi.values)) > 1e-3                       # oblique seas roll it
    assert np.max(np.abs(res["+30"].phi.values + res["-30"].phi.values)) < 1e-12
    # (the mirrored run adds its port and starboard sums the other way round: round-off only)
    assert np.max(np.abs(res["+30"].zG.values - res["-30"].zG.values)) < 1e-11


def test_a_heel_that_puts_the_deck_edge_under_is_refused():
    h = replace(_fridsma_b(), depth=0.07)     # a low freeboard: upright it runs, heeled 9 deg the edge dips
    running_attitude(Model(h, 40, h.design_speed, WaveComponents.calm()))
    with pytest.raises(DefinitionError, match=r"model.heel_deg = 9.0.*deck"):
        running_attitude(Model(h, 40, h.design_speed, WaveComponents.calm(), ModelOptions(heel=math.radians(9.0))))
    from planing.core.geometry import load_hull
    with pytest.raises(DefinitionError, match=r"model.heel_deg = 12.0: must be within \+-9 deg"):   # beta 10 deg
        Model(load_hull("FridsmaJ"), 40, 5.0, WaveComponents.calm(), ModelOptions(heel=math.radians(12.0)))


def test_roll_beyond_the_model_validity_stops_with_time_and_reason():
    h = _fridsma_b()
    m = Model(h, 40, h.design_speed, WaveComponents.calm(), ModelOptions(roll_damping="none"), HRP)
    m.set_external_load(0.0, 0.0, 2.0 * h.mass * 9.81 * h.beam)     # a capsizing moment
    with pytest.raises(SimulationInvalid, match=r"t = .* s: roll left the model's limit") as e:
        run(m, 5.0, record_dt=0.01)
    assert np.all(np.isfinite(e.value.dataset.phi.values))


def test_roll_needs_a_roll_gyradius():
    d = wedge_hull_dict()
    with pytest.raises(DefinitionError, match="mass.roll_gyradius"):
        Model(hull_from_dict(d), 40, 3.0, WaveComponents.calm(), ModelOptions(), HRP)


def test_short_crested_directions_follow_the_cos_2s_spreading():
    """Directions drawn for a short-crested sea: mean at the given heading, spread as the cos-2s
    law's own second moment (computed by quadrature), seeded."""
    from planing.core.sea import spectrum_components, spreading_headings
    rng = np.random.default_rng(7)
    s = 10.0
    mu = spreading_headings(200_000, s, 0.3, rng)
    th = np.linspace(-math.pi, math.pi, 20001)
    d = np.cos(th / 2) ** (2 * s)
    var = np.trapezoid(th ** 2 * d, th) / np.trapezoid(d, th)
    assert np.mean(mu) == pytest.approx(0.3, abs=3e-3)
    assert np.var(mu) == pytest.approx(var, rel=1e-2)
    a = spectrum_components("jonswap", 0.1, tp=1.2, n=30, seed=4, heading=0.2, spreading_s=s)
    b = spectrum_components("jonswap", 0.1, tp=1.2, n=30, seed=4, heading=0.2, spreading_s=s)
    c = spectrum_components("jonswap", 0.1, tp=1.2, n=30, seed=4, heading=0.2)
    assert np.array_equal(a.heading, b.heading) and np.ptp(a.heading) > 0.1
    assert np.array_equal(a.phase, c.phase) and np.all(c.heading == 0.2)   # long-crested phases unchanged
    with pytest.raises(DefinitionError, match="sea.spreading_s"):
        spreading_headings(3, -1.0, 0.0, rng)


def test_a_heading_without_an_encounter_period_is_refused():
    from planing.app.analysis.response import regular_run
    h = _fridsma_b()
    with pytest.raises(DefinitionError, match="sea.heading_deg = 180.0"):
        regular_run(lambda w: Model(h, 40, h.design_speed, w), wavelength=3 * h.length, height=0.02,
                    heading=math.pi)


def test_the_roll_decay_scenario_runs_end_to_end(tmp_path):
    """kind = "run" in calm water: released at 5 deg, the Rosen-Garme hull's roll decays (the
    strips' own roll damping at speed and Brown & Klosinski's); files and summary written."""
    import json
    from pathlib import Path
    from planing.app.scenario import load_scenario
    from planing.app.studies import run_scenario
    root = Path(__file__).resolve().parents[1]
    s = run_scenario(load_scenario(root / "scenarios" / "rosen_garme_roll_decay.toml"), tmp_path)
    assert s["roll"]["max_deg"] == pytest.approx(5.0, abs=1e-9)
    assert abs(s["roll"]["final_deg"]) < 0.01
    assert json.loads((tmp_path / "summary.json").read_text())["roll"] == s["roll"]
    for f in ("time_history.nc", "time_history.csv", "load_distribution.csv", "load_distribution.png"):
        assert (tmp_path / f).exists(), f
    header = (tmp_path / "load_distribution.csv").read_text().splitlines()[0]
    assert "port" in header and "starboard" in header
