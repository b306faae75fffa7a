"""Screenshots of the browser GUI's main views, taken in Debian's Chromium with Playwright.

Starts ``airshipsim gui`` on a free port, drives the page like a user and writes
docs/img/gui_vehicle.png, gui_run.png, gui_run3d.png, gui_trim.png, gui_record.png and
gui_fleet.png (used by docs/gui.md). Run from the repository root (a few minutes: each job
compiles once):
``.venv/bin/python docs/scripts/gui_screenshots.py``.
"""

from __future__ import annotations

import os
import re
import socket
import subprocess
import sys
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "img"
RECORD = ROOT / "data" / "reference" / "rgblimp" / "data_121.csv"
CHROMIUM = "/usr/bin/chromium"


def _port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _tab(page, label):
    page.locator("div.tab").filter(has_text=re.compile(f"^{re.escape(label)}$")).click()


def _set(page, ident, value):
    page.locator(f"#{ident}").fill(str(value))
    page.locator(f"#{ident}").press("Enter")


def _preset(page, name):
    page.locator("#vehicle-preset").click()
    page.get_by_role("option", name=name, exact=True).click()
    page.wait_for_selector(f"#vehicle-message .ok:has-text('{name}: valid')")


def _shoot(page, name):
    page.wait_for_timeout(800)  # let plotly finish drawing
    page.screenshot(path=str(OUT / f"gui_{name}.png"), full_page=False)
    print("wrote", OUT / f"gui_{name}.png")


def take(page):
    _preset(page, "rgblimp")
    _shoot(page, "vehicle")
    _tab(page, "Environment & start")
    _set(page, "init-altitude", "2")
    _set(page, "init-speed", "0.7")
    _tab(page, "Inputs & autopilot")
    for name, value in (("thrust_left", "0.01666"), ("thrust_right", "0.05292")):  # flight 17
        page.locator(f"#input-table td[data-dash-column={name}]").first.click()
        page.keyboard.type(value)
        page.keyboard.press("Enter")
    _tab(page, "Run")
    _set(page, "run-duration", "20")
    _set(page, "run-dt", "0.02")
    page.click("#run-button")
    page.wait_for_selector("#run-summary:has-text('samples')")
    _shoot(page, "run")
    page.locator("#run-3d").scroll_into_view_if_needed()
    _shoot(page, "run3d")
    _tab(page, "Vehicle")
    _preset(page, "tri_turbofan")
    _tab(page, "Trim & modes")
    _set(page, "trim-airspeed", "2")  # the tri_turbofan has no drag, so no cruise airspeed
    page.click("#trim-button")
    page.wait_for_selector("#trim-message .ok")
    _shoot(page, "trim")
    _tab(page, "Vehicle")
    _preset(page, "rgblimp")
    _tab(page, "Flight record")
    page.set_input_files("#record-upload input[type=file]", str(RECORD))
    page.click("#compare-button")
    page.wait_for_selector("#compare-message .ok")
    page.locator("#compare-message").scroll_into_view_if_needed()
    _shoot(page, "record")
    _tab(page, "Fleet")
    _set(page, "fleet-duration", "60")
    page.click("#fleet-button")
    page.wait_for_selector("#fleet-message .ok")
    page.evaluate(
        "() => { const gd = document.querySelector('#fleet-figure .js-plotly-plot');"
        " Plotly.animate(gd, [gd._transitionData._frames.at(-1).name],"
        " {mode: 'immediate', frame: {duration: 0, redraw: false}}); }"
    )
    _shoot(page, "fleet")


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    port = _port()
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    cmd = [sys.executable, "-c", "from airshipsim.apps.cli import main; main()", "gui"]
    server = subprocess.Popen([*cmd, "--port", str(port)], env=env, stderr=subprocess.DEVNULL)
    try:
        for _ in range(200):
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                time.sleep(0.3)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
            page = browser.new_page(viewport={"width": 1400, "height": 950})
            page.set_default_timeout(300_000)
            page.goto(f"http://127.0.0.1:{port}")
            page.wait_for_selector("#vehicle-message .ok")
            take(page)
            browser.close()
    finally:
        server.terminate()
        server.wait(10)


if __name__ == "__main__":
    main()
