"""The one table of the model's options: name, type, default, allowed range or choices, unit,
description and the seed equation each belongs to.

Every path that takes options is made from this table: :class:`ModelOptions` (validation),
the scenario parser (``[model]`` keys), the hull FMU's parameters (declared from it, with the
same bounds) and the verification master's mapping (:func:`fmu_parameters`).  A value outside
the allowed range is refused with the field's name and the range, in every path alike.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from .checks import DefinitionError
from .dynamics.integrators import METHODS
from .hydro.laws import CM_LAWS, DMDX_METHODS


@dataclass(frozen=True)
class Option:
    name: str                   # scenario key ([model] table) and ModelOptions / FMU name
    kind: str                   # "real" | "integer" | "boolean" | "choice"
    default: object
    description: str
    seed: str = ""              # the seed equation(s) it belongs to
    unit: str = ""              # SI unit of a real
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple = ()
    fmu: str | None = None      # FMU parameter name, where it differs from name

    @property
    def fmu_name(self) -> str:
        return self.fmu or self.name

    def allowed(self) -> str:
        if self.kind == "boolean":
            return "true or false"
        if self.kind == "choice":
            return f"one of {list(self.choices)}"
        what = "an integer" if self.kind == "integer" else "a finite number"
        b = []
        if self.lo is not None:
            b.append(f"{'>' if self.lo_open else '>='} {self.lo:g}")
        if self.hi is not None:
            b.append(f"{'<' if self.hi_open else '<='} {self.hi:g}")
        return what + (" " + " and ".join(b) if b else "") + (f" {self.unit}" if self.unit else "")

    def check(self, value, where: str = ""):
        """The value converted to the option's type, or DefinitionError naming the field."""
        field_name = f"{where}.{self.name}" if where else self.name
        ok = True
        if self.kind == "boolean":
            ok = isinstance(value, bool)
        elif self.kind == "choice":
            ok = isinstance(value, str) and value in self.choices
        else:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                ok = False
            elif self.kind == "integer" and not (isinstance(value, int) or float(value).is_integer()):
                ok = False
            elif not math.isfinite(value):
                ok = False
            else:
                v = float(value)
                if self.lo is not None and (v < self.lo or (self.lo_open and v == self.lo)):
                    ok = False
                if self.hi is not None and (v > self.hi or (self.hi_open and v == self.hi)):
                    ok = False
            if ok:
                value = int(value) if self.kind == "integer" else float(value)
        if not ok:
            raise DefinitionError(f"{field_name} = {value!r}: must be {self.allowed()}")
        return value


# physics options of the strip model (ModelOptions fields)
MODEL_OPTIONS = (
    Option("cm_law", "choice", "payne", "added-mass coefficient law of the wedge section",
           "3.14-3.16, B.10 (Zarnick Cm = 1, Payne 3.16, Vorus, Faltinsen)", choices=tuple(CM_LAWS)),
    Option("k_ar", "real", 0.0, "Vorus' added-mass correction factor K_AR (cm_law = vorus)", "B.3.1", lo=0.0, hi=1.0),
    Option("cdc", "real", 1.33, "cross-flow drag coefficient C_Dc (Keuning 1.33, Zarnick 1.0)", "3.31",
           lo=0.0, hi=3.0, hi_open=True),
    Option("abf", "real", 0.5, "buoyancy coefficient a_bf", "3.33", lo=0.0, hi=1.0),
    Option("transom_correction", "boolean", True, "Garme's near-transom correction C_tr on every sectional term",
           "3.9"),
    Option("dmdx", "choice", "continuous", "d(m_a V)/dx' by differentiation along the keel or Zarnick's "
           "integration by parts", "B.11-B.13", choices=tuple(DMDX_METHODS)),
    Option("ramp_time", "real", 0.0, "wave amplitude ramp duration (raised cosine); 0 = none", "", unit="s", lo=0.0),
)

# numerics of a run (the scenario's [model] table, the FMU's parameters)
NUMERICS = (
    Option("ns", "integer", 80, "number of sections Ns", "3.3 (Tables 3.3-3.8)", lo=10, hi=2000, fmu="Ns"),
    Option("dt", "real", 0.002, "time step of the integrator", "3.3 (Tables 3.3-3.8)", unit="s", lo=0.0, hi=0.05,
           lo_open=True),
    Option("integrator", "choice", "rk4", "time integrator", "B.8", choices=tuple(METHODS)),
    Option("tolerance", "real", 0.0, "rkm/rkf45 step halving tolerance; 0 = fixed step", "B.8.5", lo=0.0, hi=1.0,
           hi_open=True),
)

OPTIONS = {o.name: o for o in MODEL_OPTIONS + NUMERICS}


@dataclass
class ModelOptions:
    """Run options of the strip model.  Defaults are the seed's present model (ch. 3), from the
    options table; ``drag_lever``, ``force_ext`` and ``moment_ext`` are run inputs, not options."""
    cm_law: str = "payne"
    k_ar: float = 0.0
    cdc: float = 1.33
    abf: float = 0.5
    transom_correction: bool = True
    dmdx: str = "continuous"
    ramp_time: float = 0.0
    drag_lever: float | None = None  # m below the CG; default the VCG (line of action on the keel)
    force_ext: float = 0.0           # N, + down
    moment_ext: float = 0.0          # N m, bow-up +

    def validated(self, where: str = "") -> "ModelOptions":
        for o in MODEL_OPTIONS:
            setattr(self, o.name, o.check(getattr(self, o.name), where))
        return self

    def replaced(self, **kw) -> "ModelOptions":
        return replace(self, **kw).validated()

    def table(self) -> dict:
        """The table options as a dict (summaries, FMU parameters)."""
        return {o.name: getattr(self, o.name) for o in MODEL_OPTIONS}


assert [f.name for f in fields(ModelOptions)][:len(MODEL_OPTIONS)] == [o.name for o in MODEL_OPTIONS]
assert all(getattr(ModelOptions(), o.name) == o.default for o in MODEL_OPTIONS)


def options_from_table(t: dict, where: str = "model") -> ModelOptions:
    """ModelOptions from a scenario's [model] table (keys of MODEL_OPTIONS; the rest is ignored
    here: the caller has refused unknown keys)."""
    kw = {o.name: o.check(t[o.name], where) for o in MODEL_OPTIONS if o.name in t}
    return ModelOptions(**kw).validated(where)


def fmu_parameters(options: ModelOptions) -> dict:
    """The hull FMU's parameter values for these options (the verification master's mapping)."""
    return {o.fmu_name: getattr(options, o.name) for o in MODEL_OPTIONS}
