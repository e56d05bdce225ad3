"""Savitsky (1964): the equations are solved as written and the equilibrium closes.

The paper's own worked example (100,000 lb, b = 20 ft, beta = 10 deg, 60 knots) is run with its
inputs; its printed answers are not available here, so the test checks what can be derived by
hand: C_v, C_Lbeta, the inversions of seed eqs. 2.2-2.3, and the force and moment balance."""
import math

import pytest

from planing.app.analysis.savitsky import cl0_from_clbeta, forces, lambda_from_cl0, savitsky
from planing.core.dynamics.model import Model
from planing.core.sea import WaveComponents
from planing.core.simulate import running_attitude

LB, FT, KN = 0.45359237, 0.3048, 1852 / 3600
EXAMPLE = dict(mass=100000 * LB, beam=20 * FT, beta_deg=10.0, lcg=29 * FT, vcg=1.9 * FT, speed=60 * KN,
               rho=1.9905 * 515.379, nu=1.2817e-5 * FT ** 2, g=9.80665)


def test_worked_example_inputs_by_hand():
    r = savitsky(**EXAMPLE)
    v = 60 * KN
    assert r.cv == pytest.approx(v / math.sqrt(9.80665 * 20 * FT), rel=1e-12)
    assert r.cv == pytest.approx(3.99, abs=0.01)
    assert r.clbeta == pytest.approx(100000 * LB * 9.80665 / (0.5 * EXAMPLE["rho"] * v ** 2 * (20 * FT) ** 2), rel=1e-12)
    # the inversions satisfy the equations they invert
    assert r.cl0 - 0.0065 * 10 * r.cl0 ** 0.6 == pytest.approx(r.clbeta, rel=1e-10)
    tau = r.trim_deg
    assert tau ** 1.1 * (0.012 * r.lam ** 0.5 + 0.0055 * r.lam ** 2.5 / r.cv ** 2) == pytest.approx(r.cl0, rel=1e-10)


@pytest.mark.parametrize("eps_deg,f", [(None, 0.0), (4.0, 0.5 * FT)])
def test_equilibrium_closes(eps_deg, f):
    r = savitsky(**EXAMPLE, eps_deg=eps_deg, f=f)
    s = forces(r.trim_deg, **EXAMPLE, eps_deg=eps_deg, f=f)
    W = EXAMPLE["mass"] * 9.80665
    tau, eps = s["tau"], s["eps"]
    vertical = s["N"] * math.cos(tau) + s["T"] * math.sin(tau + eps) - s["df"] * math.sin(tau) - W
    horizontal = s["T"] * math.cos(tau + eps) - s["N"] * math.sin(tau) - s["df"] * math.cos(tau)
    assert abs(vertical) < 1e-9 * W and abs(horizontal) < 1e-9 * W
    assert abs(s["moment"]) < 1e-8 * W * EXAMPLE["beam"]
    if eps_deg is None:   # towed: R = Delta tan(tau) + D_f / cos(tau)
        assert r.resistance == pytest.approx(W * math.tan(tau) + s["df"] / math.cos(tau), rel=1e-10)


def test_inversions():
    assert cl0_from_clbeta(0.05, 0.0) == pytest.approx(0.05)
    lam = lambda_from_cl0(0.06, 4.0, 3.0)
    assert 4.0 ** 1.1 * (0.012 * lam ** 0.5 + 0.0055 * lam ** 2.5 / 9.0) == pytest.approx(0.06)


def test_trim_rises_as_the_cg_moves_aft():
    kw = dict(EXAMPLE)
    trims = []
    for lcg in (8.0, 7.0, 6.0):
        kw["lcg"] = lcg
        trims.append(savitsky(**kw).trim_deg)
    assert trims[0] < trims[1] < trims[2]


@pytest.mark.parametrize("name", ["FridsmaB", "FridsmaM"])
def test_strip_theory_and_savitsky_agree_on_running_trim(name):
    """Two independent calm-water methods on the same towed hull at V/sqrt(L) = 6."""
    from planing.core.geometry import load_hull
    h = load_hull(name)
    att = running_attitude(Model(h, 80, h.design_speed, WaveComponents.calm()))
    sv = savitsky(mass=h.mass, beam=h.beam, beta_deg=math.degrees(h.beta_table[0]), lcg=h.lcg, vcg=h.vcg,
                  speed=h.design_speed, rho=h.water.density, nu=h.water.kinematic_viscosity)
    assert sv.valid
    assert math.degrees(att.theta) == pytest.approx(sv.trim_deg, abs=0.7)
    assert att.resistance == pytest.approx(sv.resistance, rel=0.25)
