"""The seed papers' case studies (``cases``) and the HTML report that reruns them (``report``)."""

from __future__ import annotations
