"""Stage 2 of the strip kernel: section laws, registered by name.

A section law turns a station's submergence and normal velocity into its 2D quantities:
the added mass per length ``m_a``, its rate ``m_a_dot``, the cross-flow drag, the buoyancy
and the wetted girth.  Every law has the same compiled signature::

    impl(law, st, i, h, h_dot, V, rho, g) -> (wet, m_a, m_a_dot, f_cfd, f_b, girth)

``law`` is the law's parameters as a namedtuple of its own class; the numba type of that class
selects the implementation when the kernel is compiled (:func:`section_state` is an overload
dispatched on it), so a law is inlined into the kernel with no run-time switch, and a new law
slots in by registering it: the kernel, the integrators and the FMUs are not touched.

A :class:`SectionLaw` also says how to pack itself: ``pack(options, stations, st)`` fills the
station rows it reads (for the wedge: Cm and Cpu of each station's deadrise) and returns the
parameters.  A body file names its law (``[geometry] section_law``; default ``wedge``).
"""
from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass
from typing import Callable

import numpy as np
from numba import njit
from numba.extending import overload

from ..checks import require
from ..dynamics.layout import S_A, S_BC, S_CM, S_COSB, S_CPU, S_SINB, S_TANB
from .fast import FAST
from .laws import CM_LAWS, added_mass_coefficient, pile_up_factor


@dataclass(frozen=True)
class SectionLaw:
    name: str
    params: type                 # a namedtuple class, unique to the law
    impl: Callable               # compiled: (law, st, i, h, h_dot, V, rho, g) -> 6 floats/flags
    pack: Callable               # (options, stations, st) -> params instance; fills the rows it reads
    description: str = ""


SECTION_LAWS: dict[str, SectionLaw] = {}
_IMPLEMENTATIONS: dict[type, Callable] = {}


def register_section_law(law: SectionLaw) -> SectionLaw:
    """Make a section law selectable by name (a body file's ``section_law``)."""
    taken = [n for n, other in SECTION_LAWS.items() if other.params is law.params and n != law.name]
    require(not taken, f"section law {law.name!r} parameters", law.params.__name__,
            f"a namedtuple class of its own (already used by {taken})")
    SECTION_LAWS[law.name] = law
    _IMPLEMENTATIONS[law.params] = law.impl
    return law


def section_law(name: str) -> SectionLaw:
    require(name in SECTION_LAWS, "geometry.section_law", name, f"one of {sorted(SECTION_LAWS)}")
    return SECTION_LAWS[name]


def section_state(law, st, i, h, h_dot, V, rho, g):  # pragma: no cover - replaced in compiled code
    """The registered law's quantities at station i; compiled callers dispatch on law's type."""
    return _IMPLEMENTATIONS[type(law)](law, st, i, h, h_dot, V, rho, g)


@overload(section_state, jit_options={"cache": True, "fastmath": FAST}, inline="always")
def _section_state(law, st, i, h, h_dot, V, rho, g):
    impl = _IMPLEMENTATIONS.get(getattr(law, "instance_class", None))
    if impl is None:
        return None

    def dispatch(law, st, i, h, h_dot, V, rho, g):
        return impl(law, st, i, h, h_dot, V, rho, g)
    return dispatch


# --- the wedge (Zarnick 1978 after Wagner and von Karman) ----------------------------------------
WedgeSection = namedtuple("WedgeSection", ["cdc", "abf"])


@njit(cache=True, fastmath=FAST, inline="always")
def wedge_section(law, st, i, h, h_dot, V, rho, g):
    """A wedge of deadrise beta entering the water, three zones along the hull (seed B.7, B.8,
    B.16, B.17, B.19; MODEL-NOTES 5):

    A dry keel (h <= 0): nothing.  B wet keel, dry chine (h Cpu < a, a the chine height):
    ``b = Cpu h / tan(beta)``, ``m_a = Cm pi/2 rho b^2``, ``m_a_dot = Cm pi rho b (Cpu/tan beta) h_dot``.
    C wet chine: b frozen at the chine half-beam, m_a_dot = 0.
    Cross-flow drag ``C_Dc cos(beta) rho b V|V|`` (seed 3.31 with V|V| so that it opposes the
    relative motion); buoyancy ``a_bf rho g A_sub`` with the geometric submerged area
    (``h^2/tan`` below the chine, ``a (2h - a)/tan`` above: switched on h vs a, continuous; the
    seed's B.17 switches on h Cpu); wetted girth ``2 b tan(beta)/sin(beta)``.
    """
    if not (h > 0.0 and st[S_BC, i] > 0.0):
        return False, 0.0, 0.0, 0.0, 0.0, 0.0
    cpu = st[S_CPU, i]
    a = st[S_A, i]
    tb = st[S_TANB, i]
    hc = h * cpu
    if hc < a:                       # zone B: wet keel, dry chine
        b = hc / tb
        madot = st[S_CM, i] * math.pi * rho * b * (cpu / tb) * h_dot
    else:                            # zone C: wet chine, m_a frozen at the chine value
        b = a / tb
        madot = 0.0
    ma = st[S_CM, i] * 0.5 * math.pi * rho * b * b
    fcfd = law.cdc * st[S_COSB, i] * rho * b * V * abs(V)
    if h <= a:
        asub = h * h / tb
    else:
        asub = a * (2.0 * h - a) / tb
    fb = law.abf * rho * g * asub
    girth = 2.0 * b * tb / st[S_SINB, i]
    return True, ma, madot, fcfd, fb, girth


def _pack_wedge(options, stations, st):
    """Cm (the options' law, seed 3.14-3.16) and Payne's Cpu (3.17) at each station's deadrise."""
    law = CM_LAWS[options.cm_law]
    beta = stations["beta"]
    st[S_TANB] = np.tan(beta)
    st[S_COSB] = np.cos(beta)
    st[S_SINB] = np.sin(beta)
    st[S_A] = stations["half_beam"] * np.tan(beta)
    st[S_CM] = [added_mass_coefficient(b, law, options.k_ar) for b in beta]
    st[S_CPU] = [pile_up_factor(b) for b in beta]
    return WedgeSection(float(options.cdc), float(options.abf))


WEDGE = register_section_law(SectionLaw(
    "wedge", WedgeSection, wedge_section, _pack_wedge,
    "Wagner/von Karman wedge with Payne's pile-up, the options' Cm law, cross-flow drag and buoyancy "
    "(Zarnick 1978; seed 3.10-3.33)"))
