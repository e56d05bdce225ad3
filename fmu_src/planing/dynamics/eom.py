"""Stage 5: the equations of motion ``A(q) q_ddot = B(q, q_dot, t)`` of a towed body, the
functions the integrators drive (``rhs``, ``record``, ``valid``), and the loads of a prescribed
motion.

The compiled core is one namedtuple :data:`Body` (numba accepts it) packed by
:class:`planing.dynamics.model.Model`.  Its ``law`` field (a section law's parameters) selects
the section law when the kernel is compiled; its ``dofs`` field places the DoFs in the state.
Nothing here allocates.

Rigid-body part (seed 3.1-3.2, A.1-A.35): ``A = diag(M, Iyy) + A_hydro``; the weight acts down
at the CG; the friction D acts along -x' at x_d below the CG (generalised force
``(D sin theta, -D x_d)`` for (zG, theta)); external loads F_ext (+ down), M_ext (bow-up +).
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from ..hydro.fast import FAST
from ..hydro.forces import (apply_section_law, friction, momentum_gradient, sectional_forces,
                            sectional_load_distribution, wetted_keel_length)
from ..hydro.kinematics import station_kinematics, wave_at, ramp
from .assembly import acceleration_force, assemble, by_parts_terms
from .layout import (OUTPUT_SLOTS, K_H, N_O, N_WK, O_AH, O_A11, O_A12, O_A22, O_ABOW, O_ACG, O_D, O_ETA, O_FB, O_FCFD, O_FH,
                     O_FH_REST, O_LK, O_MB, O_MCFD, O_MH, O_MH_REST, O_QT, O_QZ, O_RES, O_SW, P_DMDX, P_FZ_EXT,
                     P_G, P_IYY, P_MASS, P_MY_EXT, P_NWAVE, P_PITCH_LIMIT, P_RAMP, P_U0, P_XACC, P_XD, P_XG0,
                     S_DEPTH, S_X)

# The compiled body: section law parameters, DoF positions, station data, waves, parameters,
# per-station work, scalar outputs (with the hydrodynamic mass matrix and the assembled right side
# kept for the outputs), the n x n mass matrix and right side (solved in place), and the state
# derivative scratch ydot.  Passed by value through every call of the march: keep it small.
Body = namedtuple("Body", ["law", "dofs", "st", "wv", "p", "wk", "o", "Am", "Bv", "ydot"])

# the o-slots of the recorded outputs, after the state and its accelerations (a compile-time constant)
OUT_SLOTS = np.array(OUTPUT_SLOTS, dtype=np.int64)

# validity codes of the planing model
VALIDITY = {
    1: "pitch left the model's limit (|theta| > 34.4 deg): outside a planing hull's small-angle strip model",
    2: "water over the deck: a section is submerged deeper than the hull depth, beyond a planing model",
    3: "CG rose more than a hull length above the water: the hull was thrown clear",
}


def allocate(law, dofs, st, wv, p) -> Body:
    """Scratch for the kernel, allocated once outside the step loop."""
    n = dofs.n
    ns = st.shape[1]
    return Body(law, dofs, st, wv, p, np.zeros((N_WK, ns)), np.zeros(N_O + n * (n + 1)), np.zeros((n, n)),
                np.zeros(n), np.zeros(2 * n))


@njit(cache=True, fastmath=FAST, inline="always")
def _solve(A, b, n, out):
    """Gaussian elimination with partial pivoting for the small n x n system (in place)."""
    for c in range(n):
        piv = c
        for r_ in range(c + 1, n):
            if abs(A[r_, c]) > abs(A[piv, c]):
                piv = r_
        if piv != c:
            for k in range(n):
                tmp = A[c, k]
                A[c, k] = A[piv, k]
                A[piv, k] = tmp
            tmp = b[c]
            b[c] = b[piv]
            b[piv] = tmp
        for r_ in range(c + 1, n):
            f = A[r_, c] / A[c, c]
            for k in range(c, n):
                A[r_, k] -= f * A[c, k]
            b[r_] -= f * b[c]
    for c in range(n - 1, -1, -1):
        s = b[c]
        for k in range(c + 1, n):
            s -= A[c, k] * out[k]
        out[c] = s / A[c, c]


@njit(cache=True, fastmath=FAST, inline="always")
def body_forces(t, y, m):
    """Every stage at (t, y): kinematics -> section law -> sectional forces -> assembly -> the
    rigid body.  Fills m.Am, m.Bv (A q_ddot = B), m.Ah, m.B0 and the acceleration-free outputs
    in m.o."""
    st, p, wk, o, dofs = m.st, m.p, m.wk, m.o, m.dofs
    n = dofs.n
    th = y[dofs.pitch]
    zGd = y[n + dofs.heave]
    c = math.cos(th)
    s = math.sin(th)
    station_kinematics(t, y, dofs, st, m.wv, p, wk)
    i_fore = apply_section_law(m.law, st, p, wk)
    momentum_gradient(st, wk)
    by_parts = p[P_DMDX] > 0.5
    Fh, Mh, Fcfd, Mcfd, Fb, Mb, Sw = sectional_forces(st, wk, c, by_parts)
    Am, Bv = m.Am, m.Bv
    assemble(dofs, st, wk, Am, Bv)
    if by_parts:
        bz, bm = by_parts_terms(dofs, st, wk, Bv)
        Fh += bz
        Mh += bm
    Lk = wetted_keel_length(st, wk, i_fore)
    xGd = p[P_U0]
    D = friction(xGd * c - zGd * s, Lk, Sw, p)
    for a_ in range(n):
        for b_ in range(n):
            o[O_AH + a_ * n + b_] = Am[a_, b_]
    # rigid-body mass, weight (down, at the CG), friction, external loads
    g = p[P_G]
    jh = dofs.heave
    jp = dofs.pitch
    Am[jh, jh] += p[P_MASS]
    Am[jp, jp] += p[P_IYY]
    Bv[jh] += p[P_MASS] * g + D * s + p[P_FZ_EXT]
    Bv[jp] += -D * p[P_XD] + p[P_MY_EXT]
    for a_ in range(n):
        o[O_AH + n * n + a_] = Bv[a_]
    o[O_A11] = o[O_AH + jh * n + jh]
    o[O_A12] = o[O_AH + jh * n + jp]
    o[O_A22] = o[O_AH + jp * n + jp]
    o[O_FH_REST] = Fh
    o[O_MH_REST] = Mh
    o[O_FCFD] = Fcfd
    o[O_MCFD] = Mcfd
    o[O_FB] = Fb
    o[O_MB] = Mb
    o[O_D] = D
    o[O_LK] = Lk
    o[O_SW] = Sw


@njit(cache=True, fastmath=FAST, inline="always")
def totals(t, y, qdd, m):
    """Complete the outputs for given accelerations qdd: hydrodynamic force and moment with the
    added-mass part, resistance, CG and bow accelerations, generalised forces, the wave
    elevation at the CG."""
    p, o, dofs = m.p, m.o, m.dofs
    n = dofs.n
    jh = dofs.heave
    jp = dofs.pitch
    th = y[jp]
    thd = y[n + jp]
    c = math.cos(th)
    s = math.sin(th)
    g = p[P_G]
    zdd = qdd[jh]
    tdd = qdd[jp]
    fa, ma = acceleration_force(dofs, m.st, m.wk, qdd)
    o[O_FH] = o[O_FH_REST] + fa
    o[O_MH] = o[O_MH_REST] + ma
    o[O_RES] = o[O_D] * c + (o[O_FH] + o[O_FCFD]) * s
    xa = p[P_XACC]
    o[O_ACG] = -zdd / g
    o[O_ABOW] = -(zdd - xa * (c * tdd - s * thd * thd)) / g
    # generalised hydrodynamic + hydrostatic + friction forces (heave + down, pitch bow-up)
    b0 = O_AH + n * n
    qz = o[b0 + jh] - p[P_MASS] * g - p[P_FZ_EXT]
    qt = o[b0 + jp] - p[P_MY_EXT]
    for b_ in range(n):
        qz -= o[O_AH + jh * n + b_] * qdd[b_]
        qt -= o[O_AH + jp * n + b_] * qdd[b_]
    o[O_QZ] = qz
    o[O_QT] = qt
    U0 = p[P_U0]
    R, Rd = ramp(t, p[P_RAMP])
    r0, _, _, _, _ = wave_at(p[P_XG0] + U0 * t, t, U0, m.wv, int(p[P_NWAVE]), R, Rd)
    o[O_ETA] = -r0


@njit(cache=True, fastmath=FAST)
def rhs(t, y, ydot, m):
    """Right-hand side of the free equations of motion; fills ydot (the outputs that need the
    accelerations are completed by record, not here: the integrators do not read them)."""
    body_forces(t, y, m)
    n = m.dofs.n
    _solve(m.Am, m.Bv, n, ydot[n:])
    for a_ in range(n):
        ydot[a_] = y[n + a_]


@njit(cache=True, fastmath=FAST)
def prescribed(t, y, qdd, m):
    """Loads for a prescribed motion (y and its accelerations qdd given): no equation is solved."""
    body_forces(t, y, m)
    totals(t, y, qdd, m)


@njit(cache=True, fastmath=FAST)
def record(t, y, m, row):
    """One record row: time, the state, its accelerations, then the o-slots of m.out_slots."""
    ydot = m.ydot
    rhs(t, y, ydot, m)
    n2 = y.size
    totals(t, y, ydot[n2 // 2:], m)
    row[0] = t
    for i in range(n2):
        row[1 + i] = y[i]
    n = n2 // 2
    for i in range(n):
        row[1 + n2 + i] = ydot[n + i]
    o = m.o
    k0 = 1 + n2 + n
    for j in range(OUT_SLOTS.size):
        row[k0 + j] = o[OUT_SLOTS[j]]


@njit(cache=True, fastmath=FAST)
def record_prescribed(t, y, qdd, m, row):
    """The record row of a prescribed motion."""
    prescribed(t, y, qdd, m)
    n2 = y.size
    n = n2 // 2
    row[0] = t
    for i in range(n2):
        row[1 + i] = y[i]
    for i in range(n):
        row[1 + n2 + i] = qdd[i]
    o = m.o
    k0 = 1 + n2 + n
    for j in range(OUT_SLOTS.size):
        row[k0 + j] = o[OUT_SLOTS[j]]


@njit(cache=True, fastmath=FAST)
def valid(t, y, m):
    """Validity of the planing model after a step (the submergences are those of the step's
    last evaluation): 0 inside, else a code of VALIDITY."""
    p, st, wk, dofs = m.p, m.st, m.wk, m.dofs
    if abs(y[dofs.pitch]) > p[P_PITCH_LIMIT]:
        return 1
    for i in range(st.shape[1]):
        if wk[K_H, i] > st[S_DEPTH, i]:
            return 2
    L = st[S_X, st.shape[1] - 1] - st[S_X, 0]
    if y[dofs.heave] < -L:
        return 3
    return 0


@njit(cache=True, fastmath=FAST)
def sectional_loads(t, y, m, is_prescribed, qdd):
    """Fill m.wk[K_FH] with the sectional hydrodynamic force per length (continuous form, with the
    acceleration part and C_tr).  The accelerations are solved from the equations of motion, or,
    when ``is_prescribed``, the given qdd."""
    n = m.dofs.n
    if is_prescribed:
        prescribed(t, y, qdd, m)
        sectional_load_distribution(m.st, m.wk, m.dofs, qdd)
    else:
        rhs(t, y, m.ydot, m)
        totals(t, y, m.ydot[n:], m)
        sectional_load_distribution(m.st, m.wk, m.dofs, m.ydot[n:])
