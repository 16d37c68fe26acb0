"""Analytic two-bone IK and rotations from two axes, vectorised over frames.

Every function takes arrays shaped (frames, 3) and returns arrays of the same
leading shape.  A limb is a hinge: the upper bone leaves the root joint, the
lower bone bends in the plane that holds the root, the target and the *pole*
(where the middle joint, an elbow or a knee, should point).  The hinge axis
of that plane fixes the twist of both bones, so elbows and knees never flip.
"""

from __future__ import annotations

import numpy as np

from .. import rotations as R


def normalize(v: np.ndarray, fallback: np.ndarray | None = None) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    out = v / np.where(n < 1e-12, 1.0, n)
    if fallback is not None:
        out = np.where(n < 1e-9, fallback, out)
    return out


def two_bone(root: np.ndarray, target: np.ndarray, upper: float, lower: float,
             pole: np.ndarray, *, fallback: np.ndarray | None = None,
             max_stretch: float = 0.998) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Middle joint, upper and lower bone directions and the hinge axis.

    The target is reached when within ``max_stretch`` of full extension; beyond
    that the limb points at it, straight (as far as it goes).  The hinge axis
    is ``pole x reach``: the lower bone turns about it, away from the pole.
    ``fallback`` is a second pole, mixed in a little so that a pole pointing
    along the reach does not flip the middle joint.
    """
    reach = target - root
    d = np.linalg.norm(reach, axis=-1, keepdims=True)
    u = reach / np.where(d < 1e-9, 1.0, d)
    d = np.clip(d, abs(upper - lower) + 1e-3, (upper + lower) * max_stretch)
    pole = normalize(pole)
    if fallback is not None:
        pole = pole + 0.2 * normalize(fallback)
    p = pole - np.sum(pole * u, axis=-1, keepdims=True) * u
    side = normalize(p)
    cos_a = np.clip((upper * upper + d * d - lower * lower) / (2 * upper * d), -1.0, 1.0)
    sin_a = np.sqrt(1.0 - cos_a * cos_a)
    mid = root + upper * (cos_a * u + sin_a * side)
    end = root + d * u
    dir_upper = normalize(mid - root)
    dir_lower = normalize(end - mid)
    axis = normalize(np.cross(side, u))
    return mid, dir_upper, dir_lower, axis


def frame_rotation(primary: np.ndarray, secondary: np.ndarray,
                   rest_primary: np.ndarray, rest_secondary: np.ndarray) -> np.ndarray:
    """The rotation taking the rest axes onto ``primary`` and (the part of ``secondary``
    orthogonal to it) ``secondary``: unit quaternions (..., 4)."""
    def basis(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        p = normalize(p)
        s = normalize(s - np.sum(s * p, axis=-1, keepdims=True) * p)
        return np.stack([p, s, np.cross(p, s)], axis=-1)  # columns

    rp = np.broadcast_to(np.asarray(rest_primary, float), np.shape(primary))
    rs = np.broadcast_to(np.asarray(rest_secondary, float), np.shape(primary))
    m = basis(primary, secondary) @ np.swapaxes(basis(rp, rs), -1, -2)
    return R.from_matrix(m)


def local_rotation(parent_global: np.ndarray, child_global: np.ndarray) -> np.ndarray:
    """Local rotation of a joint whose parent has ``parent_global``."""
    return R.normalize(R.qmul(R.conjugate(parent_global), child_global))


def euler_yxz(yaw: np.ndarray, pitch: np.ndarray, roll: np.ndarray) -> np.ndarray:
    """``Ry(yaw) Rx(pitch) Rz(roll)``: turn, then bend forward (+pitch), then lean right (+roll)."""
    return R.qmul(R.qmul(R.about_axis(1, yaw), R.about_axis(0, pitch)), R.about_axis(2, roll))
