"""Key poses: a whole-body pose relative to the body frame, and the recurring guard poses.

A ``Pose`` holds a value for every upper-body channel of the rig
(``rig.TRACK_DIMS``) and, for the feet, where the stance puts them in the body
frame: ``(x, z, yaw, heel)`` per foot.  Poses are written as a person would
describe them, fists in the body frame ("lead fist 33 cm in front, at 1.38 m");
``body_to_chest`` converts those to the chest-frame targets the rig follows,
using the pose's own pelvis and spine.  ``mirrored`` swaps left and right
(orthodox <-> southpaw).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from .. import rotations as R
from . import ik
from .skeleton import CLAVICLE, SHOULDER, SPINE

Vec = tuple[float, ...]


def mirror_x(v: Vec) -> Vec:
    """The right-hand counterpart of a left-hand point, offset or direction (x negated)."""
    return (-v[0],) + tuple(v[1:])


@dataclass(frozen=True)
class Pose:
    pelvis: Vec = (0.0, 0.97, 0.0)
    """Hips joint in the body frame: x (left), height, z (forward)."""
    pelvis_rot: Vec = (0.0, 0.0, 0.0)
    """Yaw, pitch, roll of the pelvis relative to the heading, rad."""
    spine: Vec = (0.0, 0.0, 0.0)
    """Pitch, roll, twist of the chest over the pelvis, rad."""
    head: Vec = (0.0, 0.0, 0.0, 1.0)
    """Pitch, yaw, roll of the head and how much it keeps looking to the front."""
    clav: Vec = (0.0, 0.0, 0.0, 0.0)
    """Left elevation, left protraction, right elevation, right protraction, rad."""
    lhand: Vec = (0.25, -0.45, 0.05)
    """Left fist in the chest frame."""
    rhand: Vec = (-0.25, -0.45, 0.05)
    lpole: Vec = (0.3, -0.4, -1.0)
    """Where the left elbow points, chest frame."""
    rpole: Vec = (-0.3, -0.4, -1.0)
    lwrist: float = 0.0
    rwrist: float = 0.0
    blade: Vec = (0.0, 0.3, 1.0)
    """Sword direction, chest frame."""
    lfoot: Vec = (0.11, 0.0, 0.1, 0.0)
    """Left foot in the body frame: x, z, yaw, heel lift."""
    rfoot: Vec = (-0.11, 0.0, -0.1, 0.0)
    name: str = ""

    def with_(self, **changes: object) -> Pose:
        return replace(self, **changes)  # type: ignore[arg-type]

    def mirrored(self, name: str = "") -> Pose:
        """Left and right swapped: x and yaw/roll/twist negated."""
        def mx(v: Vec) -> Vec:
            return (-v[0],) + tuple(v[1:])

        return Pose(
            pelvis=mx(self.pelvis),
            pelvis_rot=(-self.pelvis_rot[0], self.pelvis_rot[1], -self.pelvis_rot[2]),
            spine=(self.spine[0], -self.spine[1], -self.spine[2]),
            head=(self.head[0], -self.head[1], -self.head[2], self.head[3]),
            clav=(self.clav[2], self.clav[3], self.clav[0], self.clav[1]),
            lhand=mx(self.rhand), rhand=mx(self.lhand), lpole=mx(self.rpole), rpole=mx(self.lpole),
            lwrist=self.rwrist, rwrist=self.lwrist, blade=mx(self.blade),
            lfoot=(-self.rfoot[0], self.rfoot[1], -self.rfoot[2], self.rfoot[3]),
            rfoot=(-self.lfoot[0], self.lfoot[1], -self.lfoot[2], self.lfoot[3]),
            name=name or self.name,
        )

    def values(self) -> dict[str, np.ndarray]:
        """Upper-body channel values of the pose (body-frame targets unused: weights 0)."""
        return {
            "pelvis": np.array(self.pelvis), "pelvis_rot": np.array(self.pelvis_rot),
            "spine": np.array(self.spine), "head": np.array(self.head), "clav": np.array(self.clav),
            "lhand": np.array(self.lhand), "rhand": np.array(self.rhand),
            "lpole": np.array(self.lpole), "rpole": np.array(self.rpole),
            "lwrist": np.array([self.lwrist]), "rwrist": np.array([self.rwrist]),
            "lhand_w": np.zeros(1), "rhand_w": np.zeros(1), "blade": np.array(self.blade),
        }


@dataclass(frozen=True)
class KeyPose:
    """Some upper-body channels of a key pose, fixed whatever the guard (``Pose``'s units); None: not keyed."""

    pelvis: Vec | None = None
    pelvis_rot: Vec | None = None
    spine: Vec | None = None
    head: Vec | None = None
    clav: Vec | None = None
    lhand: Vec | None = None
    """The left fist in the chest frame; the right one is its mirror image."""

    def channels(self) -> dict[str, Vec]:
        """The keyed channels by track name, ``rhand`` mirrored from ``lhand``."""
        out = {f.name: v for f in fields(self) if (v := getattr(self, f.name)) is not None}
        if self.lhand is not None:
            out["rhand"] = mirror_x(self.lhand)
        return out


def chest_frame(pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """Position and rotation of the chest (Spine1 joint) in the body frame, as the rig makes it."""
    pr = pose.pelvis_rot
    q = ik.euler_yxz(np.array(pr[0]), np.array(pr[1]), np.array(pr[2]))
    p = np.array(pose.pelvis, float)
    p = p + R.rotate(q, np.array([0.0, SPINE[0], 0.0]))
    sp = pose.spine
    q = R.qmul(q, ik.euler_yxz(np.array(sp[2] * 0.45), np.array(sp[0] * 0.45), np.array(sp[1] * 0.45)))
    p = p + R.rotate(q, np.array([0.0, SPINE[1], 0.0]))
    q = R.qmul(q, ik.euler_yxz(np.array(sp[2] * 0.55), np.array(sp[0] * 0.55), np.array(sp[1] * 0.55)))
    return p, q


def body_to_chest(pose: Pose, point: Vec) -> Vec:
    """A body-frame point as the chest-frame point of that pose."""
    p, q = chest_frame(pose)
    v = R.rotate(R.conjugate(q), np.asarray(point, float) - p)
    return tuple(float(x) for x in v)


def body_dir_to_chest(pose: Pose, direction: Vec) -> Vec:
    """A body-frame direction as a chest-frame direction of that pose."""
    _, q = chest_frame(pose)
    v = R.rotate(R.conjugate(q), np.asarray(direction, float))
    return tuple(float(x) for x in v / np.linalg.norm(v))


def shoulder_in_body(pose: Pose, side: str) -> np.ndarray:
    """Approximate shoulder joint (LeftArm / RightArm) of a pose, body frame."""
    sx = 1.0 if side == "l" else -1.0
    p, q = chest_frame(pose)
    return p + R.rotate(q, np.array([sx * (CLAVICLE[0] + SHOULDER[0]), CLAVICLE[1], 0.0]))


def posed(base: Pose, *, lfist: Vec | None = None, rfist: Vec | None = None,
          lpole: Vec | None = None, rpole: Vec | None = None, blade: Vec | None = None, **changes: object) -> Pose:
    """``base`` changed by ``changes``, with fists, elbow poles and blade given in the body frame."""
    p = base.with_(**changes)
    upd: dict[str, object] = {}
    if lfist is not None:
        upd["lhand"] = body_to_chest(p, lfist)
    if rfist is not None:
        upd["rhand"] = body_to_chest(p, rfist)
    if lpole is not None:
        upd["lpole"] = body_dir_to_chest(p, lpole)
    if rpole is not None:
        upd["rpole"] = body_dir_to_chest(p, rpole)
    if blade is not None:
        upd["blade"] = body_dir_to_chest(p, blade)
    return p.with_(**upd) if upd else p


def _boxing_guards() -> dict[str, Pose]:
    stance = Pose(
        pelvis=(0.0, 0.935, -0.02), pelvis_rot=(-0.55, 0.05, 0.0), spine=(0.16, 0.0, 0.22),
        head=(0.12, 0.0, 0.0, 1.0), clav=(0.12, 0.08, 0.12, 0.08),
        lfoot=(0.11, 0.21, -0.30, 0.0), rfoot=(-0.13, -0.21, -0.85, 0.28),
        lwrist=0.4, rwrist=0.4,
    )
    high = posed(stance, lfist=(0.05, 1.38, 0.33), rfist=(-0.11, 1.38, 0.16),
                 lpole=(0.35, -1.0, -0.1), rpole=(-0.3, -1.0, -0.25), name="orthodox_high")
    low = posed(stance.with_(spine=(0.13, 0.0, 0.18)), lfist=(0.10, 1.12, 0.30), rfist=(-0.10, 1.40, 0.16),
                lpole=(0.5, -1.0, -0.2), rpole=(-0.3, -1.0, -0.25), name="orthodox_low")
    return {
        "orthodox_high": high, "orthodox_low": low,
        "southpaw_high": high.mirrored("southpaw_high"), "southpaw_low": low.mirrored("southpaw_low"),
    }


def _sword_guards() -> dict[str, Pose]:
    stance = Pose(
        pelvis=(0.0, 0.895, 0.0), pelvis_rot=(0.60, 0.04, 0.0), spine=(0.10, 0.0, -0.25),
        head=(0.05, 0.0, 0.0, 1.0), clav=(0.05, 0.0, 0.08, 0.12),
        lfoot=(0.11, -0.27, 1.15, 0.0), rfoot=(-0.06, 0.29, 0.12, 0.0),
    )
    middle = posed(stance, rfist=(-0.04, 1.10, 0.40), lfist=(0.24, 0.86, -0.04), blade=(0.05, 0.40, 1.0),
                   rpole=(-0.6, -1.0, -0.3), lpole=(0.3, -0.2, -1.0), name="right_middle")
    high = posed(stance, rfist=(-0.16, 1.62, 0.18), lfist=(0.22, 1.12, 0.18), blade=(0.15, 0.55, 1.0),
                 rpole=(-1.0, -0.3, -0.2), lpole=(0.5, -1.0, -0.3), name="right_high")
    low = posed(stance.with_(spine=(0.14, 0.0, -0.22)), rfist=(-0.06, 0.92, 0.36), lfist=(0.25, 0.84, -0.05),
                blade=(0.05, -0.45, 1.0), rpole=(-0.5, -1.0, -0.2), lpole=(0.3, -0.2, -1.0), name="right_low")
    square = Pose(
        pelvis=(0.0, 0.905, 0.0), pelvis_rot=(-0.30, 0.04, 0.0), spine=(0.10, 0.0, 0.22),
        head=(0.05, 0.0, 0.0, 1.0), clav=(0.05, 0.05, 0.08, 0.1),
        lfoot=(0.10, 0.20, -0.15, 0.0), rfoot=(-0.14, -0.22, -0.75, 0.15),
    )
    l_middle = posed(square, rfist=(0.0, 1.08, 0.38), lfist=(0.23, 0.88, 0.06), blade=(0.0, 0.45, 1.0),
                     rpole=(-0.6, -1.0, -0.2), lpole=(0.6, -1.0, -0.2), name="left_middle")
    l_high = posed(square, rfist=(-0.12, 1.58, 0.22), lfist=(0.20, 1.10, 0.25), blade=(0.1, 0.6, 1.0),
                   rpole=(-1.0, -0.3, -0.2), lpole=(0.6, -1.0, -0.2), name="left_high")
    return {p.name: p for p in (middle, high, low, l_middle, l_high)}


def _running_poses() -> dict[str, Pose]:
    stand = Pose(
        pelvis=(0.0, 0.975, 0.0), pelvis_rot=(0.0, 0.02, 0.0), spine=(0.04, 0.0, 0.0),
        head=(0.02, 0.0, 0.0, 1.0), clav=(0.0, 0.0, 0.0, 0.0),
        lfoot=(0.11, 0.0, 0.12, 0.0), rfoot=(-0.11, 0.0, -0.12, 0.0),
    )
    stand = posed(stand, lfist=(0.22, 0.82, 0.04), rfist=(-0.22, 0.82, 0.04),
                  lpole=(0.4, -0.2, -1.0), rpole=(-0.4, -0.2, -1.0), name="stand")
    ready = posed(stand.with_(pelvis=(0.0, 0.94, -0.01), spine=(0.12, 0.0, 0.0)),
                  lfist=(0.20, 1.00, 0.18), rfist=(-0.20, 1.00, 0.18),
                  lpole=(0.4, -0.5, -1.0), rpole=(-0.4, -0.5, -1.0), name="ready")
    return {"stand": stand, "ready": ready}


BOXING_GUARDS = _boxing_guards()
SWORD_GUARDS = _sword_guards()
RUNNING_POSES = _running_poses()


def jitter(pose: Pose, rng: np.random.Generator, scale: float = 1.0) -> Pose:
    """The same guard as an actor takes it again: a centimetre or a degree or two off."""
    def j(v: Vec, s: float) -> Vec:
        return tuple(float(x) for x in np.asarray(v) + rng.normal(0.0, s * scale, len(v)))

    return pose.with_(
        pelvis=j(pose.pelvis, 0.006), pelvis_rot=j(pose.pelvis_rot, 0.03), spine=j(pose.spine, 0.025),
        head=j(pose.head[:3], 0.03) + (pose.head[3],), lhand=j(pose.lhand, 0.012), rhand=j(pose.rhand, 0.012),
        blade=j(pose.blade, 0.03),
    )
