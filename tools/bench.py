"""Benchmark the standard case and print JSON (same as `planing bench`).
    python tools/bench.py [--fmu]
"""
import json
import sys

from planing.bench import main

if __name__ == "__main__":
    print(json.dumps(main(), indent=2))
