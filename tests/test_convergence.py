"""Ns and dt trends of the time histories in the shape of seed Table 3.3 (beta 20 deg,
lambda/L = 4, H/B = 0.1): RMSE of heave/H against the finest run falls with Ns and with dt."""
import numpy as np
import pytest

from planing.dynamics.model import Model, ModelOptions
from planing.sea import regular_wave
from planing.simulate import run

T_END = 10.0
T_STEADY = 3.0


@pytest.fixture(scope="module")
def runs(fridsma_b):
    H = 0.1 * fridsma_b.beam
    waves = regular_wave(H, wavelength=4 * fridsma_b.length)

    def go(ns, dt):
        m = Model(fridsma_b, ns, fridsma_b.design_speed, waves, ModelOptions(ramp_time=1.5))
        return run(m, T_END, dt=dt, record_dt=0.01)

    ref = go(200, 0.0002)
    t = ref.time.values
    sel = t >= T_STEADY

    def rmse(ns, dt):
        ds = go(ns, dt)
        z = np.interp(t, ds.time.values, ds.zG.values)
        return float(np.sqrt(np.mean(((z - ref.zG.values)[sel] / H) ** 2)))

    return rmse


def test_rmse_falls_with_ns(runs):
    r = [runs(ns, 0.0005) for ns in (40, 80, 120, 200)]
    assert all(a > b for a, b in zip(r, r[1:])), r
    assert r[0] > 20 * r[-1], r
    # seed Table 3.3 at Ns = 40: 2.7e-3 .. 5.4e-3; the same order here
    assert 1e-3 < r[0] < 2e-2, r


def test_rmse_falls_with_dt(runs):
    r = [runs(200, dt) for dt in (0.01, 0.002, 0.0005)]
    assert r[0] > r[1] > r[2], r
    assert r[0] > 5 * r[2], r
