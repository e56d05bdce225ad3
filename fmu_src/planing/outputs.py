"""The one place that prepares a command's output folder, before any work starts (and writes a
summary as strict JSON: :func:`strict_json`).

Nothing a user wrote is overwritten: a run writes only into a new or empty folder, or into the
folder of an earlier run of this program (it carries the marker file :data:`MARKER`), and never
into a folder that holds one of the run's own inputs (a scenario, body, motion table or signal
file named like an output would be replaced).  A folder that cannot be made or written (under a
regular file, on a read-only mount, without permission, through a dangling link, a name too long)
is refused with the path and the reason, as DefinitionError (exit 2).
"""
from __future__ import annotations

import errno
import math
import os
from pathlib import Path

import numpy as np

from .checks import DefinitionError

MARKER = ".planing-output"


def prepare_output(out: Path | str, inputs=(), flag: str = "-o", ours=None) -> Path:
    """Make ``out`` ready for a run whose input files are ``inputs``; returns it.  ``ours(path)``
    (optional) tells a file this program wrote before the marker existed (an FMU of this project
    in a build folder), which does not count as the user's."""
    out = Path(out)
    shown = f"{flag} {str(out)!r}"
    try:
        if out.is_symlink() and not out.exists():
            raise DefinitionError(f"{shown}: a link to {os.readlink(out)!r}, which does not exist")
        if out.exists() and not out.is_dir():
            raise DefinitionError(f"{shown}: must be a folder (it names an existing file, which is not overwritten)")
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise DefinitionError(f"{shown}: the folder cannot be made: {_reason(e)}") from None
    for f in inputs:
        if f is None:
            continue
        f = Path(f)
        try:
            inside = f.exists() and f.resolve().parent == out.resolve()
        except OSError:
            inside = False
        if inside:
            raise DefinitionError(f"{shown}: the folder holds the input {f.name!r}, which the run's outputs could "
                                  "replace: write the results elsewhere")
    marker = out / MARKER
    if not marker.exists():
        try:
            others = sorted(p.name for p in out.iterdir() if not (ours and p.is_file() and ours(p)))
        except OSError as e:
            raise DefinitionError(f"{shown}: the folder cannot be read: {_reason(e)}") from None
        if others:
            listed = ", ".join(others[:5]) + (", ..." if len(others) > 5 else "")
            raise DefinitionError(f"{shown}: the folder holds files this program did not write ({listed}): choose a "
                                  "new or empty folder, or one of an earlier run")
    try:
        marker.write_text("results of planing (this folder's files may be replaced by its next run)\n")
    except OSError as e:
        raise DefinitionError(f"{shown}: the folder cannot be written: {_reason(e)}") from None
    return out


def _reason(e: OSError) -> str:
    names = {errno.EACCES: "permission denied", errno.EROFS: "a read-only file system",
             errno.ENAMETOOLONG: "a name too long", errno.ENOTDIR: "a part of the path is a file, not a folder",
             errno.ENOSPC: "no space left", errno.EEXIST: "a file of that name exists"}
    return names.get(e.errno, e.strerror or str(e))


def strict_json(v):
    """A summary as strict JSON holds it: numpy scalars as Python numbers, and a number that is
    not finite (a quantity that does not exist, e.g. the period of a hull that does not porpoise)
    as null, never NaN (which strict parsers refuse)."""
    if isinstance(v, dict):
        return {k: strict_json(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [strict_json(x) for x in v]
    if isinstance(v, np.ndarray):
        return [strict_json(x) for x in v.tolist()]
    if isinstance(v, (np.floating, np.integer)):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v
