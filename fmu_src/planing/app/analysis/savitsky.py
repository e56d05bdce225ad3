"""Savitsky's (1964) planing-hull method for the calm-water running attitude of a prismatic hull.

D. Savitsky, "Hydrodynamic Design of Planing Hulls", Marine Technology 1(1), 1964, pp. 71-95
(seed eqs. 2.1-2.4).  For a trial trim tau (deg):

1. lift coefficient of the deadrise surface from the weight: ``C_Lbeta = Delta/(0.5 rho V^2 B^2)``;
2. flat-plate lift coefficient from ``C_Lbeta = C_L0 - 0.0065 beta C_L0^0.6`` (beta in deg, 2.2);
3. mean wetted length/beam lambda from ``C_L0 = tau^1.1 (0.012 lambda^0.5 + 0.0055 lambda^2.5/C_v^2)`` (2.3);
4. centre of pressure forward of the transom ``l_p = lambda B (0.75 - 1/(5.21 C_v^2/lambda^2 + 2.39))`` (2.4);
5. mean bottom velocity ``V_m = V sqrt(1 - (0.012 lambda^0.5 tau^1.1 - 0.0065 beta (0.012 lambda^0.5 tau^1.1)^0.6)/(lambda cos tau))``;
6. friction ``D_f = 0.5 rho V_m^2 C_F lambda B^2/cos(beta)``, C_F from the ITTC-57 line on
   ``Rn = V_m lambda B / nu`` (Savitsky used Schoenherr; ITTC-57 is what the strip model uses, so
   the two methods differ only in the lift/trim model, not in the friction line);
7. equilibrium of the bottom normal force N (normal to the keel at l_p), the friction D_f (along
   the keel, a = VCG - (B/4) tan(beta) below the CG) and the thrust or tow T (at epsilon to the
   keel, f below the CG), derived here: vertical ``N cos(tau) + T sin(tau+eps) - D_f sin(tau) = Delta``,
   horizontal ``T cos(tau+eps) = N sin(tau) + D_f cos(tau)``, so
   ``N = (Delta cos(tau+eps) - D_f sin(eps))/cos(eps)``, and moment about the CG (bow-up +)
   ``N (l_p - LCG) - D_f a + T f = 0``, solved for tau.  The default is Fridsma's towed
   condition: a horizontal tow through the CG (tau + eps = 0, f = 0).
Then the resistance (the horizontal force) ``R = T cos(tau+eps)`` (= Delta tan(tau) + D_f/cos(tau)
for the towed case) and the keel wetted length
``L_k = lambda B + B tan(beta)/(2 pi tan(tau))`` (chine-keel wetted-length difference, Savitsky
eq. 12 of the 1964 paper); the CG lies ``zG = L_k sin(tau) - LCG sin(tau) - VCG cos(tau)``
below the calm-water plane.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from scipy import optimize

from ...core.hydro.laws import ittc57_friction


@dataclass
class SavitskyResult:
    trim_deg: float
    lam: float              # mean wetted length / beam
    cl0: float
    clbeta: float
    lp: float               # centre of pressure forward of the transom (m)
    friction: float         # D_f (N)
    resistance: float       # R (N)
    keel_wetted_length: float
    chine_wetted_length: float
    zG: float               # CG below the calm-water plane (m, z down)
    cv: float
    valid: bool             # within Savitsky's stated range (1 <= lambda <= 4, C_v 0.6..13, tau 2..15)
    note: str


def cl0_from_clbeta(clbeta: float, beta_deg: float) -> float:
    """Invert seed eq. 2.2 for C_L0 (monotonic for the usual range)."""
    f = lambda c: c - 0.0065 * beta_deg * c ** 0.6 - clbeta  # noqa: E731
    return optimize.brentq(f, clbeta, 10.0 * clbeta + 1.0)


def lambda_from_cl0(cl0: float, tau_deg: float, cv: float) -> float:
    """Invert seed eq. 2.3 for the mean wetted length-beam ratio lambda."""
    f = lambda lam: tau_deg ** 1.1 * (0.012 * lam ** 0.5 + 0.0055 * lam ** 2.5 / cv ** 2) - cl0  # noqa: E731
    return optimize.brentq(f, 1e-6, 200.0)


def _state(tau_deg, *, mass, beam, beta_deg, speed, rho, nu, g):
    delta = mass * g
    cv = speed / math.sqrt(g * beam)
    clb = delta / (0.5 * rho * speed ** 2 * beam ** 2)
    cl0 = cl0_from_clbeta(clb, beta_deg)
    lam = lambda_from_cl0(cl0, tau_deg, cv)
    lp = lam * beam * (0.75 - 1.0 / (5.21 * cv ** 2 / lam ** 2 + 2.39))
    tau = math.radians(tau_deg)
    c0 = 0.012 * lam ** 0.5 * tau_deg ** 1.1
    vm = speed * math.sqrt(max(1.0 - (c0 - 0.0065 * beta_deg * c0 ** 0.6) / (lam * math.cos(tau)), 0.0))
    cf = ittc57_friction(vm * lam * beam / nu)
    df = 0.5 * rho * vm ** 2 * cf * lam * beam ** 2 / math.cos(math.radians(beta_deg))
    return dict(cv=cv, clb=clb, cl0=cl0, lam=lam, lp=lp, df=df, delta=delta)


def forces(tau_deg, *, mass, beam, beta_deg, lcg, vcg, speed, rho, nu, g=9.80665, eps_deg=None, f=0.0):
    """N, T, D_f and the moment residual at a trial trim (eps None: horizontal tow, tau + eps = 0)."""
    s = _state(tau_deg, mass=mass, beam=beam, beta_deg=beta_deg, speed=speed, rho=rho, nu=nu, g=g)
    tau = math.radians(tau_deg)
    eps = -tau if eps_deg is None else math.radians(eps_deg)
    a = vcg - 0.25 * beam * math.tan(math.radians(beta_deg))
    N = (s["delta"] * math.cos(tau + eps) - s["df"] * math.sin(eps)) / math.cos(eps)
    T = (N * math.sin(tau) + s["df"] * math.cos(tau)) / math.cos(tau + eps)
    s.update(N=N, T=T, a=a, tau=tau, eps=eps, moment=N * (s["lp"] - lcg) - s["df"] * a + T * f)
    return s


def savitsky(*, mass: float, beam: float, beta_deg: float, lcg: float, vcg: float, speed: float,
             rho: float, nu: float, g: float = 9.80665, eps_deg: float | None = None, f: float = 0.0) -> SavitskyResult:
    """Equilibrium trim, resistance and attitude by Savitsky (1964) for a prismatic hull, towed
    horizontally through the CG (default) or with a thrust line at eps_deg to the keel, f below the CG."""
    kw = dict(mass=mass, beam=beam, beta_deg=beta_deg, lcg=lcg, vcg=vcg, speed=speed, rho=rho, nu=nu, g=g,
              eps_deg=eps_deg, f=f)

    def moment(tau_deg):
        return forces(tau_deg, **kw)["moment"]

    taus = [0.5 + 0.25 * i for i in range(80)]
    vals = [moment(t) for t in taus]
    root = None
    for t0, t1, v0, v1 in zip(taus, taus[1:], vals, vals[1:]):
        if v0 * v1 <= 0:
            root = optimize.brentq(moment, t0, t1, xtol=1e-10)
            break
    if root is None:
        raise ValueError(f"Savitsky: no trim in [0.5, 20] deg balances the moment (speed {speed} m/s, LCG {lcg} m)")
    s = forces(root, **kw)
    tau = s["tau"]
    lk = s["lam"] * beam + beam * math.tan(math.radians(beta_deg)) / (2 * math.pi * math.tan(tau))
    lc = 2 * s["lam"] * beam - lk
    R = s["T"] * math.cos(tau + s["eps"])
    zG = lk * math.sin(tau) - lcg * math.sin(tau) - vcg * math.cos(tau)
    notes = []
    if not 1.0 <= s["lam"] <= 4.0:
        notes.append(f"lambda = {s['lam']:.2f} outside [1, 4]")
    if not 0.60 <= s["cv"] <= 13.0:
        notes.append(f"C_v = {s['cv']:.2f} outside [0.6, 13]")
    if not 2.0 <= root <= 15.0:
        notes.append(f"trim = {root:.2f} deg outside [2, 15]")
    if lc <= 0:
        notes.append("chines dry (L_c <= 0): the wetted-chine form of the method does not apply")
    return SavitskyResult(root, s["lam"], s["cl0"], s["clb"], s["lp"], s["df"], R, lk, lc, zG, s["cv"],
                          not notes, "; ".join(notes))
