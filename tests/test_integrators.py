"""Observed order of convergence of every integrator on a smooth problem (layer 3)."""
import math

import numpy as np
import pytest
from numba import njit

from planing.dynamics import integrators as I


@njit
def duffing(t, y, ydot, m):
    # a smooth, nonlinear, forced, damped oscillator (same state layout as the hull: 2 dof)
    ydot[0] = y[2]
    ydot[1] = y[3]
    ydot[2] = -m[0] * y[0] - 0.3 * y[0] ** 3 - 0.1 * y[2] + 0.5 * math.cos(1.3 * t) + 0.2 * y[1]
    ydot[3] = -2.0 * y[1] - 0.05 * y[3] + 0.2 * y[0]


@njit
def no_record(t, y, m, row):
    pass


@njit
def always_valid(t, y, m):
    return 0


def solve(method, dt, T=4.0, tol=0.0):
    y = np.array([1.0, -0.5, 0.0, 0.3])
    hist, nhist, counter = np.zeros((4, 4)), np.zeros(1, dtype=np.int64), np.zeros(2, dtype=np.int64)
    rec = np.zeros((1, 1))
    n = int(round(T / dt))
    st, _, _ = I.march(duffing, no_record, always_valid, np.array([1.0]), I.METHODS[method], 0.0, y, dt, n, tol, 0,
                       rec, hist, nhist, counter)
    assert st == I.OK
    return y, counter


@pytest.mark.parametrize("method", sorted(I.METHODS))
def test_observed_order(method):
    ref, _ = solve("rkf45", 1e-4)
    dts = [0.04, 0.02, 0.01]
    errs = [np.max(np.abs(solve(method, dt)[0] - ref)) for dt in dts]
    orders = [math.log2(errs[i] / errs[i + 1]) for i in range(len(errs) - 1)]
    expected = I.ORDER[method]
    assert min(orders) > expected - 0.35, (method, orders, errs)
    assert max(orders) < expected + 0.6, (method, orders, errs)


@pytest.mark.parametrize("method", ["rkm", "rkf45"])
def test_step_halving_meets_the_tolerance(method):
    ref, _ = solve("rkf45", 1e-4)
    coarse, c0 = solve(method, 0.2)
    fine, c1 = solve(method, 0.2, tol=1e-7)
    assert c1[0] > c0[0]                       # it did sub-divide
    assert np.max(np.abs(fine - ref)) < 0.05 * np.max(np.abs(coarse - ref))
