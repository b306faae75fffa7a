"""Running a model: ``simulate`` and ``integrate``, batches, initial states, input schedules and
the ``Trajectory`` they return.
"""

from __future__ import annotations
