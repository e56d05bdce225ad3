"""A JSBSim aircraft (Berndt et al., the open-source flight dynamics engine) with the water's loads
applied as external reactions, in the frame and units of the fuselage model.

JSBSim's aircraft definitions ship with its Python package (``jsbsim``); none of its files are
kept in this project.  :func:`derived_root` writes, into a cache directory, a JSBSim root whose
``aircraft/<name>`` is a copy of the installed definition with three external reactions added at
the aircraft's CG: ``water-x`` (a force along the local horizontal, forward when heading north),
``water-z`` (along the local down) and ``water-my`` (a pitch moment about the body y axis), and
without the definition's data logging (its ``<output>`` CSV); the engines and systems are links to
the installed package's.  The ground is put far below the water
(the water is the fuselage model's, not JSBSim's gear).

:class:`JSBSimAircraft` steps JSBSim at its own rate and gives the CG's motion in the fuselage
model's coordinates (x forward, z down, theta bow-up, SI).
"""
from __future__ import annotations

import math
import os
import shutil
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np

from ...core.checks import DefinitionError

FT = 0.3048
LBF = 4.4482216152605          # N
SLUG = 14.5939029372           # kg
LBF_FT = LBF * FT              # N m
KT = 1852.0 / 3600.0
COUPLE_IN = 100.0               # half the lever of the pitch couple (in)


def installed_root() -> Path:
    """The installed package's folder of aircraft, engines and systems: the package's own folder
    (its wheel ships them there).  jsbsim.get_default_root_dir() searches site.getsitepackages()
    only, which misses a package found through PYTHONPATH (an FMU in a C host): the fallback."""
    try:
        import jsbsim
    except ImportError as e:      # pragma: no cover - jsbsim is a dependency
        raise DefinitionError(f"aircraft: the jsbsim package is needed ({e})") from None
    here = Path(jsbsim.__file__).resolve().parent
    return here if (here / "aircraft").is_dir() else Path(jsbsim.get_default_root_dir())


def available_aircraft() -> list[str]:
    root = installed_root() / "aircraft"
    return sorted(p.name for p in root.iterdir() if (p / f"{p.name}.xml").exists())


def flyable_aircraft() -> list[str]:
    """The installed aircraft this model can fly into the water: a definition with at least one
    engine, a lift (or body Z) aerodynamic axis and a wing area.  The others (a ball, a bomb, a
    balloon, gliders, the Shuttle, a drone without aerodynamics) are refused by name before JSBSim
    loads them (several crash the process when flown as an aircraft)."""
    from xml.etree import ElementTree as ET
    root = installed_root() / "aircraft"
    out = []
    for name in available_aircraft():
        try:
            d = ET.parse(root / name / f"{name}.xml").getroot()
        except (ET.ParseError, OSError):
            continue
        engines = d.findall("propulsion/engine")
        lift = [a for a in d.findall("aerodynamics/axis") if a.get("name") in ("LIFT", "Z")]
        if engines and lift and d.find("metrics/wingarea") is not None:
            out.append(name)
    return out


class _TrimMessages:
    """JSBSim's messages collected, not printed, while its trim runs: the failures of a bisection's
    trial speeds ("Sorry, wdot doesn't appear to be trimmable") go to JSBSim's logger, whose default
    prints to stdout, a host's data stream.  JSBSim's own logger interface (jsbsim.set_logger, 1.3)
    takes them for the duration and gives the previous logger back; ``lines`` keeps them (a refused
    trim names JSBSim's reason)."""

    def __enter__(self):
        import jsbsim

        class Collect(jsbsim.FGLogger):
            def __init__(self):
                super().__init__()
                self.lines = []

            def set_level(self, level):
                pass

            def message(self, message):
                self.lines.append(str(message).strip())

            def flush(self):
                pass
        self.previous = jsbsim.get_logger()
        self.logger = Collect()
        jsbsim.set_logger(self.logger)
        return self

    @property
    def lines(self) -> list[str]:
        return [m for m in self.logger.lines if m]

    def __exit__(self, *exc):
        import jsbsim
        jsbsim.set_logger(self.previous)
        return False


def _cache_base() -> Path:
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "planing" / "jsbsim"


def _fdm(root: Path):
    import jsbsim
    # JSBSim's banner and notices go to stdout, a host's data stream (a C host's): quiet unless the
    # user asks for them (JSBSIM_DEBUG, read by FGFDMExec's constructor)
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    fdm = jsbsim.FGFDMExec(str(root), None)
    fdm.set_debug_level(0)
    return fdm


def derived_root(name: str) -> Path:
    """A JSBSim root (in the cache) whose aircraft ``name`` carries the water's external reactions
    at its CG (located from the installed definition's mass balance)."""
    if name not in flyable_aircraft():
        why = "installed but not an aircraft this model can fly (no engine, lift axis or wing)" \
            if name in available_aircraft() else "not installed"
        raise DefinitionError(f"aircraft = {name!r}: {why}; must be one of the powered, winged JSBSim aircraft "
                              f"installed ({', '.join(flyable_aircraft())})")
    src_root = installed_root()
    import jsbsim
    root = _cache_base() / jsbsim.__version__
    dst = root / "aircraft" / name
    done = dst / ".planing-derived-3"
    if done.exists():
        return root
    root.mkdir(parents=True, exist_ok=True)
    for d in ("engine", "systems"):
        link = root / d
        if not link.exists():
            link.symlink_to(src_root / d, target_is_directory=True)
    if dst.exists():
        shutil.rmtree(dst)
    shutil.copytree(src_root / "aircraft" / name, dst)
    # the CG of the original, in the structural frame (inches), after its initial conditions
    fdm = _fdm(src_root)
    try:
        fdm.load_model(name)
        fdm["ic/h-sl-ft"] = 1000.0
        fdm["ic/vc-kts"] = 150.0
        fdm.run_ic()
    except Exception as e:        # JSBSim's own exceptions (a definition that does not run)
        shutil.rmtree(dst, ignore_errors=True)
        raise DefinitionError(f"aircraft = {name!r}: JSBSim cannot run its definition ({e})") from None
    cg = [fdm[f"inertia/cg-{a}-in"] for a in "xyz"]
    xml = dst / f"{name}.xml"
    tree = ET.parse(xml)
    top = tree.getroot()
    # the definition's own data logging (<output>: a CSV written at 60 Hz into the root, every run)
    # is not this model's output: removed
    for out in top.findall("output"):
        top.remove(out)
    ext = top.find("external_reactions")
    if ext is None:
        ext = ET.SubElement(top, "external_reactions")
    for rname, frame, direction in (("water-x", "LOCAL", (1, 0, 0)), ("water-z", "LOCAL", (0, 0, 1))):
        f = ET.SubElement(ext, "force", {"name": rname, "frame": frame})
        loc = ET.SubElement(f, "location", {"unit": "IN"})
        for a, v in zip("xyz", cg):
            ET.SubElement(loc, a).text = repr(float(v))
        d = ET.SubElement(f, "direction")
        for a, v in zip("xyz", direction):
            ET.SubElement(d, a).text = str(v)
    # the pitch moment as a couple of body-z forces COUPLE_IN ahead of and behind the CG (JSBSim 1.3
    # has no external moment element); structural x runs aft
    for rname, dx in (("water-my-fore", -COUPLE_IN), ("water-my-aft", COUPLE_IN)):
        f = ET.SubElement(ext, "force", {"name": rname, "frame": "BODY"})
        loc = ET.SubElement(f, "location", {"unit": "IN"})
        for a, v in zip("xyz", (cg[0] + dx, cg[1], cg[2])):
            ET.SubElement(loc, a).text = repr(float(v))
        d = ET.SubElement(f, "direction")
        for a, v in zip("xyz", (0, 0, 1)):
            ET.SubElement(d, a).text = str(v)
    tree.write(xml)
    done.write_text(f"derived from {src_root / 'aircraft' / name} by planing: water reactions at the CG {cg} in\n")
    return root


# how the aircraft starts: "given" (pitch, path and throttle as given), "speed" (trimmed at the
# airspeed on the sink rate's path; airspeed 0: VREF), "attitude" (trimmed at the speed whose pitch is
# the given one on that path: the ditching attitude)
APPROACHES = ("attitude", "speed", "given")
VREF_OVER_VS = 1.23      # the reference landing speed over the 1-g stall speed (CS/FAR 25.125: VREF >= 1.23 VSR)
# (the trim's key, the Aircraft FMU's output approach.<name>, unit, description): the trimmed
# approach as outputs (angles in rad there) and back in a co-simulation's summary
TRIM_OUTPUTS = [("airspeed_mps", "airspeed", "m/s", "true airspeed"), ("alpha_deg", "alpha", "rad", "angle of attack"),
                ("theta_deg", "theta", "rad", "pitch"), ("gamma_deg", "gamma", "rad", "flight-path angle"),
                ("pitch_trim", "pitch_trim", "1", "pitch trim command"), ("throttle", "throttle", "1", "throttle"),
                ("sink_rate_mps", "sink_rate", "m/s", "sink rate"),
                ("stall_speed_mps", "stall_speed", "m/s", "stall speed V_S1g (level flight, these flaps; its own "
                 "search: approach = attitude, or speed with airspeed0 = 0)")]


def _path_angle(sink_rate: float, airspeed: float) -> float:
    """The flight-path angle (rad, climb +) of a sink rate at an airspeed (at most 30 deg down)."""
    return -math.asin(min(sink_rate / airspeed, 0.5))


class JSBSimAircraft:
    """One JSBSim aircraft flying over calm water, with the water's loads as inputs.

    Started (``approach``, :data:`APPROACHES`) either at the given pitch, path and throttle
    (``given``: JSBSim's initial conditions as given; whether it flies steadily is up to them), or
    trimmed (``speed``, ``attitude``): flaps and gear set and deployed first, then JSBSim's own full
    trim (``simulation/do_simple_trim``) for steady flight at an airspeed on the path of a sink
    rate, which solves for the angle of attack (so the pitch, theta = alpha + gamma), the pitch trim
    and the throttle.  :attr:`trim` holds what it found.  A flight the aircraft cannot trim (below
    its stall speed, a path steeper than its drag allows at idle or steeper than it can climb at
    full thrust) is refused with the reason."""

    def __init__(self, name: str, *, altitude: float, airspeed: float, gamma: float = 0.0, theta: float = 0.0,
                 flaps: float = 1.0, throttle: float = 0.0, rate: float = 120.0, approach: str = "given",
                 sink_rate: float = 1.5):
        self.name = name
        self.fdm = _fdm(derived_root(name))
        if not self.fdm.load_model(name):
            raise DefinitionError(f"aircraft = {name!r}: JSBSim could not load it")
        f = self.fdm
        f.set_dt(1.0 / rate)
        f["ic/terrain-elevation-ft"] = -1000.0          # no gear contact: the water is the fuselage model's
        # one-step integrators: a force set before a step acts in that step (JSBSim's default
        # Adams-Bashforth rates spread it over the following steps, which a coupling cannot follow)
        for k in ("rate/rotational", "rate/translational"):
            f[f"simulation/integrator/{k}"] = 1            # rectangular Euler
        for k in ("position/rotational", "position/translational"):
            f[f"simulation/integrator/{k}"] = 2            # trapezoidal
        self.n_engines = 0
        self.flaps = flaps
        self.trim: dict = {}
        self.v_stall = float("nan")
        if approach not in APPROACHES:
            raise DefinitionError(f"approach = {approach!r}: must be one of {list(APPROACHES)}")
        if approach == "given":
            self._initial_conditions(altitude, airspeed, gamma, theta)
            self._configure_controls(throttle)
        else:
            self._configure(altitude, max(airspeed, 60.0))
            if approach == "attitude":
                self.trim_at_attitude(altitude, theta, sink_rate)
            else:
                if airspeed <= 0.0:       # the aircraft's own: VREF = 1.23 V_S1g at its weight
                    self.v_stall = self.stall_speed(altitude)
                    airspeed = VREF_OVER_VS * self.v_stall
                self.trim = self._trim(altitude, airspeed, _path_angle(sink_rate, airspeed))
            self.trim["stall_speed_mps"] = self.v_stall
        self.x = 0.0
        self.qdd = np.zeros(3)

    def _initial_conditions(self, altitude, airspeed, gamma, theta):
        f = self.fdm
        f["ic/h-sl-ft"] = altitude / FT
        alpha = theta - gamma      # the body velocities of the flight path gamma at the pitch theta
        f["ic/theta-deg"] = math.degrees(theta)
        f["ic/psi-true-deg"] = 0.0
        f["ic/phi-deg"] = 0.0
        f["ic/u-fps"] = airspeed * math.cos(alpha) / FT
        f["ic/w-fps"] = airspeed * math.sin(alpha) / FT
        f["ic/v-fps"] = 0.0
        f["ic/q-rad_sec"] = 0.0
        if not f.run_ic():
            raise DefinitionError(f"aircraft {self.name!r}: JSBSim refused the initial conditions")

    def _configure_controls(self, throttle=None):
        f = self.fdm
        f["propulsion/set-running"] = -1
        self.n_engines = f.get_propulsion().get_num_engines()
        if throttle is not None:
            for i in range(self.n_engines):
                f[f"fcs/throttle-cmd-norm[{i}]"] = throttle
        f["fcs/flap-cmd-norm"] = self.flaps
        f["gear/gear-cmd-norm"] = 0.0

    def _configure(self, altitude, airspeed):
        """Engines running, flaps commanded and deployed (JSBSim moves them at its actuators' rates:
        flown level until they are there, at most 60 s), gear up: the configuration a trim holds."""
        f = self.fdm
        self._initial_conditions(altitude, airspeed, 0.0, 0.0)
        self._configure_controls(0.5)
        for _ in range(int(60.0 / f.get_delta_t())):     # (the flight meanwhile does not matter: re-set after)
            if abs(f["fcs/flap-pos-norm"] - self.flaps) < 1e-3 and f["gear/gear-pos-norm"] < 1e-3:
                break
            f.run()

    def _trim(self, altitude: float, airspeed: float, gamma: float) -> dict:
        """JSBSim's full trim at the airspeed on the path gamma; the found attitude, controls and the
        residual accelerations.  In a steady flight the aerodynamic and thrust forces together are the
        weight, upward, so JSBSim's body-axis load factor n_z is cos theta: checked to 0.01."""
        import jsbsim
        f = self.fdm
        f["ic/h-sl-ft"] = altitude / FT
        f["ic/vt-fps"] = airspeed / FT
        f["ic/gamma-deg"] = math.degrees(gamma)
        f["ic/psi-true-deg"] = 0.0
        f["ic/phi-deg"] = 0.0
        f["ic/q-rad_sec"] = 0.0
        if not f.run_ic():
            raise DefinitionError(f"aircraft {self.name!r}: JSBSim refused the initial conditions")
        with _TrimMessages() as said:
            try:
                f["simulation/do_simple_trim"] = 1     # JSBSim's full trim: alpha, pitch trim, throttle
                failed = False
            except jsbsim.TrimFailureError:
                failed = True
        if failed:
            why = "; ".join(said.lines[-2:]) or "no message"
            raise DefinitionError(
                f"aircraft = {self.name!r}: no steady flight at {airspeed:.4g} m/s on a {math.degrees(gamma):.3g} deg "
                f"path with flaps {self.flaps:g} (JSBSim's trim failed: below the stall speed, or a path the "
                f"thrust and drag cannot hold; JSBSim: {why})")
        nz = f["accelerations/Nz"]
        theta = f["attitude/theta-rad"]
        if abs(nz - math.cos(theta)) > 0.01:
            raise DefinitionError(f"aircraft = {self.name!r}: JSBSim's trim at {airspeed:.4g} m/s on a "
                                  f"{math.degrees(gamma):.3g} deg path left n_z = {nz:.4g} (not cos theta = "
                                  f"{math.cos(theta):.4g}: not a steady flight)")
        thr = [float(f[f"fcs/throttle-cmd-norm[{i}]"]) for i in range(self.n_engines)]
        return {"airspeed_mps": airspeed, "gamma_deg": math.degrees(gamma), "alpha_deg": f["aero/alpha-deg"],
                "theta_deg": f["attitude/theta-deg"], "pitch_trim": f["fcs/pitch-trim-cmd-norm"],
                "elevator": f["fcs/elevator-cmd-norm"], "throttle": float(np.mean(thr)) if thr else 0.0,
                "load_factor": nz, "sink_rate_mps": f["velocities/v-down-fps"] * FT,
                "mass_kg": f["inertia/mass-slugs"] * SLUG}

    def _trims(self, altitude: float, airspeed: float, gamma: float) -> bool:
        """Does JSBSim trim the aircraft there?  (:attr:`trim` is then that trim.)"""
        try:
            self.trim = self._trim(altitude, airspeed, gamma)
            return True
        except DefinitionError:
            return False

    def trim_at_attitude(self, altitude: float, theta: float, sink_rate: float, tol: float = 1e-4) -> dict:
        """The steady approach whose pitch is ``theta`` on a path of ``sink_rate`` (m/s): the
        airspeed found by bisection between the slowest speed that trims on this path (the highest
        trimmed pitch) and the fastest (from 120 m/s down), the trimmed pitch falling as the speed
        rises, to ``tol`` rad of pitch.  Refused when the attitude needs a speed outside them."""
        vs = self.stall_speed(altitude)
        self.v_stall = vs

        def pitch(v):
            self.trim = self._trim(altitude, v, _path_angle(sink_rate, v))
            return math.radians(self.trim["theta_deg"])

        def trims(v):
            return self._trims(altitude, v, _path_angle(sink_rate, v))
        # the fastest approach it trims on this path (flaps out: not beyond their speeds' drag)
        hi = next((float(v) for v in range(120, int(vs), -5) if trims(float(v))), vs)
        # the slowest approach it trims on this path: at or just above the level-flight stall speed
        lo = next((vs + 0.05 * k for k in range(200) if trims(vs + 0.05 * k)), None)
        if lo is None:
            raise DefinitionError(f"aircraft = {self.name!r}: no steady approach on a {sink_rate:g} m/s sink path "
                                  f"within 10 m/s of its stall speed {vs:.3g} m/s (flaps {self.flaps:g})")
        top = pitch(lo)
        if theta > top:
            raise DefinitionError(f"theta0 = {math.degrees(theta):.4g} deg: must be at most {math.degrees(top):.3g} deg, "
                                  f"the pitch of {self.name}'s steady approach at its stall speed {vs:.3g} m/s (sink "
                                  f"{sink_rate:g} m/s, flaps {self.flaps:g})")
        if theta < pitch(hi):
            raise DefinitionError(f"theta0 = {math.degrees(theta):.4g} deg: must be at least {self.trim['theta_deg']:.3g} "
                                  f"deg, the pitch of {self.name}'s fastest steady approach, {hi:.3g} m/s")
        while True:
            mid = 0.5 * (lo + hi)
            th = pitch(mid)
            if abs(th - theta) <= tol or hi - lo < 1e-3:
                break
            lo, hi = (mid, hi) if th > theta else (lo, mid)
        return self.trim

    def stall_speed(self, altitude: float, lo: float = 10.0, tol: float = 0.05) -> float:
        """V_S1g: the slowest airspeed (m/s) at which JSBSim trims this aircraft in level flight in
        its current configuration (flaps, gear up) at its weight: the limit of its aerodynamic tables'
        lift (the first trimmable speed from 120 m/s down in steps of 10, then a bisection to ``tol``
        m/s).  Leaves the aircraft trimmed at that speed (trim again after)."""
        def trims(v):
            return self._trims(altitude, v, 0.0)
        hi = next((v for v in range(120, int(lo), -10) if trims(float(v))), None)
        if hi is None:
            raise DefinitionError(f"aircraft = {self.name!r}: no level flight between {lo:g} and 120 m/s with flaps "
                                  f"{self.flaps:g} (JSBSim's trim)")
        hi = float(hi)
        if trims(lo):
            return lo
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if trims(mid) else (mid, hi)
        return hi

    # --- the CG's motion in the fuselage model's coordinates -----------------------------------
    @property
    def mass_matrix(self) -> np.ndarray:
        f = self.fdm
        m = f["inertia/mass-slugs"] * SLUG
        return np.diag([m, m, f["inertia/iyy-slugs_ft2"] * SLUG * FT * FT])

    def state(self) -> np.ndarray:
        """[xG, zG (down), theta, xG_dot, zG_dot, theta_dot] (the pitch rate as theta_dot: wings level)."""
        f = self.fdm
        return np.array([self.x, -f["position/h-sl-ft"] * FT, f["attitude/theta-rad"], f["velocities/v-north-fps"] * FT,
                         f["velocities/v-down-fps"] * FT, f["velocities/q-rad_sec"]])

    def other_forces(self) -> np.ndarray:
        """Aerodynamics, propulsion and gravity as generalised forces on (x, z down, theta)."""
        f = self.fdm
        th = f["attitude/theta-rad"]
        fx = (f["forces/fbx-aero-lbs"] + f["forces/fbx-prop-lbs"]) * LBF
        fz = (f["forces/fbz-aero-lbs"] + f["forces/fbz-prop-lbs"]) * LBF
        my = (f["moments/m-aero-lbsft"] + f["moments/m-prop-lbsft"]) * LBF_FT
        m = f["inertia/mass-slugs"] * SLUG
        g = f["accelerations/gravity-ft_sec2"] * FT
        return np.array([fx * math.cos(th) + fz * math.sin(th), -fx * math.sin(th) + fz * math.cos(th) + m * g, my])

    def apply_water(self, Qw: np.ndarray):
        """The water's generalised force (x forward, z down, pitch bow-up) as the external reactions."""
        f = self.fdm
        f["external_reactions/water-x/magnitude"] = float(Qw[0]) / LBF
        f["external_reactions/water-z/magnitude"] = float(Qw[1]) / LBF
        half = float(Qw[2]) / (2.0 * COUPLE_IN * 0.0254) / LBF        # a nose-up moment: up ahead, down behind
        f["external_reactions/water-my-fore/magnitude"] = -half
        f["external_reactions/water-my-aft/magnitude"] = half

    def step(self):
        """One JSBSim step; the CG's horizontal travel integrated (trapezoid of the north speed)."""
        f = self.fdm
        v0 = np.array([f["velocities/v-north-fps"], f["velocities/v-down-fps"]]) * FT
        q0 = f["velocities/q-rad_sec"]
        dt = f.get_delta_t()
        if not f.run():
            raise RuntimeError("JSBSim stopped")
        v1 = np.array([f["velocities/v-north-fps"], f["velocities/v-down-fps"]]) * FT
        q1 = f["velocities/q-rad_sec"]
        self.x += 0.5 * (v0[0] + v1[0]) * dt
        self.qdd[:] = ((v1[0] - v0[0]) / dt, (v1[1] - v0[1]) / dt, (q1 - q0) / dt)
        return dt
