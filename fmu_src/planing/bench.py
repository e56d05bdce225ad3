"""Benchmark of the standard case (a benchmark, not a timed test): Fridsma B, lambda/L = 3,
H/B = 0.111, Ns = 80, dt = 0.002 s, RK4, 100 s simulated.  Prints figures as JSON.

Cold start (import + JIT compile) is measured in fresh subprocesses, once with an empty numba
cache (first run on a new machine) and once with the cache filled (every later run).
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from numba import njit

COLD = r"""
import time; t0 = time.perf_counter()
from planing.geometry import load_hull
from planing.sea import regular_wave
from planing.dynamics.model import Model, integrate
h = load_hull("FridsmaB")
m = Model(h, 80, h.design_speed, regular_wave(0.111 * h.beam, wavelength=3 * h.length))
integrate(m, [-0.035, 0.076, 0, 0], 0.0, 0.002, 10, method="rk4")
print(time.perf_counter() - t0)
"""


@njit(cache=True)
def _eval_loop(rhs, m, y, n):
    yd = np.zeros(4)
    acc = 0.0
    for i in range(n):
        rhs(0.001 * i, y, yd, m)
        acc += yd[2]
    return acc


def _cold(cache_dir: str | None) -> float:
    env = dict(os.environ)
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = cache_dir
    out = subprocess.run([sys.executable, "-c", COLD], capture_output=True, text=True, env=env, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main(duration: float = 100.0) -> dict:
    from .dynamics.model import Model, integrate, rhs
    from .geometry import load_hull
    from .sea import regular_wave
    from .simulate import running_attitude

    res = {"case": "FridsmaB, lambda/L=3, H/B=0.111, Ns=80, dt=0.002 s, RK4", "simulated_s": duration}
    with tempfile.TemporaryDirectory() as d:
        res["cold_start_empty_cache_s"] = _cold(d)
    res["cold_start_warm_cache_s"] = _cold(None)

    h = load_hull("FridsmaB")
    m = Model(h, 80, h.design_speed, regular_wave(0.111 * h.beam, wavelength=3 * h.length))
    m.options.ramp_time = 2.0
    m.refresh_parameters()
    y0 = running_attitude(m).y
    integrate(m, y0, 0.0, 0.002, 10)  # warm
    _eval_loop(rhs, m.m, y0.copy(), 10)
    n_eval = 200_000
    t0 = time.perf_counter()
    _eval_loop(rhs, m.m, y0.copy(), n_eval)
    res["per_evaluation_us"] = (time.perf_counter() - t0) / n_eval * 1e6
    n = int(round(duration / 0.002))
    for every, key in ((1, "record_every_step"), (5, "record_every_0.01s")):
        best = float("inf")
        for _ in range(3):
            t0 = time.perf_counter()
            integrate(m, y0, 0.0, 0.002, n, method="rk4", rec_every=every)
            best = min(best, time.perf_counter() - t0)
        res[key] = {"wall_s": best, "real_time_factor": duration / best}
    return res


if __name__ == "__main__":
    import json

    print(json.dumps(main(), indent=2))
