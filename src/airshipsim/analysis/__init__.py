"""Analysis on the one right-hand side: trim (and, with the linear tools, linearization)."""

from .limits import input_limits
from .trim import TrimError, TrimResult, TrimVariable, default_trim_variables, trim

__all__ = [
    "trim",
    "TrimResult",
    "TrimVariable",
    "TrimError",
    "default_trim_variables",
    "input_limits",
]
