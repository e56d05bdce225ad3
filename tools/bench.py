"""Benchmark the standard case and print JSON (same as `planing bench`).
    python tools/bench.py [--fmu]
"""
import json
import sys

from planing.bench import fmu_bench, main

if __name__ == "__main__":
    print(json.dumps(fmu_bench() if "--fmu" in sys.argv else main(), indent=2))
