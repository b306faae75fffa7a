"""Seed 000's calibrations from its video tables (docs/papers 000.1): push, spin, wall.

The tables are bundled as CSV files in ``airshipsim/data/seed000`` (``video_table``).

The push test: the sphere is pushed and coasts along a line of floor markers 0.25 ft apart;
the video gives the time at each marker (``Drag.m``). The paper starts its simulation from the
slope of a quadratic fitted to x(t) and tunes C_D; its "2.5" initial velocity is ft/s (0.774
m/s, docs/papers 000.3 R0-3).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, overload

import numpy as np
import pandas as pd

if TYPE_CHECKING:
    from airshipsim.analysis.estimation import FitResult, GridResult, Parameter
    from airshipsim.environment import Environment
    from airshipsim.forces.contact import WallContact
    from airshipsim.io.records import FlightRecord
    from airshipsim.vehicle import VehicleSpec

__all__ = [
    "video_table",
    "PLANAR",
    "push_record",
    "fit_push",
    "spin_record",
    "fit_spin",
    "wall_record",
    "wall_problem",
    "fit_wall",
    "push_problem",
    "spin_problem",
    "quadratic_initial_speed",
    "CALIBRATIONS",
    "calibrate",
]

FT = 0.3048  # [m]
# Spin test (Rotation.m): the left thruster at T_max from the first mark for 7.94 s, then off;
# the heading passes a quarter turn at each mark (0, pi/2, ... 4 pi: 720 deg in all).
SPIN_ON = 7.94  # [s] thruster on from the first mark


def video_table(name: str) -> pd.DataFrame:
    """The bundled video table ``name`` (``"push"``, ``"spin"``, ``"wall"``) as a DataFrame,
    with ``t`` [s] from the first mark and ``x`` [m] or ``psi`` [rad]."""
    from importlib.resources import files

    table = pd.read_csv(files("airshipsim.data.seed000").joinpath(f"{name}.csv"))
    out = pd.DataFrame({"t": table["video_time_s"] - table["video_time_s"].iloc[0]})
    if "x_ft" in table:
        out["x"] = table["x_ft"] * FT
    else:
        out["psi"] = np.deg2rad(table["heading_deg"])
    return out


def PLANAR() -> Environment:
    """Seed 000's air (rho 1.225) with gravity off: its model is planar (docs/papers 000.4)."""
    from airshipsim.environment import ConstantDensityAtmosphere, ConstantGravity, Environment

    return Environment(atmosphere=ConstantDensityAtmosphere(1.225), gravity=ConstantGravity(0.0))


def push_record(initial_speed: float | None = None) -> FlightRecord:
    """The push test as a ``FlightRecord``: x [m] at the video times, starting at 0 s.

    The initial speed [m/s] is ``initial_speed`` or, by default, the slope at the first sample
    of the least-squares quadratic through x(t), as ``Drag.m`` does (0.774 m/s); the other
    states start at rest and level.
    """
    from airshipsim.io.records import FlightRecord

    table = video_table("push")
    t, x = table["t"].to_numpy(), table["x"].to_numpy()
    data = pd.DataFrame({"time": t, "north": x})
    for c in ("east", "down", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"):
        data[c] = 0.0
    data.loc[0, "u"] = quadratic_initial_speed() if initial_speed is None else initial_speed
    return FlightRecord("seed000-push", data, "docs/papers 000.1, Drag.m")


def quadratic_initial_speed(table: str = "push") -> float | tuple[float, float]:
    """``(slope at t = 0 [m/s], its standard error [m/s])`` of the least-squares quadratic
    through the video's x(t) (``Drag.m``'s start) when ``table`` is given as ``"push-se"``;
    the slope alone otherwise."""
    name = table.removesuffix("-se")
    data = video_table(name)
    coef, cov = np.polyfit(data["t"], data["x"], 2, cov="unscaled")
    if not table.endswith("-se"):
        return float(coef[1])
    resid = data["x"] - np.polyval(coef, data["t"])
    s2 = float(np.sum(resid**2)) / (len(data) - 3)
    return float(coef[1]), float(np.sqrt(s2 * cov[1, 1]))


def _physics(spec: VehicleSpec, as_coded: bool) -> tuple[VehicleSpec, dict[str, Any]]:
    """Options of the seed 000 codes (``as_coded``: forward Euler, their apparent mass) or of
    the library (RK4 at the same 0.01 s, the preset's potential-flow added mass)."""
    spec = code_added_mass(spec) if as_coded else spec
    return spec, dict(env=PLANAR(), dt=0.01, method="euler" if as_coded else "rk4")


def push_problem(
    as_coded: bool = False, initial_speed: float | None = None
) -> tuple[VehicleSpec, FlightRecord, list[Parameter], dict[str, Any]]:
    """``(spec, record, parameters, options)`` of the push test: C_D in [0.01, 2] on x(t)."""
    from airshipsim.analysis.estimation import Parameter
    from airshipsim.vehicle import load_vehicle

    spec, options = _physics(load_vehicle("micro_sphere"), as_coded)
    par = Parameter("aerodynamics[0].parameters.drag_coefficient", 0.01, 2.0, start=0.3)
    return spec, push_record(initial_speed), [par], {**options, "channels": ("north",)}


def fit_push(as_coded: bool = False, initial_speed: float | None = None) -> FitResult:
    """C_D of ``micro_sphere`` from the push test (Gauss-Newton on the marker positions)."""
    from airshipsim.analysis.estimation import fit

    spec, record, pars, options = push_problem(as_coded, initial_speed)
    return fit(spec, record, pars, **options)


def spin_record() -> FlightRecord:
    """The spin test as a record: psi [rad] at the video times (0 at the first mark), the
    left thruster commanded above its limit (so it gives ``T_max``) until 7.94 s, then off."""
    from airshipsim.io.records import FlightRecord

    table = video_table("spin")
    t = table["t"].to_numpy()
    data = pd.DataFrame({"time": t, "psi": table["psi"].to_numpy()})
    for c in ("north", "east", "down", "phi", "theta", "u", "v", "w", "p", "q", "r"):
        data[c] = 0.0
    data["input_thrust_left"] = np.where(t < SPIN_ON - 1e-9, 1.0, 0.0)
    return FlightRecord("seed000-spin", data, "docs/papers 000.1, Rotation.m")


def spin_problem(
    as_coded: bool = False,
) -> tuple[VehicleSpec, FlightRecord, list[Parameter], dict[str, Any]]:
    """``(spec, record, parameters, options)`` of the spin test: the left thruster's ``T_max``
    and ``C_nr`` on the heading (the right thruster is off throughout)."""
    from airshipsim.analysis.estimation import Parameter
    from airshipsim.vehicle import load_vehicle

    spec, options = _physics(load_vehicle("micro_sphere"), as_coded)
    pars = [
        Parameter("thrusters[0].max_thrust", 0.005, 0.2, start=0.03),
        Parameter("aerodynamics[0].parameters.yaw_damping_coefficient", 0.001, 1.0, start=0.1),
    ]
    return spec, spin_record(), pars, {**options, "channels": ("psi",)}


def fit_spin(as_coded: bool = False) -> FitResult:
    """``T_max`` and ``C_nr`` of ``micro_sphere`` from the spin test."""
    from airshipsim.analysis.estimation import fit

    spec, record, pars, options = spin_problem(as_coded)
    return fit(spec, record, pars, **options)


# Wall-collision test (Contact.m, getKC.m): the sphere runs at the wall 50 in ahead and bounces
# back; the video gives the time at each half-foot mark out and back.
WALL_DISTANCE = (50 / 12) / 3.28  # [m] 1.270 from the start, in Contact.m's feet (3.28 ft/m)
WALL_GRID = np.round(np.arange(5.0, 7.0 + 1e-9, 0.05), 2)  # getKC.m's k and c values


def wall_record() -> FlightRecord:
    """The wall test as a record: x [m] at the video times from 0 s; the initial speed is the
    mean of the first four finite differences (2.268 m/s), as ``Contact.m`` starts."""
    from airshipsim.io.records import FlightRecord

    table = video_table("wall")
    t, x = table["t"].to_numpy(), table["x"].to_numpy()
    data = pd.DataFrame({"time": t, "north": x})
    for c in ("east", "down", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"):
        data[c] = 0.0
    data.loc[0, "u"] = float(np.mean(np.diff(x[:5]) / np.diff(t[:5])))
    return FlightRecord("seed000-wall", data, "docs/papers 000.1, Contact.m")


def code_added_mass(spec: VehicleSpec) -> VehicleSpec:
    """``spec`` with Contact.m's "apparent mass" (8/3)(b/2)^3 = 0.29996 in surge, sway and heave
    (a volume used as a mass, docs/papers 000.4 item 3) instead of the potential-flow 0.2886 kg."""
    import dataclasses

    from airshipsim.vehicle.added_mass_spec import AddedMass

    # the sphere's envelope and diameter are typed Optional; AddedMass.matrix is typed
    # tuple | None but takes any (6, 6) array
    a = 8 / 3 * (0.5 * spec.envelope.diameter) ** 3  # type: ignore[union-attr, operator]
    matrix = np.diag([a, a, a, 0.0, 0.0, 0.0])
    return dataclasses.replace(spec, added_mass=AddedMass(method="explicit", matrix=matrix))  # type: ignore[arg-type]


def wall_forces(scenario: Mapping[str, Any]) -> list[WallContact]:
    """The sphere against the wall at ``WALL_DISTANCE`` (normal south) with
    ``scenario["contact"]`` (a ``ContactParameters``): the estimation's ``forces`` hook."""
    from airshipsim.forces.contact import WallContact
    from airshipsim.forces.contact_geometry import make_walls, plane, sphere_shape, stack_shapes

    shape = stack_shapes([sphere_shape(0.5 * 0.965447154)])
    walls = make_walls(plane((WALL_DISTANCE, 0.0, 0.0), (-1.0, 0.0, 0.0)))
    return [WallContact(shape, walls, scenario["contact"])]


def wall_problem(
    as_coded: bool = True,
) -> tuple[VehicleSpec, FlightRecord, list[Parameter], dict[str, Any]]:
    """``(spec, record, parameters, options)`` of the wall calibration for ``fit`` and
    ``grid_search``: ``contact.k``, ``contact.c`` of the calibration law in [5, 7].

    ``as_coded=True`` is ``Contact.m``: forward Euler at 0.01 s and its apparent mass; else RK4
    at 0.01 s and the preset's 0.2886 kg. The cost is ``sum (x_video - x_sim)^2`` at the video
    times (``Contact.m`` multiplies it by constants, which does not move the optimum).
    """
    from airshipsim.analysis.estimation import Parameter
    from airshipsim.forces.contact import ContactParameters
    from airshipsim.vehicle import load_vehicle

    spec, options = _physics(load_vehicle("micro_sphere"), as_coded)
    contact = ContactParameters(k=6.0, c=6.0, law="seed000_calibration")  # type: ignore[arg-type]
    pars = [Parameter("contact.k", 5.0, 7.0), Parameter("contact.c", 5.0, 7.0)]
    options.update(channels=("north",), scenario={"contact": contact}, forces=wall_forces)
    return spec, wall_record(), pars, options


def fit_wall(as_coded: bool = True) -> FitResult:
    """k and c of the wall test by least squares with JAX Jacobians from (6, 6)."""
    from airshipsim.analysis.estimation import fit

    spec, record, pars, options = wall_problem(as_coded)
    return fit(spec, record, pars, **options)


# The calibrations runnable by name: problem and the grid of the paper's search (getKC.m's
# for the wall; R0-2's 0.0025 steps for the spin; 0.0025 in C_D for the push).
CALIBRATIONS = {
    "seed000-push": (push_problem, (np.round(np.arange(0.05, 0.3 + 1e-9, 0.0025), 4),)),
    "seed000-spin": (
        spin_problem,
        (
            np.round(np.arange(0.03, 0.06 + 1e-9, 0.0025), 4),
            np.round(np.arange(0.005, 0.05 + 1e-9, 0.0025), 4),
        ),
    ),  # fmt: skip
    "seed000-wall": (wall_problem, (WALL_GRID, WALL_GRID)),
}
AS_CODED_DEFAULT = {"seed000-push": False, "seed000-spin": False, "seed000-wall": True}


@overload
def calibrate(
    name: str, method: Literal["gradient"] = ..., as_coded: bool | None = ...
) -> tuple[FitResult, None]: ...
@overload
def calibrate(
    name: str, method: Literal["grid"], as_coded: bool | None = ...
) -> tuple[FitResult, GridResult]: ...
@overload
def calibrate(
    name: str, method: str = ..., as_coded: bool | None = ...
) -> tuple[FitResult, GridResult | None]: ...
def calibrate(
    name: str, method: str = "gradient", as_coded: bool | None = None
) -> tuple[FitResult, GridResult | None]:
    """Run a seed 000 calibration by name (``CALIBRATIONS``): ``(FitResult, GridResult or
    None)``. ``method`` is ``"gradient"`` or ``"grid"``; ``as_coded`` (default per test,
    ``AS_CODED_DEFAULT``) takes the paper code's Euler integrator and apparent mass."""
    from airshipsim.analysis.estimation import fit, grid_search

    if name not in CALIBRATIONS:
        raise ValueError(f"no calibration {name!r}; the bundled ones are {list(CALIBRATIONS)}")
    if method not in ("gradient", "grid"):
        raise ValueError(f"method must be 'gradient' or 'grid', got {method!r}")
    problem, grids = CALIBRATIONS[name]
    spec, record, pars, options = problem(AS_CODED_DEFAULT[name] if as_coded is None else as_coded)
    if method == "grid":
        return grid_search(spec, record, pars, grids, result=True, **options)
    return fit(spec, record, pars, **options), None
