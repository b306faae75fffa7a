"""``LinearModel``: named state-space matrices, sub-models, python-control interop, responses.

``z_dot = A z + B u``, ``y = C z + D u`` with ``z``, ``u``, ``y`` deviations from the
operating point ``(z0, u0, y0)``. Plain NumPy arrays; no JAX here.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np

if TYPE_CHECKING:
    import control
    import numpy.typing as npt

    from airshipsim.analysis.modes import Mode

__all__ = ["LinearModel", "LONGITUDINAL_STATES", "LATERAL_STATES"]

# Classical sub-models (Gomes 1998; docs/papers 002.1). ``altitude`` is ``h = -down``.
LONGITUDINAL_STATES = ("u", "w", "q", "theta", "altitude")
LATERAL_STATES = ("v", "p", "r", "phi", "psi")
# The rigid-body names of the "euler" form; states after them (actuators, mass) are "extra".
_RIGID_EULER = ("north", "east", "down", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")


def _as_names(names: Sequence[str], n: int, kind: str) -> tuple[str, ...]:
    names = tuple(str(s) for s in names)
    if len(names) != n:
        raise ValueError(f"LinearModel: {len(names)} {kind} names for {n} {kind}s: {names}")
    if len(set(names)) != n:
        raise ValueError(f"LinearModel: {kind} names are not distinct: {names}")
    return names


def _optional(values: npt.ArrayLike | None, n: int, name: str) -> np.ndarray | None:
    if values is None:
        return None
    values = np.asarray(values, dtype=float).reshape(-1)
    if values.shape != (n,):
        raise ValueError(f"LinearModel: {name} has {values.size} values, expected {n}")
    return values


@dataclass(frozen=True, eq=False)
class LinearModel:
    """A named linear state-space model.

    Attributes
    ----------
    A, B, C, D : numpy.ndarray
        Shapes (n, n), (n, m), (p, n), (p, m), SI units of the named states, inputs and
        outputs (rad for angles, m/s, rad/s, m).
    state_names, input_names, output_names : tuple of str
        Names; ``output_names`` default to the state names (then ``C = I``, ``D = 0``).
    form : str
        ``"euler"``, ``"quaternion"``, ``"full"`` (from ``linearize``), a sub-model's form, or
        ``"custom"``.
    z0, u0, y0 : numpy.ndarray or None
        The operating point: states, inputs, outputs.
    z_dot0 : numpy.ndarray or None
        State derivative at the operating point (zero at an equilibrium; the position rows
        are the velocity in steady flight).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray | None = None
    D: np.ndarray | None = None
    state_names: Sequence[str] | None = None
    input_names: Sequence[str] | None = None
    output_names: Sequence[str] | None = None
    form: str = "custom"
    z0: np.ndarray | None = None
    u0: np.ndarray | None = None
    y0: np.ndarray | None = None
    z_dot0: np.ndarray | None = None

    def __post_init__(self):
        A = np.atleast_2d(np.asarray(self.A, dtype=float))
        n = A.shape[0]
        if A.shape != (n, n):
            raise ValueError(f"LinearModel: A must be square, got shape {A.shape}")
        B = np.asarray(self.B, dtype=float).reshape(n, -1)
        m = B.shape[1]
        C = np.eye(n) if self.C is None else np.atleast_2d(np.asarray(self.C, dtype=float))
        p = C.shape[0]
        D = np.zeros((p, m)) if self.D is None else np.asarray(self.D, dtype=float)
        if C.shape != (p, n) or D.reshape(p, -1).shape != (p, m):
            raise ValueError(
                f"LinearModel: C {C.shape} and D {D.shape} do not fit n = {n} states, "
                f"m = {m} inputs"
            )
        states = self.state_names or tuple(f"x{i}" for i in range(n))
        states = _as_names(states, n, "state")
        inputs = _as_names(self.input_names or tuple(f"u{i}" for i in range(m)), m, "input")
        if self.output_names is None:
            outputs = states if self.C is None else tuple(f"y{i}" for i in range(p))
        else:
            outputs = self.output_names
        values = {
            "A": A,
            "B": B,
            "C": C,
            "D": D.reshape(p, m),
            "state_names": states,
            "input_names": inputs,
            "output_names": _as_names(outputs, p, "output"),
            "z0": _optional(self.z0, n, "z0"),
            "u0": _optional(self.u0, m, "u0"),
            "y0": _optional(self.y0, p, "y0"),
            "z_dot0": _optional(self.z_dot0, n, "z_dot0"),
        }
        for key, value in values.items():
            object.__setattr__(self, key, value)
        for key in ("A", "B", "C", "D"):
            if not np.all(np.isfinite(values[key])):
                raise ValueError(f"LinearModel: {key} has non-finite entries")

    @property
    def n_states(self) -> int:
        """Number of states."""
        return self.A.shape[0]

    @property
    def n_inputs(self) -> int:
        """Number of inputs."""
        return self.B.shape[1]

    @property
    def n_outputs(self) -> int:
        """Number of outputs."""
        return cast("np.ndarray", self.C).shape[0]  # C, D and the names: set by __post_init__

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of ``A`` [1/s], shape (n,)."""
        return np.linalg.eigvals(self.A)

    def modes(self, **kwargs: Any) -> list[Mode]:
        """The modes of ``A`` (``analysis.modes.modes``; keyword arguments passed on)."""
        from airshipsim.analysis.modes import modes

        return modes(self, **kwargs)

    def _state_index(self, name: str) -> tuple[int, float]:
        """(index, sign) of a state name; ``altitude`` is ``-down`` when only ``down`` exists."""
        state_names = cast("tuple[str, ...]", self.state_names)
        if name in state_names:
            return state_names.index(name), 1.0
        if name == "altitude" and "down" in state_names:
            return state_names.index("down"), -1.0
        raise KeyError(f"no state {name!r}; the states are {list(state_names)}")

    def subsystem(self, states: Sequence[str], inputs: Sequence[str] | None = None) -> LinearModel:
        """The rows and columns of some states and inputs (the others are held at zero).

        Parameters
        ----------
        states : sequence of str
            State names, in the order wanted; ``"altitude"`` selects ``down`` with the sign
            changed (``h = -down``).
        inputs : sequence of str, optional
            Input names; default all.

        Returns
        -------
        LinearModel
            With ``C = I`` if this model's outputs are its states, else the outputs of this
            model restricted to the chosen columns.
        """
        index: Any
        sign: Any
        index, sign = zip(*(self._state_index(s) for s in states), strict=True)
        index, sign = np.asarray(index, dtype=int), np.asarray(sign)
        input_names = cast("tuple[str, ...]", self.input_names)
        inputs = input_names if inputs is None else tuple(inputs)
        missing = [i for i in inputs if i not in input_names]
        if missing:
            raise KeyError(f"no inputs {missing}; the inputs are {list(input_names)}")
        cols = np.asarray([input_names.index(i) for i in inputs], dtype=int)
        A = sign[:, None] * self.A[np.ix_(index, index)] * sign[None, :]
        B = sign[:, None] * self.B[np.ix_(index, cols)]
        identity = self.output_names == self.state_names
        C = None if identity else cast("np.ndarray", self.C)[:, index] * sign[None, :]
        D = None if identity else cast("np.ndarray", self.D)[:, cols]

        def pick(
            values: np.ndarray | None, idx: np.ndarray, sgn: float | np.ndarray = 1.0
        ) -> np.ndarray | None:
            return None if values is None else sgn * values[idx]

        return LinearModel(
            A=A,
            B=B,
            C=C,
            D=D,
            state_names=tuple(states),
            input_names=inputs,
            output_names=None if identity else self.output_names,
            form=self.form,
            z0=pick(self.z0, index, sign),
            u0=pick(self.u0, cols),
            y0=pick(self.z0, index, sign) if identity else self.y0,
            z_dot0=pick(self.z_dot0, index, sign),
        )

    def _extra_states(self) -> tuple[str, ...]:
        return tuple(s for s in cast("tuple[str, ...]", self.state_names) if s not in _RIGID_EULER)

    def longitudinal(self, inputs: Sequence[str] | None = None, extra: bool = True) -> LinearModel:
        """Longitudinal sub-model ``[u, w, q, theta, altitude]`` (+ extra states).

        Parameters
        ----------
        inputs : sequence of str, optional
            Inputs to keep (e.g. elevators and thrust); default all.
        extra : bool
            Append the states after the rigid-body ones (actuators, mass).
        """
        extra_states = self._extra_states() if extra else ()
        return self.subsystem(LONGITUDINAL_STATES + extra_states, inputs)

    def lateral(self, inputs: Sequence[str] | None = None, extra: bool = True) -> LinearModel:
        """Lateral-directional sub-model ``[v, p, r, phi, psi]`` (+ extra states).

        Parameters
        ----------
        inputs : sequence of str, optional
            Inputs to keep (e.g. rudders); default all.
        extra : bool
            Append the states after the rigid-body ones (actuators, mass).
        """
        extra_states = self._extra_states() if extra else ()
        return self.subsystem(LATERAL_STATES + extra_states, inputs)

    def to_control(self) -> control.StateSpace:
        """The model as a ``control.StateSpace`` with the state, input and output names."""
        import control

        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            states=list(cast("tuple[str, ...]", self.state_names)),
            inputs=list(cast("tuple[str, ...]", self.input_names)),
            outputs=list(cast("tuple[str, ...]", self.output_names)),
        )

    @classmethod
    def from_control(
        cls,
        ss: control.StateSpace,
        state_names: Sequence[str] | None = None,
        input_names: Sequence[str] | None = None,
        output_names: Sequence[str] | None = None,
    ) -> LinearModel:
        """A ``LinearModel`` from a continuous-time ``control.StateSpace``.

        Names default to the labels of ``ss``.
        """
        if not ss.isctime():
            raise ValueError(f"from_control: need a continuous-time system, got dt = {ss.dt}")
        return cls(
            A=np.asarray(ss.A),
            B=np.asarray(ss.B),
            C=np.asarray(ss.C),
            D=np.asarray(ss.D),
            state_names=state_names or tuple(ss.state_labels),
            input_names=input_names or tuple(ss.input_labels),
            output_names=output_names or tuple(ss.output_labels),
        )

    def simulate(
        self,
        t: npt.ArrayLike,
        z0: npt.ArrayLike | None = None,
        u: Callable | np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Response of the linear model (exact for inputs linear between samples).

        Parameters
        ----------
        t : array_like, shape (N,)
            Equally spaced times [s], starting at the initial time.
        z0 : array_like, shape (n,), optional
            Initial state deviation; default zero.
        u : callable, array_like of shape (N, m) or (m,), optional
            Input deviation: ``u(t) -> (m,)``, samples at ``t``, or a constant; default zero.

        Returns
        -------
        z : numpy.ndarray, shape (N, n)
            State deviations.
        y : numpy.ndarray, shape (N, p)
            Output deviations.
        """
        from scipy.signal import lsim

        t = np.asarray(t, dtype=float)
        z0 = np.zeros(self.n_states) if z0 is None else np.asarray(z0, dtype=float)
        if z0.shape != (self.n_states,):
            raise ValueError(f"simulate: z0 has shape {z0.shape}, expected ({self.n_states},)")
        m = self.n_inputs
        if u is None:
            U = np.zeros((len(t), m))
        elif callable(u):
            U = np.asarray([np.asarray(u(ti), dtype=float).reshape(m) for ti in t])
        else:
            U = np.broadcast_to(np.asarray(u, dtype=float).reshape(-1, m), (len(t), m))
        B, D = self.B, self.D
        if m == 0:  # lsim needs an input: a zero column
            B, D, U = (
                np.zeros((self.n_states, 1)),
                np.zeros((self.n_outputs, 1)),
                np.zeros((len(t), 1)),
            )
        _, y, z = lsim((self.A, B, self.C, D), U, t, X0=z0, interp=True)
        return np.asarray(z).reshape(len(t), -1), np.asarray(y).reshape(len(t), -1)

    def __repr__(self) -> str:
        return (
            f"LinearModel(form={self.form!r}, "
            f"states={list(cast('tuple[str, ...]', self.state_names))}, "
            f"inputs={list(cast('tuple[str, ...]', self.input_names))}, "
            f"outputs={len(cast('tuple[str, ...]', self.output_names))})"
        )
