"""Local rotations that put a skeleton's joints where a simulation put them.

Jakobsen's method moves joints as particles; a BVH needs rotations.  Going
down the hierarchy, each joint's global rotation is turned by the rotation
that best carries its children's bone directions onto the simulated ones
(Kabsch; the shortest arc for a single child), keeping the captured twist.
Bone lengths never change, so the result is a valid pose close to the
simulated positions.
"""

from __future__ import annotations

import numpy as np

from runtime.motion import rotations as R
from runtime.motion.skeleton import Skeleton


def _best_rotation(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """Rotation matrices (F, 3, 3) best mapping vectors src (F, n, 3) onto dst (F, n, 3)."""
    if src.shape[1] == 1:
        a = src[:, 0] / np.maximum(np.linalg.norm(src[:, 0], axis=-1, keepdims=True), 1e-12)
        b = dst[:, 0] / np.maximum(np.linalg.norm(dst[:, 0], axis=-1, keepdims=True), 1e-12)
        axis = np.cross(a, b)
        s = np.linalg.norm(axis, axis=-1)
        c = np.clip(np.sum(a * b, axis=-1), -1.0, 1.0)
        ang = np.arctan2(s, c)
        axis = np.where(s[:, None] > 1e-9, axis / np.maximum(s[:, None], 1e-12), np.array([1.0, 0.0, 0.0]))
        return R.to_matrix(R.from_axis_angle(axis, ang))
    h = np.einsum("fni,fnj->fij", src, dst)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(np.einsum("fij,fjk->fik", vt.transpose(0, 2, 1), u.transpose(0, 2, 1))))
    fix = np.ones((len(d), 3))
    fix[:, 2] = d
    return np.einsum("fji,fj,fkj->fik", vt, fix, u)


def align_to_positions(skeleton: Skeleton, rotations: np.ndarray, root_positions: np.ndarray,
                       targets: np.ndarray) -> np.ndarray:
    """Local rotations (F, J, 4) whose FK puts each joint as near ``targets`` (F, J, 3) as bone lengths allow."""
    F, J = rotations.shape[:2]
    offsets = np.asarray(skeleton.offsets, float)
    children = [skeleton.children(j) for j in range(J)]
    glob = np.empty((F, J, 4))
    pos = np.empty((F, J, 3))
    local = rotations.copy()
    for j, p in enumerate(skeleton.parents):
        if p < 0:
            pos[:, j] = root_positions
            g = rotations[:, j]
        else:
            pos[:, j] = pos[:, p] + R.rotate(glob[:, p], np.broadcast_to(offsets[j], (F, 3)))
            g = R.qmul(glob[:, p], rotations[:, j])
        kids = [c for c in children[j] if np.linalg.norm(offsets[c]) > 1e-6]
        if kids:
            src = np.stack([R.rotate(g, np.broadcast_to(offsets[c], (F, 3))) for c in kids], axis=1)
            dst = np.stack([targets[:, c] - pos[:, j] for c in kids], axis=1)
            turn = R.from_matrix(_best_rotation(src, dst))
            g = R.qmul(turn, g)
        glob[:, j] = g
        local[:, j] = g if p < 0 else R.qmul(R.conjugate(glob[:, p]), g)
    return R.normalize(local)
