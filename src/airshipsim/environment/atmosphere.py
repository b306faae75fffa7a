"""U.S. Standard Atmosphere 1976 from -2 km to 86 km geometric altitude, in JAX.

Assumptions
-----------
* Input is GEOMETRIC altitude h [m]. The standard's seven layers are defined in
  GEOPOTENTIAL altitude H = r0 h / (r0 + h) [m'], r0 = 6 356 766 m, so the
  tropopause (H = 11 km') lies at h = 11.019 km.
* In each layer the molecular-scale temperature T_M is linear in H; pressure solves
  the hydrostatic equation exactly in H (g0 constant). Base pressures come from the
  layer equations with the standard's R* = 8.31432 J/(mol K), M0 = 28.9644 g/mol.
  Below 0 m the first layer is extended, as in the standard.
* From 80 to 86 km the kinetic temperature is T = T_M M/M0 with the standard's
  Table 8 (interpolated linearly); density p M0/(R* T_M) and speed of sound
  sqrt(gamma R* T_M / M0) use T_M, as in the standard. Below 80 km T = T_M.
* Dry perfect gas, gamma = 1.4; Sutherland viscosity from T.
* ISA+dT: temperature T_std + dT, pressure unchanged, density and speed of sound
  from the perfect-gas law at the offset temperature.
* Pure jax.numpy, vectorized, traceable by jit/vmap/grad. Only :func:`isa` checks
  the range, and only for concrete input; otherwise the end layers are extended.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, TypeVar

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

if TYPE_CHECKING:
    from jax.typing import ArrayLike

EARTH_RADIUS = 6356766.0  # r0 [m], the standard's effective Earth radius
G0 = 9.80665  # standard gravity [m/s^2]
R_STAR = 8.31432  # universal gas constant as in the 1976 standard [J/(mol K)]
MOLAR_MASS_SEA_LEVEL = 0.0289644  # M0 [kg/mol]
R_AIR = R_STAR / MOLAR_MASS_SEA_LEVEL  # 287.0531 [J/(kg K)] (ICAO's 287.05287 has M0=28.96442)
GAMMA = 1.4  # ratio of specific heats [-]
SUTHERLAND_BETA = 1.458e-6  # [kg/(m s K^0.5)]
SUTHERLAND_S = 110.4  # Sutherland's constant [K]
T_SEA_LEVEL = 288.15  # [K]
P_SEA_LEVEL = 101325.0  # [Pa]
MIN_ALTITUDE = -2000.0  # lowest valid geometric altitude [m]
MAX_ALTITUDE = 86000.0  # highest valid geometric altitude [m]

LAYER_BASE_ALTITUDE = np.array([0.0, 11.0, 20.0, 32.0, 47.0, 51.0, 71.0]) * 1e3  # H_b [m']
LAYER_LAPSE_RATE = np.array([-6.5, 0.0, 1.0, 2.8, 0.0, -2.8, -2.0]) * 1e-3  # L_b [K/m']

# Table 8 of the standard: M/M0 against geometric altitude [m], 80 to 86 km.
MOLECULAR_WEIGHT_ALTITUDE = np.arange(80000.0, 86001.0, 500.0)
MOLECULAR_WEIGHT_RATIO = np.array(
    [1.0, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
     0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579]
)  # fmt: skip


def _layer_base_values() -> tuple[np.ndarray, np.ndarray]:
    """Base temperature [K] and pressure [Pa] of each layer, from the layer equations."""
    temperature, pressure = [T_SEA_LEVEL], [P_SEA_LEVEL]
    for dh, lapse in zip(np.diff(LAYER_BASE_ALTITUDE), LAYER_LAPSE_RATE[:-1], strict=True):
        t_b, p_b = temperature[-1], pressure[-1]
        t_top = t_b + lapse * dh
        if lapse == 0.0:
            pressure.append(p_b * np.exp(-G0 * dh / (R_AIR * t_b)))
        else:
            pressure.append(p_b * (t_b / t_top) ** (G0 / (R_AIR * lapse)))
        temperature.append(t_top)
    return np.array(temperature), np.array(pressure)


LAYER_BASE_TEMPERATURE, LAYER_BASE_PRESSURE = _layer_base_values()

# An altitude or a temperature: a float, a NumPy or a JAX array, returned as the same kind.
_Value = TypeVar("_Value", float, np.ndarray, jax.Array)


class Air(eqx.Module):
    """Air state; every field is an array of the altitude's shape.

    Attributes
    ----------
    temperature : jax.Array
        Kinetic temperature [K].
    pressure : jax.Array
        Static pressure [Pa].
    density : jax.Array
        Density [kg/m^3].
    speed_of_sound : jax.Array
        Speed of sound [m/s].
    viscosity : jax.Array
        Dynamic viscosity [Pa s].
    """

    temperature: jax.Array
    pressure: jax.Array
    density: jax.Array
    speed_of_sound: jax.Array
    viscosity: jax.Array


def geopotential_altitude(h: _Value) -> _Value:
    """Geopotential altitude H [m'] of geometric altitude h [m]: H = r0 h / (r0 + h)."""
    return EARTH_RADIUS * h / (EARTH_RADIUS + h)


def geometric_altitude(H: _Value) -> _Value:
    """Geometric altitude h [m] of geopotential altitude H [m']: h = r0 H / (r0 - H)."""
    return EARTH_RADIUS * H / (EARTH_RADIUS - H)


def sutherland_viscosity(temperature: _Value) -> _Value:
    """Dynamic viscosity [Pa s] of air at ``temperature`` [K] by Sutherland's law."""
    return SUTHERLAND_BETA * temperature**1.5 / (temperature + SUTHERLAND_S)


def _as_float(x: ArrayLike) -> jax.Array:
    """``x`` as a floating-point jax array (integers become float64)."""
    x = jnp.asarray(x)
    return x.astype(jnp.result_type(x, float))


def _select_layer(geopotential: jax.Array, per_layer: np.ndarray) -> jax.Array:
    """``per_layer[k]`` of the layer containing ``geopotential`` (first and last extended).

    Written as a sum of masked constants rather than ``searchsorted`` + gather: it is
    elementwise, so XLA fuses it into the right-hand side (``bench/single.py``).
    """
    value = jnp.full_like(geopotential, per_layer[0])
    for base, previous, current in zip(
        LAYER_BASE_ALTITUDE[1:], per_layer[:-1], per_layer[1:], strict=True
    ):
        value = value + jnp.where(geopotential >= base, current - previous, 0.0)
    return value


def _molecular_weight_ratio(h: jax.Array) -> jax.Array:
    """Table 8 M/M0 at geometric h [m], linear between entries, 1 below 80 km.

    A piecewise-linear function as a sum of ramps ``c_k max(0, h - h_k)``: the same line
    segments as ``jnp.interp`` on the table, in elementwise form.
    """
    slopes = np.diff(MOLECULAR_WEIGHT_RATIO) / np.diff(MOLECULAR_WEIGHT_ALTITUDE)
    kinks = np.diff(slopes, prepend=0.0)
    h = jnp.minimum(h, MOLECULAR_WEIGHT_ALTITUDE[-1])
    ratio = jnp.ones_like(h)
    for h_k, c_k in zip(MOLECULAR_WEIGHT_ALTITUDE[:-1], kinks, strict=True):
        ratio = ratio + c_k * jnp.maximum(h - h_k, 0.0)
    return ratio


def _standard_air(h: ArrayLike, temperature_offset: ArrayLike) -> Air:
    """US 1976 air at geometric altitude h [m] with offset dT [K]; no range check."""
    h = _as_float(h)
    geopotential = geopotential_altitude(h)
    lapse = _select_layer(geopotential, LAYER_LAPSE_RATE)
    t_base = _select_layer(geopotential, LAYER_BASE_TEMPERATURE)
    p_base = _select_layer(geopotential, LAYER_BASE_PRESSURE)
    dh = geopotential - _select_layer(geopotential, LAYER_BASE_ALTITUDE)
    molecular_temperature = t_base + lapse * dh
    isothermal = lapse == 0.0
    safe_lapse = jnp.where(isothermal, 1.0, lapse)  # keeps the unused branch finite under grad
    exponent = jnp.where(
        isothermal,
        -G0 * dh / (R_AIR * t_base),
        G0 / (R_AIR * safe_lapse) * jnp.log(t_base / molecular_temperature),
    )
    pressure = p_base * jnp.exp(exponent)
    weight_ratio = _molecular_weight_ratio(h)
    temperature = molecular_temperature * weight_ratio + temperature_offset
    offset_molecular_temperature = temperature / weight_ratio
    return Air(
        temperature=temperature,
        pressure=pressure,
        density=pressure / (R_AIR * offset_molecular_temperature),
        speed_of_sound=jnp.sqrt(GAMMA * R_AIR * offset_molecular_temperature),
        viscosity=sutherland_viscosity(temperature),
    )


class StandardAtmosphere(eqx.Module):
    """US Standard Atmosphere 1976, optionally offset in temperature (ISA+dT).

    Parameters
    ----------
    temperature_offset : float
        dT [K] added to the standard temperature; the pressure stays standard.
        Calls do not check the altitude range (see :func:`isa`).
    """

    temperature_offset: float = 0.0

    altitude_range: ClassVar[tuple[float, float]] = (MIN_ALTITUDE, MAX_ALTITUDE)
    """Geometric altitudes [m] the standard defines; a run that leaves them stops."""

    def __call__(self, h: ArrayLike) -> Air:
        """Air at geometric altitude ``h`` [m] (scalar or array)."""
        return _standard_air(h, self.temperature_offset)


class ConstantDensityAtmosphere(eqx.Module):
    """Altitude-independent air, the "rho = 1.225 kg/m^3 everywhere" simplification.

    Parameters
    ----------
    density : float
        Density [kg/m^3].
    temperature : float
        Temperature [K]; sets speed of sound and viscosity.
    pressure : float
        Pressure [Pa].
    """

    density: float = 1.225
    temperature: float = T_SEA_LEVEL
    pressure: float = P_SEA_LEVEL

    def __call__(self, h: ArrayLike) -> Air:
        """The same air at every geometric altitude ``h`` [m], broadcast to its shape."""
        shape = jnp.shape(h)
        temperature = jnp.broadcast_to(_as_float(self.temperature), shape)
        return Air(
            temperature=temperature,
            pressure=jnp.broadcast_to(_as_float(self.pressure), shape),
            density=jnp.broadcast_to(_as_float(self.density), shape),
            speed_of_sound=jnp.sqrt(GAMMA * R_AIR * temperature),
            viscosity=sutherland_viscosity(temperature),
        )


def isa(h: ArrayLike, temperature_offset: ArrayLike = 0.0) -> Air:
    """US Standard Atmosphere 1976 at geometric altitude ``h`` [m].

    Parameters
    ----------
    h : float or array_like
        Geometric altitude [m], valid from -2000 m to 86000 m.
    temperature_offset : float, optional
        dT [K] added to the standard temperature (ISA+dT).

    Returns
    -------
    Air
        Temperature [K], pressure [Pa], density [kg/m^3], speed of sound [m/s]
        and dynamic viscosity [Pa s], each of the shape of ``h``.

    Raises
    ------
    ValueError
        If ``h`` is concrete (not traced) and any value lies outside the valid
        range. Traced values are not checked.
    """
    try:
        values = np.asarray(h, dtype=float)
    except (jax.errors.TracerArrayConversionError, jax.errors.ConcretizationTypeError):
        values = np.zeros(())  # traced under jit/vmap/grad: not checked
    outside = ~((values >= MIN_ALTITUDE) & (values <= MAX_ALTITUDE))  # NaN is outside too
    if np.any(outside):
        raise ValueError(
            f"geometric altitude {float(values[outside].flat[0])!r} m is outside the valid "
            f"range [{MIN_ALTITUDE:g}, {MAX_ALTITUDE:g}] m of the US Standard Atmosphere 1976"
        )
    return _standard_air(h, temperature_offset)
