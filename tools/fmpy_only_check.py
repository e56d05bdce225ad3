"""Every FMU of the project in plain fmpy, in a virtual environment that has fmpy and nothing else
(issue 41's check): each FMU's defaults (its DefaultExperiment, no start value set) run --runs times
there, and once in the project's environment; the two must end alike (both reach the stop time, or
both are refused at the same call with the same reason) with the same values, to 1e-12 of each
column's scale (a kernel freshly compiled in a process rounds a few outputs differently, ~1e-15
relative, from the same kernel loaded from the cache; the maximum difference is printed).

    .venv/bin/python tools/fmpy_only_check.py [--runs 5] [--only FridsmaB RegularWave]

The venv is made without pip (tests/harness.venv_with_only: fmpy and what it needs linked in, no
network).  There the FMUs' packages are missing, so each runs out of process.  One JSON line per
FMU, then a summary; exit 0 when every FMU agreed in every run.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

RUN = r"""
import json, sys, fmpy
try:
    r = fmpy.simulate_fmu(sys.argv[1])
    print("RESULT " + json.dumps({"ok": True, "columns": {n: r[n].tolist() for n in r.dtype.names}}))
except Exception as e:
    print("RESULT " + json.dumps({"ok": False, "error": str(e)}))
"""


def _difference(got: dict, ref: dict) -> float:
    """The largest difference of a column from the reference's, relative to the column's scale."""
    out = 0.0
    for k, v in ref.items():
        scale = max(max(abs(x) for x in v), 1e-300)
        out = max(out, max(abs(a - b) for a, b in zip(v, got.get(k, v))) / scale)
    return out


def _close(got, ref, rel=1e-12) -> bool:
    return got is not None and set(got) == set(ref) and all(len(got[k]) == len(v) for k, v in ref.items()) \
        and _difference(got, ref) <= rel


def run(python: str, fmu: Path) -> tuple[int, dict]:
    p = subprocess.run([python, "-c", RUN, str(fmu)], capture_output=True, text=True, timeout=1800)
    line = next((x for x in p.stdout.splitlines() if x.startswith("RESULT ")), None)
    return p.returncode, (json.loads(line[len("RESULT "):]) if line else {"ok": False, "error": p.stderr[-500:]})


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--only", nargs="*")
    args = ap.parse_args(argv)
    from harness import venv_with_only
    from planing.fmi.build import build_all
    failed = []
    with tempfile.TemporaryDirectory(prefix="planing_fmpy_only_") as d:
        fmus = build_all(Path(d) / "fmus", only=args.only or None)
        py = str(venv_with_only(Path(d) / "venv", "fmpy"))
        for fmu in sorted(fmus):
            rc_ref, ref = run(sys.executable, fmu)
            rows = [run(py, fmu) for _ in range(args.runs)]
            agree = [rc == 0 and got["ok"] == ref["ok"] and (_close(got.get("columns"), ref["columns"]) if ref["ok"]
                                                            else got.get("error") == ref.get("error"))
                     for rc, got in rows]
            line = {"fmu": fmu.stem, "project_env": "ran to its stop time" if ref["ok"] else f"refused: {ref['error']}",
                    "fmpy_only_runs_agreeing": f"{sum(agree)} of {len(rows)}",
                    "exits": [rc for rc, _ in rows]}
            if ref["ok"]:
                line["points"] = len(next(iter(ref["columns"].values())))
                line["max_relative_difference"] = max((_difference(got["columns"], ref["columns"])
                                                       for _, got in rows if got.get("columns")), default=None)
            if not all(agree):
                failed.append(fmu.stem)
                for rc, got in rows:        # what differs, for the first run that disagrees
                    if ref["ok"] and got.get("columns") and got["columns"] != ref["columns"]:
                        line["differing_columns"] = {
                            k: max(abs(a - b) for a, b in zip(v, got["columns"].get(k, v)))
                            for k, v in ref["columns"].items() if got["columns"].get(k) != v}
                        break
            print(json.dumps(line), flush=True)
    print(json.dumps({"summary": {"fmus": len(fmus), "disagreeing": failed}}))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
