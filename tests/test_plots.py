"""Plots that read (issue 38, item 5): a long time history gets a close-up of its last encounter
periods, the CG acceleration is drawn over the bow's, a text box sits beside the data, a log axis
never draws a zero."""
import numpy as np
import pytest
import xarray as xr

from planing.app import plots
from planing.app.verification.verify import on_log_axis


@pytest.fixture
def figures(monkeypatch):
    """The figures the plot functions make, kept instead of written."""
    kept = []

    def keep(fig, path, title=""):
        fig.canvas.draw()
        kept.append(fig)
    monkeypatch.setattr(plots, "_save", keep)
    yield kept
    import matplotlib.pyplot as plt
    for f in kept:
        plt.close(f)


def test_the_close_up_is_the_last_five_encounter_periods_of_a_long_record_only():
    t = np.arange(0.0, 100.0, 0.01)
    assert plots.zoom_window(t, 0.4136) == pytest.approx(5 * 0.4136)
    assert plots.zoom_window(t, None) == 10.0                  # calm water: the last 10 s
    assert plots.zoom_window(t[:500], 0.4136) is None          # 5 s: readable as it is
    assert plots.zoom_window(t[:1000], 4.0) is None            # 10 s of 4 s periods: readable as it is


def _record(duration=100.0, dt=0.01, period=0.4):
    t = np.arange(0.0, duration, dt)
    w = 2 * np.pi / period
    v = {"heave": 0.03 + 0.01 * np.sin(w * t), "eta_cg": 0.01 * np.sin(w * t - 1), "theta_deg": 4 + 2 * np.sin(w * t),
         "a_cg": 0.5 * np.sin(w * t), "a_bow": 2.0 * np.sin(w * t), "F_h": 50 + 40 * np.sin(w * t),
         "F_cfd": 5 + 0 * t, "F_b": 10 + 5 * np.sin(w * t), "R": 14 + 4 * np.sin(w * t)}
    return xr.Dataset({k: ("time", x) for k, x in v.items()}, coords={"time": t})


def test_a_long_time_history_has_its_close_up_and_the_cg_acceleration_on_top(figures):
    plots.time_history(_record(), None, "t", period=0.4)
    fig, = figures
    axes = np.array(fig.axes).reshape(4, 2)
    assert axes[0, 1].get_xlim() == pytest.approx((99.99 - 2.0, 99.99))
    lines = {ln.get_label(): ln for ln in axes[2, 0].get_lines()}
    assert lines["CG"].get_zorder() > lines["bow"].get_zorder()
    lo, hi = axes[3, 1].get_ylim()       # the close-up scaled to what it shows
    assert lo < 5 and 90 < hi < 100
    plots.time_history(_record(duration=5.0), None, "t", period=0.4)
    assert len(figures[1].axes) == 4     # a short record: one column


def test_the_ditching_text_box_covers_no_panel(figures):
    t = np.linspace(0.0, 10.0, 501)
    ds = xr.Dataset({"f.motion.zG": ("time", -2 + 0.2 * t), "f.motion.theta": ("time", 0.1 + 0 * t),
                     "f.motion.xG_dot": ("time", 60 - 5 * t), "a.load_factor": ("time", 1 + np.exp(-(t - 3) ** 2)),
                     "f.F_z": ("time", 1e5 * np.exp(-(t - 3) ** 2)), "f.F_x": ("time", -1e4 * np.exp(-(t - 3) ** 2))},
                    coords={"time": t})
    figs = {"touchdown_time_s": 2.0, "touchdown_speed_mps": 60.0, "first_impact_load_factor_g": 2.0,
            "first_impact_Fz_N": 1e5, "time_to_stop_s": None, "approach_load_factor_min_g": 0.98,
            "approach_load_factor_max_g": 1.01}
    plots.ditching_cosim(ds, None, "d", figs)
    fig, = figures
    r = fig.canvas.get_renderer()
    boxes = [a.get_window_extent(r) for a in fig.axes]
    texts = [x for a in fig.axes for x in a.texts if "first impact" in x.get_text()]   # (the figures box)
    assert texts
    for x in texts:
        assert not any(x.get_window_extent(r).overlaps(b) for b in boxes), x.get_text()


def test_a_log_axis_draws_no_zero():
    v = on_log_axis([0.0, 1e-3, -1.0, 2.0])
    assert np.isnan(v[0]) and np.isnan(v[2]) and v[1] == 1e-3 and v[3] == 2.0


def test_the_section_drop_plot_draws_dnvs_campbell_weynberg_and_the_two_entry_limits(figures):
    """The reference lines of the section-drop plot (seed Figure 6.8) are their sources' numbers:
    Campbell & Weynberg's fit as DNV-RP-C205 (2010, 8.3.3.4) writes it in h/R, 5.15/(1 + 9.5 h/R)
    + 0.275 h/R, evaluated here from the printed formula at h/R 0.05-0.3 (DNV's s/D 0.025-0.15),
    and von Karman's pi and Wagner's 2 pi at entry."""
    x = np.linspace(0.0, 0.5, 11)
    plots.section_drop({"model": (x, 6.0 - 4.0 * x)}, None, "drop")
    fig, = figures
    ax = fig.axes[0]
    cw = next(ln for ln in ax.get_lines() if "Campbell" in ln.get_label())
    hr = np.array([0.05, 0.1, 0.15, 0.2, 0.25, 0.3])
    dnv = np.array([5.15 / (1 + 9.5 * h) + 0.275 * h for h in hr])
    assert np.interp(hr, cw.get_xdata(), cw.get_ydata()) == pytest.approx(dnv, rel=2e-3)
    flat = sorted({round(float(ln.get_ydata()[0]), 12) for ln in ax.get_lines()
                   if len(set(np.round(ln.get_ydata(), 12))) == 1})
    assert flat == [round(np.pi, 12), round(2 * np.pi, 12)]
