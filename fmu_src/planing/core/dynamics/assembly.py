"""Stage 4: assembly of the mass matrix and the generalised forces from the per-station
Jacobian rows (MODEL-NOTES 6; seed A.32 as a check).

Each section's normal velocity is linear in the DoF rates, ``V = J . q_dot + ...``, so
``V_dot = J . q_ddot + V_dot_rest``.  A normal force f pushing the hull out of the water has
the generalised force ``-J f`` (virtual work); a vertical upward force at (x', 0) has
``-JV f``.  The acceleration part of ``m_a V_dot`` therefore moves to the left side::

    A_ab = int C_tr m_a J_a J_b dx'        Q_a = -int C_tr (J_a f_n + JV_a f_b) dx'

(for heave and pitch this is the seed's A.32: M + CA cos^2, -CD cos, Iyy + CN).  A new DoF is
one more Jacobian row in the kinematics stage; nothing here changes.
"""
from __future__ import annotations

from numba import njit

from ..kernel.fast import FAST
from ..kernel.layout import K_DJ, K_DUDX, K_J, K_JV, K_Q, K_U, K_WFB, K_WFN, K_WMA, S_CTR, S_DCTR, S_SIDEW, S_W, S_X


@njit(cache=True, fastmath=FAST, inline="always")
def assemble(dofs, st, wk, Am, Bv):
    """Hydrodynamic mass matrix Am (n x n) and generalised forces Bv (n) of a body of whole
    strips (upright); a heeled or rolling body's halves are :func:`assemble_halves`."""
    n = dofs.n
    for a_ in range(n):
        q_ = 0.0
        for i in range(st.shape[1]):
            q_ -= wk[K_J + a_, i] * wk[K_WFN, i] + wk[K_JV + a_, i] * wk[K_WFB, i]
        Bv[a_] = q_
        for b_ in range(a_, n):
            m_ = 0.0
            for i in range(st.shape[1]):
                m_ += wk[K_WMA, i] * wk[K_J + a_, i] * wk[K_J + b_, i]
            Am[a_, b_] = m_
            Am[b_, a_] = m_


@njit(cache=True, fastmath=FAST, inline="always")
def _by_parts_ends(st, wk, i0, i1, r):
    """``-[C_tr J_r U q]`` between the strips i0 and i1 of one side (Zarnick's by-parts, boundary)."""
    return -st[S_SIDEW, i0] * (st[S_CTR, i1] * wk[K_J + r, i1] * wk[K_U, i1] * wk[K_Q, i1]
                               - st[S_CTR, i0] * wk[K_J + r, i0] * wk[K_U, i0] * wk[K_Q, i0])


@njit(cache=True, fastmath=FAST, inline="always")
def _strip_terms(i, wma_, wfn_, wfb_, J0, J1, J2, V0, V1, V2, D0, D1, D2, U_, Q_, DU_, W_, CTR_, DCTR_, bp):
    """One strip's share of :func:`assemble_halves` (rows: its 1-D views): the mass-matrix
    products, the generalised forces, with bp = 1 the interior of Zarnick's by-parts,
    ``b_a -= w q (d(C_tr U)/dx' J_a + C_tr U dJ_a/dx')``."""
    wma, wfn, wfb = wma_[i], wfn_[i], wfb_[i]
    j0, j1, j2 = J0[i], J1[i], J2[i]
    wq = bp * W_[i] * Q_[i]
    dcu = DCTR_[i] * U_[i] + CTR_[i] * DU_[i]
    cu = CTR_[i] * U_[i]
    return (wma * j0 * j0, wma * j0 * j1, wma * j0 * j2, wma * j1 * j1, wma * j1 * j2, wma * j2 * j2,
            -(j0 * wfn + V0[i] * wfb) - wq * (dcu * j0 + cu * D0[i]),
            -(j1 * wfn + V1[i] * wfb) - wq * (dcu * j1 + cu * D1[i]),
            -(j2 * wfn + V2[i] * wfb) - wq * (dcu * j2 + cu * D2[i]))


@njit(cache=True, fastmath=FAST, inline="always")
def _add9(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5], a[6] + b[6], a[7] + b[7],
            a[8] + b[8])


@njit(cache=True, fastmath=FAST, inline="always")
def assemble_halves(r0, r1, r2, st, wk, ns, by_parts):
    """:func:`assemble` (and, with ``by_parts``, the generalised-force part of Zarnick's by-parts,
    :func:`by_parts_generalised`) for a body of port and starboard half strips, on three Jacobian
    rows r0, r1, r2 (heave, pitch and the roll row: the roll DoF's, or a fixed heel's spare one),
    in one pass over the stations.  Each side is summed in accumulators of its own, in the same
    order, so that the mirrored halves of a symmetric body cancel exactly in the roll terms.
    Returns the upper triangle of the 3 x 3 hydrodynamic mass matrix (a00, a01, a02, a11, a12,
    a22) and the generalised forces (b0, b1, b2).  (The rows are taken as 1-D views: indexing the
    2-D work array by a run-time row inside the loop is 30 times slower, measured.)"""
    wma_, wfn_, wfb_ = wk[K_WMA], wk[K_WFN], wk[K_WFB]
    J0, J1, J2 = wk[K_J + r0], wk[K_J + r1], wk[K_J + r2]
    V0, V1, V2 = wk[K_JV + r0], wk[K_JV + r1], wk[K_JV + r2]
    D0, D1, D2 = wk[K_DJ + r0], wk[K_DJ + r1], wk[K_DJ + r2]
    U_, Q_, DU_ = wk[K_U], wk[K_Q], wk[K_DUDX]
    W_, CTR_, DCTR_ = st[S_W], st[S_CTR], st[S_DCTR]
    bp = 1.0 if by_parts else 0.0
    port = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    stbd = port
    for k in range(ns):
        port = _add9(port, _strip_terms(k, wma_, wfn_, wfb_, J0, J1, J2, V0, V1, V2, D0, D1, D2, U_, Q_, DU_,
                                        W_, CTR_, DCTR_, bp))
        stbd = _add9(stbd, _strip_terms(ns + k, wma_, wfn_, wfb_, J0, J1, J2, V0, V1, V2, D0, D1, D2, U_, Q_, DU_,
                                        W_, CTR_, DCTR_, bp))
    p0, p1, p2, p3, p4, p5, p6, p7, p8 = port
    s0, s1, s2, s3, s4, s5, s6, s7, s8 = stbd
    if by_parts:
        e = ns - 1
        p6 -= _by_parts_ends(st, wk, 0, e, r0)
        p7 -= _by_parts_ends(st, wk, 0, e, r1)
        p8 -= _by_parts_ends(st, wk, 0, e, r2)
        s6 -= _by_parts_ends(st, wk, ns, ns + e, r0)
        s7 -= _by_parts_ends(st, wk, ns, ns + e, r1)
        s8 -= _by_parts_ends(st, wk, ns, ns + e, r2)
    return p0 + s0, p1 + s1, p2 + s2, p3 + s3, p4 + s4, p5 + s5, p6 + s6, p7 + s7, p8 + s8


@njit(cache=True, fastmath=FAST, inline="always")
def acceleration_force(dofs, st, wk, qdd, row):
    """The added-mass parts, for accelerations qdd, of the normal force, its pitch moment and its
    generalised force on the Jacobian row ``row``: ``int C_tr m_a (J . qdd) (1, x', J_row) dx'``
    (outputs only)."""
    f = 0.0
    m = 0.0
    r = 0.0
    for i in range(st.shape[1]):
        a = 0.0
        for b in range(dofs.n):
            a += wk[K_J + b, i] * qdd[b]
        f += wk[K_WMA, i] * a
        m += wk[K_WMA, i] * a * st[S_X, i]
        r += wk[K_WMA, i] * a * wk[K_J + row, i]
    return f, m, r


@njit(cache=True, fastmath=FAST, inline="always")
def by_parts_generalised(dofs, st, wk, Bv):
    """Zarnick's integration by parts of the ``-U d(m_a V)/dx'`` term (seed B.11-B.13), for any
    weight g(x'):  ``int g (-U q') dx' = -[g U q]_transom^bow + int q d(g U)/dx' dx'``, q = m_a V.
    The generalised forces of whole strips (g = C_tr J_a) are corrected in Bv (the halves of a
    heeled body: :func:`assemble_halves`)."""
    i1 = st.shape[1] - 1
    for a_ in range(dofs.n):
        gq = _by_parts_ends(st, wk, 0, i1, a_)
        for i in range(i1 + 1):
            dgu = ((st[S_DCTR, i] * wk[K_J + a_, i] + st[S_CTR, i] * wk[K_DJ + a_, i]) * wk[K_U, i]
                   + st[S_CTR, i] * wk[K_J + a_, i] * wk[K_DUDX, i])
            gq += st[S_W, i] * wk[K_Q, i] * dgu
        Bv[a_] -= gq


@njit(cache=True, fastmath=FAST, inline="always")
def by_parts_totals(st, wk, nsides, ns):
    """The by-parts share of the diagnostics' normal force and moment (g = C_tr and C_tr x'),
    side by side."""
    bz = 0.0
    bm = 0.0
    for b in range(nsides):
        i0 = b * ns
        i1 = i0 + ns - 1
        sw = st[S_SIDEW, i0]
        bz += -sw * (st[S_CTR, i1] * wk[K_U, i1] * wk[K_Q, i1] - st[S_CTR, i0] * wk[K_U, i0] * wk[K_Q, i0])
        bm += -sw * (st[S_CTR, i1] * st[S_X, i1] * wk[K_U, i1] * wk[K_Q, i1]
                     - st[S_CTR, i0] * st[S_X, i0] * wk[K_U, i0] * wk[K_Q, i0])
        for i in range(i0, i1 + 1):
            xp = st[S_X, i]
            q = wk[K_Q, i]
            dcu = st[S_DCTR, i] * wk[K_U, i] + st[S_CTR, i] * wk[K_DUDX, i]
            bz += st[S_W, i] * q * dcu
            bm += st[S_W, i] * q * (dcu * xp + st[S_CTR, i] * wk[K_U, i])
    return bz, bm
