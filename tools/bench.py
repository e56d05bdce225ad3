"""Benchmark the standard case and print JSON: the same as `planing bench` (same flags).
    python tools/bench.py [--dofs 2|3] [--fmu | --verify-grid] [--duration S]
"""
import sys

from planing.app.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
