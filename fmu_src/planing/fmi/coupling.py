"""The water-aircraft interface when the water's added mass rivals the aircraft's.

The fuselage FMU (prescribed mode) gives, for the motion it is fed, the water's generalised forces
on the body split as ``Q_w = Q_rest - A q_ddot`` (q = [x_G forward, z_G down, theta bow-up] at the
CG; A the hydrodynamic added-mass matrix, Q_rest the forces without the added-mass acceleration
term).  The aircraft side (mass matrix M, other forces Q_other: gravity, aerodynamics, thrust) then
moves by ``M q_ddot = Q_other + Q_w``.

- ``explicit``: the aircraft applies the fuselage's total Q_w, computed with the accelerations of the
  previous exchange.  Then ``q_ddot_{n+1} = M^-1 (Q_other + Q_rest - A q_ddot_n)``: the added mass
  enters with a lag, and the exchange amplifies by the eigenvalues of ``M^-1 A``; once the added mass
  exceeds the aircraft's it oscillates with a growing amplitude (divergence).
- ``added_mass``: the aircraft solves the interface equation ``(M + A) q_ddot = Q_other + Q_rest`` and
  applies ``Q_w = Q_rest - A q_ddot`` (the added mass put on the aircraft's side): only Q_rest, which
  depends on the motion's position and velocity, lags, and the exchange is stable for any A / M.

:func:`interface_solve` is the one implementation, used by every aircraft-side FMU.
"""
from __future__ import annotations

import numpy as np

COUPLINGS = ("added_mass", "explicit")
# the interface's generalised coordinates, by position: x forward, z down, theta bow-up
X, Z, THETA = 0, 1, 2
# the interface variables the fuselage FMU outputs and an aircraft-side FMU takes (names, units)
INTERFACE = [("F_x", "N"), ("F_z", "N"), ("M_y", "N.m"), ("F_x_rest", "N"), ("F_z_rest", "N"), ("M_y_rest", "N.m"),
             ("A_xx", "kg"), ("A_xz", "kg"), ("A_xt", "kg.m"), ("A_zz", "kg"), ("A_zt", "kg.m"), ("A_tt", "kg.m2")]


def added_mass_matrix(v: dict) -> np.ndarray:
    """The symmetric 3 x 3 added-mass matrix (x, z down, theta) from the interface values."""
    return np.array([[v["A_xx"], v["A_xz"], v["A_xt"]],
                     [v["A_xz"], v["A_zz"], v["A_zt"]],
                     [v["A_xt"], v["A_zt"], v["A_tt"]]])


def generalised(Fx: float, Fz_up: float, My: float) -> np.ndarray:
    """Earth-frame loads (F_x forward +, F_z up +, M_y bow-up +) as generalised forces on (x, z down, theta)."""
    return np.array([Fx, -Fz_up, My])


def interface_problem(M: np.ndarray, v: dict, free=(True, True, True)) -> str:
    """Why the interface values ``v`` cannot be solved with the mass matrix M ('' when they can):
    non-finite values, or an added-mass matrix that takes inertia away.  A water's added mass is
    positive semi-definite (its kinetic energy cannot be negative), so M + A of a real coupling has
    no eigenvalue below M's smallest; one below half of it (a singular or indefinite M + A, which
    would give unbounded accelerations) is refused."""
    vals = np.array([float(v[name]) for name, _ in INTERFACE])
    if not np.all(np.isfinite(vals)):
        return "the interface inputs are not all finite"
    f = np.flatnonzero(free)
    if f.size == 0:
        return ""
    A = added_mass_matrix(v)
    sym = 0.5 * ((M + A) + (M + A).T)[np.ix_(f, f)]
    lowest = float(np.linalg.eigvalsh(sym)[0])
    floor = 0.5 * float(np.linalg.eigvalsh(M[np.ix_(f, f)])[0])
    if not lowest >= floor:
        return (f"the interface's added-mass matrix makes M + A singular or indefinite (its smallest eigenvalue "
                f"{lowest:.6g} against the body's {2 * floor:.6g}): an added mass cannot take inertia away")
    return ""


def interface_solve(M: np.ndarray, Q_other: np.ndarray, v: dict, coupling: str,
                    free=(True, True, True)) -> tuple[np.ndarray, np.ndarray]:
    """(q_ddot, Q_water): the aircraft's accelerations and the water's generalised force it applies,
    given its mass matrix M, its other forces and the fuselage's interface values ``v`` (names of
    :data:`INTERFACE`).  ``free``: which of (x, z, theta) move (a held one, the pitch of an attitude
    hold, has q_ddot = 0: its row leaves the system, its load is reacted by the hold)."""
    f = np.flatnonzero(free)
    qdd = np.zeros(3)
    if coupling == "explicit":
        Qw = generalised(v["F_x"], v["F_z"], v["M_y"])
        qdd[f] = np.linalg.solve(M[np.ix_(f, f)], (Q_other + Qw)[f])
        return qdd, Qw
    A = added_mass_matrix(v)
    Qr = generalised(v["F_x_rest"], v["F_z_rest"], v["M_y_rest"])
    qdd[f] = np.linalg.solve((M + A)[np.ix_(f, f)], (Q_other + Qr)[f])
    return qdd, Qr - A @ qdd
