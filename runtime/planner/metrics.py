"""The plan's metrics: per character, what it dealt and took, what its searches cost; requirements.

``metrics_of`` reads the simulated actors, the events and the built tracks
once the story is planned (``plan.assemble``); the result is the timeline's
``metrics``.
"""

from __future__ import annotations

import numpy as np

from runtime.timeline import BlowDetail, CharacterMetrics, Metrics, RequirementOutcome

from . import constants as K
from .geometry import segment_distance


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
            falls=sum(1 for r in a.records if r.forced and "fall" in a.view.tags[r.action]),
            decisions=a.stats.decisions,
            nodes=a.stats.nodes,
            actions_before_pruning=round(a.stats.before / a.stats.fine, 3) if a.stats.fine else 0.0,
            actions_after_pruning=round(a.stats.after / a.stats.fine, 3) if a.stats.fine else 0.0,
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
