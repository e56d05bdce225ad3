"""planing: strip-theory loads and motions of planing hulls (Zarnick / Wagner / von Karman),
with FMI 2.0 co-simulation FMUs.

The compiled core is cached by numba.  numba invalidates a cached function only when its own
source file changes, not when a function it calls (in another file) does, so a cache written
by another version of this package could silently run old code.  The cache therefore lives in
a directory keyed by a hash of this package's sources, outside the package (per user:
``$XDG_CACHE_HOME/planing/numba/<hash>``, default ``~/.cache``): a changed or different copy of
the package (an FMU's bundled copy included) never reads another's cache.  (numba also keys a
cached function by its source file's path, so an FMU unpacked into a new temporary folder each
run still compiles on its first step.)  ``NUMBA_CACHE_DIR``, when set, is respected as it is.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path


def _source_hash() -> str:
    h = hashlib.sha256()
    root = Path(__file__).resolve().parent
    for f in sorted(root.rglob("*.py")):
        h.update(str(f.relative_to(root)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def numba_cache_dir() -> Path:
    """Where the compiled core of this copy of the package is cached."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "planing" / "numba" / _source_hash()


def _configure_numba_cache():
    d = numba_cache_dir()
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:   # no writable home: numba falls back to its own locations
        return
    import numba
    numba.config.CACHE_DIR = str(d)


_configure_numba_cache()
