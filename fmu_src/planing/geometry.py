"""Hull definitions: TOML data in ``models/`` loaded, validated and sampled into station arrays.

Two kinds of hull:

``prismatic``  constant deadrise from the transom to the start of the bow, then a bow of length
    ``bow_length`` whose chine half-beam closes as a quarter ellipse, ``b_c = B/2 sqrt(1 - xi^2)``,
    while the keel rises as the complementary quarter ellipse,
    ``z_keel = bow_keel_rise (1 - sqrt(1 - xi^2))``, xi = 0 at the bow start, 1 at the stem.
    Deadrise stays constant.  This is how the Fridsma models are defined (see models/README.md).
``stations``   a variable-deadrise hull given as a table of x (m forward of the transom),
    deadrise, chine half-beam and keel height (m above the transom keel), interpolated linearly.
``fuselage``   an aircraft fuselage (seed ch. 6): a station table of x (m aft of the nose, the
    aircraft's fuselage stations), section radius (the vertical semi-axis), optional half-breadth
    (the horizontal semi-axis: elliptic sections; default the radius) and bottom height (m above
    the body's lowest line), interpolated linearly; the section law ``circle`` by default.  Inside,
    x runs forward from the tail as for a hull (the tail plays the transom).  Optional
    ``tail_separation_level`` (0-4, the seed's Figures 6.17-6.18): the flow leaves the tapering
    tail at level/4 of the way from the tail end to the end of the constant-section body, and the
    strips start there (the separation line acts as a transom); 0 keeps the whole tail wetted.

Lengths in metres, angles in degrees in the file and radians inside.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .checks import DefinitionError, finite_number, read_toml, refuse_unknown_keys, require
from .constants import G_STANDARD

@dataclass(frozen=True)
class Water:
    density: float = 1000.0              # kg/m^3 (fresh 1000, sea 1025)
    kinematic_viscosity: float = 1.14e-6  # m^2/s (fresh water, 15 C)
    gravity: float = G_STANDARD


@dataclass
class Hull:
    """A validated hull with its mass properties.  x measured forward from the transom."""
    name: str
    length: float                # keel length transom -> stem (m)
    x_table: np.ndarray          # station table (m from transom), increasing
    beta_table: np.ndarray       # deadrise (rad)
    half_beam_table: np.ndarray  # chine half-beam (m)
    keel_table: np.ndarray       # keel height above the transom keel (m)
    mass: float                  # kg
    lcg: float                   # m forward of the transom
    vcg: float                   # m above the keel at the transom
    pitch_gyradius: float        # m
    water: Water = field(default_factory=Water)
    bow_accelerometer: float = float("nan")   # m forward of the transom
    design_speed: float | None = None          # m/s, optional default for runs
    depth: float = float("nan")                # m, keel-to-deck height at the transom (flat sheer)
    description: str = ""
    source_file: str = ""
    section_law: str = "wedge"                 # the section law by name (planing.hydro.sections)
    roll_gyradius: float = float("nan")        # m (needed for a run with roll)
    radius_table: np.ndarray | None = None     # a fuselage's section radius (vertical semi-axis, m)
    strips_from: float = 0.0                   # m forward of the aft end where the strips begin (tail separation)
    kind: str = "hull"                         # "hull" or "fuselage"

    @property
    def is_fuselage(self) -> bool:
        return self.kind == "fuselage"

    @property
    def beam(self) -> float:
        return 2.0 * float(self.half_beam_table.max())

    @property
    def iyy(self) -> float:
        return self.mass * self.pitch_gyradius ** 2

    @property
    def ixx(self) -> float:
        return self.mass * self.roll_gyradius ** 2

    def stations(self, ns: int) -> dict[str, np.ndarray]:
        """Sample the hull at ns equally spaced stations from the transom (x = 0) to the stem.

        Returns x (from transom), x_prime (body, from the CG), beta, half_beam (chine), keel_depth
        (z'_k: keel depth below the CG along z', = VCG - keel height), depth (deck height above the
        keel), weight (trapezoid, m).
        """
        require(isinstance(ns, (int, np.integer)) and ns >= 10, "Ns", ns, "an integer >= 10")
        x = np.linspace(self.strips_from, self.length, int(ns))
        beta = np.interp(x, self.x_table, self.beta_table)
        bc = np.interp(x, self.x_table, self.half_beam_table)
        keel = np.interp(x, self.x_table, self.keel_table)
        zk = self.vcg - keel
        w = np.full(ns, x[1] - x[0])
        w[0] *= 0.5
        w[-1] *= 0.5
        out = {"x": x, "x_prime": x - self.lcg, "beta": beta, "half_beam": bc,
               "keel_depth": zk, "depth": self.depth - keel, "weight": w}
        if self.radius_table is not None:     # a fuselage: the section's height is its diameter
            out["radius"] = np.interp(x, self.x_table, self.radius_table)
            out["depth"] = 2.0 * out["radius"]
        return out

    def scaled(self, s: float) -> "Hull":
        """Geometrically similar hull at scale s (Froude similitude: mass x s^3)."""
        return Hull(self.name + f"_x{s:g}", self.length * s, self.x_table * s, self.beta_table.copy(),
                    self.half_beam_table * s, self.keel_table * s, self.mass * s ** 3, self.lcg * s,
                    self.vcg * s, self.pitch_gyradius * s, self.water, self.bow_accelerometer * s,
                    None if self.design_speed is None else self.design_speed * math.sqrt(s),
                    self.depth * s, self.description, self.source_file, self.section_law,
                    self.roll_gyradius * s, None if self.radius_table is None else self.radius_table * s,
                    self.strips_from * s, self.kind)


def _prismatic_table(g: dict, where: str):
    L = finite_number(g, "length", where, lo=0.0)
    B = finite_number(g, "beam", where, lo=0.0)
    beta = finite_number(g, "deadrise_deg", where, lo=0.0, hi=60.0)
    lb = finite_number(g, "bow_length", where, default=0.0, lo=0.0, lo_open=False)
    require(lb < L, f"{where}.bow_length", lb, f"< length ({L})")
    rise = finite_number(g, "bow_keel_rise", where, default=0.0, lo=0.0, lo_open=False)
    n_bow = 41 if lb > 0 else 0
    xi = np.linspace(0.0, 1.0, n_bow)[1:] if n_bow else np.zeros(0)
    x = np.concatenate([[0.0, L - lb], L - lb + lb * xi]) if lb > 0 else np.array([0.0, L])
    root = np.concatenate([[1.0, 1.0], np.sqrt(np.clip(1.0 - xi ** 2, 0.0, 1.0))]) if lb > 0 else np.ones(2)
    half_beam = 0.5 * B * root
    keel = rise * (1.0 - root)
    return L, x, np.full(x.size, math.radians(beta)), half_beam, keel


def _station_columns(t: dict, keys, where: str) -> dict:
    """The station table's columns as float arrays: each a list of 2 to 10000 finite numbers, all
    of one length (refused naming the column)."""
    cols = {}
    for key in keys:
        v = t.get(key)
        require(isinstance(v, list) and 2 <= len(v) <= 10_000 and all(
            isinstance(e, (int, float)) and not isinstance(e, bool) for e in v), f"{where}.stations.{key}", v,
            "a list of 2 to 10000 numbers")
        a = np.asarray(v, dtype=float)
        require(bool(np.all(np.isfinite(a))), f"{where}.stations.{key}", v, "finite numbers")
        cols[key] = a
    n = {len(c) for c in cols.values()}
    require(len(n) == 1, f"{where}.stations", {k: len(c) for k, c in cols.items()}, "lists of equal length")
    return cols


def _stations_table(g: dict, where: str):
    t = g.get("stations")
    require(isinstance(t, dict), f"{where}.stations", t, "a table with x, deadrise_deg, chine_half_beam, keel_height")
    cols = _station_columns(t, ("x", "deadrise_deg", "chine_half_beam", "keel_height"), where)
    x = cols["x"]
    require(bool(np.all(np.diff(x) > 0)), f"{where}.stations.x", x.tolist(), "strictly increasing")
    require(abs(x[0]) < 1e-12, f"{where}.stations.x[0]", float(x[0]), "0 (the transom)")
    b = cols["deadrise_deg"]
    require(bool(np.all((b > 0) & (b < 60))), f"{where}.stations.deadrise_deg", b.tolist(), "in (0, 60) deg")
    hb = cols["chine_half_beam"]
    require(bool(np.all(hb >= 0)) and hb.max() > 0, f"{where}.stations.chine_half_beam", hb.tolist(),
            ">= 0 with a positive maximum")
    return float(x[-1]), x, np.radians(b), hb, cols["keel_height"]


FUSELAGE_STATION_KEYS = ("x", "radius", "half_breadth", "bottom_height")
TAIL_LEVELS = 4


def _fuselage_table(g: dict, where: str):
    """A fuselage's station table (x aft of the nose) turned into the hull convention (x forward of
    the tail end): (L, x, beta, half-breadth, bottom height, radius, strips_from)."""
    t = g.get("stations")
    require(isinstance(t, dict), f"{where}.stations", t, "a table with x, radius, bottom_height (and half_breadth)")
    cols = _station_columns(t, [k for k in FUSELAGE_STATION_KEYS if k != "half_breadth" or k in t], where)
    x = cols["x"]
    require(abs(x[0]) < 1e-12, f"{where}.stations.x[0]", float(x[0]), "0 (the nose)")
    require(bool(np.all(np.diff(x) > 0)), f"{where}.stations.x", x.tolist(), "strictly increasing (m aft of the nose)")
    r = cols["radius"]
    require(bool(np.all(r >= 0)) and r.max() > 0, f"{where}.stations.radius", r.tolist(),
            ">= 0 m with a positive maximum")
    hb = cols.get("half_breadth", r)
    require(bool(np.all((hb > 0) == (r > 0))) and bool(np.all(hb >= 0)), f"{where}.stations.half_breadth",
            hb.tolist(), ">= 0 m, positive where the radius is")
    zb = cols["bottom_height"]
    require(bool(np.all(zb >= 0)), f"{where}.stations.bottom_height", zb.tolist(),
            ">= 0 m (above the body's lowest line)")
    L = float(x[-1])
    xf = (L - x)[::-1]              # forward of the tail end
    r, hb, zb = r[::-1].copy(), hb[::-1].copy(), zb[::-1].copy()
    level = g.get("tail_separation_level", 0)
    require(isinstance(level, int) and not isinstance(level, bool) and 0 <= level <= TAIL_LEVELS,
            f"{where}.tail_separation_level", level, f"an integer in [0, {TAIL_LEVELS}]")
    rmax = r.max()
    body = np.flatnonzero(r >= rmax * (1 - 1e-9))      # the constant-section body
    strips_from = level / TAIL_LEVELS * float(xf[body[0]])
    return L, xf, np.full(xf.size, 0.5 * math.pi), hb, zb, r, strips_from


# the keys a body file may hold (a typo is refused, naming it, as in scenario files)
HULL_KEYS = {
    "name": None, "description": None,
    "geometry": {"kind", "length", "beam", "deadrise_deg", "bow_length", "bow_keel_rise", "depth", "section_law",
                 "stations", "tail_separation_level"},
    "mass": {"mass", "load_coefficient", "lcg", "vcg", "pitch_gyradius", "roll_gyradius"},
    "water": {"density", "kinematic_viscosity", "gravity"},
    "instruments": {"bow_accelerometer"},
    "condition": {"speed"},
}


def hull_from_dict(d: dict, source: str = "") -> Hull:
    """Validate a hull definition (the parsed TOML) and build a :class:`Hull`."""
    refuse_unknown_keys({k: v for k, v in d.items() if k != "geometry"}, HULL_KEYS)
    g0 = d.get("geometry")
    if isinstance(g0, dict):
        refuse_unknown_keys({k: v for k, v in g0.items() if k != "stations"}, {k: None for k in HULL_KEYS["geometry"]},
                            "geometry.")
        if isinstance(g0.get("stations"), dict):
            known = FUSELAGE_STATION_KEYS if g0.get("kind") == "fuselage" else (
                "x", "deadrise_deg", "chine_half_beam", "keel_height")
            for k in g0["stations"]:
                require(k in known, f"geometry.stations.{k}", g0["stations"][k], f"a known key: {sorted(known)}")
        if g0.get("kind") != "fuselage":
            require("tail_separation_level" not in g0, "geometry.tail_separation_level",
                    g0.get("tail_separation_level"), "given for a fuselage only (geometry.kind = 'fuselage')")
    require(isinstance(d.get("name"), str) and d["name"], "name", d.get("name"), "a non-empty string")
    g = d.get("geometry")
    require(isinstance(g, dict), "geometry", g, "a table")
    kind = g.get("kind", "prismatic")
    builders = {"prismatic": _prismatic_table, "stations": _stations_table, "fuselage": _fuselage_table}
    require(kind in builders, "geometry.kind", kind, f"one of {sorted(builders)}")
    radius, strips_from = None, 0.0
    if kind == "fuselage":
        L, x, beta, hb, keel, radius, strips_from = _fuselage_table(g, "geometry")
    else:
        L, x, beta, hb, keel = builders[kind](g, "geometry")
    from .hydro.sections import section_law
    fuselage_laws = ("circle", "korobkin")
    law = g.get("section_law", "circle" if kind == "fuselage" else "wedge")
    section_law(law)   # refused by name when unknown
    if kind == "fuselage":
        require(law in fuselage_laws, "geometry.section_law", law, f"one of {list(fuselage_laws)} for a fuselage")
    else:
        require(law not in fuselage_laws, "geometry.section_law", law, "a hull's law (circular sections need "
                "geometry.kind = 'fuselage' with a radius table)")

    wt = d.get("water", {})
    water = Water(
        density=finite_number(wt, "density", "water", default=1000.0, lo=0.0),
        kinematic_viscosity=finite_number(wt, "kinematic_viscosity", "water", default=1.14e-6, lo=0.0),
        gravity=finite_number(wt, "gravity", "water", default=G_STANDARD, lo=0.0),
    )
    m = d.get("mass")
    require(isinstance(m, dict), "mass", m, "a table")
    if "mass" in m:
        mass = finite_number(m, "mass", "mass", lo=0.0)
    else:
        # load coefficient C_Delta = Delta/(rho g B^3), seed Table 2.1
        cd = finite_number(m, "load_coefficient", "mass", lo=0.0)
        mass = cd * water.density * (2.0 * hb.max()) ** 3
    lcg = finite_number(m, "lcg", "mass", lo=0.0, hi=L)
    if kind == "fuselage":
        lcg = L - lcg        # given aft of the nose
    vcg = finite_number(m, "vcg", "mass", lo=0.0)
    ryy = finite_number(m, "pitch_gyradius", "mass", lo=0.0)
    rxx = finite_number(m, "roll_gyradius", "mass", lo=0.0) if "roll_gyradius" in m else float("nan")
    ins = d.get("instruments", {})
    acc = finite_number(ins, "bow_accelerometer", "instruments", default=0.1 * L if kind == "fuselage" else 0.9 * L,
                        lo=0.0, hi=L, lo_open=False, hi_open=False)
    if kind == "fuselage":
        acc = L - acc        # given aft of the nose
    cond = d.get("condition", {})
    speed = finite_number(cond, "speed", "condition", lo=0.0) if "speed" in cond else None
    # hull depth (keel to deck at the transom): default twice the VCG, the CG at mid-depth
    if kind == "fuselage":
        require("depth" not in g, "geometry.depth", g.get("depth"), "absent for a fuselage (its sections' height is "
                "their diameter)")
        depth = float(np.max(keel + 2.0 * radius))
    else:
        depth = finite_number(g, "depth", "geometry", default=2.0 * vcg, lo=vcg)
    return Hull(d["name"], L, x, beta, hb, keel, mass, lcg, vcg, ryy, water, acc, speed, depth,
                d.get("description", ""), source, law, rxx, radius, strips_from,
                "fuselage" if kind == "fuselage" else "hull")


def load_hull(path: str | Path) -> Hull:
    """Load a hull TOML file (a name in models/ or a path)."""
    p = resolve_model(path)
    return hull_from_dict(read_toml(p, "body file"), str(p))


def models_dir() -> Path:
    return Path(__file__).resolve().parents[2] / "models"


def path_exists(p: Path) -> bool:
    """p exists (False for a name the file system cannot hold: too long, a NUL in it)."""
    try:
        return p.exists()
    except (OSError, ValueError):
        return False


def resolve_model(name: str | Path) -> Path:
    p = Path(name)
    if not all(len(part) <= 255 for part in p.parts):
        raise DefinitionError(f"hull {str(name)[:60]!r}...: must be a model name or path whose parts are at most "
                              "255 characters")
    if p.suffix != ".toml":
        p = models_dir() / f"{name}.toml"
    elif not path_exists(p) and path_exists(models_dir() / p.name):
        p = models_dir() / p.name
    if not path_exists(p):
        known = sorted(q.stem for q in models_dir().glob("*.toml"))
        raise DefinitionError(f"hull {str(name)!r} not found; known models: {known}")
    return p
