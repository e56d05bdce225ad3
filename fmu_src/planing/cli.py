"""Command line: ``planing run SCENARIO.toml [-o DIR]`` and ``planing bench``."""
from __future__ import annotations

import argparse
import math
import json
import sys
from pathlib import Path

from .geometry import DefinitionError


def _output_dir(args) -> Path:
    """The output folder (-o, default out/<scenario name>): refused when it names a file."""
    out = Path(args.output) if args.output else Path("out") / Path(args.scenario).stem
    if out.exists() and not out.is_dir():
        raise DefinitionError(f"-o {str(out)!r}: must be a folder (it names an existing file, which is not "
                              "overwritten)")
    return out


def _run(args) -> int:
    from .dynamics.model import SimulationInvalid
    from .scenario import load_scenario
    from .studies import run_scenario

    sc = load_scenario(args.scenario)
    out = _output_dir(args)
    from .cosim.master import CosimError
    try:
        summary = run_scenario(sc, out)
    except (SimulationInvalid, CosimError) as e:
        print(f"planing: {e}", file=sys.stderr)
        return 3
    print(json.dumps({k: summary[k] for k in summary if k in ("kind", "hull", "speed_mps", "running_attitude")}, indent=1))
    print(f"results in {out}/ (summary.json, data .nc/.csv, plots .png)")
    return 0


def _verify(args) -> int:
    from .scenario import load_scenario
    from .verification.verify import verify

    sc = load_scenario(args.scenario)
    if sc.kind != "verify":
        raise DefinitionError(f"scenario.kind = {sc.kind!r}: planing verify needs kind = \"verify\"")
    if args.workers is not None and not 1 <= args.workers <= 256:
        raise DefinitionError(f"--workers {args.workers}: must be an integer in [1, 256]")
    if args.scheduler is not None and not args.scheduler.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
        raise DefinitionError(f"--scheduler {args.scheduler!r}: must be a Dask scheduler address, tcp://host:port")
    out = _output_dir(args)
    s = verify(sc, out, scheduler=args.scheduler, workers=args.workers)
    print(json.dumps({"recommendation": s["recommendation"], "grid_wall_s": s["grid_wall_s"]}, indent=1))
    print(f"results in {out}/ (summary.json, verification.nc, table_*.csv, error_pareto_*.png)")
    return 0


def _fmu(args) -> int:
    from .fmus.build import main as build_main

    build_main(args.rest)
    return 0


def _bench(args) -> int:
    if not (math.isfinite(args.duration) and 0 < args.duration <= 1e4):
        raise DefinitionError(f"bench --duration = {args.duration!r}: must be a number in (0, 1e4] s")
    from .bench import fmu_bench
    from .bench import main as bench_main

    from .bench import verify_grid_bench

    if args.verify_grid:
        r = verify_grid_bench()
    elif args.ditching:
        from .bench import ditching_bench, ditching_fmu_bench
        r = ditching_fmu_bench() if args.fmu else ditching_bench()
    else:
        r = fmu_bench(duration=args.duration) if args.fmu else bench_main(duration=args.duration, dofs=args.dofs)
    print(json.dumps(r, indent=2))
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="planing", description="Strip-theory planing-hull simulations")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scenario file (calm-water sweep, RAO sweep, regular or irregular run, "
                       "ditching, 2D section drop)")
    r.add_argument("scenario")
    r.add_argument("-o", "--output", help="output directory (default out/<scenario name>)")
    r.set_defaults(func=_run)
    v = sub.add_parser("verify", help="the Ns/dt verification study of a scenario (kind = verify)")
    v.add_argument("scenario")
    v.add_argument("-o", "--output", help="output directory (default out/<scenario name>)")
    v.add_argument("--scheduler", help="Dask scheduler address, tcp://host:port (default: a local process pool)")
    v.add_argument("--workers", type=int, help="local worker processes (default: the number of cores)")
    v.set_defaults(func=_verify)
    f = sub.add_parser("fmu", help="FMU tools: planing fmu build [-o DIR] [--sections K] [--only NAME ...]")
    f.add_argument("action", choices=["build"])
    f.add_argument("rest", nargs=argparse.REMAINDER)
    f.set_defaults(func=_fmu)
    b = sub.add_parser("bench", help="benchmark the standard case; prints JSON")
    b.add_argument("--duration", type=float, default=100.0, help="simulated seconds (default 100)")
    b.add_argument("--fmu", action="store_true", help="the standard case through the hull FMU in fmpy")
    b.add_argument("--verify-grid", action="store_true", help="the full 5 x 5 verification grid of the standard case")
    b.add_argument("--dofs", type=int, choices=(2, 3), default=2, help="2: heave-pitch; 3: heave-roll-pitch")
    b.add_argument("--ditching", action="store_true", help="the seed's Table 6.4 fuselage case (prescribed and free; "
                   "with --fmu: through the Fuselage FMU in fmpy)")
    b.set_defaults(func=_bench)
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except DefinitionError as e:
        print(f"planing: invalid input: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
