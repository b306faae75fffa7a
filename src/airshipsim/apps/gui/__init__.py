"""The browser GUI of airshipsim (plotly Dash): ``airshipsim gui`` serves it on localhost.

Views: vehicle (preset or upload, key parameters), environment and initial state, inputs or
autopilot, run (time histories, 3-D path), trim and modes, flight-record comparison, fleet
(seed 000 mission 1). It calls only the public API; docs/gui.md describes it.
"""

from __future__ import annotations

from airshipsim.apps.gui.app import create_app

__all__ = ["create_app"]
