"""Skeletons and motions as plain data, and forward kinematics over all frames at once.

Units and axes: metres; +Y is up, the floor is the XZ plane.  A story's floor
point ``(x, y)`` is the world point ``(x, 0, -y)`` (``floor_to_world``), so a
top-down view with +x right has +y up, and a floor heading angle ``theta``
(counter-clockwise from +x) is the yaw ``theta + 90 deg`` about +Y of a body
whose forward axis is +Z.  Arrays are shaped (frames, joints, 3) and named so.

Joints are stored in topological order: a parent always precedes its
children.  End Sites (BVH leaf markers) are kept as ``end_sites`` so a file
round-trips; they carry no rotation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import rotations as R


@dataclass(frozen=True, eq=False)
class Skeleton:
    names: tuple[str, ...]
    """Joint names, parents first."""
    parents: tuple[int, ...]
    """Index of each joint's parent; -1 for the root (joint 0)."""
    offsets: np.ndarray
    """(joints, 3) rest offset of each joint from its parent, metres."""
    rotation_orders: tuple[str, ...] = ()
    """BVH channel order of each joint's rotation (``"ZYX"``); empty means all ``"ZYX"``."""
    end_sites: tuple[tuple[int, tuple[float, float, float]], ...] = ()
    """(joint index, offset) of each End Site, in file order."""
    root_position_order: str = "XYZ"
    """Order of the root's position channels in BVH."""

    def __post_init__(self) -> None:
        n = len(self.names)
        if len(self.parents) != n or np.shape(self.offsets) != (n, 3):
            raise ValueError("skeleton arrays disagree in length")
        for i, p in enumerate(self.parents):
            if (i == 0) != (p == -1) or p >= i:
                raise ValueError("joints must be in topological order with the root first")
        if not self.rotation_orders:
            object.__setattr__(self, "rotation_orders", ("ZYX",) * n)

    @property
    def joint_count(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        return self.names.index(name)

    def children(self, j: int) -> list[int]:
        return [i for i, p in enumerate(self.parents) if p == j]

    def same_as(self, other: "Skeleton") -> bool:
        return (
            self.names == other.names
            and self.parents == other.parents
            and np.allclose(self.offsets, other.offsets)
        )

    def scaled(self, factor: float) -> "Skeleton":
        return Skeleton(
            self.names,
            self.parents,
            np.asarray(self.offsets) * factor,
            self.rotation_orders,
            tuple((j, tuple(float(v) * factor for v in off)) for j, off in self.end_sites),  # type: ignore[misc]
            self.root_position_order,
        )


@dataclass(frozen=True, eq=False)
class Motion:
    skeleton: Skeleton
    fps: float
    root_positions: np.ndarray
    """(frames, 3) world position of the root joint, metres."""
    rotations: np.ndarray
    """(frames, joints, 4) local joint rotations, unit quaternions (w, x, y, z)."""
    name: str = ""
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        f = len(self.root_positions)
        if self.rotations.shape != (f, self.skeleton.joint_count, 4):
            raise ValueError(
                f"rotations have shape {self.rotations.shape}, expected {(f, self.skeleton.joint_count, 4)}"
            )

    @property
    def frame_count(self) -> int:
        return len(self.root_positions)

    @property
    def duration(self) -> float:
        return self.frame_count / self.fps

    def slice(self, start: int, stop: int) -> "Motion":
        return Motion(self.skeleton, self.fps, self.root_positions[start:stop], self.rotations[start:stop], self.name, dict(self.meta))


def forward_kinematics(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Global joint positions (frames, joints, 3) and rotations (frames, joints, 4)."""
    return fk(motion.skeleton, motion.root_positions, motion.rotations)


def fk(skeleton: Skeleton, root_positions: np.ndarray, rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Forward kinematics, vectorised over frames and over the joints of each level of the tree (a loop
    over levels only: every joint's parent is on the level before, so a level's joints are one step of
    numpy; each joint gets the same operations as one at a time, so the same bits)."""
    frames, joints = rotations.shape[:2]
    positions = np.empty((frames, joints, 3))
    global_rot = np.empty((frames, joints, 4))
    offsets = np.asarray(skeleton.offsets, dtype=float)
    roots, levels = _levels(skeleton.parents)
    global_rot[:, roots] = rotations[:, roots]
    positions[:, roots] = np.asarray(root_positions)[:, None]
    for js, ps in levels:
        parent_rot = global_rot[:, ps]
        global_rot[:, js] = R.qmul(parent_rot, rotations[:, js])
        positions[:, js] = positions[:, ps] + R.rotate(parent_rot, np.broadcast_to(offsets[js], (frames, js.size, 3)))
    return positions, global_rot


_LEVELS: dict[tuple[int, ...], tuple[np.ndarray, list[tuple[np.ndarray, np.ndarray]]]] = {}


def _levels(parents: tuple[int, ...]) -> tuple[np.ndarray, list[tuple[np.ndarray, np.ndarray]]]:
    """The root joints, and per level of the tree below them its joints and their parents (parents come
    first in ``parents``, so each level needs only the ones before it); cached per skeleton shape."""
    got = _LEVELS.get(parents)
    if got is None:
        depth = [0] * len(parents)
        for j, p in enumerate(parents):
            depth[j] = 0 if p < 0 else depth[p] + 1
        roots = np.array([j for j, p in enumerate(parents) if p < 0], np.int64)
        levels = []
        for d in range(1, max(depth, default=0) + 1):
            js = np.array([j for j in range(len(parents)) if depth[j] == d], np.int64)
            levels.append((js, np.array([parents[j] for j in js], np.int64)))
        got = _LEVELS.setdefault(tuple(parents), (roots, levels))
    return got


def end_site_positions(skeleton: Skeleton, positions: np.ndarray, global_rot: np.ndarray) -> np.ndarray:
    """(frames, end_sites, 3) world positions of the End Sites."""
    if not skeleton.end_sites:
        return np.zeros((positions.shape[0], 0, 3))
    out = []
    for j, off in skeleton.end_sites:
        out.append(positions[:, j] + R.rotate(global_rot[:, j], np.broadcast_to(np.asarray(off, float), positions[:, j].shape)))
    return np.stack(out, axis=1)


def resample(motion: Motion, fps: float) -> Motion:
    """The same motion at another frame rate (linear root, slerped rotations)."""
    if abs(motion.fps - fps) < 1e-9:
        return motion
    n = motion.frame_count
    if n == 0:
        return Motion(motion.skeleton, fps, motion.root_positions, motion.rotations, motion.name, dict(motion.meta))
    duration = (n - 1) / motion.fps
    m = int(np.floor(duration * fps + 1e-9)) + 1
    t = np.arange(m) * (motion.fps / fps)
    i0 = np.clip(np.floor(t).astype(int), 0, n - 1)
    i1 = np.clip(i0 + 1, 0, n - 1)
    a = t - i0
    root = motion.root_positions[i0] * (1 - a)[:, None] + motion.root_positions[i1] * a[:, None]
    rot = R.slerp(motion.rotations[i0], motion.rotations[i1], np.broadcast_to(a[:, None], (m, motion.skeleton.joint_count)))
    return Motion(motion.skeleton, fps, root, rot, motion.name, dict(motion.meta))


def floor_to_world(p: np.ndarray, height: float | np.ndarray = 0.0) -> np.ndarray:
    """Story floor points (..., 2) to world points (..., 3): (x, y) -> (x, h, -y)."""
    p = np.asarray(p, dtype=float)
    h = np.broadcast_to(np.asarray(height, dtype=float), p.shape[:-1])
    return np.stack([p[..., 0], h, -p[..., 1]], axis=-1)


def world_to_floor(v: np.ndarray) -> np.ndarray:
    """World points (..., 3) to story floor points (..., 2)."""
    v = np.asarray(v, dtype=float)
    return np.stack([v[..., 0], -v[..., 2]], axis=-1)


def floor_heading_to_yaw(theta: np.ndarray) -> np.ndarray:
    """Floor heading (rad, CCW from +x) to the yaw about +Y that turns +Z onto it."""
    return np.asarray(theta) + np.pi / 2
