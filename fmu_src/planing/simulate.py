"""The native runner: calm-water running attitude, a time march, labelled results.

Results are xarray Datasets with units in the attrs, written as NetCDF (scipy engine, NetCDF3)
and CSV.  Heave output convention: ``zG`` is the CG position below the calm-water plane (z down,
as inside the model); accelerations are up-positive in g (Fridsma's convention).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import sys

import numpy as np
import xarray as xr
from scipy import optimize
from tqdm import tqdm

from .checks import DefinitionError, require
from .constants import v_over_sqrtL
from .dynamics.layout import S_ZK
from .dynamics.model import Marcher, Model, SimulationInvalid, integrate
from .sea import WaveComponents, encounter_frequency


MAX_RECORD_BYTES = 2 * 2 ** 30   # the largest record a run may hold in memory (a longer one is refused)


@dataclass
class Attitude:
    """Calm-water running attitude at constant speed."""
    zG: float          # m, CG below the calm-water plane (z down)
    theta: float       # rad, running trim
    resistance: float  # N, towing force
    wetted_keel_length: float  # m
    residual: float    # max |acceleration| / g at the solution
    method: str        # "root" or "march"

    def state(self, model: Model) -> np.ndarray:
        """The state vector of this attitude in the model's layout (rates zero; with roll free, the
        options' heel as the initial roll angle)."""
        extra = {"phi": model.options.heel} if model.layout.has_roll else {}
        return np.array(model.layout.state(zG=self.zG, theta=self.theta, **extra))


def _guess(model: Model, trim_deg: float, transom_draft: float) -> np.ndarray:
    h = model.hull
    th = math.radians(trim_deg)
    x_tr = -h.lcg
    zk = model.st[S_ZK, 0]  # keel depth below the CG at the transom
    return np.array([transom_draft - zk * math.cos(th) + x_tr * math.sin(th), th])


def running_attitude(model: Model, *, t_settle: float = 20.0, dt: float = 0.002) -> Attitude:
    """Find the calm-water equilibrium (zero heave and pitch acceleration at rest).

    A root of the steady equations (Newton-type, scipy ``root``) from several starting attitudes;
    if none converges (e.g. a porpoising hull, which has no stable equilibrium to settle to, but
    still has a steady solution), a calm-water march settles the hull first and the root is
    polished from there.  The model's waves are ignored (a calm copy is solved).
    """
    # (transom_terms running_lift is the all-terms correction frozen at this attitude: solved as all)
    opts = model.options.replaced(transom_terms="all") if model.options.transom_terms == "running_lift" else \
        model.options
    calm = Model(model.hull, model.ns, model.speed, WaveComponents.calm(), opts, model.dofs)
    g = calm.hull.water.gravity
    L = calm.hull.length
    lay = calm.layout
    i_zdd, i_tdd = lay.index("zG_dot"), lay.index("theta_dot")   # their rates are the accelerations

    def y_of(v):
        return lay.state(zG=v[0], theta=v[1])

    def residual(v):
        yd = calm.derivatives(1e6, y_of(v))
        return [yd[i_zdd] / g, yd[i_tdd] * L / g]

    def planing_attitude(v):
        # a physical planing equilibrium: bow-up trim below 20 deg, the stem clear of the water
        if not 0.0 < v[1] < math.radians(20.0):
            return False
        return calm.wetted_keel_length(1e6, y_of(v)) < 0.95 * L

    best = None
    for trim in (4.0, 2.0, 7.0):
        for draft in (0.15, 0.3, 0.5):
            sol = optimize.root(residual, _guess(calm, trim, draft * calm.hull.beam), method="hybr", tol=1e-12)
            r = float(np.max(np.abs(residual(sol.x))))
            if np.all(np.isfinite(sol.x)) and r < 1e-8 and planing_attitude(sol.x):
                best = (sol.x, r, "root")
                break
        if best:
            break
    speed = f"speed = {calm.speed:.6g} m/s (V/sqrt(L) = {v_over_sqrtL(calm.speed, L):.3g})"
    if best is None:
        v = _guess(calm, 4.0, 0.3 * calm.hull.beam)
        try:
            rec, y, _ = integrate(calm, y_of(v), 0.0, dt, int(t_settle / dt), method="rk4", rec_every=0)
        except SimulationInvalid as e:
            raise DefinitionError(f"{speed}: must be a speed at which the hull planes: no planing equilibrium was "
                                  f"found (the settling march from rest left the model's validity: {e})") from None
        sol = optimize.root(residual, [y[lay.index("zG")], y[lay.index("theta")]], method="hybr", tol=1e-12)
        r = float(np.max(np.abs(residual(sol.x))))
        if not (r < 1e-6 and planing_attitude(sol.x)):
            raise DefinitionError(f"{speed}: must be a speed at which the hull planes: no converged planing "
                                  f"equilibrium (residual < 1e-6 g, trim in (0, 20) deg, stem dry); the best found "
                                  f"has residual {r:.3g} g at trim {math.degrees(sol.x[1]):.3g} deg")
        best = (sol.x, r, "march")
    x, r, how = best
    why = calm.validity(1e6, y_of(x))
    if not why and calm.options.heel and calm.deck_submergence(1e6, y_of(x)) > 0:
        why = "the heel puts a deck edge under water"
    require(not why, "model.heel_deg" if calm.options.heel else "running attitude",
            round(math.degrees(calm.options.heel), 6) if calm.options.heel else x.tolist(),
            f"an attitude inside the model's validity (at the running attitude: {why})")
    out = calm.outputs(1e6, y_of(x))
    return Attitude(float(x[0]), float(x[1]), out["R"], out["L_k"], r, how)


def default_ramp(model: Model, periods: float = 3.0) -> float:
    """Ramp duration: a few encounter periods of the longest wave component (0 in calm water)."""
    w = model.waves
    if w.n == 0 or np.all(w.a == 0):
        return 0.0
    we = encounter_frequency(w.omega, model.speed, w.heading, model.hull.water.gravity)
    we = we[(w.a > 0) & (we > 0)]
    return float(periods * 2 * math.pi / we.min()) if we.size else 0.0


def run(model: Model, t_end: float, *, dt: float = 0.002, method: str = "rk4", tol: float = 0.0,
        record_dt: float | None = None, y0=None, attitude: Attitude | None = None,
        progress: bool = False) -> xr.Dataset:
    """March the model from the calm-water running attitude (or y0) to t_end; a labelled record.

    If the run leaves the model's validity, SimulationInvalid is raised; its ``dataset`` attribute
    holds the record up to that instant.
    """
    require(math.isfinite(t_end) and t_end > 0, "t_end", t_end, "> 0 s")
    require(math.isfinite(dt) and 0 < dt <= 0.05, "dt", dt, "in (0, 0.05] s")
    rec_every = max(1, int(round((record_dt or dt) / dt)))
    n = int(round(t_end / dt))
    n_bytes = (n // rec_every + 1) * model.layout.n_cols * 8
    require(n_bytes <= MAX_RECORD_BYTES, "run.duration", t_end,
            f"a run whose record fits in {MAX_RECORD_BYTES / 2 ** 30:g} GiB ({n // rec_every + 1} rows of "
            f"{model.layout.n_cols} columns at record_dt = {(record_dt or dt):g} s would take "
            f"{n_bytes / 2 ** 30:.3g} GiB): shorten the run or raise model.record_dt")
    if y0 is None:
        attitude = attitude or running_attitude(model)
        y0 = attitude.state(model)
    # march in chunks (a progress bar on long runs); the integrator state carries across chunks
    n_chunks = 50 if (progress and n >= 50 * rec_every) else 1
    chunk = int(math.ceil(n / n_chunks / rec_every)) * rec_every
    marcher = Marcher(model, y0, dt=dt, method=method, tol=tol)
    parts = []
    done = 0
    bar = tqdm(total=n * dt, desc="simulated s", unit="s", file=sys.stderr, disable=None) if n_chunks > 1 else None
    try:
        while done < n:
            k = min(chunk, n - done)
            rec, _, counter = integrate(model, None, 0.0, dt, k, rec_every=rec_every, marcher=marcher)
            parts.append(rec if not parts else rec[1:])
            done += k
            if bar is not None:
                bar.update(k * dt)
    except SimulationInvalid as e:
        e.dataset = to_dataset(np.vstack(parts + [e.records if not parts else e.records[1:]]), model, method, dt,
                               attitude)
        raise
    finally:
        if bar is not None:
            bar.close()
    rec = np.vstack(parts)
    ds = to_dataset(rec, model, method, dt, attitude)
    ds.attrs["substeps"] = int(counter[0])
    ds.attrs["rejected_steps"] = int(counter[1])
    dw = marcher.deck_wetting()
    ds.attrs["deck_wetting_events"] = dw["events"]
    if dw["events"]:
        ds.attrs.update({f"deck_wetting_{k}": v for k, v in dw.items() if k != "events"})
    return ds


def deck_wetting_summary(ds) -> dict:
    """The deck wettings a run recorded (planing.dynamics.model.Marcher.deck_wetting)."""
    out = {"events": int(ds.attrs.get("deck_wetting_events", 0))}
    out.update({k[len("deck_wetting_"):]: v for k, v in ds.attrs.items()
                if k.startswith("deck_wetting_") and k != "deck_wetting_events"})
    return out


def to_dataset(rec: np.ndarray, model: Model, method: str, dt: float, attitude: Attitude | None) -> xr.Dataset:
    lay = model.layout
    data = {}
    for name, unit, desc in lay.columns:
        data[name] = ("time", rec[:, lay.column(name)], {"units": unit, "long_name": desc})
    ds = xr.Dataset(data, coords={"time": ("time", rec[:, lay.column("time")], {"units": "s"})})
    ds["theta_deg"] = ("time", np.degrees(ds.theta.values), {"units": "deg", "long_name": "pitch (trim), bow-up +"})
    ds["heave"] = ("time", -ds.zG.values, {"units": "m", "long_name": "CG height above the calm-water plane"})
    h = model.hull
    opts = {k: (int(v) if isinstance(v, bool) else v) for k, v in model.options.table().items()}
    ds.attrs.update({
        "hull": h.name, "Ns": model.ns, "speed_mps": model.speed, "integrator": method, "dt_s": dt,
        "dofs": " ".join(model.dofs), "section_law": h.section_law, **opts,
        "ramp_time_s": model.options.ramp_time, "water_density": h.water.density,
        "length_m": h.length, "beam_m": h.beam, "mass_kg": h.mass,
        "conventions": "earth z down; theta bow-up +; accelerations up + in g",
    })
    if attitude is not None:
        ds.attrs["initial_zG_m"] = attitude.zG
        ds.attrs["initial_trim_deg"] = math.degrees(attitude.theta)
    return ds


def write_dataset(ds: xr.Dataset, stem: Path) -> list[Path]:
    """Write ds as stem.nc (NetCDF3 via scipy) and stem.csv; returns the paths written."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    nc = stem.with_suffix(".nc")
    csv = stem.with_suffix(".csv")
    ds.to_netcdf(nc, engine="scipy")
    ds.to_dataframe().to_csv(csv, float_format="%.8g")
    return [nc, csv]
