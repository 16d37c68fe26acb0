"""`stagefight bench plan`: nodes per second, the real-time factor and the peak memory of planning a
scene at several depths, and how a crowd's planning scales with cores.

Each measurement plans in a forked process of its own (``fanout.Workers``), so that its peak memory
is its own (the resident set of the planning process at its highest, the libraries included, and of
its largest worker) and its CPU time counts its workers'.  The machine is often shared: wall time
then says little, CPU time (``cpu_seconds``, ``nodes_per_cpu_second``) much more.
"""

from __future__ import annotations

import dataclasses
import os
import resource
import sys
import time
from collections.abc import Mapping
from typing import Any

from compiler.compiled import CompiledStory
from runtime.motion.library import MotionLibrary

from . import fanout
from .plan import plan_story
from .search import SearchLimits


def bench_plan(story: CompiledStory, libraries: Mapping[str, MotionLibrary], depths: list[int], *,
               scene: str = "story", seconds: float | None = None, jobs: int | None = None,
               limits: SearchLimits = SearchLimits()) -> list[dict[str, Any]]:
    """Plan ``story`` (its first ``seconds``) with every character at each depth; one row per depth
    (``limits`` give the rest: ``exact``), named ``scene``."""
    if seconds is not None:
        story = dataclasses.replace(story, length=min(story.length, seconds))
    return [measure_plan(story, libraries, dataclasses.replace(limits, depth=depth), scene=scene, jobs=jobs)
            for depth in depths]


def bench_scaling(story: CompiledStory, libraries: Mapping[str, MotionLibrary], depth: int, *,
                  scene: str = "crowd", seconds: float | None = None, jobs: int | None = None,
                  limits: SearchLimits = SearchLimits()) -> list[dict[str, Any]]:
    """Plan ``story`` with one job and then with ``jobs`` (None: every core), back to back; the second
    row reports ``speedup_over_one_job`` (planning seconds with one job over those with ``jobs``) and
    ``cpu_speedup_estimate`` (one job's CPU seconds over the parent's plus an even share of the
    workers': what an idle machine would give if the schedule is balanced)."""
    if seconds is not None:
        story = dataclasses.replace(story, length=min(story.length, seconds))
    lim = dataclasses.replace(limits, depth=depth)
    one = measure_plan(story, libraries, lim, scene=scene, jobs=1)
    many = measure_plan(story, libraries, lim, scene=scene, jobs=jobs)
    many["speedup_over_one_job"] = round(one["planning_seconds"] / max(many["planning_seconds"], 1e-9), 2)
    # on a shared machine wall time says little: the same from CPU time, as if every worker had a
    # core to itself and the work were spread evenly (the parent's own CPU time is the serial part)
    workers_cpu = many["cpu_seconds"] - many["parent_cpu_seconds"]
    critical = many["parent_cpu_seconds"] + workers_cpu / max(many["jobs"], 1)
    many["cpu_speedup_estimate"] = round(one["cpu_seconds"] / max(critical, 1e-9), 2)
    return [one, many]


def measure_plan(story: CompiledStory, libraries: Mapping[str, MotionLibrary], limits: SearchLimits, *,
                 scene: str, jobs: int | None) -> dict[str, Any]:
    """One row: ``story`` planned with ``limits`` and ``jobs``, in a process of its own when it can fork."""
    if not fanout.available():
        return _measure((story, libraries, limits, scene, jobs))
    with fanout.Workers(1, (story, libraries, limits, scene, jobs)) as pool:
        return pool.submit(_measure).result()


def _peak_mb(who: int) -> float:
    """``ru_maxrss`` in megabytes (kilobytes on Linux, bytes on macOS)."""
    peak = resource.getrusage(who).ru_maxrss
    return peak / (1 << 20) if sys.platform == "darwin" else peak / 1024


def _measure(inherited: tuple[CompiledStory, Mapping[str, MotionLibrary], SearchLimits, str, int | None]) -> dict[str, Any]:
    story, libraries, limits, scene, jobs = inherited
    workers = fanout.worker_count(jobs)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu0 = time.process_time()
    start = time.perf_counter()
    tl = plan_story(story, libraries, limits=limits, jobs=jobs)
    elapsed = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    own = time.process_time() - cpu0
    cpu = own + (after.ru_utime - children.ru_utime) + (after.ru_stime - children.ru_stime)
    chars = tl.metrics.characters.values()
    nodes = sum(c.nodes for c in chars)
    decisions = sum(c.decisions for c in chars)
    before = sum(c.actions_before_pruning * c.decisions for c in chars) / max(decisions, 1)
    kept = sum(c.actions_after_pruning * c.decisions for c in chars) / max(decisions, 1)
    return {
        "scene": scene, "depth": limits.depth, "exact": limits.exact, "jobs": workers,
        "characters": len(story.characters), "nodes": nodes, "decisions": decisions,
        "nodes_per_second": round(nodes / elapsed, 1), "nodes_per_cpu_second": round(nodes / max(cpu, 1e-9), 1),
        "planning_seconds": round(elapsed, 3), "cpu_seconds": round(cpu, 3), "parent_cpu_seconds": round(own, 3),
        "seconds_per_decision": round(elapsed / max(decisions, 1), 3),
        "animation_seconds": story.length, "real_time_factor": round(elapsed / story.length, 4),
        "peak_memory_mb": round(max(_peak_mb(resource.RUSAGE_SELF), _peak_mb(resource.RUSAGE_CHILDREN)), 1),
        "actions_before_pruning": round(before, 2), "actions_after_pruning": round(kept, 2),
        "load_average": round(os.getloadavg()[0], 2) if hasattr(os, "getloadavg") else None,
    }


def format_table(rows: list[dict[str, Any]]) -> str:
    head = (f"{'scene':>9} {'depth':>5} {'jobs':>4} {'nodes':>10} {'nodes/s':>9} {'nodes/cpu s':>11} {'planning s':>10} "
            f"{'cpu s':>8} {'anim s':>6} {'x real time':>11} {'peak MB':>7} {'actions/node':>14} {'speed-up (cpu est.)':>19}")
    lines = [head, "-" * len(head)]
    for r in rows:
        up = r.get("speedup_over_one_job")
        est = r.get("cpu_speedup_estimate")
        shown = f"{up:.2f}x ({est:.2f}x)" if up is not None and est is not None else ""
        lines.append(f"{r['scene']:>9} {r['depth']:>5} {r['jobs']:>4} {r['nodes']:>10} {r['nodes_per_second']:>9.0f} "
                     f"{r['nodes_per_cpu_second']:>11.0f} {r['planning_seconds']:>10.2f} {r['cpu_seconds']:>8.2f} "
                     f"{r['animation_seconds']:>6.1f} {r['real_time_factor']:>11.3f} {r['peak_memory_mb']:>7.0f} "
                     f"{r['actions_before_pruning']:>6.1f} -> {r['actions_after_pruning']:<5.1f} "
                     f"{shown:>19}")
    lines.append("(x real time: planning seconds per second of animation; the paper needed 10x at depth 3; "
                 "speed-up: one job's planning seconds over all cores', and the same from CPU time)")
    return "\n".join(lines)
