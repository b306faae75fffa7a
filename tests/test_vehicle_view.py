"""The 3-D vehicle view and replay, read back from the drawn figure and checked against the
vehicle file's own numbers and hand-built rotations.

Tolerances: 1e-12 m (or relative) where the drawing puts a file's number through sums of a
few float64 terms (positions, directions, exact stations: the cosine grid ends at 0 and L
and the drawn rings include the station of the largest radius and the azimuths 0, 90, 180,
270 deg, whose sines and cosines are exact). 1e-9 relative for the largest radius, the
issue's bound. The fins' root radius is the model's mean hull radius over the root chord;
the test averages the closed-form double-ellipsoid radius on 200,001 points (trapezoid,
error below 1e-6 m at the square-root end of the tail), so the tip radius is checked to
1e-6 m.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from airshipsim.apps.cli import app
from airshipsim.build.model import build_model
from airshipsim.frames import euler_to_quat
from airshipsim.vehicle import load_vehicle
from airshipsim.vehicle.envelope import Envelope
from airshipsim.viz.vehicle_view import (
    BODY_AXIS_TITLES,
    plot_vehicle_3d,
    replay_figure,
    vehicle_figure,
)


@pytest.fixture(scope="module")
def uett():
    spec = load_vehicle("uett")
    return spec, build_model(spec), vehicle_figure(spec)


def traces(fig, part, style=None):
    return [
        t
        for t in fig.data
        if t.meta["part"] == part and (style is None or t.meta["style"] == style)
    ]


def xyz(trace):
    """Display points (n, 3) of a trace; body axes are (x, y, -z) of them."""
    return np.column_stack([np.asarray(trace.x), np.asarray(trace.y), np.asarray(trace.z)])


def body(points):
    return points * np.array([1.0, 1.0, -1.0])


# UETT numbers from src/airshipsim/presets/uett.toml and its [source] table
A1, A2, B = 3.9, 5.1, 1.1  # double ellipsoid fore, aft semi-axes, radius [m]
CV = A1 + 3.0 / 8.0 * (A2 - A1)  # centre of volume aft of the nose: 4.35 m [m]
ROOT_LE, ROOT, TIP, SPAN, SWEEP = 6.22, 2.0, 1.0, 1.5, math.radians(25.0)  # fins [m, rad]
FLAP = 0.3  # control_surface_fraction [-]


def test_hull_length_radius_and_place(uett):
    """Origin at the CV: the nose at x = +4.35 m, the tail at 4.35 - 9 m; largest radius 1.1 m
    about the body x axis."""
    _, _, fig = uett
    (hull,) = traces(fig, "hull")
    p = body(xyz(hull))
    assert p[:, 0].max() == pytest.approx(CV, rel=1e-12)
    assert np.ptp(p[:, 0]) == pytest.approx(A1 + A2, rel=1e-12)
    assert np.hypot(p[:, 1], p[:, 2]).max() == pytest.approx(B, rel=1e-9)
    assert np.abs(p[:, 1:]).max(axis=0) == pytest.approx([B, B], rel=1e-12)


def test_gertler_and_ellipsoid_hulls(uett):
    """A GNVR hull of 9 m: diameter L / 3.044 (GERTLER_PROFILES' fineness) at m L; the MC500's
    triaxial ellipsoid spans 2 a, 2 b, 2 c = 16, 14, 4.26 m (its file's semi_axes)."""
    spec, _, _ = uett
    gnvr = dataclasses.replace(spec, envelope=Envelope(shape="gnvr", length=9.0, gas_mass=3.0))
    (hull,) = traces(vehicle_figure(gnvr), "hull")
    p = body(xyz(hull))
    assert np.ptp(p[:, 0]) == pytest.approx(9.0, rel=1e-12)
    assert np.hypot(p[:, 1], p[:, 2]).max() == pytest.approx(9.0 / 3.044 / 2, rel=1e-9)
    (hull,) = traces(vehicle_figure("mc500"), "hull")
    assert np.ptp(xyz(hull), axis=0) == pytest.approx([16.0, 14.0, 4.26], rel=1e-12)


def test_fins_and_control_surfaces(uett):
    """Four fins and four surfaces in the planes of their roll angles (top up, starboard +y),
    the tip chord at the root radius + span, swept 25 deg aft, the aft 30 % movable."""
    spec, _, fig = uett
    fins, flaps = traces(fig, "fin"), traces(fig, "control_surface")
    assert [t.meta["name"] for t in fins] == ["top", "starboard", "bottom", "port"]
    assert [t.meta["name"] for t in flaps] == ["top", "starboard", "bottom", "port"]
    s = np.linspace(ROOT_LE, ROOT_LE + ROOT, 200_001)
    a = np.where(s <= A1, A1, A2)
    radius = B * np.sqrt(1.0 - ((s - A1) / a) ** 2)
    r_root = np.trapezoid(radius, s) / ROOT
    tip_le = ROOT_LE + SPAN * math.tan(SWEEP)
    for fin, flap, roll in zip(fins, flaps, (0.0, 90.0, 180.0, 270.0), strict=True):
        e_r = np.array([math.sin(math.radians(roll)), -math.cos(math.radians(roll))])
        for trace in (fin, flap):
            p = body(xyz(trace))
            across = p[:, 1] * e_r[1] - p[:, 2] * e_r[0]  # out of the fin's plane
            assert np.abs(across).max() < 1e-12
            outward = p[:, 1:] @ e_r
            assert outward.min() > 0.0  # the fin points away from the axis
            assert outward.max() == pytest.approx(r_root + SPAN, abs=1e-6)
        station = CV - body(xyz(fin))[:, 0]  # aft of the nose
        hinge_root = ROOT_LE + (1 - FLAP) * ROOT
        assert station.min() == pytest.approx(ROOT_LE, abs=1e-12)
        assert station.max() == pytest.approx(hinge_root, abs=1e-12)
        tip = body(xyz(flap))[np.isclose(body(xyz(flap))[:, 1:] @ e_r, r_root + SPAN, atol=1e-6)]
        assert CV - tip[:, 0] == pytest.approx(
            np.linspace(tip_le + (1 - FLAP) * TIP, tip_le + TIP, len(tip)), abs=1e-12
        )


def _arrow(fig, part, name):
    (line,) = [t for t in traces(fig, part, "line") if t.meta["name"] == name]
    p = body(xyz(line))
    return p[0], (p[1] - p[0]) / np.linalg.norm(p[1] - p[0])


def test_thrusters_rotors_cg_cb_and_axes(uett):
    """Arrows start at the file's positions, along its directions (body axes, unit); CG and
    CB are the model's r_g and r_b; the UETT's CG is 0.976 m below the CV (its file)."""
    _, model, fig = uett
    start, d = _arrow(fig, "thruster", "port")
    assert start == pytest.approx([-0.33, -0.33, 1.40], abs=1e-12)
    assert d == pytest.approx([1.0, 0.0, 0.0], abs=1e-12)
    (cg,) = traces(fig, "cg")
    assert body(xyz(cg))[0] == pytest.approx([0.0, 0.0, 0.976], abs=1e-12)
    (cb,) = traces(fig, "cb")
    assert body(xyz(cb))[0] == pytest.approx(np.asarray(model.r_b), abs=1e-12)
    for i, axis in enumerate("xyz"):
        start, d = _arrow(fig, "axis", f"body {axis}")
        assert start == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
        assert d == pytest.approx(np.eye(3)[i], abs=1e-12)
    tri = vehicle_figure("tri_turbofan")
    start, d = _arrow(tri, "thruster", "vertical")
    assert start == pytest.approx([0.0, 0.0, 0.3270199], abs=1e-12)  # CV at the datum
    assert d == pytest.approx([0.0, 0.0, -1.0], abs=1e-12)  # up
    mc500 = load_vehicle("mc500")
    model = build_model(mc500)
    start, d = _arrow(vehicle_figure(mc500, model), "rotor", "right")
    assert start == pytest.approx([0.0, 9.0, 2.4] - np.asarray(model.origin_datum), abs=1e-12)
    assert d == pytest.approx([0.0, 0.0, -1.0], abs=1e-12)


def test_legend_and_axes(uett):
    """One legend entry per drawn part (an arrow's head shares its shaft's entry), every trace
    named by its meta; equal scales, metres on every axis, up = -z, y reversed (not a mirror
    image)."""
    spec, _, fig = uett
    shown = [t.name for t in fig.data if t.showlegend is not False]
    fins = [
        f"{kind} {n}"
        for n in ("top", "starboard", "bottom", "port")
        for kind in ("fin", "control surface")
    ]
    expected = ["hull", *fins, "gondola", "thruster port", "thruster starboard"]
    expected += ["CG (centre of gravity)", "CB (centre of buoyancy)", "body x", "body y", "body z"]
    assert shown == expected
    assert all(t.meta["part"] and t.meta["name"] for t in fig.data)
    scene = fig.layout.scene
    assert scene.aspectmode == "data" and scene.yaxis.autorange == "reversed"
    titles = (scene.xaxis.title.text, scene.yaxis.title.text, scene.zaxis.title.text)
    assert titles == BODY_AXIS_TITLES and all("[m]" in t for t in titles)
    assert "-z" in titles[2]


def rotation(phi, theta, psi):
    """R_nb of ZYX Euler angles, by hand: Rz(psi) Ry(theta) Rx(phi)."""
    c, s = math.cos, math.sin
    rz = np.array([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])
    ry = np.array([[c(theta), 0, s(theta)], [0, 1, 0], [-s(theta), 0, c(theta)]])
    rx = np.array([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    return rz @ ry @ rx


def test_replay_moves_the_body_with_its_attitude(uett):
    """Frame k: the body origin at the trajectory's position k, its nose direction the first
    column of R_nb (hand-built from the Euler angles), the nose tip at p + R (4.35, 0, 0); the
    same from a table of channels; the slider in seconds. 1e-12 m: float64 rotations."""
    spec, model, _ = uett
    n = 9
    euler = [(0.1 * k, 0.05 * k, 0.3 * k) for k in range(n)]
    p_n = np.array([[5.0 * k, 2.0 * k, -50.0 - k] for k in range(n)])
    q = np.array([np.asarray(euler_to_quat(*e)) for e in euler])
    table = pd.DataFrame(
        {"time": 0.5 * np.arange(n), "north": p_n[:, 0], "east": p_n[:, 1], "down": p_n[:, 2]}
        | {f"q{i}": q[:, i] for i in range(4)}
    )
    fig = replay_figure(spec, table, model=model, frames=5)
    axis_x = next(
        i
        for i, t in enumerate(fig.data)
        if t.meta["name"] == "body x" and t.meta["style"] == "line"
    )
    hull = next(i for i, t in enumerate(fig.data) if t.meta["part"] == "hull")
    assert [f.name for f in fig.frames] == ["0", "2", "4", "6", "8"]
    for frame in fig.frames:
        k = int(frame.name)
        R = rotation(*euler[k])
        line = body(xyz(frame.data[axis_x]))
        assert line[0] == pytest.approx(p_n[k], abs=1e-12)
        nose = (line[1] - line[0]) / np.linalg.norm(line[1] - line[0])
        assert nose == pytest.approx(R[:, 0], abs=1e-12)
        nose_tip = body(xyz(frame.data[hull]))[0]  # first ring: the nose station
        assert nose_tip == pytest.approx(p_n[k] + R @ [CV, 0.0, 0.0], abs=1e-12)
    steps = fig.layout.sliders[0].steps
    assert [s.label for s in steps] == ["0.0", "1.0", "2.0", "3.0", "4.0"]
    assert fig.layout.sliders[0].currentvalue.prefix == "t [s] = "
    path = [t for t in fig.data if t.meta["part"] == "path"][0]
    assert body(xyz(path)) == pytest.approx(p_n, abs=1e-12)


def test_static_view_draws_every_part(uett):
    """The matplotlib view: one polygon collection per drawn surface (hull, 8 fin pieces,
    gondola, 2 thruster heads, 3 axis heads)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    spec, model, fig = uett
    view = plot_vehicle_3d(spec, model)
    meshes = [c for c in view.axes[0].collections if isinstance(c, Poly3DCollection)]
    assert len(meshes) == sum(t.meta["style"] == "mesh" for t in fig.data) == 15


def test_cli_view(tmp_path):
    """``airshipsim view``: exit 0 and a page with the figure's JSON and plotly.js inside (no
    script from the network); a replay from a run file; bad input: exit 2, one line."""
    runner = CliRunner()
    out = tmp_path / "view.html"
    result = runner.invoke(app, ["view", "uett", "--out", str(out)])
    assert result.exit_code == 0, result.output
    page = out.read_text()
    assert '"meta":{"part":"hull"' in page and "Plotly.newPlot" in page
    assert "<script src=" not in page and len(page) > 4e6  # plotly.js inline
    run = tmp_path / "run.parquet"
    q = np.asarray(euler_to_quat(0.0, 0.0, 0.0))
    pd.DataFrame(
        {"time": [0.0, 1.0], "north": [0.0, 5.0], "east": 0.0, "down": -10.0}
        | {f"q{i}": q[i] for i in range(4)}
    ).to_parquet(run)
    result = runner.invoke(app, ["view", "uett", "--trajectory", str(run), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "Plotly.addFrames(" in out.read_text() and "2 frames" in result.output
    for args, message in (
        (["nosuch", "--out", str(out)], "no such file and no bundled preset"),
        (["uett", "--out", str(tmp_path / "view.png")], "the suffix must be .html"),
        (["uett", "--trajectory", str(tmp_path / "x.parquet"), "--out", str(out)], "no such file"),
    ):
        result = runner.invoke(app, ["view", *args])
        assert result.exit_code == 2
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("airshipsim: error:"), result.stderr
        assert message in lines[0]
