"""Experiment ``cost``: nodes and planning time per second of animation, depths 1 to 5.

The paper (Section VIII): 30 s of video at depth 3 took 5 minutes on a 3 GHz
Pentium 4 dual core (10 times slower than real time); depth 5 took hours; the
cost grows exponentially with depth.  We plan the first seconds of
``stories/deep-vs-shallow.story`` (two boxers 1 m apart) with both characters
at each depth through ``runtime.planner.bench.bench_plan``, in one process
(``jobs=1``: one core; the planner's parallel subtrees would use both), one
depth after another so that no other run of this experiment shares the
machine.  Depth 5 plans a shorter prefix (``deep_seconds``, 0.5 s): a single
depth-5 decision at close range takes minutes on one core.  ``--quick`` plans
1 s at depths 1-4 and times only the first decision at depth 5 (that row has
no per-second figures).

Node counts are exact and deterministic per seed; times are measured and move
with the machine's load (other work on a shared machine slows them down).
"""

from __future__ import annotations

import os
import time
from dataclasses import asdict, dataclass
from typing import Any

from compiler.compiled import CompiledStory
from runtime.motion.libraries import load_libraries
from runtime.progress import LineProgress

from .common import Column, Result, StoryLoader, mean, rounded, variant

STORY = "deep-vs-shallow"


@dataclass(frozen=True)
class Config:
    seeds: int = 1
    seconds: float = 3.0
    """Animation seconds planned at depths below ``deep_from``."""
    deep_seconds: float | None = 0.5
    """Animation seconds planned at depths ``deep_from`` and more; None: time only the first decision."""
    deep_from: int = 5
    depths: tuple[int, ...] = (1, 2, 3, 4, 5)
    story: str = STORY

    @classmethod
    def full(cls) -> Config:
        return cls()

    @classmethod
    def quick(cls) -> Config:
        return cls(seconds=1.0, deep_seconds=None)


COLUMNS = [
    Column("depth", "depth"),
    Column("animation_seconds", "animation (s)", "{:g}"),
    Column("decisions", "decisions"),
    Column("nodes", "nodes"),
    Column("nodes_per_decision", "nodes / decision", "{:.0f}"),
    Column("seconds_per_decision", "s / decision", "{:.3f}"),
    Column("nodes_per_animation_second", "nodes / animation s", "{:.0f}"),
    Column("planning_seconds", "planning (s)", "{:.2f}"),
    Column("real_time_factor", "x real time", "{:.2f}"),
    Column("nodes_per_second", "nodes / s", "{:.0f}"),
    Column("growth", "x previous depth", "{:.1f}"),
]


def first_decision(story: CompiledStory, libraries: dict, depth: int) -> dict[str, Any]:
    """Nodes and seconds of the story's first decision (its first character at 0:00) at ``depth``."""
    from runtime.planner.actors import build_game, requirement_rules
    from runtime.planner.plan import library_views
    from runtime.planner.scene import Simulation, components
    from runtime.planner.search import SearchLimits, search

    sim = Simulation(story, components(story)[0], library_views(story, libraries))
    for a in sim.order:
        if a.enters <= 0:
            sim.enter(a, 0)
    start = time.perf_counter()
    game = build_game(sim.order[0], 0, sim.actors, requirement_rules, sim.standing)
    result = search(game, SearchLimits(depth=depth))
    elapsed = time.perf_counter() - start
    return {"depth": depth, "nodes": result.stats.nodes, "decisions": 1, "planning_seconds": round(elapsed, 3),
            "animation_seconds": None, "actions_before_pruning": None, "actions_after_pruning": None}


def measure(story: CompiledStory, libraries: dict, depth: int, seconds: float | None) -> dict[str, Any]:
    """One measurement: a plan of the first ``seconds`` (``bench_plan``, one process), or the first decision."""
    from runtime.planner.bench import bench_plan

    if seconds is None:
        return first_decision(story, libraries, depth)
    (row,) = bench_plan(story, libraries, [depth], seconds=seconds, jobs=1)
    return row


def run(config: Config, *, stories: StoryLoader, jobs: int | None = None,
        progress: LineProgress | None = None) -> Result:
    """``jobs`` is ignored: the measurement always uses one process."""
    del jobs
    story = stories(config.story)
    libraries = load_libraries(c.library for c in story.characters)
    rows: list[dict[str, Any]] = []
    load_before = _load()
    for depth in config.depths:
        seconds = config.seconds if depth < config.deep_from else config.deep_seconds
        per_seed = []
        for seed in range(config.seeds):
            r = measure(variant(story, seed=seed), libraries, depth, seconds)
            per_seed.append(r)
            if progress:
                progress(f"depth {depth}, seed {seed}: {r['nodes']} nodes in {r['planning_seconds']:.1f} s")
        nodes = sum(r["nodes"] for r in per_seed)
        decisions = sum(r["decisions"] for r in per_seed)
        planning = sum(r["planning_seconds"] for r in per_seed)
        animation = None if seconds is None else seconds * len(per_seed)
        row = {
            "depth": depth, "animation_seconds": seconds, "seeds": len(per_seed), "decisions": decisions,
            "nodes": nodes, "nodes_per_decision": round(nodes / max(decisions, 1), 1),
            "seconds_per_decision": round(planning / max(decisions, 1), 4),
            "nodes_per_animation_second": None if animation is None else round(nodes / animation, 1),
            "planning_seconds": round(planning, 3),
            "real_time_factor": None if animation is None else round(planning / animation, 4),
            "nodes_per_second": round(nodes / planning, 1) if planning > 0 else None,
            "actions_before_pruning": rounded(mean(r["actions_before_pruning"] for r in per_seed), 2),
            "actions_after_pruning": rounded(mean(r["actions_after_pruning"] for r in per_seed), 2),
        }
        prev = rows[-1] if rows else None
        row["growth"] = (round(row["nodes_per_decision"] / prev["nodes_per_decision"], 2)
                         if prev and prev["nodes_per_decision"] else None)
        rows.append(row)
    at3 = next((r for r in rows if r["depth"] == 3 and r["real_time_factor"] is not None), None)
    growth = [r["growth"] for r in rows if r["growth"] is not None]
    finding = ""
    if at3:
        finding = (f"Depth 3 plans at {at3['real_time_factor']:.2f} x real time on one core here (the paper: 10 x "
                   "on its 2007 machine). ")
    if growth:
        finding += ("Nodes per decision grow by a factor of " + ", ".join(f"{g:.1f}" for g in growth)
                    + " from one depth to the next: exponential, as in the paper.")
    deep = ("the first decision only" if config.deep_seconds is None else f"the first {config.deep_seconds:g} s")
    setup = (f"stories/{config.story}.story, both boxers at each depth; the first {config.seconds:g} s at depths "
             f"below {config.deep_from}, {deep} at depth {config.deep_from} and deeper; seeds 0..{config.seeds - 1}; "
             f"one process. Load average before: {load_before}.")
    return Result(
        name="cost", title="Planning cost by depth",
        claim="Cost grows exponentially with depth; depth 3 ran 10 x slower than real time on a 3 GHz Pentium 4 "
              "dual core (2007), depth 5 took hours.",
        setup=setup, columns=COLUMNS, rows=rows, finding=finding,
        config={**asdict(config), "load_average_before": load_before})


def _load() -> str:
    try:
        return ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover - not every platform has it
        return "unknown"


def plot(result: Result, ax: Any) -> None:
    """Nodes per decision and the real-time factor by depth, both on log scales."""
    rows = result.rows
    depths = [r["depth"] for r in rows]
    ax.semilogy(depths, [r["nodes_per_decision"] for r in rows], "o-", color="#2e86ab", label="nodes per decision")
    ax.set_xticks(depths)
    ax.set_xlabel("depth (both characters)")
    ax.set_ylabel("nodes per decision", color="#2e86ab")
    twin = ax.twinx()
    timed = [r for r in rows if r["real_time_factor"] is not None]
    twin.semilogy([r["depth"] for r in timed], [r["real_time_factor"] for r in timed], "s--", color="#d1495b",
                  label="x real time")
    twin.axhline(10.0, color="#d1495b", lw=0.8, ls=":")
    twin.annotate("paper, depth 3: 10 x", (depths[0], 10.0), textcoords="offset points", xytext=(2, 3), fontsize=8,
                  color="#d1495b")
    twin.set_ylabel("planning seconds per animation second", color="#d1495b")
    ax.set_title("planning cost")

