"""The ditching experiment's signal processing (seed ch. 7.3-7.4) on synthetic signals with a known
answer: a simulated rig drop (the FuselageRig under its sliding post, with friction) turned into
the rig's four signals, with string-pot spikes, accelerometer noise and the carriage motor's hum,
and load-cell noise."""
import json

import numpy as np
import pytest

from planing.app.cli import main as cli
from planing.app.ditching import experiment as E

FS = 10240.0          # the seed's sampling rate
POST, FRICTION = 3.0, 8.0
G = 9.80665


@pytest.fixture(scope="module")
def run():
    signals, ds, rig = E.synthetic_signals(trim_deg=8.0, carriage=3.0, post_mass=POST, friction=FRICTION, fs=FS)
    return ds, signals, rig


def test_the_processing_recovers_the_known_answer(run):
    ds, signals, rig = run
    r = E.process(signals, rig)
    s = r["summary"]
    t = signals["time_s"]
    a, Fh = ds.zG_ddot.values, ds.F_z.values
    t_contact = t[np.flatnonzero(ds.L_wet.values > 0)[0]]
    # 7.1's first impact (the tail's start reaching the water) is the simulated first contact to 3 ms
    assert abs(s["first_impact_time_s"] - t_contact) < 3e-3
    # the accelerations: both processed paths agree with the truth seen through the chosen low-pass
    fc = s["cutoff_Hz"]
    truth_g = -E.butterworth(a, FS, fc).min() / G
    assert s["max_derived_g"] == pytest.approx(truth_g, rel=0.03)
    assert s["max_filtered_g"] == pytest.approx(truth_g, rel=0.03)
    assert 20.0 < fc < 1000.0 and abs(s["time_shift_s"]) < 5e-3
    # the force balance (7.3) gives the hydrodynamic force (linear: the low-pass of the truth) ...
    assert s["peak_F_h_N"] == pytest.approx(E.butterworth(Fh, FS, fc).max(), rel=0.01)
    # ... and 7.2 the friction, and the impact velocity is the simulated one
    assert s["mean_friction_before_impact_N"] == pytest.approx(FRICTION, rel=0.05)
    i = int(np.searchsorted(t, s["first_impact_time_s"]))
    assert s["impact_velocity_mps"] == pytest.approx(ds.zG_dot.values[i], rel=0.02)
    # the envelope removed the downward spikes
    clean = ds.zG.values - ds.zG.values[0]
    assert np.max(np.abs(r["displacement_envelope_m"] - clean)) < 2e-4 < np.max(np.abs(signals["displacement_m"] - clean))


def test_the_command_writes_its_results(run, tmp_path):
    ds, signals, rig = run
    f = tmp_path / "run010.csv"
    E.write_signals(signals, f, "a synthetic run\nmade by the test")
    args = ["experiment", str(f), "--model-mass", str(rig.model_mass), "--post-mass", str(POST), "--h0", "0.42",
            "--keel-below-cg", str(rig.keel_below_cg), "--tail-lever", "0.225", "--trim-deg", "8", "-o",
            str(tmp_path / "out")]
    assert cli(args) == 0
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["kind"] == "experiment" and s["max_derived_g"] > 1.0
    for name in ("experiment.csv", "fft.csv", "experiment.png"):
        assert (tmp_path / "out" / name).exists()


@pytest.mark.parametrize("change,field", [
    (["--model-mass", "0"], "--model-mass"),
    (["--model-mass", "nan"], "--model-mass"),
    (["--post-mass", "-1"], "--post-mass"),
    (["--trim-deg", "60"], "--trim-deg"),
    (["--window", "0"], "--window"),
    (["--envelope-window", "inf"], "--envelope-window"),
])
def test_bad_experiment_options_are_refused(tmp_path, capsys, change, field):
    f = tmp_path / "s.csv"
    f.write_text("time_s,displacement_m,acceleration_mps2,load_cell_N\n" +
                 "\n".join(f"{k / 1000},0,0,0" for k in range(100)))
    args = ["experiment", str(f), "--model-mass", "9.3"] + change
    assert cli(args) == 2
    assert field in capsys.readouterr().err


@pytest.mark.parametrize("text,field", [
    ("time_s,displacement_m,acceleration_mps2\n" + "\n".join(f"{k / 1000},0,0" for k in range(100)), "columns"),
    ("time_s,displacement_m,acceleration_mps2,load_cell_N\n" + "\n".join(f"{k / 1000},0,0,0" for k in range(10)),
     "rows"),
    ("time_s,displacement_m,acceleration_mps2,load_cell_N\n" + "\n".join(f"{(k * k) / 1e6},0,0,0" for k in range(100)),
     "time_s"),
    ("time_s,displacement_m,acceleration_mps2,load_cell_N\n" + "\n".join(f"{k / 1000},nan,0,0" for k in range(100)),
     "displacement_m"),
    ("time_s,displacement_m,acceleration_mps2,load_cell_N\n" + "\n".join(f"{k / 1000},0.001,0,0" for k in range(100)),
     "reaching the water"),
])
def test_bad_signal_files_are_refused(tmp_path, capsys, text, field):
    f = tmp_path / "s.csv"
    f.write_text(text)
    assert cli(["experiment", str(f), "--model-mass", "9.3", "-o", str(tmp_path / "o")]) == 2
    assert field in capsys.readouterr().err
