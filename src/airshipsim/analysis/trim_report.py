"""Why a trim failed (the limits reached, the residual left, the largest trimmable airspeed),
and the cruise airspeed derived from the largest one."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airshipsim.analysis.limits import input_limits
from airshipsim.analysis.trim_variables import variable_unit

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping, Sequence
    from typing import Protocol

    from airshipsim.analysis.trim_variables import TrimVariable
    from airshipsim.core.model import Model

    class _TrimOutcome(Protocol):
        """What ``failure_message`` reads of a ``TrimResult`` (not imported: ``trim`` imports
        this module)."""

        @property
        def residual_norm(self) -> float: ...
        @property
        def residual(self) -> Mapping[str, float]: ...
        @property
        def active(self) -> Mapping[str, str]: ...


__all__ = ["failure_message", "largest_airspeed", "cruise_search", "CRUISE_FRACTION"]

CRUISE_FRACTION = 0.5
"""The default (cruise) airspeed as a fraction of the largest level-trim airspeed [-]: far
from that limit the trim and the linear model have margin on every input."""

_FIRST_TRIED = 1.0  # [m/s]; the cruise search doubles the airspeed from here ...
_LARGEST_TRIED = 128.0  # [m/s] ... up to here
_CRUISE_REL_TOL = 0.01  # of the largest airspeed: a default needs no more digits


def failure_message(
    result: _TrimOutcome,
    model: Model,
    kind: str,
    variables: Sequence[TrimVariable],
    trims_at: Callable[[float], bool],
    airspeed: float,
) -> str:
    """The message of a failed trim: limits reached, residual left, largest airspeed.

    ``trims_at(v)`` says whether the same trim succeeds at airspeed ``v`` [m/s] (the largest
    such airspeed is searched for when the power ran out).
    """
    condition = f"{kind} flight at {airspeed:g} m/s" if kind != "hover" else "hover"
    parts = [f"no trim for {condition} (residual {result.residual_norm:.3g})"]
    limits = input_limits(model)
    reached: dict[tuple[str, float, str], list[str]] = {}
    for name, side in result.active.items():
        if name in limits:
            bound = limits[name][1 if side == "upper" else 0]
            what = "thrust" if name.startswith("thrust_") else name
            reached.setdefault((what, bound, variable_unit(name)), []).append(name)
        elif name not in model.input_names and not any(name == v.name for v in variables):
            parts.append(f"{name} at its {side} bound")
    for (what, bound, unit), members in reached.items():
        parts.append(
            f"{what} limit {bound:g} {unit} reached ({', '.join(members)})".replace(" )", ")")
        )
    saturated_power = any(
        side == "upper" and name.startswith(("thrust_", "speed_"))
        for name, side in result.active.items()
    )
    if len(parts) == 1:
        worst = sorted(result.residual.items(), key=lambda kv: -abs(kv[1]))[:3]
        shown = ", ".join(f"{k} = {v:.3g}" for k, v in worst if abs(v) > 0)
        free = ", ".join(v.name for v in variables) or "none"
        parts.append(f"the free variables ({free}) cannot balance {shown}")
    message = "; ".join(parts)
    if saturated_power and kind != "hover":
        v_max = largest_airspeed(trims_at, airspeed)
        if v_max is not None:
            message += f"; maximum {kind} airspeed is {v_max:.4g} m/s"
    return message


def largest_airspeed(
    ok: Callable[[float], bool], airspeed: float, rel_tol: float = 1e-4, iterations: int = 40
) -> float | None:
    """The largest airspeed [m/s] at which ``ok`` holds, below ``airspeed`` where it fails:
    bisection (to ``rel_tol`` of ``airspeed``) between a fraction of it that trims and it;
    None when even 1 % of it does not."""

    low = next((f * airspeed for f in (0.5, 0.2, 0.05, 0.01) if ok(f * airspeed)), None)
    if low is None:
        return None
    high = airspeed
    for _ in range(iterations):
        if high - low < rel_tol * high:
            break
        mid = 0.5 * (low + high)
        low, high = (mid, high) if ok(mid) else (low, mid)
    return low


def cruise_search(trims_at: Callable[[float], bool], name: str) -> float:
    """``CRUISE_FRACTION`` of the largest level-trim airspeed [m/s], rounded to 0.1 m/s.

    ``trims_at(v)`` says whether the vehicle ``name`` trims in level flight at ``v`` [m/s].
    The airspeed doubles from 1 m/s until the trim fails, then is bisected to 1 %. Raises
    ``ValueError`` when no airspeed from 0.01 m/s trims, or when every airspeed up to 128 m/s
    does (nothing limits the speed: no drag in the model, say), naming the vehicle.
    """
    high = _FIRST_TRIED
    while high < _LARGEST_TRIED and trims_at(high):
        high *= 2.0
    if high >= _LARGEST_TRIED and trims_at(high):
        raise ValueError(
            f"{name}: trims in level flight at every airspeed up to {high:g} m/s (nothing "
            "limits its speed: no drag?), so there is no cruise airspeed to default to; give "
            "an airspeed"
        )
    v_max = largest_airspeed(trims_at, high, rel_tol=_CRUISE_REL_TOL)
    if v_max is None:
        raise ValueError(
            f"{name}: no level trim at any airspeed from {0.01 * high:g} to {high:g} m/s, so "
            "there is no cruise airspeed to default to; give an airspeed, or trim in hover"
        )
    return max(round(CRUISE_FRACTION * v_max, 1), 0.1)
