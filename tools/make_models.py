"""Write models/Fridsma?.toml from data/fridsma_models_table_2_1.csv (seed Table 2.1) and
models/IrregularRun?.toml from data/irregular_runs_table_4_2.csv (seed Table 4.2), and a
scenario per Table 4.2 run; and the fuselages (seed ch. 6-7; their shape assumptions in
models/README.md): Fuselage23 (the seed's), FuselageRig (its 1.5 m experiment model) and
FuselageGlobal5000 (a fuselage of the Global 5000 class for the flight-model co-simulation).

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

FUSELAGE = """# {title}
# Generated by tools/make_models.py: the shape assumptions are in models/README.md.
# Circular sections: an ellipsoidal nose {nose:g} diameters long on the cylinder's axis, a constant
# section, a tail cone over the last {tail_pct:g}% of the length tapering by a cosine to radius
# {r_tail:.4g} m with a straight top line (the bottom sweeps up {sweep:.1f} deg on average).
name = "{name}"
description = "{description}"

[geometry]
kind = "fuselage"
section_law = "circle"
tail_separation_level = {level}     # 0-4 (seed Fig. 6.17-6.18 levels){level_note}
[geometry.stations]           # x m aft of the nose; radius m; bottom height m above the lowest line
x             = [{x}]
radius        = [{r}]
bottom_height = [{zb}]

[mass]
mass = {mass:.6g}             # kg
lcg = {lcg:.6g}               # m aft of the nose
vcg = {vcg:.6g}               # m above the lowest line (on the cylinder's axis)
pitch_gyradius = {ky:.6g}     # m

[instruments]
bow_accelerometer = {acc:.6g}  # m aft of the nose (a second accelerometer forward)

[water]{water}
"""


def fuselage_stations(L, D, nose_diameters=1.5, tail_fraction=0.34, tail_radius_fraction=0.227, n=12):
    """Stations of the shape family above: x (aft of the nose), radius, bottom height."""
    import numpy as np
    R = D / 2
    Ln = nose_diameters * D
    Lt = tail_fraction * L
    xn = Ln * (1 - np.cos(np.linspace(0, np.pi / 2, n)))           # clustered at the tip
    rn = R * np.sqrt(np.clip(1 - ((Ln - xn) / Ln) ** 2, 0, 1))
    xi = np.linspace(0, 1, n)
    xt = L - Lt + Lt * xi
    rt_end = tail_radius_fraction * R
    rt = rt_end + (R - rt_end) * 0.5 * (1 + np.cos(np.pi * xi))
    x = np.concatenate([xn, xt])
    r = np.concatenate([rn, rt])
    zb = np.concatenate([R - rn, 2 * R - 2 * rt])                  # nose on the axis; tail: top line straight
    return x, r, zb, Lt, rt_end


def fuselages():
    cases = [
        dict(name="Fuselage23", L=23.33, D=2.2, mass=35000.0, lcg_frac=0.51, ky_bar=0.38, water="sea",
             title="The seed's fuselage (ch. 6, appendix C): 23.33 m long, 2.2 m diameter (Bombardier G7000-like).",
             description="Seed fuselage: 23.33 m, D 2.2 m, circular sections, streamlined nose, upswept tail; 35 t"),
        dict(name="FuselageRig", L=1.5, D=2.2 * 1.5 / 23.33, mass=35000.0 * (1.5 / 23.33) ** 3, lcg_frac=0.51,
             ky_bar=0.38, water="fresh",
             title="The seed's 1.5 m ditching-experiment model (ch. 7): Fuselage23 Froude-scaled by 1.5/23.33.",
             description="Seed ch. 7 experiment model: Fuselage23 at 1/15.55, 1.5 m, 9.3 kg (within the seed's 9-16 kg)"),
        dict(name="FuselageGlobal5000", L=28.0, D=2.69, mass=34000.0, lcg_frac=0.53, ky_bar=0.38, water="sea", level=4,
             level_note="\n# level 4: the flow leaves the tail where the constant section ends, the seed's choice at a\n"
                        "# forward speed (Figure 6.18, and ch. 7.4.2: attached at the lowest speed, separating as the\n"
                        "# landing speed rises); this body is the flight-model co-simulation's, at ditching speeds",
             title="A fuselage of the Global 5000 class (public figures: 29.5 m overall, fuselage diameter about "
                   "2.69 m, maximum landing mass 35.65 t): 28 m fuselage, 34 t.",
             description="Global 5000-class fuselage: 28 m, D 2.69 m, 34 t (near the maximum landing mass)"),
    ]
    import math
    for c in cases:
        L, D = c["L"], c["D"]
        x, r, zb, Lt, rt_end = fuselage_stations(L, D)
        fmt = lambda a: ", ".join(f"{v:.6g}" for v in a)
        water = ("\ndensity = 1025.0            # kg/m^3, sea water\nkinematic_viscosity = 1.19e-6"
                 if c["water"] == "sea" else "\ndensity = 999.1             # kg/m^3, fresh water (towing tank)\n"
                 "kinematic_viscosity = 1.139e-6")
        txt = FUSELAGE.format(title=c["title"], name=c["name"], description=c["description"], nose=1.5,
                              tail_pct=34, r_tail=rt_end, sweep=math.degrees(math.atan((D - 2 * rt_end) / Lt)),
                              x=fmt(x), r=fmt(r), zb=fmt(zb), mass=c["mass"], lcg=c["lcg_frac"] * L, vcg=D / 2,
                              ky=c["ky_bar"] * L / 2, acc=0.1 * L, water=water, level=c.get("level", 0),
                              level_note=c.get("level_note", ": 0 keeps the whole tail wetted"))
        (ROOT / "models" / f"{c['name']}.toml").write_text(txt)
        print("wrote", f"models/{c['name']}.toml")


if __name__ == "__main__":
    import sys
    if sys.argv[1:] == ["fuselages"]:
        fuselages()
    else:
        main()
        fuselages()
