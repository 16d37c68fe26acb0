"""Experiment ``intelligence``: a depth-4 boxer against a depth-2 boxer, over many seeds.

The paper (Section VIII-B, Fig. 8 middle): "the intelligent fighter always
wins the match as its decision is based on greater expansion of the game
tree".  We plan ``stories/deep-vs-shallow.story`` (two boxers of the same
style, ``boxer``) for the first ``length`` seconds with seeds 0..N-1.  The seed
moves the start poses a little (up to 3 cm and 3 degrees), so every bout
differs.  On odd seeds the two characters swap intelligences, so the deeper
one is listed first (and decides first on ties) in half the bouts and starts
on the other mark in the other half.

**Win**: the deeper boxer wins a bout when it dealt more damage than it took
(damage D = |V| / V0 * w_part summed over the blows that landed); equal damage
(usually none at all) is a draw.  The win rate counts draws as not won.  The
table also says who landed the first damaging blow, and the summary how
often that one won and how the deeper boxer did first and second in the cast
(the first of the cast decides first when both must choose at once).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import asdict, dataclass
from typing import Any

from compiler.compiled import CompiledStory
from runtime.motion.libraries import load_libraries
from runtime.progress import LineProgress
from runtime.timeline import BlowDetail

from .common import (
    Column,
    Result,
    StoryLoader,
    mean,
    parallel_map,
    rounded,
    variant,
    with_intelligence,
)

STORY = "deep-vs-shallow"


@dataclass(frozen=True)
class Config:
    seeds: int = 20
    length: float = 10.0
    """Seconds of each bout (the story's first seconds)."""
    deep: int = 4
    shallow: int = 2
    story: str = STORY
    gap: float | None = 1.6
    """Metres between the two boxers at the start (None: as the story places them, 0.8 m).  At the
    story's 0.8 m both start inside each other's reach and whoever is first in the cast (it decides
    first when both choose at once) lands a blow before the other can answer, whatever its depth
    (measured: the first of the cast won every bout of 4 at 0.8 m); from 1.6 m a blow has to be
    set up."""

    @classmethod
    def full(cls) -> Config:
        return cls()

    @classmethod
    def quick(cls) -> Config:
        return cls(seeds=6, length=6.0)


COLUMNS = [
    Column("seed", "seed"),
    Column("deeper", "deeper boxer"),
    Column("damage_deeper", "damage by deeper", "{:.3f}"),
    Column("damage_shallower", "damage by shallower", "{:.3f}"),
    Column("hits_deeper", "hits by deeper"),
    Column("hits_shallower", "hits by shallower"),
    Column("falls_deeper", "falls of deeper"),
    Column("falls_shallower", "falls of shallower"),
    Column("first_blow", "first blow by"),
    Column("winner", "winner"),
]


def bout(story: CompiledStory, config: Config, seed: int, libraries: dict) -> dict[str, Any]:
    """Plan one bout of ``story`` and reduce it to the row of the table."""
    from runtime.planner import plan_story

    story = variant(story, seed=seed, length=config.length)
    if config.gap is not None:
        story = with_gap(story, config.gap)
    first, second = (c.name for c in story.characters[:2])
    deep, shallow = (first, second) if seed % 2 == 0 else (second, first)
    story = with_intelligence(with_intelligence(story, deep, config.deep), shallow, config.shallow)
    timeline = plan_story(story, libraries, jobs=1)
    m = timeline.metrics.characters
    d, s = m[deep], m[shallow]
    first_hit = next((e.who for e in timeline.events
                      if e.kind == "hit" and isinstance(e.detail, BlowDetail) and e.detail.damage > 0), None)
    dealt, taken = d.damage_dealt, d.damage_taken
    winner = "deeper" if dealt > taken else "shallower" if dealt < taken else "draw"
    return {
        "seed": seed, "deeper": deep, "shallower": shallow,
        "damage_deeper": round(dealt, 4), "damage_shallower": round(s.damage_dealt, 4),
        "hits_deeper": d.hits_landed, "hits_shallower": s.hits_landed,
        "falls_deeper": d.falls, "falls_shallower": s.falls,
        "first_blow": None if first_hit is None else "deeper" if first_hit == deep else "shallower",
        "deeper_listed_first": deep == first, "winner": winner,
    }


def with_gap(story: CompiledStory, gap: float) -> CompiledStory:
    """The story with its second character moved along the line from the first to ``gap`` metres from it."""
    a, b = story.characters[:2]
    dx, dy = b.start[0] - a.start[0], b.start[1] - a.start[1]
    norm = math.hypot(dx, dy) or 1.0
    moved = dataclasses.replace(b, start=(a.start[0] + gap * dx / norm, a.start[1] + gap * dy / norm))
    return dataclasses.replace(story, characters=(a, moved, *story.characters[2:]))


def run(config: Config, *, stories: StoryLoader, jobs: int | None = None,
        progress: LineProgress | None = None) -> Result:
    story = stories(config.story)
    libraries = load_libraries(c.library for c in story.characters)
    rows = parallel_map(lambda seed: bout(story, config, seed, libraries), list(range(config.seeds)), jobs=jobs,
                        progress=progress, label=lambda seed: f"seed {seed}")
    wins = sum(r["winner"] == "deeper" for r in rows)
    losses = sum(r["winner"] == "shallower" for r in rows)
    draws = len(rows) - wins - losses
    summary = {
        "win_rate_deeper": round(wins / len(rows), 4) if rows else None,
        "wins": wins, "draws": draws, "losses": losses, "seeds": len(rows),
        "deep": config.deep, "shallow": config.shallow, "bout_seconds": config.length,
        "mean_damage_deeper": rounded(mean(r["damage_deeper"] for r in rows), 4),
        "mean_damage_shallower": rounded(mean(r["damage_shallower"] for r in rows), 4),
        # diagnostics: who else wins (the first to land a blow, the first in cast order)
        "first_blow_won": sum(r["first_blow"] is not None and r["first_blow"] == r["winner"] for r in rows),
        "wins_listed_first": sum(r["winner"] == "deeper" for r in rows if r["deeper_listed_first"]),
        "wins_listed_second": sum(r["winner"] == "deeper" for r in rows if not r["deeper_listed_first"]),
    }
    always = wins == len(rows)
    finding = (f"The depth-{config.deep} boxer won {wins} of {len(rows)} bouts ({draws} drawn, {losses} lost): "
               f"mean damage {summary['mean_damage_deeper']} dealt against {summary['mean_damage_shallower']} taken. "
               + ("As in the paper, the deeper one always wins." if always else
                  "The paper's \"always wins\" does not hold here." if wins < len(rows) else "")
               + f" Whoever landed the first damaging blow won {summary['first_blow_won']} of {len(rows)} bouts; "
               f"the deeper boxer won {summary['wins_listed_first']} of its bouts as the first of the cast and "
               f"{summary['wins_listed_second']} as the second.")
    where = "" if config.gap is None else f", starting {config.gap:g} m apart"
    setup = (f"stories/{config.story}.story{where}, first {config.length:g} s, seeds 0..{config.seeds - 1}; one boxer at "
             f"depth {config.deep}, the other at depth {config.shallow} (swapped on odd seeds); style boxer for both. "
             "Win: more damage dealt than taken.")
    return Result(
        name="intelligence", title=f"Depth {config.deep} against depth {config.shallow} (boxing)",
        claim="The deeper (depth 4) boxer always beats the depth-2 boxer (Section VIII-B, Fig. 8 middle).",
        setup=setup, columns=COLUMNS, rows=rows, summary=summary, finding=finding, config=asdict(config))


def plot(result: Result, ax: Any) -> None:
    """Damage dealt by each boxer, bout by bout."""
    import numpy as np

    rows = result.rows
    x = np.arange(len(rows))
    ax.bar(x - 0.2, [r["damage_deeper"] for r in rows], 0.4, label=f"depth {result.summary['deep']}",
           color="#d1495b")
    ax.bar(x + 0.2, [r["damage_shallower"] for r in rows], 0.4, label=f"depth {result.summary['shallow']}",
           color="#2e86ab")
    ax.set_xticks(x, [str(r["seed"]) for r in rows])
    ax.set_xlabel("seed")
    ax.set_ylabel("damage dealt")
    ax.set_title(f"win rate of the deeper boxer: {result.summary['win_rate_deeper']:.2f} "
                 f"({result.summary['wins']} won, {result.summary['draws']} drawn, {result.summary['losses']} lost)")
    ax.legend()
