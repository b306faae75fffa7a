r"""Dryden continuous turbulence (MIL-F-8785C) as a frozen, pre-sampled wind field.

Spectra (one-sided, per unit spatial frequency ``Omega`` [rad/m], MIL-F-8785C §3.7,
Dryden form), with ``sigma`` [m/s] the rms intensity and ``L`` [m] the scale length:

.. math::

    \Phi_u(\Omega) = \sigma_u^2 \frac{2 L_u}{\pi} \frac{1}{1 + (L_u\Omega)^2}, \qquad
    \Phi_{v,w}(\Omega) = \sigma^2 \frac{L}{\pi}
        \frac{1 + 3 (L\Omega)^2}{\left(1 + (L\Omega)^2\right)^2},

so that ``int_0^inf Phi dOmega = sigma^2``. Their correlation functions (Hoblit 1988)
are ``R_u(xi) = sigma_u^2 exp(-|xi|/L_u)`` and
``R_{v,w}(xi) = sigma^2 (1 - |xi|/(2L)) exp(-|xi|/L)``.

Scale-length convention. This module uses the MIL-F-8785C lengths (``L_v = L_u`` and
``L_w = h`` at low altitude, all 1750 ft above 2000 ft). MIL-HDBK-1797 (1997, §4.9 and
Appendix A) writes the transverse spectra with half-lengths,
``Phi_v = sigma_v^2 (2 L_v/pi) (1 + 12 (L_v Omega)^2)/(1 + 4 (L_v Omega)^2)^2`` and
``L_u = 2 L_v``, ``2 L_w = h`` (low), ``L_u = 2 L_v = 2 L_w = 1750 ft`` (high): the
same spectrum once ``L^{8785C} = 2 L^{1797}`` (v and w only). Pass MIL-F-8785C lengths.

Scales and intensities (:func:`dryden_parameters`; h [ft] above ground, W20 the wind
speed at 20 ft):

* low altitude, h < 1000 ft: ``L_w = h``, ``L_u = L_v = h/(0.177 + 0.000823 h)^1.2``,
  ``sigma_w = 0.1 W20``, ``sigma_u = sigma_v = sigma_w/(0.177 + 0.000823 h)^0.4``;
  W20 = 15 / 30 / 45 kt for light / moderate / severe turbulence;
* medium/high altitude, h > 2000 ft: ``L_u = L_v = L_w = 1750 ft``,
  ``sigma_u = sigma_v = sigma_w`` from the probability-of-exceedance curves
  (MIL-F-8785C Figure 7; light / moderate / severe = 1e-2 / 1e-3 / 1e-5), or given;
* 1000 to 2000 ft: each sigma and L linear in h between its 1000 ft and 2000 ft values.

Frozen field (Taylor's hypothesis). The three components are sampled once on a uniform
periodic grid of the distance ``xi`` along a horizontal unit vector ``e``
(``heading_deg`` clockwise from north), and the field is

.. math::

    \mathbf v_n(t, \mathbf p) = u(\xi)\,\mathbf e + v(\xi)\,\mathbf e_y + w(\xi)\,\mathbf d,
    \qquad \xi = \mathbf e\cdot(\mathbf p - \mathbf p_0) - U_\mathrm{adv}\, t,

with ``e_y = d x e = (-sin psi, cos psi, 0)`` (to the right of ``e``) and ``d = (0,0,1)``
(down): (u, v, w) are the components along the axes of a level vehicle heading along
``e``, w positive DOWN as the MIL body-axis w. The field varies only along ``e`` (the
MIL model is one-dimensional, for a point vehicle) and is carried downstream at
``U_adv`` along ``e``: a point moving with velocity ``U_adv e`` sees it constant. For a
mean wind, take ``e`` along the wind and ``U_adv`` its speed (MIL-HDBK-1797 aligns u with
the mean wind at low altitude); with ``U_adv = 0`` the pattern is frozen in space and
``e`` is best the mean flight path. Sigma and L are fixed at the sampling altitude.

Sampling. The sampled covariance of each component is the periodized correlation
``r_n = sum_m R(n dxi + m P)`` (period ``P = N dxi``); its DFT ``lambda_k`` is the exact
(aliased) spectrum of the sampled process, ``lambda_k >= 0``, and the samples are
``x = IFFT(sqrt(lambda_k) FFT(noise))`` with white N(0, 1) noise: FFT filtering of white
noise whose gain is ``sqrt(PSD)`` (circulant embedding; Dietrich & Newsam 1997). The
series therefore has variance ``r_0 = sigma^2`` exactly in expectation and, below the
Nyquist frequency ``pi/dxi``, the MIL spectrum (plus the aliased tail, ~(Omega dxi/2pi)^2
relative). Between nodes the field is a Catmull-Rom cubic (C1, interpolating: the node
values are the samples); ``xi`` wraps modulo ``P`` because the FFT field is periodic.
The cubic of each interval is stored as its four polynomial coefficients per component
(``coefficients``, computed once from ``components``), so that a lookup reads one
contiguous row of 12 numbers instead of four nodes of each of three components.

References
----------
* MIL-F-8785C, *Flying Qualities of Piloted Airplanes*, 5 Nov 1980, §3.7 (Dryden
  spectra, scale lengths, intensities, Figure 7 exceedance curves).
* MIL-HDBK-1797, *Flying Qualities of Piloted Aircraft*, 19 Dec 1997, §4.9, Appendix A.
* F. M. Hoblit, *Gust Loads on Aircraft: Concepts and Applications*, AIAA, 1988 (Dryden
  spectra and their correlation functions).
* C. R. Dietrich and G. N. Newsam, SIAM J. Sci. Comput. 18(4), 1088-1107, 1997.
* E. Catmull and R. Rom, "A class of local interpolating splines", 1974.
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from airshipsim.environment.wind import Wind
from airshipsim.frames import dot, matvec

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Array, Float

__all__ = [
    "DrydenParameters",
    "DrydenTurbulence",
    "FOOT",
    "KNOT",
    "dryden_correlation",
    "dryden_parameters",
    "dryden_psd",
]

FOOT = 0.3048  # [m]
KNOT = 1852.0 / 3600.0  # [m/s]

# MIL-F-8785C Figure 7: rms intensity sigma [ft/s] against altitude [ft] for each
# probability of exceedance (digitized as in JSBSim's FGWinds, POE table).
_POE_ALTITUDE_FT = np.array(
    [500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0,
     75000.0, 80000.0]
)  # fmt: skip
_POE_SIGMA_FTPS = {
    2e-1: [3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    1e-1: [4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    1e-2: [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0],
    1e-3: [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0],
    1e-4: [11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1],
    1e-5: [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1],
    1e-6: [18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2],
}
# severity: (W20 [kt] at low altitude, probability of exceedance at high altitude)
SEVERITY = {"light": (15.0, 1e-2), "moderate": (30.0, 1e-3), "severe": (45.0, 1e-5)}
_LOW_FT, _HIGH_FT, _MIN_FT = 1000.0, 2000.0, 10.0
_HIGH_SCALE_FT = 1750.0


class DrydenParameters(NamedTuple):
    """Dryden intensities [m/s] and scale lengths [m] (MIL-F-8785C convention)."""

    sigma_u: float
    sigma_v: float
    sigma_w: float
    L_u: float
    L_v: float
    L_w: float


def _low_altitude(h_ft: float, w20_ftps: float) -> np.ndarray:
    a = 0.177 + 0.000823 * h_ft
    sigma_w = 0.1 * w20_ftps
    sigma_uv = sigma_w / a**0.4
    l_uv = h_ft / a**1.2
    return np.array([sigma_uv, sigma_uv, sigma_w, l_uv, l_uv, h_ft])


def _high_altitude(h_ft: float, sigma_ftps: float) -> np.ndarray:
    return np.array([sigma_ftps] * 3 + [_HIGH_SCALE_FT] * 3)


def dryden_parameters(
    altitude: float,
    w20: float | None = None,
    severity: str | float = "moderate",
    sigma: float | None = None,
) -> DrydenParameters:
    """MIL-F-8785C Dryden intensities and scale lengths at an altitude, in SI.

    Parameters
    ----------
    altitude : float
        Height above ground ``h`` [m]. Below 10 ft (3.048 m) it is raised to 10 ft, as in
        JSBSim (``L_w = h`` vanishes at the ground); an implementation choice.
    w20 : float, optional
        Wind speed at 20 ft (6.096 m) [m/s], sets the low-altitude intensity
        ``sigma_w = 0.1 W20``. Default: from ``severity`` (15 / 30 / 45 kt).
    severity : {"light", "moderate", "severe"} or float
        A named level, or a probability of exceedance among 2e-1, 1e-1, 1e-2, ..., 1e-6
        (Figure 7 curves; then the low-altitude W20 must be given when needed).
    sigma : float, optional
        Medium/high-altitude intensity ``sigma_u = sigma_v = sigma_w`` [m/s], instead of
        the Figure 7 value.

    Returns
    -------
    DrydenParameters
        ``(sigma_u, sigma_v, sigma_w [m/s], L_u, L_v, L_w [m])``.
    """
    w20_kt: float | None
    if isinstance(severity, str):
        if severity not in SEVERITY:
            raise ValueError(f"severity must be one of {tuple(SEVERITY)} or an exceedance")
        w20_kt, poe = SEVERITY[severity]
    else:
        w20_kt, poe = None, float(severity)
        if not any(np.isclose(poe, k, rtol=1e-9) for k in _POE_SIGMA_FTPS):
            raise ValueError(f"probability of exceedance must be one of {tuple(_POE_SIGMA_FTPS)}")
        poe = min(_POE_SIGMA_FTPS, key=lambda k: abs(np.log(k / poe)))
    h_ft = max(float(altitude) / FOOT, _MIN_FT)

    def low(h: float) -> np.ndarray:
        if w20 is not None:
            w20_ftps = float(w20) / FOOT
        elif w20_kt is not None:
            w20_ftps = w20_kt * KNOT / FOOT
        else:
            raise ValueError("below 2000 ft give w20 [m/s] or a named severity")
        return _low_altitude(h, w20_ftps)

    def high(h: float) -> np.ndarray:
        if sigma is not None:
            s = float(sigma) / FOOT
        else:
            s = float(np.interp(h, _POE_ALTITUDE_FT, _POE_SIGMA_FTPS[poe]))
        return _high_altitude(h, s)

    if h_ft <= _LOW_FT:
        values = low(h_ft)
    elif h_ft >= _HIGH_FT:
        values = high(h_ft)
    else:
        frac = (h_ft - _LOW_FT) / (_HIGH_FT - _LOW_FT)
        values = (1.0 - frac) * low(_LOW_FT) + frac * high(_HIGH_FT)
    return DrydenParameters(*(float(x) * FOOT for x in values))


def dryden_psd(
    omega: ArrayLike, sigma: ArrayLike, scale_length: ArrayLike, component: str
) -> jax.Array:
    """One-sided Dryden spectrum ``Phi(Omega)`` [(m/s)^2 / (rad/m)] (MIL-F-8785C form).

    ``component`` "u" is longitudinal; "v" and "w" are transverse (the same formula).
    ``omega`` is the spatial frequency [rad/m]; ``sigma`` [m/s]; ``scale_length`` [m].
    """
    x = jnp.asarray(scale_length, dtype=float) * jnp.abs(jnp.asarray(omega, dtype=float))
    s2 = jnp.asarray(sigma, dtype=float) ** 2
    if component == "u":
        return s2 * 2.0 * scale_length / jnp.pi / (1.0 + x**2)
    if component in ("v", "w"):
        return s2 * scale_length / jnp.pi * (1.0 + 3.0 * x**2) / (1.0 + x**2) ** 2
    raise ValueError(f"component must be 'u', 'v' or 'w', got {component!r}")


def dryden_correlation(
    xi: ArrayLike, sigma: float, scale_length: float, component: str
) -> np.ndarray:
    """Dryden correlation function ``R(xi)`` [(m/s)^2] at separation ``xi`` [m].

    ``R_u = sigma^2 exp(-|xi|/L)``; ``R_v = R_w = sigma^2 (1 - |xi|/(2L)) exp(-|xi|/L)``:
    the Fourier pairs of :func:`dryden_psd` (Hoblit 1988).
    """
    r = np.abs(np.asarray(xi, dtype=float)) / scale_length
    if component == "u":
        return sigma**2 * np.exp(-r)
    if component in ("v", "w"):
        return sigma**2 * (1.0 - 0.5 * r) * np.exp(-r)
    raise ValueError(f"component must be 'u', 'v' or 'w', got {component!r}")


def _catmull_rom_coefficients(
    components: Float[Array, "3 N"] | Float[np.ndarray, "3 N"],
) -> Float[Array, "N 12"] | Float[np.ndarray, "N 12"]:
    """(N, 12) coefficients ``[a0, a1, a2, a3]`` (each u, v, w) of the periodic Catmull-Rom
    cubic ``a0 + a1 f + a2 f^2 + a3 f^3`` on interval ``[xi_k, xi_k+1]``, from the nodes
    ``P_k-1 .. P_k+2`` of ``components`` (3, N) (Catmull & Rom 1974)."""
    xp = np if isinstance(components, np.ndarray) else jnp
    p0, p1, p2, p3 = (xp.roll(components, -shift, axis=1) for shift in (-1, 0, 1, 2))
    a = xp.stack(
        [p1, 0.5 * (p2 - p0), p0 - 2.5 * p1 + 2.0 * p2 - 0.5 * p3,
         0.5 * (p3 - p0) + 1.5 * (p1 - p2)]
    )  # fmt: skip
    return xp.transpose(a, (2, 0, 1)).reshape(components.shape[1], 12)


def _sample_component(
    rng_normal: Float[np.ndarray, " n"],
    sigma: float,
    scale_length: float,
    component: str,
    n: int,
    spacing: float,
) -> Float[np.ndarray, " n"]:
    """One periodic series with the periodized Dryden covariance (circulant embedding)."""
    period = n * spacing
    lag = np.arange(n) * spacing
    r = sum(
        dryden_correlation(lag + m * period, sigma, scale_length, component) for m in range(-3, 3)
    )
    eigen = np.maximum(np.fft.rfft(r).real, 0.0)  # >= 0 in exact arithmetic (aliased PSD)
    return np.fft.irfft(np.sqrt(eigen) * np.fft.rfft(rng_normal), n=n)


class DrydenTurbulence(Wind):
    """Frozen Dryden turbulence field (module notes give the model and conventions).

    Build it with :meth:`sample`; the constructor takes already-sampled arrays.

    Parameters
    ----------
    components : array_like, shape (3, N)
        u, v, w [m/s] at ``xi_k = k spacing``, k = 0 .. N-1 (periodic, period N spacing).
    spacing : float
        Grid step ``dxi`` [m].
    heading_deg : float
        Direction of ``e`` (the u axis), clockwise from north [deg].
    origin : array_like, shape (3,)
        NED point ``p0`` where ``xi = 0`` at ``t = 0`` [m].
    advection_speed : float
        ``U_adv`` [m/s]: the pattern moves at this speed along ``e``.
    intensities, scale_lengths : array_like, shape (3,)
        The sigma [m/s] and L [m] the field was sampled with (kept for reference).
    """

    components: jax.Array
    coefficients: jax.Array
    spacing: jax.Array
    heading_deg: jax.Array
    origin: jax.Array
    advection_speed: jax.Array
    intensities: jax.Array
    scale_lengths: jax.Array

    def __init__(
        self,
        components: npt.ArrayLike,
        spacing: ArrayLike,
        heading_deg: ArrayLike = 0.0,
        origin: npt.ArrayLike = (0.0, 0.0, 0.0),
        advection_speed: ArrayLike = 0.0,
        intensities: npt.ArrayLike = (np.nan, np.nan, np.nan),
        scale_lengths: npt.ArrayLike = (np.nan, np.nan, np.nan),
    ):
        self.components = jnp.asarray(components, dtype=float)
        if self.components.ndim != 2 or self.components.shape[0] != 3:
            raise ValueError("components must have shape (3, N)")
        if self.components.shape[1] < 4:
            raise ValueError("the grid needs at least 4 points")
        concrete = not isinstance(self.components, jax.core.Tracer)  # from numbers: NumPy
        self.coefficients = jnp.asarray(
            _catmull_rom_coefficients(np.asarray(self.components) if concrete else self.components)
        )
        self.spacing = jnp.asarray(spacing, dtype=float)
        self.heading_deg = jnp.asarray(heading_deg, dtype=float)
        self.origin = jnp.asarray(origin, dtype=float).reshape(3)
        self.advection_speed = jnp.asarray(advection_speed, dtype=float)
        self.intensities = jnp.asarray(intensities, dtype=float).reshape(3)
        self.scale_lengths = jnp.asarray(scale_lengths, dtype=float).reshape(3)

    @classmethod
    def sample(
        cls,
        seed: int | np.random.SeedSequence | np.random.Generator,
        length: float,
        altitude: float | None = None,
        *,
        w20: float | None = None,
        severity: str | float = "moderate",
        sigma: float | None = None,
        intensities: npt.ArrayLike | None = None,
        scale_lengths: npt.ArrayLike | None = None,
        spacing: float | None = None,
        heading_deg: float = 0.0,
        origin: npt.ArrayLike = (0.0, 0.0, 0.0),
        advection_speed: float = 0.0,
        max_points: int = 2**22,
    ) -> DrydenTurbulence:
        """Sample a realization from an explicit seed.

        Parameters
        ----------
        seed : int, numpy.random.SeedSequence or numpy.random.Generator
            Source of randomness (``numpy.random.default_rng(seed)``); the same seed gives
            the same field. A Generator is advanced (3 N normal draws).
        length : float
            Distance along ``e`` the field must cover without repeating [m] (the run's
            along-track extent plus ``U_adv`` times its duration). The grid holds
            ``N = 2^ceil(log2(max(length, 10 L_max)/spacing))`` points, so the period
            ``N spacing`` is at least ``length`` and ten scale lengths.
        altitude : float, optional
            Height above ground [m] for :func:`dryden_parameters` (with ``w20``,
            ``severity``, ``sigma``); or give ``intensities`` and ``scale_lengths``.
        intensities, scale_lengths : array_like, shape (3,), optional
            ``(sigma_u, sigma_v, sigma_w)`` [m/s] and ``(L_u, L_v, L_w)`` [m]
            (MIL-F-8785C convention), overriding the altitude model.
        spacing : float, optional
            Grid step [m]; default ``min(L)/20`` (60 points per wavelength at
            ``Omega L_min = 2``, Nyquist at ``Omega L_min = 20 pi``).
        heading_deg, origin, advection_speed
            See the class parameters.
        max_points : int
            Refuse grids larger than this (memory guard: 15 numbers per point, nodes and
            interval coefficients, 0.5 GB at the default 2^22).
        """
        if intensities is None or scale_lengths is None:
            if altitude is None:
                raise ValueError("give altitude [m] or both intensities and scale_lengths")
            params = dryden_parameters(altitude, w20=w20, severity=severity, sigma=sigma)
            intensities = params[:3] if intensities is None else intensities
            scale_lengths = params[3:] if scale_lengths is None else scale_lengths
        intensities = np.asarray(intensities, dtype=float).reshape(3)
        scale_lengths = np.asarray(scale_lengths, dtype=float).reshape(3)
        if np.any(scale_lengths <= 0) or np.any(intensities < 0):
            raise ValueError("scale lengths must be > 0 and intensities >= 0")
        spacing = float(scale_lengths.min() / 20.0 if spacing is None else spacing)
        cover = max(float(length), 10.0 * float(scale_lengths.max()))
        n = 1 << int(np.ceil(np.log2(max(cover / spacing, 4.0))))
        if n > max_points:
            raise ValueError(f"grid of {n} points exceeds max_points={max_points}")
        rng = np.random.default_rng(seed)
        noise = rng.standard_normal((3, n))
        comps = np.stack(
            [
                _sample_component(noise[i], intensities[i], scale_lengths[i], c, n, spacing)
                for i, c in enumerate("uvw")
            ]
        )
        return cls(comps, spacing, heading_deg, origin, advection_speed, intensities, scale_lengths)

    @staticmethod
    def origin_at(offset: float, heading_deg: float = 0.0) -> tuple[float, ...]:
        """The field origin ``p0 = -offset e`` [m] that puts ``xi = offset`` at the NED origin
        (a run starts ``offset`` metres along the field), ``e`` at ``heading_deg``."""
        psi = np.deg2rad(heading_deg)
        return tuple(-float(offset) * np.array([np.cos(psi), np.sin(psi), 0.0]))

    @property
    def period(self) -> jax.Array:
        """Length of the periodic grid ``N dxi`` [m]."""
        return self.components.shape[1] * self.spacing

    def axes(self) -> Float[Array, "3 3"]:
        """Rows: the NED unit vectors of u (``e``), v (``e_y``, right) and w (down)."""
        psi = jnp.deg2rad(self.heading_deg)
        c, s = jnp.cos(psi), jnp.sin(psi)
        zero, one = jnp.zeros_like(c), jnp.ones_like(c)
        return jnp.stack(
            [jnp.stack([c, s, zero]), jnp.stack([-s, c, zero]), jnp.stack([zero, zero, one])]
        )

    def along_track(self, t: ArrayLike, p_n: Float[ArrayLike, " 3"]) -> jax.Array:
        """``xi = e . (p_n - p0) - U_adv t`` [m] (not wrapped)."""
        e = self.axes()[0]
        d = jnp.asarray(p_n, dtype=float) - self.origin
        return dot(e, d) - self.advection_speed * t

    def components_at(self, xi: ArrayLike) -> Float[Array, " 3"]:
        """(u, v, w) [m/s] at ``xi`` [m]: periodic Catmull-Rom interpolation (C1)."""
        n = self.components.shape[1]
        s = jnp.asarray(xi, dtype=float) / self.spacing
        i0 = jnp.floor(s)
        f = s - i0  # in [0, 1); carries the derivative
        a = self.coefficients[jnp.mod(i0.astype(int), n)].reshape(4, 3)
        return a[0] + f * (a[1] + f * (a[2] + f * a[3]))

    def velocity(self, t: ArrayLike, p_n: Float[ArrayLike, " 3"]) -> Float[Array, " 3"]:
        t = jnp.asarray(t, dtype=float)
        return matvec(self.axes().T, self.components_at(self.along_track(t, p_n)))
