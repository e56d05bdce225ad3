"""Benchmark the standard case and print JSON (same as `planing bench`).
    python tools/bench.py [--fmu | --verify-grid]
"""
import json
import sys

from planing.bench import fmu_bench, main, verify_grid_bench

if __name__ == "__main__":
    if "--fmu" in sys.argv:
        print(json.dumps(fmu_bench(), indent=2))
    elif "--verify-grid" in sys.argv:
        print(json.dumps(verify_grid_bench(), indent=2))
    else:
        print(json.dumps(main(), indent=2))
