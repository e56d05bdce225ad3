"""The FMUs and the exported system.ssp in OpenModelica's OMSimulator (issue 41, item 5).

OMSimulator has no installable wheel here (the package index has a stub that downloads binaries),
so this check is not part of `make test`: it builds OMSimulator from a source tree, or locates an
installed one, and runs, each --runs times:

1. **its command line on the exported system.ssp** of scenarios/cosim_fridsma_b_regular.toml (the
   RegularWave -> FridsmaB system, as `planing run` exports it), as written: the exit status, and
   the hull's heave against the project's fmpy master at every common communication point;
2. **its Python API on one FMU of each kind** (a hull, a fuselage, the two sea generators, the
   prescribed motion, the rigid and the JSBSim aircraft) in a virtual environment that has only
   OMSimulator's own package (no numpy, no FMU requirement: the FMUs run out of process), to the
   values fmpy gives in the project's environment; and the same scripts ending without terminating
   or deleting their model (OMSimulator's own clean-up then runs at the interpreter's end), there
   and in the project's venv (the FMUs in process, in a Python that has ended when OMSimulator's
   static destructors terminate them).

    .venv/bin/python tools/omsimulator_check.py --omsimulator /opt/OMSimulator      # an install prefix
    .venv/bin/python tools/omsimulator_check.py --build-from SRC --prefix /tmp/oms   # SRC: OMSimulator's
        # source with its 3rdParty submodule (v3.0.0 and its pinned 3rdParty were used for the note)

It prints one JSON line per check and a summary; exit 0 when every run passed.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

# (FMU, its start values, the output compared): one FMU of each kind
KINDS = [("FridsmaB", {}, "zG"), ("Fuselage23", {"h0": 0.5, "zG_dot0": 3.0}, "F_z"),
         ("RegularWave", {}, "eta_probe"), ("IrregularSea", {}, "eta_probe"),
         ("PrescribedMotion", {"xG_dot": 4.0}, "motion.zG"), ("RigidAircraft", {}, "motion.zG"),
         ("Aircraft", {}, "motion.zG")]
STOP, STEP = 0.5, 0.01
# (the host's Python, the script's end): a venv with only OMSimulator (the FMUs then run out of
# process), and the project's own venv (in process: the FMU's Python is the host's, which ends first)
VARIANTS = [("bare", None, "clean"), ("bare", None, "abrupt"), ("project", sys.executable, "abrupt")]

API_SCRIPT = r"""
import json, sys
from OMSimulator import OMSimulator
fmu, starts, output, stop, step, ending = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), sys.argv[6]
oms = OMSimulator()
oms.setTempDirectory(sys.argv[7])
oms.newModel("model")
oms.addSystem("model.root", oms.system_wc)
oms.addSubModel("model.root.c", fmu)
oms.setFixedStepSize("model.root", step)
oms.setStopTime("model", stop)
oms.setResultFile("model", "")
oms.instantiate("model")
for k, v in starts.items():
    oms.setReal("model.root.c." + k, v)
oms.initialize("model")
values = []
t = 0.0
while t < stop - 1e-9:
    t += step
    oms.stepUntil("model", t)
    values.append(oms.getReal("model.root.c." + output)[0])
print("RESULT " + json.dumps(values), flush=True)
if ending == "clean":
    oms.terminate("model")
    oms.delete("model")
# ending == "abrupt": the script ends holding the live model
"""


def locate(prefix: Path) -> dict:
    """The installed OMSimulator under prefix: its command line, library and Python package."""
    libdir = next((d for d in [prefix / "lib", *sorted(prefix.glob("lib/*-linux-gnu")), prefix / "lib64"]
                   if (d / "libOMSimulator.so").exists()), prefix / "lib")     # (GNUInstallDirs' multiarch folder)
    found = {"bin": prefix / "bin" / "OMSimulator", "lib": libdir / "libOMSimulator.so",
             "python": libdir / "OMSimulator" / "__init__.py"}
    missing = [str(p) for p in found.values() if not p.exists()]
    if missing:
        raise SystemExit(f"no OMSimulator installed under {prefix}: missing {', '.join(missing)}")
    return found


def build(src: Path, prefix: Path) -> None:
    """cmake configure, build and install OMSimulator from src into prefix (about 20 min on 2 cores)."""
    b = prefix / "build"
    subprocess.run(["cmake", "-S", str(src), "-B", str(b), "-DCMAKE_BUILD_TYPE=Release",
                    f"-DCMAKE_INSTALL_PREFIX={prefix}"], check=True)
    subprocess.run(["cmake", "--build", str(b), "--target", "install", "-j", str(os.cpu_count() or 2)], check=True)


def oms_venv(dest: Path, oms: dict) -> Path:
    """A venv without pip whose only addition is OMSimulator's package (a .pth to its folder)."""
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(dest)], check=True)
    py = dest / "bin" / "python"
    purelib = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    Path(purelib, "omsimulator.pth").write_text(str(oms["python"].parent.parent) + "\n")
    return py


def cli_check(oms: dict, work: Path, runs: int) -> dict:
    """The exported system.ssp through OMSimulator's command line, beside the fmpy master."""
    import csv
    from planing.fmi.cosim.master import run_fmpy
    from planing.fmi.cosim.osp import export_bundle
    from planing.fmi.build import ensure_fmus
    from planing.app.scenario import load_scenario
    sc = load_scenario(ROOT / "scenarios" / "cosim_fridsma_b_regular.toml")
    system = sc.system
    system.stop_time = 2.0
    system.fmu_dir = work / "fmus"
    ensure_fmus(system)
    bundle = export_bundle(system, work / "bundle")
    ref = run_fmpy(system)
    t_ref, z_ref = ref["time"].values, ref["hull.zG"].values
    rows = []
    for k in range(runs):
        res = work / f"cli_{k}.csv"
        tmp = work / f"cli_tmp_{k}"
        p = subprocess.run([str(oms["bin"]), str(bundle["ssp"]), f"--resultFile={res}", f"--tempDir={tmp}",
                            f"--stopTime={system.stop_time}"], capture_output=True, text=True, timeout=1800,
                           cwd=work)
        err, common = None, 0
        if p.returncode == 0 and res.exists():
            with open(res) as f:
                table = list(csv.reader(f))
            head = table[0]
            col = next(i for i, h in enumerate(head) if h.endswith("hull.zG"))
            pts = {round(float(r[0]), 9): float(r[col]) for r in table[1:]}
            diffs = [abs(pts[round(t, 9)] - z) for t, z in zip(t_ref, z_ref) if round(t, 9) in pts]
            err = max(diffs) if diffs else None
            common = len(diffs)
        rows.append({"run": k, "exit": p.returncode, "common_points": common,
                     "max_abs_heave_difference_m": err,
                     "stderr_tail": (p.stdout + p.stderr)[-400:] if p.returncode else ""})
        print(json.dumps({"check": "cli system.ssp", **rows[-1]}), flush=True)
    return {"runs": rows, "passed": all(r["exit"] == 0 and r["max_abs_heave_difference_m"] is not None
                                        and r["max_abs_heave_difference_m"] <= 1e-10 for r in rows)}


def api_check(oms: dict, work: Path, runs: int) -> dict:
    """One FMU of each kind through OMSimulator's Python API in a venv of its own."""
    import fmpy
    from planing.fmi.build import build_all
    fmus = {p.stem: p for p in build_all(work / "fmus", only=[k[0] for k in KINDS])}
    py = oms_venv(work / "omsvenv", oms)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["LD_LIBRARY_PATH"] = str(oms["lib"].parent)
    out = {}
    for name, starts, output in KINDS:
        ref = fmpy.simulate_fmu(str(fmus[name]), stop_time=STOP, step_size=STEP, output_interval=STEP,
                                start_values=starts, output=[output])[output][1:]
        for host, python, ending in VARIANTS:
            rows = []
            host_env = dict(env) if host == "bare" else {**env, "PYTHONPATH": str(oms["python"].parent.parent)}
            for k in range(runs):
                tmp = work / f"api_{name}_{host}_{ending}_{k}"
                p = subprocess.run([str(py if python is None else python), "-c", API_SCRIPT, str(fmus[name]),
                                    json.dumps(starts), output, str(STOP), str(STEP), ending, str(tmp)],
                                   capture_output=True, text=True, timeout=1800, env=host_env)
                line = next((x for x in p.stdout.splitlines() if x.startswith("RESULT ")), None)
                got = json.loads(line[len("RESULT "):]) if line else None
                n = min(len(got), len(ref)) if got else 0
                err = max(abs(a - b) for a, b in zip(got, ref)) if n else None
                rows.append({"exit": p.returncode, "points": n, "max_abs_difference": err,
                             "tail": p.stderr[-300:] if p.returncode else ""})
            ok = all(r["exit"] == 0 and r["points"] == len(ref) and r["max_abs_difference"] is not None
                     and r["max_abs_difference"] <= 1e-10 for r in rows)
            key = f"{name}/{host}/{ending}"
            out[key] = {"passed": ok, "exits": [r["exit"] for r in rows],
                                       "max_abs_difference": max((r["max_abs_difference"] or 0.0) for r in rows),
                                       "first_failure": next((r for r in rows if r["exit"] != 0), None)}
            print(json.dumps({"check": f"python api {name} ({host} venv, {ending} end)", **out[key]}), flush=True)
    return {"kinds": out, "passed": all(v["passed"] for v in out.values())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--omsimulator", type=Path, help="an OMSimulator install prefix (bin/OMSimulator, lib/)")
    ap.add_argument("--build-from", type=Path, help="OMSimulator's source tree (with 3rdParty) to build")
    ap.add_argument("--prefix", type=Path, default=Path("/tmp/omsimulator"), help="where --build-from installs")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--only", choices=("cli", "api"))
    args = ap.parse_args(argv)
    if args.build_from:
        build(args.build_from, args.prefix)
        prefix = args.prefix
    else:
        prefix = args.omsimulator or (Path(shutil.which("OMSimulator")).resolve().parents[1]
                                      if shutil.which("OMSimulator") else None)
        if prefix is None:
            raise SystemExit("no OMSimulator: give --omsimulator PREFIX or --build-from SRC")
    oms = locate(prefix)
    summary = {}
    with tempfile.TemporaryDirectory(prefix="planing_oms_") as d:
        work = Path(d)
        if args.only in (None, "cli"):
            summary["cli"] = cli_check(oms, work, args.runs)
        if args.only in (None, "api"):
            summary["api"] = api_check(oms, work, args.runs)
    print(json.dumps({"summary": {k: v["passed"] for k, v in summary.items()}}))
    return 0 if all(v["passed"] for v in summary.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
