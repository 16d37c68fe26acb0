"""`stagefight bench plan`: nodes per second and the real-time factor of planning a story at several depths."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping

from compiler.compiled import CompiledStory
from runtime.motion.library import MotionLibrary

from .plan import plan_story
from .search import SearchLimits


def bench_plan(story: CompiledStory, libraries: Mapping[str, MotionLibrary], depths: list[int], *,
               seconds: float | None = None, jobs: int | None = None,
               limits: SearchLimits = SearchLimits()) -> list[dict]:
    """Plan ``story`` (its first ``seconds``) with every character at each depth; one row per depth
    (``limits`` give the rest: ``exact``)."""
    if seconds is not None:
        story = dataclasses.replace(story, length=min(story.length, seconds))
    rows = []
    for depth in depths:
        start = time.perf_counter()
        tl = plan_story(story, libraries, limits=dataclasses.replace(limits, depth=depth), jobs=jobs)
        elapsed = time.perf_counter() - start
        chars = tl.metrics.characters.values()
        nodes = sum(c.nodes for c in chars)
        decisions = sum(c.decisions for c in chars)
        before = sum(c.actions_before_pruning * c.decisions for c in chars) / max(decisions, 1)
        after = sum(c.actions_after_pruning * c.decisions for c in chars) / max(decisions, 1)
        rows.append({
            "depth": depth, "nodes": nodes, "decisions": decisions,
            "nodes_per_second": round(nodes / elapsed, 1), "planning_seconds": round(elapsed, 3),
            "animation_seconds": story.length, "real_time_factor": round(elapsed / story.length, 4),
            "actions_before_pruning": round(before, 2), "actions_after_pruning": round(after, 2),
        })
    return rows


def format_table(rows: list[dict]) -> str:
    head = f"{'depth':>5} {'nodes':>10} {'nodes/s':>10} {'planning s':>10} {'anim s':>7} {'x real time':>11} {'actions/node':>14}"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(f"{r['depth']:>5} {r['nodes']:>10} {r['nodes_per_second']:>10.0f} {r['planning_seconds']:>10.2f} "
                     f"{r['animation_seconds']:>7.1f} {r['real_time_factor']:>11.3f} "
                     f"{r['actions_before_pruning']:>6.1f} -> {r['actions_after_pruning']:<5.1f}")
    lines.append("(x real time: planning seconds per second of animation; the paper needed 10x at depth 3)")
    return "\n".join(lines)
