"""Linear analysis: exact linearization, named linear models, modes, sweeps and root loci.

``linearize`` differentiates ``derivatives`` (the only right-hand side) with JAX; everything
else here works on the resulting NumPy ``LinearModel`` (docs/linear.md).
"""

from .linear_model import LATERAL_STATES, LONGITUDINAL_STATES, LinearModel
from .linearize import FORMS, linearize, operating_point, state_form
from .modes import INTEGRATOR_SHARE, PENDULUM_SHARE, ZERO_TOL, Mode, modes, modes_table
from .plots import plot_root_locus
from .sweep import mode_sweep

__all__ = [
    "FORMS",
    "INTEGRATOR_SHARE",
    "LATERAL_STATES",
    "LONGITUDINAL_STATES",
    "LinearModel",
    "Mode",
    "PENDULUM_SHARE",
    "ZERO_TOL",
    "linearize",
    "mode_sweep",
    "modes",
    "modes_table",
    "operating_point",
    "plot_root_locus",
    "state_form",
]
