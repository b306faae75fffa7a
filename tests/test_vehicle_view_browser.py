"""The 3-D vehicle view and replay in a real browser: Playwright driving Debian's Chromium.

The page ``airshipsim view`` writes is opened from disk (no network: plotly.js is inside),
the plot drawn, a screenshot taken (``view.png``, ``replay.png`` in the test's folder), and
what plotly.js holds read back from the page: the traces by name and part, and the hull's
length (9 m, the UETT file's 3.9 + 5.1 m, to 1e-12 relative: float64 stations carried as
float64 through the page). The replay, moved to a frame by plotly's own ``animate``, puts the
body origin where the run was at that sample (1e-12 m). The GUI's Vehicle tab shows the
chosen preset's parts, and a run shows its replay.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from playwright import sync_api as playwright
from typer.testing import CliRunner

from airshipsim.apps.cli import app
from airshipsim.frames import euler_to_quat
from test_gui_browser import CHROMIUM, TIMEOUT, server  # noqa: F401  (the GUI fixture)

pytestmark = pytest.mark.slow  # starts Chromium and the GUI server: make test, not test-fast

# WebGL (plotly's 3-D scenes) in headless Chromium without a GPU: SwiftShader
ARGS = ["--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]

READ_BACK = """() => {
  const gd = document.querySelector('.js-plotly-plot');
  return JSON.stringify(gd._fullData.map(t => ({
    name: t.name, meta: t.meta, x: Array.from(t.x), y: Array.from(t.y), z: Array.from(t.z)})));
}"""


@pytest.fixture(scope="module")
def browser():
    assert Path(CHROMIUM).exists(), "install Debian's chromium (apt-get install chromium)"
    with playwright.sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield chromium
        chromium.close()


def _open(browser, path):
    page = browser.new_page(viewport={"width": 1100, "height": 750})
    page.set_default_timeout(TIMEOUT)
    page.goto(path.as_uri())
    page.wait_for_selector(".js-plotly-plot .gl-container canvas")
    page.wait_for_timeout(1500)  # the WebGL scene draws after the canvas appears
    return page


def test_view_page_draws_the_vehicle(browser, tmp_path):
    out = tmp_path / "view.html"
    assert CliRunner().invoke(app, ["view", "uett", "--out", str(out)]).exit_code == 0
    page = _open(browser, out)
    page.screenshot(path=tmp_path / "view.png")
    names = page.evaluate("() => document.querySelector('.js-plotly-plot').data.map(t => t.name)")
    assert {"hull", "fin top", "control surface port", "gondola", "thruster starboard"} <= set(
        names
    )
    assert {"CG (centre of gravity)", "CB (centre of buoyancy)", "body x"} <= set(names)
    traces = json.loads(page.evaluate(READ_BACK))
    (hull,) = [t for t in traces if t["meta"]["part"] == "hull"]
    assert np.ptp(hull["x"]) == pytest.approx(9.0, rel=1e-12)
    titles = page.evaluate(
        """() => ['xaxis', 'yaxis', 'zaxis'].map(
             a => document.querySelector('.js-plotly-plot')._fullLayout.scene[a].title.text)"""
    )
    assert titles == ["x forward [m]", "y starboard [m]", "up = -z [m] (z is down)"]
    page.close()


def test_replay_page_moves_the_body(browser, tmp_path):
    n = 11
    p_n = np.column_stack([3.0 * np.arange(n), np.zeros(n), -20.0 - 0.5 * np.arange(n)])
    q = np.array([np.asarray(euler_to_quat(0.0, 0.0, 0.1 * k)) for k in range(n)])
    table = {"time": np.arange(n), "north": p_n[:, 0], "east": p_n[:, 1], "down": p_n[:, 2]}
    pd.DataFrame(table | {f"q{i}": q[:, i] for i in range(4)}).to_parquet(tmp_path / "run.parquet")
    out = tmp_path / "replay.html"
    args = ["view", "uett", "--trajectory", str(tmp_path / "run.parquet"), "--out", str(out)]
    assert CliRunner().invoke(app, [*args, "--frames", "11"]).exit_code == 0
    page = _open(browser, out)
    page.evaluate(
        """() => Plotly.animate(document.querySelector('.js-plotly-plot'), ['7'],
             {mode: 'immediate', frame: {duration: 0, redraw: true}, transition: {duration: 0}})"""
    )
    page.wait_for_timeout(1500)
    page.screenshot(path=tmp_path / "replay.png")
    traces = json.loads(page.evaluate(READ_BACK))
    (axis,) = [t for t in traces if t["name"] == "body x" and t["meta"]["style"] == "line"]
    start = np.array([axis["x"][0], axis["y"][0], -axis["z"][0]])
    assert start == pytest.approx(p_n[7], abs=1e-12)
    nose = np.array([axis["x"][1], axis["y"][1], -axis["z"][1]]) - start
    heading = math.atan2(nose[1], nose[0])
    assert heading == pytest.approx(0.7, abs=1e-12)
    page.close()


def test_gui_vehicle_tab_and_run_replay(browser, server):  # noqa: F811  (the fixture)
    url, log = server
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.set_default_timeout(TIMEOUT)
    page.goto(url)
    page.wait_for_selector("#vehicle-message .ok")
    page.locator("#vehicle-preset").click()
    page.get_by_role("option", name="uett", exact=True).click()
    page.wait_for_selector("#vehicle-message .ok:has-text('uett: valid')")
    page.wait_for_selector("#vehicle-3d .gl-container canvas")
    names = page.evaluate(
        "() => document.querySelector('#vehicle-3d .js-plotly-plot').data.map(t => t.name)"
    )
    assert names[0] == "hull" and "fin top" in names and "thruster port" in names
    page.locator("div.tab").filter(has_text="Run").first.click()
    page.locator("#run-duration").fill("4")
    page.locator("#run-duration").press("Enter")
    page.click("#run-button")
    page.locator("#run-summary").filter(has_text="samples").wait_for()
    page.wait_for_selector("#run-replay .gl-container canvas")
    frames = page.evaluate(
        "() => document.querySelector('#run-replay .js-plotly-plot')._transitionData._frames.length"
    )
    assert frames == 40  # REPLAY_FRAMES of 81 samples
    assert "Traceback" not in log.read_text()
    page.close()
