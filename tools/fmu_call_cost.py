"""What a host pays per FMI call, in process and out of process (issue 41, item 1).

The FMUs run their model in the host's Python when it can (PLANING_FMU_PROCESS=in) or in a worker
process over a socket (out).  This prints, for a wave generator (a step of almost no work) and a
hull (Fridsma B, 9 sections, RK4), the wall time of one communication step as a host makes it
(fmi2DoStep, then fmi2GetReal of 4 outputs) and of one fmi2GetReal alone, median of 5 repeats,
driven from fmpy in this Python.

    .venv/bin/python tools/fmu_call_cost.py [--steps 2000]
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

OUTPUTS = {"RegularWave": ["eta_probe", "wave.a[1]", "wave.omega[1]", "wave.k[1]"],
           "FridsmaB": ["zG", "theta", "a_cg", "a_bow"]}


def _instance(fmu: Path, name: str):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return s, [vr[n] for n in OUTPUTS[fmu.stem]]


def measure(fmu: Path, process: str, steps: int) -> tuple[float, float]:
    """(microseconds per doStep + getReal of 4, per getReal of 4 alone), median of 5 repeats."""
    os.environ["PLANING_FMU_PROCESS"] = process
    s, vrs = _instance(fmu, f"cost-{process}")
    h, t = 0.001, 0.0
    for _ in range(50):              # warm: the first steps load the kernel
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    per_step, per_get = [], []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(steps):
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            s.getReal(vrs)
            t += h
        per_step.append((time.perf_counter() - t0) / steps * 1e6)
        t0 = time.perf_counter()
        for _ in range(steps):
            s.getReal(vrs)
        per_get.append((time.perf_counter() - t0) / steps * 1e6)
    s.terminate()
    s.freeInstance()
    return statistics.median(per_step), statistics.median(per_get)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=2000, help="steps per repeat (default 2000)")
    args = ap.parse_args(argv)
    from planing.fmi.build import build_all
    with tempfile.TemporaryDirectory() as d:
        fmus = build_all(d, only=list(OUTPUTS))
        print(f"{'FMU':12s} {'path':5s} {'doStep+getReal(4) us':>21s} {'getReal(4) us':>14s}")
        rows = {}
        for fmu in sorted(fmus):
            for process in ("in", "out"):
                rows[fmu.stem, process] = measure(fmu, process, args.steps)
                step, get = rows[fmu.stem, process]
                print(f"{fmu.stem:12s} {process:5s} {step:21.1f} {get:14.1f}", flush=True)
        for name in OUTPUTS:
            (si, gi), (so, go) = rows[name, "in"], rows[name, "out"]
            print(f"{name}: out of process costs {so - si:.1f} us more per step ({so / si:.2f}x), "
                  f"{go - gi:.1f} us more per getReal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
