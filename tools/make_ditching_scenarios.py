"""Write the ditching scenarios: one per row of the seed's Tables 6.1-6.4
(data/ditching_cases_tables_6_1_to_6_4.csv) in scenarios/ditching/, the chapter 7 rig and a free
ditching of the Global 5000-class fuselage.  Run once; the TOML files are committed.
    python tools/make_ditching_scenarios.py
"""
import csv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "scenarios" / "ditching"

CASE = """# Seed Table {table}, {kind}: theta {theta} deg, xG_dot {xd} m/s, zG_dot {zd} m/s, zG_ddot {zdd} m/s^2,
# CG {h0} m above the water at t = 0 (data/ditching_cases_tables_6_1_to_6_4.csv).{note}
[scenario]
kind = "ditching"
hull = "Fuselage23"
title = "Seed Table {table}: {kind}, theta {theta} deg, xG_dot {xd} m/s, zG_dot {zd} m/s, zG_ddot {zdd} m/s^2"

[model]
ns = 100
dt = 0.001
record_dt = 0.005

[motion]
kind = "{kind}"
theta_deg = {theta}
xG_dot = {xd}{zlines}
h0 = {h0}
duration = {dur}
"""


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    with open(ROOT / "data" / "ditching_cases_tables_6_1_to_6_4.csv") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    for r in rows:
        kind = r["case"]
        zl = ""
        if kind == "constant_drop":
            zl = f"\nzG_dot = {r['zG_dot_mps']}"
        elif kind.startswith("accelerated"):
            zl = f"\nzG_dot = {r['zG_dot_mps']}           # at impact (from rest: sqrt(2 zG_ddot h0))\nzG_ddot = {r['zG_ddot_mps2']}"
        dur = r["tmax_s"] or "2.0"
        note = ""
        if kind == "steady":
            note = "\n# The seed gives no run length for a steady tow: 2 s here."
        if r["table"] == "6.4":
            dur, note = "2.5", ("\n# The seed runs to tmax = 3 s; the fuselage is fully submerged at t = 2.6 s (beyond a "
                                "water-entry model), so 2.5 s here.")
        name = (f"table_{r['table'].replace('.', '_')}_{kind}_theta{r['theta_deg']}_u{r['xG_dot_mps']}_"
                f"w{r['zG_dot_mps'].replace('.', 'p')}" + (f"_a{r['zG_ddot_mps2']}" if kind.startswith("accel") else ""))
        (OUT / f"{name}.toml").write_text(CASE.format(table=r["table"], kind=kind, theta=r["theta_deg"],
                                                      xd=r["xG_dot_mps"], zd=r["zG_dot_mps"], zdd=r["zG_ddot_mps2"],
                                                      h0=r["h0_m"], dur=dur, note=note, zlines=zl))
        print("wrote", name)
    (OUT / "rig_theta8_u3.toml").write_text('''# The seed's ch. 7 ditching rig (Table 7.4): the 1.5 m model on the carriage, pitch held at the
# set trim, heave free, released from rest with the CG 0.42 m above the water, towed at the carriage
# speed.  The measured peak vertical accelerations are in data/ditching_experiment_peak_accel_table_7_6.csv
# (tests/test_ditching.py prints the model beside all 20 of them).
[scenario]
kind = "ditching"
hull = "FuselageRig"
title = "Ditching rig (seed ch. 7): trim 8 deg, carriage 3 m/s, dropped from 0.42 m"

[model]
ns = 100
dt = 0.0002
record_dt = 0.001

[motion]
kind = "rig"
theta_deg = 8.0
xG_dot = 3.0             # m/s, the carriage
h0 = 0.42                # m, CG above the water at release
duration = 0.6           # s
''')
    (OUT / "free_global5000.toml").write_text('''# A free ditching of the Global 5000-class fuselage: surge, heave and pitch integrated from a
# touchdown at 65 m/s (126 kn) with a 1.5 m/s sink rate at 8 deg nose-up, the wings' lift starting at
# 90 % of the weight and falling with the square of the speed, idle thrust 0.  Ends when the forward
# speed falls to 0.5 m/s, or after 20 s.  The pitch is held: a bare fuselage has no tailplane, and
# without a flight model's pitch moment its pitch diverges within a fraction of a second.
[scenario]
kind = "ditching"
hull = "FuselageGlobal5000"
title = "Free ditching, Global 5000-class fuselage, 65 m/s, sink 1.5 m/s, 8 deg"

[model]
ns = 100
dt = 0.0005
record_dt = 0.01

[motion]
kind = "free"
theta_deg = 8.0
xG_dot = 65.0
zG_dot = 1.5
h0 = 1.8                 # m: the CG 1.8 m above the water, the tail about to touch
lift_fraction = 0.9
hold_pitch = true
duration = 20.0
''')


if __name__ == "__main__":
    main()
