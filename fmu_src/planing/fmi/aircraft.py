"""The Aircraft FMU slave: a JSBSim flight model (planing.fmi.flight.jsbsim_model) whose inputs are the
fuselage FMU's ``interface.*`` and whose outputs are the ``motion.*`` the fuselage FMU's prescribed
mode takes.  JSBSim runs at its own rate (``rate``, Hz) inside each communication step; at each of
its steps the water's force is the interface solve's (planing.fmi.coupling: ``added_mass`` puts
the water's added mass on the aircraft's side, ``explicit`` applies the fuselage's total loads), so
the results depend on the communication step only through the coupling error.

The approach (``approach``): ``attitude`` (the default) trims the aircraft, with JSBSim's own trim,
for steady flight on a path of ``sink_rate0`` at the speed whose pitch is ``theta0`` (the ditching
attitude: the lowest practicable speed, nose up, a low sink rate); ``speed`` trims it at
``airspeed0`` on that path (0: its reference landing speed VREF = 1.23 V_S1g, CS/FAR 25.125, V_S1g
the slowest speed JSBSim trims it in level flight with these flaps at its weight); ``given`` starts
it at ``theta0``, ``airspeed0``, ``gamma0`` and ``throttle`` as they are (untrimmed).  The trim's
angle of attack, pitch, pitch trim, throttle, speed and the stall speed are the ``approach.*``
outputs; a flight it cannot trim is refused at initialisation with the reason.

The pilot: a pitch-attitude hold (``pitch_hold``) drives the elevator by a PID on the pitch error,
``delta_e = k_p e + k_i int(e) + k_d q``, e = theta - the held pitch (saturated at +-1, the integral
held while saturated; JSBSim's positive elevator is trailing edge down); the held pitch is the
trimmed one (``attitude``, ``speed``) or ``theta_hold`` (``given``).  After the first water contact
(``after_contact``): ``hold`` keeps holding the attitude (the ditching procedure's "maintain the
attitude"), ``release`` freezes the elevator where it was at the contact, ``neutral`` returns it
to 0 (the pitch trim stays).

At the first water contact (the fuselage's interface reports a wetted added mass or a load) the
engines are cut off (``engines_off_at_contact``): the ditching procedure's "at touchdown, engine
masters off" (e.g. the Airbus A320 QRH ditching procedure); an idle jet engine keeps a few kN of
thrust that would push the floating aircraft on indefinitely.
"""
from __future__ import annotations

import math

import numpy as np
from pythonfmu.enums import Fmi2Status

from ..core.checks import DefinitionError
from ..core.constants import PITCH_LIMIT
from .coupling import COUPLINGS, interface_problem, interface_solve
from .flight.jsbsim_model import APPROACHES, FT, LBF, SLUG, TRIM_OUTPUTS, JSBSimAircraft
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
        self._hold = self.theta_hold
        self.k_p = 4.0
        self.k_d = 1.5
        self.k_i = 2.0
        self._int = 0.0
        self.rate = 1000.0
        self.coupling = "added_mass"
        self.engines_off_at_contact = True
        self.approach = "attitude"
        self.sink_rate0 = 1.5
        self.after_contact = "hold"
        self._elevator_at_contact = None
        self.contact_time = -1.0
        self.ac: JSBSimAircraft | None = None
        self.time = 0.0
        self.qdd = np.zeros(3)
        self._declare_parameters()     # (in this order: the value references are the order of declaration)
        self._declare_outputs()

    def _declare_parameters(self):
        P = self.param
        P("string", "aircraft", "aircraft", description="a JSBSim aircraft (its installed definitions: global5000, "
          "Boeing314, Short_S23, ...)")
        P("real", "altitude0", "altitude0", unit="m", lo=0.0, lo_open=True, hi=15000.0,
          description="the CG's height above the calm water at the start")
        P("string", "approach", "approach", choices=set(APPROACHES),
          description="attitude (trimmed on the sink_rate0 path at the speed whose pitch is theta0: the ditching "
          "attitude) | speed (trimmed at airspeed0 on that path; 0: VREF = 1.23 V_S1g) | given (untrimmed: theta0, "
          "airspeed0, gamma0, throttle)")
        P("real", "sink_rate0", "sink_rate0", unit="m/s", lo=0.0, hi=10.0,
          description="the trimmed approach's sink rate (approach = attitude or speed)")
        P("real", "airspeed0", "airspeed0", unit="m/s", lo=0.0, hi=300.0,
          description="airspeed at the start (approach = speed: 0 is VREF; given: > 0)")
        P("real", "gamma0", "gamma0", unit="rad", lo=-0.5, hi=0.5,
          description="flight-path angle at the start, climb + (approach = given)")
        P("real", "theta0", "theta0", unit="rad", lo=-PITCH_LIMIT, hi=PITCH_LIMIT,
          description="pitch at the start (approach = attitude: the trimmed pitch; given: as it is)")
        P("real", "flaps", "flaps", lo=0.0, hi=1.0, description="flap command (0 up .. 1 full)")
        P("real", "throttle", "throttle", lo=0.0, hi=1.0, description="throttle of every engine (approach = given; "
          "a trimmed approach's is the trim's)")
        P("boolean", "pitch_hold", "pitch_hold", description="pitch-attitude hold on the elevator (the pilot)")
        P("real", "theta_hold", "theta_hold", unit="rad", lo=-PITCH_LIMIT, hi=PITCH_LIMIT,
          description="the held pitch (approach = given; a trimmed approach holds the trimmed pitch)")
        P("string", "after_contact", "after_contact", choices={"hold", "release", "neutral"},
          description="the pilot after the first water contact: hold (the attitude) | release (the elevator "
          "frozen) | neutral (the elevator to 0)")
        P("real", "k_p", "k_p", unit="1/rad", lo=0.0, description="pitch hold: elevator per rad of pitch error")
        P("real", "k_d", "k_d", unit="s/rad", lo=0.0, description="pitch hold: elevator per rad/s of pitch rate")
        P("real", "k_i", "k_i", unit="1/(rad.s)", lo=0.0, description="pitch hold: elevator per rad s of integrated error")
        P("real", "rate", "rate", unit="Hz", lo=60.0, hi=20000.0, description="JSBSim's rate inside a communication step")
        P("string", "coupling", "coupling", choices=set(COUPLINGS),
          description="added_mass (solve (M + A) q_ddot = Q_other + Q_rest) | explicit (apply the total loads)")
        P("boolean", "engines_off_at_contact", "engines_off_at_contact",
          description="cut the engines off at the first water contact (the ditching procedure)")

    def _declare_outputs(self):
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
        self.declare("real", "mass", "output", unit="kg", getter=lambda: self._prop("inertia/mass-slugs") * SLUG,
                     description="the aircraft's mass (JSBSim's: empty weight, payload and fuel)")
        for key, name, unit, desc in TRIM_OUTPUTS:
            self.declare("real", f"approach.{name}", "output", unit=unit, getter=lambda key=key: self._trimmed(key),
                         description=f"the trimmed approach's {desc} (0 for approach = given)")

    def _trimmed(self, key):
        if self.ac is None or not self.ac.trim:
            return 0.0
        v = float(self.ac.trim.get(key, 0.0))
        return math.radians(v) if key.endswith("_deg") else (v if math.isfinite(v) else 0.0)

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
            if self.approach == "given" and not self.airspeed0 > 0.0:
                raise DefinitionError(f"airspeed0 = {self.airspeed0!r}: must be > 0 m/s for approach = 'given'")
            self.ac = JSBSimAircraft(self.aircraft, altitude=self.altitude0, airspeed=self.airspeed0,
                                     gamma=self.gamma0, theta=self.theta0, flaps=self.flaps, throttle=self.throttle,
                                     rate=self.rate, approach=self.approach, sink_rate=self.sink_rate0)
            self._hold = math.radians(self.ac.trim["theta_deg"]) if self.ac.trim else self.theta_hold
            for k, v in self.ac.trim.items():
                self.log(f"{self.instance_name}: trimmed approach: {k} = {v:.6g}")
            self.qdd[:] = np.linalg.solve(self.ac.mass_matrix, self.ac.other_forces())
        self.initialise(build)

    def _pilot_holds(self, f) -> bool:
        """Does the pitch hold fly this JSBSim step (after the contact: as ``after_contact`` says)?"""
        if self.contact_time < 0.0 or self.after_contact == "hold":
            return True
        if self._elevator_at_contact is None:
            self._elevator_at_contact = float(f["fcs/elevator-cmd-norm"])
        f["fcs/elevator-cmd-norm"] = self._elevator_at_contact if self.after_contact == "release" else 0.0
        return False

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
                if self.pitch_hold and self._pilot_holds(ac.fdm):
                    f = ac.fdm
                    err = f["attitude/theta-rad"] - self._hold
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
