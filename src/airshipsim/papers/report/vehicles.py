"""The seed papers' vehicles in 3-D from their preset files, and a 3-D replay of the UETT's
rudder input (``viz.vehicle_view``; matplotlib, since the report embeds PNG figures only)."""

from __future__ import annotations

from typing import Any

from airshipsim.papers.report.registry import SectionResult, png, section, shared_value

_TESTS = "tests/test_vehicle_view.py"
_INTERACTIVE = (
    "The report is one page of PNG figures without scripts; `airshipsim view {preset} --out "
    "view.html` draws the same view to turn in the browser, and `--trajectory RUN.parquet` a "
    "replay with a time slider."
)
_SHOWN = (
    "Drawn from the vehicle file in body axes about the body origin: hull profile, fins "
    "(control surfaces in orange), gondola, thrusters and rotors as arrows along their thrust, "
    "CG (the model's r_g) and CB (the centre of the displaced volume); up is -z."
)


def _vehicle(preset: str) -> SectionResult:
    from airshipsim.viz.vehicle_view import plot_vehicle_3d

    figure = png(plot_vehicle_3d(preset))
    notes = [_SHOWN, _INTERACTIVE.format(preset=preset)]
    return SectionResult([], [(f"{preset} in 3-D [m]", figure)], notes)


@section("seed000-vehicle", "000", "The micro_sphere blimp in 3-D", _TESTS)
def micro_sphere_view(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    return _vehicle("micro_sphere")


@section("seed001-vehicle", "001", "The tri_turbofan blimp in 3-D", _TESTS)
def tri_turbofan_view(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    return _vehicle("tri_turbofan")


@section("seed003-vehicle", "003", "The MC500 airship in 3-D", _TESTS)
def mc500_view(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    return _vehicle("mc500")


_REPLAY_SCALE = 4.0  # the UETT (9 m) drawn 4 x its size on its 330 m path [-]


@section("seed002-vehicle", "002", "The UETT in 3-D, and a replay of its rudder input", _TESTS)
def uett_view(fast: bool = False, shared: dict[str, Any] | None = None) -> SectionResult:
    from airshipsim.papers.cases.seed002 import uett_operating_point
    from airshipsim.papers.cases.seed002_responses import uett_input_response
    from airshipsim.viz.vehicle_view import plot_replay_3d

    result = _vehicle("uett")
    point = shared_value({} if shared is None else shared, "uett 8.3", uett_operating_point)
    traj, _, response = uett_input_response("rudder input", point)
    fig = plot_replay_3d("uett", traj, bodies=6, body_scale=_REPLAY_SCALE)
    caption = (
        f"UETT replay of the rudder input ({response.duration:g} s; the body drawn "
        f"{_REPLAY_SCALE:g} x its size) [m]"
    )
    result.figures.append((caption, png(fig)))
    return result
