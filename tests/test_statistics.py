"""Irregular-sea statistics against their closed forms, and Savitsky & Brown (1976)."""
import math

import numpy as np
import pytest
from scipy import integrate

from planing.constants import speed_from_v_over_sqrtL
from planing.analysis.statistics import (clh_cdf, clh_pdf, clh_quantile, epsilon_from_r, fit_exponential,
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
    from planing.analysis.statistics import all_positive_maxima, impact_statistics, impacts_per_encounter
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
