"""Sweeps: parallel, resumable, on a local pool and on a Dask cluster."""
import os
from pathlib import Path

import numpy as np
import pytest

from planing.app.verification.cases import native_case
from planing.app.verification.sweep import case_path, load_case, run_sweep, save_case

ROOT = Path(__file__).resolve().parents[1]


def _cases(n=3, duration=3.0):
    sc = str(ROOT / "scenarios" / "irregular_run1_zarnick10.toml")
    return {f"seed{s}": {"scenario": sc, "seed": s, "duration": duration, "record_dt": 0.01} for s in range(1, n + 1)}


def test_atomic_save_and_corruption_detection(tmp_path):
    p = tmp_path / "c.npz"
    save_case(p, {"x": np.arange(3.0), "status": "ok"})
    assert load_case(p)["status"] == "ok"
    assert not [f for f in tmp_path.iterdir() if f.suffix == ".tmp"]
    p.write_bytes(p.read_bytes()[:40])                     # a partial file
    assert load_case(p) is None
    assert load_case(tmp_path / "missing.npz") is None


def test_interrupted_sweep_resumes_and_reruns_only_broken_cases(tmp_path):
    cases = _cases()
    first = run_sweep(native_case, cases, tmp_path, workers=2, progress=False)
    mtimes = {k: case_path(tmp_path, k).stat().st_mtime_ns for k in cases}
    os.remove(case_path(tmp_path, "seed1"))                 # interrupted before this case finished
    p2 = case_path(tmp_path, "seed2")
    p2.write_bytes(p2.read_bytes()[:100])                   # a corrupt (half-written) file
    again = run_sweep(native_case, cases, tmp_path, workers=2, progress=False)
    assert case_path(tmp_path, "seed3").stat().st_mtime_ns == mtimes["seed3"]      # not recomputed
    assert case_path(tmp_path, "seed2").stat().st_mtime_ns != mtimes["seed2"]
    for k in cases:   # deterministic: the reruns give the same records (to round-off: see below)
        assert np.max(np.abs(first[k]["zG"] - again[k]["zG"])) < 1e-12
    assert not np.array_equal(first["seed1"]["zG"], first["seed2"]["zG"])   # seeds differ


def test_dask_local_cluster_gives_the_local_results(tmp_path):
    distributed = pytest.importorskip("distributed")
    cases = _cases(2, 2.0)
    local = run_sweep(native_case, cases, tmp_path / "local", workers=1, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        remote = run_sweep(native_case, cases, tmp_path / "dask", scheduler=cl.scheduler_address, progress=False)
    for k in cases:
        # the same records to round-off: the kernel's fast-math vectorised sums peel a number of
        # iterations that depends on the arrays' alignment, which differs between processes, so two
        # processes can differ in the last bits (seen once in CI); 1e-12 m is far below any physics
        assert np.max(np.abs(local[k]["zG"] - remote[k]["zG"])) < 1e-12
        assert remote[k]["status"] == "ok"


def test_a_changed_case_is_rerun(tmp_path):
    cases = _cases(1, 1.0)
    run_sweep(native_case, cases, tmp_path, workers=1, progress=False)
    t = case_path(tmp_path, "seed1").stat().st_mtime_ns
    run_sweep(native_case, cases, tmp_path, workers=1, progress=False)
    assert case_path(tmp_path, "seed1").stat().st_mtime_ns == t          # same case: reused
    cases["seed1"]["duration"] = 1.5
    r = run_sweep(native_case, cases, tmp_path, workers=1, progress=False)
    assert case_path(tmp_path, "seed1").stat().st_mtime_ns != t          # changed: recomputed
    assert r["seed1"]["time"][-1] == pytest.approx(1.5)


def _own_scenario(folder: Path) -> Path:
    """A copy of the short irregular scenario whose hull is a body file beside it (a relative path
    that only the client's folder resolves): the files a case names that a worker elsewhere lacks."""
    (folder / "bodies").mkdir(parents=True)
    (folder / "bodies" / "Mine.toml").write_bytes((ROOT / "models" / "IrregularRun1.toml").read_bytes())
    text = (ROOT / "scenarios" / "irregular_run1_zarnick10.toml").read_text()
    (folder / "mine.toml").write_text(text.replace('hull = "IrregularRun1"', 'hull = "bodies/Mine.toml"'))
    return folder / "mine.toml"


def test_a_case_whose_body_file_changed_is_rerun(tmp_path):
    """The fingerprint holds the text of every file a case names: the scenario and the body file."""
    sc = _own_scenario(tmp_path / "client")
    body = sc.parent / "bodies" / "Mine.toml"
    cases = {"seed1": {"scenario": str(sc), "hull_file": str(body), "seed": 1, "duration": 1.0, "record_dt": 0.01}}
    first = run_sweep(native_case, cases, tmp_path / "store", workers=1, progress=False)
    t = case_path(tmp_path / "store", "seed1").stat().st_mtime_ns
    text = body.read_text()
    body.write_text(text.replace("lcg = 0.411480", "lcg = 0.420000"))    # (the CG 8.5 mm forward)
    assert body.read_text() != text
    again = run_sweep(native_case, cases, tmp_path / "store", workers=1, progress=False)
    assert case_path(tmp_path / "store", "seed1").stat().st_mtime_ns != t
    assert not np.array_equal(first["seed1"]["zG"], again["seed1"]["zG"])


def test_a_dask_worker_runs_the_scenario_and_body_file_the_client_ships(tmp_path, monkeypatch):
    """Seeds of an irregular run on a Dask cluster whose scenario and body file (a relative path in
    the scenario) exist only in the client's folder, removed right after the shipping: the workers
    run their own copies by content and return the local pool's records."""
    import shutil
    distributed = pytest.importorskip("distributed")
    import planing.app.verification.sweep as sw
    sc = _own_scenario(tmp_path / "client")
    body = sc.parent / "bodies" / "Mine.toml"
    cases = {f"seed{s}": {"scenario": str(sc), "hull_file": str(body), "seed": s, "duration": 1.0, "record_dt": 0.01}
             for s in (1, 2)}
    local = run_sweep(native_case, cases, tmp_path / "local", workers=1, progress=False)
    real = sw.ship_files
    shipped_names = []

    def ship_then_remove(client, todo):
        out = real(client, todo)
        shipped_names.extend(sorted(out["seed1"]))
        shutil.rmtree(sc.parent)
        return out
    monkeypatch.setattr(sw, "ship_files", ship_then_remove)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  local_directory=str(tmp_path / "dask-scratch")) as cl:
        remote = run_sweep(native_case, cases, tmp_path / "dask", scheduler=cl.scheduler_address, progress=False)
    assert shipped_names == ["hull_file", "scenario"]
    assert not sc.parent.exists()
    for k in cases:
        assert remote[k]["status"] == "ok", remote[k]["message"]
        assert np.max(np.abs(local[k]["zG"] - remote[k]["zG"])) < 1e-12


def test_a_case_file_edited_by_hand_is_rerun(tmp_path):
    """The stored checksum covers the content: a well-formed file with other numbers is not trusted."""
    p = tmp_path / "c.npz"
    save_case(p, {"x": np.arange(3.0), "status": "ok"}, "fp")
    with np.load(p) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["x"] = arrays["x"] + 1.0                          # edited, marker and fingerprint kept
    np.savez(p, **arrays)
    assert load_case(p, "fp") is None
    save_case(p, {"x": np.arange(3.0), "status": "ok"}, "fp")
    assert load_case(p, "fp")["status"] == "ok"


def test_pool_workers_exit_when_their_master_is_killed(tmp_path):
    """A killed master leaves no worker behind (each waits on its master's process sentinel)."""
    import select
    import signal
    import subprocess
    import sys
    tests = Path(__file__).resolve().parent
    fifo = tmp_path / "pids"
    os.mkfifo(fifo)
    fd = os.open(fifo, os.O_RDWR)          # read end that never sees EOF; the workers write their pids
    master = subprocess.Popen([sys.executable, "-c", (
        f"import sys; sys.path.insert(0, {str(tests)!r})\n"
        "from sweep_cases import hang_case\n"
        "from planing.app.verification.sweep import run_sweep\n"
        f"run_sweep(hang_case, {{f'c{{i}}': {{'fifo': {str(fifo)!r}, 'i': i}} for i in range(6)}},\n"
        f"          {str(tmp_path / 'store')!r}, workers=2, progress=False)\n")])
    text = ""
    while text.count("\n") < 2:
        ready, _, _ = select.select([fd], [], [], 120.0)
        assert ready, "the workers did not start"
        text += os.read(fd, 4096).decode()
    os.close(fd)
    pids = [int(x) for x in text.split()]
    master.send_signal(signal.SIGKILL)
    master.wait()
    for pid in pids:
        fd = os.pidfd_open(pid)
        try:
            ready, _, _ = select.select([fd], [], [], 20.0)      # readable when the process has exited
        finally:
            os.close(fd)
        assert ready, f"worker {pid} still runs after its master was killed"


def test_an_unreachable_scheduler_is_reported_quickly(tmp_path, monkeypatch):
    """Refused after the sweep's scheduler time-out (here shortened from its SCHEDULER_TIMEOUT_S to
    0.5 s: the wait proves nothing more at 5 s), with the address and the reason."""
    from planing.core.checks import DefinitionError
    from planing.app.verification import sweep
    pytest.importorskip("distributed")
    import time
    timeout = 0.5
    monkeypatch.setattr(sweep, "SCHEDULER_TIMEOUT_S", timeout)
    t0 = time.monotonic()
    with pytest.raises(DefinitionError, match=r"--scheduler 'tcp://127.0.0.1:1': no Dask scheduler answered"):
        run_sweep(native_case, _cases(1, 1.0), tmp_path, scheduler="tcp://127.0.0.1:1", progress=False)
    assert time.monotonic() - t0 < timeout + 5.0


@pytest.mark.parametrize("workers", [1, 2])
def test_a_ctrl_c_stores_no_interrupted_case_and_says_how_to_resume(tmp_path, workers):
    """A case interrupted (KeyboardInterrupt in the case, as a Ctrl-C to the process group raises it)
    is never stored; the sweep stops with what is stored and how to resume; the resume runs only the
    missing cases, to the right values."""
    from planing.app.verification.sweep import SweepInterrupted, case_path, run_sweep
    from sweep_cases import square_case
    cases = {f"n{n}": {"n": n, "interrupt_at": 2} for n in range(4)}
    with pytest.raises(SweepInterrupted, match=r"cases are stored in .*run the same command again to resume"):
        run_sweep(square_case, cases, tmp_path, workers=workers, progress=False)
    assert not case_path(tmp_path, "n2").exists()
    again = {k: dict(p, interrupt_at=None) for k, p in cases.items()}
    out = run_sweep(square_case, again, tmp_path, workers=workers, progress=False)
    assert [float(out[f"n{n}"]["x"]) for n in range(4)] == [0.0, 1.0, 4.0, 9.0]


def test_a_worker_killed_mid_sweep_keeps_the_rest_and_says_so(tmp_path):
    from planing.app.verification.sweep import SweepWorkerDied, run_sweep
    from sweep_cases import square_case
    cases = {f"n{n}": {"n": n, "die_at": 3} for n in range(4)}
    with pytest.raises(SweepWorkerDied, match="a worker process died while running a case"):
        run_sweep(square_case, cases, tmp_path, workers=2, progress=False)
    out = run_sweep(square_case, {k: dict(p, die_at=None) for k, p in cases.items()}, tmp_path, workers=2,
                    progress=False)
    assert float(out["n3"]["x"]) == 9.0


def _never(p):
    raise AssertionError("a refused store runs no case")


def test_a_case_store_that_is_a_file_or_a_case_file_that_is_a_folder_is_refused(tmp_path):
    """Refused naming the path, before any case runs, and nothing is removed."""
    from planing.core.checks import DefinitionError
    store = tmp_path / "cases"
    store.write_text("a user's file")
    with pytest.raises(DefinitionError, match=r"case store .*cases': must be a folder \(it is a file"):
        run_sweep(_never, {"a": {}}, store, progress=False)
    assert store.read_text() == "a user's file"
    store = tmp_path / "store"
    case_path(store, "a").mkdir(parents=True)
    with pytest.raises(DefinitionError, match=r"case file .*a.npz': must be a file \(it is a folder"):
        run_sweep(_never, {"a": {}}, store, progress=False)
    assert case_path(store, "a").is_dir()


def test_on_a_dask_cluster_only_the_client_writes_the_store(tmp_path, monkeypatch):
    """Dask workers started in an empty folder of their own return their results; the client stores
    every case (its save_case, counted in this process, is called once per case) and the workers'
    folder stays empty; the stored results load as the local pool's."""
    distributed = pytest.importorskip("distributed")
    import planing.app.verification.sweep as sw
    cases = _cases(2, 1.0)
    local = run_sweep(native_case, cases, tmp_path / "local", workers=1, progress=False)
    saved = []
    real = sw.save_case
    monkeypatch.setattr(sw, "save_case", lambda path, result, fp=None: (saved.append(Path(path).name),
                                                                         real(path, result, fp))[1])
    where = tmp_path / "workers"
    where.mkdir()
    monkeypatch.chdir(where)        # (the worker processes start here)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  local_directory=str(tmp_path / "dask-scratch")) as cl:
        remote = run_sweep(native_case, cases, tmp_path / "dask", scheduler=cl.scheduler_address, progress=False)
    assert sorted(saved) == sorted(case_path(tmp_path / "dask", k).name for k in cases)
    assert list(where.iterdir()) == []
    for k in cases:
        assert np.max(np.abs(local[k]["zG"] - remote[k]["zG"])) < 1e-12


def test_a_dask_worker_that_dies_costs_only_its_case_which_runs_again(tmp_path):
    """A worker killed mid-case (os._exit): Dask runs the case again on a worker that lives (its
    nanny restarts the dead one), the sweep completes with every result, and the case did die once."""
    distributed = pytest.importorskip("distributed")
    from sweep_cases import die_once_case
    marker = tmp_path / "died"
    cases = {f"n{n}": {"n": n, "die_at": 2, "marker": str(marker)} for n in range(4)}
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  local_directory=str(tmp_path / "dask-scratch")) as cl:
        out = run_sweep(die_once_case, cases, tmp_path / "store", scheduler=cl.scheduler_address, progress=False)
    assert marker.exists()                                   # (a worker did die running n2)
    assert {k: float(r["x"]) for k, r in out.items()} == {f"n{n}": float(n * n) for n in range(4)}
    assert all(load_case(case_path(tmp_path / "store", k)) is not None for k in cases)


def test_a_dask_worker_runs_the_fmu_the_client_ships(tmp_path, monkeypatch):
    """Verification cases on a Dask cluster whose FMU exists only where the client reads it: the
    client ships its bytes (once, by content) and the workers run their own copy; the client's
    folder, removed right after the shipping, is not needed again (a worker falling back to it
    would have rebuilt it there); the results equal the local pool's."""
    import shutil
    distributed = pytest.importorskip("distributed")
    import planing.app.verification.sweep as sw
    from planing.fmi.build import body_fmu
    from planing.app.scenario import load_scenario
    from planing.app.verification.verify import fmu_case, plan
    root = Path(__file__).resolve().parents[1]
    sc = load_scenario(root / "scenarios" / "verify_fridsma_b_regular.toml")
    pl = plan(sc, tmp_path / "fmus")
    fmu = body_fmu(sc.hull.source_file, tmp_path / "fmus")
    own = tmp_path / "client_only"
    own.mkdir()
    shutil.copy2(fmu, own / fmu.name)
    cases = {k: dict(p, duration=0.3, fmu_dir=str(own)) for k, p in list(pl.cases.items())[:2]}
    local = run_sweep(fmu_case, cases, tmp_path / "local", workers=1, progress=False)
    real = sw.ship_files

    def ship_then_remove(client, todo):
        out = real(client, todo)
        shutil.rmtree(own)
        return out
    monkeypatch.setattr(sw, "ship_files", ship_then_remove)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  local_directory=str(tmp_path / "dask-scratch")) as cl:
        remote = run_sweep(fmu_case, cases, tmp_path / "dask", scheduler=cl.scheduler_address, progress=False)
    assert not own.exists()
    for k in cases:
        assert remote[k]["status"] == "ok", remote[k]["message"]
        assert np.max(np.abs(local[k]["zG"] - remote[k]["zG"])) < 1e-12


@pytest.mark.parametrize("sha, name, data, field", [
    ("0" * 64, "x.fmu", b"abc", "bytes that match their sha-256"),
    ("../../etc", "x.fmu", b"abc", "a sha-256 in hexadecimal"),
    (None, "../x.fmu", b"abc", "a bare file name"),
    (None, "..", b"abc", "a bare file name"),
])
def test_a_shipped_file_is_refused_unless_its_name_is_bare_and_its_bytes_match(sha, name, data, field):
    import hashlib
    from planing.core.checks import DefinitionError
    from planing.app.verification.sweep import shipped_file
    with pytest.raises(DefinitionError, match=field):
        shipped_file(sha or hashlib.sha256(data).hexdigest(), name, data)
