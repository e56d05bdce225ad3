"""What a run prints: the figures a user came for, as a short table, from its summary.json.

One function per kind of study; anything else gets its top-level numbers.  The files follow
(printed by the command).
"""
from __future__ import annotations

import math


def _fmt(v, unit: str = "") -> str:
    if v is None:
        return "-"
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    if isinstance(v, float) and not math.isfinite(v):
        return "-"
    a = abs(v)
    s = f"{v:.4g}" if (a >= 1e-3 and a < 1e5) or a == 0 else f"{v:.3e}"
    return f"{s} {unit}".rstrip()


def _table(rows) -> list[str]:
    rows = [(k, v) for k, v in rows if v is not None]
    w = max((len(k) for k, _ in rows), default=0)
    return [f"  {k.ljust(w)}  {v}" for k, v in rows]


def _at_max(rows: list[dict], key: str, where: str):
    good = [r for r in rows if isinstance(r.get(key), (int, float)) and math.isfinite(r[key])]
    if not good:
        return None
    r = max(good, key=lambda r: r[key])
    return r[key], r[where]


def _rao(s):
    att = s.get("running_attitude", {})
    out = [("running trim", _fmt(att.get("trim_deg"), "deg")), ("running CG height zG", _fmt(att.get("zG_m"), "m")),
           ("wave height H", _fmt(s.get("wave_height_m"), "m"))]
    for key, label, unit in (("heave_rao", "heave RAO peak", ""), ("pitch_rao", "pitch RAO peak", ""),
                             ("a_cg_peak_g", "CG acceleration peak", "g"), ("a_bow_peak_g", "bow acceleration peak", "g")):
        m = _at_max(s.get("rao", []), key, "wavelength_over_length")
        if m:
            out.append((label, f"{_fmt(m[0], unit)} at lambda/L {m[1]:g}"))
    return out


def _calm(s):
    rows = s.get("calm_water", [])
    out = []
    for r in rows:
        parts = [f"trim {_fmt(r.get('trim_deg'), 'deg')}" if "trim_deg" in r else "",
                 f"resistance {_fmt(r.get('resistance_N'), 'N')}" if "resistance_N" in r else "",
                 f"zG {_fmt(r.get('zG_m'), 'm')}" if "zG_m" in r else ""]
        out.append((f"U = {r['speed_mps']:.3g} m/s", ", ".join(p for p in parts if p)))
    return out


def _attitude(s):
    att = s.get("running_attitude", {})
    return [("running trim", _fmt(att.get("trim_deg"), "deg")), ("running resistance", _fmt(att.get("resistance_N"), "N")),
            ("running CG height zG", _fmt(att.get("zG_m"), "m"))]


def _regular(s):
    resp = s.get("response", {})
    return _attitude(s) + [(k.replace("_", " "), _fmt(v)) for k, v in resp.items() if isinstance(v, (int, float))][:10]


def _irregular(s):
    st = s.get("statistics", {})
    rows = []
    for k, v in st.items():
        if isinstance(v, (int, float)):
            rows.append((k.replace("_", " "), _fmt(v)))
        elif isinstance(v, dict):
            rows += [(f"{k} {kk}".replace("_", " "), _fmt(vv)) for kk, vv in v.items() if isinstance(vv, (int, float))]
    return _attitude(s) + rows[:14]


def _ditching(s):
    return [("first water contact", _fmt(s.get("first_contact_time_s"), "s")),
            ("peak vertical water load F_z", f"{_fmt(s.get('peak_F_z_N'), 'N')} at {_fmt(s.get('peak_F_z_time_s'), 's')}"),
            ("peak vertical load factor at the CG",
             f"{_fmt(s.get('peak_vertical_load_factor_cg_g'), 'g')} at {_fmt(s.get('peak_vertical_acceleration_time_s'), 's')}"),
            ("peak horizontal water load F_x", _fmt(s.get("peak_F_x_N"), "N")),
            ("peak pitching moment M_y", _fmt(s.get("peak_M_y_Nm"), "N m")),
            ("deepest CG", _fmt(s.get("max_depth_cg_m"), "m"))]


def _cosim(s):
    rows = []
    for name, m in s.get("masters", {}).items():
        figs = [f"{k.replace('_', ' ')} {_fmt(v)}" for k, v in m.items() if k != "algorithm" and v is not None]
        if not figs:    # not a ditching: the largest of the first recorded variables
            figs = [f"max {k} {_fmt(v)}" for k, v in list(s.get(name, {}).get("max", {}).items())[:3]]
        rows.append((f"{name} ({m.get('algorithm', '')})", ", ".join(figs) if figs else "ran to its end"))
    for k, v in s.get("masters_spread", {}).items():
        rows.append((f"spread of {k.replace('_', ' ')} over the masters", f"{100 * v:.2f} %"))
    tr = s.get("trimmed_approach")
    if tr:
        rows.append(("trimmed approach", f"{_fmt(tr.get('airspeed_mps'), 'm/s')}, pitch {_fmt(tr.get('theta_deg'), 'deg')}, "
                     f"alpha {_fmt(tr.get('alpha_deg'), 'deg')}, throttle {_fmt(tr.get('throttle'))} (stall speed "
                     f"{_fmt(tr.get('stall_speed_mps'), 'm/s')})"))
    if "approach_load_factor_min_g" in s:
        rows.append(("load factor before the touchdown", f"{_fmt(s['approach_load_factor_min_g'])} .. "
                     f"{_fmt(s['approach_load_factor_max_g'], 'g')}; sink at the touchdown "
                     f"{_fmt(s.get('touchdown_sink_rate_mps'), 'm/s')}"))
    seg = s.get("peak_segment_loads")
    if seg:
        k, v = max(seg.items(), key=lambda kv: abs(kv[1]["F_N"]))
        rows.append(("highest segment load", f"{k}: {_fmt(v['F_N'], 'N')} at {_fmt(v['time_s'], 's')}"))
    if "time_to_stop_s" in s:
        rows.append(("run-out", f"stopped {_fmt(s['time_to_stop_s'], 's')} and {_fmt(s.get('stop_distance_m'), 'm')} after "
                     "the touchdown" if s["time_to_stop_s"] is not None else
                     f"not stopped within the run (stop speed {_fmt(s.get('stop_speed_mps'), 'm/s')})"))
    fl = s.get("floating")
    if fl:
        eq = fl.get("hydrostatic")
        rows.append(("afloat (the last %g s)" % fl["window_s"],
                     f"CG {_fmt(fl['cg_height_m'], 'm')} above the water, pitch {_fmt(fl['pitch_deg'], 'deg')} "
                     f"(ranges {_fmt(fl['cg_height_range_m'], 'm')}, {_fmt(fl['pitch_range_deg'], 'deg')}), "
                     f"{_fmt(fl['speed_mps'], 'm/s')}"
                     + (f"; hydrostatic equilibrium at {_fmt(eq['mass_kg'], 'kg')}: CG {_fmt(eq['cg_height_m'], 'm')}, "
                        f"pitch {_fmt(eq['pitch_deg'], 'deg')}" if eq else "")))
    return rows


def _verify(s):
    rec = s.get("recommendation") or {}
    tc = [x for row in s.get("tc_s", []) for x in row if isinstance(x, (int, float))]
    return [("recommended pair", f"Ns {rec.get('Ns')}, dt {_fmt(rec.get('dt_s'), 's')} (Tcs {_fmt(rec.get('tcs'))}, "
                                 f"heave RMSE {_fmt(rec.get('rmse'))}, target met: {rec.get('meets_target')})"
             if rec else "none"),
            ("Tc (the model's own CPU time)", f"{_fmt(min(tc), 's')} .. {_fmt(max(tc), 's')}" if tc else None),
            ("grid wall time", _fmt(s.get("grid_wall_s"), "s")), ("cases", _fmt(s.get("cases"))),
            ("diverged", _fmt(len(s.get("diverged", []))))]


def _experiment(s):
    return [("first / maximum impact", f"{_fmt(s.get('first_impact_time_s'), 's')} / {_fmt(s.get('max_impact_time_s'), 's')}"),
            ("peak deceleration, derived / filtered", f"{_fmt(s.get('max_derived_g'), 'g')} / {_fmt(s.get('max_filtered_g'), 'g')}"),
            ("low-pass cut-off", _fmt(s.get("cutoff_Hz"), "Hz")),
            ("impact velocity", _fmt(s.get("impact_velocity_mps"), "m/s")),
            ("peak hydrodynamic force F_h", _fmt(s.get("peak_F_h_N"), "N")),
            ("rig friction before impact", _fmt(s.get("mean_friction_before_impact_N"), "N"))]


def _numbers(s):
    return [(k.replace("_", " "), _fmt(v)) for k, v in s.items() if isinstance(v, (int, float)) and not isinstance(v, bool)][:12]


KINDS = {"rao": _rao, "calm_sweep": _calm, "regular": _regular, "irregular": _irregular, "run": _attitude,
         "ditching": _ditching, "cosim": _cosim, "verify": _verify, "experiment": _experiment}


def headline(s: dict) -> str:
    """The summary's headline figures as a short text table."""
    what = s.get("hull") or ""
    title = f"{s.get('kind', 'run')}" + (f": {what}" if what else "") + (
        f" at {s['speed_mps']:.3g} m/s" if isinstance(s.get("speed_mps"), (int, float)) else "")
    rows = KINDS.get(s.get("kind"), _numbers)(s)
    if s.get("stopped"):
        rows.append(("stopped", str(s["stopped"])))
    return "\n".join([title] + _table(rows))
