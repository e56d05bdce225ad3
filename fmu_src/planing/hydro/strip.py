"""The compiled strip kernel: kinematics per station -> wedge section law -> sectional forces ->
integrals along the keel -> the equations of motion ``A(q) q_ddot = B(q, q_dot, t)``.

One function of (t, y) evaluated Ns stations wide.  It allocates nothing: every array it
touches is passed in (station data ``st``, wave components ``wv``, parameters ``p``,
per-station work ``wk``, scalar outputs ``o``).  Row/slot indices are the module constants
below; :mod:`planing.dynamics.model` packs a hull, a sea and the run options into them.

Frames and signs (MODEL-NOTES 1): earth x forward, z DOWN; body x' along the keel to the bow,
z' down normal to the keel, origin at the CG; theta > 0 bow-up.  State
``y = [zG, theta, zG_dot, theta_dot]``; towed: xG = xG0 + U0 t, xG_dot = U0.

Equations (seed 3.1-3.2, 3.10-3.34, A.1-A.35), assembled generically:
each section's normal velocity is ``V = xG_dot sin(theta) + (zG_dot - ww) cos(theta) - theta_dot x'``
(seed 3.12 corrected), so ``dV/dq_dot = J = (cos theta, -x')`` for q = (zG, theta).  A force f
normal to the keel pushing the hull out of the water has generalised force ``-J f`` (virtual
work); a vertical upward force at (x', 0) has ``(-f, f x' cos theta)``; the friction D along -x'
at z' = x_d has ``(D sin theta, -D x_d)``.  Since ``V_dot = J . q_ddot + V_dot_rest``, the
added-mass part moves to the left: ``A = diag(M, Iyy) + int C_tr m_a J J^T dx'`` (seed A.32:
M + CA cos^2, -CD cos, Iyy + CN) and the rest stays in B.  Adding roll or surge means adding a
row to J, nothing else.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .fast import FAST

from .laws import ittc57_friction

N_DOF = 2  # heave, pitch

# --- station data rows (st) --------------------------------------------------------------
S_X = 0      # x' body coordinate (m, + forward of CG)
S_BETA = 1   # deadrise (rad)
S_TANB = 2
S_COSB = 3
S_SINB = 4
S_BC = 5     # chine half-beam (m)
S_A = 6      # chine height above keel along z' = bc tan(beta) (m)
S_ZK = 7     # keel depth below CG along z' (m)
S_CM = 8     # added-mass coefficient
S_CPU = 9    # pile-up factor
S_W = 10     # trapezoid weight (m)
S_CTR = 11   # Garme's near-transom factor C_tr (1 when the correction is off); depends on U0 only
S_DCTR = 12  # dC_tr/dx'
S_DEPTH = 13  # deck height above the keel at the station (m): submergence beyond it is invalid
N_ST = 14

# --- wave component rows (wv) ------------------------------------------------------------
W_A = 0      # amplitude (m)
W_OMEGA = 1  # circular frequency (rad/s)
W_K = 2      # wave number (rad/m)
W_PHASE = 3  # phase (rad)
W_COSMU = 4  # cos(heading), heading 0 = head seas
N_WV = 5

# --- parameters (p) -----------------------------------------------------------------------
P_MASS = 0
P_IYY = 1
P_RHO = 2
P_G = 3
P_NU = 4
P_U0 = 5        # forward speed (m/s)
P_XG0 = 6       # earth x of the CG at t = 0 (m)
P_CDC = 7       # cross-flow drag coefficient
P_ABF = 8       # buoyancy coefficient
P_TRANSOM = 9   # 1 = Garme's near-transom correction on (applied through st[S_CTR])
P_BM = 10       # maximum chine beam (m)
P_XD = 11       # friction lever below the CG (m)
P_RAMP = 12     # wave amplitude ramp duration (s); 0 = none
P_DMDX = 13     # 0 continuous differentiation, 1 Zarnick's integration by parts
P_XACC = 14     # x' of the bow accelerometer (m)
P_FZ_EXT = 15   # external vertical force, + down (N)
P_MY_EXT = 16   # external pitch moment, + bow-up (N m)
P_NWAVE = 17    # number of active wave components
N_P = 18

# --- per-station work rows (wk) -------------------------------------------------------------
K_H = 0
K_HDOT = 1
K_U = 2
K_V = 3
K_MA = 4
K_MADOT = 5
K_Q = 6        # m_a V
K_DQ = 7       # d(m_a V)/dx' (continuous method)
K_CTR = 8
K_DCTR = 9
K_DUDX = 10    # dU/dx'
K_VDR = 11     # V_dot without the acceleration terms
K_FCFD = 12
K_FB = 13      # buoyancy (vertical, up +)
K_GIRTH = 14
K_FH = 15      # sectional hydrodynamic force (normal, out of the water +), filled by outputs
K_R = 16       # wave elevation at the station (z-down)
K_J = 17       # K_J + d: dV/dq_dot_d, the normal-velocity Jacobian of dof d (N_DOF rows)
K_DJ = K_J + N_DOF    # K_DJ + d: its x'-derivative
K_JV = K_DJ + N_DOF   # K_JV + d: d(vertical velocity of the keel-normal line at x')/dq_dot_d
K_RD = K_JV + N_DOF   # wave kinematics at the station: r_dot, ww, ww_dot, dww/dx (K_R holds r)
K_WW = K_RD + 1
K_WWD = K_RD + 2
K_DWDX = K_RD + 3
K_WMA = K_RD + 4      # w C_tr m_a
K_WFN = K_WMA + 1     # w C_tr f_n (normal force without its acceleration part)
K_WFB = K_WMA + 2     # w C_tr f_b (buoyancy, upward)
N_WK = K_WMA + 3

# --- scalar outputs (o) -----------------------------------------------------------------------
O_ZDD = 0
O_TDD = 1
O_FH = 2      # total hydrodynamic normal force (N, out of water +)
O_MH = 3      # its moment about the CG (N m, bow-up +)
O_FCFD = 4
O_MCFD = 5
O_FB = 6      # buoyancy (vertical, up +)
O_MB = 7
O_D = 8       # friction drag along the keel (N)
O_RES = 9     # horizontal resistance = towing force (N)
O_LK = 10     # wetted keel length (m)
O_SW = 11     # wetted surface (m^2)
O_A11 = 12    # added-mass matrix terms (hydrodynamic part only)
O_A12 = 13
O_A22 = 14
O_ACG = 15    # CG vertical acceleration, up + (g)
O_ABOW = 16   # bow vertical acceleration, up + (g)
O_ETA = 17    # wave elevation at the CG, up + (m)
O_NWET = 18   # number of wetted stations
O_B1 = 19     # right side of the equations of motion
O_B2 = 20
O_FH_REST = 21  # F_h without the added-mass (acceleration) part
O_MH_REST = 22
O_QZ = 23     # generalised hydro + hydrostatic + friction force, heave (N, + down)
O_QT = 24     # the same, pitch (N m, bow-up +)
N_O = 25


@njit(cache=True, fastmath=FAST)
def ramp(t, T):
    """Smooth amplitude ramp 0 -> 1 over T seconds and its time derivative (raised cosine)."""
    if T <= 0.0 or t >= T:
        return 1.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0
    return 0.5 * (1.0 - math.cos(math.pi * t / T)), 0.5 * math.pi / T * math.sin(math.pi * t / T)


@njit(cache=True, fastmath=FAST)
def wave_at(x, t, xdot, wv, n, R, Rd):
    """Wave kinematics at earth x on the centreline, following a point moving at x_dot.

    Components ``r_i = a_i cos(phi_i)``, ``phi_i = k_i cos(mu_i) x + omega_i t + eps_i`` (z down:
    a crest has r < 0; heading 0 travels towards -x, MODEL-NOTES 3).  With the ramp R(t):
    r = R sum a cos(phi); ww = dr/dt|_x = -R sum a omega sin(phi);
    r_dot and ww_dot are total derivatives following the point (phase rate k cos(mu) x_dot + omega,
    seed 3.24-3.26 with the signs derived again), dww/dx = -R sum a omega k cos(mu) cos(phi).
    Returns (r, r_dot, ww, ww_dot, dww_dx).
    """
    r = 0.0
    rd = 0.0
    ww = 0.0
    wwd = 0.0
    dwdx = 0.0
    rc = 0.0
    wws = 0.0
    for i in range(n):
        a = wv[W_A, i]
        om = wv[W_OMEGA, i]
        kx = wv[W_K, i] * wv[W_COSMU, i]
        ph = kx * x + om * t + wv[W_PHASE, i]
        c = math.cos(ph)
        s = math.sin(ph)
        rate = kx * xdot + om
        rc += a * c
        rd -= a * rate * s
        wws -= a * om * s
        wwd -= a * om * rate * c
        dwdx -= a * om * kx * c
    r = R * rc
    rd = R * rd + Rd * rc
    ww = R * wws
    wwd = R * wwd + Rd * wws
    dwdx = R * dwdx
    return r, rd, ww, wwd, dwdx


@njit(cache=True, fastmath=FAST)
def waves_along_keel(t, xe0, dxe, xed0, dxed, ns, wv, n, R, Rd, wk):
    """The wave kinematics of :func:`wave_at` at every station at once.

    The stations are equally spaced and the earth x of each section line,
    ``x_e = xG - zG tan(theta) + x'/cos(theta)``, is linear in x' (so is its rate), so the phase
    of a component advances by the same angle from station to station: cos and sin are carried
    by rotation, two transcendental calls per component instead of two per station.
    xe0, xed0: x_e and its rate at station 0; dxe, dxed: their increments per station.
    Fills wk[K_R], wk[K_RD], wk[K_WW], wk[K_WWD], wk[K_DWDX].
    """
    for i in range(ns):
        wk[K_R, i] = 0.0
        wk[K_RD, i] = 0.0
        wk[K_WW, i] = 0.0
        wk[K_WWD, i] = 0.0
        wk[K_DWDX, i] = 0.0
    for j in range(n):
        a = wv[W_A, j]
        if a == 0.0:
            continue
        om = wv[W_OMEGA, j]
        kx = wv[W_K, j] * wv[W_COSMU, j]
        ph = kx * xe0 + om * t + wv[W_PHASE, j]
        cph = math.cos(ph)
        sph = math.sin(ph)
        dph = kx * dxe
        cd = math.cos(dph)
        sd = math.sin(dph)
        for i in range(ns):
            rate = kx * (xed0 + i * dxed) + om
            rc = a * cph
            ws = -a * om * sph
            wk[K_R, i] += R * rc
            wk[K_RD, i] += -R * a * rate * sph + Rd * rc
            wk[K_WW, i] += R * ws
            wk[K_WWD, i] += -R * a * om * rate * cph + Rd * ws
            wk[K_DWDX, i] += -R * a * om * kx * cph
            c2 = cph * cd - sph * sd
            sph = sph * cd + cph * sd
            cph = c2


@njit(cache=True, fastmath=FAST)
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


@njit(cache=True, fastmath=FAST)
def strip_forces(t, y, st, wv, p, wk, o, Am, Bv):
    """Sectional forces and their integrals at (t, y): the mass matrix Am and right side Bv of
    ``Am q_ddot = Bv``, and the acceleration-free parts of every force in o.

    Am (N_DOF x N_DOF) and Bv (N_DOF) are caller-owned.
    Sectional force (seed 3.10): ``f_h = D/Dt(m_a V) = m_a V_dot + m_a_dot V - U d(m_a V)/dx'``.
    """
    ns = st.shape[1]
    zG = y[0]
    th = y[1]
    zGd = y[2]
    thd = y[3]
    c = math.cos(th)
    s = math.sin(th)
    tn = s / c
    U0 = p[P_U0]
    xG = p[P_XG0] + U0 * t
    xGd = U0
    rho = p[P_RHO]
    g = p[P_G]
    R, Rd = ramp(t, p[P_RAMP])
    nw = int(p[P_NWAVE])
    x_tr = st[S_X, 0]

    # --- kinematics and section law, station by station -----------------------------------
    nwet = 0
    i_fore = -1
    # earth x where each section line meets z = 0 (MODEL-NOTES 2) and its rate, linear in x':
    # x_e = xG + x' cos - (zG - x' sin) tan,  dx_e/dt = xG_dot - x' sin th_dot - (zG_dot - x' cos th_dot) tan
    #       - (zG - x' sin) th_dot / cos^2
    x0 = st[S_X, 0]
    dx = st[S_X, 1] - x0
    xe0 = xG + x0 * c - (zG - x0 * s) * tn
    xed0 = xGd - x0 * s * thd - (zGd - x0 * c * thd) * tn - (zG - x0 * s) * thd / (c * c)
    dxe = dx * (c + s * tn)
    dxed = dx * (-s * thd + c * thd * tn + s * thd / (c * c))
    waves_along_keel(t, xe0, dxe, xed0, dxed, ns, wv, nw, R, Rd, wk)
    for i in range(ns):
        xp = st[S_X, i]
        r = wk[K_R, i]
        rd = wk[K_RD, i]
        ww = wk[K_WW, i]
        wwd = wk[K_WWD, i]
        dwdx = wk[K_DWDX, i]
        # submergence along z' (seed 3.21) and its time derivative at a fixed station (3.22)
        h = st[S_ZK, i] + (zG - xp * s) / c - r / c
        hd = (zGd - xp * c * thd) / c + (zG - xp * s) * s * thd / (c * c) - rd / c - r * s * thd / (c * c)
        # relative velocities along and normal to the keel (seed 3.11-3.13, MODEL-NOTES 4)
        U = xGd * c - (zGd - ww) * s
        V = xGd * s + (zGd - ww) * c - thd * xp
        wk[K_H, i] = h
        wk[K_HDOT, i] = hd
        wk[K_U, i] = U
        wk[K_V, i] = V
        wk[K_DUDX, i] = s * dwdx / c          # dU/dx' = sin(theta) dww/dx * dx_e/dx', dx_e/dx' = 1/cos
        wk[K_VDR, i] = thd * U - wwd * c      # V_dot minus (cos th zG_ddot - x' th_ddot)
        # Jacobians for q = (zG, theta): V = ... + zG_dot cos(theta) - theta_dot x';
        # vertical position of the keel-normal line at x': zG - x' sin(theta)
        wk[K_J, i] = c
        wk[K_J + 1, i] = -xp
        wk[K_DJ, i] = 0.0
        wk[K_DJ + 1, i] = -1.0
        wk[K_JV, i] = 1.0
        wk[K_JV + 1, i] = -xp * c
        wk[K_CTR, i] = st[S_CTR, i]
        wk[K_DCTR, i] = st[S_DCTR, i]
        # wedge section: three zones (seed B.7, B.8, B.16, B.17, B.19)
        cpu = st[S_CPU, i]
        a = st[S_A, i]
        tb = st[S_TANB, i]
        if h > 0.0 and st[S_BC, i] > 0.0:
            nwet += 1
            i_fore = i
            hc = h * cpu
            if hc < a:                       # zone B: wet keel, dry chine
                b = hc / tb
                madot = st[S_CM, i] * math.pi * rho * b * (cpu / tb) * hd
            else:                            # zone C: wet chine, m_a frozen at the chine value
                b = a / tb
                madot = 0.0
            ma = st[S_CM, i] * 0.5 * math.pi * rho * b * b
            # cross-flow drag lift, V|V| so that it opposes the relative motion (seed 3.31)
            wk[K_FCFD, i] = p[P_CDC] * st[S_COSB, i] * rho * b * V * abs(V)
            # geometric submerged area (switch on h vs a, continuous; seed B.17 switches on h Cpu)
            if h <= a:
                asub = h * h / tb
            else:
                asub = a * (2.0 * h - a) / tb
            wk[K_FB, i] = p[P_ABF] * rho * g * asub
            wk[K_GIRTH, i] = 2.0 * b * tb / st[S_SINB, i]   # 2 min(h Cpu, a)/sin(beta)
        else:
            ma = 0.0
            madot = 0.0
            wk[K_FCFD, i] = 0.0
            wk[K_FB, i] = 0.0
            wk[K_GIRTH, i] = 0.0
        wk[K_MA, i] = ma
        wk[K_MADOT, i] = madot
        wk[K_Q, i] = ma * V

    # --- d(m_a V)/dx' by second-order finite differences (continuous method) --------------
    for i in range(1, ns - 1):
        wk[K_DQ, i] = (wk[K_Q, i + 1] - wk[K_Q, i - 1]) / (2.0 * dx)
    wk[K_DQ, 0] = (-3.0 * wk[K_Q, 0] + 4.0 * wk[K_Q, 1] - wk[K_Q, 2]) / (2.0 * dx)
    wk[K_DQ, ns - 1] = (3.0 * wk[K_Q, ns - 1] - 4.0 * wk[K_Q, ns - 2] + wk[K_Q, ns - 3]) / (2.0 * dx)

    # --- integrals: mass matrix and generalised forces, assembled from the Jacobians ------------
    # A_ab = M_ab + int C_tr m_a J_a J_b dx';  Q_a = -int C_tr (J_a f_n + JV_a f_b) dx'
    # (f_n: the normal force without its acceleration part, f_b: buoyancy, upward).
    Fh = 0.0   # diagnostics: normal hydrodynamic force and moment without the acceleration part
    Mh = 0.0
    Fcfd = 0.0
    Mcfd = 0.0
    Fb = 0.0
    Mb = 0.0
    Sw = 0.0
    by_parts = p[P_DMDX] > 0.5
    for i in range(ns):
        w = st[S_W, i] * wk[K_CTR, i]
        xp = st[S_X, i]
        f = wk[K_MA, i] * wk[K_VDR, i] + wk[K_MADOT, i] * wk[K_V, i]
        if not by_parts:
            f -= wk[K_U, i] * wk[K_DQ, i]
        fc = wk[K_FCFD, i]
        fb = wk[K_FB, i]
        wk[K_WMA, i] = w * wk[K_MA, i]
        wk[K_WFN, i] = w * (f + fc)
        wk[K_WFB, i] = w * fb
        Fh += w * f
        Mh += w * f * xp
        Fcfd += w * fc
        Mcfd += w * fc * xp
        Fb += w * fb
        Mb += w * fb * xp * c
        Sw += st[S_W, i] * wk[K_GIRTH, i]
    for a_ in range(N_DOF):
        q_ = 0.0
        for i in range(ns):
            q_ -= wk[K_J + a_, i] * wk[K_WFN, i] + wk[K_JV + a_, i] * wk[K_WFB, i]
        Bv[a_] = q_
        for b_ in range(a_, N_DOF):
            m_ = 0.0
            for i in range(ns):
                m_ += wk[K_WMA, i] * wk[K_J + a_, i] * wk[K_J + b_, i]
            Am[a_, b_] = m_
            Am[b_, a_] = m_
    if by_parts:
        # Zarnick's integration by parts (seed B.11-B.13), for any weight g(x'):
        # int g (-U q') dx' = -[g U q]_transom^bow + int q d(g U)/dx' dx',  q = m_a V.
        # Generalised force, g = C_tr J_a; diagnostics, g = C_tr and C_tr x'.
        i0 = 0
        i1 = ns - 1
        for a_ in range(N_DOF):
            gq = -(wk[K_CTR, i1] * wk[K_J + a_, i1] * wk[K_U, i1] * wk[K_Q, i1]
                   - wk[K_CTR, i0] * wk[K_J + a_, i0] * wk[K_U, i0] * wk[K_Q, i0])
            for i in range(ns):
                dgu = ((wk[K_DCTR, i] * wk[K_J + a_, i] + wk[K_CTR, i] * wk[K_DJ + a_, i]) * wk[K_U, i]
                       + wk[K_CTR, i] * wk[K_J + a_, i] * wk[K_DUDX, i])
                gq += st[S_W, i] * wk[K_Q, i] * dgu
            Bv[a_] -= gq
        bz = -(wk[K_CTR, i1] * wk[K_U, i1] * wk[K_Q, i1] - wk[K_CTR, i0] * wk[K_U, i0] * wk[K_Q, i0])
        bm = -(wk[K_CTR, i1] * st[S_X, i1] * wk[K_U, i1] * wk[K_Q, i1]
               - wk[K_CTR, i0] * st[S_X, i0] * wk[K_U, i0] * wk[K_Q, i0])
        for i in range(ns):
            xp = st[S_X, i]
            q = wk[K_Q, i]
            dcu = wk[K_DCTR, i] * wk[K_U, i] + wk[K_CTR, i] * wk[K_DUDX, i]
            bz += st[S_W, i] * q * dcu
            bm += st[S_W, i] * q * (dcu * xp + wk[K_CTR, i] * wk[K_U, i])
        Fh += bz
        Mh += bm

    # friction (seed 3.34, B.19-B.20): ITTC-57 on the wetted girth, Rn on the wetted keel length
    # wetted keel length: transom to the foremost zero crossing of h, interpolated linearly
    Lk = 0.0
    if i_fore >= 0:
        Lk = st[S_X, i_fore] - x_tr
        if i_fore + 1 < ns:
            h0 = wk[K_H, i_fore]
            h1 = wk[K_H, i_fore + 1]
            Lk += dx * h0 / (h0 - h1) if h1 < h0 else 0.0
    Uk = xGd * c - zGd * s
    Cf = ittc57_friction(abs(Uk) * Lk / p[P_NU])
    D = 0.5 * rho * Uk * abs(Uk) * Sw * Cf
    xd = p[P_XD]

    # --- equations of motion: rigid-body mass, weight, friction and external loads --------------
    A11 = Am[0, 0]
    A12 = Am[0, 1]
    A22 = Am[1, 1]
    Am[0, 0] += p[P_MASS]
    Am[1, 1] += p[P_IYY]
    # weight (down, at the CG) and friction D along -x' at x_d below the CG: Q = (D sin, -D x_d)
    Bv[0] += p[P_MASS] * g + D * s + p[P_FZ_EXT]
    Bv[1] += -D * xd + p[P_MY_EXT]
    o[O_B1] = Bv[0]
    o[O_B2] = Bv[1]
    o[O_A11] = A11
    o[O_A12] = A12
    o[O_A22] = A22
    o[O_FH_REST] = Fh
    o[O_MH_REST] = Mh
    o[O_FCFD] = Fcfd
    o[O_MCFD] = Mcfd
    o[O_FB] = Fb
    o[O_MB] = Mb
    o[O_D] = D
    o[O_LK] = Lk
    o[O_SW] = Sw
    r0, _, _, _, _ = wave_at(xG, t, xGd, wv, nw, R, Rd)
    o[O_ETA] = -r0
    o[O_NWET] = nwet


@njit(cache=True, fastmath=FAST)
def totals(y, zdd, tdd, p, o):
    """Complete the outputs for given accelerations: hydrodynamic force and moment with the
    added-mass part, resistance, CG and bow accelerations."""
    th = y[1]
    thd = y[3]
    c = math.cos(th)
    s = math.sin(th)
    g = p[P_G]
    A11 = o[O_A11]
    A12 = o[O_A12]
    A22 = o[O_A22]
    o[O_ZDD] = zdd
    o[O_TDD] = tdd
    # int C_tr m_a dx' = A11/cos^2, int C_tr m_a x' dx' = -A12/cos (A is built with J = (cos, -x'))
    o[O_FH] = o[O_FH_REST] + (A11 / c) * zdd + (A12 / c) * tdd
    o[O_MH] = o[O_MH_REST] - A12 * zdd - A22 * tdd
    o[O_RES] = o[O_D] * c + (o[O_FH] + o[O_FCFD]) * s
    xa = p[P_XACC]
    o[O_ACG] = -zdd / g
    o[O_ABOW] = -(zdd - xa * (c * tdd - s * thd * thd)) / g
    # generalised hydrodynamic + hydrostatic + friction forces (heave + down, pitch bow-up)
    o[O_QZ] = o[O_B1] - A11 * zdd - A12 * tdd - p[P_MASS] * g - p[P_FZ_EXT]
    o[O_QT] = o[O_B2] - A12 * zdd - A22 * tdd - p[P_MY_EXT]


@njit(cache=True, fastmath=FAST)
def strip_rhs(t, y, ydot, st, wv, p, wk, o, Am, Bv):
    """Right-hand side of the free heave-pitch equations of motion; fills ydot and o."""
    strip_forces(t, y, st, wv, p, wk, o, Am, Bv)
    _solve(Am, Bv, N_DOF, ydot[2:])
    ydot[0] = y[2]
    ydot[1] = y[3]
    totals(y, ydot[2], ydot[3], p, o)


@njit(cache=True, fastmath=FAST)
def strip_prescribed(t, y, zdd, tdd, st, wv, p, wk, o, Am, Bv):
    """Loads for a prescribed motion (y and its accelerations given): no equation is solved."""
    strip_forces(t, y, st, wv, p, wk, o, Am, Bv)
    totals(y, zdd, tdd, p, o)


@njit(cache=True, fastmath=FAST)
def sectional_loads(t, y, st, wv, p, wk, o, Am, Bv, ydot, prescribed, zdd, tdd):
    """Fill wk[K_FH] with the sectional hydrodynamic force per unit length (continuous form,
    with the acceleration part and C_tr), for load-distribution plots (seed Figure 3.4) and the
    FMU's sectional-load outputs.  The accelerations are solved from the equations of motion, or,
    when ``prescribed``, the given zdd, tdd.  The distribution always uses the continuous
    d(m_a V)/dx'."""
    if prescribed:
        strip_prescribed(t, y, zdd, tdd, st, wv, p, wk, o, Am, Bv)
    else:
        strip_rhs(t, y, ydot, st, wv, p, wk, o, Am, Bv)
        zdd = ydot[2]
        tdd = ydot[3]
    c = math.cos(y[1])
    for i in range(st.shape[1]):
        xp = st[S_X, i]
        vdot = wk[K_VDR, i] + c * zdd - xp * tdd
        f = wk[K_MA, i] * vdot + wk[K_MADOT, i] * wk[K_V, i] - wk[K_U, i] * wk[K_DQ, i]
        wk[K_FH, i] = wk[K_CTR, i] * f


def allocate_work(ns: int):
    """Per-run scratch for the kernel (allocated once, outside the step loop)."""
    return (np.zeros((N_WK, ns)), np.zeros(N_O), np.zeros((N_DOF, N_DOF)), np.zeros(N_DOF))
