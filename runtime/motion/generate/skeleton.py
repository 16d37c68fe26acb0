"""The performer's skeleton: a 1.75 m humanoid in metres, rest pose a T-pose facing +Z.

Axes follow ``runtime.motion.skeleton``: +Y up, the body faces +Z, so its left
is +X.  In the rest pose the arms point along +X (left) and -X (right) with
the palms down, the legs hang straight and the feet point along +Z.  With the
root (``Hips``) at ``STAND_HEIGHT`` the balls of the feet are at ``BALL_HEIGHT``
and the top of the head at 1.75 m.

The sword library adds a ``Sword`` joint at the centre of the right fist's
grip; its End Site is the blade tip, ``BLADE_LENGTH`` along the fist's +Z (the
thumb side when the palm is down).
"""

from __future__ import annotations

import numpy as np

from ..skeleton import Skeleton

STAND_HEIGHT = 0.99
"""Height of the Hips joint when standing straight, metres."""
THIGH = 0.44
SHIN = 0.42
UPPER_ARM = 0.28
FOREARM = 0.25
HAND = 0.09
"""Wrist to the centre of the fist."""
TOE = (0.0, -0.055, 0.13)
"""Ankle (LeftFoot) to the ball of the foot (LeftToeBase), in the foot's rest frame."""
HIP = (0.09, -0.06, 0.0)
"""Hips to LeftUpLeg; the right hip is mirrored."""
SPINE = (0.10, 0.16, 0.22)
"""Hips to Spine, Spine to Spine1, Spine1 to Neck."""
CLAVICLE = (0.03, 0.19, 0.0)
"""Spine1 to LeftShoulder; mirrored on the right."""
SHOULDER = (0.15, 0.0, 0.0)
"""LeftShoulder to LeftArm (the shoulder joint); mirrored on the right."""
BALL_HEIGHT = STAND_HEIGHT + HIP[1] - THIGH - SHIN + TOE[1]
"""Height of the ball of a foot (ToeBase joint) standing flat on the floor: 0.015 m."""
ANKLE_HEIGHT = BALL_HEIGHT - TOE[1]
BLADE_LENGTH = 0.95
"""Grip to blade tip (about 0.9 m of blade beyond the guard)."""
LEG = THIGH + SHIN
ARM = UPPER_ARM + FOREARM + HAND

JOINTS: tuple[str, ...] = (
    "Hips", "Spine", "Spine1", "Neck", "Head",
    "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
    "RightShoulder", "RightArm", "RightForeArm", "RightHand",
    "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase",
    "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase",
)


def _mirror(v: tuple[float, float, float]) -> tuple[float, float, float]:
    return (-v[0], v[1], v[2])


def build_skeleton(*, sword: bool = False) -> Skeleton:
    """The performer's skeleton; with ``sword`` a ``Sword`` joint under ``RightHand``."""
    spec: list[tuple[str, str | None, tuple[float, float, float]]] = [
        ("Hips", None, (0.0, 0.0, 0.0)),
        ("Spine", "Hips", (0.0, SPINE[0], 0.0)),
        ("Spine1", "Spine", (0.0, SPINE[1], 0.0)),
        ("Neck", "Spine1", (0.0, SPINE[2], 0.0)),
        ("Head", "Neck", (0.0, 0.10, 0.01)),
        ("LeftShoulder", "Spine1", CLAVICLE),
        ("LeftArm", "LeftShoulder", SHOULDER),
        ("LeftForeArm", "LeftArm", (UPPER_ARM, 0.0, 0.0)),
        ("LeftHand", "LeftForeArm", (FOREARM, 0.0, 0.0)),
        ("RightShoulder", "Spine1", _mirror(CLAVICLE)),
        ("RightArm", "RightShoulder", _mirror(SHOULDER)),
        ("RightForeArm", "RightArm", (-UPPER_ARM, 0.0, 0.0)),
        ("RightHand", "RightForeArm", (-FOREARM, 0.0, 0.0)),
    ]
    if sword:
        spec.append(("Sword", "RightHand", (-HAND, 0.0, 0.0)))
    for side, sx in (("Left", 1.0), ("Right", -1.0)):
        spec += [
            (f"{side}UpLeg", "Hips", (sx * HIP[0], HIP[1], HIP[2])),
            (f"{side}Leg", f"{side}UpLeg", (0.0, -THIGH, 0.0)),
            (f"{side}Foot", f"{side}Leg", (0.0, -SHIN, 0.0)),
            (f"{side}ToeBase", f"{side}Foot", TOE),
        ]
    names = tuple(s[0] for s in spec)
    parents = tuple(-1 if s[1] is None else names.index(s[1]) for s in spec)
    offsets = np.array([s[2] for s in spec], dtype=float)
    ends: list[tuple[int, tuple[float, float, float]]] = [
        (names.index("Head"), (0.0, 0.18, 0.02)),
        (names.index("LeftHand"), (HAND, 0.0, 0.0)),
        (names.index("RightHand"), (-HAND, 0.0, 0.0)),
        (names.index("LeftToeBase"), (0.0, 0.0, 0.07)),
        (names.index("RightToeBase"), (0.0, 0.0, 0.07)),
    ]
    if sword:
        ends.append((names.index("Sword"), (0.0, 0.0, BLADE_LENGTH)))
    ends.sort(key=lambda e: e[0])
    return Skeleton(names, parents, offsets, end_sites=tuple(ends))
