"""3-D views and animations: the glyphs point where the attitude says (by hand), and the
files are what their suffix says."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from airshipsim.frames import euler_to_quat
from airshipsim.viz.animation import animate_gif, animate_html, attitude_glyphs, plot_trajectory_3d


def fake_trajectory(eulers, positions):
    states = np.zeros((len(eulers), 13))
    for k, (e, p) in enumerate(zip(eulers, positions, strict=True)):
        states[k, 0:3] = p
        states[k, 3:7] = np.asarray(euler_to_quat(*e))
    return SimpleNamespace(
        states=states, time=np.arange(len(eulers)) * 0.5, model=SimpleNamespace(name="test")
    )


def test_body_axes_by_hand():
    """Heading 90 deg: body x points east; pitch 30 deg up: body x climbs by sin 30 and body z
    (down in the body) points forward-down. Display axes: north, east, altitude (up)."""
    traj = fake_trajectory(
        [(0.0, 0.0, math.pi / 2), (0.0, math.radians(30.0), 0.0)],
        [(0.0, 0.0, -10.0), (5.0, 0.0, -10.0)],
    )
    seg = attitude_glyphs(traj, every=1, size=2.0)
    x_east = seg[0][0][1] - seg[0][0][0]
    np.testing.assert_allclose(x_east, [0.0, 2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(seg[0][0][0], [0.0, 0.0, 10.0], atol=1e-12)  # altitude 10 m
    x_up = seg[3][0][1] - seg[3][0][0]
    np.testing.assert_allclose(x_up, [2.0 * math.cos(math.pi / 6), 0.0, 1.0], atol=1e-12)
    z_body = seg[5][0][1] - seg[5][0][0]
    np.testing.assert_allclose(z_body, [1.0, 0.0, -2.0 * math.cos(math.pi / 6)], atol=1e-12)
    assert [c for _, c in seg[:3]] == ["tab:red", "tab:green", "tab:blue"]


def test_hull_outline_has_the_size_given():
    """The outline ellipses span the length ``size`` along body x and ``size / 3`` across."""
    traj = fake_trajectory([(0.0, 0.0, 0.0)], [(0.0, 0.0, 0.0)])
    (xy, _), (xz, _) = attitude_glyphs(traj, every=1, size=6.0, glyph="hull")
    np.testing.assert_allclose(np.ptp(xy, axis=0), [6.0, 2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(np.ptp(xz, axis=0), [6.0, 0.0, 2.0], atol=1e-12)
    with pytest.raises(ValueError, match="glyph must be"):
        attitude_glyphs(traj, 1, 1.0, glyph="arrow")


@pytest.mark.slow
def test_files(tmp_path):
    n = 12
    traj = fake_trajectory(
        [(0.0, 0.1 * k, 0.2 * k) for k in range(n)], [(k, 0.5 * k, -1.0) for k in range(n)]
    )
    plot_trajectory_3d(traj, tmp_path / "view.png", glyph="hull")
    animate_gif(traj, tmp_path / "a.gif", frames=5)
    animate_html(traj, tmp_path / "a.html", frames=5, include_plotlyjs="cdn")
    assert (tmp_path / "view.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "a.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    html = (tmp_path / "a.html").read_text()
    assert html.count('"name":"') >= 5 and "t [s] = " in html
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif", "a.html", "view.png"]
