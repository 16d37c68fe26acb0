"""The plan's metrics: per character, what it dealt and took, what its searches cost; requirements;
how solid the drawn bodies were (``solidity``).

``metrics_of`` reads the simulated actors, the events, the built tracks and
the prop tracks once the story is planned (``plan.assemble``); the result is
the timeline's ``metrics``.
"""

from __future__ import annotations

from runtime.timeline import BlowDetail, CharacterMetrics, Metrics, RequirementOutcome

from .solidity import solidity


def metrics_of(story, by_name, events, outcomes, tracks, props=()) -> Metrics:  # type: ignore[no-untyped-def]
    solid, penetration = solidity(tracks, props, story.frame_rate, _frames(tracks))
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
    status = {(r["who"], r["index"]): r for o in outcomes for r in o.requirements}
    for c in story.characters:
        for k, req in enumerate(c.requirements):
            s = status.get((c.name, k), {})
            met = s.get("v") == "met"
            reqs.append(RequirementOutcome(who=c.name, kind=req.kind, tags=req.tags, start=req.start, end=req.end,
                                           at=req.at, by=req.by, met=met, line=req.line, event=req.event,
                                           on=req.on, down_until=req.down_until,
                                           why="" if met else s.get("why", ""), hint="" if met else s.get("hint", "")))
    return Metrics(characters=chars, requirements=tuple(reqs), solidity=solid)


def _frames(tracks) -> int:  # type: ignore[no-untyped-def]
    return max((t.capsules.shape[0] for t in tracks), default=0)
