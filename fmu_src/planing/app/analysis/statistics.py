"""Irregular-sea statistics (seed 4.2.2, after Fridsma 1971 and Zarnick 1979) and Savitsky &
Brown's (1976) empirical impact accelerations.

Motions.  Maxima and minima about the mean (the mean is halfway between the average maximum and
the average minimum) follow the Cartwright & Longuet-Higgins (1956) distribution of the
normalised extreme y = X/sqrt(m0) (seed 4.11-4.13):

    p(y) = 1/sqrt(2 pi) [eps exp(-y^2/(2 eps^2)) + sqrt(1-eps^2) y exp(-y^2/2) int_{-inf}^{y sqrt(1-eps^2)/eps} exp(-x^2/2) dx]
    P(y) = Phi(y/eps) - sqrt(1-eps^2) exp(-y^2/2) Phi(y sqrt(1-eps^2)/eps)      (its integral)
    eps = sqrt(1 - (1 - 2 r)^2),  r = proportion of negative maxima (positive minima)

Which maxima: every local maximum (and minimum) of the motion record counts, negative maxima
included.  That is the set the CLH distribution describes (the maxima of a Gaussian process, eps
measuring the proportion of negative ones), the set Fridsma (1971) and the seed fit; heave and
pitch are smooth (the hull's inertia filters them), so the sampled record's extrema are the
process's.  (Accelerations are the opposite case: see below.)

The fit follows the seed: sort the extremes, group them in 15 bins, take the cumulative
probability at each bin's upper edge, the theoretical y at that probability, and draw the line
through the origin and (X_mean, y_mean) on the X-y "probability paper"; its slope is the fitted
sqrt(m0).  The values with 50% and 90% probability of not being exceeded are that slope times
y(0.5), y(0.9).

Accelerations.  One impact peak per wave encounter (Fridsma 1971; Savitsky & Brown 1976: the
average of the peak accelerations of the impacts, one per encounter), found by
:func:`impacts_per_encounter`; every local maximum of the record (each wiggle of a sampled
signal) is a different, much larger and lower set, kept as ``all_maxima``.
Impact peaks follow the exponential distribution (seed 4.14-4.15)
``P(eta) = 1 - exp(-eta/eta_mean)``: the 50% and 90% values are eta_mean ln 2 and eta_mean ln 10,
the significant (mean of the 1/3 highest) eta_mean (1 + ln 3) and the 1/10-highest
eta_mean (1 + ln 10).
"""
from __future__ import annotations

import math

import numpy as np
from scipy import optimize, special

from ...core.constants import FOOT, v_over_sqrtL

N_BINS = 15


def _phi(x):
    return 0.5 * special.erfc(-np.asarray(x, dtype=float) / math.sqrt(2.0))


def clh_pdf(y, eps):
    """Cartwright & Longuet-Higgins density of the normalised maxima (seed 4.11)."""
    y = np.asarray(y, dtype=float)
    e = max(float(eps), 1e-9)
    q = math.sqrt(max(1.0 - e * e, 0.0))
    return (e * np.exp(-0.5 * y * y / (e * e)) / math.sqrt(2 * math.pi)
            + q * y * np.exp(-0.5 * y * y) * _phi(y * q / e))


def clh_cdf(y, eps):
    """P(maximum <= y): the integral of :func:`clh_pdf` from -infinity (derived, see module doc)."""
    y = np.asarray(y, dtype=float)
    e = max(float(eps), 1e-9)
    q = math.sqrt(max(1.0 - e * e, 0.0))
    return _phi(y / e) - q * np.exp(-0.5 * y * y) * _phi(y * q / e)


def clh_quantile(P, eps):
    """The y with clh_cdf(y) = P (0 < P < 1)."""
    return optimize.brentq(lambda y: float(clh_cdf(y, eps)) - P, -12.0, 12.0, xtol=1e-12)


def epsilon_from_r(r: float) -> float:
    """Spectral width from the proportion of negative maxima (seed 4.13)."""
    r = min(max(r, 0.0), 0.5)
    return math.sqrt(max(1.0 - (1.0 - 2.0 * r) ** 2, 0.0))


def extremes(x: np.ndarray):
    """Local maxima and minima of a record (interior points)."""
    x = np.asarray(x, dtype=float)
    a, b, c = x[:-2], x[1:-1], x[2:]
    return b[(b > a) & (b >= c)], b[(b < a) & (b <= c)]


def fit_clh(values: np.ndarray) -> dict:
    """Fit extremes (maxima, or minima with their sign flipped) measured from the mean."""
    v = np.sort(np.asarray(values, dtype=float))
    n = v.size
    if n < N_BINS:
        return {"n": int(n), "epsilon": float("nan"), "sigma_fit": float("nan"), "p50": float("nan"),
                "p90": float("nan"), "mean": float(v.mean()) if n else float("nan")}
    r = float(np.mean(v < 0))
    eps = epsilon_from_r(r)
    edges = np.linspace(v[0], v[-1], N_BINS + 1)[1:]
    P = np.array([np.mean(v <= e) for e in edges])
    P = np.clip(P, 0.5 / n, 1 - 0.5 / n)
    y = np.array([clh_quantile(p, eps) for p in P])
    # theoretical mean of y: int y p(y) dy
    yy = np.linspace(-10, 10, 4001)
    y_mean = float(np.trapezoid(yy * clh_pdf(yy, eps), yy))
    slope = float(v.mean() / y_mean) if y_mean != 0 else float("nan")
    k = max(n // 3, 1)
    k10 = max(n // 10, 1)
    return {"n": int(n), "r": r, "epsilon": eps, "mean": float(v.mean()), "sigma_fit": slope,
            "p50": slope * clh_quantile(0.5, eps), "p90": slope * clh_quantile(0.9, eps),
            "significant": float(v[-k:].mean()), "tenth_highest": float(v[-k10:].mean()),
            "paper_X": edges.tolist(), "paper_y": y.tolist()}


def motion_statistics(x: np.ndarray) -> dict:
    """Maxima and minima of a motion record about its mean, each fitted to CLH."""
    mx, mn = extremes(x)
    if mx.size == 0 or mn.size == 0:
        return {"mean": float(np.mean(x)), "maxima": fit_clh(np.zeros(0)), "minima": fit_clh(np.zeros(0))}
    mean = 0.5 * (mx.mean() + mn.mean())
    return {"mean": float(mean), "std": float(np.std(x)), "maxima": fit_clh(mx - mean),
            "minima": fit_clh(mean - mn)}


def all_positive_maxima(a: np.ndarray) -> np.ndarray:
    """Every positive local maximum of an acceleration record (each wiggle counts: NOT the
    impacts; see :func:`impacts_per_encounter`)."""
    mx, _ = extremes(a)
    return mx[mx > 0]


def impacts_per_encounter(t: np.ndarray, a: np.ndarray, encounter_period: float, *,
                          min_separation: float = 0.5) -> np.ndarray:
    """One peak per impact, as Fridsma (1971) and Savitsky & Brown (1976) count them.

    An impact is a positive (upward) acceleration peak that is the largest of the record within
    ``min_separation`` encounter periods on either side (scipy.signal.find_peaks with that
    distance): at most one per half encounter cycle, so the wiggles of a sampled record and the
    secondary maxima of one impact do not count.  ``encounter_period``: of the regular wave, or
    of the spectral peak in an irregular sea (:func:`peak_encounter_period`)."""
    from scipy import signal
    t = np.asarray(t, dtype=float)
    a = np.asarray(a, dtype=float)
    if t.size < 3 or not encounter_period > 0:
        return np.zeros(0)
    dt = float(np.median(np.diff(t)))
    distance = max(1, int(round(min_separation * encounter_period / dt)))
    idx, _ = signal.find_peaks(a, height=0.0, distance=distance)
    return a[idx]


def peak_encounter_period(waves, speed: float, g: float) -> float:
    """Encounter period of the most energetic wave component (the spectral peak), s."""
    from ...core.sea import encounter_frequency
    j = int(np.argmax(waves.a))
    we = abs(float(encounter_frequency(waves.omega[j], speed, waves.heading[j], g)))
    return 2 * math.pi / we if we > 0 else float("nan")


def impact_statistics(peaks: np.ndarray) -> dict:
    """Count, mean, median, 90 % value, significant (1/3-highest) and 1/10-highest of impact peaks
    (from the data), in the units of the record."""
    p = np.sort(np.asarray(peaks, dtype=float))[::-1]
    n = p.size
    if n == 0:
        return {"impacts": 0, "impact_mean": 0.0, "impact_p50": 0.0, "impact_p90": 0.0, "impact_significant": 0.0,
                "impact_tenth_highest": 0.0, "impact_max": 0.0}
    return {"impacts": int(n), "impact_mean": float(p.mean()), "impact_p50": float(np.quantile(p, 0.5)),
            "impact_p90": float(np.quantile(p, 0.9)), "impact_significant": float(p[: max(n // 3, 1)].mean()),
            "impact_tenth_highest": float(p[: max(n // 10, 1)].mean()), "impact_max": float(p[0])}


def fit_exponential(peaks: np.ndarray) -> dict:
    """Exponential fit of acceleration peaks (seed 4.14-4.15) and the same values from the data."""
    p = np.sort(np.asarray(peaks, dtype=float))[::-1]
    n = p.size
    if n == 0:
        return {"n": 0, "mean": 0.0, "p50": 0.0, "p90": 0.0, "significant": 0.0, "tenth_highest": 0.0}
    m = float(p.mean())
    k = max(n // 3, 1)
    k10 = max(n // 10, 1)
    # inverted semi-log paper (seed 4.2.2): probability of exceeding at 15 bin edges
    edges = np.linspace(0.0, p[0], N_BINS + 1)[1:]
    exceed = [float(np.mean(p > e)) for e in edges]
    return {"n": int(n), "mean": m, "p50": m * math.log(2.0), "p90": m * math.log(10.0),
            "paper_eta": edges.tolist(), "paper_exceed": exceed,
            "significant": m * (1 + math.log(3.0)), "tenth_highest": m * (1 + math.log(10.0)),
            "significant_data": float(p[:k].mean()), "tenth_highest_data": float(p[:k10].mean()),
            "max": float(p[0])}


def accelerometer(t: np.ndarray, a: np.ndarray, cutoff_hz: float, order: int = 2) -> np.ndarray:
    """The record an accelerometer would give of the computed acceleration ``a(t)``: a causal
    Butterworth low-pass of ``order`` and cut-off ``cutoff_hz`` (scipy.signal.butter, second-order
    sections), started at rest on the record's first value.  The rigid-body model's impacts are
    sharper than any transducer records them (its pressure rises within one strip's wetting): a
    gauge and its amplifier pass only their bandwidth, so the filtered record is the measurement
    model, reported beside the raw figures, never instead of them.

    The cut-off is at the scale of the body simulated; a model-scale bandwidth f_m is
    f_m sqrt(L_m / L) at a length L (Froude scaling: :func:`froude_scaled_frequency`).  The
    record must be sampled evenly, the cut-off below its Nyquist frequency."""
    from scipy.signal import butter, sosfilt, sosfilt_zi
    from ...core.checks import require
    t = np.asarray(t, dtype=float)
    a = np.asarray(a, dtype=float)
    require(t.size >= 2 and a.size == t.size, "accelerometer record", t.size, "at least 2 samples, as many as times")
    dt = np.diff(t)
    require(np.all(dt > 0) and np.ptp(dt) <= 1e-6 * dt.mean(), "accelerometer record", "uneven sampling",
            "evenly sampled")
    fs = 1.0 / dt.mean()
    require(0.0 < cutoff_hz < 0.5 * fs, "accelerometer_cutoff_hz", cutoff_hz,
            f"in (0, {0.5 * fs:g}) Hz (below the record's Nyquist frequency, its sampling {fs:g} Hz)")
    sos = butter(int(order), cutoff_hz, fs=fs, output="sos")
    y, _ = sosfilt(sos, a, zi=sosfilt_zi(sos) * a[0])
    return y


def froude_scaled_frequency(f_hz: float, length_from: float, length_to: float) -> float:
    """A frequency at one length scale carried to another by Froude scaling: times scale as
    sqrt(L), so f_to = f_from sqrt(L_from / L_to)."""
    return f_hz * math.sqrt(length_from / length_to)


def irregular_statistics(ds, *, beam: float, t_start: float = 0.0, encounter_period: float) -> dict:
    """The seed's irregular-sea statistics of a record: pitch in degrees, heave / (2 B)... as the
    seed normalises them (heave divided by twice the beam), accelerations in g: the exponential
    fit of the impact peaks (one per encounter), and of every positive maximum (``all_maxima``)."""
    sel = ds.time.values >= t_start
    heave = -ds.zG.values[sel] / (2.0 * beam)
    pitch = np.degrees(ds.theta.values[sel])
    out = {"heave_over_2B": motion_statistics(heave), "pitch_deg": motion_statistics(pitch)}
    t = ds.time.values[sel]
    for k in ("a_cg", "a_bow"):
        a = ds[k].values[sel]
        out[f"{k}_g"] = fit_exponential(impacts_per_encounter(t, a, encounter_period))
        out[f"{k}_g"]["all_maxima"] = {x: v for x, v in fit_exponential(all_positive_maxima(a)).items()
                                       if not x.startswith("paper_")}
    return out


def savitsky_brown(*, mass: float, length: float, beam: float, beta_deg: float, trim_deg: float, speed: float,
                   h13: float, rho: float, g: float = 9.80665) -> dict:
    """Savitsky & Brown (1976) average impact accelerations at the CG and the bow (g), seed 2.8-2.9:

    n_cg = 0.0104 (H1/3/b + 0.084) (tau/4) (5/3 - beta/30) (V/sqrt(L))^2 (L/b) / C_Delta
    n_bow = n_cg (1 + 3.8 (L/b - 2.25) / (V/sqrt(L)))

    with tau and beta in degrees, V/sqrt(L) in knot/ft^0.5, C_Delta = Delta/(w b^3).  The sign of
    0.084 is Savitsky & Brown's (the seed's text prints a minus).  Range of validity (seed Table
    2.2): Delta/(0.01 L)^3 100-250 (long tons, ft), L/b 3-5, tau 3-7 deg, beta 10-30 deg,
    H1/3/b 0.2-0.7, V/sqrt(L) 2-6; every bound outside is reported.
    """
    vsl = v_over_sqrtL(speed, length)
    cd = mass / (rho * beam ** 3)
    lb = length / beam
    ncg = 0.0104 * (h13 / beam + 0.084) * (trim_deg / 4.0) * (5.0 / 3.0 - beta_deg / 30.0) * vsl ** 2 * lb / cd
    nbow = ncg * (1.0 + 3.8 * (lb - 2.25) / vsl)
    disp_lt = mass * g / 9964.02  # long tons (2240 lbf)
    ratio = disp_lt / (0.01 * length / FOOT) ** 3
    checks = {"Delta/(0.01L)^3": (ratio, 100, 250), "L/b": (lb, 3, 5), "trim_deg": (trim_deg, 3, 7),
              "beta_deg": (beta_deg, 10, 30), "H13/b": (h13 / beam, 0.2, 0.7), "V/sqrtL": (vsl, 2, 6)}
    # (a relative 1e-6 slack, so that a speed set from V/sqrt(L) = 6 is not 'outside' by rounding)
    outside = {k: v for k, (v, lo, hi) in checks.items() if not lo * (1 - 1e-6) <= v <= hi * (1 + 1e-6)}
    return {"n_cg_g": ncg, "n_bow_g": nbow, "C_Delta": cd, "valid": not outside,
            "outside_range": {k: float(v) for k, v in outside.items()},
            "parameters": {k: float(v) for k, (v, _, _) in checks.items()}}


def signed_extremes(series: dict, t, unit: str) -> dict:
    """Each named record's largest and smallest value with their times, for a load that can change
    sign (a segment's bending force: a summary that kept only the maximum would report 0 N for a
    segment carrying -430 kN): ``{name: {"max_<unit>", "max_time_s", "min_<unit>", "min_time_s"}}``,
    NaN samples skipped (None where a record holds none)."""
    out = {}
    for name, v in series.items():
        v = np.asarray(v, dtype=float)
        if not np.isfinite(v).any():
            out[name] = {f"max_{unit}": None, "max_time_s": None, f"min_{unit}": None, "min_time_s": None}
            continue
        i, j = int(np.nanargmax(v)), int(np.nanargmin(v))
        out[name] = {f"max_{unit}": float(v[i]), "max_time_s": float(t[i]), f"min_{unit}": float(v[j]),
                     "min_time_s": float(t[j])}
    return out
