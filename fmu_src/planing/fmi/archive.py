"""The one guarded way in for an FMU archive that arrives from outside.

An FMU is a zip archive, and a zip archive is untrusted input: its entry names may climb out of
the folder it is unpacked into (``../../x``, ``/etc/x``, a link entry), and its sizes may be a
bomb (4 GB of zeros in 4 MB).  Every path of this package that opens an FMU it did not just build
itself (the fmpy master, the libcosim and Ecos component copies, the SSP export, ``fmu prepare``)
first calls :func:`check_fmu`, which reads only the central directory and refuses, before a
byte is written, an archive with

- an entry whose name is absolute, holds a ``..`` part, a backslash, a drive letter or a NUL;
- an entry that is a symbolic link (the Unix mode in its external attributes);
- two entries of one name, or a name that is both a file and a folder;
- more than :data:`MAX_ENTRIES` entries, an entry larger than :data:`MAX_ENTRY_BYTES`
  uncompressed, more than :data:`MAX_TOTAL_BYTES` in all, or an entry larger than 1 MiB packed
  more than :data:`MAX_RATIO` times;

naming the archive and the entry.  :func:`extract_fmu` then unpacks a checked archive itself
(never ``extractall``), each entry copied with its declared size as a hard bound, into a folder
of its own under the temporary folder that is removed when the process ends (and, for a process
that was killed, by the next one: the folder's name carries its owner's pid).
"""
from __future__ import annotations

import atexit
import os
import shutil
import stat
import tempfile
import zipfile
from pathlib import Path, PurePosixPath

from ..core.checks import DefinitionError, require

MAX_ENTRIES = 20_000
MAX_ENTRY_BYTES = 256 * 2**20          # our largest entry (the bundled package's biggest file) is < 1 MiB
MAX_TOTAL_BYTES = 1 * 2**30            # our FMUs unpack to about 5 MB
MAX_RATIO = 200                        # deflate packs source text about 3-5 times, zeros about 1000 times
_PREFIX = "planing-fmu-"
_UNPACKED: list[Path] = []


def _refuse(field, path, why):
    raise DefinitionError(f"{field} = {str(path)!r}: not a safe FMU archive: {why}")


def _entry_problem(name: str) -> str | None:
    """Why an entry name may not be unpacked, or None."""
    if not name or "\0" in name:
        return "an empty name or one holding a NUL"
    if "\\" in name:
        return "a backslash in the name (a Windows path)"
    if name.startswith("/") or (len(name) > 1 and name[1] == ":"):
        return "an absolute name"
    if any(part == ".." for part in PurePosixPath(name).parts):
        return "a '..' part (it would be written outside the FMU's folder)"
    return None


def checked_entries(path, field: str = "FMU") -> list[zipfile.ZipInfo]:
    """The archive's entries, each checked as the module docstring says; DefinitionError naming
    ``field``, the archive and the entry otherwise.  Reads only the central directory."""
    p = Path(path)
    try:
        with zipfile.ZipFile(p) as z:
            infos = z.infolist()
    except (zipfile.BadZipFile, OSError, ValueError) as e:
        raise DefinitionError(f"{field} = {str(p)!r}: must be an FMU (a zip archive): {e}") from None
    if len(infos) > MAX_ENTRIES:
        _refuse(field, p, f"{len(infos)} entries (at most {MAX_ENTRIES})")
    seen: dict[str, bool] = {}          # normalised name -> is a folder
    total = 0
    for info in infos:
        name = info.filename
        why = _entry_problem(name)
        if why:
            _refuse(field, p, f"entry {name!r}: {why}")
        if stat.S_ISLNK(info.external_attr >> 16):
            _refuse(field, p, f"entry {name!r}: a symbolic link")
        is_dir = name.endswith("/")
        key = str(PurePosixPath(name))
        if key in seen:
            _refuse(field, p, f"entry {name!r}: a second entry of that name")
        seen[key] = is_dir
        if info.file_size > MAX_ENTRY_BYTES:
            _refuse(field, p, f"entry {name!r}: {info.file_size} bytes unpacked (at most {MAX_ENTRY_BYTES})")
        if info.file_size > 2**20 and info.file_size > MAX_RATIO * max(info.compress_size, 1):
            _refuse(field, p, f"entry {name!r}: packed {info.file_size / max(info.compress_size, 1):.0f} times "
                              f"(at most {MAX_RATIO}: a zip bomb)")
        total += info.file_size
        if total > MAX_TOTAL_BYTES:
            _refuse(field, p, f"more than {MAX_TOTAL_BYTES} bytes unpacked in all")
    for key, is_dir in seen.items():    # a name that is a file and also a folder of other entries
        for parent in PurePosixPath(key).parents:
            if seen.get(str(parent)) is False:
                _refuse(field, p, f"entry {str(parent)!r}: both a file and the folder of {key!r}")
    return infos


def check_fmu(path, field: str = "FMU"):
    """DefinitionError naming the field unless ``path`` is a regular file holding a safe FMU
    archive (:func:`checked_entries`) with modelDescription.xml and a binary for this platform."""
    from ..core.checks import check_input_file
    p = check_input_file(path, field, what="an FMU file")
    names = {i.filename for i in checked_entries(p, field)}
    require("modelDescription.xml" in names, field, str(p), "an FMU (the archive has no modelDescription.xml)")
    require(any(n.startswith("binaries/linux64/") and n.endswith(".so") for n in names), field, str(p),
            "an FMU with a Linux x86-64 binary (binaries/linux64/*.so)")
    return p


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_stale():
    """Remove unpacked FMUs left by processes that no longer run (killed before their exit)."""
    root = Path(tempfile.gettempdir())
    try:
        found = list(root.glob(f"{_PREFIX}*-*"))
    except OSError:
        return
    for d in found:
        try:
            pid = int(d.name[len(_PREFIX):].split("-", 1)[0])
        except ValueError:
            continue
        if pid != os.getpid() and not _alive(pid) and d.is_dir() and not d.is_symlink():
            shutil.rmtree(d, ignore_errors=True)


def _remove_unpacked(only=None):
    """Remove this process's unpacked FMUs (``only``: those folders)."""
    for d in [d for d in _UNPACKED if only is None or d in only]:
        shutil.rmtree(d, ignore_errors=True)
        _UNPACKED.remove(d)


atexit.register(_remove_unpacked)


def extract_fmu(path, field: str = "FMU") -> Path:
    """Unpack the checked FMU ``path`` into a new folder of this process (removed at its exit);
    returns the folder.  Each entry is copied with its declared size as a bound: an archive whose
    data inflate to more than its central directory says is refused."""
    p = check_fmu(path, field)
    _remove_stale()
    dest = Path(tempfile.mkdtemp(prefix=f"{_PREFIX}{os.getpid()}-"))
    _UNPACKED.append(dest)
    try:
        with zipfile.ZipFile(p) as z:
            for info in z.infolist():
                target = dest.joinpath(*PurePosixPath(info.filename).parts)
                if info.filename.endswith("/"):
                    target.mkdir(parents=True, exist_ok=True)
                    continue
                target.parent.mkdir(parents=True, exist_ok=True)
                left = info.file_size
                with z.open(info) as src, open(target, "xb") as dst:
                    while True:
                        chunk = src.read(min(2**20, left + 1))
                        if not chunk:
                            break
                        left -= len(chunk)
                        if left < 0:
                            _refuse(field, p, f"entry {info.filename!r}: more data than its declared size")
                        dst.write(chunk)
                if info.external_attr >> 16 & 0o111:
                    target.chmod(0o755)
    except (zipfile.BadZipFile, OSError, EOFError) as e:
        shutil.rmtree(dest, ignore_errors=True)
        _refuse(field, p, f"it could not be unpacked: {e}")
    except DefinitionError:
        shutil.rmtree(dest, ignore_errors=True)
        raise
    return dest


def check_fmus(system):
    """Every component's FMU of a co-simulation ``system`` is there and is an FMU (:func:`check_fmu`):
    a master runs what it is given and builds nothing (the project's FMUs a system names are built
    by the study before it, planing.fmi.build.ensure_fmus)."""
    for c in system.components:
        path = system.fmu_path(c)
        require(os.path.lexists(path), f"cosim.components[{c.name}].fmu", str(path),
                "an FMU file that exists (a project FMU is built by `planing fmu build -o DIR` or by a cosim "
                "scenario's run, which builds what it names)")
        check_fmu(path, f"cosim.components[{c.name}].fmu")
