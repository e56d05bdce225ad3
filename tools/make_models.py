"""Write models/Fridsma?.toml from data/fridsma_models_table_2_1.csv (seed Table 2.1) and
models/IrregularRun?.toml from data/irregular_runs_table_4_2.csv (seed Table 4.2), and a
scenario per Table 4.2 run.

Run once; the TOML files are committed and are the source of truth after that.
    python tools/make_models.py
"""
import csv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
B = 0.2286            # 9 in
L = 5 * B             # L/B = 5
VCG = 0.06            # m above the keel, seed Table 3.10
KNOT = 1852.0 / 3600.0
FT = 0.3048

TEMPLATE = """# Fridsma (1969) model {model}, seed Table 2.1 (data/fridsma_models_table_2_1.csv).
# Prismatic constant-deadrise planing hull, beam 9 in, L/B = 5, towed in fresh water.
# Bow: an elliptic bow one beam long (see models/README.md): the chine half-beam closes as a
# quarter ellipse and the keel rises as the complementary quarter ellipse to half a beam at the
# stem.  Mass from the load coefficient C_Delta = Delta/(rho g B^3); LCG and kyy from % L
# (LCG given aft of the stem in the table, stored here forward of the transom); VCG = 0.06 m
# above the keel (seed Table 3.10, the same for all models: an assumption for models other
# than A, B, J, M).
name = "Fridsma{model}"
description = "Fridsma (1969) model {model}: beta {beta:g} deg, C_Delta {cd}, LCG {lcg}% L aft of stem, kyy {kyy}% L, design V/sqrt(L) = {vsl}"

[geometry]
kind = "prismatic"
length = {L:.6f}          # m, keel length transom -> stem
beam = {B:.6f}            # m, chine beam
deadrise_deg = {beta}
bow_length = {B:.6f}      # m, elliptic bow one beam long
bow_keel_rise = {rise:.6f}  # m, keel height at the stem above the prismatic keel line
depth = {depth:.6f}        # m, keel to deck (flat sheer), 0.75 B: assumed, used only to stop runs that put the deck under

[mass]
load_coefficient = {cd}   # C_Delta = Delta/(rho g B^3)
lcg = {lcg_m:.6f}         # m forward of the transom
vcg = {VCG}               # m above the keel
pitch_gyradius = {kyy_m:.6f}  # m
roll_gyradius = {kxx_m:.6f}   # m, 0.35 B: ASSUMED (not in the seed; a typical small-craft value), for roll runs

[water]                   # fresh water, 15 C
density = 999.1
kinematic_viscosity = 1.139e-6

[instruments]
bow_accelerometer = {acc:.6f}  # m forward of the transom: 0.1 L aft of the stem

[condition]
speed = {V:.6f}           # m/s, design V/sqrt(L) = {vsl} knot/ft^0.5
"""

IRREGULAR_NOTE = """# Seed Table 4.2, run {run} (Zarnick 1979 after Fridsma 1971; the seed's symbol {symbol}):
# the Fridsma geometry (beam 9 in, L/B 5, elliptic bow: see models/README.md) with the run's
# deadrise, LCG and kyy.  The table gives no load coefficient: C_Delta = 0.608 (Fridsma's
# standard loading) is ASSUMED.  VCG 0.06 m as the other Fridsma models.
"""

SCENARIO = """# Seed Table 4.2, run {run}: {hull} at V/sqrt(L) = {vsl} in Zarnick's ten-component
# Pierson-Moskowitz sea, H1/3/B = {h13}; five random-phase seeds, statistics as the seed's 4.2.2.
[scenario]
kind = "irregular"
hull = "{hull}"

[sea]
kind = "zarnick10"
h13_over_beam = {h13}
seed = 1

[run]
duration = 600.0
seeds = [2, 3, 4, 5]
"""


def irregular(template_rows):
    with open(ROOT / "data" / "irregular_runs_table_4_2.csv") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    for r in rows:
        name = f"IrregularRun{r['run']}"
        vsl = float(r["v_over_sqrtL"])
        V = vsl * (L / FT) ** 0.5 * KNOT
        txt = TEMPLATE.format(model=name, beta=float(r["beta_deg"]), cd="0.608", lcg=r["lcg_pct_L"],
                              kyy=r["kyy_pct_L"], vsl=r["v_over_sqrtL"], L=L, B=B, rise=0.5 * B, depth=0.75 * B,
                              VCG=VCG, lcg_m=L * (1 - float(r["lcg_pct_L"]) / 100),
                              kyy_m=L * float(r["kyy_pct_L"]) / 100, kxx_m=0.35 * B, acc=0.9 * L, V=V)
        txt = txt.replace(f'name = "Fridsma{name}"', f'name = "{name}"')
        txt = txt.replace(f"Fridsma (1969) model {name}", f"Seed Table 4.2 run {r['run']} ({r['symbol']})")
        txt = IRREGULAR_NOTE.format(run=r["run"], symbol=r["symbol"]) + "\n".join(txt.splitlines()[8:]) + "\n"
        (ROOT / "models" / f"{name}.toml").write_text(txt)
        (ROOT / "scenarios" / f"irregular_table_4_2_run{r['run']}.toml").write_text(
            SCENARIO.format(run=r["run"], hull=name, vsl=r["v_over_sqrtL"], h13=r["H13_over_B"]))
        print("wrote", f"models/{name}.toml", f"scenarios/irregular_table_4_2_run{r['run']}.toml")


def main():
    with open(ROOT / "data" / "fridsma_models_table_2_1.csv") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    for r in rows:
        vsl = float(r["v_over_sqrtL"])
        V = vsl * (L / FT) ** 0.5 * KNOT
        txt = TEMPLATE.format(model=r["model"], beta=float(r["beta_deg"]), cd=r["C_Delta"], lcg=r["lcg_pct_L"],
                              kyy=r["kyy_pct_L"], vsl=r["v_over_sqrtL"], L=L, B=B, rise=0.5 * B, depth=0.75 * B, VCG=VCG,
                              lcg_m=L * (1 - float(r["lcg_pct_L"]) / 100), kyy_m=L * float(r["kyy_pct_L"]) / 100,
                              kxx_m=0.35 * B, acc=0.9 * L, V=V)
        (ROOT / "models" / f"Fridsma{r['model']}.toml").write_text(txt)
        print("wrote", f"models/Fridsma{r['model']}.toml")
    irregular(rows)

if __name__ == "__main__":
    main()
