"""``[[ground_contacts]]`` and ``[ground]``: points of the vehicle that touch the ground."""

from __future__ import annotations

from dataclasses import dataclass

from airshipsim.vehicle.validation import SpecError, as_float, as_vector3

__all__ = ["GroundContact", "Ground"]


@dataclass(frozen=True)
class GroundContact:
    """``[[ground_contacts]]``: a landing-gear wheel or a structure point (``forces/ground.py``).

    Attributes
    ----------
    name : str
        Label.
    position : (3,)
        The point, datum frame [m].
    spring : float
        Spring constant of the strut or structure [N/m], > 0.
    damping : float
        Damping constant [N s/m], >= 0.
    friction : float
        Friction coefficient [-] in every direction along the ground; with
        ``rolling_friction``, across the wheel only.
    rolling_friction : float, optional
        A wheel rolling along the body x axis: its friction along it [-].
    """

    name: str
    position: tuple
    spring: float
    damping: float = 0.0
    friction: float = 0.0
    rolling_friction: float | None = None

    def __post_init__(self) -> None:
        t = f"ground_contacts.{self.name}"
        if not isinstance(self.name, str) or not self.name.strip():
            raise SpecError("ground_contacts", "name", f"must be a name, got {self.name!r}")
        object.__setattr__(self, "position", as_vector3(t, "position", self.position))
        object.__setattr__(
            self, "spring", as_float(t, "spring", self.spring, minimum=0.0, strictly=True)
        )
        for key in ("damping", "friction", "rolling_friction"):
            if getattr(self, key) is not None:
                object.__setattr__(self, key, as_float(t, key, getattr(self, key), minimum=0.0))


@dataclass(frozen=True)
class Ground:
    """``[ground]``: the flat ground the contact points touch.

    Attributes
    ----------
    altitude : float
        Altitude of the ground [m] (default 0).
    slip_speed : float
        Slip speed below which friction is viscous [m/s] (default 1e-3; ``forces/ground.py``:
        a parked vehicle creeps at about this speed under a tangential load).
    """

    altitude: float = 0.0
    slip_speed: float = 1e-3

    def __post_init__(self) -> None:
        object.__setattr__(self, "altitude", as_float("ground", "altitude", self.altitude))
        speed = as_float("ground", "slip_speed", self.slip_speed, minimum=0.0, strictly=True)
        object.__setattr__(self, "slip_speed", speed)
