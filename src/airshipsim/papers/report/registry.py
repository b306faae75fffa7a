"""The report's registry: one ``Section`` per case study, each a function that reruns it on
the public API (``airshipsim.papers.cases``) and returns rows (paper beside ours) and figures.

A new case study is one ``@section(...)`` entry: the builder finds it in ``SECTIONS``.
"""

from __future__ import annotations

import io
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "Row",
    "SectionResult",
    "Section",
    "SECTIONS",
    "section",
    "shared_value",
    "png",
    "subplots",
]

_Run = TypeVar("_Run", bound=Callable[..., "SectionResult"])
_T = TypeVar("_T")


def _text(value: object, digits: int = 4) -> str:
    if value is None:
        return "not given"
    if isinstance(value, str):
        return value
    if isinstance(value, complex):
        if value.imag == 0:
            return f"{value.real:.{digits}g}"
        return f"{value.real:.{digits}g} ± {abs(value.imag):.{digits}g}i"
    if isinstance(value, float) and not math.isfinite(value):
        return "none"
    return f"{value:.{digits}g}"


@dataclass(frozen=True)
class Row:
    """One number of the paper beside ours.

    ``paper`` and ``ours`` are numbers (float or complex), text, or None (not given);
    ``tolerance`` says what the test suite checks (text, with the test file in the section);
    ``note`` explains a difference.
    """

    quantity: str
    paper: object
    ours: object
    unit: str = ""
    tolerance: str = ""
    note: str = ""

    def difference(self) -> str:
        """``ours - paper`` (and in % of ``|paper|``), or empty when either is not a number."""
        numbers = (int, float, complex)
        if not (isinstance(self.paper, numbers) and isinstance(self.ours, numbers)):
            return ""
        delta = self.ours - self.paper
        if isinstance(delta, complex) and delta.imag != 0:
            text = f"|Δ| = {abs(delta):.3g}"
        else:
            text = f"{delta.real:+.3g}"
        if abs(self.paper) > 0:
            text += f" ({100.0 * abs(delta) / abs(self.paper):.2g} %)"
        return text

    def cells(self) -> tuple:
        """The row as text: quantity, paper, ours, difference, tolerance, note."""
        unit = f" [{self.unit}]" if self.unit else ""
        return (
            self.quantity + unit,
            _text(self.paper),
            _text(self.ours),
            self.difference(),
            self.tolerance,
            self.note,
        )


@dataclass
class SectionResult:
    """What a case study shows: ``rows``, ``figures`` as ``(caption, PNG bytes)``, ``notes``."""

    rows: list = field(default_factory=list)
    figures: list = field(default_factory=list)
    notes: list = field(default_factory=list)


@dataclass(frozen=True)
class Section:
    """A case study: ``key``, ``seed`` (000-003), ``title``, ``tests`` (the test files that
    check the same numbers) and ``run(fast, shared) -> SectionResult``.

    ``shared`` is a dict that lives for one report run: sections that start from the same
    operating point get it with ``shared_value`` instead of trimming again.
    """

    key: str
    seed: str
    title: str
    tests: str
    run: Callable


SECTIONS: dict[str, Section] = {}


def section(key: str, seed: str, title: str, tests: str) -> Callable[[_Run], _Run]:
    """Register ``run(fast, shared) -> SectionResult`` as the case study ``key``."""

    def register(run: _Run) -> _Run:
        if key in SECTIONS:
            raise ValueError(f"report section {key!r} is registered twice")
        SECTIONS[key] = Section(key, seed, title, tests, run)
        return run

    return register


def shared_value(shared: dict[str, Any], key: str, make: Callable[[], _T]) -> _T:
    """``shared[key]``, made by ``make()`` the first time in this report run."""
    if key not in shared:
        shared[key] = make()
    return shared[key]


def png(fig: Figure, dpi: float = 110) -> bytes:
    """A matplotlib figure as PNG bytes (the figure is closed)."""
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return buffer.getvalue()


def subplots(*args: Any, **kwargs: Any) -> tuple[Figure, Any]:
    """``matplotlib.pyplot.subplots`` on the file-only Agg backend."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt.subplots(*args, **kwargs)
