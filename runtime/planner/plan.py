"""The planner's front door: a whole story planned, step by step, into a ``Timeline``.

``plan_story`` (re-exported as ``runtime.planner.plan_story``) runs these steps:

1. ``library_views``: one ``LibView`` per motion library the cast uses, with the
   story's TABLE records;
2. ``scene.components``: the groups of characters that can interact;
3. ``simulate``: each component's ``scene.Simulation``, in forked worker
   processes when there are several and ``jobs`` allows (the costliest
   first, ``component_cost``, and each worker builds its characters' tracks
   too), else one after another with a ``parallel.SearchPool`` sharing out
   each search's subtrees;
4. ``assemble``: every character's track (unless a worker built it), the
   events, the props' tracks and the metrics (``metrics.metrics_of``), in
   cast order.

Components never interact and the merge is in cast order, so any ``jobs``
gives the same bytes.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from compiler.compiled import CompiledStory
from runtime.motion.library import MotionLibrary
from runtime.progress import Progress
from runtime.timeline import CharacterTrack, Event, IntelligenceDetail, PropTrack, StyleDetail, Timeline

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
    return assemble(story, outcomes, ticks(story.length), built_tracks(outcomes))


def library_views(story: CompiledStory, libraries: Mapping[str, MotionLibrary]) -> dict[str, LibView]:
    """The view of every library the cast uses, by name, in cast order."""
    views: dict[str, LibView] = {}
    for c in story.characters:
        if c.library not in views:
            views[c.library] = build_view(libraries[c.library], story.table)
    return views


COST_BRANCHING = 30
"""Children per decision node for ``component_cost`` (docs/planner.md: 35-40 at the decider's own
ply, 20-25 beyond): a tree of depth d costs about this to the d; only the order of costs matters."""


@dataclass
class Simulated:
    """A component simulated in a worker, with its characters' tracks (built there too: building a
    track costs as much as a shallow search, and done in the parent after the workers it kept a
    crowd of sixteen pairs from scaling: 42 % of one job's time at depth 2)."""

    result: ComponentResult
    tracks: dict[str, CharacterTrack]


def component_cost(story: CompiledStory, names: list[str], limits: SearchLimits) -> float:
    """What planning a component costs, roughly: per character, ``COST_BRANCHING`` to the depth of
    its deepest phase (or ``limits.depth``), times the seconds it is on stage, plus one for its track."""
    by_name = {c.name: c for c in story.characters}
    cost = 0.0
    for name in names:
        c = by_name[name]
        depth = limits.depth or max((ph.intelligence for ph in c.phases), default=1)
        cost += (float(COST_BRANCHING) ** depth + 1.0) * max(story.length - (c.enters or 0.0), 0.0)
    return cost


def schedule(costs: list[float]) -> list[int]:
    """The order components are handed to the workers: the costliest first (ties in cast order), so
    that each worker takes the next as it finishes (a shared queue) and none is left alone with a
    long one at the end (Graham's longest-processing-time rule)."""
    return sorted(range(len(costs)), key=lambda k: (-costs[k], k))


def simulate(story: CompiledStory, groups: list[list[str]], views: dict[str, LibView], limits: SearchLimits, *,
             jobs: int | None, progress: Progress | None) -> list[ComponentResult | Simulated]:
    """Every component simulated, in the order of ``groups``."""
    workers = min(fanout.worker_count(jobs), len(groups))
    if workers > 1 and fanout.available():
        return _components_in_parallel(story, groups, views, limits, workers, progress)
    return list(_components_in_turn(story, groups, views, limits, jobs, progress))


def _components_in_parallel(story: CompiledStory, groups: list[list[str]], views: dict[str, LibView],
                            limits: SearchLimits, workers: int, progress: Progress | None) -> list[ComponentResult | Simulated]:
    """Components spread over worker processes, the costliest first, each worker taking the next as it
    finishes; each builds its characters' tracks too.  ``progress`` moves as each one finishes."""
    end_tick = ticks(story.length)
    fps = story.frame_rate
    frame_count = frames_of(story)
    done = 0

    def run(k: int) -> bytes:  # in a worker: the result refers to the inherited views by name
        result = Simulation(story, groups[k], views, limits=limits).run()
        # a component's blows and catches are between its own characters: its events are all the
        # contact pass (reach.rest_on_surfaces) needs
        tracks = dict(zip((a.name for a in result.actors),
                          build_tracks(result.actors, result.events, end_tick, fps, frame_count, story.props)))
        return fanout.pack(Simulated(result, tracks), views)

    def finished(_k: int, _result: bytes) -> None:
        nonlocal done
        done += 1
        if progress:
            progress(done * end_tick // len(groups), end_tick)

    order = schedule([component_cost(story, g, limits) for g in groups])
    packed = fanout.fan_out(run, order, workers=workers, on_done=finished)
    outcomes: list[ComponentResult | Simulated] = [None] * len(groups)  # type: ignore[list-item]
    for k, p in zip(order, packed):
        outcomes[k] = fanout.unpack(p, views)
    return outcomes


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


def frames_of(story: CompiledStory) -> int:
    """Frames of the story's tracks at its frame rate."""
    return int(math.floor(story.length * story.frame_rate + 1e-9))


def built_tracks(outcomes: list[ComponentResult | Simulated]) -> dict[str, CharacterTrack]:
    """The tracks the workers built, by character."""
    return {name: t for o in outcomes if isinstance(o, Simulated) for name, t in o.tracks.items()}


def assemble(story: CompiledStory, outcomes: list[ComponentResult | Simulated], end_tick: int,
             built: Mapping[str, CharacterTrack] | None = None) -> Timeline:
    """The ``Timeline`` of the simulated components: tracks and metrics in cast order, events in time
    order; ``built``: tracks already built (by the workers), the rest are built here."""
    outcomes = [o.result if isinstance(o, Simulated) else o for o in outcomes]
    fps = story.frame_rate
    frame_count = frames_of(story)
    by_name = {a.name: a for o in outcomes for a in o.actors}
    events = story_events(story, outcomes)
    built = built or {}
    missing = [by_name[c.name] for c in story.characters if c.name not in built]
    fresh = dict(zip((a.name for a in missing), build_tracks(missing, events, end_tick, fps, frame_count, story.props)))
    tracks = [built[c.name] if c.name in built else fresh[c.name] for c in story.characters]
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
