"""Scenarios as data: a TOML file says which hull, which sea, which numerics and which study.

Schema (every table optional except [scenario]; unknown keys are refused, naming the key):

[scenario]  kind = "rao" | "calm_sweep" | "regular" | "irregular" | "run" (any sea) | "verify" |
            "cosim" | "ditching" (a fuselage, planing.core.fuselage) | "section_drop"
            (planing.core.section_drop);  hull = name in models/ or path;  title = free text.
            Each kind reads only its tables (READS below; a fuselage's ditching or verify: [model],
            [motion], [verify]); any other table is refused by name
[model]     every option of the options table (planing.core.options: MODEL_OPTIONS, the physics, and
            NUMERICS: ns, dt, integrator, tolerance, dofs; an angle's key ends in _deg), record_dt
            (dt), speed (m/s) or v_over_sqrtL (knot/ft^0.5; default the hull's [condition] speed)
[sea]       planing.core.sea.SEA_KEYS; [motion] planing.core.fuselage.MOTION_KEYS; [rao], [calm], [run]
            and [verify] RAO_KEYS, CALM_KEYS, RUN_KEYS and VERIFY_KEYS below: each key declared once
            (planing.core.checks.Key: type, default, range, unit, the table kinds that read it), which
            the reader checks, the studies read and a test holds the README's reference to
[cosim]     kind = "cosim": a system of FMUs (planing.fmi.cosim.system), master = "fmpy" | "libcosim" | "ecos" | "both" | "all",
            stop_speed (m/s, 0.5: a ditching's stop, the forward speed at or below which it counts as stopped)
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ..core.checks import DefinitionError, Key, check_table, finite_number, keys_of, read_toml, require
from ..core.constants import DEFAULT_STOP_SPEED, speed_from_v_over_sqrtL
from ..core.geometry import Hull, load_hull, path_exists
from ..core.options import NUMERICS, OPTIONS, ModelOptions, options_from_table, refuse_unread
from ..fmi.cosim.system import SYSTEM_KEYS
from ..core.sea import SEA_KEYS, WaveComponents, sea_from_dict

if TYPE_CHECKING:     # (the compiled core loads when a model is built, not when a scenario is read)
    from ..core.dynamics.model import Model

KINDS = ("rao", "calm_sweep", "regular", "irregular", "run", "cosim", "verify", "ditching", "section_drop")
SCENARIO_KEYS = keys_of(
    Key("kind", "string", None, choices=KINDS, description="the study (READS: the tables each reads)"),
    Key("hull", "text", None, description="a body in models/ by name, or a path (not for cosim or section_drop)"),
    Key("title", "text", None, description="free text, at most 2000 characters"),
    Key("description", "text", None, description="free text, at most 2000 characters"))

# the study tables, declared once (planing.core.checks.Key): the reader checks them, the studies read
# their defaults, a test holds the README's scenario reference to them
RAO_KEYS = keys_of(
    Key("wavelengths_over_length", "real_list", [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0], "-", 0.1, 50.0,
        description="the wavelengths of the RAO over the hull length"),
    Key("height_over_beam", "real", 0.111, "-", 0.0, None, True, description="wave height / beam"),
    Key("height", "real", None, "m", 0.0, None, True, description="wave height (instead of height_over_beam)"),
    Key("periods", "integer", 20, "-", 1, 1000, description="steady encounter periods analysed per wave"),
    Key("settle_periods", "integer", 5, "-", 0, 1000, description="encounter periods settled before them"),
    Key("headings_deg", "real_list", None, "deg", -180.0, 180.0,
        description="the RAO per heading (default [sea] heading_deg or 0)"))
CALM_KEYS = keys_of(
    Key("v_over_sqrtL", "real_list", [3.0, 4.0, 5.0, 6.0, 7.0], "knot/ft^0.5", 0.1, 30.0, description="speeds"),
    Key("speeds", "real_list", None, "m/s", 1e-3, 200.0, description="speeds (instead of v_over_sqrtL)"),
    Key("porpoising", "bool", True, description="a free run at each speed to find porpoising"),
    Key("porpoising_duration", "real", 30.0, "s", 1.0, 3600.0, description="its duration"))
# the simulated time of a run by kind when [run] duration is not given (s): a regular run needs its
# steady response (periods), an irregular one its statistics (many encounters)
DEFAULT_RUN_DURATION = {"regular": 100.0, "irregular": 300.0, "run": 300.0}


def run_duration(kind: str, run: dict) -> float:
    """[run] duration, or the kind's default (DEFAULT_RUN_DURATION): the one place that says it."""
    return float(run["duration"]) if run.get("duration") is not None else DEFAULT_RUN_DURATION.get(kind, 300.0)


RUN_KEYS = keys_of(
    Key("duration", "real", None, "s", 0.0, 1e5, True, False,
        description="default 100 s regular, 300 s irregular and run (DEFAULT_RUN_DURATION)"),
    Key("settle", "real", None, "s", 0.0, description="before the statistics (default 3 ramp times irregular, "
        "0 regular); at most the duration"),
    Key("seeds", "integer_list", [], "-", 0, 2 ** 32 - 1, description="more random-phase seeds (irregular)"),
    Key("accelerometer_cutoff_hz", "real", 0.0, "Hz", 0.0, 1e4, False, True, description="the impact "
        "statistics of a low-pass filtered record beside the raw (irregular; 0: raw only): a causal Butterworth "
        "at the body's scale, below the record's Nyquist frequency"),
    Key("accelerometer_order", "integer", 2, "-", 1, 8, description="the accelerometer filter's order"))
# [verify]: the grid (Ns, dt: lists of the options table's ns and dt, its integrator(s): the
# options table's names) and its times; the ranges that depend on another key (step, steady_after,
# ramp_time below the duration) are checked with it
VERIFY_KEYS = keys_of(
    Key("ns", "option_list", [40, 80, 120, 160, 200], description="the grid's Ns (seed Table 3.3)"),
    Key("dt", "option_list", [0.01, 0.002, 0.001, 0.0005, 0.0002], "s",
        description="the grid's dt (seed Table 3.3; each divides step)"),
    Key("integrator", "option", None, description="the grid's integrator (default the [model] integrator)"),
    Key("integrators", "option_list", [], description="a comparison of integrators at integrator_ns"),
    Key("integrator_ns", "integer", 80, "-", OPTIONS["ns"].lo, OPTIONS["ns"].hi, description="their Ns"),
    Key("step", "real", 0.01, "s", 0.0, 1.0, True, False, description="communication step (at most the duration)"),
    Key("duration", "real", 100.0, "s", 0.0, 1e4, True, False, description="each case's simulated time"),
    Key("steady_after", "real", None, "s", 0.0, description="the RMSE's start (default the ramp + 5 s or a fifth of "
        "the duration; a fuselage's: 0); below the duration"),
    Key("ramp_time", "real", None, "s", 0.0, description="the waves' ramp (default three encounter periods); below "
        "the duration"),
    Key("target_rmse", "real", 1e-3, "-", 0.0, None, True, description="the recommendation's error target"),
    Key("merson_tolerance", "real", 0.0, "-", 0.0, 1.0, description="Zarnick's variable-step Merson (0: none)"))
# cosim.master: which masters run a co-simulation
MASTERS = {"fmpy": ("fmpy",), "libcosim": ("libcosim",), "ecos": ("ecos",), "both": ("fmpy", "libcosim"),
           "all": ("fmpy", "libcosim", "ecos")}
# [cosim]: the system's keys (planing.fmi.cosim.system.SYSTEM_KEYS) and the scenario's master and stop
COSIM_KEYS = {**SYSTEM_KEYS, **keys_of(
    Key("master", "string", "fmpy", choices=tuple(MASTERS),
        description="which masters run it (both: fmpy and libcosim; all: the three)"),
    Key("stop_speed", "real", DEFAULT_STOP_SPEED, "m/s", 0.0, None, True,
        description="a ditching counts as stopped at or below this forward speed"))}
STUDY_KEYS = {"rao": RAO_KEYS, "calm": CALM_KEYS, "run": RUN_KEYS}

ALLOWED = {
    "scenario": set(SCENARIO_KEYS),
    "model": {o.scenario_key for o in OPTIONS.values()} | {"record_dt", "speed", "v_over_sqrtL"},
    "sea": set(SEA_KEYS),          # planing.core.sea.SEA_KEYS: types, defaults, ranges, the FMUs' names
    "rao": set(RAO_KEYS), "calm": set(CALM_KEYS), "run": set(RUN_KEYS),
    "cosim": set(COSIM_KEYS),
    "verify": set(VERIFY_KEYS),
    "motion": None,      # kind = "ditching": planing.core.fuselage.MOTION_KEYS (checked there)
    "section": None,     # kind = "section_drop": planing.core.section_drop (checked there)
    "drop": None,
    "water": None,
}
# keys of one table that say the same thing: given together, they are refused (neither silently wins)
SAME_THING = {"model": [("speed", "v_over_sqrtL")],
              "sea": [("height", "height_over_beam"), ("wavelength", "wavelength_over_length"),
                      ("significant_height", "h13_over_beam")],
              "rao": [("height", "height_over_beam")],
              "calm": [("v_over_sqrtL", "speeds")]}


@dataclass
class Scenario:
    raw: dict
    path: Path | None
    kind: str
    hull: Hull
    ns: int
    dt: float
    integrator: str
    tolerance: float
    record_dt: float
    speed: float
    options: ModelOptions
    ramp_given: bool = False     # [model] ramp_time given: used instead of the default ramp
    dofs: tuple = ("heave", "pitch")

    def model(self, waves: WaveComponents | None = None, speed: float | None = None) -> Model:
        from ..core.dynamics.model import Model
        return Model(self.hull, self.ns, self.speed if speed is None else speed,
                     waves if waves is not None else WaveComponents.calm(), ModelOptions(**vars(self.options)),
                     self.dofs)

    def sea_model(self, waves: WaveComponents | None = None) -> Model:
        """A model in the scenario's sea (or the given waves), its wave ramp the scenario's
        ramp_time or, by default, a few encounter periods (planing.core.simulate.default_ramp)."""
        from ..core.simulate import default_ramp
        m = self.model(self.waves() if waves is None else waves)
        return m if self.ramp_given else m.update(ramp_time=default_ramp(m))

    def table(self, name: str) -> dict:
        return self.raw.get(name, {})

    def waves(self) -> WaveComponents:
        return sea_from_dict(self.table("sea"), speed=self.speed, length=self.hull.length, beam=self.hull.beam,
                             g=self.hull.water.gravity)


def scenario_from_dict(d: dict, path: Path | None = None) -> Scenario:
    for tname, t in d.items():
        require(tname in ALLOWED, "table", tname, f"one of {sorted(ALLOWED)}")
        require(isinstance(t, dict), tname, t, "a table")
        for k in t:
            if ALLOWED[tname] is not None:
                require(k in ALLOWED[tname], f"{tname}.{k}", t[k], f"a known key of [{tname}]: {sorted(ALLOWED[tname])}")
        for a, b in SAME_THING.get(tname, []):
            if isinstance(t, dict) and a in t and b in t:
                raise DefinitionError(f"{tname}.{a} = {t[a]!r} and {tname}.{b} = {t[b]!r}: both given, and they say "
                                      f"the same thing; give one")
    sc = d.get("scenario", {})
    kind = sc.get("kind")
    require(kind in KINDS, "scenario.kind", kind, f"one of {list(KINDS)}")
    for key in ("title", "description"):
        if key in sc:
            require(isinstance(sc[key], str) and len(sc[key]) <= 2000, f"scenario.{key}", sc[key],
                    "a text of at most 2000 characters")
    if kind == "cosim":
        return cosim_scenario(d, path)
    if kind == "section_drop":
        from ..core.section_drop import section_drop_from_dict
        for t in d:
            require(t in ("scenario", "section", "drop", "water"), f"[{t}]", "a table", "absent from a kind = "
                    "'section_drop' scenario (it reads [section], [drop] and [water])")
        return SectionDropScenario(d, path, section_drop_from_dict(d))
    for t in ("motion", "section", "drop", "water"):
        require(t not in d or (t == "motion" and kind in ("ditching", "verify")), f"[{t}]", "a table",
                "given in a ditching or verify ([motion]) or section_drop scenario only")
    hull_ref = sc.get("hull")
    require(isinstance(hull_ref, str) and hull_ref, "scenario.hull", hull_ref, "a model name or a path")
    if path is not None and not Path(hull_ref).is_absolute() and path_exists(path.parent / hull_ref):
        hull_ref = str(path.parent / hull_ref)
    hull = load_hull(hull_ref)
    m = d.get("model", {})
    num = {o.name: (o.check(m[o.name], "model") if o.name in m else o.default) for o in NUMERICS}
    ns, dt, integ, tol, dofs = num["ns"], num["dt"], num["integrator"], num["tolerance"], num["dofs"]
    rdt = finite_number(m, "record_dt", "model", default=dt, lo=0.0)
    if kind == "ditching" or (kind == "verify" and hull.is_fuselage):
        return _ditching_scenario(d, path, hull, m, num, rdt, kind)
    require(not hull.is_fuselage, "scenario.hull", hull.name, "a planing hull for a kind = " + repr(kind) +
            " scenario (a fuselage runs in kind = 'ditching')")
    if "speed" in m:
        U = finite_number(m, "speed", "model", lo=0.0)
    elif "v_over_sqrtL" in m:
        U = speed_from_v_over_sqrtL(finite_number(m, "v_over_sqrtL", "model", lo=0.0), hull.length)
    else:
        require(hull.design_speed is not None, "model.speed", None, "given (the hull file has no [condition] speed)")
        U = hull.design_speed
    opts = options_from_table(m, "model", hull)   # (each value checked first: a bad one gets its range)
    refuse_unread(m, hull)
    if "roll" in dofs:
        require(math.isfinite(hull.roll_gyradius), "mass.roll_gyradius", hull.roll_gyradius,
                f"given in the body file {hull.source_file or hull.name} for a run with roll")
    require(rdt >= dt * (1 - 1e-9) and rdt <= 1.0, "model.record_dt", rdt, f"in [dt = {dt:g} s, 1 s]")
    _check_study_tables(d, kind)
    _check_tables_read(d, kind)
    return Scenario(d, path, kind, hull, ns, dt, integ, tol, rdt, U, opts, "ramp_time" in m, dofs)


# the tables each kind of a hull's scenario reads: any other would run silently without being applied
READS = {"rao": ("scenario", "model", "rao", "sea"), "calm_sweep": ("scenario", "model", "calm"),
         "regular": ("scenario", "model", "sea", "run"), "irregular": ("scenario", "model", "sea", "run"),
         "run": ("scenario", "model", "sea", "run"), "verify": ("scenario", "model", "sea", "verify")}


def _check_tables_read(d: dict, kind: str):
    """Refuse, by name, a table the kind never reads (a [verify] in a regular run, a [run] in an
    RAO) and, in an RAO, a [sea] key other than the heading (the RAO's waves are its [rao]'s)."""
    reads = READS[kind]
    for t in d:
        require(t in reads, f"[{t}]", "a table", f"absent from a kind = {kind!r} scenario (it reads "
                + ", ".join(f"[{r}]" for r in reads) + ")")
    if kind == "rao":
        for k in d.get("sea", {}):
            require(k == "heading_deg", f"sea.{k}", d["sea"][k], "absent from a kind = 'rao' scenario: its waves are "
                    "the [rao] table's (height, wavelengths_over_length); [sea] gives only heading_deg")


def _ditching_scenario(d, path, hull, m, num, rdt, kind="ditching"):
    from ..core.fuselage import motion_from_dict
    require(hull.is_fuselage, "scenario.hull", hull.name, "a fuselage body (geometry.kind = 'fuselage') for a "
            "ditching scenario")
    for key in ("speed", "v_over_sqrtL"):
        require(key not in m, f"model.{key}", m.get(key), "absent in a ditching scenario (the [motion] gives the speed)")
    require("dofs" not in m, "model.dofs", m.get("dofs"), "absent in a ditching scenario (surge, heave and pitch; the "
            "[motion] kind holds what is prescribed)")
    # the tables a ditching reads: a [sea], [run], [rao], [calm] would run silently without being applied
    for t in ("sea", "run", "rao", "calm", "cosim", "section", "drop", "water") + (("verify",) if kind == "ditching"
                                                                                   else ()):
        require(t not in d, f"[{t}]", "a table", f"absent from a kind = {kind!r} scenario of a fuselage (it reads "
                "[model], [motion]" + (" and [verify]" if kind == "verify" else "") + "; a ditching is in calm water)")
    opts = options_from_table(m, "model", hull)       # over the fuselage kind's defaults
    refuse_unread(m, hull)        # (the user's keys; a fuselage's own defaults are its kind's)
    motion = motion_from_dict(d.get("motion", {}), path.parent if path is not None else None)
    dt = num["dt"]
    require(rdt >= dt * (1 - 1e-9) and rdt <= 1.0, "model.record_dt", rdt, f"in [dt = {dt:g} s, 1 s]")
    require(motion.duration / rdt <= 1e6, "model.record_dt", rdt, ">= motion.duration / 1e6 s")
    require(motion.duration >= rdt * (1 - 1e-9), "motion.duration", motion.duration,
            f">= model.record_dt = {rdt:g} s (at least one step and one record after the start)")
    if kind == "verify":       # a fuselage's verification: a free or rig motion, no sea
        require(motion.is_free, "motion.kind", motion.kind, "'free' or 'rig' for a verification study (a prescribed "
                "motion integrates nothing)")
        require("sea" not in d, "[sea]", "a table", "absent in a fuselage's verification (calm water)")
        _check_verify_table(d.get("verify", {}))
    sc = Scenario(d, path, kind, hull, num["ns"], dt, num["integrator"], num["tolerance"], rdt, motion.xG_dot,
                  opts, False, ("surge", "heave", "pitch"))
    sc.motion = motion
    return sc


@dataclass
class SectionDropScenario:
    """A 2D water-entry scenario (planing.core.section_drop)."""
    raw: dict
    path: Path | None
    drop: object
    kind: str = "section_drop"


def _check_study_tables(d: dict, kind: str):
    """Types and ranges of the study tables ([rao], [calm], [run], and the sea a study needs),
    refused naming the field before anything runs."""
    for table, keys in STUDY_KEYS.items():
        check_table(d.get(table, {}), keys, table)
    run = d.get("run", {})
    if "settle" in run:
        dur = run_duration(kind, run)      # (a regular run's default is 100 s, not 300: its settle within it)
        finite_number(run, "settle", "run", lo=0.0, lo_open=False, hi=dur)
    sea_kind = d.get("sea", {}).get("kind", "calm")
    if kind == "regular":
        require(sea_kind == "regular", "sea.kind", sea_kind, "\"regular\" for a regular run (kind = \"run\" takes any sea)")
    if kind == "irregular":
        require(sea_kind in ("zarnick10", "spectrum"), "sea.kind", sea_kind,
                "\"zarnick10\" or \"spectrum\" for an irregular run")
    if kind == "verify":
        require(sea_kind != "calm", "sea.kind", sea_kind, "a regular or irregular sea for a verification study")
    if "verify" in d:
        _check_verify_table(d["verify"])
    for key in ("seed", "components"):      # (the rest of [sea] is checked as the sea is built)
        if key in d.get("sea", {}):
            SEA_KEYS[key].check(d["sea"], "sea")


def _check_verify_table(v: dict):
    """Types and ranges of [verify], before anything is built or run: the grid lists (distinct, each
    value inside the options' bounds), the integrators by name, the times in order
    (0 <= ramp_time, steady_after < duration; step <= duration)."""
    from ..core.dynamics.integrators import METHODS
    for key, opt in (("ns", "ns"), ("dt", "dt")):
        if key in v:
            x = v[key]
            require(isinstance(x, list) and x, f"verify.{key}", x, f"a non-empty list ({OPTIONS[opt].allowed()})")
            for e in x:
                OPTIONS[opt].check(e, "verify")
            require(len(set(x)) == len(x), f"verify.{key}", x, "distinct values")
    if "integrator" in v:
        OPTIONS["integrator"].check(v["integrator"], "verify")
    if "integrators" in v:
        x = v["integrators"]
        require(isinstance(x, list) and all(isinstance(e, str) and e in METHODS for e in x) and len(set(x)) == len(x),
                "verify.integrators", x, f"a list of distinct integrators of {sorted(METHODS)}")
    check_table(v, VERIFY_KEYS, "verify")       # (the option lists above: by the options table)
    duration = float(VERIFY_KEYS["duration"].get(v))
    finite_number(v, "step", "verify", default=0.01, lo=0.0, hi=min(duration, 1.0), hi_open=False)
    for key in ("steady_after", "ramp_time"):
        if key in v:
            finite_number(v, key, "verify", lo=0.0, lo_open=False, hi=duration)




@dataclass
class CosimScenario:
    """A co-simulation scenario: a system of FMUs (see planing.fmi.cosim.system) and the master."""
    raw: dict
    path: Path | None
    system: object
    master: str          # "fmpy" | "libcosim" | "ecos" | "both" (fmpy and libcosim) | "all" (the three)
    stop_speed: float = DEFAULT_STOP_SPEED    # m/s: a ditching counts as stopped at or below this forward speed
    kind: str = "cosim"


def cosim_scenario(d: dict, path: Path | None) -> CosimScenario:
    from ..fmi.cosim.system import system_from_dict
    for t in ("model", "sea", "rao", "calm", "run", "verify"):
        require(t not in d, f"[{t}]", "a table", "absent from a cosim scenario: a co-simulation takes its "
                "model options, sea and numerics as the components' parameters ([[cosim.components]] parameters)")
    c = dict(d.get("cosim", {}))
    check_table(c, COSIM_KEYS, "cosim", skip=tuple(SYSTEM_KEYS))      # (the system's: by system_from_dict)
    master, stop_speed = COSIM_KEYS["master"].get(c), float(COSIM_KEYS["stop_speed"].get(c))     # (m/s)
    c.pop("master", None)
    c.pop("stop_speed", None)
    base = path.parent.parent if path is not None else None   # scenarios/x.toml -> project root
    return CosimScenario(d, path, system_from_dict(c, base), master, stop_speed)


def load_scenario(path: str | Path, hull: str | None = None):
    """The scenario of the TOML file ``path``; ``hull``: a body file read instead of the one its
    [scenario] hull names (a sweep's case on a worker that has the client's body file by content,
    under another name)."""
    p = Path(path)
    d = read_toml(p, "scenario file")
    if hull is not None and isinstance(d.get("scenario"), dict):
        d["scenario"] = dict(d["scenario"], hull=str(hull))
    return scenario_from_dict(d, p)
