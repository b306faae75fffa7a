"""The equations of motion: the model pytree, the one right-hand side
``derivatives(t, x, u, model, env)``, the integrators that step it, the varying-mass terms and
the controller protocol.
"""

from __future__ import annotations
