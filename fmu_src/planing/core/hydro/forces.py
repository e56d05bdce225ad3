"""Stage 3 of the strip kernel: sectional forces.

Each section's hydrodynamic force (normal to the keel, out of the water +) is the rate of
change of its fluid momentum (seed 3.10, MODEL-NOTES 5)::

    f_h = D/Dt(m_a V) = m_a V_dot + m_a_dot V - U d(m_a V)/dx'

with V_dot = J . q_ddot + V_dot_rest (kinematics stage).  Here the section law is applied
station by station, d(m_a V)/dx' is differentiated along the keel (the "continuous" method;
Zarnick's integration by parts is in the assembly stage), and each station's force is split
into its acceleration coefficient ``w C_tr m_a`` and the rest ``w C_tr f_n`` (f_n includes the
cross-flow drag) and the buoyancy ``w C_tr f_b``, w the trapezoid weight, C_tr Garme's
near-transom factor (seed 3.9).  Friction: ITTC-57 on the wetted girth (seed 3.34, B.19-B.20).
"""
from __future__ import annotations

import math

from numba import njit

from ..kernel.layout import (K_DQ, K_FB, K_FCFD, K_FH, K_GIRTH, K_H, K_HDOT, K_J, K_JV, K_MA, K_MADOT, K_Q,
                               K_U, K_V, K_VDR, K_WFB, K_WFN, K_WMA, P_G, P_NS, P_NU, P_RHO,
                               S_BETA, S_CTR, S_CTRU, S_DFB, S_DFC, S_DFN, S_SIDEW, S_W, S_X, S_ZK)
from ..kernel.fast import FAST
from .laws import ittc57_friction
from .sections import half_section_state, heel_state, section_state


@njit(cache=True, fastmath=FAST, inline="always")
def whole_section_law(law, aux, st, p, wk):
    """The section law at every strip of an upright body (whole sections, their own loop: it
    vectorises): m_a, m_a_dot, cross-flow drag, buoyancy, girth; then m_a V and the drag
    ``k_cfd V|V|``.  Returns the index of the foremost wet strip (-1: none)."""
    rho = p[P_RHO]
    g = p[P_G]
    i_fore = -1
    for i in range(st.shape[1]):
        wet, ma, madot, kcfd, fb, girth, _, _ = section_state(law, aux, st, i, wk[K_H, i], wk[K_HDOT, i], 0.0, 0.0,
                                                              rho, g)
        if wet:
            i_fore = i
        _store_strip(wk, i, wk[K_V, i], ma, madot, kcfd, fb, girth)
    return i_fore


@njit(cache=True, fastmath=FAST, inline="always")
def half_section_law(law, aux, jr, st, p, wk, phi, phid):
    """The section law at the port and starboard half strips of a heeled or rolling body: m_a,
    m_a_dot, cross-flow drag, buoyancy, girth, the levers; then the strip's normal velocity gets
    its roll part ``phi_dot y'`` (y' the lever of the normal force) and the roll rows of the
    Jacobians are filled (row jr: the roll DoF, or a spare row for the roll moment of a fixed
    heel): ``J = y'``, ``JV`` = the horizontal position of the buoyancy's centre from the CG,
    ``-z'_k sin(phi) + y_b``.  Finally m_a V and the drag ``k_cfd V|V|``.  Returns the index of
    the foremost wet strip of each side (-1: none)."""
    rho = p[P_RHO]
    g = p[P_G]
    ns = int(p[P_NS])
    i_fore0 = -1
    i_fore1 = -1
    sphi = math.sin(phi)
    J_r, JV_r = wk[K_J + jr], wk[K_JV + jr]    # (1-D views: a run-time row index in the loop is slow)
    heel = heel_state(law, aux, st, 0, phi, phid)
    for i in range(2 * ns):         # port and starboard halves
        if i > 0 and (i == ns or st[S_BETA, i] != st[S_BETA, i - 1]):   # a new side or deadrise
            heel = heel_state(law, aux, st, i, phi, phid)
        wet, ma, madot, kcfd, fb, girth, yh, yb = half_section_state(law, aux, st, i, heel, wk[K_H, i], wk[K_HDOT, i],
                                                                     rho, g)
        if wet:
            if i < ns:
                i_fore0 = i
            else:
                i_fore1 = i
        V = wk[K_V, i] + phid * yh
        wk[K_V, i] = V
        J_r[i] = yh
        JV_r[i] = -st[S_ZK, i] * sphi + yb
        _store_strip(wk, i, V, ma, madot, kcfd, fb, girth)
    return i_fore0, i_fore1


@njit(cache=True, fastmath=FAST, inline="always")
def _store_strip(wk, i, V, ma, madot, kcfd, fb, girth):
    """A strip's section-law quantities into the work rows, with the drag k_cfd V|V| and m_a V."""
    wk[K_MA, i] = ma
    wk[K_MADOT, i] = madot
    wk[K_FCFD, i] = kcfd * V * abs(V)
    wk[K_FB, i] = fb
    wk[K_GIRTH, i] = girth
    wk[K_Q, i] = ma * V


@njit(cache=True, fastmath=FAST, inline="always")
def along_keel_gradient(st, wk, src, dst, nsides, ns):
    """d(wk[src])/dx' into wk[dst] by second-order finite differences (central inside, one-sided
    at the ends), side by side (nsides 1 or 2)."""
    h2 = 0.5 / (st[S_X, 1] - st[S_X, 0])     # 1/(2 dx)
    if nsides == 1:
        n_ = st.shape[1]
        for i in range(1, n_ - 1):
            wk[dst, i] = (wk[src, i + 1] - wk[src, i - 1]) * h2
        wk[dst, 0] = (-3.0 * wk[src, 0] + 4.0 * wk[src, 1] - wk[src, 2]) * h2
        wk[dst, n_ - 1] = (3.0 * wk[src, n_ - 1] - 4.0 * wk[src, n_ - 2] + wk[src, n_ - 3]) * h2
        return
    f, d = wk[src], wk[dst]     # 1-D views (src, dst are run-time rows)
    for b in range(nsides):
        o = b * ns
        for i in range(o + 1, o + ns - 1):
            d[i] = (f[i + 1] - f[i - 1]) * h2
        e = o + ns - 1
        d[o] = (-3.0 * f[o] + 4.0 * f[o + 1] - f[o + 2]) * h2
        d[e] = (3.0 * f[e] - 4.0 * f[e - 1] + f[e - 2]) * h2


@njit(cache=True, fastmath=FAST, inline="always")
def sectional_forces(st, wk, c, by_parts):
    """Split each station's force into ``w C_tr m_a`` (wk[K_WMA]), ``w C_tr f_n`` (wk[K_WFN], the
    normal force without its acceleration part, cross-flow drag included) and ``w C_tr f_b``
    (wk[K_WFB]); with ``by_parts`` the ``-U d(m_a V)/dx'`` term is left to the assembly stage.
    C_tr is on the terms transom_terms names (st[S_CTR] on the steady ones, st[S_CTRU] on
    d(m_a V)/dt), and the running attitude's deficit (st[S_DFN], st[S_DFC], st[S_DFB]) is added:
    with transom_terms = running_lift C_tr is 1 and the deficit is the correction, otherwise the
    deficit is 0.  (One loop for both: a branch on the option compiled a second copy of it.)

    Returns the totals (F_h, M_h, F_cfd, M_cfd, F_b, M_b, S_w) without the acceleration part:
    normal forces with their moments ``int f x'``, the vertical buoyancy with ``int f_b x' cos``,
    the wetted surface ``int girth``.
    """
    tot = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for i in range(st.shape[1]):
        w = st[S_W, i]
        f, fc, wb = _strip_forces(st, wk, i, w * st[S_CTR, i], w * st[S_CTRU, i], w * st[S_DFN, i], w * st[S_DFC, i],
                                  w * st[S_DFB, i], by_parts)
        tot = _add_strip(tot, f, fc, wb, st[S_X, i], c, w * wk[K_GIRTH, i])
    return tot


@njit(cache=True, fastmath=FAST, inline="always")
def _add_strip(tot, f, fc, wb, xp, c, sw):
    """The totals (F_h, M_h, F_cfd, M_cfd, F_b, M_b, S_w) with one strip added."""
    return (tot[0] + f, tot[1] + f * xp, tot[2] + fc, tot[3] + fc * xp, tot[4] + wb, tot[5] + wb * xp * c, tot[6] + sw)


@njit(cache=True, fastmath=FAST, inline="always")
def _strip_forces(st, wk, i, w, wu, dfn, dfc, dfb, by_parts):
    """One strip of :func:`sectional_forces`: w weighs the steady terms (C_tr w_trapezoid), wu the
    unsteady d(m_a V)/dt ones, dfn, dfc, dfb the running-lift deficit (weighted).  Stores the
    strip's w C_tr m_a, f_n and f_b; returns (f without drag, drag, buoyancy)."""
    f = wu * (wk[K_MA, i] * wk[K_VDR, i] + wk[K_MADOT, i] * wk[K_V, i]) + dfn
    if not by_parts:
        f -= w * wk[K_U, i] * wk[K_DQ, i]
    fc = w * wk[K_FCFD, i] + dfc
    wb = w * wk[K_FB, i] + dfb
    wk[K_WMA, i] = wu * wk[K_MA, i]
    wk[K_WFN, i] = f + fc
    wk[K_WFB, i] = wb
    return f, fc, wb


@njit(cache=True, fastmath=FAST, inline="always")
def wetted_keel_length(st, wk, i_fore, i_end):
    """Transom to the foremost zero crossing of h of one side (its last strip i_end), interpolated
    linearly (0: a dry side)."""
    if i_fore < 0:
        return 0.0
    Lk = st[S_X, i_fore] - st[S_X, 0]
    if i_fore < i_end:
        h0 = wk[K_H, i_fore]
        h1 = wk[K_H, i_fore + 1]
        Lk += (st[S_X, 1] - st[S_X, 0]) * h0 / (h0 - h1) if h1 < h0 else 0.0
    return Lk


@njit(cache=True, fastmath=FAST, inline="always")
def friction(Uk, Lk, Sw, p):
    """Friction drag along the keel (seed 3.34, A.20-A.22): ``D = 0.5 rho U|U| S_w C_F``, ITTC-57
    C_F on Rn = |U| L_k / nu."""
    Cf = ittc57_friction(abs(Uk) * Lk / p[P_NU])
    return 0.5 * p[P_RHO] * Uk * abs(Uk) * Sw * Cf


@njit(cache=True, fastmath=FAST, inline="always")
def sectional_load_distribution(st, wk, dofs, qdd):
    """Fill wk[K_FH] with the sectional hydrodynamic force per length with its acceleration part
    and C_tr (continuous d(m_a V)/dx'), for load-distribution plots (seed Figure 3.4); a half
    strip holds its half (the section's force is the sum of its strips)."""
    for i in range(st.shape[1]):
        vdot = wk[K_VDR, i]
        for b in range(dofs.n):
            vdot += wk[K_J + b, i] * qdd[b]
        f = (st[S_CTRU, i] * (wk[K_MA, i] * vdot + wk[K_MADOT, i] * wk[K_V, i])
             - st[S_CTR, i] * wk[K_U, i] * wk[K_DQ, i] + st[S_DFN, i])
        wk[K_FH, i] = st[S_SIDEW, i] * f
