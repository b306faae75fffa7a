"""Errors as messages in the page, never a server traceback to the user.

``guarded(outputs, message)`` wraps a callback: a bad input (any ``ValueError``: the forms'
``FormError``, ``SpecError``, ``VehicleFileError``, ``TrimError``, the API's argument
checks) becomes its message in the view's message area and leaves the other outputs as they
are. Anything else is a bug: it is logged with its traceback on the server (so tests see it)
and the page says so in one line.
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable
from typing import Any

from dash import html, no_update
from dash.exceptions import PreventUpdate

__all__ = ["guarded", "ok", "error", "LOG"]

LOG = logging.getLogger("airshipsim.apps.gui")


def ok(text: str) -> html.Div:
    """A success message."""
    return html.Div(text, className="ok")


def error(text: str) -> html.Div:
    """An error message (``className="error"``: red in the page, found by the tests)."""
    return html.Div(text, className="error")


def guarded(
    n_outputs: int, message: int, job: bool = False
) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Decorator: exceptions of the callback become ``error(...)`` in output ``message``.

    ``job``: a background job, whose first argument is ``set_progress``; a failed job empties
    its progress bar (the last progress is sent with the result), not left part full."""

    def decorate(fn: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(fn)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            try:
                return fn(*args, **kwargs)
            except PreventUpdate:
                raise
            except ValueError as exc:
                text = str(exc)
            except Exception as exc:  # a bug: logged in full, one line in the page
                LOG.exception("unexpected error in %s", fn.__name__)
                text = f"internal error ({type(exc).__name__}: {exc}); see the server log"
            if job:
                args[0](("0", "1"))
            out: list[Any] = [no_update] * n_outputs
            out[message] = error(text)
            return out

        return wrapper

    return decorate
