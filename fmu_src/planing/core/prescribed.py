"""The one prescribed rigid-body motion: its kinds, its motion-table file and its kinematics, used
by the native ditching runs (``planing.core.fuselage``, a scenario's ``[motion]``), the
PrescribedMotion FMU (``planing.fmi.motion``) and, through the motion inputs it drives, the body
FMUs in prescribed mode.

The state is the surge-heave-pitch one (``planing.core.kernel.layout``, SURGE_HEAVE_PITCH):
y = [xG, zG, theta, xG_dot, zG_dot, theta_dot] and qdd = [xG_ddot, zG_ddot, theta_ddot], SI, z
down +, theta bow-up +, xG forward + from its value 0 at t = 0.

Kinds (seed Tables 6.1-6.4):

- ``steady``: zG = zG0, theta = theta0, at forward speed xG_dot (Table 6.1: the CG at the water).
- ``constant_velocity``: zG = zG0 + zG_dot0 t (Table 6.2).
- ``constant_acceleration``: zG = zG0 + zG_dot0 t + zG_ddot0 t^2 / 2 (Tables 6.3-6.4, from rest).
- ``table``: a motion table (:func:`read_motion_table`): zG(t), theta(t) and, when the table has
  it, xG_dot(t), through cubic splines (``smoothing`` 0: interpolating; > 0: scipy's smoothing
  spline with that lambda), differentiated for the rates and accelerations; outside the table's
  times the motion is held at its end values, at rest in heave and pitch.

The seed's names for its drop cases (``constant_drop``, ``accelerated_drop``,
``accelerated_drop_forward``) are a scenario's words for these kinds: :data:`SEED_CASES`.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .checks import DefinitionError, read_csv_table
from .kernel.layout import StateLayout, SURGE_HEAVE_PITCH

# the positions of (y, qdd) below: the surge-heave-pitch layout's, checked here against it
STATE = ("xG", "zG", "theta", "xG_dot", "zG_dot", "theta_dot")
ACCELERATIONS = ("xG_ddot", "zG_ddot", "theta_ddot")
_LAYOUT = StateLayout(SURGE_HEAVE_PITCH)
assert tuple(_LAYOUT.state_names) == STATE and tuple(_LAYOUT.acceleration_names) == ACCELERATIONS

KINDS = ("steady", "constant_velocity", "constant_acceleration", "table")
SEED_CASES = {"constant_drop": "constant_velocity", "accelerated_drop": "constant_acceleration",
              "accelerated_drop_forward": "constant_acceleration"}

# the motion table's columns: SI with the unit in the name, the pitch in degrees (a file is an edge)
TABLE_COLUMNS = ("time_s", "zG_m", "theta_deg")
TABLE_OPTIONAL = ("xG_dot_mps",)
_OLD_HEADER = {"time", "zG", "theta"}     # the PrescribedMotion FMU's table before the one vocabulary


@dataclass(frozen=True)
class MotionTable:
    """A motion table's splines: zG (m), theta (rad), xG_dot (m/s, None: not in the table) of t (s)."""
    t: np.ndarray
    zG: object
    theta: object
    xG_dot: object | None
    xG: object | None          # the antiderivative of xG_dot from the table's first time

    @property
    def t_start(self) -> float:
        return float(self.t[0])

    @property
    def t_end(self) -> float:
        return float(self.t[-1])


def read_motion_table(path, field: str, smoothing: float = 0.0) -> MotionTable:
    """Read a motion CSV (header ``time_s, zG_m, theta_deg[, xG_dot_mps]``; lines starting with #
    are comments; at least 4 rows, time strictly increasing) into its splines.  Refused with
    DefinitionError naming ``field``."""
    from scipy.interpolate import CubicSpline, make_smoothing_spline
    try:
        cols = read_csv_table(path, field, TABLE_COLUMNS, optional=TABLE_OPTIONAL, min_rows=4)
    except DefinitionError as e:
        header = _header_of(path)
        if header is not None and _OLD_HEADER <= set(header):
            raise DefinitionError(f"{field} = {str(path)!r}: the columns time, zG, theta (rad) are the old header: "
                                  f"a motion table has the columns {', '.join(TABLE_COLUMNS)}[, xG_dot_mps] (s, m, "
                                  "deg, m/s)") from None
        raise e from None
    t = cols["time_s"]
    if not np.all(np.diff(t) > 0):
        raise DefinitionError(f"{field} = {str(path)!r}: time_s must be strictly increasing")
    fit = (lambda y: CubicSpline(t, y)) if smoothing == 0 else (lambda y: make_smoothing_spline(t, y, lam=smoothing))
    xd = CubicSpline(t, cols["xG_dot_mps"]) if "xG_dot_mps" in cols else None
    return MotionTable(t, fit(cols["zG_m"]), fit(np.radians(cols["theta_deg"])), xd,
                       xd.antiderivative() if xd is not None else None)


def _header_of(path):
    """The table's header names, read from its first 64 KiB of a regular file only (never the
    whole file, never a device or a FIFO), or None."""
    from .checks import check_input_file
    try:
        with open(check_input_file(path, "motion.table"), "rb") as f:
            text = f.read(64 * 1024).decode("utf-8", errors="replace")
    except (DefinitionError, OSError):
        return None
    for line in text.splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            return [h.strip() for h in line.split(",")]
    return None


@dataclass(frozen=True)
class PrescribedMotion:
    """A prescribed surge-heave-pitch motion (module docstring): ``at(t)`` gives (y, qdd)."""
    kind: str
    zG0: float = 0.0           # m, z down
    theta0: float = 0.0        # rad
    xG_dot: float = 0.0        # m/s (a table's xG_dot_mps column replaces it)
    zG_dot0: float = 0.0       # m/s, down +
    zG_ddot0: float = 0.0      # m/s^2, down +
    table: MotionTable | None = None

    def __post_init__(self):
        if self.kind not in KINDS:
            raise DefinitionError(f"kind = {self.kind!r}: must be one of {list(KINDS)}")
        if (self.kind == "table") != (self.table is not None):
            raise DefinitionError("table: a motion table is given with kind = 'table', and only then")

    def at(self, t: float):
        """(y, qdd) at time t (s)."""
        if self.kind == "table":
            return self._table_at(t)
        a = self.zG_ddot0 if self.kind == "constant_acceleration" else 0.0
        w = self.zG_dot0 if self.kind in ("constant_velocity", "constant_acceleration") else 0.0
        return (np.array([self.xG_dot * t, self.zG0 + w * t + 0.5 * a * t * t, self.theta0, self.xG_dot, w + a * t, 0.0]),
                np.array([0.0, a, 0.0]))

    def _table_at(self, t: float):
        tb = self.table
        tc = min(max(t, tb.t_start), tb.t_end)
        inside = tb.t_start <= t <= tb.t_end
        d1 = (lambda s: float(s(tc, 1))) if inside else (lambda s: 0.0)
        d2 = (lambda s: float(s(tc, 2))) if inside else (lambda s: 0.0)
        if tb.xG_dot is None:
            xd, xdd, xG = self.xG_dot, 0.0, self.xG_dot * t
        else:
            xd, xdd = float(tb.xG_dot(tc)), d1(tb.xG_dot)
            xG = float(tb.xG(tc)) + xd * (t - tc)          # held speed outside the table
        return (np.array([xG, float(tb.zG(tc)), float(tb.theta(tc)), xd, d1(tb.zG), d1(tb.theta)]),
                np.array([xdd, d2(tb.zG), d2(tb.theta)]))

    @property
    def speed_given_by_table(self) -> bool:
        return self.table is not None and self.table.xG_dot is not None

    def fmu_parameters(self, table_file: str = "", smoothing: float = 0.0) -> dict:
        """The PrescribedMotion FMU's parameters for this motion (a table by its file name)."""
        p = {"kind": self.kind, "zG0": self.zG0, "theta0": self.theta0, "xG_dot": self.xG_dot,
             "zG_dot0": self.zG_dot0, "zG_ddot0": self.zG_ddot0}
        if self.kind == "table":
            p.update(table_file=str(table_file), smoothing=smoothing)
        return p
