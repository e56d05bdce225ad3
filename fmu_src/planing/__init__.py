"""planing: strip-theory loads and motions of planing hulls (Zarnick / Wagner / von Karman),
with FMI 2.0 co-simulation FMUs.

The compiled core is cached by numba.  numba invalidates a cached function only when its own
source file changes, not when a function it calls (in another file) does, so a cache written
by another version of this package could silently run old code.  The cache therefore lives in
a directory keyed by a hash of the kernel's sources (:data:`KERNEL_FILES`), outside the package (per user:
``$XDG_CACHE_HOME/planing/numba/<hash>/<package name>``, default ``~/.cache``): a changed or
different copy of the package (an FMU's bundled copy included) never reads another's cache.  A
cache locator of this package's own (:func:`_register_cache_locator`) keys each cached function
by its path inside the package and that hash, not by where the package lies, so an FMU
unpacked into a new temporary folder finds the cache its first run wrote.  ``NUMBA_CACHE_DIR``,
when set, is used as the base instead.
"""
from __future__ import annotations

import hashlib
import os
import sys
import threading
from pathlib import Path


# The files the compiled functions are defined in or read at compile time (their globals, such as
# the kernel's row numbers and fast-math flags, which numba freezes into the compiled code): every
# file of the core (planing.core imports nothing outside it but this root module, which places the
# cache).  A change elsewhere (the FMU shell, the application) leaves the compiled cache valid.
KERNEL_FILES = ("core/**/*.py", "__init__.py")


def _source_hash(patterns=("**/*.py",)) -> str:
    h = hashlib.sha256()
    root = Path(__file__).resolve().parent
    files = sorted({f for p in patterns for f in root.glob(p)})
    for f in files:
        h.update(str(f.relative_to(root)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


# (SOURCE_HASH: the FMUs' binary too, compiled from fmi/native/*.c: an edit of it makes a built FMU stale)
_HASHES = {"SOURCE_HASH": ("**/*.py", "fmi/native/*.c", "fmi/native/fmi2/*.h"),     # of this copy's sources: names a bundled copy
           "KERNEL_HASH": KERNEL_FILES}     # of the compiled kernel's sources: keys the compiled cache


def _hash(name: str) -> str:
    value = globals().get(name)
    if value is None:
        value = globals()[name] = _source_hash(_HASHES[name])
    return value


# what a user imports first, from the room it lives in (imported when first named: ``import planing``
# loads neither numba nor xarray)
EXPORTS = {"load_hull": "core.geometry", "regular_wave": "core.sea", "WaveComponents": "core.sea",
           "Model": "core.dynamics.model", "ModelOptions": "core.dynamics.model", "run": "core.simulate",
           "running_attitude": "core.simulate", "load_scenario": "app.scenario"}
__all__ = sorted(EXPORTS)


def __getattr__(name):
    """SOURCE_HASH and KERNEL_HASH, hashed on first use (not at import: a command that only
    refuses its input reads no source); the names of EXPORTS, imported from their room."""
    if name in _HASHES:
        return _hash(name)
    if name in EXPORTS:
        import importlib
        value = getattr(importlib.import_module(f"{__name__}.{EXPORTS[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def numba_cache_dir() -> Path:
    """Where the compiled core of this copy of the package is cached."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"]) / _hash("KERNEL_HASH") / __name__
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "planing" / "numba" / _hash("KERNEL_HASH") / __name__


def kernel_cached() -> bool:
    """Has this copy's compiled kernel been cached on this machine (by an earlier run, or by
    ``planing fmu prepare``)?  False: the first model built will compile it (about 10-20 s on 2 cores, for each form of body: whole or
    half sections, continuous or by-parts d(m_a V)/dx')."""
    try:
        return any(numba_cache_dir().rglob("*.nbi"))
    except OSError:
        return False


def _register_cache_locator(cache: Path) -> bool:
    """A numba cache locator for the functions of this package's files: the cache path is the
    file's directory inside the package under ``cache``, the freshness stamp the sources' hash.
    (numba's own locators key by the absolute path and the file's mtime.)  Uses numba's locator
    hook (``CacheImpl._locator_classes``, private): where it is missing, numba's default applies
    and a fresh unpack of an FMU compiles again."""
    try:
        from numba.core import caching
        base, registry = caching._CacheLocator, caching.CacheImpl._locator_classes
    except (ImportError, AttributeError):
        return False
    root = Path(__file__).resolve().parent
    stamp = _hash("KERNEL_HASH")

    class PackageCacheLocator(base):
        def __init__(self, py_func, rel: Path, py_file: str):
            self._lineno = py_func.__code__.co_firstlineno
            self._path = str(cache / rel.parent)
            self._py_file = py_file     # (numba's warning that a function cannot be cached names it)

        def get_cache_path(self):
            return self._path

        def get_source_stamp(self):
            return stamp

        def get_disambiguator(self):
            return str(self._lineno)

        @classmethod
        def from_function(cls, py_func, py_file):
            # this copy's folder, and the folders an FMU's loader pointed it at since (a new unpack)
            rel = None
            for r in [root, *(Path(p) for p in getattr(sys.modules.get(__name__), "__path__", []))]:
                try:
                    rel = Path(py_file).resolve().relative_to(r.resolve())
                    break
                except (ValueError, OSError):
                    continue
            if rel is None:
                return None
            self = cls(py_func, rel, py_file)
            try:
                self.ensure_cache_path()
            except OSError:
                return None
            return self

    registry.insert(0, PackageCacheLocator)
    return True


_CONFIGURED = []


def configure_numba_cache():
    """Point numba's cache of this package's compiled functions at :func:`numba_cache_dir`; once
    per process, before the first compiled function is defined (kernel/fast.py calls it, and every
    module with compiled functions imports that first)."""
    if _CONFIGURED:
        return
    _CONFIGURED.append(True)
    d = numba_cache_dir()
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:   # no writable home: numba falls back to its own locations
        return
    _register_cache_locator(d)
    _lock_first_compiles()


_HELD = threading.local()          # this thread's depth of compiles under the compile lock


def _lock_first_compiles():
    """Every compile of a compiled function of this package (numba's Dispatcher.compile: a
    signature not yet in memory, from the cache or compiled anew) holds the compile lock of that
    function and signature in the package's cache (:class:`compile_lock`), the outermost call only
    (a compile compiles its callees inside it): of the processes that share a cache and start
    together, one compiles each and the others, waiting, load what it wrote; different functions
    compile in parallel.  Other packages' functions compile as numba does.
    Installed once per process (an FMU's bundled copy of the package shares the first one's hook;
    each copy locks its own cache)."""
    from numba.core.dispatcher import Dispatcher
    if getattr(Dispatcher, "_planing_compile_lock", False):
        return
    plain = Dispatcher.compile

    def compile(self, sig):
        root = sys.modules.get(getattr(self.py_func, "__module__", "").partition(".")[0])
        lock = getattr(root, "compile_lock", None) if getattr(root, "__name__", "").startswith("planing") else None
        if lock is None or getattr(_HELD, "depth", 0):
            return plain(self, sig)
        _HELD.depth = 1
        try:
            with lock(f"{self.py_func.__module__}.{self.py_func.__qualname__}{sig}"):
                return plain(self, sig)
        finally:
            _HELD.depth = 0
    Dispatcher.compile = compile
    Dispatcher._planing_compile_lock = True


COMPILE_WAIT_S = 900.0     # the longest wait for another process's compile of a form (then compile here)


class compile_lock:
    """A file lock in the compiled cache around a form's first compile (``with compile_lock(key):``),
    so that the processes of one machine sharing a cache (pool workers, Dask workers, test workers)
    compile each form once and the others, waiting, load what it wrote.  The wait is bounded
    (COMPILE_WAIT_S; then this process compiles as it would have); where the cache folder cannot
    hold a lock (not writable), there is none."""

    def __init__(self, key: str):
        self.key = hashlib.sha256(key.encode()).hexdigest()[:16]
        self.fd = None

    def __enter__(self):
        import fcntl
        import time
        try:
            d = numba_cache_dir()
            d.mkdir(parents=True, exist_ok=True)
            self.fd = os.open(d / f".compile-{self.key}.lock", os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o600)
        except OSError:
            self.fd = None
            return self
        deadline = time.monotonic() + COMPILE_WAIT_S
        while True:
            try:
                fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                return self
            except BlockingIOError:
                if time.monotonic() > deadline:
                    os.close(self.fd)
                    self.fd = None
                    return self
                time.sleep(0.05)     # (another process compiles this form: a bounded poll)
            except OSError:
                os.close(self.fd)
                self.fd = None
                return self

    def __exit__(self, *exc):
        if self.fd is not None:
            import fcntl
            try:
                fcntl.flock(self.fd, fcntl.LOCK_UN)
            finally:
                os.close(self.fd)
                self.fd = None
        return False
