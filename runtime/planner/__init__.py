"""runtime.planner: every character's actions over the story, by min-max search, as a ``Timeline``.

Front door: ``plan_story(story, libraries)``.  The search itself is
``search.search(game, depth)``; ``scene`` runs the story's clock, ``tracks``
turns performed actions into per-frame poses.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import os
from collections.abc import Mapping
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Callable

import numpy as np

from compiler.compiled import CompiledStory
from runtime.motion.library import MotionLibrary
from runtime.timeline import (
    BlowDetail,
    CharacterMetrics,
    Event,
    IntelligenceDetail,
    Metrics,
    PropTrack,
    RequirementOutcome,
    StyleDetail,
    Timeline,
)

from . import constants as K
from .actors import Actor, ticks
from .libview import LibView, build_view
from .scene import Simulation, components
from .tracks import build_track

Progress = Callable[[int, int], None]


@dataclass
class _Outcome:
    names: list[str]
    actors: list[Actor]
    events: list[Event]
    requirements: list[dict]


_SHARED: dict = {}


def _run_component(k: int) -> _Outcome:
    story, groups, views, depth = _SHARED["story"], _SHARED["groups"], _SHARED["views"], _SHARED["depth"]
    sim = Simulation(story, groups[k], views, depth_override=depth, folded=_SHARED["folded"], exact=_SHARED["exact"])
    res = sim.run()
    for a in res.actors:  # the parent has the views; do not ship them back
        a.view = None  # type: ignore[assignment]
    return _Outcome(res.names, res.actors, res.events, res.requirement_status)


def plan_story(story: CompiledStory, libraries: Mapping[str, MotionLibrary], *, jobs: int | None = 1,
               progress: Progress | None = None, depth: int | None = None, folded: bool = False,
               exact: bool = False) -> Timeline:
    """Plan every character of ``story`` with the given motion libraries (by name).

    ``depth`` overrides every character's intelligence; ``folded`` plans with the baseline
    objective of [1] (cooperative terms folded into min-max) for comparisons; ``exact`` searches
    every variant at every ply (see ``constants.FINE_PLIES``)."""
    views: dict[str, LibView] = {}
    for c in story.characters:
        if c.library not in views:
            views[c.library] = build_view(libraries[c.library], story.table)
    groups = components(story)
    end_tick = ticks(story.length)
    outcomes: list[_Outcome] = []
    workers = jobs if jobs and jobs > 0 else (os.cpu_count() or 1)
    workers = min(workers, len(groups))
    if workers > 1 and "fork" in mp.get_all_start_methods():
        _SHARED.update(story=story, groups=groups, views=views, depth=depth, folded=folded, exact=exact)
        try:
            with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("fork")) as pool:
                done = 0
                futures = [pool.submit(_run_component, k) for k in range(len(groups))]
                for f in futures:
                    outcomes.append(f.result())
                    done += 1
                    if progress:
                        progress(done * end_tick // len(groups), end_tick)
        finally:
            _SHARED.clear()
        for o in outcomes:
            for a in o.actors:
                a.view = views[a.char.library]
    else:
        from .parallel import SearchPool

        total = end_tick * len(groups)
        threads = jobs if jobs and jobs > 0 else (os.cpu_count() or 1)
        pool = SearchPool(views, threads) if threads > 1 and SearchPool.available() else None
        try:
            for k, names in enumerate(groups):
                def part(t: int, _n: int, k: int = k) -> None:
                    if progress:
                        progress(k * end_tick + t, total)
                sim = Simulation(story, names, views, depth_override=depth, progress=part, folded=folded, pool=pool,
                                 exact=exact)
                res = sim.run()
                outcomes.append(_Outcome(res.names, res.actors, res.events, res.requirement_status))
        finally:
            if pool is not None:
                pool.close()
    return assemble(story, outcomes, end_tick)


def assemble(story: CompiledStory, outcomes: list[_Outcome], end_tick: int) -> Timeline:
    fps = story.frame_rate
    frame_count = int(math.floor(story.length * fps + 1e-9))
    by_name = {a.name: a for o in outcomes for a in o.actors}
    tracks = [build_track(by_name[c.name], end_tick, fps, frame_count) for c in story.characters]
    events = sorted((e for o in outcomes for e in o.events), key=lambda e: (e.time, e.kind, e.who, e.other or ""))
    for c in story.characters:  # style and intelligence changes are events too
        for prev, ph in zip(c.phases, c.phases[1:]):
            if ph.style != prev.style or ph.competitive != prev.competitive:
                events.append(Event(ph.start, "style_change", c.name, None, StyleDetail(ph.style)))
            if ph.intelligence != prev.intelligence:
                events.append(Event(ph.start, "intelligence_change", c.name, None, IntelligenceDetail(ph.intelligence)))
    events.sort(key=lambda e: (e.time, e.kind, e.who, e.other or ""))
    props = []
    times = np.arange(frame_count) / fps
    for p in story.props:
        centres = np.array([p.position_at(float(t)) for t in times], np.float32).reshape(-1, 2)
        props.append(PropTrack(p.name, p.size, p.colour, centres, np.full(frame_count, p.heading, np.float32)))
    metrics = metrics_of(story, by_name, events, outcomes, tracks)
    return Timeline(
        title=story.title, source=story.source, seed=story.seed, fps=fps, frame_count=frame_count,
        length=story.length, scenes=story.scenes, camera=story.camera, characters=tracks, props=props,
        events=events, metrics=metrics,
    )


def metrics_of(story, by_name, events, outcomes, tracks) -> Metrics:  # type: ignore[no-untyped-def]
    penetration = _penetration_frames(story, tracks, by_name)
    hits = [(e.who, e.other, e.detail.damage) for e in events if e.kind == "hit" and isinstance(e.detail, BlowDetail)]
    chars = {}
    for c in story.characters:
        a = by_name[c.name]
        dealt = sum(damage for who, _, damage in hits if who == c.name)
        taken = sum(damage for _, other, damage in hits if other == c.name)
        chars[c.name] = CharacterMetrics(
            damage_dealt=round(float(dealt), 6),
            damage_taken=round(float(taken), 6),
            hits_landed=sum(1 for e in events if e.kind in ("hit", "catch") and e.who == c.name),
            hits_taken=sum(1 for e in events if e.kind in ("hit", "catch") and e.other == c.name),
            blocked=sum(1 for e in events if e.kind == "blocked" and e.other == c.name),
            falls=sum(1 for r in a.records if r.forced and "fall" in a.view.tags[r.act]),
            decisions=a.decisions,
            nodes=a.nodes,
            actions_before_pruning=round(a.before / a.fine, 3) if a.fine else 0.0,
            actions_after_pruning=round(a.after / a.fine, 3) if a.fine else 0.0,
            penetration_frames=penetration[c.name],
        )
    reqs = []
    status = {(r["who"], r["index"]): r["v"] for o in outcomes for r in o.requirements}
    for c in story.characters:
        for k, req in enumerate(c.requirements):
            reqs.append(RequirementOutcome(who=c.name, kind=req.kind, tags=req.tags, start=req.start, end=req.end,
                                           at=req.at, by=req.by, met=status.get((c.name, k)) == "met",
                                           line=req.line))
    return Metrics(characters=chars, requirements=tuple(reqs))


def _penetration_frames(story, tracks, by_name) -> dict[str, int]:  # type: ignore[no-untyped-def]
    """Frames each character's core capsules overlap an opponent's deeper than ``PENETRATION_DEPTH``."""
    from .geometry import segment_distance

    idx = {t.name: t for t in tracks}
    names = [c.name for c in story.characters]
    frames = dict.fromkeys(names, 0)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if b not in [o.name for o in story.character(a).opponents]:
                continue
            ta, tb = idx[a], idx[b]
            va, vb = by_name[a].view, by_name[b].view
            ca, cb = ta.capsules[:, va.core].astype(np.float64), tb.capsules[:, vb.core].astype(np.float64)
            d = segment_distance(ca[:, :, None, 0], ca[:, :, None, 1], cb[:, None, :, 0], cb[:, None, :, 1])
            depth = va.radii[va.core][None, :, None] + vb.radii[vb.core][None, None, :] - d
            bad = (depth > K.PENETRATION_DEPTH).any(axis=(1, 2)) & ta.visible & tb.visible
            frames[a] += int(bad.sum())
            frames[b] += int(bad.sum())
    return frames


__all__ = ["plan_story", "assemble"]
