"""Compiled glue between the strip kernel and the integrators: the planing model's
right-hand side, its recorder and its validity check, and the recorded columns.

``m`` is the model tuple packed by :class:`planing.dynamics.model.Model`:
(st, wv, p, wk, o, Am, Bv, ydot, out_slots).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..hydro.fast import FAST

from ..hydro import strip as S

# recorded columns: (name, unit, description)
COLUMNS = [
    ("zG", "m", "CG vertical position, z down (earth)"),
    ("theta", "rad", "pitch (trim), bow-up +"),
    ("zG_dot", "m/s", "CG vertical velocity, z down"),
    ("theta_dot", "rad/s", "pitch rate"),
    ("zG_ddot", "m/s^2", "CG vertical acceleration, z down"),
    ("theta_ddot", "rad/s^2", "pitch acceleration"),
    ("a_cg", "g", "CG vertical acceleration, up +, in g"),
    ("a_bow", "g", "bow accelerometer vertical acceleration, up +, in g"),
    ("F_h", "N", "hydrodynamic (added-mass momentum) force, normal to keel, out of water +"),
    ("M_h", "N m", "hydrodynamic moment about the CG, bow-up +"),
    ("F_cfd", "N", "cross-flow drag force, normal to keel, out of water +"),
    ("M_cfd", "N m", "cross-flow drag moment, bow-up +"),
    ("F_b", "N", "buoyancy, vertical, up +"),
    ("M_b", "N m", "buoyancy moment, bow-up +"),
    ("D", "N", "friction drag along the keel"),
    ("R", "N", "horizontal resistance (towing force)"),
    ("L_k", "m", "wetted keel length"),
    ("S_w", "m^2", "wetted surface"),
    ("A_zz", "kg", "hydrodynamic added mass, heave-heave"),
    ("A_zt", "kg m", "hydrodynamic added mass, heave-pitch"),
    ("A_tt", "kg m^2", "hydrodynamic added inertia, pitch-pitch"),
    ("eta_cg", "m", "wave elevation at the CG, up +"),
]
OUT_SLOTS = np.array([S.O_ACG, S.O_ABOW, S.O_FH, S.O_MH, S.O_FCFD, S.O_MCFD, S.O_FB, S.O_MB, S.O_D,
                       S.O_RES, S.O_LK, S.O_SW, S.O_A11, S.O_A12, S.O_A22, S.O_ETA], dtype=np.int64)
N_COLS = 1 + len(COLUMNS)  # time first

# validity codes of the planing model
VALIDITY = {
    1: "pitch left (-34, 34) deg: outside a planing hull's small-angle strip model",
    2: "water over the deck: a section is submerged deeper than the hull depth, beyond a planing model",
    3: "CG rose more than a hull length above the water: the hull was thrown clear",
}


@njit(cache=True, fastmath=FAST)
def rhs(t, y, ydot, m):
    S.strip_rhs(t, y, ydot, m[0], m[1], m[2], m[3], m[4], m[5], m[6])


@njit(cache=True, fastmath=FAST)
def record(t, y, m, row):
    ydot = m[7]
    S.strip_rhs(t, y, ydot, m[0], m[1], m[2], m[3], m[4], m[5], m[6])
    o = m[4]
    row[0] = t
    for i in range(4):
        row[1 + i] = y[i]
    row[5] = ydot[2]
    row[6] = ydot[3]
    slots = m[8]
    for j in range(slots.size):
        row[7 + j] = o[slots[j]]


@njit(cache=True, fastmath=FAST)
def valid(t, y, m):
    """Validity of the planing model after a step (the submergences are those of the step's
    last evaluation)."""
    if abs(y[1]) > 0.6:
        return 1
    st = m[0]
    wk = m[3]
    for i in range(st.shape[1]):
        if wk[S.K_H, i] > st[S.S_DEPTH, i]:
            return 2
    L = st[S.S_X, st.shape[1] - 1] - st[S.S_X, 0]
    if y[0] < -L:
        return 3
    return 0


