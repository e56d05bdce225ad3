"""Write data/samples/rig_drop_synthetic.csv: a SYNTHETIC rig run for `planing experiment`.

Not a measurement: the project's own simulated rig drop (planing.app.ditching.experiment.
synthetic_signals: the FuselageRig at 10 deg trim released from rest with the CG 0.42 m above
the water under a 3 kg sliding post with 8 N of friction, like the seed's run010) with its
documented noise model on top.  Usage: .venv/bin/python tools/make_sample_signals.py
"""
from pathlib import Path

from planing.app.ditching.experiment import synthetic_signals, write_signals

OUT = Path(__file__).resolve().parents[1] / "data" / "samples" / "rig_drop_synthetic.csv"
HEADER = """SYNTHETIC signals, not a measurement: written by tools/make_sample_signals.py
the project's simulated ch. 7 rig drop (FuselageRig, 9.3 kg; trim 10 deg; carriage 0 m/s; released
from rest with the CG 0.42 m above the water; sliding post 3 kg, friction 8 N; Ns 60, 10240 Hz)
with the documented noise model of planing.app.ditching.experiment.synthetic_signals
(string-pot spikes, accelerometer noise and a 300 Hz hum, load-cell noise; seed 3).
Process it with: planing experiment data/samples/rig_drop_synthetic.csv --model-mass 9.30246
  --post-mass 3 --keel-below-cg 0.0707244 --tail-lever 0.225 --trim-deg 10"""

if __name__ == "__main__":
    signals, _, _ = synthetic_signals(trim_deg=10.0)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    write_signals(signals, OUT, HEADER)
    print(OUT, signals["time_s"].size, "samples")
