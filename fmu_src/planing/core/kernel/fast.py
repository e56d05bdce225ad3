"""Floating-point flags of every compiled function of the hot path.

Fast-math without the no-NaN / no-Inf assumptions: the integrators must still see a NaN to stop
a run that left the model's validity.  One set for all, because LLVM inlines a call only
between functions compiled with the same flags (a mismatch cost a factor 2.5 here).

Importing this module also points numba's cache at the package's own place (planing/__init__.py):
every module that defines compiled functions imports it before its first definition.
"""
from ... import configure_numba_cache

configure_numba_cache()     # (every module of compiled functions imports this one before its first)

FAST = {"nsz", "arcp", "contract", "afn", "reassoc"}
