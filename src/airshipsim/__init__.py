"""airshipsim: flight dynamics of airships and blimps.

Public API (docs/architecture.md, "Public API")::

    import airshipsim as asim
    spec = asim.load_vehicle("spheroid")
    model = asim.build_model(spec)
    traj = asim.simulate(model, duration=60.0, dt=0.01, initial=asim.InitialState(...))

JAX runs in float64: ``jax_enable_x64`` is switched on here, before any array is made.
"""

import jax

jax.config.update("jax_enable_x64", True)

# ruff: noqa: E402  (the imports follow the float64 switch on purpose)
from airshipsim import analysis, control, frames, scale
from airshipsim.analysis import (
    LinearModel,
    Mode,
    TrimError,
    TrimResult,
    TrimVariable,
    linearize,
    modes,
    trim,
)
from airshipsim.build.check import check_vehicle
from airshipsim.build.model import build_model
from airshipsim.config.run import Scenario, ScenarioError, load_scenario, run_scenario
from airshipsim.control import (
    PID,
    AltitudeHold,
    Autopilot,
    FunctionController,
    HeadingHold,
    LQRController,
    ScheduledLQR,
    VelocityHold,
    WaypointPD,
    lqr_gain,
)
from airshipsim.core.controller import Controller
from airshipsim.core.dynamics import coriolis_force, coriolis_matrix, derivatives, wrenches
from airshipsim.core.model import Model, ModelOptions
from airshipsim.environment import (
    CALM,
    Air,
    ConstantDensityAtmosphere,
    ConstantGravity,
    DiscreteGust,
    DrydenTurbulence,
    Environment,
    FunctionWind,
    InverseSquareGravity,
    LinearShear,
    LogProfile,
    PowerLawProfile,
    StandardAtmosphere,
    SteadyWind,
    SumWind,
    UniformWind,
    Wind,
    dryden_parameters,
    isa,
)
from airshipsim.fleet.simulate import fleet_derivatives, simulate_fleet
from airshipsim.fleet.trajectory import FleetTrajectory
from airshipsim.forces import ExternalWrench, QuadraticDrag, heaviness
from airshipsim.forces.contact import ContactParameters, contact_wrenches
from airshipsim.sim.batch import BatchTrajectory, simulate_batch, stack_models
from airshipsim.sim.inputs import InitialState, InputSchedule
from airshipsim.sim.simulate import SimulationDivergedWarning, integrate, simulate
from airshipsim.sim.trajectory import SimulationStatus, Trajectory
from airshipsim.vehicle import (
    SpecError,
    VehicleFileError,
    VehicleSpec,
    added_mass,
    dump_vehicle,
    load_vehicle,
    load_vehicle_text,
    preset_names,
    save_vehicle,
)
from airshipsim.viz import animation
from airshipsim.viz import plots as plotting

__version__ = "0.2.0"

__all__ = [
    "analysis",
    "trim",
    "TrimResult",
    "TrimError",
    "TrimVariable",
    "PID",
    "AltitudeHold",
    "Autopilot",
    "FunctionController",
    "HeadingHold",
    "LQRController",
    "ScheduledLQR",
    "VelocityHold",
    "WaypointPD",
    "control",
    "lqr_gain",
    "CALM",
    "DiscreteGust",
    "DrydenTurbulence",
    "LinearShear",
    "LogProfile",
    "PowerLawProfile",
    "SumWind",
    "dryden_parameters",
    "added_mass",
    "Air",
    "BatchTrajectory",
    "ConstantDensityAtmosphere",
    "ConstantGravity",
    "Controller",
    "Environment",
    "ExternalWrench",
    "FunctionWind",
    "InitialState",
    "InputSchedule",
    "InverseSquareGravity",
    "LinearModel",
    "Mode",
    "Model",
    "ModelOptions",
    "QuadraticDrag",
    "SimulationDivergedWarning",
    "SimulationStatus",
    "SpecError",
    "StandardAtmosphere",
    "SteadyWind",
    "Trajectory",
    "UniformWind",
    "VehicleFileError",
    "VehicleSpec",
    "Wind",
    "build_model",
    "check_vehicle",
    "coriolis_force",
    "coriolis_matrix",
    "derivatives",
    "dump_vehicle",
    "frames",
    "heaviness",
    "plotting",
    "integrate",
    "isa",
    "load_vehicle",
    "linearize",
    "load_vehicle_text",
    "modes",
    "preset_names",
    "save_vehicle",
    "simulate",
    "simulate_batch",
    "stack_models",
    "wrenches",
    "ContactParameters",
    "contact_wrenches",
    "FleetTrajectory",
    "fleet_derivatives",
    "simulate_fleet",
    "animation",
    "Scenario",
    "ScenarioError",
    "load_scenario",
    "run_scenario",
    "scale",
]
