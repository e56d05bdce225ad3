"""The wave sum along the keel (planing.core.hydro.kinematics, issue 40): the vectorised form (stations
outside, components inside, per-component weights, sin and cos in arithmetic) against the serial
form and against the direct sum at every station, head and oblique seas; the arithmetic sin and
cos against libm's."""
import math

import numpy as np
import pytest
from numba import njit

from planing.core.hydro.kinematics import (VECTOR_MIN_COMPONENTS, _waves_by_component, sincos, wave_at,
                                      waves_along_keel)
from planing.core.kernel.layout import (K_DWDX, K_R, K_RD, K_WW, K_WWD, N_WV, W_A, W_COSMU, W_K, W_OMEGA,
                                   W_PHASE)

ROWS = (K_R, K_RD, K_WW, K_WWD, K_DWDX)


@njit
def _sincos_all(x):
    s = np.empty_like(x)
    c = np.empty_like(x)
    for i in range(x.size):
        s[i], c[i] = sincos(x[i])
    return s, c


@pytest.mark.parametrize("hi", [1.0, 10.0, 1e3, 1e5, 1e7, 2e8])
def test_arithmetic_sin_and_cos_agree_with_libm_to_two_ulp_of_one(hi):
    x = np.random.default_rng(7).uniform(-hi, hi, 100_000)
    s, c = _sincos_all(x)
    assert np.max(np.abs(s - np.sin(x))) <= 2.3e-16 and np.max(np.abs(c - np.cos(x))) <= 2.3e-16
    edges = np.array([0.0, -0.0, math.pi / 4, math.pi / 2, math.pi, 3 * math.pi / 2, -math.pi / 2, 1e-300])
    s, c = _sincos_all(edges)
    assert np.max(np.abs(s - np.sin(edges))) <= 2.3e-16 and np.max(np.abs(c - np.cos(edges))) <= 2.3e-16


def _components(n, rng, oblique):
    wv = np.zeros((N_WV, n))
    wv[W_OMEGA] = rng.uniform(2.0, 25.0, n)
    wv[W_K] = wv[W_OMEGA] ** 2 / 9.80665
    wv[W_A] = rng.uniform(0.0, 0.01, n)
    wv[W_PHASE] = rng.uniform(0.0, 2 * math.pi, n)
    wv[W_COSMU] = np.cos(rng.uniform(-1.0, 1.0, n)) if oblique else 1.0
    return wv


@pytest.mark.parametrize("n", [1, VECTOR_MIN_COMPONENTS - 1, VECTOR_MIN_COMPONENTS, 50, 203])
@pytest.mark.parametrize("oblique", [False, True])
def test_the_vector_sum_is_the_serial_one_and_the_direct_sum_at_every_station(n, oblique):
    """Both forms against each other (to 1e-11 of the row's scale: the sums reassociated, the first
    station's sin and cos in arithmetic instead of libm's, at phases of ~1e4 rad, whose own rounding
    is 2e-12) and against
    wave_at's direct sum at each station's x_e and rate (to 1e-10: the rotation from station to
    station carries the rounding of the phase along; head seas; in oblique seas the lateral phase
    rotates each component's phasor, and the two forms must agree there too)."""
    rng = np.random.default_rng(n + 100 * oblique)
    ns, i0 = 37, 3
    wv = _components(n, rng, oblique)
    wl = np.zeros((2, i0 + ns, n))
    ky = rng.uniform(-2.0, 2.0, (i0 + ns, n)) if oblique else np.zeros((i0 + ns, n))
    wl[0], wl[1] = np.cos(ky), np.sin(ky)
    t, xe0, dxe, xed0, dxed, R, Rd = 41.3, 230.7, 0.0153, 5.97, 0.0021, 0.8, 0.3
    fast, slow = np.zeros((30, i0 + ns)), np.zeros((30, i0 + ns))
    waves_along_keel(t, xe0, dxe, xed0, dxed, i0, ns, wv.copy(), wl, n, R, Rd, oblique, fast)
    _waves_by_component(t, xe0, dxe, xed0, dxed, i0, ns, wv.copy(), wl, n, R, Rd, oblique, slow)
    for row in ROWS:
        scale = np.max(np.abs(slow[row])) or 1.0
        assert np.max(np.abs(fast[row] - slow[row])) <= 1e-11 * scale, row
    if not oblique:
        direct = np.array([wave_at(xe0 + k * dxe, t, xed0 + k * dxed, wv, n, R, Rd) for k in range(ns)]).T
        for row, d in zip(ROWS, direct):
            assert np.max(np.abs(fast[row, i0:] - d)) <= 1e-10 * (np.max(np.abs(d)) or 1.0), row
    assert not fast[:, :i0].any()      # nothing written outside its strips
