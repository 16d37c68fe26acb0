"""Blows, falls, and whether the story's directions were kept, judged from the timeline alone.

Blows thrown are the character's actions of category ``attack``; landed are
its ``hit`` events (``blocked`` ones apart; a catch is a ``catch`` event).
Falls are actions tagged ``fall``.

Directions (from ``story.json``, the compiled story the plan wrote):

* a check point is reached when the root comes within ``CHECKPOINT_RADIUS``,
  searched in order (after the previous one was reached and its time has
  passed; a missed one does not block the next, which is sought from the
  missed one's time if it had one); a timed one is kept when
  reached at most ``LATE_ALLOWED`` after its time (issue 11);
* a ``must`` requirement is kept when an action carrying all its tags starts
  in its window (near its point, after the named check point, and, with
  ``by``, at the tick of a hit by that character on this one); a fall must be
  a ``fall`` action; a catch a ``catch`` event whose hands touch the other's
  body (our own capsule distance, ``CATCH_CONTACT``); ``must not``: no such
  action in its window.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .geometry import segment_segment_distance
from .load import Scene

CHECKPOINT_RADIUS = 1.0
"""A check point is reached within 1 m of the root (docs/planner.md)."""
LATE_ALLOWED = 1.0
"""A timed check point counts as kept when reached at most 1 s late (issue 11)."""
CATCH_CONTACT = 0.03
"""A catch is real when a hand's capsule is within 3 cm of the other's body."""
SAME_TICK = 1.5 / 60
"""A fall caused by a blow starts at the blow's tick."""


def blows(scene: Scene) -> dict[str, Any]:
    minutes = scene.length / 60.0
    out = {}
    for c in scene.characters:
        thrown = [a for a in c.actions if a.get("category") == "attack" and "catch" not in a.get("tags", [])]
        grabs = [a for a in c.actions if a.get("category") == "attack" and "catch" in a.get("tags", [])]
        landed = [e for e in scene.events if e["kind"] == "hit" and e["who"] == c.name]
        blocked = [e for e in scene.events if e["kind"] == "blocked" and e["who"] == c.name]
        catches = [e for e in scene.events if e["kind"] == "catch" and e["who"] == c.name]
        falls = [a for a in c.actions if "fall" in a.get("tags", [])]
        out[c.name] = {
            "thrown": len(thrown), "landed": len(landed), "blocked": len(blocked),
            "thrown_per_min": round(len(thrown) / minutes, 2), "landed_per_min": round(len(landed) / minutes, 2),
            "grabs": len(grabs), "catches": len(catches),
            "falls": [round(float(a["start"]), 3) for a in falls],
        }
    return out


def _reach_times(scene: Scene, name: str, path: list[dict[str, Any]]) -> list[float | None]:
    c = scene.char(name)
    xy = c.floor_root()
    t = np.arange(scene.frame_count) / scene.fps
    vis = c.visible[: scene.frame_count]
    seek = 0.0
    out: list[float | None] = []
    for cp in path:
        p = np.asarray(cp["position"], float)
        d = np.linalg.norm(xy[: scene.frame_count] - p, axis=-1)
        ok = np.flatnonzero((d <= CHECKPOINT_RADIUS) & vis & (t >= seek - 1e-9))
        if ok.size == 0:
            out.append(None)
            if cp.get("time") is not None:  # missed: the next one is still sought only after this one's time
                seek = max(seek, float(cp["time"]))
            continue
        r = float(t[ok[0]])
        out.append(r)
        seek = max(r, float(cp["time"]) if cp.get("time") is not None else 0.0)
    return out


def _hands_touch(scene: Scene, who: str, other: str, time: float) -> bool:
    a, b = scene.char(who), scene.char(other)
    f = min(int(round(time * scene.fps)), scene.frame_count - 1)
    hands = [i for i, n in enumerate(a.part_names) if "hand" in n]
    best = np.inf
    for fr in range(max(0, f - 1), min(scene.frame_count, f + 2)):  # the event's tick falls between frames
        A = a.capsules[fr, hands]
        B = b.capsules[fr]
        d = segment_segment_distance(A[:, None, 0], A[:, None, 1], B[None, :, 0], B[None, :, 1])
        best = min(best, float((d - a.radii[hands][:, None] - b.radii[None, :]).min()))
    return best <= CATCH_CONTACT


def directions(scene: Scene) -> dict[str, Any]:
    if not scene.story:
        return {"checkpoints": [], "requirements": [], "note": "no story.json beside the timeline"}
    cps = []
    reach: dict[str, list[float | None]] = {}
    for sc in scene.story["characters"]:
        name = sc["name"]
        path = sc.get("path", [])
        reach[name] = _reach_times(scene, name, path)
        claimed = scene.char(name).path
        for i, cp in enumerate(path):
            r = reach[name][i]
            due = cp.get("time")
            kept = r is not None and (due is None or r <= due + LATE_ALLOWED + 1e-9)
            pr = claimed[i].get("reached") if i < len(claimed) else None
            p_kept = pr is not None and (due is None or pr <= due + LATE_ALLOWED + 1e-9)
            cps.append({"who": name, "index": i, "position": cp["position"], "time": due,
                        "reached": None if r is None else round(r, 3),
                        "late_s": None if (r is None or due is None) else round(r - due, 3),
                        "kept": kept, "planner_reached": pr, "planner_kept": p_kept})
    claims = {}
    for r in scene.metrics.get("requirements", []):
        claims.setdefault((r["who"], r.get("line"), tuple(r["tags"]), r["kind"]), []).append(bool(r["met"]))
    reqs = []
    for sc in scene.story["characters"]:
        name = sc["name"]
        c = scene.char(name)
        xy = c.floor_root()
        for req in sc.get("requirements", []):
            tags = set(req["tags"])
            lo = -np.inf if req.get("start") is None else float(req["start"])
            hi = np.inf if req.get("end") is None else float(req["end"])
            found = []
            why = []
            if req.get("event") == "hit":
                found, why = _blows_kept(scene, name, req, lo, hi)
            elif req.get("down_until") is not None:
                found, why = _down_at(c, req, lo)
            elif "catch" in tags:
                for e in scene.events:
                    if e["kind"] == "catch" and e["who"] == name and lo - 1e-9 <= e["time"] < hi - 1e-9 \
                            and (req.get("on") is None or e.get("other") == req["on"]):
                        if req.get("at") is not None:  # the place is the one caught's (docs/language.md)
                            f = min(int(round(e["time"] * scene.fps)), scene.frame_count - 1)
                            rad = req.get("radius") or CHECKPOINT_RADIUS
                            if np.linalg.norm(scene.char(e["other"]).floor_root()[f] - np.asarray(req["at"], float)) > rad:
                                why.append(f"catch at {e['time']:.2f}s too far from {tuple(req['at'])}")
                                continue
                        if _hands_touch(scene, name, e["other"], e["time"]):
                            found.append(e["time"])
                        else:
                            why.append(f"catch at {e['time']:.2f}s without contact")
            else:
                for a in c.actions:
                    if not tags <= set(a.get("tags", [])):
                        continue
                    t0 = float(a["start"])
                    if not (lo - 1e-9 <= t0 < hi - 1e-9):
                        continue
                    if req.get("at") is not None:
                        f = min(int(round(t0 * scene.fps)), scene.frame_count - 1)
                        rad = req.get("radius") or CHECKPOINT_RADIUS
                        if np.linalg.norm(xy[f] - np.asarray(req["at"], float)) > rad:
                            why.append(f"{a['action']} at {t0:.2f}s too far from {tuple(req['at'])}")
                            continue
                    if req.get("after_reaching") is not None:
                        who, idx = req["after_reaching"]
                        rt = reach.get(who, [])
                        r = rt[idx] if idx < len(rt) else None
                        if r is None or r > t0 + 1e-9:
                            why.append(f"{a['action']} at {t0:.2f}s before {who} reached check point {idx + 1}")
                            continue
                    if req.get("by") is not None:
                        if not any(e["kind"] == "hit" and e["who"] == req["by"] and e.get("other") == name
                                   and abs(e["time"] - t0) <= SAME_TICK for e in scene.events):
                            why.append(f"{a['action']} at {t0:.2f}s not from a blow of {req['by']}")
                            continue
                    found.append(t0)
            kept = bool(found) if req["kind"] == "must" else not found
            claim = claims.get((name, req.get("line"), tuple(req["tags"]), req["kind"]), [None])
            reqs.append({"who": name, "kind": req["kind"], "tags": req["tags"], "start": req.get("start"),
                         "end": req.get("end"), "at": req.get("at"), "by": req.get("by"), "line": req.get("line"),
                         "kept": kept, "when": [round(x, 3) for x in found][:5], "why_not": why[:3],
                         "planner_met": claim[0]})
    n = len(cps) + len(reqs)
    kept = sum(x["kept"] for x in cps) + sum(x["kept"] for x in reqs)
    claimed = sum(bool(x["planner_kept"]) for x in cps) + sum(bool(x["planner_met"]) for x in reqs)
    disagree = [x for x in cps if x["kept"] != x["planner_kept"]] + [x for x in reqs if x["kept"] != x["planner_met"]]
    return {"total": n, "kept": kept, "planner_claims_kept": claimed, "checkpoints": cps, "requirements": reqs,
            "disagreements": disagree}


def _action_tags(scene: Scene, name: str, action: str) -> set[str]:
    """The tags of ``name``'s action called ``action``, from its own action list."""
    for a in scene.char(name).actions:
        if a["action"] == action:
            return set(a.get("tags", []))
    return set()


def _blows_kept(scene: Scene, name: str, req: dict[str, Any], lo: float, hi: float) -> tuple[list[float], list[str]]:
    """``X hits Y [with a right hook] at T``: ``hit`` events of X on Y whose action has the tags, in the window."""
    found, why = [], []
    for e in scene.events:
        if e["kind"] != "hit" or e["who"] != name or (req.get("on") is not None and e.get("other") != req["on"]):
            continue
        if not (lo - 1e-9 <= e["time"] < hi - 1e-9):
            continue
        if not set(req["tags"]) <= _action_tags(scene, name, e["detail"]["action"]):
            why.append(f"{e['detail']['action']} at {e['time']:.2f}s is not {' '.join(req['tags'])}")
            continue
        found.append(e["time"])
    return found, why


def _down_at(c: Any, req: dict[str, Any], lo: float) -> tuple[list[float], list[str]]:
    """``X stays down until T``: X's last fall begun in the window before T has no get_up begun after it before T."""
    t_end = float(req["down_until"])
    fall = None
    for a in sorted(c.actions, key=lambda a: float(a["start"])):
        t0 = float(a["start"])
        if t0 >= t_end - 1e-9:
            break
        tags = set(a.get("tags", []))
        if "fall" in tags and t0 >= lo - 1e-9:
            fall = t0
        elif "get_up" in tags:
            fall = None
    return ([fall], []) if fall is not None else ([], [f"not down at {t_end:g}s"])
