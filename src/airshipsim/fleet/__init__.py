"""Many vehicles in one compiled loop: the fleet simulation, its contacts and broad phase, its
trajectory, summaries and plots.
"""

from __future__ import annotations
