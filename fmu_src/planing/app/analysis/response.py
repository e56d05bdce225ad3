"""Regular-wave response statistics and RAO sweeps (seed 3.4.2, MODEL-NOTES 8).

Steady part: after the ramp and a settling time, whole encounter periods to the end.  In each
encounter period the peak-to-peak heave and pitch and the maximum (upward) accelerations are
taken; the RAO values are their means:
heave: pp(zG)/H; pitch: pp(theta)/(2 pi H/lambda) (the wave-slope double amplitude); roll (a
body that rolls or is heeled): pp(phi)/(2 pi H/lambda), i.e. roll amplitude / wave slope k zeta_a;
accelerations: mean of the per-period maxima of a_cg and a_bow, in g.
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ...core.dynamics.model import Model
from ...core.sea import encounter_frequency, regular_wave
from ...core.simulate import Attitude, default_ramp, run, running_attitude


RAO_UNITS = {"heave_rao": "1", "pitch_rao": "1", "a_cg_peak_g": "g", "a_bow_peak_g": "g", "heave_pp_m": "m",
             "pitch_pp_deg": "deg", "omega_e": "rad/s", "encounter_period_s": "s", "heave_pp_cv": "1"}
ROLL_UNITS = {"roll_rao": "1", "roll_pp_deg": "deg", "roll_mean_deg": "deg", "M_roll_mean_Nm": "N m"}


def encounter_windows(time: np.ndarray, t_start: float, period: float):
    """Index slices of whole encounter periods from t_start to the end of the record."""
    n = int((time[-1] - t_start) // period)
    out = []
    for j in range(n):
        a, b = t_start + j * period, t_start + (j + 1) * period
        sl = np.nonzero((time >= a) & (time < b))[0]
        if sl.size > 2:
            out.append(sl)
    return out


def steady_response(ds: xr.Dataset, *, height: float, wavelength: float, omega_e: float,
                    t_start: float) -> dict[str, float]:
    """Mean per-encounter-period response of a regular-wave record, normalised as in the seed."""
    T = 2 * math.pi / omega_e
    t = ds.time.values
    wins = encounter_windows(t, t_start, T)
    if not wins:
        raise ValueError(f"record too short: no whole encounter period (T_e = {T:.3f} s) after t = {t_start:.2f} s")
    z = ds.zG.values
    th = ds.theta.values
    acg = ds.a_cg.values
    abow = ds.a_bow.values
    pp = lambda v: np.array([v[w].max() - v[w].min() for w in wins])  # noqa: E731
    mx = lambda v: np.array([v[w].max() for w in wins])  # noqa: E731
    heave_pp = pp(z)
    pitch_pp = pp(th)
    res = {
        "heave_rao": float(heave_pp.mean() / height),
        "pitch_rao": float(pitch_pp.mean() / (2 * math.pi * height / wavelength)),
        "a_cg_peak_g": float(mx(acg).mean()),
        "a_bow_peak_g": float(mx(abow).mean()),
        "heave_pp_m": float(heave_pp.mean()),
        "pitch_pp_deg": float(np.degrees(pitch_pp.mean())),
        # spread of the per-period values: a steady, periodic response has ~0
        "heave_pp_cv": float(heave_pp.std() / max(heave_pp.mean(), 1e-12)),
        "periods": len(wins),
        "encounter_period_s": T,
    }
    sel = np.concatenate(wins)
    if "phi" in ds:
        phi = ds.phi.values
        roll_pp = pp(phi)
        res.update({"roll_rao": float(roll_pp.mean() / (2 * math.pi * height / wavelength)),
                    "roll_pp_deg": float(np.degrees(roll_pp.mean())),
                    "roll_mean_deg": float(np.degrees(phi[sel].mean()))})
    if "phi" in ds or ds.attrs.get("heel", 0.0) != 0.0:     # the moment a fixed heel is held against
        res["M_roll_mean_Nm"] = float(ds.M_roll.values[sel].mean())
    return res


def regular_run(model_factory, *, wavelength: float, height: float, periods: int = 20,
                settle_periods: int = 5, dt: float = 0.002, method: str = "rk4", record_dt: float = 0.002,
                attitude: Attitude | None = None, phase: float = 0.0, heading: float = 0.0):
    """One regular-wave run long enough for `periods` steady encounter periods.

    model_factory(waves) -> Model.  Returns (dataset, response dict).
    """
    model = model_factory(regular_wave(height, wavelength=wavelength, phase=phase, heading=heading))
    g = model.hull.water.gravity
    we = encounter_frequency_checked(model.waves.omega[0], model.speed, heading, g)
    T = 2 * math.pi / we
    ramp = default_ramp(model)
    model.update(ramp_time=ramp)
    t_start = ramp + settle_periods * T
    t_end = t_start + periods * T + 2 * dt
    ds = run(model, t_end, dt=dt, method=method, record_dt=record_dt, attitude=attitude)
    resp = steady_response(ds, height=height, wavelength=wavelength, omega_e=we, t_start=t_start)
    resp.update({"wavelength_over_length": wavelength / model.hull.length, "wavelength_m": wavelength,
                 "height_m": height, "omega_e": we, "heading_deg": math.degrees(heading)})
    return ds, resp


def encounter_frequency_checked(omega, speed, heading, g) -> float:
    """omega_e of a regular wave, refused (naming the heading) when the body keeps pace with the
    wave (omega_e <= 0: no encounter period, following seas at or beyond the wave's speed)."""
    from ...core.checks import require
    we = float(encounter_frequency(omega, speed, heading, g))
    require(we > 1e-9, "sea.heading_deg", round(math.degrees(heading), 6),
            f"a heading with a positive encounter frequency at {speed:.3g} m/s (omega_e = {we:.3g} rad/s: "
            "the hull keeps pace with or overtakes the wave)")
    return we


def rao_sweep(model_factory, *, wavelengths_over_L, height: float, progress=None, **kw) -> xr.Dataset:
    """kw: regular_run's (heading, periods, ...)."""
    """RAO over lambda/L: heave/H, pitch/(2 pi H/lambda), mean peak accelerations (g)."""
    calm = model_factory(None)
    att = running_attitude(calm)
    rows = []
    it = wavelengths_over_L if progress is None else progress(wavelengths_over_L)
    for r in it:
        _, resp = regular_run(model_factory, wavelength=r * calm.hull.length, height=height, attitude=att, **kw)
        rows.append(resp)
    return rao_dataset(wavelengths_over_L, rows, calm, height, att)


def rao_dataset(wavelengths_over_L, rows, model: Model, height: float, att: Attitude) -> xr.Dataset:
    """The RAO table (one regular_run response per lambda/L) as a labelled Dataset."""
    lam = np.asarray(wavelengths_over_L, dtype=float)
    ds = xr.Dataset(coords={"wavelength_over_length": ("wavelength_over_length", lam, {"units": "1"})})
    units = dict(RAO_UNITS, **{k: u for k, u in ROLL_UNITS.items() if rows and k in rows[0]})
    for k, u in units.items():
        ds[k] = ("wavelength_over_length", np.array([row[k] for row in rows]), {"units": u})
    if rows and "heading_deg" in rows[0]:
        ds.attrs["heading_deg"] = float(rows[0]["heading_deg"])
    ds.attrs.update({"hull": model.hull.name, "speed_mps": model.speed, "wave_height_m": height,
                     "Ns": model.ns, "running_trim_deg": math.degrees(att.theta), "running_zG_m": att.zG})
    return ds
