"""Wave-generator FMU slaves: RegularWave and IrregularSea.  Their outputs are the wave
components under the same indexed names the hull FMU takes as inputs (wave.n, wave.a[i],
wave.omega[i], wave.k[i], wave.phase[i], wave.heading[i]), so connecting a generator to a hull
is a one-to-one wiring of equal names, and the elevation at a probe point (eta_probe, up +).
The components come from planing.core.sea (the same code the native runs use).
"""
from __future__ import annotations


import numpy as np

from ..core.checks import DefinitionError
from ..core.constants import G_STANDARD
from ..core.hydro.kinematics import ramp
from ..core.sea import SEA_BY_FMU_NAME, WaveComponents, regular_wave, spectrum_components, zarnick_ten_component
from .base import NMAX_WAVES, WAVE_FIELDS, PlaningSlave


class WaveSlave(PlaningSlave):
    """Common part: component outputs, the probe, the ramp of the probe elevation."""

    FEEDTHROUGH = False       # the outputs change in doStep only

    STATE = ("time",)     # the components follow from the parameters; the run state is the time

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time = 0.0
        self.probe_x = 0.0
        self.ramp_time = 0.0
        self.gravity = G_STANDARD
        self.waves = WaveComponents.calm()
        self.table = np.zeros((len(WAVE_FIELDS), NMAX_WAVES))
        self.n = 0

    def declare_outputs(self):
        self.param("real", "probe_x", "probe_x", unit="m", lo=-1e6, hi=1e6, description="earth x of the elevation probe")
        self.param("real", "ramp_time", "ramp_time", unit="s", lo=0.0,
                   description="ramp of the probe elevation (give the hull the same ramp_time)")
        self.param("real", "gravity", "gravity", unit="m/s2", lo=0.0, lo_open=True, description="gravity")
        self.declare("integer", "wave.n", "output", getter=lambda: self.n, description="number of components")
        self.declare_wave_components("output", "table", lambda desc: f"component {desc}")
        self.declare("real", "eta_probe", "output", unit="m", getter=self._eta,
                     description="wave elevation at the probe, up +")

    def sea_param(self, name: str, *, hi=None, choices=()):
        """The parameter ``name`` as planing.core.sea.SEA_KEYS declares the [sea] key it is (its type,
        range in SI units, unit, description); ``hi`` lowers the top of the range to what the FMU can
        carry, ``choices`` adds to the key's."""
        k = SEA_BY_FMU_NAME[name]
        bounds = k.fmu_range()
        if hi is not None:
            bounds["hi"] = min(bounds["hi"], hi)
        self.param(k.type, name, name, unit=k.fmu_unit, choices=(set(k.choices) | set(choices)) or None,
                   description=k.description, **bounds)

    def make_waves(self) -> WaveComponents:  # pragma: no cover - abstract
        raise NotImplementedError

    def exit_initialization_mode(self):
        self.initialise(self._apply_waves)

    def _apply_waves(self):
        w = self.make_waves()
        if w.n > NMAX_WAVES:
            raise DefinitionError(f"{w.n} wave components: at most {NMAX_WAVES}")
        self.waves = w
        self.n = w.n
        self.table[:] = 0.0
        for f, (name, _, _) in enumerate(WAVE_FIELDS):
            self.table[f, : w.n] = getattr(w, name)

    def _eta(self):
        R, _ = ramp(self.time, self.ramp_time)
        return float(R * self.waves.elevation(self.probe_x, self.time))

    def do_step(self, current_time, step_size):
        if self.blocked():
            return self.discard(self.blocked())
        self.time = current_time + step_size
        return True


class RegularWaveSlave(WaveSlave):
    """A regular deep-water wave (one component)."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "Regular deep-water wave: components for the hull FMUs and a probe"
        self.height = 0.0254
        self.wavelength = 3.429
        self.phase = 0.0
        self.heading = 0.0
        for name in ("height", "wavelength", "phase", "heading"):
            self.sea_param(name)
        self.declare_outputs()

    def make_waves(self):
        return regular_wave(self.height, wavelength=self.wavelength, phase=self.phase, heading=self.heading,
                            g=self.gravity)


class IrregularSeaSlave(WaveSlave):
    """An irregular sea: Zarnick's ten components or a discretised spectrum, seeded phases."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "Irregular sea (Zarnick 10-component PM, PM, ITTC, JONSWAP): components and a probe"
        self.spectrum = "zarnick10"
        self.significant_height = 0.1
        self.peak_period = 1.5
        self.components = 10
        for name in ("seed", "gamma", "perturbation", "spreading_s"):    # the [sea] defaults
            setattr(self, name, SEA_BY_FMU_NAME[name].default)
        self.heading = 0.0
        self.sea_param("spectrum", choices=("zarnick10",))      # (a scenario's [sea] kind = "zarnick10")
        for name in ("significant_height", "peak_period", "gamma", "perturbation", "heading", "spreading_s"):
            self.sea_param(name)
        self.sea_param("components", hi=NMAX_WAVES)
        self.sea_param("seed", hi=2 ** 31 - 1)           # (an FMI 2.0 Integer is 32-bit)
        self.declare_outputs()

    def make_waves(self):
        s = self.spreading_s if self.spreading_s > 0 else None
        if self.spectrum == "zarnick10":
            return zarnick_ten_component(self.significant_height, seed=self.seed, heading=self.heading, g=self.gravity,
                                         spreading_s=s)
        return spectrum_components(self.spectrum, self.significant_height, tp=self.peak_period, n=int(self.components),
                                   seed=int(self.seed), gamma=self.gamma, perturb=self.perturbation,
                                   heading=self.heading, g=self.gravity, spreading_s=s)
