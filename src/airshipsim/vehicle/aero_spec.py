"""``[[aerodynamics]] model = "hull_fin"`` and ``[control_surfaces]``: the tables that build the
geometric aerodynamic model of ``forces/aerodynamics/hull_fin.py``.

Defaults: the generic coefficients of Mueller, Paluszek & Zhao (2004) as tabulated for the
UETT (docs/papers 002.2, Table 4); lift slopes and flap effectiveness from the fin geometry
unless given; efficiencies 1 (the UETT file sets the paper's 0.29 and 1.19).
"""

from __future__ import annotations

from dataclasses import dataclass

from airshipsim.vehicle.validation import (
    MAX_STRIPS,
    SpecError,
    as_choice,
    as_count,
    as_float,
    as_vector3,
)

__all__ = [
    "ConstantDrag",
    "HullFin",
    "ControlSurfaces",
    "SimpleAero",
    "SURFACE_MODES",
    "SIMPLE_MODELS",
    "JSBSimAerodynamics",
]

SURFACE_MODES = ("mixed", "individual")


def _set(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)


@dataclass(frozen=True, slots=True)
class ConstantDrag:
    """``[aerodynamics] model = "constant_drag"``: isotropic quadratic drag.

    ``F = -0.5 rho |v_r| v_r S C_D`` at ``point``, opposite to the air-relative velocity of the
    point; no lift, side force or moment about that point (NESC check case 4; seed 000 eq. 6-7
    with ``S = Vol^(2/3)``).

    Attributes
    ----------
    reference_area : float
        Reference area S [m^2].
    drag_coefficient : float
        C_D [-].
    point : tuple of 3 float, optional
        Where the drag acts, datum frame [m]; default the centre of volume, or the CG
        without an envelope.
    """

    reference_area: float
    drag_coefficient: float
    model: str = "constant_drag"
    point: tuple | None = None

    def __post_init__(self) -> None:
        t = "aerodynamics"
        as_choice(t, "model", self.model, ("constant_drag",))
        _set(self, "reference_area", as_float(t, "reference_area", self.reference_area, minimum=0))
        _set(
            self,
            "drag_coefficient",
            as_float(t, "drag_coefficient", self.drag_coefficient, minimum=0.0),
        )
        if self.point is not None:
            _set(self, "point", as_vector3(t, "point", self.point))


@dataclass(frozen=True)
class HullFin:
    """``[[aerodynamics]] model = "hull_fin"``: hull, fins, gondola and surfaces from geometry.

    Attributes
    ----------
    hull_efficiency : ``eta_k`` of the potential-flow hull terms [-]
    hull_k1, hull_k2 : axial and transverse added-mass factors ``k1 <= k2`` of
        ``K_h = (k2 - k1) eta_k`` [-], both or neither; default Lamb's for the prolate
        spheroid of the hull's fineness (a paper's table may give its own, as seed 002's
        Table 4 does)
    fin_efficiency : ``eta_f`` of the fin lift and flap terms [-]
    x0 : end of the potential-flow region, station aft of the nose [m]; default
        ``0.378 L + 0.527 x1`` with ``x1`` the station of the steepest area decrease
        (Jones & DeLaurier 1983, Li et al. 2011), or the fin root leading edge if earlier
    cd_hull_axial, cd_hull_cross : ``C_Dh0``, ``C_Dch`` [-]
    cd_fin_skin, cd_fin_cross : ``C_Df0``, ``C_Dcf`` [-]
    cd_gondola_axial, cd_gondola_cross : ``C_Dg0``, ``C_Dcg`` [-]
    fin_lift_slope : ``(dC_L/d alpha)_f`` [1/rad]; default Helmbold's low-aspect-ratio value
        of a fin pair
    flap_lift_slope : ``(dC_L/d delta)_f`` [1/rad]; default the lift slope times Glauert's
        thin-airfoil flap effectiveness of ``[fins] control_surface_fraction``
    fin_stall_deg : incidence where the fin lift fades [deg]
    potential_moment : ``"jones_delaurier"`` (hull Munk moment truncated at ``x0``; the ideal
        one in ``C_A`` is taken out) or ``"added_mass"`` (only the ideal moment of ``C_A``)
    n_strips : crossflow strips along ``[x0, L]``
    """

    model: str = "hull_fin"
    hull_efficiency: float = 1.0
    hull_k1: float | None = None
    hull_k2: float | None = None
    fin_efficiency: float = 1.0
    x0: float | None = None
    cd_hull_axial: float = 0.025
    cd_hull_cross: float = 0.5
    cd_fin_skin: float = 0.006
    cd_fin_cross: float = 1.0
    cd_gondola_axial: float = 0.01
    cd_gondola_cross: float = 1.0
    fin_lift_slope: float | None = None
    flap_lift_slope: float | None = None
    fin_stall_deg: float = 20.0
    potential_moment: str = "jones_delaurier"
    n_strips: int = 12

    def __post_init__(self):
        t = "aerodynamics"
        as_choice(t, "model", self.model, ("hull_fin",))
        for key in (
            "hull_efficiency",
            "fin_efficiency",
            "cd_hull_axial",
            "cd_hull_cross",
            "cd_fin_skin",
            "cd_fin_cross",
            "cd_gondola_axial",
            "cd_gondola_cross",
        ):
            _set(self, key, as_float(t, key, getattr(self, key), minimum=0.0))
        for key in ("hull_k1", "hull_k2", "x0", "fin_lift_slope", "flap_lift_slope"):
            if getattr(self, key) is not None:
                _set(self, key, as_float(t, key, getattr(self, key), minimum=0.0))
        if (self.hull_k1 is None) != (self.hull_k2 is None):
            raise SpecError(t, "hull_k1", "give both hull_k1 and hull_k2, or neither (Lamb's)")
        if self.hull_k1 is not None and self.hull_k2 < self.hull_k1:
            raise SpecError(
                t, "hull_k2", f"must be at least hull_k1 = {self.hull_k1}, got {self.hull_k2}"
            )
        stall = as_float(t, "fin_stall_deg", self.fin_stall_deg, minimum=0.0, strictly=True)
        if stall > 90.0:
            raise SpecError(t, "fin_stall_deg", f"must be at most 90 deg, got {stall}")
        _set(self, "fin_stall_deg", stall)
        as_choice(t, "potential_moment", self.potential_moment, ("jones_delaurier", "added_mass"))
        as_count(t, "n_strips", self.n_strips, 2, MAX_STRIPS)


@dataclass(frozen=True)
class ControlSurfaces:
    """``[control_surfaces]``: the movable parts of the fins and how they are commanded.

    Attributes
    ----------
    mode : ``"mixed"``: inputs ``elevator``, ``rudder``, ``aileron`` [rad] (elevator trailing
        edge down, rudder trailing edge left, aileron as in docs/papers 002.1);
        ``"individual"``: one input per fin surface, named after the fin [rad]
    max_deflection_deg : deflection limit of every surface [deg]
    """

    mode: str = "mixed"
    max_deflection_deg: float = 25.0

    def __post_init__(self) -> None:
        as_choice("control_surfaces", "mode", self.mode, SURFACE_MODES)
        limit = as_float(
            "control_surfaces",
            "max_deflection_deg",
            self.max_deflection_deg,
            minimum=0.0,
            strictly=True,
        )
        if limit > 90.0:
            raise SpecError("control_surfaces", "max_deflection_deg", f"must be <= 90, got {limit}")
        _set(self, "max_deflection_deg", limit)


@dataclass(frozen=True)
class JSBSimAerodynamics:
    """``[[aerodynamics]] model = "jsbsim"``: a JSBSim ``<aerodynamics>`` section, evaluated
    by ``forces/aerodynamics/jsbsim_aero.py`` (docs/jsbsim.md, "Aerodynamics").

    Attributes
    ----------
    file : an XML file holding ``<aerodynamics>`` (or an ``<fdm_config>`` with one), in the
        vehicle file's folder
    reference_area : S [m^2], JSBSim's ``metrics/Sw-sqft``
    span : b [m], ``metrics/bw-ft``
    chord : c [m], ``metrics/cbarw-ft``
    aerorp : (3,) the aerodynamic reference point, datum frame [m]
    cg : (3,) where the air data are taken and ``apply_at_cg`` forces act, datum frame [m];
        default the vehicle's CG (JSBSim's choice)
    controls : ``{property: input name}``: the property read from that input, the input in
        SI units (a ``...-deg`` property from an input in rad, ``...-psf`` from Pa)
    constants : ``{property: value}`` in the property's JSBSim unit; they replace the values
        the file declares (``<property value=...>``)
    pressure_offsets : ``{property: offset [lbf/ft^2]}``: pressures that follow the ambient,
        ``atmosphere/P-psf + offset`` (a slack gas cell's ``buoyant_forces/gas-cell/pressure-psf``:
        0)
    name : label of the contribution in the outputs (``aero_<name>``; default ``aero_jsbsim``)
    """

    file: str
    reference_area: float
    span: float
    chord: float
    aerorp: tuple
    model: str = "jsbsim"
    cg: tuple | None = None
    controls: dict | None = None
    constants: dict | None = None
    name: str | None = None
    pressure_offsets: dict | None = None

    def __post_init__(self) -> None:
        t = "aerodynamics"
        as_choice(t, "model", self.model, ("jsbsim",))
        if self.pressure_offsets is not None:
            offsets = {
                k: as_float(t, f"pressure_offsets.{k}", v) for k, v in self.pressure_offsets.items()
            }
            _set(self, "pressure_offsets", offsets)
        if not isinstance(self.file, str) or not self.file:
            raise SpecError(t, "file", f"must be a file name, got {self.file!r}")
        for key in ("reference_area", "span", "chord"):
            _set(self, key, as_float(t, key, getattr(self, key), minimum=0.0, strictly=True))
        _set(self, "aerorp", as_vector3(t, "aerorp", self.aerorp))
        if self.cg is not None:
            _set(self, "cg", as_vector3(t, "cg", self.cg))
        for key, value in (self.controls or {}).items():
            if not isinstance(value, str) or not value.strip():
                raise SpecError(t, f"controls.{key}", f"must be an input name, got {value!r}")
        constants = {}
        for key, value in (self.constants or {}).items():
            constants[key] = as_float(t, f"constants.{key}", value)
        if self.constants is not None:
            _set(self, "constants", constants)
        if self.name is not None and (not isinstance(self.name, str) or not self.name):
            raise SpecError(t, "name", f"must be a non-empty string, got {self.name!r}")


SIMPLE_MODELS = ("sphere", "coefficients", "derivatives", "table")


@dataclass(frozen=True)
class SimpleAero:
    """``[[aerodynamics]] model = "sphere" | "coefficients" | "derivatives" | "table"``.

    Attributes
    ----------
    model : str
        ``"sphere"`` (seed 000: drag with ``Vol^(2/3)`` and spin yaw damping),
        ``"coefficients"`` (seed 001 expansion C_X1 ... C_N4, dimensional),
        ``"derivatives"`` (stability derivatives with reference area, span, chord),
        ``"table"`` (coefficients against alpha, beta [, Mach] from a CSV file).
    parameters : dict
        Keyword arguments of the model: sphere ``drag_coefficient``,
        ``yaw_damping_coefficient``, ``spin_damping_all_axes``, ``drag_curve = "morrison"``;
        coefficients ``C_X1 = ...``; derivatives ``reference_area``, ``span``, ``chord``,
        ``v_min``, ``coefficients = {C_m_q = ...}``; table ``file`` (a path, relative to the
        working directory), ``reference_area``, ``reference_length``.
    point : (3,) reference point in the datum frame [m]; default the centre of volume (CG
        without an envelope).
    controls : bool
        ``coefficients`` / ``derivatives``: read ``elevator``, ``rudder``, ``aileron`` inputs
        [rad] (shared with ``[control_surfaces]`` mixed inputs when both exist).
    """

    model: str
    parameters: dict | None = None
    point: tuple | None = None
    controls: bool = False

    def __post_init__(self) -> None:
        as_choice("aerodynamics", "model", self.model, SIMPLE_MODELS)
        if self.parameters is not None and not isinstance(self.parameters, dict):
            raise SpecError("aerodynamics", "parameters", "must be a table of model parameters")
        _set(self, "parameters", dict(self.parameters or {}))
        for key, value in (self.parameters or {}).items():
            _check_parameter("aerodynamics", f"parameters.{key}", value)
        if self.point is not None:
            from airshipsim.vehicle.validation import as_vector3

            _set(self, "point", as_vector3("aerodynamics", "point", self.point))
        if self.controls and self.model not in ("coefficients", "derivatives"):
            raise SpecError(
                "aerodynamics",
                "controls",
                f"model '{self.model}' reads no control inputs (coefficients and derivatives do)",
            )


_TEXT_PARAMETERS = ("drag_curve", "file")
_SWITCH_PARAMETERS = ("spin_damping_all_axes",)


def _check_parameter(table: str, key: str, value: object) -> None:
    """A simple model's parameter: a number, or a table of numbers (``coefficients``), except
    the named text (``file``, ``drag_curve``) and switch (``spin_damping_all_axes``) ones.
    Drag and damping coefficients are >= 0 (a negative one feeds the motion energy)."""
    name = key.rsplit(".", 1)[-1]
    if name in _TEXT_PARAMETERS:
        if not isinstance(value, str):
            raise SpecError(table, key, f"must be a string, got {value!r}")
    elif name in _SWITCH_PARAMETERS:
        if not isinstance(value, bool):
            raise SpecError(table, key, f"must be true or false, got {value!r}")
    elif isinstance(value, dict):
        for inner, item in value.items():
            _check_parameter(table, f"{key}.{inner}", item)
    else:
        negative_is_nonsense = name.endswith(("drag_coefficient", "damping_coefficient"))
        as_float(table, key, value, minimum=0.0 if negative_is_nonsense else None)
