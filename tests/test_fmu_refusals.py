"""Bad input to an FMU gets a clear answer: a logged reason, a refused call or a discarded step,
and outputs that stay at the last good point (issue: bad input everywhere).  Table-driven."""
import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from harness import Slave, set_wave
from planing.geometry import load_hull
from planing.sea import regular_wave


@pytest.fixture(scope="module")
def wave_b():
    h = load_hull("FridsmaB")
    return regular_wave(0.111 * h.beam, wavelength=3 * h.length)


def _logged(sl, text):
    return any(text in m for _, _, m in sl.log)


def _step_discarded(sl, t, h):
    with pytest.raises(FMICallException) as e:
        sl.s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    return e.value.status == 2          # fmi2Discard


# (parameters before initialisation, the reason that must be logged)
FAILED_INITIALISATION = [
    ({"speed": 100.0}, "initialisation failed"),                     # no running attitude at 100 m/s
    ({"Ns": 0}, "Ns = 0 refused"),
    ({"dt": 1e-300}, "dt = 1e-300 refused"),
    ({"speed": 0.0}, "must be > 0 m/s in free mode"),
]


@pytest.mark.parametrize("params, reason", FAILED_INITIALISATION)
def test_a_failed_initialisation_refuses_every_step(fmus, params, reason):
    sl = Slave(fmus["FridsmaB"], "bad", **params)
    sl.init()                            # returns (pythonfmu cannot return fmi2Error here) ...
    assert _logged(sl, reason), sl.log   # ... with the reason logged at status error
    for k in range(3):
        assert _step_discarded(sl, 0.01 * k, 0.01)
    assert np.isfinite(sl.get("zG"))
    sl.free()


# (parameter, a new value after initialisation)
FIXED_AFTER_INIT = [("speed", 3.0), ("Ns", 40), ("integrator", "pca"), ("rho", 1025.0), ("dt", 0.001),
                    ("mode", "prescribed"), ("cdc", 1.0), ("dofs", "heave-roll-pitch")]


@pytest.mark.parametrize("name, value", FIXED_AFTER_INIT)
def test_fixed_parameters_are_refused_after_initialisation(fmus, wave_b, name, value):
    sl = Slave(fmus["FridsmaB"], "fixed", ramp_time=1.0)
    set_wave(sl, wave_b)
    sl.init()
    before = sl.get_any(name)
    sl.set(name, value)
    assert _logged(sl, f"{name} = {value!r} refused: a fixed parameter cannot change after initialisation")
    assert sl.get_any(name) == before
    sl.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)   # and it runs on as it was
    sl.free()


# (communication step, reason)
BAD_STEPS = [(float("inf"), "must be finite and > 0"), (float("nan"), "must be finite and > 0"),
             (-0.01, "must be finite and > 0"), (1e6, "internal steps")]


@pytest.mark.parametrize("h, reason", BAD_STEPS)
def test_bad_communication_steps_are_discarded(fmus, wave_b, h, reason):
    sl = Slave(fmus["FridsmaB"], "steps", ramp_time=1.0)
    set_wave(sl, wave_b)
    sl.init()
    z0 = sl.get("zG")
    assert _step_discarded(sl, 0.0, h)
    assert _logged(sl, reason) and sl.get("zG") == z0
    sl.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)   # a good step still runs
    sl.free()


@pytest.mark.parametrize("name", ["wave.a[1]", "wave.omega[1]"])
def test_outputs_stay_at_the_last_good_point_after_a_discarded_step(fmus, wave_b, name):
    sl = Slave(fmus["FridsmaB"], "nan", ramp_time=1.0)
    set_wave(sl, wave_b)
    sl.init()
    for k in range(20):
        sl.s.doStep(currentCommunicationPoint=0.01 * k, communicationStepSize=0.01)
    outs = ["zG", "theta", "a_cg", "a_bow", "F_h", "M_h", "R", "Q_z", "Q_theta", "section.f[3]"]
    good = [sl.get(n) for n in outs]
    sl.set(name, 1e300)
    assert _step_discarded(sl, 0.2, 0.01)
    now = [sl.get(n) for n in outs]
    assert all(math.isfinite(v) for v in now), dict(zip(outs, now))
    assert now[:2] == good[:2]           # the state is the last good one
    sl.free()


@pytest.mark.parametrize("blob", [b"", b"not json", b"\xff\xfe", b"[1, 2, 3]"])
def test_a_corrupted_serialised_state_is_refused(fmus, wave_b, blob):
    sl = Slave(fmus["FridsmaB"], "state", ramp_time=1.0)
    set_wave(sl, wave_b)
    sl.init()
    try:
        state = sl.s.deSerializeFMUstate(bytes(blob))
        sl.s.setFMUstate(state)
    except FMICallException:
        pass                              # refused by the host library: fine as well
    else:
        assert _logged(sl, "a state that is not this FMU's")
        assert _step_discarded(sl, 0.0, 0.01)
    sl.free()


@pytest.mark.parametrize("start, reason", [({"Ns": 0}, "Ns = 0 refused: must be >= 10"),
                                           ({"speed": 1e300}, "refused"), ({"speed": 100.0}, "initialisation")])
def test_fmpy_simulate_fmu_with_a_bad_start_value_stops_with_the_reason(fmus, start, reason):
    """fmpy stops at the first discarded step: no row past t = 0, no NaN, the reason in the log (pythonfmu
    forwards messages to the host's logger when the host turns logging on)."""
    import fmpy
    log = []
    r = fmpy.simulate_fmu(str(fmus["FridsmaB"]), stop_time=0.05, output_interval=0.01, start_values=start,
                          output=["zG", "a_cg"], debug_logging=True,
                          logger=lambda c, i, status, cat, msg: log.append((status, msg.decode())))
    assert np.all(r["time"] == 0.0) and np.all(np.isfinite(r["zG"])) and np.all(np.isfinite(r["a_cg"]))
    assert any(status >= 2 and reason in m for status, m in log), log
