"""From a vehicle description to a runnable Model: ``build_model(spec) -> Model``, with one
registry from each model name to its spec and builder."""

from __future__ import annotations
