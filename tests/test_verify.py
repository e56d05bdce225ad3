"""The verification master: grid, RMSE against the finest pair, Tcs, Pareto front,
recommendation, diverged runs marked, resumption."""
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from planing.verification.verify import Grid, analyse, case_key, pareto_front

ROOT = Path(__file__).resolve().parents[1]


def test_pareto_front():
    pts = [(1.0, 5.0), (2.0, 3.0), (2.5, 4.0), (4.0, 1.0), (5.0, 1.0), (3.0, 3.0)]
    assert pareto_front(pts) == [0, 1, 3]


def _fake(ns, dt, wall, status="ok", noise=0.0):
    t = np.arange(0, 10.0, 0.01)
    z = 0.01 * np.sin(3 * t) + noise * np.cos(7 * t)
    return {"time": t, "zG": z, "theta": 0.02 * np.sin(3 * t + 1) + noise, "a_cg": 3 * np.sin(3 * t) + noise,
            "a_bow": 5 * np.sin(3 * t) + noise, "wall_s": wall, "status": status,
            "message": "" if status == "ok" else "t = 3 s: water over the deck"}


def test_analyse_marks_diverged_runs_and_recommends():
    grid = Grid([40, 80], [0.01, 0.002], "rk4")
    res = {case_key(40, 0.01, "rk4"): _fake(40, 0.01, 1.0, noise=1e-3),
           case_key(40, 0.002, "rk4"): _fake(40, 0.002, 5.0, noise=1e-5),
           case_key(80, 0.01, "rk4"): _fake(80, 0.01, 1.1, status="diverged"),
           case_key(80, 0.002, "rk4"): _fake(80, 0.002, 5.5)}
    ds, s = analyse(res, grid, H=0.02, lam=3.0, t_steady=2.0, target_rmse=1e-2)
    assert ds.diverged.sel(Ns=80, dt=0.01).item() == 1
    assert math.isnan(ds.rmse_heave.sel(Ns=80, dt=0.01).item())          # marked, not dropped
    assert s["diverged"][0]["message"].startswith("t = 3 s")
    assert ds.rmse_heave.sel(Ns=80, dt=0.002).item() == 0.0               # the reference
    assert ds.tcs.min().item() == 1.0
    # RMSE of heave / H: noise 1e-3 m cos(7t) over H = 0.02 m -> 0.05 / sqrt(2)
    assert ds.rmse_heave.sel(Ns=40, dt=0.01).item() == pytest.approx(1e-3 / 0.02 / math.sqrt(2), rel=0.02)
    rec = s["recommendation"]
    assert (rec["Ns"], rec["dt_s"]) == (40, 0.002) and rec["meets_target"]


def test_verify_cli_end_to_end_and_resume(tmp_path):
    f = tmp_path / "v.toml"
    f.write_text('[scenario]\nkind = "verify"\nhull = "FridsmaB"\n[sea]\nkind = "regular"\nheight_over_beam = 0.111\n'
                 'wavelength_over_length = 3.0\n[verify]\nns = [40, 80]\ndt = [0.01, 0.002]\nduration = 6.0\n'
                 'steady_after = 3.0\nintegrators = ["pce", "rk4"]\nintegrator_ns = 40\nmerson_tolerance = 0.01\n')
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "planing.cli", "verify", str(f), "-o", str(out), "--workers", "2"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    s = json.loads((out / "summary.json").read_text())
    assert s["reference"] == {"Ns": 80, "dt_s": 0.002, "integrator": "rk4"}
    h = np.array(s["tables"]["heave"], dtype=float)
    assert h[1, 1] == 0.0 and np.all(h[np.isfinite(h)] >= 0)
    # the coarse step is the least accurate at either Ns (seed Table 3.3 shape)
    assert h[0, 0] > h[0, 1] and h[1, 0] > 0
    assert s["recommendation"] is not None and s["pareto"]["heave"]
    # Tc is the time inside the hull's doStep calls; the master's own time is reported beside it
    assert s["tc_measures"] == "doStep wall time of the body FMU"
    tc, over = np.array(s["tc_s"]), np.array(s["master_overhead_s"])
    assert np.all(tc > 0) and np.all(over > 0)
    assert np.allclose(np.array(s["tcs"]), tc / tc.min())
    assert set(s["integrators"]) == {"pce", "rk4"} and s["integrators"]["pce"]["0.01"] > s["integrators"]["rk4"]["0.01"]
    m = s["merson_variable_step"]
    assert m["status"] == "ok" and m["steps_taken"] >= m["fixed_steps_equivalent"]
    for name in ("verification.nc", "table_heave.csv", "table_a_bow.csv", "error_pareto_heave.png", "integrators.png"):
        assert (out / name).exists(), name
    # run again: every case is stored, nothing is recomputed
    stamps = {q.name: q.stat().st_mtime_ns for q in (out / "cases").glob("*.npz")}
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    assert {q.name: q.stat().st_mtime_ns for q in (out / "cases").glob("*.npz")} == stamps


def test_case_keys_are_exact():
    """Distinct inputs never share a case: 1.0001e-3 and 1.0002e-3 s are two cases (a key rounded to
    6 decimals made them one, and the grid's RMSE between them 0)."""
    assert case_key(40, 0.0010001, "rk4") != case_key(40, 0.0010002, "rk4")
    assert case_key(40, 0.002, "rk4") == case_key(40, 2e-3, "rk4")
    assert case_key(40, 0.01, "rkm", 1e-9) != case_key(40, 0.01, "rkm", 1.1e-9)
