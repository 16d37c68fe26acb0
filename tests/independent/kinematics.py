"""The exported BVH, by our own forward kinematics, against the timeline's ``joints``.

Two poses of each character are compared frame by frame with the drawn joints
(timeline.npz ``joints``): the BVH file's (our reader, Euler angles, our FK)
and, as a second witness, the timeline's own ``rotations`` and
``root_positions`` (what the BVH writer turns into Euler angles).  When the
BVH file is absent (a timeline without exports) only the second is reported.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import bvhread
from .geometry import chain_fk, quat_matrix
from .load import Character, Scene, safe_name

TOLERANCE = 0.001
"""Issue 10: every joint of the BVH within 1 mm of the timeline's at every frame."""


def fk_from_rotations(c: Character) -> np.ndarray:
    sk = c.skeleton
    return chain_fk(sk["parents"], np.asarray(sk["offsets"], float), c.root_positions, quat_matrix(c.rotations))


def _summary(scene: Scene, c: Character, fk: np.ndarray, names: list[str]) -> dict[str, Any]:
    F = min(scene.frame_count, fk.shape[0], c.joints.shape[0])
    err = np.linalg.norm(fk[:F] - c.joints[:F], axis=-1)  # (F, J)
    per_frame = err.max(axis=1)
    bad = per_frame > TOLERANCE
    f, j = np.unravel_index(int(np.argmax(err)), err.shape)
    runs = []
    idx = np.flatnonzero(bad)
    if idx.size:
        cut = np.flatnonzero(np.diff(idx) > 1)
        for s, e in zip(np.r_[idx[0], idx[cut + 1]], np.r_[idx[cut], idx[-1]]):
            runs.append((int(s), int(e)))
    # how the bad frames sit against the starts of actions (blends) and of forced responses (hits)
    starts = np.array([a["start"] for a in c.actions], float)
    forced = np.array([a["start"] for a in c.actions if a.get("forced")], float)
    t = np.arange(F) / scene.fps

    def after(ts: np.ndarray, span: float) -> np.ndarray:
        if ts.size == 0:
            return np.zeros(F, bool)
        d = t[:, None] - ts[None, :]
        return ((d >= -1e-6) & (d <= span)).any(axis=1)

    blend = after(starts, 10 / 60 + 1e-6)  # an action change cross-fades over 8-10 ticks
    hit = after(forced, 10 / 60 + 1e-6)
    return {
        "frames_over_1mm": int(bad.sum()),
        "worst_m": round(float(err[f, j]), 5), "worst_joint": names[j], "worst_frame": int(f),
        "worst_time": round(f / scene.fps, 3),
        "bursts": len(runs), "longest_burst_frames": max((e - s + 1 for s, e in runs), default=0),
        "bad_frames_in_blend_window": int((bad & blend).sum()),
        "bad_frames_after_forced_response": int((bad & hit).sum()),
        "bad_frames_elsewhere": int((bad & ~blend).sum()),
        "first_bursts": [[round(s / scene.fps, 3), round(e / scene.fps, 3)] for s, e in runs[:8]],
    }


def bvh_check(scene: Scene) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for c in scene.characters:
        names = list(c.skeleton["names"])
        entry: dict[str, Any] = {}
        path = scene.directory / f"{safe_name(c.name)}.bvh"
        if path.exists():
            b = bvhread.load(path)
            fk = b.fk()
            order = [b.names.index(n) for n in names]
            entry["bvh"] = _summary(scene, c, fk[:, order], names)
            entry["bvh"]["frames_in_file"] = b.frames
            entry["bvh"]["frame_time_ok"] = bool(abs(b.frame_time - 1.0 / scene.fps) < 1e-6)
        else:
            entry["bvh"] = None
        entry["rotations"] = _summary(scene, c, fk_from_rotations(c), names)
        out[c.name] = entry
    return out
