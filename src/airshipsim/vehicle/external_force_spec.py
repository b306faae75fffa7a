"""``[[external_forces]]``: forces at a point along a direction (JSBSim's external reactions)."""

from __future__ import annotations

from dataclasses import dataclass

from airshipsim.vehicle.validation import SpecError, as_choice, as_float, as_vector3

__all__ = ["ExternalForce", "EXTERNAL_FRAMES"]

EXTERNAL_FRAMES = ("body", "local", "wind")


@dataclass(frozen=True)
class ExternalForce:
    """``[[external_forces]]``: ``F = magnitude x direction`` at ``position``.

    Attributes
    ----------
    name : str
        Label (``force_<name>`` in the outputs; the input ``force_<name>`` [N] without
        ``magnitude``).
    position : (3,)
        Point of application, datum frame [m].
    direction : (3,)
        Direction (normalized) in ``frame``: ``"body"`` axes, ``"local"`` north-east-down,
        or ``"wind"`` axes (x along the air-relative velocity of the CG) [-].
    frame : str
        ``"body"``, ``"local"`` or ``"wind"``.
    magnitude : str, optional
        A JSBSim ``<function>`` of properties (docs/jsbsim.md, "Aerodynamics") giving the
        magnitude [lbf]; without it the magnitude is an input [N].
    constants : dict, optional
        ``{property: value}`` the function reads, in the property's JSBSim unit.
    """

    name: str
    position: tuple
    direction: tuple
    frame: str = "body"
    magnitude: str | None = None
    constants: dict | None = None

    def __post_init__(self) -> None:
        t = f"external_forces.{self.name}"
        if not isinstance(self.name, str) or not self.name.strip():
            raise SpecError("external_forces", "name", f"must be a name, got {self.name!r}")
        object.__setattr__(self, "position", as_vector3(t, "position", self.position))
        direction = as_vector3(t, "direction", self.direction)
        if not any(direction):
            raise SpecError(t, "direction", "must not be the zero vector")
        object.__setattr__(self, "direction", direction)
        as_choice(t, "frame", self.frame, EXTERNAL_FRAMES)
        if self.magnitude is not None and (
            not isinstance(self.magnitude, str) or "<function" not in self.magnitude
        ):
            raise SpecError(t, "magnitude", "must be a JSBSim <function> element, as text")
        if self.constants is not None:
            constants = {k: as_float(t, f"constants.{k}", v) for k, v in self.constants.items()}
            object.__setattr__(self, "constants", constants)
