"""The water-aircraft coupling when the water's added mass exceeds the aircraft's (planing.fmi.coupling):
the plain explicit exchange diverges, the added-mass interface solve converges with the communication
step to the monolithic run (the native free ditching of the same fuselage, mass, inertia and constant
lift)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from planing.fmi.coupling import INTERFACE, interface_solve
from planing.fmi.cosim.master import run_fmpy
from planing.fmi.cosim.system import system_from_dict
from planing.core import fuselage as F
from planing.core.geometry import load_hull
from planing.core.options import ModelOptions

# a flat ditching of the seed's fuselage (Fuselage23, its tail wetted: level 0) carrying a 20 t aircraft:
# 2 deg (pitch held by the attitude hold), 65 m/s, sinking at 6 m/s (the seed's Table 7.1 sink rate),
# lift 30 % of the weight: the heave added mass reaches 24 t, more than the aircraft's 20 t.  Ns = 160: at 80 strips the wetting front's crossing
# of a strip aliases with the communication step (the peak load's error was then not monotone in it)
TRIM, U0, SINK, H0, LIFT, DURATION, NS = math.radians(2.0), 65.0, 6.0, 1.8, 0.3, 1.2, 160


MASS = 20000.0


def _hull():
    return replace(load_hull("Fuselage23"), mass=MASS)


def _system(fmus, coupling, step):
    h = _hull()
    W = h.mass * h.water.gravity
    return system_from_dict({
        "step": step, "stop_time": DURATION, "fmu_dir": str(fmus["RigidAircraft"].parent),
        "record": ["aircraft.motion.xG", "aircraft.motion.zG", "aircraft.load_factor", "fuselage.F_z",
                   "fuselage.interface.A_zz"],
        "components": [{"name": "aircraft", "fmu": "RigidAircraft",
                        "parameters": {"mass": h.mass, "iyy": h.iyy, "lift": LIFT * W, "g": h.water.gravity, "h0": H0,
                                       "xG_dot0": U0, "zG_dot0": SINK, "theta0": TRIM, "coupling": coupling,
                                       "hold_pitch": True}},
                       {"name": "fuselage", "fmu": "Fuselage23", "parameters": {"mode": "prescribed", "Ns": NS}}],
        "connections": [{"from": "aircraft", "to": "fuselage", "variables": "motion.*"},
                        {"from": "fuselage", "to": "aircraft", "variables": "interface.*"}]})


@pytest.fixture(scope="module")
def monolithic():
    h = _hull()
    mo = F.Motion("free", TRIM, U0, SINK, 0.0, H0, DURATION, lift_fraction=LIFT, lift_law="constant", hold_pitch=True)
    model = F.ditching_model(h, NS, ModelOptions(**F.FUSELAGE_DEFAULTS), mo)
    return F.to_dataset(F.run_ditching(model, mo, 0.0002, 0.0002), model, mo, 0.0002, "rk4")


def test_the_interface_solve():
    """(M + A) q_ddot = Q_other + Q_rest, and the water's force it applies makes M q_ddot = Q_other + Q_w."""
    rng = np.random.default_rng(0)
    M = np.diag([3e4, 3e4, 9e5])
    v = dict(zip([n for n, _ in INTERFACE], rng.normal(size=len(INTERFACE)) * 1e4))
    v.update(A_xx=2e3, A_xz=5e3, A_xt=-1e4, A_zz=5e4, A_zt=-2e5, A_tt=3e6)
    Qo = np.array([1e3, 3e5, 2e4])
    qdd, Qw = interface_solve(M, Qo, v, "added_mass")
    A = np.array([[2e3, 5e3, -1e4], [5e3, 5e4, -2e5], [-1e4, -2e5, 3e6]])
    Qr = np.array([v["F_x_rest"], -v["F_z_rest"], v["M_y_rest"]])
    assert np.allclose((M + A) @ qdd, Qo + Qr, rtol=1e-12) and np.allclose(M @ qdd, Qo + Qw, rtol=1e-12)
    held, _ = interface_solve(M, Qo, v, "added_mass", (True, True, False))
    assert held[2] == 0.0 and np.allclose(((M + A) @ held)[:2], (Qo + Qr)[:2], rtol=1e-12)


def test_explicit_exchange_diverges_where_the_added_mass_exceeds_the_aircrafts(fmus, monolithic):
    ds = run_fmpy(_system(fmus, "explicit", 0.004))
    assert ds["fuselage.interface.A_zz"].values.max() > _hull().mass          # the case: A_zz > M
    assert ds["fuselage.F_z"].values.max() > 50 * monolithic.F_z.values.max()  # the exchange blew up
    n = ds["aircraft.load_factor"].values
    assert np.max(np.abs(n)) > 100.0


def test_added_mass_coupling_converges_to_the_monolithic_run(fmus, monolithic):
    ref_peak = float(monolithic.F_z.values.max())
    t_ref = monolithic.time.values
    peaks, z_err = [], []
    for step in (0.004, 0.002, 0.001):
        ds = run_fmpy(_system(fmus, "added_mass", step))
        t = ds.time.values
        peaks.append(float(ds["fuselage.F_z"].values.max()))
        z = np.interp(t, t_ref, monolithic.zG.values)
        x = np.interp(t, t_ref, monolithic.xG.values)
        z_err.append(max(np.max(np.abs(ds["aircraft.motion.zG"].values - z)) / np.ptp(monolithic.zG.values),
                         np.max(np.abs(ds["aircraft.motion.xG"].values - x)) / np.ptp(monolithic.xG.values)))
    err = [abs(p - ref_peak) / ref_peak for p in peaks]
    print(f"\nmonolithic peak F_z {ref_peak:.6g} N; coupled (steps 4, 2, 1 ms): {peaks}; relative errors {err}; "
          f"trajectory errors {z_err}")
    assert err[2] < err[0] and z_err[2] < z_err[1] < z_err[0]        # converging as the step halves
    assert err[2] < 0.02 and z_err[2] < 0.01                          # the 2 % of the peak, 1 % of the path
