"""Wave components and spectra."""
import csv
import math
from pathlib import Path

import numpy as np
import pytest

from planing.core.kernel.layout import N_WV, W_A, W_COSMU, W_K, W_OMEGA, W_PHASE
from planing.core.hydro.kinematics import ramp, wave_at
from planing.core.sea import (SPECTRA, WaveComponents, pm_peak_frequency, regular_wave, spectrum_components,
                         zarnick_pm_amplitudes, zarnick_ten_component)

DATA = Path(__file__).resolve().parents[1] / "data"


def _table_4_1():
    with open(DATA / "pm_discrete_spectrum_table_4_1.csv") as f:
        rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
    return np.array([float(r["r0_over_H13"]) for r in rows]), np.array([float(r["Omega"]) for r in rows])


def test_zarnick_ten_components_reproduce_table_4_1():
    r_tab, W_tab = _table_4_1()
    r, W = zarnick_pm_amplitudes()
    assert np.array_equal(np.round(r, 4), r_tab)      # to the printed digits
    assert np.array_equal(W, W_tab)
    # sum r0^2 / 2 = m0 = (H/4)^2 (the table checks itself to its rounding)
    assert 0.5 * np.sum(r_tab ** 2) == pytest.approx(1 / 16, rel=1e-3)


def test_zarnick_sea_is_seeded():
    a = zarnick_ten_component(0.1, seed=3)
    b = zarnick_ten_component(0.1, seed=3)
    c = zarnick_ten_component(0.1, seed=4)
    assert np.array_equal(a.phase, b.phase) and not np.array_equal(a.phase, c.phase)
    assert a.omega[1] == pytest.approx(pm_peak_frequency(0.1))
    assert np.all(a.k == pytest.approx(a.omega ** 2 / 9.80665))


@pytest.mark.parametrize("spectrum", sorted(SPECTRA))
@pytest.mark.parametrize("n", [10, 64, 200])
def test_spectrum_realisation_has_the_input_significant_height(spectrum, n):
    w = spectrum_components(spectrum, 0.15, tp=1.6, n=n, seed=1, perturb=0.3)
    assert w.significant_height() == pytest.approx(0.15, rel=1e-9)
    assert w.n == n


def test_continuous_spectra_integrate_to_m0():
    from planing.core.sea import bretschneider, jonswap, pierson_moskowitz
    om = np.linspace(1e-3, 40, 400001)
    hs = 0.2
    for S in (lambda w: pierson_moskowitz(w, hs), lambda w: bretschneider(w, hs, 1.5), lambda w: jonswap(w, hs, 1.5)):
        assert np.trapezoid(S(om), om) == pytest.approx((hs / 4) ** 2, rel=2e-3)


def test_regular_wave_dispersion_and_elevation():
    w = regular_wave(0.02, wavelength=3.0)
    assert w.k[0] == pytest.approx(2 * math.pi / 3.0)
    assert w.omega[0] ** 2 == pytest.approx(9.80665 * w.k[0])
    # z-down convention: eta = -r = -a cos(kx + wt): a trough at x = t = 0
    assert w.elevation(0.0, 0.0) == pytest.approx(-0.01)


def _pack(w):
    wv = np.zeros((N_WV, w.n))
    wv[W_A], wv[W_OMEGA], wv[W_K], wv[W_PHASE], wv[W_COSMU] = w.a, w.omega, w.k, w.phase, np.cos(w.heading)
    return wv


def test_wave_kinematics_following_a_station_match_finite_differences():
    w = spectrum_components("jonswap", 0.1, tp=1.4, n=12, seed=2)
    w.heading[:] = 0.3
    wv = _pack(w)
    x0, xdot, t0, T = 0.4, 5.0, 2.0, 3.0
    R, Rd = ramp(t0, T)
    r, rd, ww, wwd, dwdx = wave_at(x0, t0, xdot, wv, w.n, R, Rd)
    e = 1e-6

    def f(t):
        Rt, Rdt = ramp(t, T)
        return wave_at(x0 + xdot * (t - t0), t, xdot, wv, w.n, Rt, Rdt)

    fp, fm = f(t0 + e), f(t0 - e)
    assert rd == pytest.approx((fp[0] - fm[0]) / (2 * e), rel=1e-6, abs=1e-9)    # r_dot following
    assert wwd == pytest.approx((fp[2] - fm[2]) / (2 * e), rel=1e-6, abs=1e-9)   # ww_dot following
    gp = wave_at(x0 + e, t0, xdot, wv, w.n, R, Rd)
    gm = wave_at(x0 - e, t0, xdot, wv, w.n, R, Rd)
    assert dwdx == pytest.approx((gp[2] - gm[2]) / (2 * e), rel=1e-6, abs=1e-9)


def test_orbital_velocity_is_the_time_derivative_of_the_surface():
    w = regular_wave(0.05, wavelength=2.0)
    wv = _pack(w)
    e = 1e-6
    _, _, ww, _, _ = wave_at(0.3, 1.0, 0.0, wv, 1, 1.0, 0.0)
    rp = wave_at(0.3, 1.0 + e, 0.0, wv, 1, 1.0, 0.0)[0]
    rm = wave_at(0.3, 1.0 - e, 0.0, wv, 1, 1.0, 0.0)[0]
    assert ww == pytest.approx((rp - rm) / (2 * e), rel=1e-7)


def test_invalid_sea_inputs_are_refused():
    from planing.core.checks import DefinitionError
    with pytest.raises(DefinitionError, match="wave.height"):
        regular_wave(-1.0, wavelength=2.0)
    with pytest.raises(DefinitionError, match="wave.wavelength"):
        regular_wave(0.1, wavelength=0.0)
    with pytest.raises(DefinitionError, match="sea.spectrum"):
        spectrum_components("nonsense", 0.1, tp=1.0)
    with pytest.raises(DefinitionError, match="wave.a"):
        WaveComponents([float("nan")], [1.0], [0.1], [0.0], [0.0])
