"""The camera's framing measured from outside: are the targets seen, and how big?

    python -m tests.diagnostics.camera_framing OUT_DIR [--size 960x540] [--from T --to T] [--small 0.2]

Reads ``OUT_DIR/timeline.json`` + ``.npz`` and the camera poses the renderer draws with
(``CameraPlanner.poses`` at every video frame, as ``runtime/render/pipeline.py`` calls it), then,
with its own projection and ``tests.independent.geometry``'s boxes (not the camera's code), per
frame and per target of the directive in force (every character for ``whole``):

* ``hidden``: at least ``HIDDEN_SHARE`` of the target's joints have their line of sight through a
  prop's box; ``all_hidden_frames`` counts frames where every target is;
* ``height``: how tall a standing ``STANDING`` m body at the target's hips' depth is on screen, as a share
  of the frame's height (the shot's size, the same whether the fighter stands or lies); ``small_frames`` counts frames where the tallest target
  is below ``--small``, ``tallest_median`` and ``tallest_p10`` summarise; ``median_median`` and
  ``median_p10`` the same of each frame's median target (a crowd's typical fighter, not its nearest);
* ``out_of_frame_frames``: frames with a target's hips outside the picture.

Prints JSON with spans in seconds.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from runtime.render.camera import YFOV, CameraPlanner
from runtime.timeline import Timeline
from tests.independent.geometry import capsule_box_depth, world_to_box

HIDDEN_SHARE = 0.75
"""A target counts as hidden when three quarters of its joints are behind a prop (ours: a hand or a head
poking out is not a shot of the fighter)."""
STANDING = 1.8
"""A fighter's standing height, metres."""


def spans(mask: np.ndarray, fps: float) -> list[list[float]]:
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return []
    cut = np.flatnonzero(np.diff(idx) > 1)
    return [[round(s / fps, 2), round(e / fps, 2)] for s, e in zip(np.r_[idx[0], idx[cut + 1]], np.r_[idx[cut], idx[-1]])]


def project(points: np.ndarray, pose: np.ndarray, aspect: float) -> tuple[np.ndarray, np.ndarray]:
    """Screen coordinates in [-1, 1] (x right, y up) and depth in front of the camera of world points."""
    rel = points - pose[:3, 3]
    x, y, z = rel @ pose[:3, 0], rel @ pose[:3, 1], -(rel @ pose[:3, 2])
    t = np.tan(YFOV / 2)
    zz = np.maximum(z, 1e-6)
    return np.stack([x / (zz * t * aspect), y / (zz * t)], -1), z


def measure(tl: Timeline, aspect: float = 16 / 9, small: float = 0.2, t0: float | None = None,
            t1: float | None = None, poses: np.ndarray | None = None) -> dict:
    cam = CameraPlanner(tl, aspect)
    F = tl.frame_count
    if poses is None:
        poses = cam.poses(np.arange(F)).astype(float)
    names = [c.name for c in tl.characters]
    fps = tl.fps
    t = np.arange(F) / fps
    sel = np.ones(F, bool)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1
    all_hidden = np.zeros(F, bool)
    tallest = np.zeros(F)
    median = np.zeros(F)
    out = np.zeros(F, bool)
    for f in range(F):
        d = cam.directive_at(f / fps)[1]
        idx = [names.index(n) for n in d.targets if n in names] if d.mode == "follow" else []
        idx = idx or list(range(len(names)))
        idx = [i for i in idx if tl.characters[i].visible[f]] or idx
        pose = poses[f]
        eye = pose[:3, 3]
        hidden = []
        sizes = []
        for i in idx:
            j = tl.characters[i].joints[f].astype(float)
            blocked = np.zeros(len(j), bool)
            for p in tl.props:
                half = np.array([p.size[0] / 2, p.size[1] / 2, p.size[2] / 2])
                c, h = p.centres[min(f, len(p.centres) - 1)].astype(float), np.asarray(p.headings[min(f, len(p.headings) - 1)], float)
                a = world_to_box(eye[None], c, h, p.size[2])
                b = world_to_box(j, c, h, p.size[2])
                blocked |= capsule_box_depth(np.broadcast_to(a, b.shape), b, np.zeros(len(j)), half) > 0
            hidden.append(blocked.mean() >= HIDDEN_SHARE)
            hx, hz = project(j[:1], pose, aspect)
            if hz[0] > 0:  # a standing body's height at the hips' depth: the shot's size, whether it stands or lies
                sizes.append(STANDING / (2 * hz[0] * np.tan(YFOV / 2)))
                tallest[f] = max(tallest[f], sizes[-1])
            else:
                sizes.append(0.0)
            if hz[0] <= 0 or np.abs(hx[0]).max() > 1:
                out[f] = True
        median[f] = float(np.median(sizes)) if sizes else 0.0
        all_hidden[f] = bool(hidden) and all(hidden) and bool(tl.props)
    sm = (tallest < small) & sel
    return {
        "frames": int(sel.sum()),
        "all_hidden_frames": int((all_hidden & sel).sum()), "all_hidden_spans": spans(all_hidden & sel, fps)[:12],
        "small_frames": int(sm.sum()), "small_spans": spans(sm, fps)[:12],
        "out_of_frame_frames": int((out & sel).sum()), "out_of_frame_spans": spans(out & sel, fps)[:12],
        "tallest_median": round(float(np.median(tallest[sel])), 3) if sel.any() else None,
        "tallest_p10": round(float(np.percentile(tallest[sel], 10)), 3) if sel.any() else None,
        "median_median": round(float(np.median(median[sel])), 3) if sel.any() else None,
        "median_p10": round(float(np.percentile(median[sel], 10)), 3) if sel.any() else None,
        "largest_eye_step_m": round(float(max_step(poses, cam, fps)), 3),
    }


def max_step(poses: np.ndarray, cam: CameraPlanner, fps: float) -> float:
    """The largest move of the eye between two frames under one directive (a jump; cuts excluded, and the
    camera's own cuts inside a directive: ``CameraPlanner.cut_frames``, filled when it planned ``poses``)."""
    if len(poses) < 2:
        return 0.0
    steps = np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1)
    same = np.array([cam.directive_at(k / fps)[0] for k in range(len(poses))])
    keep = (same[1:] == same[:-1]) & ~np.isin(np.arange(1, len(poses)), sorted(getattr(cam, "cut_frames", ())))
    return float(steps[keep].max()) if keep.any() else 0.0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--size", default="960x540")
    ap.add_argument("--small", type=float, default=0.2)
    ap.add_argument("--from", dest="t0", type=float, default=None)
    ap.add_argument("--to", dest="t1", type=float, default=None)
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.split("x"))
    tl = Timeline.load(f"{args.out}/timeline.json")
    print(json.dumps(measure(tl, w / h, args.small, args.t0, args.t1), indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
