"""The Aircraft FMU slave: a JSBSim flight model (planing.flight.jsbsim_model) whose inputs are the
fuselage FMU's ``interface.*`` and whose outputs are the ``motion.*`` the fuselage FMU's prescribed
mode takes.  JSBSim runs at its own rate (``rate``, Hz) inside each communication step; at each of
its steps the water's force is the interface solve's (planing.cosim.coupling: ``added_mass`` puts
the water's added mass on the aircraft's side, ``explicit`` applies the fuselage's total loads), so
the results depend on the communication step only through the coupling error.

A pitch-attitude hold for the flare (the recommended ditching technique: the lowest safe speed,
nose up about 8-12 deg, a low sink rate): ``pitch_hold`` drives the elevator by a PID on the
pitch error, ``delta_e = k_p e + k_i int(e) + k_d q``, e = theta - theta_hold (saturated at +-1,
the integral held while saturated; JSBSim's positive elevator is trailing edge down).

At the first water contact (the fuselage's interface reports a wetted added mass or a load) the
engines are cut off (``engines_off_at_contact``): the ditching procedure's "at touchdown, engine
masters off" (e.g. the Airbus A320 QRH ditching procedure); an idle jet engine keeps a few kN of
thrust that would push the floating aircraft on indefinitely.
"""
from __future__ import annotations

import math

import numpy as np
from pythonfmu.enums import Fmi2Status

from ..constants import PITCH_LIMIT
from ..cosim.coupling import COUPLINGS, interface_problem, interface_solve
from ..flight.jsbsim_model import FT, LBF, JSBSimAircraft
from .rigid_aircraft import AircraftSideSlave


class AircraftSlave(AircraftSideSlave):
    """A JSBSim aircraft ditching: the flight model beside the fuselage FMU."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "JSBSim flight model with the water's loads as external reactions (ditching co-simulation)"
        self.aircraft = "global5000"
        self.altitude0 = 20.0
        self.airspeed0 = 65.0
        self.gamma0 = math.radians(-1.5)
        self.theta0 = math.radians(8.0)
        self.flaps = 1.0
        self.throttle = 0.0
        self.pitch_hold = True
        self.theta_hold = math.radians(8.0)
        self.k_p = 4.0
        self.k_d = 1.5
        self.k_i = 2.0
        self._int = 0.0
        self.rate = 1000.0
        self.coupling = "added_mass"
        self.engines_off_at_contact = True
        self.contact_time = -1.0
        self.ac: JSBSimAircraft | None = None
        self.time = 0.0
        self.qdd = np.zeros(3)
        P = self.param
        P("string", "aircraft", "aircraft", description="a JSBSim aircraft (its installed definitions: global5000, "
          "Boeing314, Short_S23, ...)")
        P("real", "altitude0", "altitude0", unit="m", lo=0.0, lo_open=True, hi=15000.0,
          description="the CG's height above the calm water at the start")
        P("real", "airspeed0", "airspeed0", unit="m/s", lo=0.0, lo_open=True, hi=300.0, description="airspeed at the start")
        P("real", "gamma0", "gamma0", unit="rad", lo=-0.5, hi=0.5, description="flight-path angle at the start, climb +")
        P("real", "theta0", "theta0", unit="rad", lo=-PITCH_LIMIT, hi=PITCH_LIMIT, description="pitch at the start")
        P("real", "flaps", "flaps", lo=0.0, hi=1.0, description="flap command (0 up .. 1 full)")
        P("real", "throttle", "throttle", lo=0.0, hi=1.0, description="throttle of every engine")
        P("boolean", "pitch_hold", "pitch_hold", description="pitch-attitude hold on the elevator (the flare)")
        P("real", "theta_hold", "theta_hold", unit="rad", lo=-PITCH_LIMIT, hi=PITCH_LIMIT, description="the held pitch")
        P("real", "k_p", "k_p", unit="1/rad", lo=0.0, description="pitch hold: elevator per rad of pitch error")
        P("real", "k_d", "k_d", unit="s/rad", lo=0.0, description="pitch hold: elevator per rad/s of pitch rate")
        P("real", "k_i", "k_i", unit="1/(rad.s)", lo=0.0, description="pitch hold: elevator per rad s of integrated error")
        P("real", "rate", "rate", unit="Hz", lo=60.0, hi=20000.0, description="JSBSim's rate inside a communication step")
        P("string", "coupling", "coupling", choices=set(COUPLINGS),
          description="added_mass (solve (M + A) q_ddot = Q_other + Q_rest) | explicit (apply the total loads)")
        P("boolean", "engines_off_at_contact", "engines_off_at_contact",
          description="cut the engines off at the first water contact (the ditching procedure)")
        self.declare_interface("the aircraft's CG:")
        self.declare("real", "load_factor", "output", unit="1", getter=lambda: self._prop("accelerations/Nz"),
                     description="vertical load factor n_z (1 in level flight)")
        self.declare("real", "airspeed", "output", unit="m/s", getter=lambda: self._prop("velocities/vt-fps") * FT,
                     description="true airspeed")
        self.declare("real", "altitude", "output", unit="m", getter=lambda: self._prop("position/h-sl-ft") * FT,
                     description="the CG's height above the calm water")
        self.declare("real", "phi", "output", unit="rad", getter=lambda: self._prop("attitude/phi-rad"), description="roll")
        self.declare("real", "thrust", "output", unit="N", getter=self._thrust,
                     description="the engines' total thrust")
        self.declare("real", "contact_time", "output", unit="s", getter=lambda: self.contact_time,
                     description="the time of the first water contact (-1 before it)")
        self.declare("real", "elevator", "output", unit="1", getter=lambda: self._prop("fcs/elevator-cmd-norm"),
                     description="elevator command")

    def _thrust(self):
        if self.ac is None:
            return 0.0
        f = self.ac.fdm
        return sum(float(f[f"propulsion/engine[{i}]/thrust-lbs"]) for i in range(self.ac.n_engines)) * LBF

    def _prop(self, p):
        return float(self.ac.fdm[p]) if self.ac is not None else 0.0

    def _motion(self, j):
        if self.ac is None:     # the start parameters' motion (JSBSim's initial conditions)
            v = self.airspeed0
            return float(self.start_motion(self.altitude0, v * math.cos(self.gamma0), -v * math.sin(self.gamma0),
                                           self.theta0)[j])
        return float(np.concatenate([self.ac.state(), self.qdd])[j])

    def exit_initialization_mode(self):
        def build():
            self.ac = JSBSimAircraft(self.aircraft, altitude=self.altitude0, airspeed=self.airspeed0,
                                     gamma=self.gamma0, theta=self.theta0, flaps=self.flaps, throttle=self.throttle,
                                     rate=self.rate)
            self.qdd[:] = np.linalg.solve(self.ac.mass_matrix, self.ac.other_forces())
        self.initialise(build)

    def do_step(self, current_time, step_size):
        why = self.step_refused(current_time, step_size)
        if why:
            return self.discard(why)
        ac = self.ac
        n = max(1, int(round(step_size * self.rate)))
        ac.fdm.set_dt(step_size / n)
        if self.contact_time < 0.0 and (self.v["A_zz"] > 0.0 or self.v["F_z"] != 0.0):   # (inputs held over the step)
            self.contact_time = current_time
            if self.engines_off_at_contact:
                ac.fdm["propulsion/cutoff_cmd"] = 1
            self.log(f"{self.instance_name}: t = {current_time:.6g} s: water contact"
                     + (", engines cut off" if self.engines_off_at_contact else ""))
        why = interface_problem(ac.mass_matrix, self.v) if self.coupling == "added_mass" else ""
        if why:                     # (the inputs are held over the step: checked once, before JSBSim moves)
            self.log(f"{self.instance_name}: t = {current_time:.6g} s: step refused: {why}", Fmi2Status.error)
            return False
        try:
            for _ in range(n):
                if self.pitch_hold:
                    f = ac.fdm
                    err = f["attitude/theta-rad"] - self.theta_hold
                    u = self.k_p * err + self.k_i * self._int + self.k_d * f["velocities/q-rad_sec"]
                    if abs(u) < 1.0:          # (anti-windup: no integration while saturated)
                        self._int += err * (step_size / n)
                    f["fcs/elevator-cmd-norm"] = max(-1.0, min(1.0, u))
                qdd, Qw = interface_solve(ac.mass_matrix, ac.other_forces(), self.v, self.coupling)
                if not np.all(np.isfinite(Qw)):
                    return self.discard(f"t = {current_time:.6g} s: the interface gives non-finite loads")
                ac.apply_water(Qw)
                ac.step()
        except RuntimeError as e:
            return self.discard(f"t = {current_time:.6g} s: {e}")
        self.qdd[:] = ac.qdd
        if not np.all(np.isfinite(ac.state())):
            return self.discard(f"t = {current_time:.6g} s: JSBSim's state became non-finite")
        self.time = current_time + step_size
        return True
