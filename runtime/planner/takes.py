"""Takes (issue 11 item 5): plan a story several times with seeds derived from its own, keep the best.

Take 1 is the story as written (its own ``Seed``); take ``k`` plans it with the seed
``take_seed(seed, k)``.  Every take is scored on its planned timeline alone (``score``): the
directions it keeps (requirements met, and check points reached, a timed one at most
``LATE_ALLOWED`` seconds late), then the blows that landed (``hit`` events); the kept take is the
best by that order, the earliest on a tie.  The takes are planned in parallel with
``fanout.fan_out``, one take per worker (each take's own components then in turn in that worker);
every take plans as it would alone, so the same story and the same number of takes give the same
kept take and the same scores whatever ``jobs`` is.  With ``--scheduler`` (``fanout.remote``), the same
``fan_out`` sends the takes to a Dask cluster instead (docs/scale.md), with the same results.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace

from compiler.compiled import CompiledStory
from runtime.motion.library import MotionLibrary
from runtime.timeline import Timeline

from . import fanout
from .plan import plan_story
from .search import SearchLimits

SEED_STEP = 0x9E3779B9
"""The step between takes' seeds: 2^32 / golden ratio (Knuth's multiplicative hashing constant), so
neighbouring takes' seeds are far apart.  Ours; any odd step would give distinct seeds."""
SEED_SPAN = 2 ** 32
"""Seeds are whole numbers from 0 to 2^32 - 1, as the story language's ``Seed`` (compiler/ranges.py)."""
LATE_ALLOWED = 1.0
"""Seconds a timed check point may be reached late and still count as kept: issue 11's measure of kept
directions ("a timed check point counts as kept when reached at most 1 s late")."""


def take_seed(seed: int, take: int) -> int:
    """The seed of take ``take`` (1-based) of a story whose seed is ``seed``; take 1 keeps the story's own."""
    return (seed + (take - 1) * SEED_STEP) % SEED_SPAN


@dataclass(frozen=True)
class TakeScore:
    """One take's seed and score, as the summary and the report list them."""

    take: int
    """1-based."""
    seed: int
    directions_kept: int
    """Requirements met plus check points reached in time (see ``score``)."""
    directions: int
    """Requirements plus check points of the story."""
    blows_landed: int
    """``hit`` events of the take."""
    kept: bool = False


def score(timeline: Timeline) -> tuple[int, int, int]:
    """(directions kept, directions, blows landed) of a planned timeline, from its records alone."""
    kept = total = 0
    for r in timeline.metrics.requirements:
        total += 1
        kept += bool(r.met)
    for c in timeline.characters:
        for cp in c.path:
            total += 1
            if cp.reached is not None and (cp.time is None or cp.reached - cp.time <= LATE_ALLOWED):
                kept += 1
    blows = sum(1 for e in timeline.events if e.kind == "hit")
    return kept, total, blows


def best(scores: list[TakeScore]) -> int:
    """The index of the kept take: most directions kept, then most blows landed, then the earliest."""
    return max(range(len(scores)), key=lambda k: (scores[k].directions_kept, scores[k].blows_landed, -k))


def plan_takes(story: CompiledStory, libraries: Mapping[str, MotionLibrary], takes: int, *,
               limits: SearchLimits = SearchLimits(), jobs: int | None = None,
               progress: Callable[[int, int], None] | None = None,
               ) -> tuple[Timeline, CompiledStory, list[TakeScore]]:
    """Plan ``takes`` takes of ``story``; returns the kept take's timeline, its story (the take's seed) and
    every take's score, in take order.  ``jobs``: worker processes (None: one per core); ``progress``
    receives (takes planned, takes)."""
    stories = [replace(story, seed=take_seed(story.seed, k + 1)) for k in range(takes)]
    workers = min(fanout.worker_count(jobs), takes)
    done = 0

    def finished(_k: int, _timeline: Timeline) -> None:
        nonlocal done
        done += 1
        if progress:
            progress(done, takes)

    if workers > 1 and fanout.available():
        timelines = fanout.fan_out(lambda k: plan_story(stories[k], libraries, limits=limits, jobs=1),
                                   list(range(takes)), workers=workers, on_done=finished)
    else:
        timelines = []
        for k in range(takes):
            timelines.append(plan_story(stories[k], libraries, limits=limits, jobs=jobs))
            finished(k, timelines[-1])
    scores = [TakeScore(k + 1, stories[k].seed, *score(t)) for k, t in enumerate(timelines)]
    chosen = best(scores)
    scores[chosen] = replace(scores[chosen], kept=True)
    return timelines[chosen], stories[chosen], scores


__all__ = ["LATE_ALLOWED", "SEED_STEP", "TakeScore", "best", "plan_takes", "score", "take_seed"]
