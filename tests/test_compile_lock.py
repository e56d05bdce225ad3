"""One compile per machine (issue 39, item 2): processes that share a compiled cache and start
together compile a form once; the others wait on its lock and load what it wrote."""
import os
import subprocess
import sys

PROBE = r"""
from planing.core.dynamics import integrators as I
from planing.core.dynamics.model import Model, integrate
from planing.core.geometry import load_hull
from planing.core.sea import WaveComponents
h = load_hull("FridsmaB")
m = Model(h, 40, h.design_speed, WaveComponents.calm())
integrate(m, [-0.035, 0.076, 0.0, 0.0], 0.0, 0.002, 2)
s = I.march.stats
print("STATS", sum(s.cache_hits.values()), sum(s.cache_misses.values()))
from planing.core.simulate import running_attitude       # (other compiled functions, called from Python)
running_attitude(m)
import sys
total = sum(sum(f.stats.cache_misses.values()) for name, mod in list(sys.modules.items())
            if name.startswith("planing") for f in vars(mod).values()
            if hasattr(getattr(f, "stats", None), "cache_misses"))
print("ALL", total)
"""


def test_two_processes_on_an_empty_cache_compile_each_function_once(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    procs = [subprocess.Popen([sys.executable, "-c", PROBE], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for _ in range(2)]
    outs = [p.communicate(timeout=600) for p in procs]
    assert all(p.returncode == 0 for p in procs), [e[-2000:] for _, e in outs]
    stats = [tuple(int(x or 0) for x in next(ln for ln in o.splitlines() if ln.startswith("STATS")).split()[1:])
             for o, _ in outs]
    misses = sorted(m for _, m in stats)
    assert misses == [0, 1], stats           # one compiled the march, the other loaded it
    assert sorted(h for h, _ in stats) == [0, 1], stats
    assert list((tmp_path / "cache").rglob(".compile-*.lock"))
    # and every other compiled function the run reached: all compiled by one process, loaded by the other
    every = sorted(int(next(ln for ln in o.splitlines() if ln.startswith("ALL")).split()[1]) for o, _ in outs)
    assert every[0] == 0 and every[1] > 1, every
