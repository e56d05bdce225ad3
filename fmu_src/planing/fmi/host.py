"""What an FMU needs of the host's Python, checked by its slave script before the package's
modules are imported: on a host that lacks them the instantiation fails with a message that names
the missing module or the old version (and this Python), not a bare "failed to instantiate".

The FMU's binary then runs the FMU in a worker process of the Python the FMU records (see
fmi2_python.c); with PLANING_FMU_PROCESS=in it passes the message to the host's FMI logger (status
error, with or without logging on) and returns NULL from fmi2Instantiate, and the message is also
written to stderr.  Standard
library only, and no syntax newer than Python 3.6, so that an old Python reaches the message.
"""
import os
import platform
import sys

MIN_PYTHON = (3, 11)          # the package reads TOML with tomllib


def _release(v):
    """The leading numeric release of a version string ("2024.1.0rc1" -> (2024, 1, 0))."""
    out = []
    for part in str(v).split("."):
        digits = ""
        for ch in part:
            if not ch.isdigit():
                break
            digits += ch
        if not digits:
            break
        out.append(int(digits))
        if len(digits) != len(part):
            break
    return tuple(out)


# the needs this process's Python was found to meet: a package found at a version stays found in
# a process (an imported module is not unloaded), so a later instantiation need not look again (the
# distributions' metadata is searched on every sys.path entry: about 40 ms per instantiation).
# What was lacking is looked up again next time (it may have been installed meanwhile).
_MET = set()


def problems(needs):
    """What this Python lacks of ``needs`` ({distribution: minimum version}), as sentences."""
    out = []
    if sys.version_info[:2] < MIN_PYTHON:
        out.append("it needs CPython >= %d.%d, this is %s" % (MIN_PYTHON + (platform.python_version(),)))
    key = tuple(sorted(needs.items()))
    if not out and key in _MET:
        return out
    import importlib.util
    try:
        from importlib import metadata
    except ImportError:          # Python < 3.8
        metadata = None
    for dist, least in needs.items():
        try:
            found = importlib.util.find_spec(dist) is not None
        except (ImportError, ValueError):      # (a module set to None in sys.modules: not importable)
            found = False
        if not found:
            out.append("the package %s (>= %s) is not installed (No module named %r)" % (dist, least, dist))
            continue
        if metadata is None:
            continue
        try:
            have = metadata.version(dist)
        except metadata.PackageNotFoundError:  # importable without metadata (vendored): accepted
            continue
        if _release(have) < _release(least):
            out.append("the package %s is %s, older than the %s needed" % (dist, have, least))
    if not out:
        _MET.add(key)
    return out


def check(fmu, needs):
    """Raise ImportError (and write it to stderr) when this Python cannot run the FMU ``fmu``."""
    found = problems(needs)
    if found:
        text = ("%s.fmu cannot start in this host's Python (%s, Python %s): %s. Install the packages of the "
                "FMU's resources/requirements.txt into it, or name another Python in PLANING_FMU_PYTHON."
                % (fmu, sys.executable or "embedded", platform.python_version(), "; ".join(found)))
        if os.environ.get("PLANING_FMU_PROCESS") == "in":   # (else the binary tries a worker process first)
            sys.stderr.write(text + "\n")
            sys.stderr.flush()
        raise ImportError(text)
