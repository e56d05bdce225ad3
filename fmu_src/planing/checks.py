"""Validation helpers shared by every reader of user input (body files, scenarios, FMU
parameters, the command line): refuse a value naming the field and the allowed range."""
from __future__ import annotations

import math


class DefinitionError(ValueError):
    """A body, sea, scenario or option names a field outside its allowed range."""


def require(ok: bool, field_name: str, value, allowed: str):
    if not ok:
        raise DefinitionError(f"{field_name} = {value!r}: must be {allowed}")


def finite_number(table: dict, key: str, where: str, *, default=None, lo=None, hi=None,
                  lo_open=True, hi_open=True):
    """Read table[key] as a finite float in (lo, hi) (bounds open unless told), naming the field."""
    name = f"{where}.{key}"
    if key not in table:
        if default is None:
            raise DefinitionError(f"{name} is missing")
        return float(default)
    v = table[key]
    require(isinstance(v, (int, float)) and not isinstance(v, bool), name, v, "a number")
    v = float(v)
    require(math.isfinite(v), name, v, "finite")
    if lo is not None:
        require(v > lo if lo_open else v >= lo, name, v, f"{'>' if lo_open else '>='} {lo}")
    if hi is not None:
        require(v < hi if hi_open else v <= hi, name, v, f"{'<' if hi_open else '<='} {hi}")
    return v
