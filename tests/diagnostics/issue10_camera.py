"""Issue 10, the camera: where the project's camera stands, frame by frame, against the scene.

    python -m tests.diagnostics.issue10_camera OUT_DIR [--size 960x540] [--from T --to T]

Uses ``runtime.render.camera.CameraPlanner`` (pure numpy, no GL) on a planned
timeline and measures, with ``tests.independent.geometry``: frames whose eye is
inside a prop's box; frames where every target's line of sight (eye to hips
and to head) passes through a prop; and, for two or more targets, the angle
between the camera's horizontal view direction and the line between the first
two (under 30 deg: one stands behind the other), with the span of such frames
and whether a blow lands in it.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from runtime.render.camera import CameraPlanner
from runtime.timeline import Timeline
from tests.independent.geometry import box_signed_distance, capsule_box_depth, world_to_box

ALONG_LINE_DEG = 30.0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--size", default="960x540")
    ap.add_argument("--from", dest="t0", type=float, default=None)
    ap.add_argument("--to", dest="t1", type=float, default=None)
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.split("x"))
    tl = Timeline.load(f"{args.out}/timeline.json")
    print(json.dumps(measure(tl, w / h, args.t0, args.t1), indent=1))
    return 0


def measure(tl: Timeline, aspect: float = 16 / 9, t0: float | None = None, t1: float | None = None) -> dict:
    """The camera's poses against the scene (see the module's text); ``blow_angles_deg``: the angle to the
    line at each hit and blocked blow between two targets, and ``min_angle_before_blows_deg`` the smallest
    in the half second before each."""
    cam = CameraPlanner(tl, aspect)
    F = tl.frame_count
    poses = cam.poses(np.arange(F)).astype(float)
    eye = poses[:, :3, 3]
    view = -poses[:, :3, 2]
    t = np.arange(F) / tl.fps
    res: dict = {"frames": F}
    inside = np.zeros(F, bool)
    blocked_all = np.zeros(F, bool)
    for p in tl.props:
        half = np.array([p.size[0] / 2, p.size[1] / 2, p.size[2] / 2])
        e = world_to_box(eye, p.centres[:F].astype(float), p.headings[:F].astype(float), p.size[2])
        inside |= box_signed_distance(e, half) < 0
    # lines of sight to every target of the directive in force
    directive = [cam.directive_at(x)[1] for x in t]
    names = [c.name for c in tl.characters]
    los_blocked = np.ones(F, bool) if tl.props else np.zeros(F, bool)
    for f in range(F):
        d = directive[f]
        idx = [names.index(n) for n in d.targets if n in names] or list(range(len(names)))
        idx = [i for i in idx if tl.characters[i].visible[f]] or idx
        all_hidden = True
        for i in idx:
            c = tl.characters[i]
            pts = [c.joints[f, 0].astype(float), c.capsules[f, c.part_names.index("head"), 0].astype(float)] if "head" in c.part_names else [c.joints[f, 0].astype(float)]
            for q in pts:
                hidden = False
                for p in tl.props:
                    half = np.array([p.size[0] / 2, p.size[1] / 2, p.size[2] / 2])
                    a = world_to_box(eye[f], p.centres[f].astype(float), np.asarray(p.headings[f], float), p.size[2])
                    b = world_to_box(q, p.centres[f].astype(float), np.asarray(p.headings[f], float), p.size[2])
                    if capsule_box_depth(a, b, 0.0, half) > 0:
                        hidden = True
                if not hidden:
                    all_hidden = False
        los_blocked[f] = all_hidden and bool(tl.props)
    blocked_all = los_blocked
    along = np.full(F, np.nan)
    for f in range(F):
        d = directive[f]
        idx = [names.index(n) for n in d.targets if n in names] or list(range(len(names)))
        if len(idx) < 2:
            continue
        a, b = (tl.characters[i].joints[f, 0].astype(float) for i in idx[:2])
        line = (b - a)[[0, 2]]
        v = view[f][[0, 2]]
        if np.linalg.norm(line) < 1e-6 or np.linalg.norm(v) < 1e-6:
            continue
        cosang = abs(np.dot(line, v)) / (np.linalg.norm(line) * np.linalg.norm(v))
        along[f] = np.degrees(np.arccos(np.clip(cosang, 0, 1)))  # 0: looking along the line
    bad_along = along < ALONG_LINE_DEG
    hits = [e for e in tl.events if e.kind == "hit"]
    sel = np.ones(F, bool)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1

    def spans(m: np.ndarray) -> list:
        idx = np.flatnonzero(m)
        if idx.size == 0:
            return []
        cut = np.flatnonzero(np.diff(idx) > 1)
        return [[round(s / tl.fps, 2), round(e / tl.fps, 2)] for s, e in zip(np.r_[idx[0], idx[cut + 1]], np.r_[idx[cut], idx[-1]])]

    res.update({
        "eye_inside_a_prop_frames": int((inside & sel).sum()), "eye_inside_spans": spans(inside & sel),
        "every_target_hidden_by_a_prop_frames": int((blocked_all & sel).sum()), "hidden_spans": spans(blocked_all & sel)[:10],
        "looking_along_the_line_frames": int((bad_along & sel).sum()), "along_spans": spans(bad_along & sel)[:12],
        "hits_seen_along_the_line": [round(e.time, 2) for e in hits if bad_along[min(int(round(e.time * tl.fps)), F - 1)]],
        "hits": [round(e.time, 2) for e in hits],
    })
    blows = [e for e in tl.events if e.kind in ("hit", "blocked") and sel[min(int(round(e.time * tl.fps)), F - 1)]]
    res["blow_angles_deg"] = [None if np.isnan(along[min(int(round(e.time * tl.fps)), F - 1)]) else
                              round(float(along[min(int(round(e.time * tl.fps)), F - 1)]), 1) for e in blows]
    before = [along[max(0, int(round((e.time - 0.5) * tl.fps))):min(int(round(e.time * tl.fps)), F - 1) + 1] for e in blows]
    res["min_angle_before_blows_deg"] = [None if np.all(np.isnan(b)) else round(float(np.nanmin(b)), 1) for b in before]
    steps = np.linalg.norm(np.diff(eye, axis=0), axis=1)
    same = np.array([cam.directive_at(x)[0] for x in t])
    res["largest_eye_step_m"] = round(float(steps[same[1:] == same[:-1]].max()), 3) if F > 1 else 0.0
    if t0 is not None or t1 is not None:
        res["angle_to_line_deg_in_range"] = [None if np.isnan(x) else round(float(x), 1) for x in along[sel][::3]]
    return res


if __name__ == "__main__":
    raise SystemExit(main())
