"""Axis floors for plots: which channels hold only round-off, and what range to give an axis.

One rule for every figure (matplotlib and plotly alike; this module imports neither): an
axis is never narrower than a stated physical floor, and a channel whose values all lie
within that floor of zero is left out of the plot and named instead ("phi, psi, r: 0").

The floor of a channel in a given unit is the larger of

- an absolute floor per display unit (``ROUND_OFF_FLOORS``): 1e-6 m, 1e-6 m/s, 1e-6 deg,
  1e-6 deg/s (and the same angles in rad, rad/s). That is three orders of magnitude below
  the finest measurement the simulator is compared with (motion capture resolves about
  0.1 mm, an IMU about 0.01 deg) and about seven above float64 round-off of the states it
  is applied to (2.2e-16 relative, so about 1e-13 m on a 1 km position);
- ``RELATIVE_FLOOR`` = 1e-9 of the panel's scale (its largest magnitude): round-off that
  accumulates over 1e4 integration steps stays near 1e-12 relative, three orders below it,
  and 1e-9 of a panel is a millionth of a pixel.

Units not in the table get ``DEFAULT_FLOOR`` (1e-6 of the unit: rotor speeds in rad/s,
thrust in N, surface deflections in rad are all resolved far more coarsely).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

__all__ = [
    "ROUND_OFF_FLOORS",
    "RELATIVE_FLOOR",
    "DEFAULT_FLOOR",
    "PanelChannels",
    "round_off_floor",
    "axis_span_floor",
    "meaningful_channels",
    "meaningful_panels",
    "DISPLAY_UNITS",
    "zero_note",
]

ROUND_OFF_FLOORS: dict[str, float] = {
    "m": 1e-6,
    "m/s": 1e-6,
    "deg": 1e-6,
    "deg/s": 1e-6,
    "rad": float(np.radians(1e-6)),
    "rad/s": float(np.radians(1e-6)),
}
RELATIVE_FLOOR = 1e-9

# Trajectory channel (SI) to (display unit, factor to that unit): angles and rates in degrees.
DISPLAY_UNITS: dict[str, tuple[str, float]] = {
    **dict.fromkeys(("north", "east", "down", "altitude"), ("m", 1.0)),
    **dict.fromkeys(("u", "v", "w"), ("m/s", 1.0)),
    **dict.fromkeys(("phi", "theta", "psi"), ("deg", float(np.degrees(1.0)))),
    **dict.fromkeys(("p", "q", "r"), ("deg/s", float(np.degrees(1.0)))),
    **dict.fromkeys(("q0", "q1", "q2", "q3"), ("-", 1.0)),
}
DEFAULT_FLOOR = 1e-6


def round_off_floor(unit: str, scale: float = 0.0) -> float:
    """Smallest meaningful span or magnitude [unit] of a channel shown in ``unit`` on a panel
    whose largest magnitude is ``scale`` [unit] (module docstring)."""
    absolute = ROUND_OFF_FLOORS.get(unit, DEFAULT_FLOOR)
    return max(absolute, RELATIVE_FLOOR * abs(float(scale)))


def _finite(values: npt.ArrayLike) -> np.ndarray:
    v = np.asarray(values, dtype=float).ravel()
    return v[np.isfinite(v)]


def axis_span_floor(
    values: npt.ArrayLike, unit: str, scale: float | None = None, min_span: float = 0.0
) -> tuple[float, float] | None:
    """The range to give an axis showing ``values`` [unit], or None to let the plotting
    library scale it from the data.

    The data's own range is kept when it spans at least the floor (``round_off_floor(unit,
    scale)``, ``scale`` defaulting to the largest magnitude of the values) and ``min_span``
    [unit] (a 3-D view passes a fraction of its largest extent, so that its axes stay
    equal-ish). A narrower axis is widened about the data's centre to that span; when the
    data spans less than the floor (a constant plus round-off) the range is also at least
    10 % of the centre's magnitude, which is matplotlib's own margin for a constant series,
    so a constant reads the same whether its round-off is 0 or 1e-14.
    """
    v = _finite(values)
    if v.size == 0:
        return None
    lo, hi = float(v.min()), float(v.max())
    top = float(np.max(np.abs(v))) if scale is None else float(scale)
    floor = round_off_floor(unit, top)
    span = hi - lo
    need = max(floor, float(min_span))
    if span >= need:
        return None
    centre = 0.5 * (lo + hi)
    width = max(need, 0.1 * abs(centre)) if span < floor else need
    return centre - 0.5 * width, centre + 0.5 * width


@dataclass(frozen=True)
class PanelChannels:
    """What a panel shows: ``kept`` (channels with signal), ``zero`` (channels within the
    floor of zero, left out), ``limits`` (the axis range, or None: scale from the data) and
    ``floor`` [unit]."""

    kept: tuple[str, ...]
    zero: tuple[str, ...]
    limits: tuple[float, float] | None
    floor: float
    unit: str

    def note(self, reason: str = "") -> str:
        """The left-out channels as text, ``"phi, psi, r: 0 (symmetric flight)"``; empty
        when none is left out. Without a reason the floor is given."""
        return zero_note(self.zero, reason or f"|x| < {self.floor:.0e} {self.unit}")


def zero_note(names: Sequence[str], reason: str) -> str:
    """``"phi, psi, r: 0 (reason)"``; empty when ``names`` is empty."""
    return f"{', '.join(names)}: 0 ({reason})" if names else ""


def meaningful_channels(
    channels: Mapping[str, npt.ArrayLike], unit: str, min_span: float = 0.0
) -> PanelChannels:
    """Split the ``channels`` of one panel (name to values [unit], all on the same axis) into
    those that hold a signal and those that hold only round-off about zero.

    The panel's scale is its largest magnitude; a channel is left out when all its values
    are within ``round_off_floor(unit, scale)`` of zero. ``limits`` is ``axis_span_floor``
    of the kept channels together (``(-floor, floor)`` when none is kept).
    """
    data = {name: _finite(v) for name, v in channels.items()}
    scale = max((float(np.max(np.abs(v))) for v in data.values() if v.size), default=0.0)
    floor = round_off_floor(unit, scale)
    zero = tuple(n for n, v in data.items() if not v.size or float(np.max(np.abs(v))) < floor)
    kept = tuple(n for n in data if n not in zero)
    if kept:
        limits = axis_span_floor(np.concatenate([data[n] for n in kept]), unit, scale, min_span)
    else:
        half = max(floor, 0.5 * float(min_span))
        limits = (-half, half)
    return PanelChannels(kept, zero, limits, floor, unit)


def meaningful_panels(
    panels: Mapping[str, tuple[Mapping[str, npt.ArrayLike], str]],
) -> tuple[dict[str, tuple[float, float] | None], tuple[str, ...]]:
    """Panels of several series each (``name: ({series: values}, unit)``, e.g. flight and
    model of one channel): ``(kept, zero)``, ``kept`` the panels in which some series holds
    a signal, each with its axis range (``axis_span_floor`` of all its series, or None), and
    ``zero`` the names of the panels in which every series is within the floor of zero
    (``meaningful_channels``), to be left out and named."""
    kept: dict[str, tuple[float, float] | None] = {}
    zero = []
    for name, (series, unit) in panels.items():
        if meaningful_channels(series, unit).kept:
            kept[name] = axis_span_floor(
                np.concatenate([_finite(v) for v in series.values()]), unit
            )
        else:
            zero.append(name)
    return kept, tuple(zero)
