"""Issue 14: the faster forms of forward kinematics and of the contact search give the same bits as
the straightforward ones they replaced (no choice and no drawn pose may change)."""

from __future__ import annotations

import numpy as np
import pytest

from runtime.motion import rotations as R
from runtime.motion.skeleton import Skeleton, fk
from runtime.planner import reach


def _fk_joint_by_joint(sk: Skeleton, root: np.ndarray, rots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The former ``fk``: one joint at a time."""
    frames, joints = rots.shape[:2]
    pos, glob = np.empty((frames, joints, 3)), np.empty((frames, joints, 4))
    offsets = np.asarray(sk.offsets, dtype=float)
    for j, p in enumerate(sk.parents):
        if p < 0:
            glob[:, j], pos[:, j] = rots[:, j], root
        else:
            glob[:, j] = R.qmul(glob[:, p], rots[:, j])
            pos[:, j] = pos[:, p] + R.rotate(glob[:, p], np.broadcast_to(offsets[j], (frames, 3)))
    return pos, glob


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_fk_by_levels_equals_joint_by_joint(dtype: type) -> None:
    rng = np.random.default_rng(3)
    parents = (-1, 0, 1, 2, 1, 4, 5, 1, 7, 0, 9, 10, 0, 12, 13, 3, 6)  # a branching tree, parents first
    sk = Skeleton(tuple(f"J{i}" for i in range(len(parents))), parents, rng.normal(size=(len(parents), 3)))
    for frames in (1, 5, 64):
        rots = R.normalize(rng.normal(size=(frames, len(parents), 4))).astype(dtype)
        root = rng.normal(size=(frames, 3)).astype(dtype)
        for got, want in zip(fk(sk, root, rots), _fk_joint_by_joint(sk, root, rots)):
            assert got.dtype == want.dtype and np.array_equal(got, want)


def test_contact_search_in_blocks_equals_the_whole_grid() -> None:
    rng = np.random.default_rng(4)
    k, D = 9, 4
    steps = np.arange(1, 21) * 0.015
    dirs = rng.normal(size=(k, D, 3))
    a, c = rng.normal(size=(k, 3)), rng.uniform(-0.1, 0.4, k)

    def worst_at(shift: np.ndarray, sub: np.ndarray | slice = slice(None)) -> np.ndarray:
        ex = (slice(None),) + (None,) * (shift.ndim - 2)
        return c[sub][ex] - np.abs(np.sum(shift * a[sub][ex], axis=-1))

    whole = worst_at(dirs[:, :, None, :] * steps[None, None, :, None])
    ok = whole <= 0.0
    first = np.where(ok.any(axis=2), np.argmax(ok, axis=2), steps.size)
    w, got = reach._first_clear(worst_at, dirs, steps, 0.0)
    assert np.array_equal(got, first)
    tried = np.isfinite(w)
    assert np.array_equal(w[tried], whole[tried])
    none = first == steps.size  # a direction that never clears is tried at every step
    assert tried[none].all() and (first < steps.size).any() and none.any()
