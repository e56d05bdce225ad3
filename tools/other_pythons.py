"""An FMU built here, run by hosts on other CPython minor versions: fmpy in a CPython 3.12 and a
3.13 environment, and the C host told to start that Python (PLANING_FMU_PYTHON), run FridsmaB to
the values of this Python (3.11) to 1e-12.  Prints one JSON line per host; exits 1 on a mismatch,
2 when no other CPython >= 3.11 is found.

    .venv/bin/python tools/other_pythons.py [--versions 3.12 3.13]

Each environment (numpy, scipy, numba, xarray, tqdm, fmpy from the package index) is made once in
~/.cache/planing/host-venvs/<version> and reused.  The first run in each compiles the kernel for
that Python (about a minute).
"""
from __future__ import annotations

import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ["numpy", "scipy", "numba", "xarray", "tqdm", "fmpy"]

RUN = r"""
import json, sys, fmpy
r = fmpy.simulate_fmu(sys.argv[1], stop_time=1.0, output_interval=0.01, output=["zG", "theta"])
print("RESULT " + json.dumps([sys.version.split()[0], [float(x) for x in r["zG"]], [float(x) for x in r["theta"]]]))
"""


def find_python(version: str) -> str | None:
    for cand in [shutil.which(f"python{version}"),
                 *sorted(glob.glob(str(Path.home() / f".pyenv/versions/{version}.*/bin/python{version}")))]:
        if cand and Path(cand).exists():
            r = subprocess.run([cand, "-c", "import sys; print('%d.%d' % sys.version_info[:2])"], capture_output=True,
                               text=True)
            if r.returncode == 0 and r.stdout.strip() == version:
                return str(Path(cand).resolve()) if "shims" in cand else cand
    return None


def environment(version: str, base: str) -> Path:
    env = Path.home() / ".cache" / "planing" / "host-venvs" / version
    done = env / ".planing-ready"
    if not done.exists():
        subprocess.run([base, "-m", "venv", "--clear", str(env)], check=True)
        subprocess.run([str(env / "bin" / "python"), "-m", "pip", "install", "-q", *PACKAGES], check=True)
        done.touch()
    return env / "bin" / "python"


def fmpy_run(python: str, fmu: Path) -> tuple[str, list, list]:
    p = subprocess.run([python, "-c", RUN, str(fmu)], capture_output=True, text=True, timeout=1800)
    if p.returncode != 0:
        raise RuntimeError(f"{python}: exit {p.returncode}: {p.stderr[-2000:]}")
    return tuple(json.loads(next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))[7:]))


def c_host_run(python: str, fmu: Path, work: Path) -> tuple[int, list]:
    from fmpy import read_model_description
    cc = shutil.which("cc") or shutil.which("gcc")
    host = work / "fmi2_host"
    if not host.exists():
        from planing.fmi.build import FMI2_HEADERS
        subprocess.run([cc, "-O1", f"-I{FMI2_HEADERS}", "-o", str(host), str(ROOT / "tests" / "hosts" / "fmi2_host.c"),
                        "-ldl"], check=True)
    unz = work / "unz"
    if not unz.exists():
        with zipfile.ZipFile(fmu) as z:
            z.extractall(unz)
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}["zG"]
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    env["PLANING_FMU_PYTHON"] = python
    p = subprocess.run([str(host), str(unz / "binaries" / "linux64" / "FridsmaB.so"), (unz / "resources").as_uri(),
                        md.guid, str(vr), "0.01", "100"], capture_output=True, text=True, env=env, timeout=1800)
    return p.returncode, [float(line.split()[1]) for line in p.stdout.splitlines() if len(line.split()) == 2]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="other_pythons")
    ap.add_argument("--versions", nargs="+", default=["3.12", "3.13"])
    a = ap.parse_args(argv)
    from planing.fmi.build import build_all
    work = Path(tempfile.mkdtemp(prefix="planing_pythons_"))
    fmu = build_all(work / "fmus", only=["FridsmaB"])[0]
    ref = fmpy_run(sys.executable, fmu)
    print(json.dumps({"host": "fmpy", "python": ref[0], "zG_1s": ref[1][-1]}), flush=True)
    bad = found = 0
    for version in a.versions:
        base = find_python(version)
        if base is None:
            print(json.dumps({"python": version, "found": False}), flush=True)
            continue
        found += 1
        py = str(environment(version, base))
        got = fmpy_run(py, fmu)
        scale = max(abs(x) for x in ref[1])
        err = max(max(abs(x - y) for x, y in zip(got[1], ref[1])), max(abs(x - y) for x, y in zip(got[2], ref[2])))
        ok = len(got[1]) == len(ref[1]) and err <= 1e-12 * scale
        print(json.dumps({"host": "fmpy", "python": got[0], "max_abs_difference": err, "agrees": ok}), flush=True)
        rc, zc = c_host_run(py, fmu, work)
        c_err = max((abs(x - y) for x, y in zip(zc, ref[1])), default=float("inf"))
        c_ok = rc == 0 and len(zc) == len(ref[1]) and c_err <= 1e-12 * scale
        print(json.dumps({"host": "C (PLANING_FMU_PYTHON)", "python": got[0], "exit": rc, "max_abs_difference": c_err,
                          "agrees": c_ok}), flush=True)
        bad += not (ok and c_ok)
    shutil.rmtree(work, ignore_errors=True)
    if not found:
        return 2
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
