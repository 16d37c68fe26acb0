"""Experiment ``chase``: time to catch a depth-2 runaway for chasers of depth 2, 3, 4 (and 5).

The paper (Section VIII-B, Fig. 9 left): "When we increase the intelligence
level of the chaser to four and lower that of the escaper to two, the chaser
can catch the escaper quickly.  Further increasing the intelligence level
generates similar results."  We plan ``stories/the-catch.story`` (running
library; HOUND chases RABBIT in an open park, 3 m apart, RABBIT facing away)
for the first ``length`` seconds with seeds 0..N-1 and each chaser depth,
the runaway at depth 2.

**Caught**: a ``catch`` event whose catcher is the chaser and whose target is
the runaway (the running library's catch: a reach with both hands that lands
on the runaway's body).  **Time to catch**: the first such event.  Runs without
a catch are reported as not caught (their time is not averaged); the mean and
closest distance between the two roots, and the share of frames within 1 m,
show how near the chaser got.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from compiler.compiled import CompiledStory
from runtime.motion.libraries import load_libraries
from runtime.progress import LineProgress

from .common import (
    Column,
    Result,
    StoryLoader,
    floor_track,
    mean,
    parallel_map,
    rounded,
    variant,
    with_intelligence,
)

STORY = "the-catch"
REACH = 1.0
"""Metres: "within reach" for the share of frames reported (the planner's attack range)."""


@dataclass(frozen=True)
class Config:
    seeds: int = 20
    length: float = 30.0
    chaser_depths: tuple[int, ...] = (2, 3, 4, 5)
    runaway_depth: int = 2
    story: str = STORY
    fig9: str | None = None
    """Also plan this story (the paper's own scene, Fig. 9 left: the two start face to face,
    ``stories/fig9-face-off.story``) for each chaser depth over the same seeds, for at most its own
    length; its rows say ``scene`` = the stem.  The open-ground chase above cannot be won by depth
    with equal speed and grip (docs/results.md, section 2); issue 11 asks for the paper's scene."""
    exact: bool = False
    """Search every variant at every ply (``SearchLimits(exact=True)``, the paper's tree) instead of one
    clip per kind beyond the decider's own choice (``constants.FINE_PLIES``).  With the coarse plies a
    depth-4 chaser plans its catch against the runaway's median sidestep, and the runaway's own (fine)
    root choice slips out of it: the-catch, depth 4 against 2, missed 4 of 20 runs that way; exact, it
    missed none of them (docs/results.md, section 2).  About 15 times the planning time of a chase."""

    @classmethod
    def full(cls) -> Config:
        return cls(fig9=FIG9)

    @classmethod
    def quick(cls) -> Config:
        return cls(seeds=10, length=30.0, chaser_depths=(2, 3, 4), fig9=FIG9)


FIG9 = "fig9-face-off"
"""The stem of the paper's own chase scene (Fig. 9 left, as we read it)."""


COLUMNS = [
    Column("scene", "scene"),
    Column("chaser_depth", "chaser depth"),
    Column("runaway_depth", "runaway depth"),
    Column("runs", "runs"),
    Column("caught", "caught"),
    Column("catch_rate", "catch rate", "{:.2f}"),
    Column("mean_time_to_catch_s", "mean time to catch (s)", "{:.2f}"),
    Column("mean_distance_m", "mean distance (m)", "{:.2f}"),
    Column("closest_m", "closest (m)", "{:.2f}"),
    Column("within_reach", f"share within {REACH:g} m", "{:.3f}"),
]


def chase_run(story: CompiledStory, config: Config, depth: int, seed: int, libraries: dict) -> dict[str, Any]:
    """Plan one chase; its catch time (None: never) and distances."""
    from runtime.planner import SearchLimits, plan_story

    chaser, runaway = _roles(story)
    s = variant(story, seed=seed, length=config.length)
    s = with_intelligence(with_intelligence(s, chaser, depth), runaway, config.runaway_depth)
    tl = plan_story(s, libraries, limits=SearchLimits(exact=config.exact), jobs=1)
    times = [e.time for e in tl.events if e.kind == "catch" and e.who == chaser and e.other == runaway]
    a, b = tl.character(chaser), tl.character(runaway)
    seen = a.visible & b.visible
    d = np.hypot(*(floor_track(a) - floor_track(b))[seen].T)
    return {"depth": depth, "seed": seed, "catch_s": min(times) if times else None,
            "mean_m": float(d.mean()), "closest_m": float(d.min()), "within": float((d <= REACH).mean())}


def _roles(story: CompiledStory) -> tuple[str, str]:
    """The first character who chases someone, and that one."""
    for c in story.characters:
        for o in c.opponents:
            if o.role == "chases":
                return c.name, o.name
    raise ValueError(f"{story.source}: nobody chases anybody")


def run(config: Config, *, stories: StoryLoader, jobs: int | None = None,
        progress: LineProgress | None = None) -> Result:
    scenes = [config.story] + ([config.fig9] if config.fig9 else [])
    story_of = {stem: stories(stem) for stem in scenes}
    libraries = load_libraries(c.library for st in story_of.values() for c in st.characters)
    # the costliest runs first, so that the workers finish together
    tasks = sorted(((d, s, stem) for stem in scenes for d in config.chaser_depths for s in range(config.seeds)),
                   key=lambda t: (-t[0], t[1], scenes.index(t[2])))
    runs = parallel_map(lambda t: {**chase_run(story_of[t[2]], config, t[0], t[1], libraries), "scene": t[2]}, tasks,
                        jobs=jobs, progress=progress, label=lambda t: f"{t[2]}, chaser depth {t[0]}, seed {t[1]}")
    rows: list[dict[str, Any]] = []
    for stem, depth in ((stem, d) for stem in scenes for d in config.chaser_depths):
        mine = [r for r in runs if r["depth"] == depth and r["scene"] == stem]
        caught = [r["catch_s"] for r in mine if r["catch_s"] is not None]
        rows.append({
            "scene": stem, "chaser_depth": depth, "runaway_depth": config.runaway_depth, "runs": len(mine), "caught": len(caught),
            "catch_rate": round(len(caught) / len(mine), 4) if mine else None,
            "mean_time_to_catch_s": rounded(mean(caught)),
            "mean_distance_m": rounded(mean(r["mean_m"] for r in mine)),
            "closest_m": rounded(min((r["closest_m"] for r in mine), default=None)),
            "within_reach": rounded(mean(r["within"] for r in mine), 4),
            "catch_times_s": [rounded(r["catch_s"]) for r in sorted(mine, key=lambda r: r["seed"])],
            "mean_distance_by_seed_m": [rounded(r["mean_m"]) for r in sorted(mine, key=lambda r: r["seed"])],
        })
    total = sum(r["caught"] for r in rows)
    if total == 0:
        finding = (f"No chaser caught the runaway in any of the {len(runs)} runs of {config.length:g} s. "
                   "The claim does not reproduce; the distances show how near each chaser got.")
    else:
        parts = [f"{r['scene']}, depth {r['chaser_depth']}: {r['caught']}/{r['runs']} caught" +
                 (f" in {r['mean_time_to_catch_s']:.1f} s on average" if r["mean_time_to_catch_s"] is not None else "")
                 for r in rows]
        finding = "; ".join(parts) + "."
    setup = (f"stories/{'.story and stories/'.join(scenes)}.story, first {config.length:g} s, seeds 0..{config.seeds - 1}; chaser depth "
             f"{', '.join(map(str, config.chaser_depths))} against a runaway of depth {config.runaway_depth}; styles "
             "chaser and runaway (running library)"
             + ("; every variant searched at every ply (exact)." if config.exact else "."))
    return Result(
        name="chase", title="Time to catch a depth-2 runaway",
        claim="A chaser two levels deeper than its runaway catches it quickly; deeper still gives similar results "
              "(Section VIII-B, Fig. 9 left).",
        setup=setup, columns=COLUMNS, rows=rows, finding=finding, config=asdict(config))


def plot(result: Result, ax: Any) -> None:
    """Mean distance by chaser depth (one dot per seed), one line and colour per scene, with the catch rate
    written beside each point."""
    rows = result.rows
    scenes = list(dict.fromkeys(r.get("scene", "") for r in rows))
    colours = ("#d1495b", "#2e86ab", "#3a7d44", "#7d5ba6")
    for k, stem in enumerate(scenes):
        mine = [r for r in rows if r.get("scene", "") == stem]
        colour = colours[k % len(colours)]
        shift = 0.08 * (k - (len(scenes) - 1) / 2)
        for r in mine:
            ys = [y for y in r["mean_distance_by_seed_m"] if y is not None]
            ax.scatter([r["chaser_depth"] + shift] * len(ys), ys, color=colour, alpha=0.35, s=14)
            if r["mean_distance_m"] is not None:
                ax.annotate(f"{r['caught']}/{r['runs']}", (r["chaser_depth"] + shift, r["mean_distance_m"]),
                            textcoords="offset points", xytext=(6, 4), fontsize=8, color=colour)
        ax.plot([r["chaser_depth"] + shift for r in mine], [r["mean_distance_m"] for r in mine], "o-", color=colour,
                label=f"{stem or 'chase'}: mean distance (caught/runs beside)")
    ax.set_xticks(sorted({r["chaser_depth"] for r in rows}))
    ax.set_xlabel(f"chaser depth (runaway depth {rows[0]['runaway_depth'] if rows else '-'})")
    ax.set_ylabel("mean chaser-runaway distance (m)")
    ax.set_title("chase: distance kept and catches")
    ax.legend(fontsize=8)
