"""Quaternion and Euler conversions, and forward kinematics on a tiny chain."""

from __future__ import annotations

import numpy as np
import pytest

from runtime.motion import rotations as R
from runtime.motion.skeleton import Motion, Skeleton, floor_heading_to_yaw, floor_to_world, fk, resample


@pytest.mark.parametrize("order", ["ZYX", "XYZ", "YXZ", "ZXY", "XZY", "YZX"])
def test_euler_round_trip(order: str) -> None:
    rng = np.random.default_rng(1)
    e = rng.uniform(-170, 170, (500, 3))
    e[:, 1] = rng.uniform(-89, 89, 500)
    e[:10, 1] = 90.0  # gimbal lock keeps the rotation exact
    q = R.from_euler(e, order)
    q2 = R.from_euler(R.to_euler(q, order), order)
    same = np.minimum(np.abs(q - q2).max(-1), np.abs(q + q2).max(-1))
    assert same.max() < 1e-6


def test_matrix_round_trip_and_rotate() -> None:
    rng = np.random.default_rng(2)
    q = R.normalize(rng.normal(size=(200, 4)))
    m = R.to_matrix(q)
    q2 = R.from_matrix(m)
    assert np.minimum(np.abs(q - q2).max(-1), np.abs(q + q2).max(-1)).max() < 1e-9
    v = rng.normal(size=(200, 3))
    assert np.allclose(R.rotate(q, v), np.einsum("nij,nj->ni", m, v))


def test_fk_chain() -> None:
    sk = Skeleton(("root", "a", "b"), (-1, 0, 1), np.array([[0, 0, 0], [0, 1, 0], [0, 1, 0]], float))
    rot = R.identity((2, 3))
    rot[1, 0] = R.about_axis(2, np.pi / 2)  # root turned 90 deg about Z: +Y goes to -X
    pos, _ = fk(sk, np.array([[0, 0, 0], [1, 0, 0]], float), rot)
    assert np.allclose(pos[0], [[0, 0, 0], [0, 1, 0], [0, 2, 0]])
    assert np.allclose(pos[1], [[1, 0, 0], [0, 0, 0], [-1, 0, 0]])


def test_floor_conventions() -> None:
    assert np.allclose(floor_to_world(np.array([2.0, 3.0])), [2.0, 0.0, -3.0])
    for theta in (0.0, 0.7, 2.0):
        fwd = R.rotate(R.yaw(floor_heading_to_yaw(theta)), np.array([0.0, 0.0, 1.0]))
        assert np.allclose([fwd[0], -fwd[2]], [np.cos(theta), np.sin(theta)])


def test_resample_keeps_duration() -> None:
    sk = Skeleton(("root",), (-1,), np.zeros((1, 3)))
    m = Motion(sk, 120.0, np.linspace([0, 0, 0], [1, 0, 0], 121), R.identity((121, 1)))
    r = resample(m, 60.0)
    assert r.frame_count == 61
    assert np.allclose(r.root_positions[-1], [1, 0, 0])
