"""Run the FMUs in the hosts that receive them, many times in a row, and count the runs that did
not exit 0 (a crash at exit is a crash).  Prints one JSON line per host and FMU.

    .venv/bin/python tools/host_soak.py [--runs 50] [--fmus DIR] [--hosts c,c-bare,fmpy,libcosim,ecos]

Hosts (each run a fresh process):
- ``c``: tests/hosts/fmi2_host.c (dlopen, instantiate, 20 steps, free, dlclose, exit), with this
  environment;
- ``c-bare``: the same with no PYTHON* variable set (the FMU finds its Python by itself);
- ``fmpy``: plain fmpy, ``read_model_description`` then ``simulate_fmu`` of 0.2 s;
- ``libcosim``: libcosimpy, one slave stepped 20 times;
- ``ecos``: Ecos's command line on an exported system.ssp (a hull in a regular sea).
The FMUs are built into --fmus (default: a new temporary folder) unless they are there.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

FMPY = r"""
import sys, fmpy
md = fmpy.read_model_description(sys.argv[1])
fmpy.simulate_fmu(sys.argv[1], stop_time=0.2, output_interval=0.01,
                  start_values={"xG_dot": 4.0} if md.modelName == "PrescribedMotion" else {})
"""

LIBCOSIM = r"""
import sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimSlave import CosimLocalSlave
ex = CosimExecution.from_step_size(step_size=int(0.01 * 1e9))
ex.add_local_slave(CosimLocalSlave(fmu_path=sys.argv[1], instance_name="x"))
assert ex.step(20)
"""

C_CASES = {"FridsmaB": ("zG", {}), "Fuselage23": ("F_z", {"h0": 0.5, "zG_dot0": 3.0, "xG_dot0": 40.0}),
           "RegularWave": ("eta_probe", {}), "Aircraft": ("motion.zG", {"altitude0": 30.0, "airspeed0": 60.0})}


def _run(cmd, env=None, cwd=None) -> int:
    return subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, timeout=900).returncode


def main(argv=None):
    ap = argparse.ArgumentParser(prog="host_soak")
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--fmus", help="folder of built FMUs (default: build them into a temporary folder)")
    ap.add_argument("--hosts", default="c,c-bare,fmpy,libcosim,ecos")
    a = ap.parse_args(argv)
    from fmpy import read_model_description
    work = Path(tempfile.mkdtemp(prefix="planing_soak_"))
    fmu_dir = Path(a.fmus) if a.fmus else work / "fmus"
    if not (fmu_dir / "FridsmaB.fmu").exists():
        from planing.fmi.build import build_all
        build_all(fmu_dir)
    hosts = a.hosts.split(",")
    env = dict(os.environ)
    bare = {k: v for k, v in env.items() if not k.startswith("PYTHON")}
    if "c" in hosts or "c-bare" in hosts:
        cc = shutil.which("cc") or shutil.which("gcc")
        host = work / "fmi2_host"
        from planing.fmi.build import FMI2_HEADERS
        subprocess.run([cc, "-O1", f"-I{FMI2_HEADERS}", "-o", str(host), str(ROOT / "tests" / "hosts" / "fmi2_host.c"),
                        "-ldl"], check=True)
        for name, (out, starts) in C_CASES.items():
            fmu = fmu_dir / f"{name}.fmu"
            unz = work / f"unz_{name}"
            with zipfile.ZipFile(fmu) as z:
                z.extractall(unz)
            md = read_model_description(str(fmu))
            vr = {v.name: v.valueReference for v in md.modelVariables}
            sets = [x for k, v in starts.items() for x in (str(vr[k]), repr(float(v)))]
            cmd = [str(host), str(unz / "binaries" / "linux64" / f"{name}.so"), (unz / "resources").as_uri(), md.guid,
                   str(vr[out]), "0.01", "20", *sets]
            for kind, e in (("c", env), ("c-bare", bare)):
                if kind in hosts:
                    codes = [_run(cmd, e) for _ in range(a.runs)]
                    print(json.dumps({"host": kind, "fmu": name, "runs": a.runs,
                                      "nonzero_exits": sum(c != 0 for c in codes),
                                      "codes": sorted(set(codes))}), flush=True)
    if "fmpy" in hosts:
        for fmu in sorted(fmu_dir.glob("*.fmu")):
            if fmu.stem not in ("FridsmaB", "RosenGarme", "Fuselage23", "FuselageRig", "FuselageGlobal5000",
                                "RegularWave", "IrregularSea", "PrescribedMotion", "RigidAircraft", "Aircraft"):
                continue      # one of each kind (the other hulls are the same binary and slave)
            codes = [_run([sys.executable, "-c", FMPY, str(fmu)], env) for _ in range(a.runs)]
            print(json.dumps({"host": "fmpy", "fmu": fmu.stem, "runs": a.runs,
                              "nonzero_exits": sum(c != 0 for c in codes), "codes": sorted(set(codes))}), flush=True)
    if "libcosim" in hosts:
        for name in ("FridsmaB", "Fuselage23", "RegularWave"):
            codes = [_run([sys.executable, "-c", LIBCOSIM, str(fmu_dir / f"{name}.fmu")], env) for _ in range(a.runs)]
            print(json.dumps({"host": "libcosim", "fmu": name, "runs": a.runs,
                              "nonzero_exits": sum(c != 0 for c in codes), "codes": sorted(set(codes))}), flush=True)
    if "ecos" in hosts:
        from planing.fmi.cosim.osp import ecos_environment, export_bundle, load_ecos
        ecospy = load_ecos()        # (its TBB runtime from the tbb wheel where the system has none)
        from planing.fmi.cosim.system import system_from_dict
        from planing.core.geometry import load_hull
        h = load_hull("FridsmaB")
        sysm = system_from_dict({
            "step": 0.01, "stop_time": 0.3, "fmu_dir": str(fmu_dir), "record": ["hull.zG"],
            "components": [{"name": "waves", "fmu": "RegularWave",
                            "parameters": {"height": 0.111 * h.beam, "wavelength": 3 * h.length}},
                           {"name": "hull", "fmu": "FridsmaB", "parameters": {"ramp_time": 1.5}}],
            "connections": [{"from": "waves", "to": "hull", "variables": "wave.*"}]})
        ssp = export_bundle(sysm, work / "bundle")["ssp"]
        exe = Path(ecospy.__file__).parent / "binaries" / "ecos"
        codes = []
        for k in range(a.runs):
            run = work / f"ecos{k}"
            run.mkdir()
            codes.append(_run([str(exe), "simulate", "--path", str(ssp), "--stepSize", "0.01", "--stopTime", "0.3"],
                              ecos_environment(bare), cwd=run))
        print(json.dumps({"host": "ecos", "fmu": "RegularWave+FridsmaB (system.ssp)", "runs": a.runs,
                          "nonzero_exits": sum(c != 0 for c in codes), "codes": sorted(set(codes))}), flush=True)
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
