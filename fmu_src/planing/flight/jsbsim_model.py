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

from ..checks import DefinitionError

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


class JSBSimAircraft:
    """One JSBSim aircraft flying over calm water, with the water's loads as inputs."""

    def __init__(self, name: str, *, altitude: float, airspeed: float, gamma: float, theta: float,
                 flaps: float = 1.0, throttle: float = 0.0, rate: float = 120.0):
        self.fdm = _fdm(derived_root(name))
        if not self.fdm.load_model(name):
            raise DefinitionError(f"aircraft = {name!r}: JSBSim could not load it")
        f = self.fdm
        f.set_dt(1.0 / rate)
        f["ic/terrain-elevation-ft"] = -1000.0          # no gear contact: the water is the fuselage model's
        f["ic/h-sl-ft"] = altitude / FT
        alpha = theta - gamma      # the body velocities of the flight path gamma at the pitch theta
        f["ic/theta-deg"] = math.degrees(theta)
        f["ic/psi-true-deg"] = 0.0
        f["ic/phi-deg"] = 0.0
        f["ic/u-fps"] = airspeed * math.cos(alpha) / FT
        f["ic/w-fps"] = airspeed * math.sin(alpha) / FT
        f["ic/v-fps"] = 0.0
        # one-step integrators: a force set before a step acts in that step (JSBSim's default
        # Adams-Bashforth rates spread it over the following steps, which a coupling cannot follow)
        for k in ("rate/rotational", "rate/translational"):
            f[f"simulation/integrator/{k}"] = 1            # rectangular Euler
        for k in ("position/rotational", "position/translational"):
            f[f"simulation/integrator/{k}"] = 2            # trapezoidal
        if not f.run_ic():
            raise DefinitionError(f"aircraft {name!r}: JSBSim refused the initial conditions")
        f["propulsion/set-running"] = -1
        self.n_engines = f.get_propulsion().get_num_engines()
        for i in range(self.n_engines):
            f[f"fcs/throttle-cmd-norm[{i}]"] = throttle
        f["fcs/flap-cmd-norm"] = flaps
        f["gear/gear-cmd-norm"] = 0.0
        self.x = 0.0
        self.qdd = np.zeros(3)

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
