"""The hull FMU slave: ONE class for every hull; each hull's FMU is a two-line subclass naming
its TOML file (written by planing.fmus.build).  A thin adapter over the physics core.

mode ``free``: the FMU integrates heave and pitch with its own internal step and integrator,
sub-stepping inside each communication step (the integrator state, multistep history
included, carries across steps, so results do not depend on the communication step).
mode ``prescribed``: the motion comes in as inputs (motion.*), the FMU returns the loads.

Outputs are computed lazily, when read, from the current time, state and inputs, so outputs
that depend directly on inputs (accelerations on F_ext, loads on the prescribed motion) are
right after new inputs are set.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..dynamics import integrators as I
from ..dynamics.kernel import COLUMNS, N_COLS, OUT_SLOTS, record
from ..dynamics.model import Model, ModelOptions, failure_reason, new_integrator_state
from ..geometry import DefinitionError, load_hull
from ..hydro import strip as S
from ..hydro.laws import CM_LAWS, DMDX_METHODS
from ..sea import WaveComponents
from ..simulate import running_attitude
from .base import NMAX_WAVES, WAVE_FIELDS, PlaningSlave

N_SECTIONS = 9  # sectional-load output stations (a build option: planing.fmus.build --sections)

OUT_UNITS = {"zG": "m", "theta": "rad", "zG_dot": "m/s", "theta_dot": "rad/s", "zG_ddot": "m/s2",
             "theta_ddot": "rad/s2", "a_cg": "m/s2", "a_bow": "m/s2", "F_h": "N", "M_h": "N.m", "F_cfd": "N",
             "M_cfd": "N.m", "F_b": "N", "M_b": "N.m", "D": "N", "R": "N", "L_k": "m", "S_w": "m2",
             "A_zz": "kg", "A_zt": "kg.m", "A_tt": "kg.m2", "eta_cg": "m"}
MOTION = (("zG", "m", "CG vertical position, z down"), ("theta", "rad", "pitch, bow-up +"),
          ("zG_dot", "m/s", "CG vertical velocity"), ("theta_dot", "rad/s", "pitch rate"),
          ("zG_ddot", "m/s2", "CG vertical acceleration"), ("theta_ddot", "rad/s2", "pitch acceleration"),
          ("xG_dot", "m/s", "forward speed"))


class HullSlave(PlaningSlave):
    """Strip-theory planing hull, heave and pitch (FMI 2.0 co-simulation)."""

    hull_file = "hull.toml"          # resource file, set by each hull's subclass
    n_sections = N_SECTIONS

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        res = Path(self.resources) if self.resources else Path(".")
        self.hull = load_hull(res / self.hull_file)
        h = self.hull
        self.description = f"Planing hull {h.name}: {h.description}"
        # parameters (defaults from the hull file and the seed's model)
        self.speed = float(h.design_speed or 5.0)
        self.Ns = 80
        self.dt = 0.002
        self.integrator = "rk4"
        self.tolerance = 0.0
        self.cm_law = "payne"
        self.k_ar = 0.0
        self.cdc = 1.33
        self.abf = 0.5
        self.transom_correction = True
        self.dmdx = "continuous"
        self.rho = h.water.density
        self.nu = h.water.kinematic_viscosity
        self.ramp_time = 0.0
        self.start_at_equilibrium = True
        self.zG0 = 0.0
        self.theta0 = math.radians(4.0)
        self.mode = "free"
        # inputs
        self.wave = np.zeros((len(WAVE_FIELDS), NMAX_WAVES))
        self.wave_n = 0
        self.F_ext = 0.0
        self.M_ext = 0.0
        self.motion = np.zeros(len(MOTION))
        self.motion[6] = self.speed
        # run state
        self.model: Model | None = None
        self.time = 0.0
        self.y = np.zeros(4)
        self.int_state = new_integrator_state()
        self.xG = 0.0
        self.row = np.zeros(N_COLS)
        self._row2d = self.row[None, :]   # the march's one-row record buffer (a view of row)
        self.sections = np.zeros(self.n_sections)
        self.section_x = (np.arange(self.n_sections) + 0.5) / self.n_sections * h.length
        self._dirty = True            # outputs (row) must be recomputed before they are read
        self._inputs_dirty = True     # inputs must be pushed into the model before the next step
        self._waves_dirty = True
        self._sections_dirty = True
        self._rec_dummy = np.zeros((1, N_COLS))
        self._y_prev = np.zeros(4)
        self._declare()

    # --- the interface -----------------------------------------------------------------------------
    def _declare(self):
        P = self.param
        P("real", "speed", "speed", unit="m/s", lo=0.0, description="forward speed (towed)")
        P("integer", "Ns", "Ns", lo=10, hi=2000, description="number of sections")
        P("real", "dt", "dt", unit="s", lo=0.0, lo_open=True, hi=0.05, description="internal time step")
        P("string", "integrator", "integrator", choices=set(I.METHODS), description="pce|pca|rk4|rkm|rkf45")
        P("real", "tolerance", "tolerance", lo=0.0, hi=1.0, description="rkm/rkf45 step halving; 0 = fixed step")
        P("string", "cm_law", "cm_law", choices=set(CM_LAWS), description="added-mass coefficient law")
        P("real", "k_ar", "k_ar", lo=0.0, hi=1.0, description="Vorus added-mass correction factor")
        P("real", "cdc", "cdc", lo=0.0, hi=3.0, description="cross-flow drag coefficient")
        P("real", "abf", "abf", lo=0.0, hi=1.0, description="buoyancy coefficient")
        P("boolean", "transom_correction", "transom_correction", description="Garme's near-transom factor")
        P("string", "dmdx", "dmdx", choices=set(DMDX_METHODS), description="d(m_a V)/dx' method")
        P("real", "rho", "rho", unit="kg/m3", lo=0.0, lo_open=True, description="water density")
        P("real", "nu", "nu", unit="m2/s", lo=0.0, lo_open=True, description="water kinematic viscosity")
        P("real", "ramp_time", "ramp_time", unit="s", lo=0.0, description="wave amplitude ramp duration")
        P("boolean", "start_at_equilibrium", "start_at_equilibrium",
          description="start from the calm-water running attitude (else zG0, theta0)")
        P("real", "zG0", "zG0", unit="m", description="initial CG position (z down)")
        P("real", "theta0", "theta0", unit="rad", lo=-0.6, hi=0.6, description="initial trim")
        P("string", "mode", "mode", choices={"free", "prescribed"}, description="free | prescribed")
        # inputs: wave components, external loads, prescribed motion
        self.declare("integer", "wave.n", "input", getter=lambda: self.wave_n, setter=self._set_wave_n,
                     lo=0, hi=NMAX_WAVES, description="number of active wave components")
        for f, (name, unit, desc) in enumerate(WAVE_FIELDS):
            for i in range(NMAX_WAVES):
                self.declare("real", f"wave.{name}[{i + 1}]", "input", unit=unit, description=f"wave component {desc}",
                             getter=lambda f=f, i=i: float(self.wave[f, i]),
                             setter=lambda v, f=f, i=i: self._set_wave(f, i, v))
        self.declare("real", "F_ext", "input", unit="N", getter=lambda: self.F_ext,
                     setter=lambda v: self._set_input("F_ext", v), description="external vertical force, + down")
        self.declare("real", "M_ext", "input", unit="N.m", getter=lambda: self.M_ext,
                     setter=lambda v: self._set_input("M_ext", v), description="external pitch moment, bow-up +")
        for j, (name, unit, desc) in enumerate(MOTION):
            self.declare("real", f"motion.{name}", "input", unit=unit, description=f"prescribed {desc}",
                         getter=lambda j=j: float(self.motion[j]), setter=lambda v, j=j: self._set_motion(j, v))
        # outputs
        self._fast_out = {}   # value reference -> (row index, scale) of the recorded outputs
        for i, (name, _, desc) in enumerate(COLUMNS):
            scale = self.hull.water.gravity if name in ("a_cg", "a_bow") else 1.0
            if name in ("a_cg", "a_bow"):
                desc = desc.replace(", in g", "")
            self.declare("real", name, "output", unit=OUT_UNITS[name], description=desc,
                         getter=lambda i=i, scale=scale: self._out(1 + i) * scale)
            self._fast_out[len(self.vars) - 1] = (1 + i, scale)
        self.declare("real", "heave", "output", unit="m", getter=lambda: -self._out(1),
                     description="CG height above the calm-water plane")
        self.declare("real", "steps_taken", "output", getter=lambda: float(self.int_state[2][0]),
                     description="integrator steps taken so far (sub-steps of rkm/rkf45 with a tolerance)")
        self.declare("real", "Q_z", "output", unit="N", getter=lambda: self._extra(S.O_QZ),
                     description="generalised hydrodynamic+hydrostatic+friction force, heave, + down")
        self.declare("real", "Q_theta", "output", unit="N.m", getter=lambda: self._extra(S.O_QT),
                     description="generalised hydrodynamic+hydrostatic+friction moment, bow-up +")
        for k in range(self.n_sections):
            self.declare("real", f"section.x[{k + 1}]", "parameter", unit="m", variability=None,
                         getter=lambda k=k: float(self.section_x[k]), setter=lambda v, k=k: self._set_section_x(k, v),
                         lo=0.0, hi=self.hull.length, description="sectional-load station, m forward of the transom")
        for k in range(self.n_sections):
            self.declare("real", f"section.f[{k + 1}]", "output", unit="N/m",
                         getter=lambda k=k: self._section(k), description="sectional hydrodynamic force per length")

    # --- setters -----------------------------------------------------------------------------------
    def _set_wave_n(self, v):
        if self._check("wave.n", v, "integer", 0, NMAX_WAVES):
            self.wave_n = int(v)
            self._waves_dirty = self._dirty = self._inputs_dirty = True

    def _set_wave(self, f, i, v):
        name = f"wave.{WAVE_FIELDS[f][0]}[{i + 1}]"
        if self._check(name, v, "real", 0.0 if f in (0, 1, 2) else None) and self.wave[f, i] != v:
            self.wave[f, i] = v
            self._waves_dirty = self._dirty = self._inputs_dirty = True

    def _set_input(self, attr, v):
        if self._check(attr, v, "real"):
            setattr(self, attr, float(v))
            self._dirty = self._inputs_dirty = True

    def _set_motion(self, j, v):
        if self._check(f"motion.{MOTION[j][0]}", v, "real", 0.0 if j == 6 else None):
            self.motion[j] = v
            self._dirty = self._inputs_dirty = True

    def _set_section_x(self, k, v):
        if self._check(f"section.x[{k + 1}]", v, "real", 0.0, self.hull.length):
            self.section_x[k] = v

    # --- life cycle ----------------------------------------------------------------------------------
    def exit_initialization_mode(self):
        if not self.initialise(self._build):
            self.model = None

    def _build(self):
        if self.mode == "free" and not self.speed > 0:
            raise DefinitionError(f"speed = {self.speed!r}: must be > 0 m/s in free mode")
        from dataclasses import replace
        hull = replace(self.hull, water=replace(self.hull.water, density=self.rho, kinematic_viscosity=self.nu))
        opts = ModelOptions(cm_law=self.cm_law, k_ar=self.k_ar, cdc=self.cdc, abf=self.abf,
                            transom=bool(self.transom_correction), dmdx=self.dmdx, ramp_time=self.ramp_time)
        speed = self.speed if self.mode == "free" else float(self.motion[6])
        self.model = Model(hull, int(self.Ns), speed, WaveComponents.calm(), opts)
        self.model.set_waves(WaveComponents.calm(), capacity=NMAX_WAVES)
        self._push_waves()
        self._inputs_dirty = True
        self.int_state = new_integrator_state()
        self._method = I.METHODS[self.integrator]
        if self.mode == "free":
            if self.start_at_equilibrium:
                self.y = running_attitude(self.model).y
            else:
                self.y = np.array([self.zG0, self.theta0, 0.0, 0.0])
        self._dirty = True

    def _push_waves(self):
        m = self.model
        n = self.wave_n
        wv = m.wv
        wv[:] = 0.0
        wv[S.W_A, :n] = self.wave[0, :n]
        wv[S.W_OMEGA, :n] = self.wave[1, :n]
        wv[S.W_K, :n] = self.wave[2, :n]
        wv[S.W_PHASE, :n] = self.wave[3, :n]
        wv[S.W_COSMU, :n] = np.cos(self.wave[4, :n])
        m.p[S.P_NWAVE] = n
        self._waves_dirty = False

    def _sync_inputs(self):
        m = self.model
        if self._waves_dirty:
            self._push_waves()
        m.p[S.P_FZ_EXT] = self.F_ext
        m.p[S.P_MY_EXT] = self.M_ext
        if self.mode == "prescribed":
            U = float(self.motion[6])
            if U != m.speed:
                m.speed = U
                m._set_transom_factor()
                m.p[S.P_U0] = U
            # xG = xG0 + U0 t must equal the integrated forward position
            m.p[S.P_XG0] = self.xG - U * self.time
        self._inputs_dirty = False

    def do_step(self, current_time, step_size):
        if self.fault or self.refused:
            return self.discard(self.blocked())
        if self.model is None:
            return self.discard("do_step before exit_initialization_mode")
        if not step_size > 0:
            return self.discard(f"communication step {step_size!r} must be > 0")
        if self._inputs_dirty:
            self._sync_inputs()
        t = self.time
        if self.mode == "prescribed":
            self.xG += float(self.motion[6]) * step_size
            self.time = t + step_size
            self._dirty = self._inputs_dirty = True   # xG moved: the loads are recomputed when read
            return True
        y_prev = self._y_prev
        y_prev[:] = self.y
        hist, nhist, counter = self.int_state
        n = int(step_size / self.dt + 1e-9)
        rem = step_size - n * self.dt
        last = rem <= 1e-12 * self.dt
        # the outputs at t + h are recorded by the march itself on its last sub-step (row)
        status, done, code = I.march(self.model.m, self._method, t, self.y, self.dt, n, self.tolerance,
                                     n if last else 0, self._row2d, hist, nhist, counter, False)
        if status == I.OK and not last:
            nhist[0] = 0  # an unequal step: restart the multistep history
            status, done, code = I.march(self.model.m, self._method, t + n * self.dt, self.y, rem, 1, self.tolerance,
                                         1, self._row2d, hist, nhist, counter, False)
        if status != I.OK:
            why = failure_reason(status, code)
            self.y[:] = y_prev   # the master sees the last good state
            nhist[0] = 0         # (and a multistep method restarts from it)
            return self.discard(f"t = {t:.6g} s + {step_size:.6g} s: {why}")
        self.xG += self.speed * step_size
        self.time = t + step_size
        self._dirty = self._inputs_dirty   # row already holds the outputs at the new time
        self._sections_dirty = True
        return True

    # --- outputs -----------------------------------------------------------------------------------------
    def _refresh(self):
        if self.model is None:
            return
        self._sync_inputs()
        m = self.model
        if self.mode == "free":
            record(self.time, self.y, m.m, self.row)
        else:
            y = np.ascontiguousarray(self.motion[:4])
            S.strip_prescribed(self.time, y, float(self.motion[4]), float(self.motion[5]), m.st, m.wv, m.p, m.wk,
                               m.o, m.Am, m.Bv)
            row = self.row
            row[0] = self.time
            row[1:5] = y
            row[5] = self.motion[4]
            row[6] = self.motion[5]
            row[7:7 + OUT_SLOTS.size] = m.o[OUT_SLOTS]
        self._sections_dirty = True
        self._dirty = False

    def get_real(self, vrs):
        """pythonfmu's get_real with a fast path for the recorded outputs (one row lookup each)."""
        fast = self._fast_out
        if all(vr in fast for vr in vrs):
            if self._dirty:
                self._refresh()
            row = self.row
            return [float(row[fast[vr][0]] * fast[vr][1]) for vr in vrs]
        return super().get_real(vrs)

    def _out(self, i):
        if self._dirty:
            self._refresh()
        return float(self.row[i])

    def _extra(self, slot):
        if self._dirty:
            self._refresh()
        return float(self.model.o[slot]) if self.model is not None else 0.0

    def _section(self, k):
        if self._dirty:
            self._refresh()
        if self.model is None:
            return 0.0
        if self._sections_dirty:
            m = self.model
            if self.mode == "free":
                f = m.sectional_loads(self.time, self.y)
            else:
                f = m.sectional_loads(self.time, np.ascontiguousarray(self.motion[:4]), self.motion[4:6])
            self.sections[:] = np.interp(self.section_x, m.x, f)
            self._sections_dirty = False
        return float(self.sections[k])

    # --- state: deep copies, serialisable (rollback-capable masters) ------------------------------------------
    def _get_fmu_state(self):
        hist, nhist, counter = self.int_state
        return {"time": self.time, "xG": self.xG, "y": self.y.copy(), "wave": self.wave.copy(),
                "wave_n": self.wave_n, "motion": self.motion.copy(), "F_ext": self.F_ext, "M_ext": self.M_ext,
                "hist": hist.copy(), "nhist": nhist.copy(), "counter": counter.copy()}

    def _set_fmu_state(self, state):
        self.time = float(state["time"])
        self.xG = float(state["xG"])
        self.y = np.array(state["y"], dtype=float)
        self.wave = np.array(state["wave"], dtype=float)
        self.wave_n = int(state["wave_n"])
        self.motion = np.array(state["motion"], dtype=float)
        self.F_ext = float(state["F_ext"])
        self.M_ext = float(state["M_ext"])
        self._inputs_dirty = True
        self.int_state = (np.array(state["hist"], dtype=float), np.array(state["nhist"], dtype=np.int64),
                          np.array(state["counter"], dtype=np.int64))
        self._waves_dirty = self._dirty = True

    @staticmethod
    def _fmu_state_to_bytes(state):
        return json.dumps({k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in state.items()}).encode()

    @staticmethod
    def _fmu_state_from_bytes(data):
        return json.loads(data.decode())
