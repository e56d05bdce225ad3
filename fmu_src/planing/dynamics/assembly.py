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

from ..hydro.fast import FAST
from .layout import K_DJ, K_DUDX, K_J, K_JV, K_Q, K_U, K_WFB, K_WFN, K_WMA, S_CTR, S_DCTR, S_SIDEW, S_W, S_X


@njit(cache=True, fastmath=FAST, inline="always")
def assemble(dofs, st, wk, Am, Bv, nsides, ns):
    """Hydrodynamic mass matrix Am (n x n) and generalised forces Bv (n).  Each side's strips are
    summed on their own and the sides added, so that the mirrored halves of a symmetric body
    cancel exactly in the roll terms."""
    n = dofs.n
    if nsides == 1:   # the upright body's loops, written out: loops over runtime blocks cost 30 % here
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
        return
    for a_ in range(n):
        q_ = 0.0
        for b in range(nsides):
            qb = 0.0
            for i in range(b * ns, (b + 1) * ns):
                qb -= wk[K_J + a_, i] * wk[K_WFN, i] + wk[K_JV + a_, i] * wk[K_WFB, i]
            q_ += qb
        Bv[a_] = q_
        for b_ in range(a_, n):
            m_ = 0.0
            for b in range(nsides):
                mb = 0.0
                for i in range(b * ns, (b + 1) * ns):
                    mb += wk[K_WMA, i] * wk[K_J + a_, i] * wk[K_J + b_, i]
                m_ += mb
            Am[a_, b_] = m_
            Am[b_, a_] = m_


@njit(cache=True, fastmath=FAST, inline="always")
def generalised_force(row, st, wk, nsides, ns):
    """``-int C_tr (J f_n + JV f_b) dx'`` for the Jacobian rows ``row`` (a DoF's, or the spare roll
    rows of a fixed heel), side by side; and ``int C_tr m_a J J_b dx'`` is not needed for it."""
    q_ = 0.0
    for b in range(nsides):
        qb = 0.0
        for i in range(b * ns, (b + 1) * ns):
            qb -= wk[K_J + row, i] * wk[K_WFN, i] + wk[K_JV + row, i] * wk[K_WFB, i]
        q_ += qb
    return q_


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
def by_parts_terms(dofs, st, wk, Bv, nsides, ns):
    """Zarnick's integration by parts of the ``-U d(m_a V)/dx'`` term (seed B.11-B.13), for any
    weight g(x'):  ``int g (-U q') dx' = -[g U q]_transom^bow + int q d(g U)/dx' dx'``, q = m_a V,
    on each side's strips.  Generalised forces (g = C_tr J_a, with the strip's side share) are
    corrected in Bv; returns the diagnostics' share of the normal force and moment (g = C_tr and
    C_tr x')."""
    bz = 0.0
    bm = 0.0
    for b in range(nsides):
        i0 = b * ns
        i1 = i0 + ns - 1
        sw = st[S_SIDEW, i0]
        for a_ in range(dofs.n):
            gq = -sw * (st[S_CTR, i1] * wk[K_J + a_, i1] * wk[K_U, i1] * wk[K_Q, i1]
                        - st[S_CTR, i0] * wk[K_J + a_, i0] * wk[K_U, i0] * wk[K_Q, i0])
            for i in range(i0, i1 + 1):
                dgu = ((st[S_DCTR, i] * wk[K_J + a_, i] + st[S_CTR, i] * wk[K_DJ + a_, i]) * wk[K_U, i]
                       + st[S_CTR, i] * wk[K_J + a_, i] * wk[K_DUDX, i])
                gq += st[S_W, i] * wk[K_Q, i] * dgu
            Bv[a_] -= gq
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
