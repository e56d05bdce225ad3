"""Benchmark of the standard case (a benchmark, not a timed test): Fridsma B, lambda/L = 3,
H/B = 0.111, Ns = 80, dt = 0.002 s, RK4, 100 s simulated.  Prints figures as JSON.

Cold start (import + JIT compile) is measured in fresh subprocesses, once with an empty numba
cache (first run on a new machine) and once with the cache filled (every later run).
"""
from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys
import tempfile
import time

import numpy as np
from numba import njit

COLD = r"""
import time; t0 = time.perf_counter()
from planing.core.geometry import load_hull
from planing.core.sea import regular_wave
from planing.core.dynamics.model import Model, integrate
h = load_hull("FridsmaB")
m = Model(h, 80, h.design_speed, regular_wave(0.111 * h.beam, wavelength=3 * h.length))
integrate(m, [-0.035, 0.076, 0, 0], 0.0, 0.002, 10, method="rk4")
print(time.perf_counter() - t0)
"""


@njit(cache=False)    # (not cached: the benchmark is not of the kernel's files, planing.KERNEL_FILES)
def _eval_loop(rhs, m, y, n):
    yd = np.zeros(y.size)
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


def main(duration: float = 100.0, dofs: int = 2, cold: bool = True) -> dict:
    """dofs 2: heave and pitch; 3: heave, roll and pitch (the same case, port and starboard half
    sections, Fridsma B's roll gyradius as its file assumes)."""
    from ..core.dynamics.eom import rhs
    from ..core.dynamics.model import Model, ModelOptions, integrate
    from ..core.geometry import load_hull
    from ..core.sea import regular_wave
    from ..core.simulate import running_attitude

    names = ("heave", "roll", "pitch") if dofs == 3 else ("heave", "pitch")
    res = {"case": f"FridsmaB, lambda/L=3, H/B=0.111, Ns=80, dt=0.002 s, RK4, DoFs {'-'.join(names)}",
           "simulated_s": duration}
    if dofs == 2 and cold:
        with tempfile.TemporaryDirectory() as d:
            res["cold_start_empty_cache_s"] = _cold(d)
        res["cold_start_warm_cache_s"] = _cold(None)

    h = load_hull("FridsmaB")
    m = Model(h, 80, h.design_speed, regular_wave(0.111 * h.beam, wavelength=3 * h.length), ModelOptions(ramp_time=2.0),
              names)
    y0 = running_attitude(m).state(m)
    integrate(m, y0, 0.0, 0.002, 10)  # warm
    _eval_loop(rhs, m.m, y0.copy(), 10)   # (ydot of any size: the loop reads the first acceleration)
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


FMU_COLD = r"""
import sys, time
t0 = time.perf_counter()
from fmpy import simulate_fmu
simulate_fmu(sys.argv[1], stop_time=0.05, output_interval=0.01)
print(time.perf_counter() - t0)
"""


def _fmu_cold(fmu: str, cache_dir: str) -> float:
    """Wall time of a fresh process unpacking the FMU, instantiating, initialising (the kernel's
    load or compile happens there) and taking five steps, with XDG_CACHE_HOME = cache_dir."""
    env = dict(os.environ, XDG_CACHE_HOME=cache_dir)
    env.pop("NUMBA_CACHE_DIR", None)
    r = subprocess.run([sys.executable, "-c", FMU_COLD, fmu], capture_output=True, text=True, env=env, timeout=900)
    if r.returncode != 0:
        raise RuntimeError(f"cold FMU run failed: {r.stderr[-500:]}")
    return float(r.stdout.strip().splitlines()[-1])


def fmu_bench(duration: float = 100.0, step: float = 0.01, cold: bool = True) -> dict:
    """The standard case through the hull FMU in the fmpy master (communication step 0.01 s)
    against the same run natively; the difference per communication step is the FMU overhead."""
    from ..fmi.cosim.master import FmpyMaster
    from ..fmi.cosim.system import system_from_dict
    from ..core.dynamics.model import Model, ModelOptions, integrate
    from ..fmi.base import wave_inputs
    from ..fmi.build import build_all
    from ..core.geometry import load_hull
    from ..core.sea import regular_wave
    from ..core.simulate import running_attitude

    h = load_hull("FridsmaB")
    w = regular_wave(0.111 * h.beam, wavelength=3 * h.length)
    res = {"case": "FridsmaB FMU in fmpy, lambda/L=3, H/B=0.111, Ns=80, dt=0.002 s, RK4", "simulated_s": duration,
           "communication_step_s": step}
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        build_all(d, only=["FridsmaB"])
        res["build_one_fmu_s"] = time.perf_counter() - t0
        params = {"ramp_time": 2.0, **wave_inputs(w.a, w.omega, w.k, w.phase, w.heading)}
        out = {}
        for rec, key in ((["hull.zG", "hull.theta", "hull.a_cg", "hull.a_bow"], "recording_4_outputs"),
                         (["hull.zG"], "recording_1_output")):
            best = None
            for _ in range(3):
                sysm = system_from_dict({"step": step, "stop_time": duration, "fmu_dir": d, "record": rec,
                                         "components": [{"name": "hull", "fmu": "FridsmaB", "parameters": params}]})
                m = FmpyMaster(sysm)
                t0 = time.perf_counter()
                m.setup()
                setup = time.perf_counter() - t0
                ds = m.run()
                m.terminate()
                if best is None or ds.attrs["wall_s"] < best[0]:
                    best = (ds.attrs["wall_s"], setup)
            out[key] = {"wall_s": best[0], "setup_s": best[1]}
        # cold start of a fresh unpack (fmpy's simulate_fmu unpacks into a new folder each time), in
        # fresh processes: with an empty compile cache (a new machine), then with the cache it wrote
        if cold:
            with tempfile.TemporaryDirectory() as cache:
                fmu = str(Path(d) / "FridsmaB.fmu")
                res["cold_start_empty_cache_s"] = _fmu_cold(fmu, cache)
                res["cold_start_fresh_unpack_cached_s"] = _fmu_cold(fmu, cache)
    model = Model(h, 80, h.design_speed, w, ModelOptions(ramp_time=2.0))
    y0 = running_attitude(model).state(model)
    n = int(round(duration / 0.002))
    every = int(round(step / 0.002))
    integrate(model, y0, 0.0, 0.002, 10)
    native = min(_timed(lambda: integrate(model, y0, 0.0, 0.002, n, rec_every=every)) for _ in range(3))
    res["native_wall_s"] = native
    steps = int(round(duration / step))
    for key, v in out.items():
        v["overhead_fraction_of_native"] = (v["wall_s"] - native) / native
        v["overhead_per_doStep_us"] = (v["wall_s"] - native) / steps * 1e6
        v["real_time_factor"] = duration / v["wall_s"]
        res[key] = v
    return res


def verify_grid_bench(workers: int | None = None, scheduler: str | None = None, duration: float = 100.0) -> dict:
    """Wall time of the full 5 x 5 verification grid of the standard case (100 s simulated per case;
    ``duration``: fewer, the steady part from a fifth of it)."""
    from .scenario import scenario_from_dict
    from .verification.verify import verify

    d = {"scenario": {"kind": "verify", "hull": "FridsmaB"},
         "sea": {"kind": "regular", "height_over_beam": 0.111, "wavelength_over_length": 3.0},
         "verify": {"duration": float(duration), "steady_after": 0.2 * float(duration)}}
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        s = verify(scenario_from_dict(d), out, workers=workers, scheduler=scheduler)
        total = time.perf_counter() - t0
    return {"case": f"5 x 5 grid (Ns 40..200, dt 0.01..0.0002 s), FridsmaB, lambda/L=3, H/B=0.111, {duration:g} s, RK4, "
                    "hull FMU in fmpy", "grid_wall_s": s["grid_wall_s"], "total_wall_s_with_build_and_analysis": total,
            "cases": s["cases"], "recommendation": s["recommendation"],
            "rmse_heave": s["tables"]["heave"], "tcs": s["tcs"], "tc_s": s["tc_s"],
            "master_overhead_s": s["master_overhead_s"],
            "tcs_ratio_finest_to_coarsest": s["tcs"][-1][-1] / s["tcs"][0][0],
            "tcs_grows_as_dt_shrinks_in_every_row": all(all(b > a for a, b in zip(r, r[1:])) for r in s["tcs"])}


def _timed(f) -> float:
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


if __name__ == "__main__":
    import json

    print(json.dumps(main(), indent=2))


def ditching_bench(ns: int = 100) -> dict:
    """The seed's Table 6.4 case (accelerated drop with 50 m/s forward speed, trim 10 deg) at Ns = ns,
    loads at every 1 ms (the prescribed motion is evaluated, not integrated), to 2.5 s (fully
    submerged at 2.6 s); and a free ditching (surge and heave integrated, pitch held) of the same
    fuselage at 50 m/s, 4 m/s sink, from 0.5 m, 1 s at dt = 0.5 ms (RK4).  Wall times after a warm-up."""
    import math
    from dataclasses import replace
    from ..core import fuselage as F
    from ..core.geometry import load_hull
    from ..core.options import ModelOptions
    hull = load_hull("Fuselage23")
    opts = ModelOptions(**F.FUSELAGE_DEFAULTS)
    presc = _table_6_4_drop()
    free = F.Motion("free", math.radians(10.0), 50.0, 4.0, 0.0, 0.5, 1.0, hold_pitch=True)
    out = {"case": "Fuselage23, seed Table 6.4", "Ns": ns}
    for key, mo, dt, rdt in (("prescribed", presc, 0.001, 0.001), ("free", free, 0.0005, 0.01)):
        model = F.ditching_model(hull, ns, opts, mo)
        F.run_ditching(model, replace(mo, duration=0.01), dt, rdt)        # warm-up (compile, caches)
        t0 = time.perf_counter()
        r = F.run_ditching(model, mo, dt, rdt)
        wall = time.perf_counter() - t0
        out[key] = {"simulated_s": mo.duration, "dt_s": dt, "record_dt_s": rdt, "records": int(r.rows.shape[0]),
                    "wall_s": round(wall, 4), "real_time_factor": round(mo.duration / wall, 2)}
    return out


def _timed_fmpy(fmus: list[str], system: dict, stop: float, warm: float):
    """Build the FMUs into a temporary folder, run the system (a cosim table without step limits)
    once to ``warm`` s (loading, compile caches), then to ``stop`` s timed: (dataset, wall s)."""
    from ..fmi.cosim.master import run_fmpy
    from ..fmi.cosim.system import system_from_dict
    from ..fmi.build import build_all
    with tempfile.TemporaryDirectory() as d:
        build_all(d, only=fmus)
        run_fmpy(system_from_dict(dict(system, stop_time=warm, fmu_dir=d)))
        t0 = time.perf_counter()
        ds = run_fmpy(system_from_dict(dict(system, stop_time=stop, fmu_dir=d)))
        return ds, time.perf_counter() - t0


def _table_6_4_drop():
    """The seed's Table 6.4 drop: 10 deg trim, 50 m/s forward, from rest 4 m above at 2 m/s^2, 2.5 s."""
    import math
    from ..core import fuselage as F
    return F.Motion("accelerated_drop_forward", math.radians(10.0), 50.0, 0.0, 2.0, 4.0, 2.5)


def ditching_fmu_bench(step: float = 0.001, stop: float = 2.5) -> dict:
    """The Table 6.4 case through the FMUs in the fmpy master: PrescribedMotion -> Fuselage23
    (prescribed, Ns = 100), communication step 1 ms, the loads recorded every step.  The FMUs are
    built first (not timed)."""
    ds, wall = _timed_fmpy(["Fuselage23", "PrescribedMotion"], {
        "step": step,
        "record": ["fuselage.F_z", "fuselage.F_x", "fuselage.M_y", "fuselage.L_wet"] +
                  [f"fuselage.segment.F[{k}]" for k in range(1, 10)],
        "components": [{"name": "drive", "fmu": "PrescribedMotion",
                        "parameters": _table_6_4_drop().prescribed.fmu_parameters()},
                       {"name": "fuselage", "fmu": "Fuselage23", "parameters": {"mode": "prescribed", "Ns": 100}}],
        "connections": [{"from": "drive", "to": "fuselage", "variables": "motion.*"}]}, stop, 10 * step)
    return {"case": "Fuselage23, seed Table 6.4, PrescribedMotion -> Fuselage23 in the fmpy master",
            "Ns": 100, "step_s": step, "simulated_s": stop, "records": int(ds.time.size), "wall_s": round(wall, 3),
            "real_time_factor": round(stop / wall, 2)}


def ditching_cosim_bench(stop: float = 10.0, step: float = 0.01) -> dict:
    """A 10 s ditching co-simulation: the JSBSim Global 5000 (Aircraft FMU, 1 kHz inside) and the
    FuselageGlobal5000 FMU (prescribed, Ns = 100) in the fmpy master, communication step 10 ms.
    The approach of scenarios/ditching_global5000.toml (50 m/s, 8 deg, a 2 deg path from 3 m, flaps
    full, idle) touches down and stays on the water for the 10 s.  The FMUs are built and loaded first
    (not timed)."""
    import math
    ds, wall = _timed_fmpy(["Aircraft", "FuselageGlobal5000"], {
        "step": step, "record": ["aircraft.motion.zG", "aircraft.load_factor", "fuselage.F_z", "fuselage.L_wet"],
        "components": [{"name": "aircraft", "fmu": "Aircraft",
                        "parameters": {"altitude0": 3.0, "airspeed0": 50.0, "gamma0": math.radians(-2.0),
                                       "theta0": math.radians(8.0), "theta_hold": math.radians(8.0), "flaps": 1.0,
                                       "throttle": 0.0}},
                       {"name": "fuselage", "fmu": "FuselageGlobal5000", "parameters": {"mode": "prescribed", "Ns": 100}}],
        "connections": [{"from": "aircraft", "to": "fuselage", "variables": "motion.*"},
                        {"from": "fuselage", "to": "aircraft", "variables": "interface.*"}]}, stop, 0.1)
    return {"case": "JSBSim global5000 <-> FuselageGlobal5000 in the fmpy master", "simulated_s": stop, "step_s": step,
            "wall_s": round(wall, 3), "real_time_factor": round(stop / wall, 2),
            "peak_F_z_N": float(ds["fuselage.F_z"].values.max()),
            "max_wetted_length_m": float(ds["fuselage.L_wet"].values.max())}


STARTUP = {"import numpy": ["-c", "import numpy"],
           "planing --help": ["-m", "planing.app.cli", "--help"],
           "planing run --help": ["-m", "planing.app.cli", "run", "--help"],
           "planing run of a missing scenario": ["-m", "planing.app.cli", "run", "missing-scenario.toml"],
           "planing run of a scenario with an unknown key": ["-m", "planing.app.cli", "run", "{bad}"]}


def startup_bench(repeats: int = 5) -> dict:
    """A command's start as a user feels it: the wall time of a fresh process answering --help, a
    missing scenario and an unknown key, beside `python -c "import numpy"` measured in the same
    run (the median of ``repeats``, interleaved so that a machine's load falls on all alike).  The
    aim (issue 38): each at most 5x the import of numpy."""
    with tempfile.TemporaryDirectory() as d:
        bad = Path(d) / "bad.toml"
        bad.write_text('[scenario]\nkind = "regular"\nhull = "FridsmaB"\nbogus = 1\n')
        times: dict[str, list[float]] = {k: [] for k in STARTUP}
        for _ in range(repeats):
            for name, argv in STARTUP.items():
                t0 = time.perf_counter()
                subprocess.run([sys.executable, *[a.replace("{bad}", str(bad)) for a in argv]], cwd=d,
                               capture_output=True, timeout=120)
                times[name].append(time.perf_counter() - t0)
    med = {k: float(np.median(v)) for k, v in times.items()}
    base = med["import numpy"]
    return {"repeats": repeats, "median_wall_s": med,
            "over_import_numpy": {k: v / base for k, v in med.items() if k != "import numpy"}}


def sea_bench(components=(10, 50, 200), duration: float = 20.0, repeats: int = 3) -> dict:
    """The standard case's cost in irregular seas (issue 40): Fridsma B, Ns 80, RK4, dt 2 ms, its
    regular wave beside Pierson-Moskowitz seas of N components (H1/3 = 0.111 B, a sea of the same
    height), measured side by side in one process, best of ``repeats``, alternating so that the
    machine's load falls on all alike.  Prints each RTF, the cost relative to the regular wave, and
    the wave sum's cost per component and station (its excess over the regular wave, per
    right-hand-side evaluation: 4 per RK4 step)."""
    from ..core.dynamics.model import Model, ModelOptions, integrate
    from ..core.geometry import load_hull
    from ..core.sea import regular_wave, spectrum_components
    from ..core.simulate import running_attitude

    h = load_hull("FridsmaB")
    ns, dt = 80, 0.002
    seas = {"regular": regular_wave(0.111 * h.beam, wavelength=3 * h.length)}
    for n in components:
        seas[f"pierson_moskowitz N={n}"] = spectrum_components("pierson_moskowitz", 0.111 * h.beam, n=n, seed=1)
    models = {k: Model(h, ns, h.design_speed, w, ModelOptions(ramp_time=2.0)) for k, w in seas.items()}
    y0 = running_attitude(models["regular"]).state(models["regular"])
    steps = int(round(duration / dt))
    for m in models.values():
        integrate(m, y0, 0.0, dt, 10, method="rk4")        # (compiled and warm)
    best = {k: float("inf") for k in models}
    for _ in range(repeats):
        for k, m in models.items():
            t0 = time.perf_counter()
            integrate(m, y0, 0.0, dt, steps, method="rk4", rec_every=5)
            best[k] = min(best[k], time.perf_counter() - t0)
    evals = 4 * steps
    out = {"case": f"FridsmaB, Ns={ns}, dt={dt} s, RK4, {duration:g} s simulated, H1/3 = 0.111 B", "seas": {}}
    for k, wall in best.items():
        n = len(seas[k].a)
        row = {"components": n, "wall_s": wall, "real_time_factor": duration / wall,
               "cost_over_regular": wall / best["regular"]}
        if n > 1:
            row["ns_per_component_and_station"] = (wall - best["regular"]) / evals / ((n - 1) * ns) * 1e9
        out["seas"][k] = row
    return out
