"""Packing of a hull, a sea and the run options into the compiled kernel's arrays, and the
compiled rhs / record / validity functions the integrators drive.

This is the one physics core every shell (native runner, FMU, verification master) uses.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..geometry import Hull, require
from ..hydro import strip as S
from ..hydro.laws import CM_LAWS, DMDX_METHODS, added_mass_coefficient, pile_up_factor, transom_factor
from ..sea import WaveComponents
from . import integrators as I
from .kernel import COLUMNS, N_COLS, OUT_SLOTS, VALIDITY, record, rhs

@dataclass
class ModelOptions:
    """Run options of the strip model.  Defaults are the seed's present model (ch. 3):
    Payne's Cm (3.16), Keuning's C_Dc = 1.33 (3.31), a_bf = 0.5 (3.33), Garme's transom
    correction on (3.9), continuous d(m_a V)/dx'."""
    cm_law: str = "payne"
    k_ar: float = 0.0            # Vorus' added-mass correction factor (law "vorus" only)
    cdc: float = 1.33
    abf: float = 0.5
    transom: bool = True
    dmdx: str = "continuous"
    ramp_time: float = 0.0       # s; the runner sets a few encounter periods when waves are on
    drag_lever: float | None = None  # m below the CG; default the VCG (line of action on the keel)
    force_ext: float = 0.0       # N, + down
    moment_ext: float = 0.0      # N m, bow-up +

    def validated(self) -> "ModelOptions":
        require(self.cm_law in CM_LAWS, "cm_law", self.cm_law, f"one of {sorted(CM_LAWS)}")
        require(self.dmdx in DMDX_METHODS, "dmdx", self.dmdx, f"one of {sorted(DMDX_METHODS)}")
        require(math.isfinite(self.cdc) and 0 <= self.cdc <= 3, "cdc", self.cdc, "in [0, 3]")
        require(math.isfinite(self.abf) and 0 <= self.abf <= 1, "abf", self.abf, "in [0, 1]")
        require(math.isfinite(self.k_ar) and 0 <= self.k_ar <= 1, "k_ar", self.k_ar, "in [0, 1]")
        require(math.isfinite(self.ramp_time) and self.ramp_time >= 0, "ramp_time", self.ramp_time, ">= 0 s")
        return self


@dataclass
class Model:
    """A hull + sea + options packed for the compiled core."""
    hull: Hull
    ns: int
    speed: float
    waves: WaveComponents
    options: ModelOptions = field(default_factory=ModelOptions)

    def __post_init__(self):
        require(math.isfinite(self.speed) and self.speed >= 0, "speed", self.speed, ">= 0 m/s")
        self.options = self.options.validated()
        h = self.hull
        stn = h.stations(self.ns)
        ns = self.ns
        st = np.zeros((S.N_ST, ns))
        st[S.S_X] = stn["x_prime"]
        st[S.S_BETA] = stn["beta"]
        st[S.S_TANB] = np.tan(stn["beta"])
        st[S.S_COSB] = np.cos(stn["beta"])
        st[S.S_SINB] = np.sin(stn["beta"])
        st[S.S_BC] = stn["half_beam"]
        st[S.S_A] = stn["half_beam"] * np.tan(stn["beta"])
        st[S.S_ZK] = stn["keel_depth"]
        law = CM_LAWS[self.options.cm_law]
        st[S.S_CM] = [added_mass_coefficient(b, law, self.options.k_ar) for b in stn["beta"]]
        st[S.S_CPU] = [pile_up_factor(b) for b in stn["beta"]]
        st[S.S_W] = stn["weight"]
        st[S.S_DEPTH] = stn["depth"]
        self.st = st
        self._set_transom_factor()
        self.x = stn["x"]
        self.p = np.zeros(S.N_P)
        self.wv = np.zeros((S.N_WV, 1))
        self.set_waves(self.waves)
        self.refresh_parameters()
        self.wk, self.o, self.Am, self.Bv = S.allocate_work(ns)
        self.ydot = np.zeros(4)
        self.m = (self.st, self.wv, self.p, self.wk, self.o, self.Am, self.Bv, self.ydot, OUT_SLOTS)

    def _set_transom_factor(self):
        st = self.st
        if self.options.transom:
            xr = st[S.S_X] - st[S.S_X, 0]
            for i in range(self.ns):
                st[S.S_CTR, i], st[S.S_DCTR, i] = transom_factor(xr[i], self.hull.beam, self.speed,
                                                                 self.hull.water.gravity)
        else:
            st[S.S_CTR] = 1.0
            st[S.S_DCTR] = 0.0

    def refresh_parameters(self):
        h, o, p = self.hull, self.options, self.p
        p[S.P_MASS] = h.mass
        p[S.P_IYY] = h.iyy
        p[S.P_RHO] = h.water.density
        p[S.P_G] = h.water.gravity
        p[S.P_NU] = h.water.kinematic_viscosity
        p[S.P_U0] = self.speed
        p[S.P_CDC] = o.cdc
        p[S.P_ABF] = o.abf
        p[S.P_TRANSOM] = 1.0 if o.transom else 0.0
        p[S.P_BM] = h.beam
        p[S.P_XD] = h.vcg if o.drag_lever is None else o.drag_lever
        p[S.P_RAMP] = o.ramp_time
        p[S.P_DMDX] = DMDX_METHODS[o.dmdx]
        p[S.P_XACC] = h.bow_accelerometer - h.lcg
        p[S.P_FZ_EXT] = o.force_ext
        p[S.P_MY_EXT] = o.moment_ext
        p[S.P_NWAVE] = self.waves.n

    def set_waves(self, waves: WaveComponents, capacity: int | None = None):
        """Replace the wave components (in place when they fit the current capacity)."""
        n = waves.n
        cap = max(n, capacity or 0, self.wv.shape[1] if hasattr(self, "m") else 0)
        if self.wv.shape[1] < cap:
            self.wv = np.zeros((S.N_WV, cap))
            if hasattr(self, "m"):
                self.m = (self.st, self.wv) + self.m[2:]
        self.wv[:] = 0.0
        self.wv[S.W_A, :n] = waves.a
        self.wv[S.W_OMEGA, :n] = waves.omega
        self.wv[S.W_K, :n] = waves.k
        self.wv[S.W_PHASE, :n] = waves.phase
        self.wv[S.W_COSMU, :n] = np.cos(waves.heading)
        self.waves = waves
        self.p[S.P_NWAVE] = n

    def with_options(self, **kw) -> "Model":
        return Model(self.hull, self.ns, self.speed, self.waves, replace(self.options, **kw))

    # --- Python-side evaluation (not the hot path) ---------------------------------------------
    def derivatives(self, t: float, y) -> np.ndarray:
        y = np.ascontiguousarray(y, dtype=float)
        yd = np.zeros(4)
        rhs(t, y, yd, self.m)
        return yd

    def outputs(self, t: float, y) -> dict[str, float]:
        row = np.zeros(N_COLS)
        record(t, np.ascontiguousarray(y, dtype=float), self.m, row)
        return {name: float(row[1 + i]) for i, (name, _, _) in enumerate(COLUMNS)}

    def prescribed_loads(self, t: float, y, zG_ddot: float, theta_ddot: float) -> dict[str, float]:
        """Loads for a prescribed motion (no equation of motion solved): the outputs of
        :meth:`outputs` plus the generalised forces Q_z (N, + down) and Q_theta (N m, bow-up +)."""
        S.strip_prescribed(t, np.ascontiguousarray(y, dtype=float), float(zG_ddot), float(theta_ddot), self.st,
                           self.wv, self.p, self.wk, self.o, self.Am, self.Bv)
        o = self.o
        out = {name: float(o[slot]) for (name, _, _), slot in zip(COLUMNS[6:], OUT_SLOTS)}
        out.update({"Q_z": float(o[S.O_QZ]), "Q_theta": float(o[S.O_QT])})
        return out

    def sectional_loads(self, t: float, y, accelerations=None) -> np.ndarray:
        """Sectional hydrodynamic force per unit length (N/m) at each station, seed Fig. 3.4;
        the accelerations (zG_ddot, theta_ddot) are solved, or given for a prescribed motion."""
        zdd, tdd = (0.0, 0.0) if accelerations is None else map(float, accelerations)
        S.sectional_loads(t, np.ascontiguousarray(y, dtype=float), self.st, self.wv, self.p, self.wk,
                          self.o, self.Am, self.Bv, self.ydot, accelerations is not None, zdd, tdd)
        return self.wk[S.K_FH].copy()


def failure_reason(status: int, code: int) -> str:
    """Why a march stopped, in words (its status and the model's validity code)."""
    return "a state variable became non-finite" if status == I.NOT_FINITE else VALIDITY.get(code, f"code {code}")


class SimulationInvalid(RuntimeError):
    """The run left the model's validity; the message says when and why."""


def integrate(model: Model, y0, t0: float, dt: float, n_steps: int, *, method: str = "rk4",
              tol: float = 0.0, rec_every: int = 1, state=None):
    """March the model; returns (records [n_rec, N_COLS], final y, counter [substeps, rejections]).

    ``state`` (hist, nhist, counter) carries the multistep history between calls (FMU use).
    Raises SimulationInvalid with the time and reason when the run leaves the model's validity.
    """
    require(method in I.METHODS, "integrator", method, f"one of {sorted(I.METHODS)}")
    require(math.isfinite(dt) and dt > 0, "dt", dt, "> 0 s")
    y = np.array(y0, dtype=float)
    n_rec = (n_steps // rec_every + 1) if rec_every > 0 else 0
    rec = np.zeros((max(n_rec, 1), N_COLS))
    if state is None:
        state = new_integrator_state()
    hist, nhist, counter = state
    status, done, code = I.march(model.m, I.METHODS[method], float(t0), y, float(dt), int(n_steps), float(tol),
                                       int(rec_every), rec, hist, nhist, counter, True)
    if status != I.OK:
        t_fail = t0 + done * dt
        why = failure_reason(status, code)
        err = SimulationInvalid(f"run stopped at t = {t_fail:.4f} s: {why}")
        err.records = rec[: (done // rec_every + 1) if rec_every > 0 else 0]
        err.t = t_fail
        raise err
    return (rec[:n_rec] if rec_every > 0 else rec[:0]), y, counter


def new_integrator_state():
    return np.zeros((4, 4)), np.zeros(1, dtype=np.int64), np.zeros(2, dtype=np.int64)
