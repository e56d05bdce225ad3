"""Calm water: running trim, CG position and resistance against speed beside Savitsky (1964),
and detection of porpoising (seed 3.4.1, Figure 3.19; MODEL-NOTES 8).

Porpoising is a self-sustained heave-pitch oscillation in calm water.  Test: from the steady
solution, perturb the trim by ``kick_deg`` and march; compare the pitch amplitude (half the
peak-to-peak) in the last third of the record with the middle third.  The hull porpoises when
the late amplitude exceeds ``threshold_deg`` and has not decayed (late/middle >= 0.8).  The
period is the mean spacing of the upward zero crossings of the pitch about its mean.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ...core.constants import v_over_sqrtL
from ...core.dynamics.model import Model, SimulationInvalid
from ...core.sea import WaveComponents
from ...core.simulate import run, running_attitude
from .savitsky import savitsky


@dataclass
class Porpoising:
    porpoising: bool
    amplitude_deg: float       # pitch amplitude (half peak-to-peak) at the end of the record
    heave_amplitude_m: float
    period_s: float            # nan when no oscillation
    growth: float              # late / middle amplitude ratio
    note: str = ""


def detect_porpoising(model: Model, *, t_end: float = 30.0, dt: float = 0.002, kick_deg: float = 0.5,
                      threshold_deg: float = 0.05, method: str = "rk4") -> Porpoising:
    calm = Model(model.hull, model.ns, model.speed, WaveComponents.calm(), model.options, model.dofs)
    att = running_attitude(calm)
    y0 = att.state(calm)
    y0[calm.layout.index("theta")] += math.radians(kick_deg)
    try:
        ds = run(calm, t_end, dt=dt, method=method, record_dt=max(dt, 0.01), y0=y0)
    except SimulationInvalid as e:
        return Porpoising(True, float("nan"), float("nan"), float("nan"), float("inf"), f"diverged: {e}")
    t = ds.time.values
    th = np.degrees(ds.theta.values)
    z = ds.zG.values
    n = t.size
    mid = slice(n // 3, 2 * n // 3)
    late = slice(2 * n // 3, n)
    amp = lambda v, s: 0.5 * (v[s].max() - v[s].min())  # noqa: E731
    a_mid, a_late = amp(th, mid), amp(th, late)
    growth = a_late / max(a_mid, 1e-12)
    p = a_late > threshold_deg and growth >= 0.8
    period = float("nan")
    if p:
        d = th[late] - th[late].mean()
        up = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
        if up.size >= 2:
            period = float(np.mean(np.diff(t[late][up])))
    return Porpoising(bool(p), float(a_late), float(amp(z, late)), period, float(growth))


def calm_water_sweep(model_factory, speeds, *, progress=None, porpoising: bool = True, t_porpoise: float = 30.0) -> xr.Dataset:
    """Running attitude and resistance against speed, with Savitsky's prediction beside it.

    model_factory(speed) -> Model in calm water.
    """
    rows = []
    it = speeds if progress is None else progress(speeds)
    for U in it:
        m = model_factory(U)
        att = running_attitude(m)
        h = m.hull
        row = {"trim_deg": math.degrees(att.theta), "zG_m": att.zG, "resistance_N": att.resistance,
               "wetted_keel_length_m": att.wetted_keel_length}
        try:
            beta = float(np.degrees(h.beta_table[0]))
            sv = savitsky(mass=h.mass, beam=h.beam, beta_deg=beta, lcg=h.lcg, vcg=h.vcg, speed=U,
                          rho=h.water.density, nu=h.water.kinematic_viscosity, g=h.water.gravity)
            row.update({"savitsky_trim_deg": sv.trim_deg, "savitsky_zG_m": sv.zG, "savitsky_resistance_N": sv.resistance,
                        "savitsky_wetted_keel_length_m": sv.keel_wetted_length, "savitsky_valid": float(sv.valid)})
        except ValueError:
            row.update({k: float("nan") for k in ("savitsky_trim_deg", "savitsky_zG_m", "savitsky_resistance_N",
                                                  "savitsky_wetted_keel_length_m", "savitsky_valid")})
        if porpoising:
            pp = detect_porpoising(m, t_end=t_porpoise)
            row.update({"porpoising": float(pp.porpoising), "porpoising_amplitude_deg": pp.amplitude_deg,
                        "porpoising_period_s": pp.period_s})
        rows.append(row)
    U = np.asarray(speeds, dtype=float)
    m0 = model_factory(float(U[0]))
    L = m0.hull.length
    ds = xr.Dataset(coords={"speed": ("speed", U, {"units": "m/s"})})
    ds["v_over_sqrtL"] = ("speed", v_over_sqrtL(U, L), {"units": "knot/ft^0.5"})
    units = {"trim_deg": "deg", "zG_m": "m", "resistance_N": "N", "wetted_keel_length_m": "m",
             "savitsky_trim_deg": "deg", "savitsky_zG_m": "m", "savitsky_resistance_N": "N",
             "savitsky_wetted_keel_length_m": "m", "savitsky_valid": "1", "porpoising": "1",
             "porpoising_amplitude_deg": "deg", "porpoising_period_s": "s"}
    for k in rows[0]:
        ds[k] = ("speed", np.array([r[k] for r in rows], dtype=float), {"units": units.get(k, "1")})
    ds.attrs.update({"hull": m0.hull.name, "Ns": m0.ns})
    return ds
