"""Plot axes: round-off is not drawn as signal, angles unwrap alike, legends match markers.

The floors are those of ``viz.axes`` (1e-6 m, m/s, deg, deg/s absolute, 1e-9 of the panel's
scale): every "span >= floor" below reads the axis back (``ax.get_ylim()``) and compares it
with ``round_off_floor`` of the axis's unit, so the tolerance is the stated floor itself.
"""

from __future__ import annotations

import numpy as np
import pytest

import airshipsim as asim
from airshipsim.viz.axes import (
    axis_span_floor,
    meaningful_channels,
    meaningful_panels,
    round_off_floor,
)


def _unit(label: str) -> str:
    """``"east [m]"`` -> ``"m"``."""
    return label[label.rindex("[") + 1 : label.rindex("]")]


def _assert_floored(fig) -> None:
    """No axis of ``fig`` with a unit in its y label spans less than that unit's floor."""
    labelled = [ax for ax in fig.axes if "[" in ax.get_ylabel()]
    assert labelled
    for ax in labelled:
        lo, hi = ax.get_ylim()
        assert hi - lo >= round_off_floor(_unit(ax.get_ylabel()), max(abs(lo), abs(hi)))


def _straight_run(model):
    """5 s of straight flight at 3 m/s from 50 m: a symmetric run (v, phi, psi, p, r zero)."""
    initial = asim.InitialState(position_n=[0, 0, -50.0], velocity_b=[3.0, 0, 0])
    return asim.simulate(model, duration=5.0, dt=0.05, initial=initial)


def test_the_helper_floors_round_off_and_keeps_a_signal():
    """A 1e-16 deg channel is round-off: left out, and alone its axis is widened to the floor;
    a 1e-3 deg one (a thousand times the floor) is kept with the data's own range; a constant
    50 m with 1e-14 m of noise gets matplotlib's 10 % margin of a constant."""
    t = np.linspace(0.0, 10.0, 201)
    noise = 1e-16 * np.sin(7.0 * t)
    signal = 1e-3 * np.sin(t)
    panel = meaningful_channels({"phi": noise, "theta": signal, "psi": 0.0 * t}, "deg")
    assert panel.kept == ("theta",) and panel.zero == ("phi", "psi")
    assert panel.limits is None  # 2e-3 deg of signal: the library scales it
    assert panel.note("symmetric flight") == "phi, psi: 0 (symmetric flight)"
    lo, hi = axis_span_floor(noise, "deg")
    assert hi - lo == pytest.approx(1e-6, rel=1e-12) and lo < 0.0 < hi
    assert axis_span_floor(signal, "deg") is None
    lo, hi = axis_span_floor(50.0 + 1e-14 * np.cos(t), "m")
    assert (lo, hi) == pytest.approx((47.5, 52.5), rel=1e-12)
    # 1e-9 of the panel's scale: 1e-4 m on a 1e6 m axis is round-off, 1e-2 m is not
    assert round_off_floor("m", 1e6) == pytest.approx(1e-3)
    kept, zero = meaningful_panels(
        {"a": ({"x": noise, "y": signal}, "deg"), "b": ({"x": noise}, "deg")}
    )
    assert list(kept) == ["a"] and zero == ("b",)


@pytest.mark.slow
def test_uett_elevator_pulse_figure_leaves_out_the_lateral_round_off():
    """The elevator pulse from level trim is symmetric: phi, psi and r hold 1e-16 of
    round-off. The figure keeps theta (degrees of signal), names the others, and no axis
    spans less than its floor (the old figure drew them on 1e-16 deg axes)."""
    from airshipsim.papers.cases.seed002 import uett_operating_point
    from airshipsim.papers.cases.seed002_responses import linear_response, uett_input_response
    from airshipsim.papers.report.seed002 import response_figure

    traj, point, _ = uett_input_response("elevator pulse", uett_operating_point())
    assert np.max(np.abs(traj["phi"])) < 1e-12  # the premise: only round-off
    fig = response_figure(traj, linear_response("elevator pulse", point, traj.time), "pulse")
    _assert_floored(fig)
    assert [ax.get_ylabel() for ax in fig.axes] == ["theta [deg]"]
    assert "phi, psi, r: 0 (symmetric flight)" in fig.axes[0].get_title()


def test_compare_figure_of_a_symmetric_run_has_units_and_no_round_off_axis(
    spheroid_model, monkeypatch, tmp_path
):
    """A straight spheroid run replayed by ``compare``, its record carrying 1e-14 of
    round-off in east and v: those panels are left out and named, every axis has its unit,
    and none spans less than its floor (the old overlay autoscaled the 1e-14)."""
    from airshipsim.analysis.compare import compare, plot_comparison
    from airshipsim.io.records import synthetic_record
    from airshipsim.viz import plots

    traj = _straight_run(spheroid_model)
    record = synthetic_record(traj, {"east": 1e-14, "v": 1e-14}, seed=3)
    drawn = []
    save = plots.save_figure
    monkeypatch.setattr(
        plots, "save_figure", lambda fig, path, dpi=110: drawn.append(fig) or save(fig, path, dpi)
    )
    plot_comparison(compare(spheroid_model, record), tmp_path / "overlay.png")
    (fig,) = drawn
    _assert_floored(fig)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["north [m]", "down [m]", "u [m/s]", "w [m/s]"]
    assert fig.axes[-1].get_xlabel() == "time [s]"
    assert "east, v: 0" in fig.texts[0].get_text()  # the suptitle


@pytest.mark.slow
def test_spin_test_figure_unwraps_model_and_paper_alike():
    """The spin test's record makes two turns (8 quarter turns: 720 deg at the last mark).
    Both the paper's points and the fitted model's line end near 720 deg; the model within
    45 deg (half a quarter turn: the fitted model is within the fit's residual of each mark,
    and the old figure's model ended near -15 deg, wrapped)."""
    from airshipsim.papers.cases.seed000_calibration import fit_spin, spin_record
    from airshipsim.papers.report.seed000 import fitted_flight, overlay_figure

    record, _, traj = fitted_flight(spin_record, fit_spin)
    fig = overlay_figure(record, traj, "psi", 180.0 / np.pi, "heading [deg]", "spin")
    paper, model = fig.axes[0].get_lines()
    assert paper.get_ydata()[-1] == pytest.approx(720.0, abs=1.0)  # the marks are quarter turns
    assert model.get_ydata()[-1] == pytest.approx(720.0, abs=45.0)
    assert np.all(np.diff(model.get_ydata()) > -1.0)  # no 360 deg jump: the spin only grows


def _sweep(speeds):
    """A ``mode_sweep`` of a 4-state linear model (an oscillatory pair and two subsidences)
    whose eigenvalues move with airspeed."""
    from airshipsim.analysis import mode_sweep
    from airshipsim.analysis.linear_model import LinearModel

    lins = [
        LinearModel(
            [[-0.1 * v, 1.0, 0, 0], [-1.0, -0.1 * v, 0, 0], [0, 0, -0.5 * v, 0], [0, 0, 0, -2.0]],
            np.zeros((4, 0)),
        )
        for v in speeds
    ]
    return mode_sweep(lins, speeds)


def test_modes_plot_has_one_colour_per_mode_and_a_colorbar_only_when_sweeping():
    """At one airspeed: a legend handle per mode, colours distinct, each the colour of that
    mode's markers, and no colorbar axes; over two airspeeds, the colorbar is there."""
    from matplotlib.colors import to_rgba

    from airshipsim.analysis.plots import plot_root_locus

    sweep = _sweep([5.0])
    fig = plot_root_locus(sweep)
    (ax,) = fig.axes  # no colorbar axes
    n_modes = len(sweep[~sweep["zero"]])
    handles = ax.get_legend().legend_handles
    colours = [to_rgba(h.get_color()) for h in handles]
    assert len(handles) == n_modes == 3 and len(set(colours)) == n_modes
    markers = [to_rgba(c.get_facecolor()[0]) for c in ax.collections]
    assert markers == colours
    assert len(plot_root_locus(_sweep([4.0, 6.0])).axes) == 2  # axes and colorbar


def test_gui_fleet_trails_match_markers_in_the_cli_top_down_axes():
    """Each airship's trail has its marker's colour; the axes are the CLI's top-down view
    (``fleet.plots``): x = north, y = -east, read from the plotly figure."""
    from airshipsim.apps.gui.figures import fleet_animation

    class Fleet:  # what fleet_animation reads of a FleetTrajectory
        time = np.linspace(0.0, 2.0, 5)
        channels = {
            "north": np.outer(time, [1.0, 2.0, 3.0]),
            "east": np.outer(time, [0.5, -0.5, 0.0]) - 1.0,
        }

        def __getitem__(self, name):
            return self.channels[name]

    fleet = Fleet()
    fig = fleet_animation(fleet, walls_east=(0.0,), waypoint_ne=(4.0, -2.0), frames=5)
    trails, markers = fig.data[:3], fig.data[3]
    assert [t.line.color for t in trails] == list(markers.marker.color)
    assert len(set(markers.marker.color)) == 3
    np.testing.assert_array_equal(trails[1].x, fleet["north"][:, 1])
    np.testing.assert_array_equal(trails[1].y, -fleet["east"][:, 1])
    assert fig.layout.xaxis.title.text == "x = north [m]"
    assert fig.layout.yaxis.title.text == "y = -east [m]"
    assert tuple(fig.data[4].x) == (4.0,) and tuple(fig.data[4].y) == (2.0,)


def test_gui_run_plots_have_a_legend_per_panel_and_floored_axes(spheroid_model):
    """A straight spheroid run: each panel's traces go to that panel's own legend in distinct
    colours, v, phi, psi, p and r (exact zeros) are left out and named in the panel titles,
    and the 3-D view's east axis (all zero) spans 10 % of the path's extent, not 1e-16 m."""
    from airshipsim.apps.gui.figures import time_histories, trajectory_3d

    traj = _straight_run(spheroid_model)
    fig = time_histories(traj)
    by_legend: dict[str, list[str]] = {}
    for t in fig.data:
        by_legend.setdefault(t.legend or "legend", []).append(t.line.color)
    assert len(by_legend) == len({t.yaxis for t in fig.data})  # one legend per panel
    for colours in by_legend.values():
        assert len(set(colours)) == len(colours)
    names = {t.name for t in fig.data}
    assert names.isdisjoint({"v", "phi", "psi", "p", "r"}) and {"u", "theta", "q"} <= names
    titles = [a.text for a in fig.layout.annotations]
    assert any("v: 0" in s for s in titles) and any("phi, psi: 0" in s for s in titles)
    scene = trajectory_3d(traj).layout.scene
    lo, hi = scene.xaxis.range
    extent = max(np.ptp(traj["north"]), np.ptp(traj["altitude"]))
    assert hi - lo == pytest.approx(0.1 * extent, rel=1e-12)
    assert scene.xaxis.title.text == "east [m]"
