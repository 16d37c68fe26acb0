"""The plan's metrics: per character, what it dealt and took, what its searches cost; requirements; check points.

``metrics_of`` reads the simulated actors, the events and the built tracks
once the story is planned (``plan.assemble``); the result is the timeline's
``metrics``.
"""

from __future__ import annotations

import numpy as np

from . import constants as K
from .geometry import segment_distance


def metrics_of(story, by_name, events, outcomes, tracks) -> dict:  # type: ignore[no-untyped-def]
    chars = {}
    for c in story.characters:
        a = by_name[c.name]
        dealt = sum(e.detail.get("damage", 0.0) for e in events if e.kind == "hit" and e.who == c.name)
        taken = sum(e.detail.get("damage", 0.0) for e in events if e.kind == "hit" and e.other == c.name)
        chars[c.name] = {
            "damage_dealt": round(dealt, 6),
            "damage_taken": round(taken, 6),
            "hits_landed": sum(1 for e in events if e.kind in ("hit", "catch") and e.who == c.name),
            "hits_taken": sum(1 for e in events if e.kind in ("hit", "catch") and e.other == c.name),
            "blocked": sum(1 for e in events if e.kind == "blocked" and e.other == c.name),
            "falls": sum(1 for r in a.records if r.forced and "fall" in a.view.tags[r.action]),
            "decisions": a.stats.decisions,
            "nodes": a.stats.nodes,
            "actions_before_pruning": round(a.stats.before / a.stats.fine, 3) if a.stats.fine else 0.0,
            "actions_after_pruning": round(a.stats.after / a.stats.fine, 3) if a.stats.fine else 0.0,
            "penetration_frames": 0,
        }
    _penetration_frames(story, tracks, by_name, chars)
    reqs = []
    status = {(r["who"], r["index"]): r["v"] for o in outcomes for r in o.requirements}
    for c in story.characters:
        for k, req in enumerate(c.requirements):
            reqs.append({"who": c.name, "kind": req.kind, "tags": list(req.tags), "start": req.start, "end": req.end,
                         "at": list(req.at) if req.at else None, "by": req.by, "met": status.get((c.name, k)) == "met",
                         "line": req.line})
    paths = {}
    for t in tracks:
        if t.path:
            paths[t.name] = [{"index": i, "position": list(cp.position), "time": cp.time, "reached": cp.reached,
                              "error_m": cp.error, "late_s": (None if cp.time is None or cp.reached is None else round(cp.reached - cp.time, 4))}
                             for i, cp in enumerate(t.path)]
    return {"characters": chars, "requirements": reqs, "path_error": paths}


def _penetration_frames(story, tracks, by_name, chars) -> None:  # type: ignore[no-untyped-def]
    idx = {t.name: t for t in tracks}
    names = [c.name for c in story.characters]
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
            chars[a]["penetration_frames"] += int(bad.sum())
            chars[b]["penetration_frames"] += int(bad.sum())
