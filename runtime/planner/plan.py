"""The planner's front door: a whole story planned, step by step, into a ``Timeline``.

``plan_story`` (re-exported as ``runtime.planner.plan_story``) runs these steps:

1. ``library_views``: one ``LibView`` per motion library the cast uses, with the
   story's TABLE records;
2. ``scene.components``: the groups of characters that can interact;
3. ``simulate``: each component's ``scene.Simulation``, in forked worker
   processes when there are several and ``jobs`` allows, else one after
   another with a ``parallel.SearchPool`` sharing out each search's subtrees;
4. ``assemble``: every character's track, the events, the props' tracks and
   the metrics (``metrics.metrics_of``), in cast order.

Components never interact and the merge is in cast order, so any ``jobs``
gives the same bytes.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from compiler.compiled import CompiledStory
from runtime.motion.library import MotionLibrary
from runtime.progress import Progress
from runtime.timeline import Event, IntelligenceDetail, PropTrack, StyleDetail, Timeline

from . import fanout
from .actors import ticks
from .libview import LibView, build_view
from .metrics import metrics_of
from .parallel import SearchPool
from .scene import ComponentResult, Simulation, components
from .search import SearchLimits
from .tracks import build_tracks


def plan_story(story: CompiledStory, libraries: Mapping[str, MotionLibrary], *,
               limits: SearchLimits = SearchLimits(), jobs: int | None = 1,
               progress: Progress | None = None) -> Timeline:
    """Plan every character of ``story`` with the given motion libraries (by name).

    ``limits`` say how every decision is searched: a depth that overrides every character's
    intelligence, ``exact`` (every variant at every ply, see ``constants.FINE_PLIES``), ``folded``
    (the baseline objective of [1], for comparisons).  ``jobs``: worker processes (None or 0: one
    per core).  ``progress`` receives (ticks planned, ticks to plan)."""
    views = library_views(story, libraries)
    groups = components(story)
    outcomes = simulate(story, groups, views, limits, jobs=jobs, progress=progress)
    return assemble(story, outcomes, ticks(story.length))


def library_views(story: CompiledStory, libraries: Mapping[str, MotionLibrary]) -> dict[str, LibView]:
    """The view of every library the cast uses, by name, in cast order."""
    views: dict[str, LibView] = {}
    for c in story.characters:
        if c.library not in views:
            views[c.library] = build_view(libraries[c.library], story.table)
    return views


def simulate(story: CompiledStory, groups: list[list[str]], views: dict[str, LibView], limits: SearchLimits, *,
             jobs: int | None, progress: Progress | None) -> list[ComponentResult]:
    """Every component simulated, in the order of ``groups``."""
    workers = min(fanout.worker_count(jobs), len(groups))
    if workers > 1 and fanout.available():
        return _components_in_parallel(story, groups, views, limits, workers, progress)
    return _components_in_turn(story, groups, views, limits, jobs, progress)


def _components_in_parallel(story: CompiledStory, groups: list[list[str]], views: dict[str, LibView],
                            limits: SearchLimits, workers: int, progress: Progress | None) -> list[ComponentResult]:
    """One component per worker process; ``progress`` moves as each one finishes."""
    end_tick = ticks(story.length)
    done = 0

    def run(k: int) -> bytes:  # in a worker: the result refers to the inherited views by name
        return fanout.pack(Simulation(story, groups[k], views, limits=limits).run(), views)

    def finished(_k: int, _result: bytes) -> None:
        nonlocal done
        done += 1
        if progress:
            progress(done * end_tick // len(groups), end_tick)

    packed = fanout.fan_out(run, list(range(len(groups))), workers=workers, on_done=finished)
    return [fanout.unpack(p, views) for p in packed]


def _components_in_turn(story: CompiledStory, groups: list[list[str]], views: dict[str, LibView],
                        limits: SearchLimits, jobs: int | None, progress: Progress | None) -> list[ComponentResult]:
    """The components one after another in this process, ``jobs`` workers sharing each search's subtrees."""
    end_tick = ticks(story.length)
    total = end_tick * len(groups)
    threads = fanout.worker_count(jobs)
    pool = SearchPool(views, threads) if threads > 1 and SearchPool.available() else None
    outcomes = []
    try:
        for k, names in enumerate(groups):
            def part(t: int, _n: int, k: int = k) -> None:
                if progress:
                    progress(k * end_tick + t, total)
            outcomes.append(Simulation(story, names, views, limits=limits, progress=part, pool=pool).run())
    finally:
        if pool is not None:
            pool.close()
    return outcomes


def assemble(story: CompiledStory, outcomes: list[ComponentResult], end_tick: int) -> Timeline:
    """The ``Timeline`` of the simulated components: tracks and metrics in cast order, events in time order."""
    fps = story.frame_rate
    frame_count = int(math.floor(story.length * fps + 1e-9))
    by_name = {a.name: a for o in outcomes for a in o.actors}
    events = story_events(story, outcomes)
    tracks = build_tracks([by_name[c.name] for c in story.characters], events, end_tick, fps, frame_count)
    props = prop_tracks(story, frame_count)
    metrics = metrics_of(story, by_name, events, outcomes, tracks, props)
    return Timeline(
        title=story.title, source=story.source, seed=story.seed, fps=fps, frame_count=frame_count,
        length=story.length, scenes=story.scenes, camera=story.camera, characters=tracks, props=props,
        events=events, metrics=metrics,
    )


def story_events(story: CompiledStory, outcomes: list[ComponentResult]) -> list[Event]:
    """The components' events and every character's changes of phase, in time order."""
    events = sorted((e for o in outcomes for e in o.events), key=lambda e: (e.time, e.kind, e.who, e.other or ""))
    for c in story.characters:  # style and intelligence changes are events too
        for prev, ph in zip(c.phases, c.phases[1:]):
            if ph.style != prev.style or ph.competitive != prev.competitive:
                events.append(Event(ph.start, "style_change", c.name, None, StyleDetail(ph.style)))
            if ph.intelligence != prev.intelligence:
                events.append(Event(ph.start, "intelligence_change", c.name, None, IntelligenceDetail(ph.intelligence)))
    events.sort(key=lambda e: (e.time, e.kind, e.who, e.other or ""))
    return events


def prop_tracks(story: CompiledStory, frame_count: int) -> list[PropTrack]:
    """Every prop's centre and heading at each frame."""
    fps = story.frame_rate
    props = []
    times = np.arange(frame_count) / fps
    for p in story.props:
        centres = np.array([p.position_at(float(t)) for t in times], np.float32).reshape(-1, 2)
        props.append(PropTrack(p.name, p.size, p.colour, centres, np.full(frame_count, p.heading, np.float32)))
    return props
