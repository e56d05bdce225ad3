"""The JSBSim Aircraft FMU: an unknown aircraft refused naming the installed ones, the pitch hold in
flight, and a Global 5000 ditching with the fuselage FMU in the fmpy master."""
import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from planing.cosim.master import run_fmpy
from planing.cosim.system import system_from_dict

from harness import Slave


def test_an_unknown_aircraft_is_refused_naming_the_installed_ones(fmus):
    sl = Slave(fmus["Aircraft"], "bad", aircraft="concorde").init()
    with pytest.raises(FMICallException):
        sl.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    text = " ".join(m for _, _, m in sl.log)
    assert "aircraft = 'concorde'" in text and "global5000" in text and "Boeing314" in text
    sl.free()


def test_the_pitch_hold_in_flight(fmus):
    """Clear of the water (the interface inputs 0) at 60 m/s and 30 m: the elevator holds 9 deg."""
    sl = Slave(fmus["Aircraft"], "fly", altitude0=30.0, airspeed0=60.0, gamma0=0.0, theta0=math.radians(6.0),
               theta_hold=math.radians(9.0)).init()
    for k in range(500):
        sl.s.doStep(currentCommunicationPoint=k * 0.01, communicationStepSize=0.01)
    assert sl.get("motion.theta") == pytest.approx(math.radians(9.0), abs=math.radians(1.0))
    assert sl.get("motion.zG") == pytest.approx(-sl.get("altitude"), abs=1e-9)
    assert 0.5 < sl.get("load_factor") < 1.5 and sl.get("airspeed") > 40.0
    sl.free()


def _ditching(fmus, step, stop):
    return system_from_dict({
        "step": step, "stop_time": stop, "fmu_dir": str(fmus["Aircraft"].parent),
        "record": ["aircraft.motion.zG", "aircraft.load_factor", "fuselage.F_z", "fuselage.L_wet"],
        "components": [{"name": "aircraft", "fmu": "Aircraft",
                        "parameters": {"altitude0": 3.0, "airspeed0": 50.0, "gamma0": math.radians(-2.0),
                                       "theta0": math.radians(8.0), "theta_hold": math.radians(8.0)}},
                       {"name": "fuselage", "fmu": "FuselageGlobal5000", "parameters": {"mode": "prescribed", "Ns": 100}}],
        "connections": [{"from": "aircraft", "to": "fuselage", "variables": "motion.*"},
                        {"from": "fuselage", "to": "aircraft", "variables": "interface.*"}]})


def test_a_global5000_ditching_with_the_fuselage(fmus):
    """The flight model meets the water: the fuselage is wetted, the load factor rises, nothing is
    NaN; halving the communication step (JSBSim at its own 1 kHz inside) moves the first impact's
    peak load by the coupling error only."""
    a = run_fmpy(_ditching(fmus, 0.01, 1.5))
    b = run_fmpy(_ditching(fmus, 0.005, 1.5))
    for ds in (a, b):
        assert ds["fuselage.L_wet"].values.max() > 3.0 and ds["aircraft.load_factor"].values.max() > 1.5
        assert all(np.all(np.isfinite(ds[k].values)) for k in ds.data_vars)
    pa, pb = a["fuselage.F_z"].values.max(), b["fuselage.F_z"].values.max()
    assert abs(pa - pb) / pb < 0.05


def test_the_ditching_figures_of_a_cosim_summary():
    import xarray as xr
    from planing.studies import ditching_figures
    t = np.linspace(0.0, 4.0, 401)
    u = np.maximum(50.0 - 15.0 * t, 0.0)
    ds = xr.Dataset({"aircraft.motion.xG_dot": ("time", u), "aircraft.motion.xG": ("time", np.cumsum(u) * 0.01),
                     "aircraft.load_factor": ("time", 1.0 + np.exp(-((t - 1.0) / 0.1) ** 2)),
                     "aircraft.motion.theta": ("time", np.radians(8.0 + t)), "fuselage.F_z": ("time", 1e5 * t)},
                    coords={"time": t})
    f = ditching_figures(ds)
    assert f["peak_load_factor_g"] == pytest.approx(2.0) and f["peak_pitch_deg"] == pytest.approx(12.0)
    assert f["peak_Fz_N"] == pytest.approx(4e5) and f["time_to_stop_s"] == pytest.approx(3.30, abs=1e-9)
    assert f["stop_distance_m"] == pytest.approx(float(np.sum(u[1:331]) * 0.01), rel=1e-9)   # u <= 0.5 from t = 3.30 s


def test_the_ditching_runs_in_libcosim_too(fmus, tmp_path):
    """The same FMUs, unchanged, in DNV's libcosim: wetted, finite, and the first impact's peak load
    beside the fmpy master's (libcosim's fixed-step exchange hands the motion over a step later)."""
    from planing.cosim.osp import run_libcosim
    lc = run_libcosim(_ditching(fmus, 0.01, 1.5), tmp_path)
    fm = run_fmpy(_ditching(fmus, 0.01, 1.5))
    assert lc["fuselage.L_wet"].values.max() > 3.0
    assert all(np.all(np.isfinite(lc[k].values)) for k in lc.data_vars)
    pl, pf = lc["fuselage.F_z"].values.max(), fm["fuselage.F_z"].values.max()
    print(f"\nfirst impact peak F_z: fmpy {pf:.6g} N, libcosim {pl:.6g} N")
    assert abs(pl - pf) / pf < 0.15


@pytest.mark.parametrize("fmu,params,step,needle", [
    ("Aircraft", {"altitude0": -1.0}, 0.01, "altitude0 = -1.0 refused"),          # a start under the water
    ("Aircraft", {}, 0.2, "communication step 0.2"),                               # longer than the exchange holds
    ("RigidAircraft", {}, 0.1, "communication step 0.1"),
    ("Aircraft", {"coupling": "implicit"}, 0.01, "coupling = 'implicit' refused"),
])
def test_bad_aircraft_input_is_refused_with_the_reason(fmus, fmu, params, step, needle):
    sl = Slave(fmus[fmu], "bad", **params).init()
    with pytest.raises(FMICallException):
        sl.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=step)
    assert any(needle in m for _, _, m in sl.log), sl.log
    sl.free()
