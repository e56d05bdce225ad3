"""The one place that prepares a command's output folder, before any work starts (and writes a
summary as strict JSON: :func:`strict_json`).

Nothing a user wrote is overwritten: a run writes only into a new or empty folder, or into the
folder of an earlier run of this program (it carries the marker file :data:`MARKER`), and never
into a folder that holds one of the run's own inputs (a scenario, body, motion table or signal
file named like an output would be replaced).  A folder that cannot be made or written (under a
regular file, on a read-only mount, without permission, through a dangling link, a name too long)
is refused with the path and the reason, as DefinitionError (exit 2).

A run's outputs are written whole or not at all:

- one run per folder at a time: :func:`prepare_output` takes an exclusive lock on the folder's
  :data:`LOCK` file (``flock``: the system drops it when the process ends, however it ends) and a
  second run into it is refused naming the first one's pid;
- while a run writes, the folder holds :data:`INCOMPLETE` and no summary (an earlier run's
  ``summary.json`` is removed first): a killed or failed run leaves a folder that says so, never new
  time histories beside an old summary.  :func:`close_outputs` removes the mark when the command
  has written everything;
- every file is written by :func:`write_whole`: to a temporary name beside it, then renamed over the
  old one, so a reader never sees half a file; a full disk or a file-size limit is
  :class:`OutputError` naming the path (one line, exit 4), and the partial file is removed.
"""
from __future__ import annotations

import errno
import math
import os
from pathlib import Path

import numpy as np

from ..core.checks import DefinitionError

MARKER = ".planing-output"
LOCK = ".planing-output.lock"
INCOMPLETE = ".planing-incomplete"
_OURS = (MARKER, LOCK, INCOMPLETE)
_HELD: dict[Path, int] = {}          # folder -> the lock's file descriptor, held by this process


class OutputError(OSError):
    """A result could not be written (a full disk, a size limit, a vanished folder): the path and
    the reason; the command line prints it as one line and exits 4."""


def write_whole(path: Path | str, write) -> Path:
    """``write(tmp)`` writes the file at a temporary name beside ``path`` (same suffix, so that
    writers that read the format from it keep it); then it is renamed to ``path`` in one step.
    Any failure removes the temporary file; an OSError is raised as :class:`OutputError` naming
    ``path``."""
    path = Path(path)
    tmp = path.with_name(f".tmp-{os.getpid()}-{path.stem}{path.suffix}")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as e:
        _unlink(tmp)
        raise OutputError(e.errno, f"{path}: cannot be written: {_reason(e)}") from None
    except BaseException:
        _unlink(tmp)
        raise
    return path


def write_text_whole(path: Path | str, text: str) -> Path:
    """:func:`write_whole` of a text file (UTF-8)."""
    return write_whole(path, lambda p: Path(p).write_text(text, encoding="utf-8"))


def _unlink(p: Path):
    try:
        os.unlink(p)
    except OSError:
        pass


def _lock(out: Path, shown: str):
    """The folder's exclusive lock for this process, or DefinitionError naming the run that holds it."""
    import fcntl
    key = out.resolve()
    if key in _HELD:
        return
    try:
        fd = os.open(out / LOCK, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    except OSError as e:
        raise DefinitionError(f"{shown}: the folder cannot be written: {_reason(e)}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        try:
            other = os.pread(fd, 64, 0).decode(errors="replace").strip() or "another process"
        except OSError:
            other = "another process"
        os.close(fd)
        raise DefinitionError(f"{shown}: another run of planing ({other}) is writing into this folder: wait for "
                              "it to end, or choose another folder") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"pid {os.getpid()}\n".encode(), 0)
    _HELD[key] = fd


def close_outputs(complete: bool):
    """End this process's writing into its output folders: when ``complete`` (the command wrote
    everything it meant to) their :data:`INCOMPLETE` mark is removed; the locks are released."""
    for key, fd in list(_HELD.items()):
        if complete:
            _unlink(key / INCOMPLETE)
        try:
            os.close(fd)
        except OSError:
            pass
        del _HELD[key]


def is_incomplete(out: Path | str) -> bool:
    """Whether the folder's last run did not finish (it was killed, or it failed while writing)."""
    return (Path(out) / INCOMPLETE).exists()


def prepare_output(out: Path | str, inputs=(), flag: str = "-o", ours=None, adding: bool = False) -> Path:
    """Make ``out`` ready for a run whose input files are ``inputs``; returns it.  ``ours(path)``
    (optional) tells a file this program wrote before the marker existed (an FMU of this project
    in a build folder), which does not count as the user's.  ``adding``: a file is added to a
    finished run's folder (an animation), which keeps its summary and is not marked incomplete."""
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
            others = sorted(p.name for p in out.iterdir()
                            if p.name not in _OURS and not (ours and p.is_file() and ours(p)))
        except OSError as e:
            raise DefinitionError(f"{shown}: the folder cannot be read: {_reason(e)}") from None
        if others:
            listed = ", ".join(others[:5]) + (", ..." if len(others) > 5 else "")
            raise DefinitionError(f"{shown}: the folder holds files this program did not write ({listed}): choose a "
                                  "new or empty folder, or one of an earlier run")
    _lock(out, shown)       # (after the check: a refused folder gains no file)
    try:
        marker.write_text("results of planing (this folder's files may be replaced by its next run)\n")
    except OSError as e:
        raise DefinitionError(f"{shown}: the folder cannot be written: {_reason(e)}") from None
    if adding:
        return out
    try:        # the run has begun: the folder says so until it ends, and holds no earlier summary
        (out / INCOMPLETE).write_text(f"a run of planing (pid {os.getpid()}) began writing here and has not "
                                      "finished: the files beside this one may be of two runs\n")
        _unlink(out / "summary.json")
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


def write_dataset(ds: xr.Dataset, stem: Path) -> list[Path]:
    """Write ds as stem.nc (NetCDF3 via scipy) and stem.csv; returns the paths written."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    nc = stem.with_suffix(".nc")
    csv = stem.with_suffix(".csv")
    write_whole(nc, lambda p: ds.to_netcdf(p, engine="scipy"))
    write_whole(csv, lambda p: ds.to_dataframe().to_csv(p, float_format="%.8g"))
    return [nc, csv]
