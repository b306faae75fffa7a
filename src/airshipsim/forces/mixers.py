"""Mixers and layouts: quad-rotor allocation and speeds (seed 003 eq. 26), differential pair.

Build-time helpers in plain NumPy (they choose commands; the force models are in
``propulsion.py``).
"""

# ruff: noqa: F722 (jaxtyping shape strings are not forward references)

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import numpy.typing as npt
    from jax.typing import ArrayLike
    from jaxtyping import Float

    from airshipsim.forces.propulsion import Rotor

__all__ = ["quad_rotors", "quad_rotor_allocation", "quad_rotor_speeds", "differential_pair_mixing"]


_QUAD_PLUS_POSITIONS = np.array([[1.0, 0.0], [0.0, -1.0], [-1.0, 0.0], [0.0, 1.0]])
_QUAD_PLUS_SPINS = np.array([1.0, -1.0, 1.0, -1.0])


def quad_rotors(
    arm: float,
    k_f: float,
    k_q: float,
    speed_indices: Sequence[int] = (0, 1, 2, 3),
    centre: npt.ArrayLike = (0.0, 0.0, 0.0),
    max_speed: float = np.inf,
    names: Sequence[str] = ("rotor1", "rotor2", "rotor3", "rotor4"),
) -> tuple[Rotor, ...]:
    """Four upward-thrusting ``Rotor`` in the '+' layout of ``quad_rotor_speeds``.

    Rotor 1 front ``(+l, 0)``, 2 left ``(0, -l)``, 3 back ``(-l, 0)``, 4 right ``(0, +l)``
    (x, y about ``centre``), all with ``axis = (0, 0, -1)`` (up in FRD); rotors 1 and 3 spin
    ``+1`` (counter-clockwise seen from above), 2 and 4 spin ``-1``. This is the layout in
    which docs/papers 003.1 eq. (26) holds in FRD axes (see ``quad_rotor_allocation``).

    Parameters
    ----------
    arm : float
        Distance ``l`` of each hub from ``centre`` [m].
    k_f : float
        Thrust coefficient [N / (rad/s)^2].
    k_q : float
        Torque coefficient [N m / (rad/s)^2].
    speed_indices : sequence of 4 int
        Indices of ``w_1 .. w_4`` in ``u``.
    centre : array_like, shape (3,)
        Centre of the layout relative to the body origin [m] (put it on the CG's vertical so
        that equal speeds give no pitch or roll moment).
    max_speed : float
        Speed limit of every rotor [rad/s].
    names : sequence of 4 str
        Force-model names.

    Returns
    -------
    tuple of Rotor
    """
    from airshipsim.forces.propulsion import Rotor

    centre = np.asarray(centre, dtype=float)
    rotors = []
    for i in range(4):
        pos = centre + np.array([*(arm * _QUAD_PLUS_POSITIONS[i]), 0.0])
        rotors.append(
            Rotor(
                pos,
                (0.0, 0.0, -1.0),
                speed_indices[i],
                k_f,
                k_q,
                _QUAD_PLUS_SPINS[i],
                max_speed,
                names[i],
            )
        )
    return tuple(rotors)


def quad_rotor_allocation(
    arm: float, k_f: float, k_q: float, layout: str = "+"
) -> Float[np.ndarray, "4 4"]:
    """Allocation matrix ``B`` with ``[U, L, M, N] = B @ [f1, f2, f3, f4]``.

    docs/papers 003.1 eq. (26) in FRD axes for the '+' layout of ``quad_rotors`` (rotor 1
    front, 2 left, 3 back, 4 right, thrust up, spins +, -, +, -):

    ``U = f1 + f2 + f3 + f4`` (upward, so the body force is ``Z = -U``),
    ``L = l (f2 - f4)``, ``M = l (f1 - f3)``, ``N = (k_q / k_f)(f1 - f2 + f3 - f4)``.

    The paper's yaw factor ``l k`` is the torque/thrust ratio ``k_q / k_f`` [m] here: a rotor's
    reaction torque does not depend on its arm.

    Parameters
    ----------
    arm : float
        Arm ``l`` [m].
    k_f, k_q : float
        Thrust [N/(rad/s)^2] and torque [N m/(rad/s)^2] coefficients.
    layout : str
        Only ``"+"``.

    Returns
    -------
    numpy.ndarray, shape (4, 4)
    """
    if layout != "+":
        raise ValueError(f"quad rotor layout {layout!r} is not supported; use '+'")
    k = k_q / k_f
    l = arm
    return np.array(
        [
            [1.0, 1.0, 1.0, 1.0],
            [0.0, l, 0.0, -l],
            [l, 0.0, -l, 0.0],
            [k, -k, k, -k],
        ]
    )


def quad_rotor_speeds(
    total_thrust: float,
    moments: npt.ArrayLike,
    k_f: float,
    k_q: float,
    arm: float,
    layout: str = "+",
) -> Float[np.ndarray, " 4"]:
    """Rotor speeds giving a total upward thrust and body moments (inverse of eq. 26).

    Solves ``quad_rotor_allocation(arm, k_f, k_q) @ f = [U, L, M, N]`` for the rotor thrusts
    ``f_i`` and returns ``w_i = sqrt(f_i / k_f)``.

    Parameters
    ----------
    total_thrust : float
        ``U`` [N], upward (along -z body).
    moments : array_like, shape (3,)
        ``[L, M, N]`` about the layout centre, FRD body axes [N m].
    k_f, k_q : float
        Thrust [N/(rad/s)^2] and torque [N m/(rad/s)^2] coefficients.
    arm : float
        Arm ``l`` [m].
    layout : str
        Only ``"+"`` (rotor 1 front, 2 left, 3 back, 4 right; see ``quad_rotors``).

    Returns
    -------
    numpy.ndarray, shape (4,)
        ``w_1 .. w_4`` [rad/s].

    Raises
    ------
    ValueError
        A rotor would need negative thrust (the request is outside what the rotors can do).
    """
    B = quad_rotor_allocation(arm, k_f, k_q, layout)
    target = np.concatenate([[float(total_thrust)], np.asarray(moments, dtype=float)])
    f = np.linalg.solve(B, target)
    if np.any(f < 0.0):
        raise ValueError(f"quad rotor request needs negative rotor thrust f = {f} N")
    return np.sqrt(f / k_f)


def differential_pair_mixing(
    force_x: ArrayLike,
    yaw_moment: ArrayLike,
    arm: float,
    max_thrust: float = np.inf,
    min_thrust: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Thrusts of a planar differential pair for a surge force and a yaw moment.

    The pair of docs/papers 000.1 eq. (5): two forward thrusters at ``y = -arm`` (left, T1)
    and ``y = +arm`` (right, T2). In FRD axes ``X = T1 + T2`` and ``N = arm (T1 - T2)``
    (nose-right positive; seed 000's counter-clockwise ``N_T = d (T2 - T1)`` is ``-N``), so

    ``T1 = (X + N / arm) / 2``,  ``T2 = (X - N / arm) / 2``,

    each then clipped to ``[min_thrust, max_thrust]`` (seed 000: ``0 <= T <= T_max``). The
    clip does not redistribute: a saturated pair gives less than the request.

    Parameters
    ----------
    force_x : float or array_like
        Requested surge force ``X`` [N].
    yaw_moment : float or array_like
        Requested yaw moment ``N``, FRD [N m].
    arm : float
        Lateral arm of each thruster ``d`` [m].
    max_thrust, min_thrust : float
        Thrust limits [N].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``(T_left, T_right)`` [N].
    """
    X = np.asarray(force_x, dtype=float)
    N = np.asarray(yaw_moment, dtype=float)
    t_left = np.clip(0.5 * (X + N / arm), min_thrust, max_thrust)
    t_right = np.clip(0.5 * (X - N / arm), min_thrust, max_thrust)
    return t_left, t_right
