"""Modes of a linear model: eigenvalues, damping, frequencies, participation and names.

Two measures of how much a state takes part in a mode with eigenvalue ``lambda``, right
eigenvector ``v`` and left eigenvector ``l`` (``l^H A = lambda l^H``):

- the **participation** ``|v_i| / max_j |v_j|``: the mode shape in the model's SI units
  (m, rad, m/s, rad/s), unscaled;
- the **participation factor** ``|l_i v_i| / |l^H v|`` (Perez-Arriaga et al. 1982): the share
  of state ``i`` in the mode, free of units (it does not change when a state is rescaled),
  summing to 1 over the states of a non-defective mode.

Naming rules (docs/linear.md, "Mode naming"):

1. A **zero mode** (``|lambda| <= zero_tol``) is named after the state of largest
   participation: ``position integrator (north|east|down|altitude)``, ``heading integrator
   (psi)``, or ``neutral (<state>)`` for any other state (a free velocity, e.g. heave at
   hover).
2. A mode in which an integrator state (``north, east, down, altitude, psi``) has the
   largest participation factor, at least ``INTEGRATOR_SHARE`` (0.4), belongs to that
   integrator: ``altitude subsidence`` / ``altitude oscillation`` (the buoyancy-gradient
   mode of US 1976 air), ``heading ...``, ``north ...``, ``east ...``. An integrator that
   nothing depends on (a zero column of ``A``) has participation factor 0 in every
   non-zero mode, so rule 2 only applies where the altitude (say) feeds back.
3. Otherwise the mode goes to the motion group of largest weight, the root sum of squares of
   its states' participation: surge ``{u}``, heave ``{w}``, pitch ``{q, theta}``, sideslip
   ``{v}``, yaw ``{r}``, roll ``{p, phi}``; the integrators take no part (their
   participation grows like ``1/|lambda|``). In the quaternion form ``delta_x, delta_y,
   delta_z`` count as ``phi, theta, psi``. A state in no group (actuator, mass, quaternion
   component) that outweighs every group names the mode ``<state> mode``.
4. An **oscillatory** mode (one entry per complex pair) needs a stiffness, which for an
   airship is the pendulum (or aerodynamic) stiffness of pitch or roll: it is the ``pitch
   pendulum`` or the ``roll pendulum``, whichever group weighs more, when that weight is at
   least ``PENDULUM_SHARE`` (0.1) of the largest group weight; otherwise the ``surge``,
   ``heave``, ``sideslip`` or ``yaw oscillation`` of its group.
5. A **real** mode is ``surge``, ``heave``, ``pitch subsidence``, ``sideslip subsidence``,
   ``yaw subsidence``, or for the roll group ``spiral`` if ``|phi| >= |p|`` (slow:
   ``|lambda| <= 1`` rad/s) else ``roll subsidence``.
6. Sideslip and yaw subsidence are both sway-yaw motions. When two or more real modes of one
   model fall in the sideslip or yaw group, the one with the largest ``|r| / |v|`` is the
   ``yaw subsidence`` and the others are ``sideslip subsidence``.

References
----------
Perez-Arriaga, Verghese & Schweppe (1982), Selective modal analysis, IEEE Trans. PAS-101(9).
Gomes (1990), *Airship dynamic modelling for autonomous operation*, PhD thesis (mode names).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np
import scipy.linalg

if TYPE_CHECKING:
    from typing import Protocol

    import pandas as pd

    class _NamedStateSpace(Protocol):
        """What ``modes`` reads of a ``LinearModel`` (not imported: ``linear_model`` imports
        this module)."""

        @property
        def A(self) -> np.ndarray: ...
        @property
        def state_names(self) -> Sequence[str] | None: ...


__all__ = [
    "Mode",
    "modes",
    "modes_table",
    "MODES_TABLE_UNITS",
    "ZERO_TOL",
    "PENDULUM_SHARE",
    "INTEGRATOR_SHARE",
]

ZERO_TOL = 1e-6  # [1/s] default |lambda| of a zero mode: time constant above 11 days
PENDULUM_SHARE = 0.1  # rule 4: least pitch/roll weight of a pendulum, relative to the largest
INTEGRATOR_SHARE = 0.4  # rule 2: least participation factor of an integrator's own mode

_INTEGRATOR_LABELS = {
    "north": "north",
    "east": "east",
    "down": "altitude",
    "altitude": "altitude",
    "psi": "heading",
}
_ROLES = {"delta_x": "phi", "delta_y": "theta", "delta_z": "psi"}
_GROUPS = {
    "surge": ("u",),
    "heave": ("w",),
    "pitch": ("q", "theta"),
    "sideslip": ("v",),
    "yaw": ("r",),
    "roll": ("p", "phi"),
}
_GROUPED = frozenset(s for states in _GROUPS.values() for s in states)
_REAL_NAMES = {
    "surge": "surge",
    "heave": "heave",
    "pitch": "pitch subsidence",
    "sideslip": "sideslip subsidence",
    "yaw": "yaw subsidence",
}


@dataclass(frozen=True, eq=False)
class Mode:
    """One mode: a real eigenvalue or a complex-conjugate pair.

    Attributes
    ----------
    name : str
        Name from the rules of the module docstring.
    eigenvalue : complex
        ``lambda`` [1/s]; of a pair, the one with positive imaginary part.
    oscillatory : bool
        A complex pair.
    zero : bool
        ``|lambda| <= zero_tol``: a rigid-body or neutral mode.
    natural_frequency : float
        ``|lambda|`` [rad/s].
    damping_ratio : float
        ``-Re(lambda)/|lambda|`` [-] (``1`` stable real, ``-1`` unstable real; NaN if zero).
    time_constant : float
        ``-1/Re(lambda)`` [s] of a real mode (negative: e-folding time of growth; inf at
        zero); NaN for an oscillatory mode.
    period : float
        ``2 pi / Im(lambda)`` [s] of an oscillatory mode; NaN for a real one.
    eigenvector : numpy.ndarray, complex, shape (n,)
        Right eigenvector scaled so that its largest component is 1.
    participation : dict of str to float
        ``|eigenvector|`` per state [-], largest 1 (SI units, unscaled).
    participation_factors : dict of str to float
        Unit-free share of each state [-] (NaN for a zero mode, whose eigenvalue may be
        defective).
    dominant : str
        The state of largest participation in the mode's group (rules 1-3).
    """

    name: str
    eigenvalue: complex
    oscillatory: bool
    zero: bool
    natural_frequency: float
    damping_ratio: float
    time_constant: float
    period: float
    eigenvector: np.ndarray
    participation: dict
    participation_factors: dict
    dominant: str

    @property
    def stable(self) -> bool:
        """``Re(lambda) < 0``."""
        return self.eigenvalue.real < 0

    def __repr__(self) -> str:
        lam = self.eigenvalue
        value = f"{lam.real:.4g} ± {lam.imag:.4g}i" if self.oscillatory else f"{lam.real:.4g}"
        return f"Mode({self.name!r}, {value}, dominant {self.dominant!r})"


def _role(name: str) -> str:
    return _ROLES.get(name, name)


def _zero_name(state):
    """Rule 1: the name of the zero mode of ``state``."""
    label = _INTEGRATOR_LABELS.get(_role(state))
    if label == "heading":
        return f"heading integrator ({state})"
    if label is not None:
        return f"position integrator ({state})"
    return f"neutral ({state})"


def _zero_modes(A, state_names, zero_tol):
    """Rule 1: one mode per dimension of the invariant subspace of the zero eigenvalues, each
    named after its own state.

    Repeated zero eigenvalues have no unique eigenvectors (and a Jordan chain such as
    ``east_dot = V psi`` has fewer eigenvectors than zeros), so eigenvectors would name
    several modes after one state. Instead: an orthonormal basis of the subspace (ordered
    real Schur form), the states that span it best (QR with column pivoting), and the basis
    vector that is 1 on each such state and 0 on the others.
    """
    _, Z, k = scipy.linalg.schur(
        A, output="real", sort=lambda re, im: re * re + im * im <= zero_tol**2
    )
    if k == 0:
        return []
    basis = Z[:, :k]
    pivots = scipy.linalg.qr(basis.T, pivoting=True, mode="r")[1]
    chosen = sorted(int(i) for i in pivots[:k])
    vectors = basis @ np.linalg.inv(basis[chosen, :])
    found = []
    for j, i in enumerate(chosen):
        vec = vectors[:, j] / vectors[int(np.argmax(np.abs(vectors[:, j]))), j]
        found.append(
            Mode(
                name=_zero_name(state_names[i]),
                eigenvalue=0j,
                oscillatory=False,
                zero=True,
                natural_frequency=0.0,
                damping_ratio=float("nan"),
                time_constant=float("inf"),
                period=float("nan"),
                eigenvector=vec.astype(complex),
                participation=dict(zip(state_names, np.abs(vec).tolist(), strict=True)),
                participation_factors=dict.fromkeys(state_names, float("nan")),
                dominant=state_names[i],
            )
        )
    return found


def _name(state_names, magnitude, factors, oscillatory):
    """(name, dominant state, group) of a non-zero mode by rules 2-5."""
    kind = "oscillation" if oscillatory else "subsidence"
    top = int(np.argmax(factors))
    label = _INTEGRATOR_LABELS.get(_role(state_names[top]))
    if label is not None and factors[top] >= INTEGRATOR_SHARE:
        return f"{label} {kind}", state_names[top], None
    by_role, others = {}, {}
    for name, value in zip(state_names, magnitude, strict=True):
        role = _role(name)
        if role in _GROUPED:
            by_role[role] = (name, value)
        elif role not in _INTEGRATOR_LABELS:
            others[name] = value
    weights = {
        group: float(np.sqrt(sum(by_role[s][1] ** 2 for s in states if s in by_role)))
        for group, states in _GROUPS.items()
    }
    group = max(weights, key=weights.get)
    if not others and weights[group] == 0.0:  # only integrators (or unnamed states)
        dominant = state_names[int(np.argmax(magnitude))]
        return f"{dominant} mode", dominant, None
    if others and max(others.values()) > weights[group]:
        dominant = max(others, key=others.get)
        return f"{dominant} mode", dominant, None
    if oscillatory:
        pendulum = max(("pitch", "roll"), key=weights.get)
        if weights[pendulum] >= PENDULUM_SHARE * weights[group]:
            group = pendulum
    members = [by_role[s] for s in _GROUPS[group] if s in by_role]
    dominant = max(members, key=lambda name_value: name_value[1])[0]
    if oscillatory:
        return f"{group} {'pendulum' if group in ('pitch', 'roll') else kind}", dominant, group
    if group == "roll":
        phi = by_role.get("phi", ("", 0.0))[1]
        p = by_role.get("p", ("", 0.0))[1]
        return ("spiral" if phi >= p else "roll subsidence"), dominant, group
    return _REAL_NAMES[group], dominant, group


def _sway_yaw_names(found, groups):
    """Rule 6: of several real sideslip/yaw modes, the largest ``|r|/|v|`` is yaw subsidence."""
    sway_yaw = [
        k
        for k, (mode, group) in enumerate(zip(found, groups, strict=True))
        if group in ("sideslip", "yaw") and not mode.oscillatory
    ]
    if len(sway_yaw) < 2:
        return found

    def ratio(mode):
        part = {_role(n): value for n, value in mode.participation.items()}
        return part.get("r", 0.0) / max(part.get("v", 0.0), np.finfo(float).tiny)

    yaw = max(sway_yaw, key=lambda k: ratio(found[k]))
    found = list(found)
    for k in sway_yaw:
        name = "yaw subsidence" if k == yaw else "sideslip subsidence"
        found[k] = dataclasses.replace(found[k], name=name)
    return found


def modes(linear_model: _NamedStateSpace, zero_tol: float = ZERO_TOL) -> list[Mode]:
    """The modes of a ``LinearModel``, named from their participation.

    Parameters
    ----------
    linear_model : LinearModel
        Any model with named states (``state_names``).
    zero_tol : float
        ``|lambda|`` [1/s] at or below which a mode counts as zero (rigid-body integrator or
        neutral). The default 1e-6 1/s is far above the ``sqrt(eps |A|)`` ~ 1e-8 spread of
        the defective zero eigenvalues of a chain such as ``u -> north``, and far below any
        physical airship mode (table 002.3: the slowest is 5.6e-3 1/s).

    Returns
    -------
    list of Mode
        Non-zero modes by increasing natural frequency, then the zero modes.
    """
    values, left, right = scipy.linalg.eig(linear_model.A, left=True, right=True)
    names = tuple(cast("Sequence[str]", linear_model.state_names))  # named: __post_init__
    found, groups = [], []
    for k, lam in enumerate(values):
        oscillatory = lam.imag != 0.0
        if abs(lam) <= zero_tol or (oscillatory and lam.imag < 0):
            continue  # zero modes below; one entry per conjugate pair
        vec = right[:, k] / right[int(np.argmax(np.abs(right[:, k]))), k]
        magnitude = np.abs(vec)
        factors = np.abs(left[:, k].conj() * right[:, k]) / abs(left[:, k].conj() @ right[:, k])
        name, dominant, group = _name(names, magnitude, factors, oscillatory)
        lam = complex(lam) if oscillatory else complex(lam.real, 0.0)
        wn = abs(lam)
        if oscillatory:
            time_constant = float("nan")
        else:
            time_constant = -1.0 / lam.real if lam.real != 0 else float("inf")
        groups.append(group)
        found.append(
            Mode(
                name=name,
                eigenvalue=lam,
                oscillatory=oscillatory,
                zero=False,
                natural_frequency=wn,
                damping_ratio=-lam.real / wn + 0.0,
                time_constant=time_constant,
                period=2 * np.pi / lam.imag if oscillatory else float("nan"),
                eigenvector=vec if oscillatory else vec.real.astype(complex),
                participation=dict(zip(names, magnitude.tolist(), strict=True)),
                participation_factors=dict(zip(names, factors.tolist(), strict=True)),
                dominant=dominant,
            )
        )
    found = _sway_yaw_names(found, groups)
    found = _distinct(sorted(found, key=lambda m: m.natural_frequency))
    return found + _zero_modes(np.asarray(linear_model.A), names, zero_tol)


def _distinct(found):
    """Rule 7: modes that share a name (two ballonet-air modes, say) are told apart by speed,
    in order of natural frequency: ``(slow)`` and ``(fast)`` for two, ``(1 of 3)`` ... for
    more."""
    counts = {}
    for m in found:
        counts[m.name] = counts.get(m.name, 0) + 1
    seen = dict.fromkeys(counts, 0)
    named = []
    for m in found:
        n = counts[m.name]
        if n == 1:
            named.append(m)
            continue
        seen[m.name] += 1
        k = seen[m.name]
        suffix = ("slow", "fast")[k - 1] if n == 2 else f"{k} of {n}"
        named.append(dataclasses.replace(m, name=f"{m.name} ({suffix})"))
    return named


MODES_TABLE_UNITS = {
    "real": "1/s",
    "imag": "rad/s",
    "damping_ratio": "-",
    "natural_frequency": "rad/s",
    "time_constant": "s",
    "period": "s",
}
"""Units of the numeric columns of ``modes_table``."""


def modes_table(
    mode_list: Sequence[Mode], participation: bool = True, units: bool = False
) -> pd.DataFrame:
    """A pandas DataFrame of modes, one row each.

    Columns: ``name``, ``real`` [1/s], ``imag`` [rad/s], ``damping_ratio`` [-],
    ``natural_frequency`` [rad/s], ``time_constant`` [s], ``period`` [s], ``dominant``, and
    with ``participation`` one column per state (``|v_i|``, largest 1) [-]. With ``units``
    the numeric headers carry them (``"period [s]"``: what the CLI prints and writes).
    """
    import pandas as pd

    rows = []
    for m in mode_list:
        row = {
            "name": m.name,
            "real": m.eigenvalue.real,
            "imag": m.eigenvalue.imag,
            "damping_ratio": m.damping_ratio,
            "natural_frequency": m.natural_frequency,
            "time_constant": m.time_constant,
            "period": m.period,
            "dominant": m.dominant,
        }
        if participation:
            row.update(m.participation)
        rows.append(row)
    table = pd.DataFrame(rows)
    if units:
        table = table.rename(columns={k: f"{k} [{u}]" for k, u in MODES_TABLE_UNITS.items()})
    return table
