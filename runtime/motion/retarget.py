"""Retarget a stretch of one performer's motion onto another skeleton, joint by joint through the body parts.

Issue 12, item 6: an imported library whose takes hold no falls or staggers borrows the built-in
library's reactions; they must be played by the performer's own skeleton, whose bone lengths and rest
pose differ (the Bandai rest pose lies along +X with every bone on one axis, the generated boxers'
stands in a T-pose facing +Z).

The joints correspond through the body parts both skeletons already map (``bodyparts.map_body_parts``):
the joint at the near end of each part (``joint_a``: the hips, the chest, each shoulder, elbow, wrist,
hip, knee, ankle and the head) is a *driven* joint; every other joint (spine links, clavicles, toes,
fingers) keeps the local rotation it has in the target's reference pose.

A rest pose alone cannot say how a bone is twisted about itself, so both skeletons are compared in a
*reference pose*, a frame where each stands in guard (the source's first frame, the target's first
frame of its first take), turned to face the same way.  For a driven joint with world rotation
``S(t)`` in the source and ``T_ref`` in the target's reference pose, the target's world rotation is

    T(t) = S(t) * inv(S_ref) * swing(d_t -> d_s) * T_ref

where ``d_t`` and ``d_s`` are the part's direction (near end to far end, or the tip) in the two
reference poses and ``swing`` the shortest rotation between them: at ``t = ref`` each part of the
target points where the source's does, and ever after it turns as the source's turns, so every part
points as in the source while its twist is the target's own.  The trunk and the head are twisted
besides (``twist_to``, about the part's direction) so that, in the reference poses, the hips' and the
shoulders' left-right axes and the face point as the source's do: a boxer's guard is bladed, the head
turned from the hips toward the opponent, while a performer's first frame may stand square.

The root travels as the source's, scaled by the ratio of leg lengths (a longer body steps farther),
and each frame is lifted so that the target's lowest point (a foot, or a shoulder when lying) is as
high above the floor as the source's, scaled the same: feet stay on the ground and a fallen body lies
on the floor, whatever the bone lengths.  A part of the source's that the target lacks (the sword
library's sword, for a performer's take held empty-handed) is not played, and its tip does not count
as the source's lowest point.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import rotations as R
from .library import BodyPart
from .skeleton import Motion, Skeleton, end_site_positions, fk

__all__ = ["heading_of", "retarget"]


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n < 1e-12, 1.0, n)


def swing(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The shortest rotation (w, x, y, z) taking unit direction ``a`` to unit direction ``b`` (3,)."""
    a, b = _unit(np.asarray(a, float)), _unit(np.asarray(b, float))
    c = float(np.dot(a, b))
    if c < -1 + 1e-9:
        # opposite: half a turn about any axis normal to a
        axis = np.cross(a, [1.0, 0.0, 0.0])
        if np.linalg.norm(axis) < 1e-6:
            axis = np.cross(a, [0.0, 1.0, 0.0])
        return R.from_axis_angle(_unit(axis), np.pi)
    q = np.concatenate([[1.0 + c], np.cross(a, b)])
    return R.normalize(q)


def _part(parts: Sequence[BodyPart], name: str) -> BodyPart:
    return next(p for p in parts if p.name == name)


def heading_of(positions: np.ndarray, parts: Sequence[BodyPart]) -> float:
    """Floor yaw (radians about +Y, 0 = facing +Z) of a body whose joints are at ``positions`` (J, 3):
    the hips' left-right axis crossed with up."""
    left = positions[_part(parts, "left_thigh").joint_a]
    right = positions[_part(parts, "right_thigh").joint_a]
    fwd = np.cross(left - right, [0.0, 1.0, 0.0])
    return float(np.arctan2(fwd[0], fwd[2]))


def _direction(part: BodyPart, pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """The part's world direction (3,) in one frame: near end to far end, else along its tip."""
    if part.tip is not None:
        d = R.rotate(rot[part.joint_a], np.asarray(part.tip, float))
    else:
        d = pos[part.joint_b] - pos[part.joint_a]
    return _unit(d) if np.linalg.norm(d) > 1e-9 else np.array([0.0, 1.0, 0.0])


def twist_to(axis: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation about unit ``axis`` taking ``a``'s component across the axis to ``b``'s (identity when
    either lies along it)."""
    axis = _unit(np.asarray(axis, float))
    pa = a - np.dot(a, axis) * axis
    pb = b - np.dot(b, axis) * axis
    if np.linalg.norm(pa) < 1e-6 or np.linalg.norm(pb) < 1e-6:
        return np.array([1.0, 0.0, 0.0, 0.0])
    pa, pb = _unit(pa), _unit(pb)
    angle = np.arctan2(np.dot(np.cross(pa, pb), axis), np.dot(pa, pb))
    return R.from_axis_angle(axis, np.array(angle))


def _secondary(parts: Sequence[BodyPart], pos: np.ndarray, rot: np.ndarray,
               face: np.ndarray | None) -> dict[str, np.ndarray]:
    """World vectors (reference pose) fixing the twist of the trunk and the head about their own axes:
    the hips' and the shoulders' left-right axes, and where the face points."""
    out = {}
    left, right = _part(parts, "left_thigh").joint_a, _part(parts, "right_thigh").joint_a
    out["lower_torso"] = pos[left] - pos[right]
    left, right = _part(parts, "left_upper_arm").joint_a, _part(parts, "right_upper_arm").joint_a
    out["upper_torso"] = pos[left] - pos[right]
    head = _part(parts, "head").joint_a
    out["head"] = R.rotate(rot[head], np.asarray(face if face is not None else (0.0, 0.0, 1.0), float))
    return out


def leg_length(skeleton: Skeleton, parts: Sequence[BodyPart]) -> float:
    """Thigh plus shin at rest (mean of both sides), metres."""
    off = np.linalg.norm(np.asarray(skeleton.offsets, float), axis=1)
    total = 0.0
    for side in ("left", "right"):
        for seg in ("thigh", "shin"):
            p = _part(parts, f"{side}_{seg}")
            j, length = p.joint_b, 0.0
            while j != p.joint_a and j > 0:
                length += off[j]
                j = skeleton.parents[j]
            total += length
    return total / 2


def _lowest(skeleton: Skeleton, pos: np.ndarray, rot: np.ndarray, skip: frozenset[int] = frozenset()) -> np.ndarray:
    """(frames,) height of the lowest joint or End Site, leaving out the joints ``skip`` and theirs."""
    keep = [j for j in range(skeleton.joint_count) if j not in skip]
    ends = end_site_positions(skeleton, pos, rot)
    low = pos[:, keep, 1].min(axis=1)
    mine = [k for k, (j, _) in enumerate(skeleton.end_sites) if j not in skip]
    if ends.shape[1] and mine:
        low = np.minimum(low, ends[:, mine, 1].min(axis=1))
    return low


def _unplayed(skeleton: Skeleton, source_parts: Sequence[BodyPart], target_parts: Sequence[BodyPart]) -> frozenset[int]:
    """The source's joints of parts the target has not (the sword library's sword, when a performer's
    take is held empty-handed), with every joint below them: they do not touch the floor for it."""
    names = {p.name for p in target_parts}
    out = {p.joint_a for p in source_parts if p.name not in names and p.joint_a == p.joint_b}
    for j, parent in enumerate(skeleton.parents):  # parents come before their children
        if parent in out:
            out.add(j)
    return frozenset(out)


def retarget(source: Motion, source_parts: Sequence[BodyPart], source_ref: int,
             target: Skeleton, target_parts: Sequence[BodyPart], target_ref: Motion, *,
             name: str = "", source_face: np.ndarray | None = None, target_face: np.ndarray | None = None) -> Motion:
    """``source`` (all its frames) played by ``target``'s skeleton (module docstring).

    ``source_ref`` is the frame of ``source`` taken as its reference pose (it may lie outside the frames
    retargeted: pass the whole session and slice afterwards, or a session whose frame 0 is a guard);
    ``target_ref``'s first frame is the target's reference pose.  ``source_face``/``target_face``: where
    the face points in each head joint's frame (``signals.facing_calibration``; None: the rest pose's +Z).
    """
    s_sk = source.skeleton
    s_pos, s_rot = fk(s_sk, source.root_positions, source.rotations)
    r_pos, r_rot = fk(target, target_ref.root_positions[:1], target_ref.rotations[:1])
    r_pos, r_rot = r_pos[0], r_rot[0]
    s_ref_pos, s_ref_rot = s_pos[source_ref], s_rot[source_ref]
    # turn the target's reference pose to face as the source's does
    turn = R.yaw(np.array(heading_of(s_ref_pos, source_parts) - heading_of(r_pos, target_parts)))
    r_rot = R.qmul(np.broadcast_to(turn, r_rot.shape), r_rot)
    r_pos = R.rotate(np.broadcast_to(turn, r_pos.shape[:-1] + (4,)), r_pos)

    F, J = source.frame_count, target.joint_count
    s_sec = _secondary(source_parts, s_ref_pos, s_ref_rot, source_face)
    t_sec = _secondary(target_parts, r_pos, r_rot, target_face)
    driven: dict[int, np.ndarray] = {}  # target joint -> (F, 4) world rotation
    for tp in target_parts:
        if tp.joint_a in driven or tp.name not in {p.name for p in source_parts}:
            continue
        sp = _part(source_parts, tp.name)
        d_s = _direction(sp, s_ref_pos, s_ref_rot)
        turn_to = swing(_direction(tp, r_pos, r_rot), d_s)
        if tp.name in s_sec and tp.name in t_sec:
            turn_to = R.qmul(twist_to(d_s, R.rotate(turn_to, t_sec[tp.name]), s_sec[tp.name]), turn_to)
        fix = R.qmul(R.qmul(R.conjugate(s_ref_rot[sp.joint_a]), turn_to), r_rot[tp.joint_a])
        driven[tp.joint_a] = R.normalize(R.qmul(s_rot[:, sp.joint_a], np.broadcast_to(fix, (F, 4))))
    local_ref = np.asarray(target_ref.rotations[0], float)
    world = np.empty((F, J, 4))
    local = np.empty((F, J, 4))
    for j, p in enumerate(target.parents):
        if j in driven:
            world[:, j] = driven[j]
            local[:, j] = world[:, j] if p < 0 else R.qmul(R.conjugate(world[:, p]), world[:, j])
        else:
            local[:, j] = local_ref[j] if p >= 0 else R.qmul(turn, local_ref[j])
            world[:, j] = local[:, j] if p < 0 else R.qmul(world[:, p], local[:, j])
    scale = leg_length(target, target_parts) / max(leg_length(s_sk, source_parts), 1e-9)
    root = np.asarray(source.root_positions, float) * scale
    t_pos, t_rot = fk(target, root, local)
    lift = scale * _lowest(s_sk, s_pos, s_rot, _unplayed(s_sk, source_parts, target_parts)) - _lowest(target, t_pos, t_rot)
    root[:, 1] += lift
    return Motion(target, source.fps, root, R.normalize(local), name or source.name,
                  {"retargeted_from": source.name, "scale": round(float(scale), 5)})
