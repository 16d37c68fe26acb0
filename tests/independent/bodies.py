"""Interpenetration between characters and with props, from the capsules the timeline stores.

A body is what the video draws: one capsule per part (two end points per
frame in ``capsules``, a radius in ``part_radii``).  Two parts of two
characters interpenetrate by ``r1 + r2 - distance(segments)`` when that is
positive.  A part is inside a prop by ``r - signed distance(segment, box)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .geometry import capsule_box_depth, segment_segment_distance, world_to_box
from .load import Character, Scene

CORE = ("head", "upper_torso", "lower_torso")
"""Head and torso: the parts the planner's own count looks at (see the diagnosis)."""

PLANNER_CRITERION_DEPTH = 0.06
"""The depth the planner's count and pruning rule use (runtime/planner/constants.py
PENETRATION_DEPTH), to reproduce its number beside ours."""

THRESHOLDS = (0.02, 0.05)
"""Frames are counted over 2 cm and over 5 cm (issue 10)."""

INSIDE_DEPTH = 1.0e-4
"""A part counts as inside a prop when deeper than 0.1 mm: a body resting on a wall's face is at a depth of a
few micrometres either side of 0, set by the rounding of the files (the planner counts the same way)."""

CONTACT_WINDOW = 0.25
"""Seconds around a hit, block or catch between two characters in which their touching counts as the
blow's contact (reported apart: issue 10 lets opponents touch where a blow makes contact)."""


def relation(scene: Scene, a: str, b: str) -> str:
    """``opponents``, ``allies``, ``crowd`` (two pairs of one crowd) or ``others``."""
    sa, sb = scene.story_char(a), scene.story_char(b)
    if sa is None or sb is None:
        return "unknown"
    if any(o["name"] == b for o in sa.get("opponents", [])) or any(o["name"] == a for o in sb.get("opponents", [])):
        return "opponents"
    if b in sa.get("allies", []) or a in sb.get("allies", []) or (sa.get("team") and sa.get("team") == sb.get("team")):
        return "allies"
    if sa.get("crowd") and sa.get("crowd") == sb.get("crowd"):
        return "crowd"
    return "others"


def _bounds(c: Character) -> tuple[np.ndarray, np.ndarray]:
    """Per frame a sphere holding every capsule: centre (F, 3) and radius (F,)."""
    pts = c.capsules.reshape(c.capsules.shape[0], -1, 3)
    centre = pts.mean(axis=1)
    rad = np.linalg.norm(pts - centre[:, None], axis=-1).max(axis=1) + c.radii.max()
    return centre, rad


@dataclass
class PairResult:
    a: str
    b: str
    relation: str
    depth: np.ndarray        # (F,) deepest overlap of any parts (m; -inf where not both visible/far apart)
    part_a: np.ndarray       # (F,) index of a's part at the deepest overlap
    part_b: np.ndarray
    core_depth: np.ndarray   # (F,) deepest core-core overlap


def pair_depths(scene: Scene, ca: Character, cb: Character, chunk: int = 256) -> PairResult:
    F = scene.frame_count
    depth = np.full(F, -np.inf)
    core_depth = np.full(F, -np.inf)
    pa = np.full(F, -1)
    pb = np.full(F, -1)
    both = ca.visible[:F] & cb.visible[:F]
    cen_a, rad_a = _bounds(ca)
    cen_b, rad_b = _bounds(cb)
    near = both & (np.linalg.norm(cen_a[:F] - cen_b[:F], axis=-1) < rad_a[:F] + rad_b[:F])
    frames = np.flatnonzero(near)
    core_a = np.array([n in CORE for n in ca.part_names])
    core_b = np.array([n in CORE for n in cb.part_names])
    core_mask = core_a[:, None] & core_b[None, :]
    Pb = len(cb.part_names)
    for s in range(0, frames.size, chunk):
        f = frames[s:s + chunk]
        A = ca.capsules[f]  # (n, Pa, 2, 3)
        B = cb.capsules[f]
        d = segment_segment_distance(A[:, :, None, 0], A[:, :, None, 1], B[:, None, :, 0], B[:, None, :, 1])
        dep = ca.radii[None, :, None] + cb.radii[None, None, :] - d  # (n, Pa, Pb)
        flat = dep.reshape(len(f), -1)
        k = flat.argmax(axis=1)
        depth[f] = flat[np.arange(len(f)), k]
        pa[f], pb[f] = k // Pb, k % Pb
        core_depth[f] = np.where(core_mask[None], dep, -np.inf).reshape(len(f), -1).max(axis=1)
    return PairResult(ca.name, cb.name, relation(scene, ca.name, cb.name), depth, pa, pb, core_depth)


def contact_frames(scene: Scene, a: str, b: str) -> np.ndarray:
    """(F,) frames within ``CONTACT_WINDOW`` of a hit, block or catch between a and b."""
    F = scene.frame_count
    t = np.arange(F) / scene.fps
    out = np.zeros(F, bool)
    for e in scene.events:
        if e.get("kind") in ("hit", "blocked", "catch") and {e.get("who"), e.get("other")} == {a, b}:
            out |= np.abs(t - float(e["time"])) <= CONTACT_WINDOW
    return out


def interpenetration(scene: Scene) -> dict[str, Any]:
    F = scene.frame_count
    best = np.full(F, -np.inf)
    who: list[tuple[str, str, str, str]] = [("", "", "", "")] * F
    pairs = []
    n_planner_crit = 0
    planner_frames: dict[str, int] = {c.name: 0 for c in scene.characters}
    deep_frames = {c.name: np.zeros(F, bool) for c in scene.characters}
    for i, ca in enumerate(scene.characters):
        for cb in scene.characters[i + 1:]:
            r = pair_depths(scene, ca, cb)
            if not np.isfinite(r.depth).any():
                continue
            touch = contact_frames(scene, ca.name, cb.name)
            better = r.depth > best
            for f in np.flatnonzero(better):
                who[f] = (ca.name, cb.name, ca.part_names[r.part_a[f]], cb.part_names[r.part_b[f]])
            best = np.where(better, r.depth, best)
            k = int(np.argmax(r.depth))
            crit = (r.core_depth > PLANNER_CRITERION_DEPTH) & (r.relation == "opponents")
            planner_frames[ca.name] += int(crit.sum())
            planner_frames[cb.name] += int(crit.sum())
            n_planner_crit += int(crit.sum())
            deep_frames[ca.name] |= r.depth > 0.05
            deep_frames[cb.name] |= r.depth > 0.05
            pairs.append({
                "a": ca.name, "b": cb.name, "relation": r.relation,
                "frames_over_2cm": int((r.depth > 0.02).sum()), "frames_over_5cm": int((r.depth > 0.05).sum()),
                "frames_over_5cm_outside_contact": int(((r.depth > 0.05) & ~touch).sum()),
                "core_frames_over_5cm": int((r.core_depth > 0.05).sum()),
                "limb_frames_over_5cm": int(((r.depth > 0.05) & ~(r.core_depth > 0.05)).sum()),
                "deepest_m": round(float(r.depth[k]), 4), "deepest_time": round(k / scene.fps, 3),
                "deepest_parts": [ca.part_names[r.part_a[k]], cb.part_names[r.part_b[k]]],
            })
    finite = np.isfinite(best)
    k = int(np.argmax(np.where(finite, best, -1e9))) if finite.any() else -1
    deepest = None
    if k >= 0 and best[k] > 0:
        a, b, pa, pb = who[k]
        deepest = {"depth_m": round(float(best[k]), 4), "frame": k, "time": round(k / scene.fps, 3),
                   "a": a, "b": b, "part_a": pa, "part_b": pb}
    return {
        "frames": F,
        "frames_over_2cm": int((best > 0.02).sum()),
        "frames_over_5cm": int((best > 0.05).sum()),
        "share_over_5cm": round(float((best > 0.05).sum()) / max(F, 1), 4),
        "deepest": deepest,
        "planner_criterion_frames": planner_frames,
        "character_frames_over_5cm": {n: int(v.sum()) for n, v in deep_frames.items()},
        "pairs": sorted(pairs, key=lambda p: -p["frames_over_5cm"]),
        "per_frame_depth": best,
    }


def props_inside(scene: Scene) -> dict[str, Any]:
    """Frames with a body inside a prop's box: any part (> 0 m), over 5 cm, the deepest."""
    F = scene.frame_count
    best = np.full(F, -np.inf)
    deepest = None
    per_prop = []
    for p in scene.props:
        half = np.array([p.size[0] / 2, p.size[1] / 2, p.size[2] / 2])
        diag = float(np.linalg.norm(half))
        pbest = np.full(F, -np.inf)
        for c in scene.characters:
            cen, rad = _bounds(c)
            cen_floor = np.stack([cen[:F, 0], -cen[:F, 2]], -1)
            near = c.visible[:F] & (np.linalg.norm(cen_floor - p.centres[:F], axis=-1) < diag + rad[:F])
            f = np.flatnonzero(near)
            if f.size == 0:
                continue
            caps = c.capsules[f]  # (n, P, 2, 3)
            a = world_to_box(caps[:, :, 0], p.centres[f][:, None], p.headings[f][:, None], p.size[2])
            b = world_to_box(caps[:, :, 1], p.centres[f][:, None], p.headings[f][:, None], p.size[2])
            dep = capsule_box_depth(a, b, c.radii[None, :], half)  # (n, P)
            j = world_to_box(c.joints[f], p.centres[f][:, None], p.headings[f][:, None], p.size[2])
            joints_in = (np.abs(j) < half).all(axis=-1).sum(axis=1)
            dmax = dep.max(axis=1)
            pbest[f] = np.maximum(pbest[f], dmax)
            kk = int(np.argmax(dmax))
            if dmax[kk] > INSIDE_DEPTH and (deepest is None or dmax[kk] > deepest["depth_m"]):
                deepest = {"depth_m": round(float(dmax[kk]), 4), "frame": int(f[kk]), "time": round(f[kk] / scene.fps, 3),
                           "who": c.name, "part": c.part_names[int(np.argmax(dep[kk]))], "prop": p.name,
                           "joints_inside": int(joints_in[kk]), "joints": int(c.joints.shape[1])}
        inside = pbest > INSIDE_DEPTH
        runs = _runs(np.flatnonzero(inside))
        per_prop.append({"prop": p.name, "moving": p.moving, "frames_inside": int(inside.sum()),
                         "frames_over_5cm": int((pbest > 0.05).sum()),
                         "spans": [[round(s / scene.fps, 3), round(e / scene.fps, 3)] for s, e in runs]})
        best = np.maximum(best, pbest)
    return {"frames_inside": int((best > INSIDE_DEPTH).sum()), "frames_over_5cm": int((best > 0.05).sum()),
            "deepest": deepest, "props": per_prop}


def _runs(idx: np.ndarray) -> list[tuple[int, int]]:
    if idx.size == 0:
        return []
    cut = np.flatnonzero(np.diff(idx) > 1)
    starts = np.r_[idx[0], idx[cut + 1]]
    ends = np.r_[idx[cut], idx[-1]]
    return list(zip(starts.tolist(), ends.tolist()))


STRIKING = ("left_hand", "right_hand", "left_foot", "right_foot", "sword", "left_lower_arm", "right_lower_arm")
"""Parts that deliver blows and grabs."""

AFTER_CONTACT = 0.5
"""Seconds after a blow's contact over which the striking part's depth in the victim is followed."""


def contact_depths(scene: Scene) -> dict[str, Any]:
    """For every hit, block and catch: how deep the attacker's striking parts are in the victim's body at
    the event and at most in the ``AFTER_CONTACT`` seconds after (issue 10: contact stops at the surface)."""
    rows = []
    names = {c.name: c for c in scene.characters}
    span = int(round(AFTER_CONTACT * scene.fps))
    for e in scene.events:
        if e.get("kind") not in ("hit", "blocked", "catch") or e.get("other") not in names:
            continue
        a, v = names[e["who"]], names[e["other"]]
        f0 = min(int(round(float(e["time"]) * scene.fps)), scene.frame_count - 1)
        fr = np.arange(f0, min(scene.frame_count, f0 + span + 1))
        sp = [i for i, n in enumerate(a.part_names) if n in STRIKING] or list(range(len(a.part_names)))
        A = a.capsules[fr][:, sp]
        B = v.capsules[fr]
        d = segment_segment_distance(A[:, :, None, 0], A[:, :, None, 1], B[:, None, :, 0], B[:, None, :, 1])
        dep = a.radii[sp][None, :, None] + v.radii[None, None, :] - d
        per = dep.reshape(len(fr), -1).max(axis=1)
        k = int(np.argmax(per))
        pi, pj = np.unravel_index(int(np.argmax(dep[k])), dep[k].shape)
        rows.append({"time": round(float(e["time"]), 3), "kind": e["kind"], "who": a.name, "other": v.name,
                     "action": e.get("detail", {}).get("action"), "part": e.get("detail", {}).get("part"),
                     "depth_at_event_m": round(float(per[0]), 4), "max_depth_after_m": round(float(per[k]), 4),
                     "max_after_s": round(k / scene.fps, 3),
                     "deepest_parts": [a.part_names[sp[pi]], v.part_names[pj]]})
    deep = [r for r in rows if r["kind"] != "blocked"]
    return {"events": rows,
            "landed": len(deep),
            "landed_deeper_than_3cm": sum(r["max_depth_after_m"] > 0.03 for r in deep),
            "max_depth_after_m": max((r["max_depth_after_m"] for r in deep), default=None),
            "median_depth_at_event_m": (round(float(np.median([r["depth_at_event_m"] for r in deep])), 4) if deep else None)}
