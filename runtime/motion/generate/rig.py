"""The performer's rig: per-frame channels (tracks) to joint rotations, by FK and IK.

Channels, all evaluated per frame (angles in radians):

    body        x, z, heading      the body frame on the floor (heading: yaw of +Z)
    pelvis      x, height, z       the Hips joint in the body frame (height is a wish:
                                   it is lowered, smoothly, until both feet are reachable)
    pelvis_rot  yaw, pitch, roll   relative to the heading (pitch > 0 bends forward)
    spine       pitch, roll, twist shared by Spine and Spine1
    head        pitch, yaw, roll, look
                                   Neck and Head; ``look`` in [0, 1] cancels that much of
                                   the trunk's turn and bend so the eyes stay on the front
    clav        l elevation, l protraction, r elevation, r protraction
    lhand       fist target in the chest frame (Spine1 joint, Spine1 axes)
    lhand_body  fist target in the body frame (metres above the floor)
    lhand_w     0: follow ``lhand``; 1: follow ``lhand_body`` (a punch at a point in space)
    lpole       where the elbow points, chest frame
    lwrist      roll of the fist about the forearm (pronation > 0)
    (r... the same for the right hand)
    blade       sword direction in the chest frame; ``blade_body`` in the body frame,
                blended by ``rhand_w``
    lfoot/rfoot ball of the foot x, y, z (world), yaw, pitch (heel lift about the ball > 0)

Arms and legs are two-bone IK chains (``ik.two_bone``); a planted foot is a
constant ball position, so it cannot slide.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import rotations as R
from ..skeleton import Motion, Skeleton
from . import ik
from .skeleton import BALL_HEIGHT, BLADE_LENGTH, FOREARM, HAND, LEG, SHIN, THIGH, TOE, UPPER_ARM

TRACK_DIMS: dict[str, int] = {
    "body": 3, "pelvis": 3, "pelvis_rot": 3, "spine": 3, "head": 4, "clav": 4,
    "lhand": 3, "lhand_body": 3, "lhand_w": 1, "lpole": 3, "lwrist": 1,
    "rhand": 3, "rhand_body": 3, "rhand_w": 1, "rpole": 3, "rwrist": 1,
    "blade": 3, "blade_body": 3,
    "lfoot": 5, "rfoot": 5,
}

_X = np.array([1.0, 0.0, 0.0])
_Y = np.array([0.0, 1.0, 0.0])
_Z = np.array([0.0, 0.0, 1.0])
_REACH_SOFTNESS = 0.012
"""Metres: how softly the pelvis is lowered when a leg would over-stretch."""


@dataclass(frozen=True)
class RigOutput:
    motion: Motion
    contacts: np.ndarray
    """(frames, 2) bool: left and right foot planted (ball on the floor, not moving)."""


def _blade_above_floor(blade: np.ndarray, grip_height: np.ndarray, clearance: float = 0.05) -> np.ndarray:
    """Tilt the blade up, smoothly, where its tip would go under the floor (the actor minds the floor)."""
    lowest = (clearance - grip_height) / BLADE_LENGTH  # smallest vertical component allowed
    lowest = np.clip(lowest, -1.0, 0.95)
    soft = 0.03
    by = lowest + soft * np.logaddexp(0.0, (blade[:, 1] - lowest) / soft)
    by = np.minimum(by, 0.999)
    flat = blade[:, [0, 2]]
    scale = np.sqrt(np.maximum(1.0 - by * by, 0.0)) / np.maximum(np.linalg.norm(flat, axis=1), 1e-9)
    return np.stack([flat[:, 0] * scale, by, flat[:, 1] * scale], axis=1)


def evaluate(skeleton: Skeleton, fps: float, ch: dict[str, np.ndarray], name: str = "") -> RigOutput:
    """Joint rotations and root positions for per-frame channels ``ch`` (see the module doc)."""
    n = len(ch["body"])
    J = skeleton.joint_count
    idx = {nm: i for i, nm in enumerate(skeleton.names)}
    off = np.asarray(skeleton.offsets, float)
    local = np.broadcast_to(R.identity(), (n, J, 4)).copy()
    glob = np.empty((n, J, 4))
    pos = np.empty((n, J, 3))

    heading = ch["body"][:, 2]
    q_body = R.yaw(heading)
    origin = np.stack([ch["body"][:, 0], np.zeros(n), ch["body"][:, 1]], axis=1)
    pr = ch["pelvis_rot"]
    q_pelvis = R.qmul(q_body, ik.euler_yxz(pr[:, 0], pr[:, 1], pr[:, 2]))

    # feet: ball, orientation, ankle
    feet = {}
    for side, key in (("Left", "lfoot"), ("Right", "rfoot")):
        f = ch[key]
        q_foot = R.qmul(R.yaw(f[:, 3]), R.about_axis(0, f[:, 4]))
        ball = f[:, :3]
        ankle = ball - R.rotate(q_foot, np.broadcast_to(np.asarray(TOE), (n, 3)))
        feet[side] = (q_foot, ball, ankle, f[:, 4])

    # pelvis: wished position, lowered smoothly so that both ankles are within reach
    p = ch["pelvis"]
    root = origin + R.rotate(q_body, np.stack([p[:, 0], np.zeros(n), p[:, 2]], axis=1))
    root[:, 1] = p[:, 1]
    limit = LEG * 0.985
    # a planted foot the body has got too far from (sideways or along) pulls the pelvis back to
    # it; not when lying down, where straight legs along the floor are meant
    upright = np.clip((R.rotate(q_pelvis, np.broadcast_to(_Y, (n, 3)))[:, 1] - 0.5) / 0.3, 0.0, 1.0)
    for side in ("Left", "Right"):
        hip = root + R.rotate(q_pelvis, np.broadcast_to(off[idx[f"{side}UpLeg"]], (n, 3)))
        ankle = feet[side][2]
        grounded = np.clip((0.06 - (feet[side][1][:, 1] - BALL_HEIGHT)) / 0.04, 0.0, 1.0)
        flat = (ankle - hip) * np.array([1.0, 0.0, 1.0])
        dist = np.linalg.norm(flat, axis=1)
        over = upright * grounded * _REACH_SOFTNESS * np.logaddexp(0.0, (dist - 0.92 * limit) / _REACH_SOFTNESS)
        root += (over / np.maximum(dist, 1e-9))[:, None] * flat
    drop = np.zeros(n)
    for side in ("Left", "Right"):
        hip = root + R.rotate(q_pelvis, np.broadcast_to(off[idx[f"{side}UpLeg"]], (n, 3)))
        ankle = feet[side][2]
        dxz2 = np.sum((hip - ankle)[:, [0, 2]] ** 2, axis=1)
        ok = dxz2 < (limit * 0.97) ** 2
        y_max = ankle[:, 1] + np.sqrt(np.maximum(limit * limit - dxz2, 0.0)) + (root[:, 1] - hip[:, 1])
        excess = np.where(ok, (root[:, 1] - y_max) / _REACH_SOFTNESS, -50.0)
        # only a foot on (or about to touch) the floor holds the pelvis down; a swinging one
        # that is out of reach just straightens its leg towards the target
        grounded = np.clip((0.06 - (feet[side][1][:, 1] - BALL_HEIGHT)) / 0.04, 0.0, 1.0)
        drop = np.maximum(drop, grounded * _REACH_SOFTNESS * np.logaddexp(0.0, excess))
    root[:, 1] -= drop

    def place(j: int) -> None:
        par = skeleton.parents[j]
        glob[:, j] = R.qmul(glob[:, par], local[:, j])
        pos[:, j] = pos[:, par] + R.rotate(glob[:, par], np.broadcast_to(off[j], (n, 3)))

    local[:, 0] = q_pelvis
    glob[:, 0] = q_pelvis
    pos[:, 0] = root
    sp = ch["spine"]
    for nm, share in (("Spine", 0.45), ("Spine1", 0.55)):
        local[:, idx[nm]] = ik.euler_yxz(sp[:, 2] * share, sp[:, 0] * share, sp[:, 1] * share)
        place(idx[nm])
    hd = ch["head"]
    look = np.clip(hd[:, 3], 0.0, 1.0)
    h_pitch = hd[:, 0] - look * (pr[:, 1] + sp[:, 0])
    h_yaw = hd[:, 1] - look * (pr[:, 0] + sp[:, 2])
    h_roll = hd[:, 2] - 0.5 * look * (pr[:, 2] + sp[:, 1])
    for nm, share in (("Neck", 0.4), ("Head", 0.6)):
        local[:, idx[nm]] = ik.euler_yxz(h_yaw * share, h_pitch * share, h_roll * share)
        place(idx[nm])
    cl = ch["clav"]
    local[:, idx["LeftShoulder"]] = R.qmul(R.about_axis(2, cl[:, 0]), R.about_axis(1, -cl[:, 1]))
    local[:, idx["RightShoulder"]] = R.qmul(R.about_axis(2, -cl[:, 2]), R.about_axis(1, cl[:, 3]))
    for nm in ("LeftShoulder", "LeftArm", "RightShoulder", "RightArm"):
        place(idx[nm])

    chest_q = glob[:, idx["Spine1"]]
    chest_p = pos[:, idx["Spine1"]]
    sword = "Sword" in idx
    for side, s, sx in (("Left", "l", 1.0), ("Right", "r", -1.0)):
        w = np.clip(ch[f"{s}hand_w"], 0.0, 1.0)
        t_chest = chest_p + R.rotate(chest_q, ch[f"{s}hand"])
        t_body = origin + R.rotate(q_body, ch[f"{s}hand_body"])
        target = (1 - w) * t_chest + w * t_body
        pole = R.rotate(chest_q, ch[f"{s}pole"])
        shoulder = pos[:, idx[f"{side}Arm"]]
        out = R.rotate(chest_q, np.broadcast_to(np.array([sx, -0.5, -0.3]), (n, 3)))  # elbow out, down, back
        _, up, lo, axis = ik.two_bone(shoulder, target, UPPER_ARM, FOREARM + HAND, pole, fallback=out)
        rest_dir = sx * _X
        rest_axis = -sx * _Y
        hand_q = None
        if sword and side == "Right":
            blade = ik.normalize((1 - w) * R.rotate(chest_q, ch["blade"]) + w * R.rotate(q_body, ch["blade_body"]))
            blade = _blade_above_floor(blade, target[:, 1])
            for _ in range(2):  # the fist's axis depends on the forearm: settle it twice
                hand_axis = ik.normalize(lo - np.sum(lo * blade, axis=1, keepdims=True) * blade, fallback=axis)
                wrist = target - HAND * hand_axis
                _, up, lo, axis = ik.two_bone(shoulder, wrist, UPPER_ARM, FOREARM, pole, fallback=out)
            hand_axis = ik.normalize(lo - np.sum(lo * blade, axis=1, keepdims=True) * blade, fallback=axis)
            hand_q = ik.frame_rotation(blade, hand_axis, _Z, rest_dir)
        q_up = ik.frame_rotation(up, axis, rest_dir, rest_axis)
        q_lo = ik.frame_rotation(lo, axis, rest_dir, rest_axis)
        if hand_q is None:
            hand_q = R.qmul(q_lo, R.about_axis(0, sx * ch[f"{s}wrist"][:, 0]))
        parent = glob[:, idx[f"{side}Shoulder"]]
        local[:, idx[f"{side}Arm"]] = ik.local_rotation(parent, q_up)
        local[:, idx[f"{side}ForeArm"]] = ik.local_rotation(q_up, q_lo)
        local[:, idx[f"{side}Hand"]] = ik.local_rotation(q_lo, hand_q)

    pelvis_fwd = R.rotate(q_pelvis, np.broadcast_to(_Z, (n, 3)))
    contacts = np.zeros((n, 2), bool)
    for k, side in enumerate(("Left", "Right")):
        q_foot, ball, ankle, pitch = feet[side]
        hip = root + R.rotate(q_pelvis, np.broadcast_to(off[idx[f"{side}UpLeg"]], (n, 3)))
        # the knee points the way the foot's forward-and-up does (over the toes standing, up when
        # sitting or lying), a little the way the pelvis faces and out, never into the floor
        knee_dir = R.rotate(q_foot, np.broadcast_to(np.array([0.0, 0.8, 1.0]), (n, 3)))
        outward = R.rotate(q_pelvis, np.broadcast_to((1.0 if side == "Left" else -1.0) * _X, (n, 3)))
        pole = ik.normalize(knee_dir + 0.5 * pelvis_fwd + 0.2 * outward + 0.3 * _Y)
        _, up, lo, axis = ik.two_bone(hip, ankle, THIGH, SHIN, pole, fallback=pelvis_fwd)
        q_up = ik.frame_rotation(up, axis, -_Y, _X)
        q_lo = ik.frame_rotation(lo, axis, -_Y, _X)
        local[:, idx[f"{side}UpLeg"]] = ik.local_rotation(q_pelvis, q_up)
        local[:, idx[f"{side}Leg"]] = ik.local_rotation(q_up, q_lo)
        local[:, idx[f"{side}Foot"]] = ik.local_rotation(q_lo, q_foot)
        on_floor = np.clip((BALL_HEIGHT + 0.06 - ball[:, 1]) / 0.05, 0.0, 1.0)
        local[:, idx[f"{side}ToeBase"]] = R.about_axis(0, -np.clip(pitch, 0.0, 0.9) * on_floor)
        still = np.zeros(n, bool)
        if n > 1:
            step = np.linalg.norm(np.diff(ball, axis=0), axis=1)
            moving = np.concatenate([[step[0]], np.maximum(step[:-1], step[1:]), [step[-1]]])
            still = moving < 1e-4
        contacts[:, k] = still & (ball[:, 1] < BALL_HEIGHT + 0.003)

    local = R.normalize(local)
    local = np.where(local[..., :1] < 0, -local, local)
    motion = Motion(skeleton, fps, root, local, name)
    return RigOutput(motion, contacts)
