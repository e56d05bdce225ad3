"""Irregular-sea statistics against their closed forms, and Savitsky & Brown (1976)."""
import math

import numpy as np
import pytest
from scipy import integrate

from planing.core.constants import speed_from_v_over_sqrtL
from planing.app.analysis.statistics import (clh_cdf, clh_pdf, clh_quantile, epsilon_from_r, fit_exponential,
                                         motion_statistics, savitsky_brown)


@pytest.mark.parametrize("eps", [0.05, 0.3, 0.6, 0.9, 0.999])
def test_clh_is_a_distribution_and_cdf_is_its_integral(eps):
    total, _ = integrate.quad(lambda y: clh_pdf(y, eps), -20, 20, limit=200)
    assert total == pytest.approx(1.0, abs=1e-7)
    for y in (-1.0, 0.3, 1.7):
        part, _ = integrate.quad(lambda u: clh_pdf(u, eps), -20, y, limit=200)
        assert float(clh_cdf(y, eps)) == pytest.approx(part, abs=1e-8)
    assert float(clh_cdf(clh_quantile(0.9, eps), eps)) == pytest.approx(0.9, abs=1e-10)


def test_clh_limits_rayleigh_and_gauss():
    # eps -> 0: narrow band, the maxima are Rayleigh: P = 1 - exp(-y^2/2)
    for y in (0.5, 1.0, 2.0):
        assert float(clh_cdf(y, 1e-6)) == pytest.approx(1 - math.exp(-y * y / 2), abs=1e-6)
    # eps -> 1: broad band, the maxima are Gaussian
    from scipy.stats import norm
    for y in (-1.0, 0.0, 1.5):
        assert float(clh_cdf(y, 1.0)) == pytest.approx(norm.cdf(y), abs=1e-9)
    assert clh_quantile(0.5, 1e-6) == pytest.approx(math.sqrt(2 * math.log(2)), rel=1e-5)


def test_epsilon_from_the_proportion_of_negative_maxima():
    assert epsilon_from_r(0.0) == 0.0
    assert epsilon_from_r(0.5) == pytest.approx(1.0)
    assert epsilon_from_r(0.25) == pytest.approx(math.sqrt(0.75))


def test_fit_of_a_narrow_band_record_recovers_rayleigh_values():
    rng = np.random.default_rng(0)
    n = 60
    w = np.linspace(0.95, 1.05, n)                      # a narrow band about 1 rad/s
    a = np.full(n, math.sqrt(2 / n))                    # m0 = 1
    t = np.arange(0, 20000, 0.25)
    x = np.sum(a[:, None] * np.cos(w[:, None] * t + rng.random(n)[:, None] * 2 * math.pi), axis=0)
    st = motion_statistics(x)
    mx = st["maxima"]
    assert mx["epsilon"] < 0.3
    assert mx["sigma_fit"] == pytest.approx(1.0, rel=0.05)
    assert mx["p50"] == pytest.approx(math.sqrt(2 * math.log(2)), rel=0.05)
    assert mx["p90"] == pytest.approx(math.sqrt(2 * math.log(10)), rel=0.05)


def test_exponential_fit():
    rng = np.random.default_rng(1)
    peaks = rng.exponential(2.0, 20000)
    f = fit_exponential(peaks)
    assert f["mean"] == pytest.approx(2.0, rel=0.02)
    assert f["p50"] == pytest.approx(f["mean"] * math.log(2))
    assert f["p90"] == pytest.approx(f["mean"] * math.log(10))
    # for exponential data the closed-form 1/3 and 1/10 highest means match the data's
    assert f["significant"] == pytest.approx(f["significant_data"], rel=0.03)
    assert f["tenth_highest"] == pytest.approx(f["tenth_highest_data"], rel=0.03)


def test_savitsky_brown_by_hand():
    # Fridsma-like: L/b 5, beta 20, tau 4, V/sqrtL 6, H1/3/b 0.444, C_Delta 0.608
    B = 0.2286
    L = 5 * B
    mass = 0.608 * 1000 * B ** 3
    U = speed_from_v_over_sqrtL(6.0, L)   # the exact knot, 1852/3600 m/s
    r = savitsky_brown(mass=mass, length=L, beam=B, beta_deg=20, trim_deg=4, speed=U, h13=0.444 * B, rho=1000)
    ncg = 0.0104 * (0.444 + 0.084) * 1.0 * (5 / 3 - 20 / 30) * 36 * 5 / 0.608
    assert r["n_cg_g"] == pytest.approx(ncg, rel=1e-6)
    assert r["n_bow_g"] == pytest.approx(ncg * (1 + 3.8 * 2.75 / 6), rel=1e-6)
    assert r["valid"], r["outside_range"]
    bad = savitsky_brown(mass=mass, length=L, beam=B, beta_deg=20, trim_deg=9, speed=U, h13=0.1 * B, rho=1000)
    assert not bad["valid"] and set(bad["outside_range"]) == {"trim_deg", "H13/b"}


def _impact_record(seed=3, n=60, Te=0.5, dt=0.002, swell_mean=-0.4):
    """A synthetic bow-acceleration record: n impacts (sharp pulses of known heights, one per
    encounter cycle at a jittered spacing) between which the hull is in its flight and re-entry
    phase (a wave-frequency swing about -0.4 g, as a planing bow's record), plus a fast wiggle
    that makes hundreds of small local maxima (as a sampled strip-theory record has)."""
    rng = np.random.default_rng(seed)
    gaps = Te * (1.0 + 0.3 * (rng.random(n) - 0.5))
    times = 1.0 + np.cumsum(gaps)
    heights = 1.0 + 2.0 * rng.random(n)
    t = np.arange(0.0, times[-1] + 1.0, dt)
    a = swell_mean + 0.3 * np.sin(2 * np.pi * np.interp(t, np.concatenate([[0.0], times]), np.arange(n + 1)) - 1.0)
    for tc, hgt in zip(times, heights):
        a += hgt * np.exp(-0.5 * ((t - tc) / 0.006) ** 2)
    a += 0.05 * np.sin(2 * np.pi * 40.0 * t)
    return t, a, heights


def test_one_impact_per_encounter():
    from planing.app.analysis.statistics import all_positive_maxima, impact_statistics, impacts_per_encounter
    t, a, heights = _impact_record()
    pk = impacts_per_encounter(t, a, 0.5)
    # every impact found once, none twice, at its height (the swell adds -0.4 + 0.3 sin(-1) there)
    assert pk.size == len(heights)
    assert np.max(np.abs(np.sort(pk) - np.sort(heights + (-0.4 + 0.3 * np.sin(-1.0))))) < 0.06
    st = impact_statistics(pk)
    assert st["impacts"] == pk.size and st["impact_tenth_highest"] >= st["impact_significant"] >= st["impact_mean"]
    # on a swell about zero, every positive local maximum (each wiggle) is many more and a much lower
    # mean: not the impacts; the impact count stays within one per half encounter period
    t, a, heights = _impact_record(swell_mean=0.0)
    pk = impacts_per_encounter(t, a, 0.5)
    allm = all_positive_maxima(a)
    assert len(heights) <= pk.size <= 2 * len(heights) + 2
    assert allm.size > 10 * len(heights) and allm.mean() < 0.5 * np.mean(heights)


# --- the accelerometer's measurement model ------------------------------------------------------

@pytest.mark.parametrize("order", [1, 2, 4])
def test_the_accelerometer_passes_its_band_and_halves_the_power_at_its_cut_off(order):
    """A Butterworth low-pass: DC through unchanged, a sinusoid at the cut-off at gain 1/sqrt(2)
    (whatever the order), one a decade below at ~1, one a decade above at ~10^-order."""
    from planing.app.analysis.statistics import accelerometer
    fs, fc = 20000.0, 50.0                  # (far above the band: the bilinear transform's warping negligible)
    t = np.arange(0, 4.0, 1 / fs)
    late = t > 2.0                          # (its start-up transient gone)
    assert np.allclose(accelerometer(t, np.full(t.size, 9.81), fc, order), 9.81, rtol=1e-12)
    for f, gain, tol in ((fc, 2 ** -0.5, 0.01), (fc / 10, 1.0, 0.01), (fc * 10, (1 + 100.0 ** order) ** -0.5, 0.05)):
        y = accelerometer(t, np.sin(2 * np.pi * f * t), fc, order)
        assert np.max(np.abs(y[late])) == pytest.approx(gain, rel=tol), (f, order)


def test_the_accelerometer_lowers_a_short_impact_and_keeps_a_long_one():
    """A half-sine pulse of 10 ms (a slam at model scale): a 20 Hz gauge records a fraction of its
    peak, a 500 Hz one nearly all of it; a 1 s swell passes any of them."""
    from planing.app.analysis.statistics import accelerometer
    fs = 5000.0
    t = np.arange(0, 1.0, 1 / fs)
    pulse = np.where((t > 0.2) & (t < 0.21), np.sin(np.pi * (t - 0.2) / 0.01), 0.0)
    assert accelerometer(t, pulse, 20.0).max() < 0.5
    assert accelerometer(t, pulse, 500.0).max() > 0.95
    swell = np.sin(2 * np.pi * t)
    assert np.abs(accelerometer(t, swell, 20.0)[t > 0.2]).max() == pytest.approx(1.0, abs=0.01)


def test_a_cut_off_at_or_above_nyquist_or_an_uneven_record_is_refused():
    from planing.app.analysis.statistics import accelerometer
    from planing.core.checks import DefinitionError
    t = np.arange(0, 1.0, 0.01)
    with pytest.raises(DefinitionError, match=r"accelerometer_cutoff_hz = 50.0: must be in \(0, 50\) Hz"):
        accelerometer(t, np.zeros(t.size), 50.0)
    with pytest.raises(DefinitionError, match="evenly sampled"):
        accelerometer(np.r_[t, 1.5], np.zeros(t.size + 1), 10.0)


def test_froude_scaling_of_a_bandwidth():
    from planing.app.analysis.statistics import froude_scaled_frequency
    # times scale as sqrt(L): a 100 Hz gauge on a 1.14 m model is 100 sqrt(1.14 / 18.24) = 25 Hz at 16x
    assert froude_scaled_frequency(100.0, 1.14, 18.24) == pytest.approx(25.0)
    assert froude_scaled_frequency(froude_scaled_frequency(40.0, 1.0, 9.0), 9.0, 1.0) == pytest.approx(40.0)
