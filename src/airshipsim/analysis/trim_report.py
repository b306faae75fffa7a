"""Why a trim failed: the limits reached, the residual left, the largest trimmable airspeed."""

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


__all__ = ["failure_message"]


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
        v_max = _largest_airspeed(trims_at, airspeed)
        if v_max is not None:
            message += f"; maximum {kind} airspeed is {v_max:.4g} m/s"
    return message


def _largest_airspeed(
    ok: Callable[[float], bool], airspeed: float, iterations: int = 40
) -> float | None:
    """Bisection on the airspeed between a trimmable fraction of it and it [m/s]."""

    low = next((f * airspeed for f in (0.5, 0.2, 0.05, 0.01) if ok(f * airspeed)), None)
    if low is None:
        return None
    high = airspeed
    for _ in range(iterations):
        if high - low < 1e-4 * high:
            break
        mid = 0.5 * (low + high)
        low, high = (mid, high) if ok(mid) else (low, mid)
    return low
