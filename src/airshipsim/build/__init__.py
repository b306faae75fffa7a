"""From a vehicle description to a runnable Model: ``build_model(spec) -> Model``, with one
registry from each model name to its spec and builder."""

from __future__ import annotations

from airshipsim.build.check import check_vehicle

__all__ = ["check_vehicle"]
