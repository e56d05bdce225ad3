"""The RigidAircraft FMU slave: the simplest aircraft side of a ditching co-simulation, a rigid body
in surge, heave and pitch with a constant aerodynamic lift and thrust (the monolithic reference's
aerodynamic model, planing.core.fuselage ``lift_law = "constant"``).  It is the verification
partner of the coupling (planing.fmi.coupling); the flight model of a real aircraft is the
JSBSim FMU.

Inputs: the fuselage FMU's ``interface.*`` (its loads, the loads without the added-mass acceleration
term and the added-mass matrix).  Each communication step holds them: with ``coupling =
added_mass`` the accelerations come from ``(M + A) q_ddot = Q_other + Q_rest``, with ``explicit``
from the fuselage's total loads; the body then moves at those constant accelerations over the step
(exact for constant forces).  Outputs ``motion.*``: the names the fuselage FMU's prescribed mode
takes.
"""
from __future__ import annotations

import math

import numpy as np
from pythonfmu.enums import Fmi2Status

from ..core.constants import DITCHING_MAX_SPEED, G_STANDARD, PITCH_LIMIT
from .coupling import COUPLINGS, INTERFACE, X, Z, generalised, interface_problem, interface_solve
from .base import PlaningSlave

MOTION = [("xG", "m"), ("zG", "m"), ("theta", "rad"), ("xG_dot", "m/s"), ("zG_dot", "m/s"), ("theta_dot", "rad/s"),
          ("xG_ddot", "m/s2"), ("zG_ddot", "m/s2"), ("theta_ddot", "rad/s2")]


# The longest communication step an aircraft-side FMU takes: the water's force without the
# added-mass term depends on the motion's velocity (m_a_dot V, the cross-flow drag) and lags one
# step; that exchange is stable while h < 2 (M + A) / c with c = d(force)/dV ~ 2 (dm_a/dh) V:
# about 0.1 s at a 6 m/s sink on a 2.7 m fuselage carrying 34 t.  50 ms keeps a factor 2.
MAX_STEP = 0.05


class AircraftSideSlave(PlaningSlave):
    """The base of an aircraft-side FMU: the fuselage's ``interface.*`` as inputs, the CG's
    ``motion.*`` as outputs (a subclass gives ``_motion(j)``, j an index of MOTION)."""

    FEEDTHROUGH = False       # the outputs change in doStep only

    def step_refused(self, current_time, step_size) -> str:
        """Why a communication step cannot be taken ('' when it can)."""
        if self.blocked():
            return self.blocked()
        if not (math.isfinite(step_size) and 0.0 < step_size <= MAX_STEP):
            return (f"communication step {step_size!r} s: the water-aircraft exchange holds steps in (0, {MAX_STEP}] s "
                    "(the velocity-dependent water force lags a step: planing.fmi.coupling)")
        return ""

    def declare_interface(self, whose: str):
        self.v = {name: 0.0 for name, _ in INTERFACE}
        for name, unit in INTERFACE:
            self.declare("real", f"interface.{name}", "input", unit=unit, getter=lambda name=name: self.v[name],
                         setter=lambda x, name=name: self._set(name, x), description=f"the fuselage's {name}")
        for j, (name, unit) in enumerate(MOTION):
            self.declare("real", f"motion.{name}", "output", unit=unit, getter=lambda j=j: self._motion(j),
                         description=f"{whose} {name} (z down)")

    def _set(self, name, x):
        if self._check(f"interface.{name}", x, "real"):
            self.v[name] = float(x)

    def _motion(self, j):  # pragma: no cover - abstract
        raise NotImplementedError

    @staticmethod
    def start_motion(h0: float, xG_dot0: float, zG_dot0: float, theta0: float) -> np.ndarray:
        """The ``motion.*`` of the start parameters, read before the initialisation has built the
        aircraft: a host that propagates values in the initialisation mode (libcosim) hands these to
        the fuselage, which computes its first loads from them (not from a CG at the water, at rest)."""
        return np.array([0.0, -h0, theta0, xG_dot0, zG_dot0, 0.0, 0.0, 0.0, 0.0])


class RigidAircraftSlave(AircraftSideSlave):
    """A rigid aircraft (surge, heave, pitch) with constant lift and thrust, coupled to a fuselage FMU."""

    STATE = ("time", "q", "qd", "qdd", "v", "_Qw")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "Rigid aircraft with constant lift and thrust: the aircraft side of a ditching co-simulation"
        self.mass = 34000.0
        self.iyy = 34000.0 * 5.32 ** 2
        self.lift = 0.0
        self.thrust = 0.0
        self.g = G_STANDARD
        self.h0 = 2.0
        self.xG_dot0 = 60.0
        self.zG_dot0 = 1.5
        self.theta0 = math.radians(8.0)
        self.coupling = "added_mass"
        self.hold_pitch = False
        self.time = 0.0
        self.q = np.zeros(3)
        self.qd = np.zeros(3)
        self.qdd = np.zeros(3)
        P = self.param
        # the ranges: from a model's (1 kg) to beyond the heaviest aircraft (A380: 5.8e5 kg, 1.1e8 kg m2 in pitch)
        P("real", "mass", "mass", unit="kg", lo=1.0, hi=1e7, description="aircraft mass")
        P("real", "iyy", "iyy", unit="kg.m2", lo=1e-3, hi=1e11, description="pitch inertia about the CG")
        P("real", "lift", "lift", unit="N", lo=-1e9, hi=1e9, description="aerodynamic lift, up + (constant)")
        P("real", "thrust", "thrust", unit="N", lo=-1e8, hi=1e8, description="thrust minus drag, forward + (constant)")
        P("real", "g", "g", unit="m/s2", lo=0.0, lo_open=True, hi=100.0,
          description="gravity (> 0: the load factor 1 - z_ddot/g needs one)")
        P("real", "h0", "h0", unit="m", lo=-100.0, hi=1000.0, description="CG height above the calm water at the start")
        P("real", "xG_dot0", "xG_dot0", unit="m/s", lo=0.0, hi=DITCHING_MAX_SPEED, description="forward speed at the start")
        P("real", "zG_dot0", "zG_dot0", unit="m/s", lo=-50.0, hi=50.0, description="sink rate at the start, + down")
        P("real", "theta0", "theta0", unit="rad", lo=-PITCH_LIMIT, hi=PITCH_LIMIT, description="pitch at the start")
        P("string", "coupling", "coupling", choices=set(COUPLINGS),
          description="added_mass (solve (M + A) q_ddot = Q_other + Q_rest) | explicit (apply the total loads)")
        P("boolean", "hold_pitch", "hold_pitch", description="a pitch-attitude hold: the pitch stays theta0 (the "
          "water's pitch moment is reacted by the hold)")
        self.declare_interface("the aircraft's")
        self.declare("real", "h", "output", unit="m", getter=lambda: -float(self.q[Z]),
                     description="CG height above the calm water")
        self.declare("real", "load_factor", "output", unit="1", getter=lambda: 1.0 - float(self.qdd[Z]) / self.g,
                     description="vertical load factor n_z = 1 - z_ddot/g (1 in level flight)")
        self.declare("real", "water.F_z", "output", unit="N", getter=lambda: -float(self._Qw[Z]),
                     description="the water's vertical force the aircraft applied in the last step, up +")
        self._Qw = np.zeros(3)

    def _motion(self, j):
        if not self.started:
            return float(self.start_motion(self.h0, self.xG_dot0, self.zG_dot0, self.theta0)[j])
        return float(np.concatenate([self.q, self.qd, self.qdd])[j])

    def exit_initialization_mode(self):
        def build():
            self.q[:] = (0.0, -self.h0, self.theta0)
            self.qd[:] = (self.xG_dot0, self.zG_dot0, 0.0)
            self.qdd[:] = self._accelerations()[0]
        self.initialise(build)

    def _accelerations(self):
        M = np.diag([self.mass, self.mass, self.iyy])
        Q_other = generalised(self.thrust, self.lift, 0.0) + np.array([0.0, self.mass * self.g, 0.0])
        return interface_solve(M, Q_other, self.v, self.coupling, (True, True, not self.hold_pitch))

    def do_step(self, current_time, step_size):
        why = self.step_refused(current_time, step_size)
        if why:
            return self.discard(why)
        M = np.diag([self.mass, self.mass, self.iyy])
        why = interface_problem(M, self.v, (True, True, not self.hold_pitch)) if self.coupling == "added_mass" else ""
        if why:
            self.log(f"{self.instance_name}: t = {current_time:.6g} s: step refused: {why}", Fmi2Status.error)
            return False
        qdd, Qw = self._accelerations()
        if not np.all(np.isfinite(qdd)):
            return self.discard(f"t = {current_time:.6g} s: the interface gives non-finite accelerations")
        h = step_size
        qd = self.qd + qdd * h
        if math.hypot(qd[X], qd[Z]) > DITCHING_MAX_SPEED:     # (a lift or force beyond an aircraft's)
            return self.discard(f"t = {current_time:.6g} s: the speed would reach {math.hypot(qd[X], qd[Z]):.4g} m/s, "
                                f"beyond a ditching's {DITCHING_MAX_SPEED:g} m/s")
        self.q += self.qd * h + 0.5 * qdd * h * h
        self.qd[:] = qd
        self.qdd[:] = qdd
        self._Qw = Qw
        self.time = current_time + h
        return True
