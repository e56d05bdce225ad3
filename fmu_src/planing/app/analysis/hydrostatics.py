"""The hydrostatic floating attitude of a fuselage (elliptic or circular sections): the sinkage and
trim at which the buoyancy carries a given weight with no moment about the CG.

An independent path to the strip kernel's buoyancy (``planing.core.hydro.circle``, seed 6.18-6.19):
plain numpy on a fine grid of the body's station table, no compiled code.  A section cut normal to
the body axis at x' (forward of the CG) is wetted to the depth h along z' (seed 3.21)::

    h = z'_k + (zG - x' sin theta) / cos theta,      z'_k the keel below the CG line,

and its submerged part is the segment of the ellipse (half-breadth R_y, vertical semi-axis R_z)
below the chord ``R_z (1 - cos t) = h``: ``A = R_y R_z (t - sin t cos t)``, its centroid
``4 R_z sin^3 t / (3 (2 t - sin 2 t))`` below the centre.  The slices' areas integrate to the
submerged volume exactly (Cavalieri: the waterline is a chord of each normal section), so the
buoyancy is ``rho g int A dx'``.  Its moment about the CG (bow-up +) takes the slice centroid's
earth-horizontal position ``x' cos theta + z'_c sin theta`` (``lever = "exact"``), or
``x' cos theta`` as the strip kernel does (``lever = "strip"``, the seed's int f_b x' cos: the
vertical offset of each slice's centroid is not a lever there).  Their difference is the
``z'_c sin theta`` term, small for a planing hull, not for a fuselage floating nose-up.

``from_x`` starts the wetted body where the kernel's strips start (``Hull.strips_from``, the tail
separation level: a separated tail cone carries no strips, so no buoyancy); 0 the whole body.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from ...core.checks import DefinitionError

LEVERS = ("strip", "exact")


def segment(h, Ry, Rz):
    """Area of the ellipse segment wetted to the depth h from its lowest point, and the distance of
    its centroid below the ellipse's centre (arrays; h clipped to [0, 2 R_z])."""
    h = np.clip(h, 0.0, 2.0 * Rz)
    with np.errstate(divide="ignore", invalid="ignore"):
        c = np.where(Rz > 0, 1.0 - h / np.where(Rz > 0, Rz, 1.0), 1.0)
    t = np.arccos(np.clip(c, -1.0, 1.0))
    area = Ry * Rz * (t - np.sin(t) * np.cos(t))
    two = 2.0 * t - np.sin(2.0 * t)
    with np.errstate(divide="ignore", invalid="ignore"):
        below = np.where(two > 1e-12, 4.0 * Rz * np.sin(t) ** 3 / (3.0 * np.where(two > 1e-12, two, 1.0)), Rz)
    return area, below


@dataclass(frozen=True)
class Floating:
    """A floating attitude: the CG's depth zG (m, + down; the CG is -zG above the water), the trim
    theta (rad, bow-up +), the submerged volume (m^3) and the residuals (N, N m) of the weight and
    moment balance."""
    zG: float
    theta: float
    volume: float
    force_residual: float
    moment_residual: float


class BodyHydrostatics:
    """The buoyancy and its moment of a fuselage Hull at (zG, theta), on ``n`` slices."""

    def __init__(self, hull, *, n: int = 4001, from_x: float | None = None, lever: str = "strip"):
        if hull.radius_table is None:
            raise DefinitionError(f"{hull.name}: the hydrostatics of this module are a fuselage's (elliptic "
                                  "sections); a wedge hull's running attitude is planing.app.analysis.calm's")
        if lever not in LEVERS:
            raise DefinitionError(f"lever = {lever!r}: must be one of {list(LEVERS)}")
        self.from_x = hull.strips_from if from_x is None else float(from_x)
        stn = replace(hull, strips_from=self.from_x).stations(int(n))    # (the kernel's sampling, finer)
        self.w = stn["weight"]
        self.xp = stn["x_prime"]                                 # forward of the CG
        self.zk = stn["keel_depth"]                              # keel below the CG line
        self.Rz = stn["radius"]
        self.Ry = stn["half_beam"]
        self.lever = lever
        self.rho_g = hull.water.density * hull.water.gravity
        self.hull = hull

    def loads(self, zG: float, theta: float):
        """(buoyancy up N, its moment about the CG bow-up N m, submerged volume m^3)."""
        c, s = math.cos(theta), math.sin(theta)
        h = self.zk + (zG - self.xp * s) / c
        area, below = segment(h, self.Ry, self.Rz)
        zc = self.zk - self.Rz + below                           # slice centroid below the CG line
        lever = self.xp * c + (zc * s if self.lever == "exact" else 0.0)
        vol = float(np.sum(self.w * area))
        return self.rho_g * vol, self.rho_g * float(np.sum(self.w * area * lever)), vol

    def floating(self, mass: float) -> Floating:
        """The stable attitude at which the buoyancy carries ``mass`` (kg, at the CG) with no moment
        about the CG (the moment falling through 0 as the bow rises: restoring), within 45 deg trim;
        refused when the body cannot carry it."""
        W = mass * self.hull.water.gravity
        Vmax = self.loads(100.0 * self.hull.length, 0.0)[2]
        if not 0.0 < mass < self.hull.water.density * Vmax:
            raise DefinitionError(f"mass = {mass!r} kg: the body floats between 0 and "
                                  f"{self.hull.water.density * Vmax:.6g} kg (its whole volume {Vmax:.6g} m3)")
        zlo, zhi = -float(np.max(np.abs(self.xp))) - 2.0 * float(self.Rz.max()) - float(np.max(np.abs(self.zk))), 0.0
        zhi = -zlo

        def sinkage(th):         # the CG depth at which the buoyancy carries the weight at this trim (monotone)
            return brentq(lambda z: self.loads(z, th)[0] - W, zlo / math.cos(th), zhi / math.cos(th), xtol=1e-13)

        def moment(th):
            return self.loads(sinkage(th), th)[1]

        lim = math.radians(45.0)
        grid = np.linspace(-lim, lim, 19)
        ms = [moment(th) for th in grid]
        k = next((i for i in range(len(grid) - 1) if ms[i] >= 0.0 > ms[i + 1]), None)   # a restoring root (stable)
        if k is None:
            raise DefinitionError(f"{self.hull.name}: no floating attitude within +-45 deg trim at {mass:g} kg")
        th = grid[k] if ms[k] == 0.0 else brentq(moment, grid[k], grid[k + 1], xtol=1e-13)
        zG = sinkage(th)
        F, M, vol = self.loads(zG, th)
        return Floating(zG, th, vol, F - W, M)
