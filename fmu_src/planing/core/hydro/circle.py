"""Section laws of a fuselage: circular (and elliptic) sections entering the water (seed ch. 6,
appendix C; MODEL-NOTES 10).

A station holds the section's vertical semi-axis ``R_z`` (st[S_RADIUS], the radius of a circle)
and its horizontal semi-axis ``R_y`` (st[S_BC], the half-breadth); a circle has R_y = R_z.  The
section's lowest point is the station's keel.  A point of the contour is written with the
parametric angle t from the bottom: ``y = R_y sin t``, ``z = R_z (1 - cos t)`` above the bottom,
its slope ``tan(beta) = (R_z/R_y) tan t`` (beta the angle between the water line and the tangent,
the seed's "equivalent deadrise"; t = beta on a circle).

Two laws, selected by name in the body file (``[geometry] section_law``):

``circle``   the seed's (6.5-6.19): Wagner's expanding plate with the half-beam of the contour
    point at the piled-up height ``h Cpu``, ``b = R_y sin t``, ``R_z (1 - cos t) = h Cpu``
    (on a circle ``b = sqrt(2 R h Cpu - (h Cpu)^2)``, 6.6), and ``m_a = Cm (pi/2) rho b^2``.
    The option ``water_entry`` chooses the pile-up and Cm:

    - ``seed``: Payne's Cpu at the equivalent deadrise, ``Cpu = pi/2 - beta (1 - 2/pi)`` (6.8),
      which makes the equation for t implicit (6.9), solved per section by a safeguarded Newton
      iteration to 1e-13 rad; Cm of the Lewis conformal map of the equivalent wedge (6.4),
      evaluated in closed form (:func:`lewis_cm`).
    - ``von_karman``: no pile-up (Cpu = 1), Cm = 1 (von Karman 1929): on a circle at constant
      velocity the slamming coefficient is ``F/(rho V^2 R) = pi (1 - h/R)``.
    - ``wagner``: Cpu = 2, Cm = 1: Wagner's (1932) wetted half-width of a circle,
      ``c = 2 sqrt(R h)`` at small h (slamming coefficient 2 pi at entry).
    - ``flat_plate``: Cpu = pi/2 (Wagner's flat-plate pile-up, the seed's Cpu at zero deadrise)
      held constant, Cm = 1.

    ``m_a_dot = Cm pi rho b b_dot + Cm_dot (pi/2) rho b^2`` with ``b_dot = R_y cos t t_dot`` and
    ``t_dot = h_dot Cpu / (R_z sin t + h (1 - 2/pi) dbeta/dt)`` from differentiating the implicit
    equation (6.10-6.14; the seed's 6.14 prints pi/2 where its derivation gives 2/pi).
``korobkin`` Korobkin's (2004) added mass of a circle (seed C.1-C.5), on the geometric half-angle
    alpha (no pile-up), ``h = R (1 - cos alpha)``, ``k = 1 - alpha/pi``:
    ``m_a = rho R^2 (pi sin^2(alpha) (1 + 2 k^2)/(6 k^2) - alpha + sin(2 alpha)/2)``,
    ``m_a_dot = dm_a/dh h_dot``.  Circles only (a body with elliptic sections is refused).

Both: flow separation at the maximum breadth (the seed's 6.18-6.19 assumption, MODEL-NOTES 10):
once the contour point reaches t = 90 deg (h = R_z with the seed's pile-up; h = R_z / Cpu with a
constant one; h = R for Korobkin), beta stays 90 deg, Cpu 1, m_a is frozen and m_a_dot = 0.
Cross-flow drag ``C_Dc cos(beta) rho b V|V|`` (6.17; it vanishes after separation, beta = 90 deg).
Buoyancy ``a_bf rho g A_sub`` with the option ``circle_buoyancy``: ``exact``, the geometric
submerged segment of the contour (``R_y R_z (t_g - sin t_g cos t_g)``, cos t_g = 1 - h/R_z; the
whole section, pi R_y R_z, once the water is over it), or ``seed``, 6.18-6.19 on the piled-up
angle: ``R_y R_z (t - sin t cos t)`` before separation, ``pi R_y R_z/2 + 2 R_y (h - R_z)`` after.
Wetted girth (friction): twice the contour's arc to the wetted point, ``2 t sqrt((R_y^2 +
R_z^2)/2)`` (exact on a circle, the mean radius on an ellipse).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..kernel.layout import S_BC, S_RADIUS, kernel_tuple
from ..kernel.fast import FAST
from .sections import SectionLaw, register_section_law

K_PAYNE = 1.0 - 2.0 / math.pi          # Payne's pile-up slope, Cpu = pi/2 - K beta (seed 6.8)
LEWIS_S = 4.0 * 0.5 / math.pi          # 4 sigma / pi for a wedge's area coefficient sigma = 1/2
HALF_PI = 0.5 * math.pi

# water_entry choices: (pile-up mode, Cm mode).  Pile-up: -1 the seed's implicit Payne Cpu, else
# the constant Cpu.  Cm: 0 Lewis (6.4), 1 Cm = 1.
WATER_ENTRY = {"seed": (-1.0, 0.0), "von_karman": (1.0, 1.0), "wagner": (2.0, 1.0),
               "flat_plate": (HALF_PI, 1.0)}
CIRCLE_BUOYANCY = {"exact": 0.0, "seed": 1.0}


# --- the Lewis conformal map of a wedge (seed 6.4) ---------------------------------------------
@njit(cache=True, fastmath=FAST, inline="always")
def lewis_cm(beta):
    """Added-mass coefficient of the two-parameter Lewis form of a wedge of deadrise beta and its
    derivative, (Cm, dCm/dbeta), seed 6.4 (Lewis 1929; the coefficients as in Journee & Massie):

    ``H0 = b/d = 1/tan(beta)``, area coefficient sigma = 1/2, ``r = (H0 - 1)/(H0 + 1)``,
    ``c1 = 3 + 4 sigma/pi + (1 - 4 sigma/pi) r^2``, ``a3 = (-c1 + 3 + sqrt(9 - 2 c1))/c1``,
    ``a1 = r (1 + a3)``, ``Cm = ((1 + a1)^2 + 3 a3^2)/(1 + a1 + a3)^2``.

    Written without cancellation: with q = 1 - 4 sigma/pi, u = 1 - r^2,
    ``D = sqrt(1 + 2 q u) + 1 - q u``, ``A = q (1 - r)/D`` the common factor (1 + r) divides out,
    ``a3 = A (1 + r)``, ``1 + a1 = (1 + r)(1 + r A)``, so
    ``Cm = ((1 + r A)^2 + 3 A^2) / (1 + A (1 + r))^2``, exact at beta = 90 deg
    (``Cm = s^2 + 3 (1 - s)^2``, s = 4 sigma/pi: 0.8015); Cm -> 1 as beta -> 0.
    ``r = (cos b - sin b)/(cos b + sin b)``, ``dr/dbeta = -2/(cos b + sin b)^2``."""
    cb = math.cos(beta)
    sb = math.sin(beta)
    cs = cb + sb
    r = (cb - sb) / cs
    drdb = -2.0 / (cs * cs)
    q = 1.0 - LEWIS_S
    u = 1.0 - r * r
    sq = math.sqrt(1.0 + 2.0 * q * u)
    D = sq + 1.0 - q * u
    dD = (q / sq - q) * (-2.0 * r)            # dD/dr
    A = q * (1.0 - r) / D
    dA = q * (-D - (1.0 - r) * dD) / (D * D)   # dA/dr
    e = 1.0 + r * A
    N = e * e + 3.0 * A * A
    dN = 2.0 * e * (A + r * dA) + 6.0 * A * dA
    M = 1.0 + A * (1.0 + r)
    dM = dA * (1.0 + r) + A
    cm = N / (M * M)
    return cm, (dN * M - 2.0 * N * dM) / (M * M * M) * drdb


def lewis_cm_reference(beta):
    """Cm of 6.4 by the textbook formulas (numpy, for tests): a1, a3 from H0 and sigma = 1/2."""
    beta = np.asarray(beta, dtype=float)
    H = 1.0 / np.tan(beta)
    r = (H - 1.0) / (H + 1.0)
    c1 = (3.0 + LEWIS_S) + (1.0 - LEWIS_S) * r * r
    a3 = (-c1 + 3.0 + np.sqrt(9.0 - 2.0 * c1)) / c1
    a1 = r * (a3 + 1.0)
    return ((1.0 + a1) ** 2 + 3.0 * a3 ** 2) / (1.0 + a1 + a3) ** 2


# --- the contour point at the piled-up height ---------------------------------------------------
@njit(cache=True, fastmath=FAST, inline="always")
def _beta_of_t(t, eps):
    """Slope angle beta of the contour point t and dbeta/dt, ``tan beta = eps tan t`` (eps = R_z/R_y)."""
    if eps == 1.0:
        return t, 1.0
    c = math.cos(t)
    s = math.sin(t)
    return math.atan2(eps * s, c), eps / (c * c + eps * eps * s * s)


@njit(cache=True, fastmath=FAST, inline="always")
def contour_point(h, Rz, eps, cpu_mode):
    """The contour point where the piled-up water meets the section: (t, beta, Cpu, dbeta/dt, G'),
    G' = dG/dt of ``G(t) = R_z (1 - cos t) - h Cpu(beta(t))`` (so that ``t_dot = h_dot Cpu / G'``).
    With the seed's pile-up (cpu_mode < 0) G = 0 is solved by Newton's method from the small-h
    estimate ``t = sqrt(pi h / R_z)`` (a circle: ``R t^2/2 = h pi/2``), bracketed in [0, pi/2]
    (G is increasing: ``G' = R_z sin t + h K dbeta/dt > 0``; G(0) < 0 < G(pi/2) below separation),
    bisecting when a Newton step leaves the bracket; to |dt| < 1e-13.  With a constant Cpu,
    ``cos t = 1 - h Cpu / R_z``.  Call below separation only (t < pi/2)."""
    if cpu_mode > 0.0:
        t = math.acos(1.0 - h * cpu_mode / Rz)
        beta, db = _beta_of_t(t, eps)
        return t, beta, cpu_mode, db, Rz * math.sin(t)
    lo = 0.0
    hi = HALF_PI
    t = min(math.sqrt(math.pi * h / Rz), HALF_PI)
    beta, db = _beta_of_t(t, eps)
    for _ in range(60):
        cpu = HALF_PI - K_PAYNE * beta
        G = Rz * (1.0 - math.cos(t)) - h * cpu
        dG = Rz * math.sin(t) + h * K_PAYNE * db
        if G > 0.0:
            hi = t
        else:
            lo = t
        tn = t - G / dG
        if not (lo < tn < hi):
            tn = 0.5 * (lo + hi)
        done = abs(tn - t) < 1e-13
        t = tn
        beta, db = _beta_of_t(t, eps)
        if done:
            break
    cpu = HALF_PI - K_PAYNE * beta
    return t, beta, cpu, db, Rz * math.sin(t) + h * K_PAYNE * db


@njit(cache=True, fastmath=FAST, inline="always")
def separation_depth(Rz, cpu_mode):
    """Submergence at which the contour point reaches the maximum breadth (t = 90 deg): R_z with
    the seed's pile-up (Cpu(90 deg) = 1), R_z / Cpu with a constant one."""
    return Rz if cpu_mode < 0.0 else Rz / cpu_mode


@njit(cache=True, fastmath=FAST, inline="always")
def segment_area(h, Ry, Rz):
    """The geometric submerged area of an elliptic section of semi-axes (R_y, R_z) whose bottom is
    h below the water: ``R_y R_z (t - sin t cos t)``, ``cos t = 1 - h/R_z``, pi R_y R_z once
    submerged."""
    if h >= 2.0 * Rz:
        return math.pi * Ry * Rz
    c = 1.0 - h / Rz
    t = math.acos(c)
    return Ry * Rz * (t - math.sin(t) * c)


@njit(cache=True, fastmath=FAST, inline="always")
def _buoyancy_area(mode, h, Ry, Rz, t, separated):
    if mode < 0.5:
        return segment_area(h, Ry, Rz)
    if separated:                                    # seed 6.19
        return HALF_PI * Ry * Rz + 2.0 * Ry * (h - Rz)
    return Ry * Rz * (t - math.sin(t) * math.cos(t))   # seed 6.18 on the piled-up angle


# --- the seed's circular-section law ------------------------------------------------------------
# cdc, abf: cross-flow drag and buoyancy coefficients; cpu_mode, cm_mode: water_entry (above);
# buoyancy: CIRCLE_BUOYANCY
CircleSection = kernel_tuple("CircleSection", ["cdc", "abf", "cpu_mode", "cm_mode", "buoyancy"], __name__)


@njit(cache=True, fastmath=FAST, inline="always")
def circle_section(law, aux, st, i, h, h_dot, phi, phi_dot, rho, g):
    """A circular or elliptic section entering the water (module docstring; seed 6.5-6.19)."""
    Rz = st[S_RADIUS, i]
    if not (h > 0.0 and Rz > 0.0):
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    Ry = st[S_BC, i]
    eps = Rz / Ry
    mean_r = math.sqrt(0.5 * (Ry * Ry + Rz * Rz))
    separated = h >= separation_depth(Rz, law.cpu_mode)
    if separated:        # flow separation at the maximum breadth: m_a frozen
        t = HALF_PI
        b = Ry
        cm = lewis_cm(HALF_PI)[0] if law.cm_mode < 0.5 else 1.0
        madot = 0.0
        cosb = 0.0
    else:
        t, beta, cpu, db, dG = contour_point(h, Rz, eps, law.cpu_mode)
        st_ = math.sin(t)
        ct = math.cos(t)
        b = Ry * st_
        tdot = h_dot * cpu / dG
        if law.cm_mode < 0.5:
            cm, dcm = lewis_cm(beta)
        else:
            cm, dcm = 1.0, 0.0
        # m_a_dot = Cm pi rho b b_dot + dCm/dt pi/2 rho b^2, b_dot = R_y cos t t_dot (seed 6.10)
        madot = math.pi * rho * Ry * Ry * st_ * tdot * (cm * ct + 0.5 * dcm * db * st_)
        cosb = math.cos(beta)
    ma = cm * 0.5 * math.pi * rho * b * b
    kcfd = law.cdc * cosb * rho * b
    fb = law.abf * rho * g * _buoyancy_area(law.buoyancy, h, Ry, Rz, t, separated)
    girth = 2.0 * t * mean_r
    return True, ma, madot, kcfd, fb, girth, 0.0, 0.0


def _water_entry_modes(options):
    return WATER_ENTRY[options.water_entry]


def _pack_circle(options, stations, st):
    """The section's semi-axes into the station rows: R_z (the radius) and R_y (the half-breadth)."""
    st[S_RADIUS] = stations["radius"]
    cpu_mode, cm_mode = _water_entry_modes(options)
    return (CircleSection(float(options.cdc), float(options.abf), cpu_mode, cm_mode,
                          CIRCLE_BUOYANCY[options.circle_buoyancy]), np.zeros(1))


CIRCLE = register_section_law(SectionLaw(
    "circle", CircleSection, circle_section, _pack_circle,
    "circular or elliptic fuselage section after Wagner with the seed's implicit pile-up and the Lewis Cm "
    "(seed 6.5-6.19), or von Karman's / Wagner's limits (option water_entry)", bodies=("fuselage",)))


# --- Korobkin (2004), seed appendix C -------------------------------------------------------------
KorobkinSection = kernel_tuple("KorobkinSection", ["cdc", "abf", "buoyancy"], __name__)


@njit(cache=True, fastmath=FAST, inline="always")
def korobkin_added_mass(alpha, R, rho):
    """Korobkin's (2004) added mass of a circle entering the water to the half-angle alpha (seed
    C.1) and its h-derivative: (m_a, dm_a/dh), h = R (1 - cos alpha), k = 1 - alpha/pi.
    ``dm_a/dalpha = rho R^2 ((pi/3) sin cos (1/k^2 + 2) + sin^2/(3 k^3) - 2 sin^2)``, divided by
    ``dh/dalpha = R sin alpha`` in closed form (finite at alpha = 0: pi rho R, von Karman's)."""
    k = 1.0 - alpha / math.pi
    s = math.sin(alpha)
    c = math.cos(alpha)
    gk = 1.0 / (k * k) + 2.0
    ma = rho * R * R * (math.pi * s * s * gk / 6.0 - alpha + s * c)
    dmdh = rho * R * (math.pi / 3.0 * c * gk + s / (3.0 * k * k * k) - 2.0 * s)
    return ma, dmdh


@njit(cache=True, fastmath=FAST, inline="always")
def korobkin_section(law, aux, st, i, h, h_dot, phi, phi_dot, rho, g):
    """A circle of radius R entering the water, Korobkin's added mass (module docstring)."""
    R = st[S_RADIUS, i]
    if not (h > 0.0 and R > 0.0):
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    separated = h >= R
    if separated:
        alpha = HALF_PI
        ma = korobkin_added_mass(HALF_PI, R, rho)[0]
        madot = 0.0
    else:
        alpha = math.acos(1.0 - h / R)
        ma, dmdh = korobkin_added_mass(alpha, R, rho)
        madot = dmdh * h_dot
    b = R * math.sin(alpha)
    kcfd = law.cdc * math.cos(alpha) * rho * b
    fb = law.abf * rho * g * _buoyancy_area(law.buoyancy, h, R, R, alpha, separated)
    return True, ma, madot, kcfd, fb, 2.0 * alpha * R, 0.0, 0.0


def _pack_korobkin(options, stations, st):
    r = stations["radius"]
    hb = stations["half_beam"]
    bad = np.flatnonzero(np.abs(r - hb) > 1e-9 * np.maximum(r, 1e-300))
    if bad.size:
        from ..checks import DefinitionError
        raise DefinitionError(f"geometry.section_law = 'korobkin': must be used with circular sections (Korobkin's "
                              f"added mass is a circle's); the stations have half_breadth != radius at "
                              f"x = {float(stations['x'][bad[0]]):.4g} m: use section_law = 'circle'")
    st[S_RADIUS] = r
    return KorobkinSection(float(options.cdc), float(options.abf), CIRCLE_BUOYANCY[options.circle_buoyancy]), np.zeros(1)


KOROBKIN = register_section_law(SectionLaw(
    "korobkin", KorobkinSection, korobkin_section, _pack_korobkin,
    "circle after Korobkin (2004), seed appendix C.1-C.5", bodies=("fuselage",)))
