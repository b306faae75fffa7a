"""Numerical guards, named once and used everywhere they are needed.

Physical constants live with the models that define them (the US 1976 atmosphere, standard
gravity); these are not physics: they keep a square root differentiable at zero and a
relative test from dividing by zero, without moving any result that is not at that zero.
"""

from __future__ import annotations

__all__ = ["SCALE_FLOOR", "SQRT_GUARD"]

#: Added to a squared speed before its square root [m^2/s^2]: ``sqrt(v.v + SQRT_GUARD)`` is
#: the speed to 1e-150 m/s, and its gradient stays finite when the air is still.
SQRT_GUARD = 1e-300

#: The smallest scale a relative tolerance divides by (a matrix of zeros, a zero interval).
SCALE_FLOOR = 1e-300
