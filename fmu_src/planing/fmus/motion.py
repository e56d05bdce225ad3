"""The PrescribedMotion FMU slave: drives a body through a motion and outputs it with its
derivatives under the names the hull FMU takes in prescribed mode (motion.zG, motion.theta,
motion.zG_dot, motion.theta_dot, motion.zG_ddot, motion.theta_ddot, motion.xG_dot).

kind ``steady``: fixed zG0, theta0 at forward speed xG_dot (seed Table 6.1);
``constant_velocity``: zG = zG0 + zG_dot0 t (Table 6.2); ``constant_acceleration``:
zG = zG0 + zG_dot0 t + zG_ddot0 t^2/2 (Tables 6.3-6.4); ``table``: a CSV file with columns
time, zG, theta [, xG_dot] (SI, radians), differentiated smoothly through a cubic spline
(``smoothing`` = 0: interpolating; > 0: scipy's smoothing spline with that lambda), ends held.
"""
from __future__ import annotations

import math

from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline, make_smoothing_spline

from ..checks import DefinitionError, read_csv_table
from ..constants import PITCH_LIMIT
from ..kernel.layout import HEAVE_PITCH_LAYOUT as LAYOUT
from .base import PlaningSlave

SPEED_NOT_SET = -1.0   # xG_dot's start value: "not given", refused at initialisation

# the motion.* outputs, named as the body FMUs' motion inputs: state, accelerations, forward speed
MOTION = [(n, u) for n, u, _ in LAYOUT.columns[:3 * LAYOUT.n]] + [("xG_dot", "m/s")]
UNIT = {"m": "m", "rad": "rad", "m/s": "m/s", "rad/s": "rad/s", "m/s^2": "m/s2", "rad/s^2": "rad/s2"}

KINDS = {"steady", "constant_velocity", "constant_acceleration", "table"}


def read_motion_table(path: Path) -> dict[str, np.ndarray]:
    """Read a motion CSV (header: time, zG, theta[, xG_dot]); lines starting with # are comments."""
    cols = read_csv_table(path, "table_file", ("time", "zG", "theta"), optional=("xG_dot",), min_rows=4)
    t = cols["time"]
    if not np.all(np.diff(t) > 0):
        raise DefinitionError(f"table_file {str(path)!r}: time must be strictly increasing")
    return cols


class PrescribedMotionSlave(PlaningSlave):
    """Prescribed rigid-body motion (heave, pitch, forward speed) and its derivatives."""

    FEEDTHROUGH = False       # the outputs change in doStep only

    STATE = ("time",)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "Prescribed motion: drops, steady, or a smoothed table; outputs motion.* for a body FMU"
        self.kind = "steady"
        self.zG0 = 0.0
        self.theta0 = 0.0
        self.zG_dot0 = 0.0
        self.zG_ddot0 = 0.0
        self.xG_dot = SPEED_NOT_SET
        self.table_file = ""
        self.smoothing = 0.0
        self.time = 0.0
        self.splines = None
        P = self.param
        P("string", "kind", "kind", choices=KINDS, description="steady | constant_velocity | constant_acceleration | table")
        # the ranges of a ditching's [motion] (planing.ditching.fuselage): up to 1000 m, 50 m/s, 50 m/s^2
        P("real", "zG0", "zG0", unit="m", lo=-1000.0, hi=100.0, description="initial CG position, z down")
        P("real", "theta0", "theta0", unit="rad", lo=-PITCH_LIMIT, hi=PITCH_LIMIT, description="trim")
        P("real", "zG_dot0", "zG_dot0", unit="m/s", lo=-50.0, hi=50.0, description="initial vertical velocity, + down")
        P("real", "zG_ddot0", "zG_ddot0", unit="m/s2", lo=-50.0, hi=50.0, description="vertical acceleration, + down")
        P("real", "xG_dot", "xG_dot", unit="m/s", lo=SPEED_NOT_SET, hi=200.0, description="forward speed, required (>= 0 m/s; 0 for a vertical "
          "drop): the start value -1 refuses initialisation, so that a wiring that forgets it does not run the "
          "body at rest (kind = table with an xG_dot column: not needed)")
        P("string", "table_file", "table_file", description="CSV: time, zG, theta[, xG_dot] (kind = table)")
        P("real", "smoothing", "smoothing", lo=0.0, description="spline smoothing lambda; 0 = interpolate")
        self.values = np.zeros(len(MOTION))
        for j, (name, unit) in enumerate(MOTION):
            self.declare("real", f"motion.{name}", "output", unit=UNIT.get(unit, unit), description=f"prescribed {name}",
                         getter=lambda j=j: float(self._motion()[j]))
        self.at = {name: j for j, (name, _) in enumerate(MOTION)}

    def exit_initialization_mode(self):
        self.initialise(self._load_table)

    def _load_table(self):
        if self.kind != "table":
            self._check_speed()
            return
        p = Path(self.table_file)
        if not p.is_absolute() and not p.exists() and self.resources:
            p = Path(self.resources) / p
        cols = read_motion_table(p)
        t = cols["time"]
        fit = (lambda y: CubicSpline(t, y)) if self.smoothing == 0 else (
            lambda y: make_smoothing_spline(t, y, lam=self.smoothing))
        self.splines = {k: fit(cols[k]) for k in ("zG", "theta")}
        self.t_range = (t[0], t[-1])
        self.speed_col = cols.get("xG_dot")
        self.t_table = t
        if self.speed_col is None:
            self._check_speed()

    def _check_speed(self):
        if self.xG_dot == SPEED_NOT_SET:
            raise DefinitionError("xG_dot is not set: the forward speed is required (m/s >= 0; 0 for a vertical "
                                  "drop); PrescribedMotion does not assume rest")
        if not (math.isfinite(self.xG_dot) and self.xG_dot >= 0.0):
            raise DefinitionError(f"xG_dot = {self.xG_dot!r}: must be a finite speed >= 0 m/s")

    def _motion(self):
        t = self.time
        v = self.values
        at = self.at
        if self.kind == "table" and self.splines is not None:
            tc = min(max(t, self.t_range[0]), self.t_range[1])
            inside = self.t_range[0] <= t <= self.t_range[1]
            for k in ("zG", "theta"):
                s = self.splines[k]
                v[at[k]] = s(tc)
                v[at[k + "_dot"]] = s.derivative(1)(tc) if inside else 0.0
                v[at[k + "_ddot"]] = s.derivative(2)(tc) if inside else 0.0
            v[at["xG_dot"]] = np.interp(tc, self.t_table, self.speed_col) if self.speed_col is not None else self.xG_dot
            return v
        a = self.zG_ddot0 if self.kind == "constant_acceleration" else 0.0
        w = self.zG_dot0 if self.kind in ("constant_velocity", "constant_acceleration") else 0.0
        v[at["zG"]] = self.zG0 + w * t + 0.5 * a * t * t
        v[at["theta"]] = self.theta0
        v[at["zG_dot"]] = w + a * t
        v[at["theta_dot"]] = 0.0
        v[at["zG_ddot"]] = a
        v[at["theta_ddot"]] = 0.0
        v[at["xG_dot"]] = self.xG_dot
        return v

    def do_step(self, current_time, step_size):
        if self.blocked():
            return self.discard(self.blocked())
        self.time = current_time + step_size
        return True
