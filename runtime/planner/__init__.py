"""runtime.planner: every character's actions over the story, by min-max search, as a ``Timeline``.

Front door: ``plan_story(story, libraries, limits=SearchLimits(...))`` (``plan.py``).
The search itself is ``search.search(game, limits)``; ``scene`` runs the
story's clock, ``directions`` keeps its check points and requirements,
``tracks`` turns performed actions into per-frame poses, ``metrics`` sums
them up.  This module only re-exports.
"""

from __future__ import annotations

from .constants import TICKS_PER_SECOND
from .plan import assemble, plan_story
from .search import SearchLimits

__all__ = ["TICKS_PER_SECOND", "SearchLimits", "assemble", "plan_story"]
