"""The ditching experiment's signal processing (seed ch. 7.3-7.4): ``planing experiment SIGNALS.csv``.

The signals of one run of the rig (seed Figure 7.14: the model M hangs under a sliding post m
through a load cell; the post slides down a rail, a string potentiometer records its fall):

``time_s``           s, uniformly sampled (the seed's rig: 10240 Hz)
``displacement_m``   the string pot: the model's fall from its release, m, + down; its noise is
                     spikes pointing one way (down: negative), so the signal is the upper envelope
``acceleration_mps2``  the accelerometer on the model, vertical, + down, gravity removed (the
                     kinematic acceleration), m/s^2; noise both ways
``load_cell_N``      T, the load cell between post and model, N (tension +)

Processing (each step a function below, with its seed reference):

1. :func:`upper_envelope` of the displacement: a smooth curve through its local maxima over a
   window (shape-preserving cubic through the window maxima), the seed's "envelope function".
2. :func:`derivatives`: velocity and acceleration by differentiating the envelope twice
   (second-order central differences after a light moving average of the velocity).
3. :func:`choose_cutoff`: the accelerometer's spectrum (FFT); candidate cut-offs are its
   frequencies from the lowest to a quarter of the sampling rate (log-spaced); the cut-off whose
   Butterworth low-pass (order 4, zero-phase ``filtfilt``) gives the impact peak closest to the
   derived acceleration's is chosen (the seed: "the values capable of giving the closest peak
   values to those of derivative accelerations").
4. :func:`impact_instants`: first impact where ``h_i = z_G - l sin(theta)`` crosses 0 (7.1): z_G the
   height above the water of the model's bottom below the CG (h0 - keel offset - displacement),
   l the distance from the CG to where the tail begins; maximum impact at the peak of the derived
   acceleration's deceleration within ``window`` s after it.
5. :func:`force_balance`: with a the model's acceleration (+ down), the model's equation (7.3)
   ``M g + T - F_h = M a`` gives the hydrodynamic force ``F_h = M g + T - M a``; the post's (7.2)
   ``m g - T - F_f = m a`` gives the friction ``F_f = m g - T - m a`` (rail and string pot).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...core.checks import DefinitionError, read_csv_table, require
from ...core.constants import G_STANDARD

COLUMNS = ("time_s", "displacement_m", "acceleration_mps2", "load_cell_N")


@dataclass
class Rig:
    """The run's rig constants (seed 7.1-7.3)."""
    model_mass: float            # M, kg
    post_mass: float = 0.0       # m, kg (the sliding post)
    h0: float = 0.42             # m, the CG's height above the water at release
    keel_below_cg: float = 0.0   # m, the bottom below the CG (the section's radius for a CG on the axis)
    tail_lever: float = 0.0      # l, m: CG to where the tail begins (7.1)
    trim: float = 0.0            # theta, rad
    window: float = 0.3          # s after first impact in which the maximum impact is sought
    g: float = G_STANDARD


MIN_SAMPLING_HZ = 40.0


def read_signals(path: Path) -> dict[str, np.ndarray]:
    """The run's CSV (the columns above; # comments), refused naming what is wrong."""
    out = read_csv_table(path, "SIGNALS.csv", COLUMNS, min_rows=64)
    t = out["time_s"]
    dt = np.diff(t)
    require(bool(np.all(dt > 0)) and float(np.ptp(dt)) <= 1e-3 * float(dt.mean()), "SIGNALS.csv time_s",
            f"steps {dt.min():.6g}..{dt.max():.6g} s", "increasing, uniformly sampled to 0.1 %")
    fs = 1.0 / float(dt.mean())
    require(fs >= MIN_SAMPLING_HZ, "SIGNALS.csv sampling rate", f"{fs:.6g} Hz",
            f">= {MIN_SAMPLING_HZ:g} Hz (the cut-off search runs from 1 Hz to a quarter of the sampling rate: a "
            "decade at least; the seed's rig samples at 10 kHz)")
    return out


def upper_envelope(t: np.ndarray, x: np.ndarray, window: float) -> np.ndarray:
    """The upper envelope of x: the maximum of each window of ``window`` s, placed at its sample,
    joined by a shape-preserving cubic (PCHIP); the ends held at the first and last maxima."""
    fs = 1.0 / (t[1] - t[0])
    n = max(3, int(round(window * fs)))
    idx = []
    for k in range(0, t.size, n):
        j = k + int(np.argmax(x[k:k + n]))
        idx.append(j)
    idx = np.unique(idx)
    if idx.size < 2:
        return np.full_like(x, x.max())
    from scipy.interpolate import PchipInterpolator     # (scipy loads when a run is processed, not to refuse one)
    return PchipInterpolator(t[idx], x[idx], extrapolate=False)(np.clip(t, t[idx[0]], t[idx[-1]]))


def derivatives(t: np.ndarray, x: np.ndarray, smooth: float) -> tuple[np.ndarray, np.ndarray]:
    """Velocity and acceleration of x by central differences, the velocity smoothed over ``smooth``
    s (a centred moving average) before the second difference."""
    dt = t[1] - t[0]
    v = np.gradient(x, dt)
    k = max(1, int(round(smooth / dt)) | 1)
    if k > 1:
        v = np.convolve(np.pad(v, k // 2, mode="edge"), np.ones(k) / k, mode="valid")
    return v, np.gradient(v, dt)


def butterworth(x: np.ndarray, fs: float, fc: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass (scipy's butter + filtfilt)."""
    from scipy.signal import butter, filtfilt
    b, a = butter(order, fc / (0.5 * fs))
    return filtfilt(b, a, x)


def choose_cutoff(t, acc, target_peak: float, i0: int, i1: int) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """The cut-off (Hz) whose low-passed accelerometer has its extreme in samples i0..i1 closest to
    ``target_peak`` (the derived acceleration's), among the FFT's frequencies from the lowest to a
    quarter of the sampling rate, log-spaced (40); returns (fc, filtered signal, FFT frequencies,
    amplitude spectrum)."""
    fs = 1.0 / (t[1] - t[0])
    f = np.fft.rfftfreq(acc.size, 1.0 / fs)
    spec = np.abs(np.fft.rfft(acc - acc.mean())) * 2.0 / acc.size
    lo = max(f[1], 1.0)
    cands = np.unique(f[np.searchsorted(f, np.geomspace(lo, 0.25 * fs, 40))])
    best = None
    for fc in cands:
        y = butterworth(acc, fs, fc)
        seg = y[i0:i1 + 1]
        peak = seg[np.argmax(np.abs(seg))]
        err = abs(peak - target_peak)
        if best is None or err < best[0]:
            best = (err, fc, y)
    return best[1], best[2], f, spec


def impact_instants(t, displacement, acc_derived, rig: Rig) -> tuple[int, int]:
    """(first impact, maximum impact) sample indices: h_i = (h0 - keel offset - displacement) -
    l sin(theta) crosses 0 (7.1); the largest deceleration (most negative a, + down) within the
    window after it."""
    hi = rig.h0 - rig.keel_below_cg - displacement - rig.tail_lever * math.sin(rig.trim)
    wet = np.flatnonzero(hi <= 0.0)
    require(wet.size > 0, "SIGNALS.csv displacement_m", f"max {displacement.max():.4g} m",
            f"reaching the water (h_i = 0 at a fall of {rig.h0 - rig.keel_below_cg - rig.tail_lever * math.sin(rig.trim):.4g} m)")
    i0 = int(wet[0])
    i1 = min(t.size - 1, int(np.searchsorted(t, t[i0] + rig.window)))
    return i0, i0 + int(np.argmin(acc_derived[i0:i1 + 1]))


def force_balance(T, a, rig: Rig) -> tuple[np.ndarray, np.ndarray]:
    """(F_h, F_f): the hydrodynamic force on the model (7.3) and the rig's friction (7.2), a + down."""
    return rig.model_mass * rig.g + T - rig.model_mass * a, rig.post_mass * rig.g - T - rig.post_mass * a


def process(signals: dict, rig: Rig, envelope_window: float = 0.005, smooth: float = 0.01) -> dict:
    """Every step on one run: the smoothed and derived signals, the chosen cut-off, the instants, the
    forces, and the peak figures (the seed's Table 7.6 columns)."""
    t = signals["time_s"]
    fs = 1.0 / (t[1] - t[0])
    z = upper_envelope(t, signals["displacement_m"], envelope_window)
    v, a_der = derivatives(t, z, smooth)
    i_first, i_max = impact_instants(t, z, a_der, rig)
    i1 = min(t.size - 1, int(np.searchsorted(t, t[i_first] + rig.window)))
    fc, a_filt, f, spec = choose_cutoff(t, signals["acceleration_mps2"], float(a_der[i_max]), i_first, i1)
    T_filt = butterworth(signals["load_cell_N"], fs, fc)
    F_h, F_f = force_balance(T_filt, a_filt, rig)
    j_filt = i_first + int(np.argmin(a_filt[i_first:i1 + 1]))
    return {
        "time_s": t, "displacement_envelope_m": z, "velocity_mps": v, "acceleration_derived_mps2": a_der,
        "acceleration_filtered_mps2": a_filt, "load_cell_filtered_N": T_filt, "F_h_N": F_h, "F_f_N": F_f,
        "fft_frequency_Hz": f, "fft_amplitude": spec,
        "summary": {
            "sampling_rate_Hz": fs, "cutoff_Hz": float(fc),
            "first_impact_time_s": float(t[i_first]), "max_impact_time_s": float(t[i_max]),
            "max_derived_g": float(-a_der[i_max] / rig.g), "max_filtered_g": float(-a_filt[j_filt] / rig.g),
            "time_shift_s": float(t[j_filt] - t[i_max]),
            "impact_velocity_mps": float(v[i_first]),
            "peak_F_h_N": float(np.max(F_h[i_first:i1 + 1])),
            "mean_friction_before_impact_N": float(np.mean(F_f[max(0, i_first - int(0.05 * fs)):i_first + 1])),
        }}


def synthetic_signals(*, trim_deg: float = 10.0, carriage: float = 0.0, h0: float = 0.42, post_mass: float = 3.0,
                      friction: float = 8.0, duration: float = 0.42, fs: float = 10240.0, ns: int = 60,
                      seed: int = 3):
    """A rig run's four signals made by the model itself, with a known answer: the FuselageRig
    dropped under its sliding post (mass ``post_mass``, friction ``friction`` N; pitch held at
    ``trim_deg``, towed at ``carriage`` m/s, released from rest with the CG ``h0`` above the water),
    sampled at ``fs`` Hz, and the rig's noise on top (a documented noise model, not a measured one):

    - string pot: downward spikes (negative), 200 per second, 0.8-4 mm;
    - accelerometer: white noise of 2 m/s^2 and the carriage motor's hum, 3 m/s^2 at 300 Hz;
    - load cell: the post's balance (7.2) ``T = m g - F_f - m a`` and white noise of 1 N.

    Returns (signals as :data:`COLUMNS`, the simulated Dataset, the :class:`Rig`)."""
    from ...core.geometry import load_hull
    from ...core.options import ModelOptions
    from ...core import fuselage as F
    hull = load_hull("FuselageRig")
    trim = math.radians(trim_deg)
    mo = F.Motion("rig", trim, carriage, 0.0, 0.0, h0, duration, rig_post_mass=post_mass, rig_friction=friction)
    model = F.ditching_model(hull, ns, ModelOptions(**F.FUSELAGE_DEFAULTS), mo)
    ds = F.to_dataset(F.run_ditching(model, mo, 1 / fs, 1 / fs), model, mo, 1 / fs, "rk4")
    t = np.arange(ds.time.size) / fs
    a = ds.zG_ddot.values                      # the model's acceleration, + down
    g = hull.water.gravity
    rng = np.random.default_rng(seed)
    spikes = np.where(rng.random(t.size) < 200 / fs, -rng.uniform(0.2, 1.0, t.size) * 0.004, 0.0)
    signals = {"time_s": t, "displacement_m": ds.zG.values - ds.zG.values[0] + spikes,
               "acceleration_mps2": a + rng.normal(0.0, 2.0, t.size) + 3.0 * np.sin(2 * math.pi * 300.0 * t),
               "load_cell_N": post_mass * g - friction - post_mass * a + rng.normal(0.0, 1.0, t.size)}
    rig = Rig(model_mass=hull.mass, post_mass=post_mass, h0=h0, keel_below_cg=hull.vcg, tail_lever=0.225, trim=trim,
              g=g)
    return signals, ds, rig


def write_signals(signals: dict, path: Path, header: str = ""):
    """The signals as the CSV :func:`read_signals` reads (``header``: # comment lines first)."""
    from ..outputs import write_whole
    lines = "".join(f"# {h}\n" for h in header.splitlines())

    def write(p):
        with open(p, "w") as f:
            f.write(lines)
            np.savetxt(f, np.column_stack([signals[c] for c in COLUMNS]), delimiter=",", header=",".join(COLUMNS),
                       comments="", fmt="%.10g")
    write_whole(path, write)


def write_outputs(r: dict, out: Path, title: str = "") -> dict:
    """experiment.csv (the processed signals), fft.csv, summary.json's figures, experiment.png."""
    import json
    from .. import plots
    from ..outputs import strict_json, write_text_whole, write_whole
    out.mkdir(parents=True, exist_ok=True)
    keys = ("time_s", "displacement_envelope_m", "velocity_mps", "acceleration_derived_mps2",
            "acceleration_filtered_mps2", "load_cell_filtered_N", "F_h_N", "F_f_N")
    write_whole(out / "experiment.csv", lambda p: np.savetxt(p, np.column_stack([r[k] for k in keys]), delimiter=",",
                                                             fmt="%.9g", header=",".join(keys), comments=""))
    write_whole(out / "fft.csv", lambda p: np.savetxt(p, np.column_stack([r["fft_frequency_Hz"], r["fft_amplitude"]]),
                                                      delimiter=",", fmt="%.9g",
                                                      header="frequency_Hz,acceleration_amplitude_mps2", comments=""))
    s = strict_json({"kind": "experiment", **r["summary"]})
    plots.experiment(r, out / "experiment.png", title)
    write_text_whole(out / "summary.json", json.dumps(s, indent=2))      # (the summary last)
    return s
