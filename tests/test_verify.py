"""The verification master: grid, RMSE against the finest pair, Tcs, Pareto front,
recommendation, diverged runs marked, resumption."""
import json
import math
import re
import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import run_cli
from planing.app.verification.verify import Grid, analyse, case_key, pareto_front

ROOT = Path(__file__).resolve().parents[1]


def test_pareto_front():
    pts = [(1.0, 5.0), (2.0, 3.0), (2.5, 4.0), (4.0, 1.0), (5.0, 1.0), (3.0, 3.0)]
    assert pareto_front(pts) == [0, 1, 3]


def _fake(ns, dt, wall, status="ok", noise=0.0):
    t = np.arange(0, 10.0, 0.01)
    z = 0.01 * np.sin(3 * t) + noise * np.cos(7 * t)
    return {"time": t, "zG": z, "theta": 0.02 * np.sin(3 * t + 1) + noise, "a_cg": 3 * np.sin(3 * t) + noise,
            "a_bow": 5 * np.sin(3 * t) + noise, "tc_s": wall, "status": status,
            "steps_taken": np.round(t / dt), "message": "" if status == "ok" else "t = 3 s: water over the deck"}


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
    # the deterministic cost: steps x RK4's 4 evaluations + one per record, x Ns
    assert ds.cost.sel(Ns=40, dt=0.002).item() == (round(9.99 / 0.002) * 4 + 1000) * 40
    assert s["recommended_by"].startswith("the deterministic cost")


def test_the_recommendation_does_not_follow_the_machines_noise():
    """Two runs of one grid whose measured Tc differ as a loaded machine's do (each case's Tc times a
    random factor of 0.5-2, Ns 120 measured cheaper than Ns 40, as seen): the same Pareto front and
    recommendation, chosen by the deterministic cost; without step counts the measured Tc chooses."""
    grid = Grid([40, 80, 120], [0.01, 0.005, 0.002], "rk4")
    noise = {40: 3e-4, 80: 1e-4, 120: 3e-5}
    base = {case_key(n, d, "rk4"): _fake(n, d, n / d * 1e-5, noise=noise[n] * d / 0.002) for n in grid.ns
            for d in grid.dt}
    picks = set()
    for seed in range(5):
        rng = np.random.default_rng(seed)
        res = {k: dict(r, tc_s=r["tc_s"] * rng.uniform(0.5, 2.0)) for k, r in base.items()}
        res[case_key(120, 0.01, "rk4")]["tc_s"] = 0.1 * res[case_key(40, 0.01, "rk4")]["tc_s"]
        _, s = analyse(res, grid, H=0.02, lam=3.0, t_steady=2.0, target_rmse=3e-3)
        picks.add((s["recommendation"]["Ns"], s["recommendation"]["dt_s"], tuple((p["Ns"], p["dt_s"])
                                                                            for p in s["pareto"]["heave"])))
    assert len(picks) == 1, picks
    no_steps = {k: {kk: vv for kk, vv in r.items() if kk != "steps_taken"} for k, r in base.items()}
    _, s = analyse(no_steps, grid, H=0.02, lam=3.0, t_steady=2.0, target_rmse=3e-3)
    assert s["recommended_by"].startswith("the measured Tc")


def test_verify_cli_end_to_end_and_resume(tmp_path):
    f = tmp_path / "v.toml"
    f.write_text('[scenario]\nkind = "verify"\nhull = "FridsmaB"\n[sea]\nkind = "regular"\nheight_over_beam = 0.111\n'
                 'wavelength_over_length = 3.0\n[verify]\nns = [40, 80]\ndt = [0.01, 0.002]\nduration = 6.0\n'
                 'steady_after = 3.0\nintegrators = ["pce", "rk4"]\nintegrator_ns = 40\nmerson_tolerance = 0.01\n')
    out = tmp_path / "out"
    # a garbage file where the body FMU is kept (a partial write of an earlier run): built again
    from planing.fmi.build import body_fmu_path
    fmu = body_fmu_path(ROOT / "models" / "FridsmaB.toml", out / "fmus")
    fmu.parent.mkdir(parents=True)
    fmu.write_text("not an FMU")
    (out / ".planing-output").write_text("")
    cmd = ["verify", str(f), "-o", str(out), "--workers", "2"]     # (in this process: tests/test_readme.py's path)
    p = run_cli(cmd, tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "building FridsmaB.fmu again" in p.stderr and zipfile.is_zipfile(fmu)
    s = json.loads((out / "summary.json").read_text())
    assert s["reference"] == {"Ns": 80, "dt_s": 0.002, "integrator": "rk4"}
    h = np.array(s["tables"]["heave"], dtype=float)
    assert h[1, 1] == 0.0 and np.all(h[np.isfinite(h)] >= 0)
    # the coarse step is the least accurate at either Ns (seed Table 3.3 shape)
    assert h[0, 0] > h[0, 1] and h[1, 0] > 0
    assert s["recommendation"] is not None and s["pareto"]["heave"]
    # Tc is the FMU's own CPU time marching its model; the doStep calls' CPU and wall time and the
    # master's own are beside it
    assert s["tc_measures"] == "the body FMU's own CPU time computing its model (model_cpu_time)"
    tc, over = np.array(s["tc_s"]), np.array(s["master_overhead_s"])
    assert np.all(tc > 0) and np.all(over > 0)
    assert np.all(tc <= np.array(s["doStep_cpu_s"]) + 1e-3)      # within the doStep calls' CPU time
    assert np.all(np.array(s["doStep_cpu_s"]) <= np.array(s["doStep_wall_s"]) + 0.01)     # and their wall time
    assert np.allclose(np.array(s["tcs"]), tc / tc.min())
    assert set(s["integrators"]) == {"pce", "rk4"} and s["integrators"]["pce"]["0.01"] > s["integrators"]["rk4"]["0.01"]
    m = s["merson_variable_step"]
    assert m["status"] == "ok" and m["steps_taken"] >= m["fixed_steps_equivalent"]
    for name in ("verification.nc", "table_heave.csv", "table_a_bow.csv", "error_pareto_heave.png", "integrators.png"):
        assert (out / name).exists(), name
    # run again: every case is stored, nothing is recomputed
    stamps = {q.name: q.stat().st_mtime_ns for q in (out / "cases").glob("*.npz")}
    p = run_cli(cmd, tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert {q.name: q.stat().st_mtime_ns for q in (out / "cases").glob("*.npz")} == stamps


def test_a_body_fmu_is_keyed_by_its_file_content_not_its_name(tmp_path):
    """An edited body file that keeps a shipped body's name (deadrise 30 in a copy of FridsmaB.toml)
    gets an FMU of its own; the same bytes elsewhere, the same key; a stem that cannot be a model
    identifier is refused naming the file."""
    from planing.core.checks import DefinitionError
    from planing.fmi.build import body_fmu_path
    shipped = ROOT / "models" / "FridsmaB.toml"
    copy = tmp_path / "FridsmaB.toml"
    copy.write_bytes(shipped.read_bytes())
    assert body_fmu_path(copy, tmp_path / "s") == body_fmu_path(shipped, tmp_path / "s")
    copy.write_text(re.sub(r"deadrise_deg = [0-9.]+", "deadrise_deg = 30.0", shipped.read_text()))
    assert body_fmu_path(copy, tmp_path / "s") != body_fmu_path(shipped, tmp_path / "s")
    assert body_fmu_path(copy, tmp_path / "s").name == "FridsmaB.fmu"
    bad = tmp_path / "my-hull.toml"
    bad.write_bytes(shipped.read_bytes())
    with pytest.raises(DefinitionError, match="body file = .*my-hull.toml.*named like a Python identifier"):
        body_fmu_path(bad, tmp_path / "s")


def test_case_keys_are_exact():
    """Distinct inputs never share a case: 1.0001e-3 and 1.0002e-3 s are two cases (a key rounded to
    6 decimals made them one, and the grid's RMSE between them 0)."""
    assert case_key(40, 0.0010001, "rk4") != case_key(40, 0.0010002, "rk4")
    assert case_key(40, 0.002, "rk4") == case_key(40, 2e-3, "rk4")
    assert case_key(40, 0.01, "rkm", 1e-9) != case_key(40, 0.01, "rkm", 1.1e-9)
