"""From performed actions to per-frame poses: placement, blending, resampling, world axes.

One source of poses: every frame is a skeleton pose, the root's world
position and every joint's local rotation, and everything drawn or exported
is computed from it.  Every tick between two action starts shows the current
action's frame, placed at its action frame.  At each change the previous pose
(held where it was) is cross-faded into the new action over ``BLEND_TICKS``:
rotations by slerp, the root linearly.  A response forced by a blow or a
collision starts from the posture Jakobsen's method simulated, as the
rotations that best fit its particles (``retarget.align_to_positions``: bone
lengths kept), blended in over ``RESPONSE_BLEND_TICKS``.  Then each landed
blow's striking limb is re-posed to rest on the body it hits
(``reach.rest_on_surfaces``, a two-bone IK in rotations).  The pose is
resampled from 60 ticks a second to the story's frame rate (slerp, linear
root), and only then are the joints and capsules computed from it by forward
kinematics (``runtime.motion.skeleton.fk`` and ``bodyparts.part_capsules``,
as the library computed its clips' capsules), so the video, the glTF (drawn
from the capsules) and the BVH (the rotations and root) show the same motion:
the BVH's FK equals the timeline's joints to float32 precision.  World axes:
+Y up, a floor point (x, y) at height h is (x, h, -y).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from compiler.compiled import Prop
from runtime.motion import rotations as R
from runtime.motion.bodyparts import part_capsules
from runtime.motion.library import MotionLibrary
from runtime.motion.skeleton import fk
from runtime.timeline import ActionRecord, CharacterTrack, CheckPointRecord, Event, SkeletonData

from . import constants as K
from .actors import Actor, Record
from .geometry import place
from .props import Box, push_out
from .reach import rest_on_surfaces, world_points
from .retarget import align_to_positions


def _smooth(x: np.ndarray) -> np.ndarray:
    return x * x * (3.0 - 2.0 * x)


def pose_points(lib: MotionLibrary, root: np.ndarray, rots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World joints (n, J, 3) and capsule end points (n, P, 2, 3) of poses (world root (n, 3), local rotations (n, J, 4)).

    Forward kinematics; a capsule's ends are its two joints, or its joint and
    its tip turned by the joint's global rotation (``part_capsules``).
    """
    pos, glob = fk(lib.skeleton, np.asarray(root, np.float64), np.asarray(rots, np.float64))
    return pos, part_capsules(lib.skeleton, lib.parts, pos, glob)


def tick_poses(a: Actor, end_tick: int) -> dict[str, np.ndarray]:
    """Per tick 0..end_tick: local rotations, world root position, visibility, and from them (FK) floor joints and capsules."""
    lib = a.view.lib
    n = end_tick + 1
    J = lib.skeleton.joint_count
    rots = np.zeros((n, J, 4))
    rots[..., 0] = 1.0
    root = np.zeros((n, 3))
    visible = np.zeros(n, bool)
    recs = sorted(a.records, key=lambda r: r.start)
    prev = None
    for k, r in enumerate(recs):
        t0 = max(r.start, 0)
        t1 = recs[k + 1].start if k + 1 < len(recs) else n
        t1 = min(t1, n)
        if t1 <= t0:
            continue
        tt = np.arange(t0, t1)
        pose = _placed(a, r, tt)
        if prev is not None:
            held = _placed(a, prev, np.array([t0]))
            blend = K.RESPONSE_BLEND_TICKS if r.sim is not None else K.BLEND_TICKS
            m = min(blend, tt.size)
            w = _smooth((np.arange(m) + 1.0) / (blend + 1.0))
            src_r = np.repeat(held["rots"], m, axis=0)
            src_root = np.repeat(held["root"], m, axis=0)
            if r.sim is not None:
                # the blow's first frames as Jakobsen's method simulated them: the pose that fits the particles
                sim = r.sim[np.minimum(np.arange(m), len(r.sim) - 1)]
                src_root = to_world(sim[:, 0])
                src_r = align_to_positions(lib.skeleton, src_r, src_root, to_world(sim))
            pose["root"][:m] = src_root * (1 - w)[:, None] + pose["root"][:m] * w[:, None]
            pose["rots"][:m] = R.slerp(src_r, pose["rots"][:m], np.broadcast_to(w[:, None], (m, J)))
        rots[t0:t1] = pose["rots"]
        root[t0:t1] = pose["root"]
        visible[t0:t1] = True
        prev = r
    if recs and recs[0].start > 0:  # before entering: the first pose, hidden
        p0 = _placed(a, recs[0], np.array([recs[0].start]))
        rots[: recs[0].start] = p0["rots"]
        root[: recs[0].start] = p0["root"]
    joints, caps = pose_points(lib, root, rots)
    return dict(joints=from_world(joints), caps=from_world(caps), rots=rots, root=root, visible=visible)


def _placed(a: Actor, r: Record, tt: np.ndarray) -> dict[str, np.ndarray]:
    """The record's clip frames at ticks ``tt``, placed: world root position and local rotations (root yawed)."""
    lib = a.view.lib
    frames = int(lib.offsets[r.action + 1] - lib.offsets[r.action])
    rows = lib.offsets[r.action] + np.clip(tt - r.start, 0, frames - 1)
    c, s = np.cos(r.heading), np.sin(r.heading)
    rf = lib.root[rows].astype(np.float64)
    x, y = place(rf[:, 0], rf[:, 1], r.x, r.y, c, s)
    root = np.stack([x, lib.root_height[rows].astype(np.float64), -y], -1)
    rots = lib.rotations[rows].astype(np.float64).copy()
    rots[:, 0] = R.qmul(R.yaw(np.full(rows.size, r.heading)), rots[:, 0])
    if r.offset is not None:  # a body thrown by a moving prop: the whole pose carried along (joints follow by FK)
        o = r.offset[np.clip(tt - r.start, 0, len(r.offset) - 1)]
        root[:, 0] += o[:, 0]
        root[:, 2] -= o[:, 1]
    return dict(rots=rots, root=root)


def resample_ticks(arr: np.ndarray, fps: float, frame_count: int, *, quaternion: bool = False) -> np.ndarray:
    """Tick-rate samples (ticks, ...) at the story's frame rate (frame_count, ...)."""
    pos = np.arange(frame_count) * (K.TICKS_PER_SECOND / fps)
    i0 = np.clip(np.floor(pos + 1e-9).astype(int), 0, arr.shape[0] - 1)
    i1 = np.clip(i0 + 1, 0, arr.shape[0] - 1)
    w = pos - np.floor(pos + 1e-9)
    if np.allclose(w, 0):
        return arr[i0]
    if quaternion:
        t = np.broadcast_to(w.reshape((-1,) + (1,) * (arr.ndim - 2)), arr[i0].shape[:-1])
        return R.slerp(arr[i0], arr[i1], t)
    shape = (-1,) + (1,) * (arr.ndim - 1)
    return arr[i0] * (1 - w).reshape(shape) + arr[i1] * w.reshape(shape)


def to_world(p: np.ndarray) -> np.ndarray:
    """Floor space (x, y, h) to world axes (x, h, -y)."""
    return np.stack([p[..., 0], p[..., 2], -p[..., 1]], axis=-1)


def from_world(p: np.ndarray) -> np.ndarray:
    """World axes (x, h, -y) to floor space (x, y, h)."""
    return np.stack([p[..., 0], -p[..., 2], p[..., 1]], axis=-1)


HIGHLIGHT = ("left_hand", "right_hand", "sword")


def build_tracks(actors: list[Actor], events: list[Event], end_tick: int, fps: float,
                 frame_count: int, props: Sequence[Prop] = ()) -> list[CharacterTrack]:
    """Every actor's track, in the given order, with each landed blow's striking limb resting on the
    body it hits (``reach.rest_on_surfaces``: rotations re-posed before resampling, joints by FK), and
    every drawn body kept out of the moving ``props`` (``clear_of_moving_props``)."""
    poses = {a.name: tick_poses(a, end_tick) for a in actors}
    rest_on_surfaces(actors, poses, events)
    for a in actors:
        clear_of_moving_props(a, poses[a.name], props)
    return [build_track(a, end_tick, fps, frame_count, poses[a.name]) for a in actors]


def clear_of_moving_props(a: Actor, pose: dict[str, np.ndarray], props: Sequence[Prop]) -> None:
    """Carry the drawn pose (``tick_poses``'s, in place: its root) out of every moving prop's box: at each
    tick where a test point of a part (``PROP_DRAWN_SAMPLES`` along each capsule) is deeper than
    ``PROP_DRAWN_DEPTH``, the body is moved ahead of the box's front face, or out of the side it is on,
    by what its deepest point needs plus ``PROP_CLEARANCE``, held while it would be inside again, and eased
back (``PROP_DRAWN_EASE`` a tick) once clear.

    Issue 10 item 3 (no body more than 5 cm inside a prop): the throw (``props.throw``) carries the
    simulated body clear of the box, but the response is drawn blended in from the particles' fitted pose
    (``RESPONSE_BLEND_TICKS``), whose limbs can swing into the moving box for a tick or two (knockout,
    merged code of session 5: BRUTE's upper arm 15.9 cm inside the car 4 ticks after it struck).  The
    safety net, like ``reach.rest_on_surfaces``, works on what is drawn."""
    moving = [p for p in props if p.end is not None and p.speed > 0]
    if not moving or not pose["visible"].any():
        return
    lib = a.view.lib
    n = pose["root"].shape[0]
    radii = np.array([q.radius for q in lib.parts])
    k = np.linspace(0.0, 1.0, K.PROP_DRAWN_SAMPLES)
    for p in moving:
        box = Box.of(p, np.arange(n))
        floor_root = np.stack([pose["root"][:, 0], -pose["root"][:, 2]], -1)
        reach_m = math.hypot(box.hl, box.hw) + K.PROP_DRAWN_NEAR
        tt = np.flatnonzero(pose["visible"] & (np.linalg.norm(floor_root - box.centres, axis=1) < reach_m))
        if tt.size == 0:
            continue
        caps = world_points(lib, pose["root"][tt], pose["rots"][tt])[2]
        fc = np.stack([caps[..., 0], -caps[..., 2], caps[..., 1]], axis=-1)  # floor space (n, P, 2, 3)
        pts = (fc[:, :, None, 0] * (1.0 - k)[None, None, :, None] + fc[:, :, None, 1] * k[None, None, :, None])
        pts = pts.reshape(tt.size, -1, 3)
        r = np.repeat(radii, k.size)
        sub = Box(box.centres[tt], box.ca, box.sa, box.hl, box.hw, box.height, box.speed)
        if not (sub.depth(pts, r).max(axis=1) > K.PROP_DRAWN_DEPTH).any():
            continue
        off = np.zeros((n, 2))
        o = np.zeros(2)
        last = -2
        for i, t in enumerate(tt):
            if t != last + 1:
                o = np.zeros(2)
            last = int(t)
            one = Box(box.centres[t:t + 1], box.ca, box.sa, box.hl, box.hw, box.height, box.speed)

            def deep(shift: np.ndarray, i: int = i, one: Box = one) -> np.ndarray:
                q = pts[i:i + 1].copy()
                q[..., :2] += shift
                return one.depth(q, r)[0]

            eased = o * K.PROP_DRAWN_EASE if float(np.linalg.norm(o)) * K.PROP_DRAWN_EASE > 1e-3 else np.zeros(2)
            if deep(eased).max() <= K.PROP_DRAWN_DEPTH:
                o = eased  # clear: ease back towards the drawn path
            else:
                di = deep(o)
                if di.max() > K.PROP_DRAWN_DEPTH:  # still inside: out ahead of the front face or out of its side
                    q = pts[i].copy()
                    q[:, :2] += o
                    u, v = one.local(q[None])
                    inside = di > -K.PROP_CLEARANCE
                    _, vr = one.local((floor_root[t] + o)[None, None])
                    side = 1.0 if float(vr[0, 0]) >= 0.0 else -1.0
                    o = o + push_out(one, u[0][inside], v[0][inside], r[inside], side)
            off[t] = o
        t = last + 1
        while t < n and float(np.linalg.norm(o)) * K.PROP_DRAWN_EASE > 1e-3:  # past the tested ticks: eased out
            o = o * K.PROP_DRAWN_EASE
            off[t] = o
            t += 1
        pose["root"][:, 0] += off[:, 0]
        pose["root"][:, 2] -= off[:, 1]


def build_track(a: Actor, end_tick: int, fps: float, frame_count: int,
                tp: dict[str, np.ndarray] | None = None) -> CharacterTrack:
    """One actor's track from its tick poses (``tick_poses``'s, or ``tp`` when given)."""
    lib = a.view.lib
    if tp is None:
        tp = tick_poses(a, end_tick)
    sk = lib.skeleton
    # the one source, as stored (float32); joints and capsules are its FK, so the BVH written from it agrees
    root = resample_ticks(tp["root"], fps, frame_count).astype(np.float32)
    rots = R.normalize(resample_ticks(tp["rots"], fps, frame_count, quaternion=True)).astype(np.float32)
    joints, caps = pose_points(lib, root, rots)
    path = []
    for i, cp in enumerate(a.char.path):
        reached = a.path.reached[i] / K.TICKS_PER_SECOND if i < len(a.path.reached) and a.path.reached[i] is not None else None
        err = a.path.closest[i] if i < len(a.path.closest) and np.isfinite(a.path.closest[i]) else float("nan")
        path.append(CheckPointRecord(cp.position, cp.time, reached, round(float(err), 6) if np.isfinite(err) else -1.0))
    vis = resample_ticks(tp["visible"].astype(np.float64), fps, frame_count) > 0.5
    actions = []
    for r in sorted(a.records, key=lambda r: r.start):
        if r.start >= end_tick:
            break
        info = lib.actions[r.action]
        actions.append(ActionRecord(
            start=r.start / K.TICKS_PER_SECOND, end=min(r.end, end_tick) / K.TICKS_PER_SECOND, action=info.name,
            tags=info.tags, category=info.category, forced=r.forced, cut=r.cut,
            root=(round(r.x, 6), round(r.y, 6), round(float(np.degrees(r.heading)), 6)),
        ))
    return CharacterTrack(
        name=a.name, colour=a.char.colour, library=lib.name,
        skeleton=SkeletonData(sk.names, sk.parents, tuple(tuple(float(v) for v in o) for o in np.asarray(sk.offsets)),
                              sk.rotation_orders, tuple((j, tuple(float(v) for v in off)) for j, off in sk.end_sites)),
        part_names=lib.part_names, part_radii=tuple(float(p.radius) for p in lib.parts),
        highlight_parts=tuple(n for n in lib.part_names if n in HIGHLIGHT),
        actions=tuple(actions), path=tuple(path), team=a.char.team,
        joints=joints.astype(np.float32), capsules=caps.astype(np.float32),
        root_positions=root, rotations=rots,
        visible=vis,
    )
