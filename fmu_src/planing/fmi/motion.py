"""The PrescribedMotion FMU slave: drives a body through a motion and outputs it with its
derivatives under the names the hull FMU takes in prescribed mode (motion.zG, motion.theta,
motion.zG_dot, motion.theta_dot, motion.zG_ddot, motion.theta_ddot, motion.xG_dot).

The motion is planing.core.prescribed's, the one the native ditching runs use: kind ``steady``,
``constant_velocity``, ``constant_acceleration`` (seed Tables 6.1-6.4) or ``table`` (a motion
table, ``table_file``: the columns time_s, zG_m, theta_deg[, xG_dot_mps], differentiated through
cubic splines, ``smoothing`` > 0 a smoothing spline; ends held).
"""
from __future__ import annotations

import math

from pathlib import Path

import numpy as np

from ..core.checks import DefinitionError
from ..core.constants import PITCH_LIMIT
from ..core.kernel.layout import HEAVE_PITCH_LAYOUT as LAYOUT
from ..core.prescribed import ACCELERATIONS, KINDS, STATE, PrescribedMotion, read_motion_table
from .base import PlaningSlave

SPEED_NOT_SET = -1.0   # xG_dot's start value: "not given", refused at initialisation

# the motion.* outputs, named as the body FMUs' motion inputs: state, accelerations, forward speed
MOTION = [(n, u) for n, u, _ in LAYOUT.columns[:3 * LAYOUT.n]] + [("xG_dot", "m/s")]
UNIT = {"m": "m", "rad": "rad", "m/s": "m/s", "rad/s": "rad/s", "m/s^2": "m/s2", "rad/s^2": "rad/s2"}
# where each output is in the prescribed motion's (y, qdd): (0 y | 1 qdd, position)
_FROM = {n: (1, ACCELERATIONS.index(n)) if n in ACCELERATIONS else (0, STATE.index(n)) for n, _ in MOTION}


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
        self.prescribed = None
        self._at = None          # the time the outputs were computed for
        P = self.param
        P("string", "kind", "kind", choices=set(KINDS), description="steady | constant_velocity | constant_acceleration | table")
        # the ranges of a ditching's [motion] (planing.core.fuselage): up to 1000 m, 50 m/s, 50 m/s^2
        P("real", "zG0", "zG0", unit="m", lo=-1000.0, hi=100.0, description="initial CG position, z down")
        P("real", "theta0", "theta0", unit="rad", lo=-PITCH_LIMIT, hi=PITCH_LIMIT, description="trim")
        P("real", "zG_dot0", "zG_dot0", unit="m/s", lo=-50.0, hi=50.0, description="initial vertical velocity, + down")
        P("real", "zG_ddot0", "zG_ddot0", unit="m/s2", lo=-50.0, hi=50.0, description="vertical acceleration, + down")
        P("real", "xG_dot", "xG_dot", unit="m/s", lo=SPEED_NOT_SET, hi=200.0, description="forward speed, required (>= 0 m/s; 0 for a vertical "
          "drop): the start value -1 refuses initialisation, so that a wiring that forgets it does not run the "
          "body at rest (kind = table with an xG_dot column: not needed)")
        P("string", "table_file", "table_file", description="CSV: time_s, zG_m, theta_deg[, xG_dot_mps] (kind = table)")
        P("real", "smoothing", "smoothing", lo=0.0, description="spline smoothing lambda; 0 = interpolate")
        self.values = np.zeros(len(MOTION))
        for j, (name, unit) in enumerate(MOTION):
            self.declare("real", f"motion.{name}", "output", unit=UNIT.get(unit, unit), description=f"prescribed {name}",
                         getter=lambda j=j: float(self._motion()[j]))

    def exit_initialization_mode(self):
        self.initialise(self._load_table)

    def _load_table(self):
        table = None
        if self.kind == "table":
            p = Path(self.table_file)
            if not p.is_absolute() and not p.exists() and self.resources:
                p = Path(self.resources) / p
            table = read_motion_table(p, "table_file", self.smoothing)
        self._at = None
        self.prescribed = PrescribedMotion(self.kind, self.zG0, self.theta0, self.xG_dot, self.zG_dot0, self.zG_ddot0,
                                           table)
        if not self.prescribed.speed_given_by_table:
            self._check_speed()

    def _check_speed(self):
        if self.xG_dot == SPEED_NOT_SET:
            raise DefinitionError("xG_dot is not set: the forward speed is required (m/s >= 0; 0 for a vertical "
                                  "drop); PrescribedMotion does not assume rest")
        if not (math.isfinite(self.xG_dot) and self.xG_dot >= 0.0):
            raise DefinitionError(f"xG_dot = {self.xG_dot!r}: must be a finite speed >= 0 m/s")

    def _motion(self):
        v = self.values
        pm = self.prescribed
        if pm is None:      # before initialisation: the motion of the parameters as they are (a table's: held)
            if self.kind not in KINDS:
                return v
            pm = PrescribedMotion("steady" if self.kind == "table" else self.kind, self.zG0, self.theta0, self.xG_dot,
                                  self.zG_dot0, self.zG_ddot0)
        elif self._at == self.time:       # (the outputs are read one by one: once per time)
            return v
        motion = pm.at(self.time)
        self._at = self.time if pm is self.prescribed else None
        for j, (name, _) in enumerate(MOTION):
            which, k = _FROM[name]
            v[j] = motion[which][k]
        return v

    def do_step(self, current_time, step_size):
        if self.blocked():
            return self.discard(self.blocked())
        self.time = current_time + step_size
        return True
