"""The papers' case studies, reproduced on the public API (tests, docs and the report)."""

from __future__ import annotations
