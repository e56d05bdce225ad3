"""Sweeps that scale out and resume.

A sweep is a mapping of case keys to case parameters and a top-level (picklable) function
``fn(params) -> dict[str, array-like | float | str]``.  Each finished case is stored as its own
file ``store/<key>.npz``, written atomically (a temporary file in the same directory, then
``os.replace``), with a completion marker and the fingerprint of what it was computed from; an
interrupted sweep resumes by loading the cases whose files are complete and current and
computing the rest; a corrupt or partial file is detected (it does not load, or lacks the
marker) and rerun, and so is a case whose parameters or scenario file changed, or whose
content no longer matches the checksum stored with it (a file edited by hand).

Cases run on a local process pool by default (processes: every FMU call holds the GIL) or on a
Dask cluster when a scheduler address is given (``tcp://host:port``; ``dask.distributed``).
Local pool workers (the client's machine and folders) write the case files themselves, so what
finished is kept even if the master dies; they exit when their master dies (they watch its
process sentinel).  A Dask worker, which may stand on another machine, returns each result to
the client, which stores it: nothing is written where a worker stands (its working directory and
file system are its own).  Every file of the client a case names (its FMU, its scenario file,
its body file: :data:`FILE_PARAMS`) is shipped to the workers by its content, once per file
(:func:`ship_files`), and the worker runs its own copy.  The backend of a sweep that does not
name one is the one set by :func:`using` (the command line's ``--scheduler`` and ``--workers``).
"""
from __future__ import annotations

import contextlib
import contextvars
import hashlib
import json
import multiprocessing as mp
import os
import sys
import tempfile
import threading
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from multiprocessing.connection import wait
from pathlib import Path

import numpy as np
from tqdm import tqdm

from ...core.checks import DefinitionError, read_input_bytes, require

MARKER = "__complete__"
FINGERPRINT = "__fingerprint__"
CHECKSUM = "__checksum__"
RESERVED = (MARKER, FINGERPRINT, CHECKSUM)
SCHEDULER_TIMEOUT_S = 10.0  # a Dask scheduler that does not answer (or has no worker) within this is reported
# the case parameters that name a file of the client's (a path): hashed into the case's fingerprint and
# shipped to Dask workers by content ("fmu_dir" with "fmu" names the FMU <fmu_dir>/<fmu>.fmu, shipped too)
FILE_PARAMS = ("scenario", "hull_file")


class SweepInterrupted(Exception):
    """A sweep stopped by the user (Ctrl-C): what is stored is kept, the rest reruns next time."""


class SweepWorkerDied(Exception):
    """A local worker process died while running a case: the other stored cases are kept."""


class SchedulerUnreachable(DefinitionError):
    """The Dask scheduler named by --scheduler did not answer (bad input: exit 2, the flag named)."""


def check_scheduler_address(address: str) -> str:
    """A Dask scheduler address this sweep can reach: ``tcp://HOST:PORT`` (a host name or address,
    a port 1-65535).  ``tls://`` (it needs a security context this command does not take),
    ``ucx://``, ``inproc://`` (another process's memory) and anything else are refused by name."""
    import re
    shown = f"--scheduler {address!r}"
    scheme = address.split("://", 1)[0] if "://" in address else ""
    if scheme in ("tls", "ucx", "inproc", "ws", "wss"):
        why = {"tls": "needs a TLS security context (certificates), which this command does not take",
               "inproc": "names a scheduler inside another process's memory, which this process cannot reach"
               }.get(scheme, "is a transport this command does not use")
        raise DefinitionError(f"{shown}: a {scheme}:// address {why}: give tcp://host:port")
    m = re.fullmatch(r"tcp://(\[[0-9a-fA-F:]+\]|[A-Za-z0-9.-]{1,253}):([0-9]{1,5})", address)
    if not m or not 1 <= int(m.group(2)) <= 65535:
        raise DefinitionError(f"{shown}: must be a Dask scheduler address, tcp://host:port (a host name or address, "
                              "a port 1-65535)")
    return address


def connect(address: str, timeout: float | None = None):
    """A dask.distributed Client of the scheduler at ``address`` with at least one worker, or
    SchedulerUnreachable naming the address within ``timeout`` s (SCHEDULER_TIMEOUT_S by default):
    nothing answers there, something that is not a Dask scheduler does, or the scheduler has no
    worker.  The connection is made in a thread of its own, so that no handshake can outlast the
    bound."""
    from distributed import Client
    timeout = SCHEDULER_TIMEOUT_S if timeout is None else timeout
    box: dict = {}

    def attempt():
        try:
            # (not the process's default client: dask's global scheduler setting stays as it was, so xarray
            # and dask elsewhere in this process never look for a client that is gone)
            box["client"] = Client(address, timeout=timeout, set_as_default=False)
        except BaseException as e:       # (OSError, TimeoutError, a protocol error of a foreign server)
            box["error"] = e
    th = threading.Thread(target=attempt, daemon=True)
    th.start()
    th.join(timeout + 1.0)
    if "client" not in box:
        e = box.get("error")
        why = f"{type(e).__name__}" if e is not None else "no answer"
        raise SchedulerUnreachable(f"--scheduler {address!r}: no Dask scheduler answered there within {timeout:g} s "
                                   f"({why}); --scheduler-timeout waits longer")
    client = box["client"]
    try:
        client.wait_for_workers(1, timeout=timeout)
    except Exception:
        client.close()
        raise SchedulerUnreachable(f"--scheduler {address!r}: the scheduler answered but has no worker after "
                                   f"{timeout:g} s: start one (dask worker {address}) or give --scheduler-timeout "
                                   "longer") from None
    return client


def checksum(arrays: dict) -> str:
    """sha256 over the result's arrays (names, dtypes, shapes, bytes), in name order."""
    h = hashlib.sha256()
    for k in sorted(arrays):
        a = np.ascontiguousarray(arrays[k])
        h.update(k.encode())
        h.update(str(a.dtype).encode())
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def fingerprint(params: dict) -> str:
    """What a stored case was computed from: its parameters and the text of every file they name
    (:data:`FILE_PARAMS`: the scenario, the body); a stored case with another fingerprint is stale
    and rerun."""
    h = hashlib.sha256(json.dumps(params, sort_keys=True, default=str).encode())
    for name in FILE_PARAMS:
        f = params.get(name) if isinstance(params, dict) else None
        if isinstance(f, str) and Path(f).is_file():
            h.update(read_input_bytes(f, name))
    return h.hexdigest()


def case_path(store: Path, key: str) -> Path:
    return Path(store) / f"{key}.npz"


def load_case(path: Path, expect: str | None = None) -> dict | None:
    """The stored result, or None when the file is missing, partial, corrupt, edited (its content
    does not match its checksum), or (with ``expect``) computed from other parameters."""
    try:
        with np.load(path, allow_pickle=False) as z:
            if MARKER not in z.files or int(z[MARKER]) != 1 or CHECKSUM not in z.files:
                return None
            if expect is not None and (FINGERPRINT not in z.files or str(z[FINGERPRINT]) != expect):
                return None
            arrays = {k: z[k] for k in z.files if k not in RESERVED}
            if checksum(arrays) != str(z[CHECKSUM]):
                return None
            return {k: (v.item() if v.ndim == 0 else v) for k, v in arrays.items()}
    except Exception:  # noqa: BLE001 - any unreadable file is a case to rerun
        return None


def save_case(path: Path, result: dict, fp: str | None = None):
    """Write atomically: a reader sees the old file, no file, or the complete new one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".npz.tmp", dir=path.parent)
    os.close(fd)
    try:
        arrays = {k: np.asarray(v) for k, v in result.items()}
        arrays[CHECKSUM] = np.asarray(checksum(arrays))
        arrays[MARKER] = np.asarray(1)
        if fp is not None:
            arrays[FINGERPRINT] = np.asarray(fp)
        with open(tmp, "wb") as f:
            np.savez(f, **arrays)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _exit_with_parent():
    """Pool-worker initialiser: a thread that waits on the master's process sentinel and ends
    this worker when the master dies (else a killed master leaves its workers running cases)."""
    parent = mp.parent_process()
    if parent is None:
        return

    def watch():
        wait([parent.sentinel])
        os._exit(1)
    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def _run_and_store(fn, key, params, store, fp):
    """A case run by a local worker process (the client's machine and folders): stored there with
    the fingerprint ``fp`` its client computed before it ran (of the files as they were read)."""
    result = fn(params)
    save_case(case_path(store, key), result, fp)
    return key


def _run_case(fn, key, params, shipped=None):
    """A case run by a Dask worker, which may stand on another machine: its result is returned to
    the client, which stores it (nothing is written where the worker stands).  ``shipped``: the
    client's files the case names, {parameter: (sha-256, file name, bytes)}, put where the worker
    keeps shipped files (:func:`shipped_file`); the case runs with its parameters pointing at them."""
    params = dict(params)
    for name, (sha, fname, data) in (shipped or {}).items():
        here = shipped_file(sha, fname, data)
        params[name] = str(here.parent if name == "fmu_dir" else here)
    return key, fn(params)


def shipped_file(sha: str, name: str, data: bytes) -> Path:
    """A file the client shipped, kept once per machine under the temporary folder by its content
    (``planing-shipped/<sha-256>/<name>``): written whole (a temporary name, then renamed) when it
    is not there yet, its bytes checked against the hash."""
    require(isinstance(sha, str) and len(sha) == 64 and all(c in "0123456789abcdef" for c in sha), "shipped file",
            sha, "a sha-256 in hexadecimal")
    require(Path(name).name == name and name not in ("", ".", ".."), "shipped file", name, "a bare file name")
    require(hashlib.sha256(data).hexdigest() == sha, "shipped file", name, "bytes that match their sha-256")
    dest = Path(tempfile.gettempdir()) / "planing-shipped" / sha / name
    if not dest.is_file():
        dest.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{name}.", dir=dest.parent)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
            os.replace(tmp, dest)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
    return dest


def _fmu_of(params) -> Path | None:
    """The FMU file a case runs (its ``fmu`` in its ``fmu_dir``), or None."""
    if isinstance(params, dict) and isinstance(params.get("fmu"), str) and isinstance(params.get("fmu_dir"), str):
        f = Path(params["fmu_dir"]) / f"{params['fmu']}.fmu"
        return f if f.is_file() else None
    return None


def client_files(params) -> dict[str, Path]:
    """The client's files a case names, by the parameter that names them (``fmu_dir`` for its FMU,
    :data:`FILE_PARAMS`): what a worker on another machine lacks and the client ships."""
    out = {}
    fmu = _fmu_of(params)
    if fmu is not None:
        out["fmu_dir"] = fmu
    for name in FILE_PARAMS:
        f = params.get(name) if isinstance(params, dict) else None
        if isinstance(f, str) and Path(f).is_file():
            out[name] = Path(f).resolve()
    return out


def ship_files(client, todo: dict) -> dict:
    """The client's files of every case (:func:`client_files`) as {case key: {parameter: (sha-256,
    name, a future of its bytes on every worker)}}, one transfer per distinct file (content-addressed)."""
    by_path, out = {}, {}
    for k, p in todo.items():
        for name, f in client_files(p).items():
            if f not in by_path:
                data = read_input_bytes(f, name, max_bytes=MAX_SHIPPED_BYTES)
                by_path[f] = (hashlib.sha256(data).hexdigest(), f.name,
                              client.scatter(data, broadcast=True, hash=False))
            out.setdefault(k, {})[name] = by_path[f]
    return out


MAX_SHIPPED_BYTES = 512 * 2 ** 20      # a file shipped to the workers (an FMU with its bundled sources is ~2 MB)


@dataclass(frozen=True)
class Backend:
    """Where a sweep's cases run: a Dask scheduler's address (``tcp://host:port``), else a local
    process pool of ``workers`` processes (None: one per core)."""
    scheduler: str | None = None
    workers: int | None = None
    scheduler_timeout: float | None = None


_BACKEND: contextvars.ContextVar[Backend] = contextvars.ContextVar("planing_sweep_backend", default=Backend())


@contextlib.contextmanager
def using(backend: Backend):
    """Every sweep in this block that names no backend of its own runs on ``backend`` (the command
    line's --scheduler, --workers; a study's sweeps then need no argument of their own)."""
    token = _BACKEND.set(backend)
    try:
        yield backend
    finally:
        _BACKEND.reset(token)


def _run_on_dask(fn, todo: dict, store: Path, fps: dict, scheduler: str, scheduler_timeout, desc: str, done):
    """The cases on the Dask cluster at scheduler: the files they name shipped, each result stored by
    this client as it arrives (``done(key, i, workers)`` after each)."""
    from distributed import as_completed as dask_completed
    client = connect(check_scheduler_address(scheduler), scheduler_timeout)
    with client:
        shipped = ship_files(client, todo)       # (a worker elsewhere lacks the client's files)
        futs = [client.submit(_run_case, fn, k, p, shipped.get(k), key=f"planing-{store.name}-{k}", pure=False)
                for k, p in todo.items()]
        info = client.scheduler_info()
        n_dask = max(len(info.get("workers", {})), 1)
        board = (f"its dashboard at {client.dashboard_link}" if "dashboard" in info.get("services", {})
                 else "no dashboard")
        print(f"planing: {desc}: {len(todo)} cases on the Dask cluster at {scheduler} ({n_dask} worker"
              f"{'s' if n_dask > 1 else ''}, {board})", file=sys.stderr)
        for i, f in enumerate(dask_completed(futs, loop=client.loop)):
            k, result = f.result()
            save_case(case_path(store, k), result, fps[k])     # only the client writes
            done(k, i, n_dask)


def _run_here(fn, todo: dict, store: Path, fps: dict, workers: int | None, done):
    """The cases in this process (one worker) or a pool of spawned processes, each storing its own."""
    n = workers or min(len(todo), os.cpu_count() or 1)
    if n <= 1:
        for i, (k, p) in enumerate(todo.items()):
            _run_and_store(fn, k, p, store, fps[k])
            done(k, i, 1)
        return
    with ProcessPoolExecutor(max_workers=n, mp_context=mp.get_context("spawn"), initializer=_exit_with_parent) as ex:
        futs = {ex.submit(_run_and_store, fn, k, p, store, fps[k]): k for k, p in todo.items()}
        for i, f in enumerate(as_completed(futs)):
            done(f.result(), i, n)


def run_sweep(fn, cases: dict[str, dict], store: str | Path, *, scheduler: str | None = None,
              workers: int | None = None, progress: bool = True, desc: str = "cases",
              scheduler_timeout: float | None = None) -> dict[str, dict]:
    """Run every case not already stored; return all results by key.  The store's path is the
    client's, resolved here (a worker elsewhere never writes relative to its own folder).  The
    backend not given is the one of :func:`using` (by default a local pool, a worker per core)."""
    b = _BACKEND.get()
    scheduler = scheduler if scheduler is not None else b.scheduler
    workers = workers if workers is not None else b.workers
    scheduler_timeout = scheduler_timeout if scheduler_timeout is not None else b.scheduler_timeout
    store = _case_store(Path(store).resolve(), cases)
    results = {}
    todo = {}
    fps = {key: fingerprint(params) for key, params in cases.items()}    # (each file a case names read once)
    for key, params in cases.items():
        r = load_case(case_path(store, key), fps[key])
        if r is None:
            todo[key] = params
        else:
            results[key] = r
    bar = tqdm(total=len(cases), initial=len(results), desc=desc, unit="case", file=sys.stderr,
               disable=None if progress else True)
    import time as _time
    started, told = _time.monotonic(), [len(todo) <= LARGE_SWEEP]

    def tell(done_now: int, parallel: int):
        """A large sweep's estimate, once its first case is done (printed whether or not a bar shows)."""
        if told[0] or done_now < 1:
            return
        told[0] = True
        per = (_time.monotonic() - started) / done_now
        left = per * (len(todo) - done_now) / max(parallel, 1)
        print(f"planing: {desc}: {len(todo)} cases to run ({len(results) - done_now} stored); the first took "
              f"{per * max(parallel, 1):.3g} s: about {_duration(left)} more on {parallel} worker"
              f"{'s' if parallel > 1 else ''} (Ctrl-C keeps what is stored)", file=sys.stderr)
    from concurrent.futures.process import BrokenProcessPool

    def done(k: str, i: int, parallel: int):
        results[k] = load_case(case_path(store, k))
        bar.update(1)
        tell(i + 1, parallel)
    try:
        if todo and scheduler:
            _run_on_dask(fn, todo, store, fps, scheduler, scheduler_timeout, desc, done)
        elif todo:
            _run_here(fn, todo, store, fps, workers, done)
    except KeyboardInterrupt:
        raise SweepInterrupted(f"interrupted: {_stored(store, fps)} of {len(cases)} cases are stored in {store} "
                               "(an interrupted case is never stored); run the same command again to resume: only the "
                               "missing cases run") from None
    except BrokenProcessPool:
        raise SweepWorkerDied(f"a worker process died while running a case; {_stored(store, fps)} of {len(cases)} "
                              f"cases are stored in {store} and kept: run the same command again to retry the rest"
                              ) from None
    finally:
        bar.close()
    return {k: results[k] for k in cases}


LARGE_SWEEP = 200      # a sweep of more cases to run prints its time estimate after its first case


def _duration(s: float) -> str:
    h, rest = divmod(s, 3600.0)
    return f"{int(h)} h {rest / 60:.0f} min" if h else f"{rest / 60:.1f} min" if rest >= 60 else f"{rest:.0f} s"


def _case_store(store: Path, cases: dict) -> Path:
    """The store, made if missing; a store that is a file, or a case file that is a folder (or
    anything but a file), is refused naming it (DefinitionError, exit 2): nothing is deleted."""
    if store.exists() and not store.is_dir():
        raise DefinitionError(f"case store {str(store)!r}: must be a folder (it is a file, which is not replaced): "
                              "move it away to run the sweep")
    try:
        store.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise DefinitionError(f"case store {str(store)!r}: the folder cannot be made ({e.strerror})") from None
    for key in cases:
        p = case_path(store, key)
        if (p.exists() or p.is_symlink()) and not p.is_file():
            raise DefinitionError(f"case file {str(p)!r}: must be a file (it is a folder or a dangling link, which is "
                                  "not removed): remove it and the case runs again")
    return store


def _stored(store, fps: dict) -> int:
    """How many of the cases (their fingerprints by key) have a complete, current file in the store."""
    return sum(load_case(case_path(store, k), fp) is not None for k, fp in fps.items())
