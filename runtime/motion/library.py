"""A compiled motion library: the actions of one performer and the action-level motion graph.

This is the contract between the motion layer and the planner.  A library
holds its actions' metadata (``ActionInfo``) and, pooled over all actions,
per-frame arrays ready for batched transforms, all expressed in the *action
frame* of each action's first frame:

    u: forward along the floor (the body's heading at the action's start),
    v: to the body's left along the floor,
    h: height above the floor,

with the origin at the root's floor projection at the first frame.  The
planner places an action at floor position p and heading theta by
``floor = p + rot(theta) @ (u, v)`` and ``height = h``.

Frames are at the library's frame rate (60 fps).  Action ``a`` owns pooled
rows ``offsets[a] : offsets[a + 1]``; its first row is its first frame, its
last row its last frame (the start pose of whatever follows).

The data model only: building a library is ``runtime.motion.build``, its file
format ``runtime.motion.store``, and loading, saving and importing go through
the front door, ``runtime.motion.libraries``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .skeleton import Skeleton
from .vocabulary import ATTACK_RANGE, DEFENCE_RANGE


@dataclass(frozen=True)
class BodyPart:
    name: str
    joint_a: int
    """Skeleton joint at one end of the capsule."""
    joint_b: int
    """Skeleton joint at the other end; equal to ``joint_a`` for a sphere."""
    radius: float
    """Metres."""
    tip: tuple[float, float, float] | None = None
    """When set, the far end is this offset in ``joint_a``'s frame instead of ``joint_b``
    (hands, feet, the head, the sword's blade)."""


@dataclass(frozen=True)
class AttackInfo:
    striking_part: str
    """The body part that lands the blow (``right_hand``, ``left_foot``, ``sword``)."""
    targets: tuple[str, ...]
    """Target positions it aims at: a subset of ``vocabulary.POSITIONS``."""
    directions: tuple[str, ...]
    """Directions it comes from: a subset of ``vocabulary.DIRECTIONS``."""
    active: tuple[int, int]
    """Frames [first, last) of the action during which the striking part can land a blow."""
    impact_speed: float
    """Speed of the striking part (m/s) at its fastest within the active frames."""
    reach: float
    """Farthest forward reach (u) of the striking part's tip during the active frames, metres."""


@dataclass(frozen=True)
class DefenceInfo:
    positions: tuple[str, ...]
    """Target positions it covers."""
    directions: tuple[str, ...]
    """Directions it defends from."""


@dataclass(frozen=True)
class ActionInfo:
    index: int
    name: str
    """Unique within the library, e.g. ``jab_left_017``."""
    tags: tuple[str, ...]
    """Base tag first (``jab``), then category and modifiers (see ``runtime.motion.vocabulary``)."""
    category: str
    """``attack``, ``defence``, ``transition`` or ``reaction``."""
    start_node: int
    end_node: int
    frames: int
    """Number of frames, >= 2."""
    displacement: tuple[float, float]
    """(u, v) of the root's floor projection at the last frame, metres."""
    turn: float
    """Heading change from first to last frame, radians (counter-clockwise positive)."""
    source: str = ""
    """The session and frame range it was cut from, for reports."""
    attack: AttackInfo | None = None
    defence: DefenceInfo | None = None

    @property
    def base(self) -> str:
        return self.tags[0]


@dataclass(eq=False)
class MotionLibrary:
    name: str
    fps: float
    skeleton: Skeleton
    parts: tuple[BodyPart, ...]
    actions: tuple[ActionInfo, ...]
    # pooled per-frame arrays (rows = frames of all actions, concatenated)
    offsets: np.ndarray
    """(actions + 1,) int64 row offsets."""
    root: np.ndarray
    """(rows, 3) float32: root floor (u, v) and heading (rad) relative to the action's first frame."""
    capsules: np.ndarray
    """(rows, parts, 2, 3) float32: capsule end points in the action frame (u, v, h)."""
    joints: np.ndarray
    """(rows, joints, 3) float32: joint positions in the action frame (u, v, h)."""
    rotations: np.ndarray
    """(rows, joints, 4) float32: local joint rotations (w, x, y, z) in BVH axes (+Y up).

    Joint 0's rotation is re-expressed against the action's start heading: the
    stored ``r'`` is ``yaw(-theta0) * r`` where ``theta0`` is the floor heading
    of the body at the first frame.  Placed at floor heading ``theta``, the
    world root rotation is ``yaw(theta) * r'`` and the world root position is
    ``floor_to_world(p + rot(theta) @ root[:, :2], root_height)``."""
    root_height: np.ndarray
    """(rows,) float32: height of the root joint above the floor."""
    table: dict[tuple[int, int], float] = field(default_factory=dict)
    """Automatic action combination table: (defence action, attack action) -> S."""
    graph: object = None
    """``networkx.MultiDiGraph``: nodes are pose groups, edges are actions (key = action index)."""
    top_speed: float = 0.0
    """Fastest root speed over any locomotion action, m/s."""
    attack_range: float = ATTACK_RANGE
    """No attack when the opponent is farther, metres (pruning rule 3; a sword library widens it)."""
    defence_range: float = DEFENCE_RANGE
    """No defence when the opponent is farther, metres (pruning rule 3)."""
    meta: dict = field(default_factory=dict)

    @property
    def part_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parts)

    def rows(self, action: int) -> slice:
        return slice(int(self.offsets[action]), int(self.offsets[action + 1]))

    def out_actions(self, node: int) -> list[int]:
        """Indices of the actions that start at a graph node, ascending."""
        return sorted(a.index for a in self.actions if a.start_node == node)

    def from_libraries(self, names: Sequence[str]) -> np.ndarray:
        """(actions,) bool: the actions of a mixed library (``running+boxing``) that come from one of the
        libraries ``names`` (a story's ``fights with the boxing motions``); borrowed ones, which come
        from none, count as every library's.  Every action for an empty ``names`` or a library not mixed."""
        combined = self.meta.get("combined")
        owner = self.meta.get("action_library")
        if not names or not combined or owner is None:
            return np.ones(len(self.actions), bool)
        wanted = [k for k, n in enumerate(combined) if n in names]
        owner = np.asarray(owner, np.int64)
        return np.isin(owner, wanted) | (owner < 0)
