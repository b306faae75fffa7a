"""airshipsim: flight dynamics of airships and blimps.

Public API (DESIGN.md §6)::

    import airshipsim as asim
    spec = asim.load_vehicle("spheroid")
    model = asim.build_model(spec)
    traj = asim.simulate(model, duration=60.0, dt=0.01, initial=asim.InitialState(...))

JAX runs in float64: ``jax_enable_x64`` is switched on here, before any array is made.
"""

import jax

jax.config.update("jax_enable_x64", True)

from . import analysis, control, frames, plotting  # noqa: E402
from .analysis import (  # noqa: E402
    LinearModel,
    Mode,
    TrimError,
    TrimResult,
    TrimVariable,
    linearize,
    modes,
    trim,
)
from .batch import BatchTrajectory, simulate_batch, stack_models  # noqa: E402
from .control import (  # noqa: E402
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
from .dynamics import coriolis_force, coriolis_matrix, derivatives, wrenches  # noqa: E402
from .environment import (  # noqa: E402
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
from .fleet import FleetTrajectory, fleet_derivatives, simulate_fleet  # noqa: E402
from .forces import ExternalWrench, QuadraticDrag, heaviness  # noqa: E402
from .forces.contact import ContactParameters, contact_wrenches  # noqa: E402
from .inputs import Controller, InitialState, InputSchedule  # noqa: E402
from .model import Model, ModelOptions, build_model  # noqa: E402
from .simulate import SimulationDivergedWarning, integrate, simulate  # noqa: E402
from .trajectory import SimulationStatus, Trajectory  # noqa: E402
from .vehicle import (  # noqa: E402
    SpecError,
    VehicleFileError,
    VehicleSpec,
    added_mass,  # noqa: E402
    dump_vehicle,
    load_vehicle,
    load_vehicle_text,
    preset_names,
    save_vehicle,
)

__version__ = "0.1.0"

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
    "analysis",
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
]

from . import animation  # noqa: E402
from .scenario import Scenario, ScenarioError, load_scenario, run_scenario  # noqa: E402

__all__ += ["animation", "Scenario", "ScenarioError", "load_scenario", "run_scenario"]
