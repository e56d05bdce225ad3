"""The hull FMU slave: ONE class for every hull; each hull's FMU is a two-line subclass naming
its TOML file (written by planing.fmi.build).  A thin adapter: the stepping, outputs and state
are the body base's (:mod:`planing.fmi.body`), the physics the core's."""
from __future__ import annotations

import math
from dataclasses import replace

from ..core.checks import DefinitionError
from ..core.constants import PITCH_LIMIT
from ..core.kernel.layout import DOF_SETS
from ..core.dynamics.model import Model
from ..core.geometry import load_hull
from ..core.options import MODEL_OPTIONS, ModelOptions
from ..core.sea import WaveComponents
from ..core.simulate import running_attitude
from .body import BodySlave


class HullSlave(BodySlave):
    """Strip-theory planing hull, heave and pitch, optionally roll (FMI 2.0 co-simulation)."""

    hull_file = "hull.toml"          # resource file, set by each hull's subclass

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.hull = load_hull(self.res / self.hull_file)
        h = self.hull
        self.description = f"Planing hull {h.name}: {h.description}"
        # parameters (defaults from the hull file and the options table)
        self.speed = float(h.design_speed or 5.0)
        self.rho = h.water.density
        self.nu = h.water.kinematic_viscosity
        self.start_at_equilibrium = True
        self.zG0 = 0.0
        self.theta0 = math.radians(4.0)
        self.motion[self.i_speed] = self.speed
        P = self.param
        P("real", "speed", "speed", unit="m/s", lo=0.0, description="forward speed (towed)")
        self.declare_options()
        P("real", "rho", "rho", unit="kg/m3", lo=0.0, lo_open=True, description="water density")
        P("real", "nu", "nu", unit="m2/s", lo=0.0, lo_open=True, description="water kinematic viscosity")
        P("boolean", "start_at_equilibrium", "start_at_equilibrium",
          description="start from the calm-water running attitude (else zG0, theta0)")
        P("real", "zG0", "zG0", unit="m", description="initial CG position (z down)")
        P("real", "theta0", "theta0", unit="rad", lo=-PITCH_LIMIT, hi=PITCH_LIMIT, description="initial trim")
        self.declare_inputs()
        self.declare_outputs(h.length, h.water.gravity)

    def make_model(self) -> Model:
        if self.mode == "free" and not self.speed > 0:
            raise DefinitionError(f"speed = {self.speed!r}: must be > 0 m/s in free mode")
        hull = replace(self.hull, water=replace(self.hull.water, density=self.rho, kinematic_viscosity=self.nu))
        opts = ModelOptions(**{o.name: getattr(self, o.fmu_name) for o in MODEL_OPTIONS})
        speed = self.speed if self.mode == "free" else float(self.motion[self.i_speed])
        return Model(hull, int(self.Ns), speed, WaveComponents.calm(), opts, DOF_SETS[self.dofs])

    def initial_state(self, model: Model):
        if self.start_at_equilibrium:
            return running_attitude(model).state(model)
        return model.layout.state(zG=self.zG0, theta=self.theta0)

    def forward_speed(self) -> float:
        return self.speed
