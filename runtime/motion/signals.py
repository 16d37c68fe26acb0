"""What the analyzer measures of a session, per frame, and the thresholds it measures with.

``signals`` computes, once per session and vectorised over all frames, what
the analyzer (``runtime.motion.analyzer``) and the classifier
(``runtime.motion.classify``) look at: world joint positions and capsules,
which feet are planted (the foot's lowest point within ``contact_height`` of
the floor and its slower end slower than ``contact_speed``), the mean joint
speed and acceleration, the body's facing on the floor.  Lengths and speeds
scale with the body's size (``bodyparts.body_size``: hip height / 0.95 m).
All of the analyzer's thresholds, those of segmentation included, live in
``Thresholds``.  Where the face points comes from the rest pose when it
stands upright, else from the motion (``facing_calibration``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import rotations as R
from .bodyparts import body_size, map_body_parts, part_capsules
from .library import BodyPart
from .skeleton import Motion, fk

__all__ = ["LYING_FRACTION", "Signals", "THRESHOLDS", "Thresholds", "facing_calibration", "signals", "smooth"]


@dataclass(frozen=True)
class Thresholds:
    """The analyzer's segmentation constants (lengths in metres and speeds in m/s for a body of size 1)."""

    contact_height: float = 0.05
    """A foot is down when its lowest point is this close to the floor, metres."""
    contact_speed: float = 0.30
    """... and the slower of its two ends moves slower than this, m/s (a foot pivoting on its ball is down)."""
    smooth_frames: float = 0.0
    """Gaussian smoothing of positions before differentiating, standard deviation in frames at 60 fps
    (none: central differences already average two frames, and smoothing blurs the sharp start of a
    fast action into the pause before it)."""
    window: float = 0.10
    """A pause is the lowest mean joint speed within this many seconds either side."""
    rest_factor: float = 3.0
    """A pause is still when its speed is at most this times the session's floor of stillness."""
    floor_percentile: float = 2.0
    """The floor of stillness: this percentile of the mean joint speed over the session ..."""
    rest_min: float = 0.005
    """... and a pause at most this fast (m/s) is still whatever the floor (noise-free data, or a session
    with a long, stiller stretch, such as lying after a fall)."""
    prominence: float = 0.35
    """... and at most this fraction of the higher speed peak beside it."""
    accel_factor: float = 4.0
    """The merge rule: no cut where the mean squared acceleration exceeds this times its median over the
    frames where the body moves."""
    significant: float = 0.08
    """A cut needs a speed peak of at least this (m/s, mean over joints) on one side."""
    peak_window: float = 0.6
    """Seconds either side in which the peaks beside a pause are looked for."""
    min_length: float = 0.25
    """Seconds: no action is shorter."""
    max_length: float = 3.0
    """Seconds: a longer piece is split at its stillest frame."""
    cycle_speed: float = 0.6
    """Gait cycles (running vocabulary): a left touchdown starts one when the root moves at least this
    fast (m/s) ..."""
    cycle_window: float = 0.35
    """... all through this many seconds either side of it (locomotion, not a single step)."""
    cycle_edge: float = 0.8
    """Captured takes (``analyzer._gait_cycles``): a piece at a gait's start or end shorter than this
    fraction of the cycle beside it is half a stride and joins that cycle (ours: the Bandai Namco walks
    start 0.35 s before their first left touchdown and end 0.7-0.8 s after their last, of 1.1 s cycles)."""
    # --- captured takes only (a file's frame rate is known: ``analyzer.segment``); the generated
    # sessions rest exactly between actions and keep the rules above, byte for byte
    bursts: bool = False
    """Cut captured takes by bursts of motion (``analyzer._captured_segment``) rather than at pauses.  Off
    by default: on the Bandai Namco boxing takes it scores 0.97 / 0.97 (boundary precision / recall; 0.81 /
    0.87 before session 5) where the pause rule scores 0.32 / 0.37, and the motion graph now keeps its walk cycles, but two fighters of
    the library land fewer blows with it (2 on seven seeds of the duel, the pause rule's 12: it leaves
    them few short steps to close in with; docs/motion-library.md)."""
    burst_speed: float = 0.55
    """m/s (body size 1): a captured performer is acting while the mean joint speed is above this
    (ours: the Bandai Namco guard bounces stay under 0.5 m/s, its steps, blows and walks go over 0.6)."""
    settle: float = 0.5
    """... and settles at the first local minimum of the speed after it below this fraction of
    ``burst_speed`` (ours: a kick's leg comes down in two stages, and its first minimum is not the end;
    the onset needs no such level: a jab starts at the bottom of the guard's last bounce, at any height)."""
    guard_length: float = 0.47
    """... and a pause between two bursts is a guard of its own when it lasts this many seconds, else one
    cut at its stillest frame (ours: the Bandai Namco guards last 0.5 s (the sword's, after its first step
    back) to 0.7 s (between jabs); a sword settling after the cut before the step back, 0.33 s, and a kick's
    leg down before the step after it, 0.43 s, are breaths between two moves.  Session 5 moved it from 0.5,
    the shortest guard itself, to between the classes: at 50 fps that guard read as a breath)."""
    overhead: float = 0.2
    """... and a burst does not start where a hand is this far (metres, body size 1) above the head joint:
    the arms are winding up (a sword raised overhead stops dead before the cut), and the onset is before
    the hump that raised them (ours: the Bandai Namco gloves in guard reach 5 cm above it at most, the
    slash take's hands 32-37 cm at the stop)."""
    dip: float = 0.55
    """... and an action ends inside a burst at a double-support speed dip at most this fraction of the
    lower of the peaks beside it (ours: a jab's fist coming back before the step back, 0.4 of 0.8 m/s)."""


THRESHOLDS = Thresholds()

UPRIGHT_ANGLE = np.radians(30.0)
"""A rest pose stands upright when its trunk leans less than this from +Y and its hips and shoulders
tilt less (ours: T- and A-poses lean a few degrees at most)."""
TRAVEL_SPEED = 0.5
"""m/s for a body of size 1: the root travels at a walk or faster (``facing_calibration``) ..."""
TRAVEL_ANGLE = np.radians(30.0)
"""... within this of the trunk's forward (walking forward, not sideways or back) ..."""
TRAVEL_SMOOTH = 0.1
"""... its floor velocity smoothed with a Gaussian of this many seconds (a stride's sway averaged out) ..."""
TRAVEL_SECONDS = 0.5
"""... for this many seconds of the takes at least; else the trunk's forward stands in."""

LYING_FRACTION = 0.5
"""The body is down on the floor (lying, sitting) when its root is lower than this fraction of its
standing height; it is then supported as in double support."""


# --------------------------------------------------------------------------- per-frame signals


def smooth(x: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian smoothing along axis 0 (edges held), ``sigma`` in frames."""
    if sigma <= 0 or len(x) < 2:
        return np.asarray(x, dtype=float)
    r = max(1, int(np.ceil(3 * sigma)))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    k /= k.sum()
    flat = np.asarray(x, dtype=float).reshape(len(x), -1)
    pad = np.concatenate([np.repeat(flat[:1], r, 0), flat, np.repeat(flat[-1:], r, 0)])
    # a cumulative trick would lose precision; a strided dot is exact and fast enough
    windows = np.lib.stride_tricks.sliding_window_view(pad, 2 * r + 1, axis=0)  # (F, D, 2r+1)
    return (windows @ k).reshape(np.shape(x))


def _wrap(a: np.ndarray) -> np.ndarray:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _floor_heading(vec: np.ndarray) -> np.ndarray:
    """Floor heading (CCW from +x, story axes) of world vectors (..., 3)."""
    return np.arctan2(-vec[..., 2], vec[..., 0])


@dataclass(eq=False)
class Signals:
    """What the analyzer measures of a session, per frame (frames at the motion's rate)."""

    motion: Motion
    parts: tuple[BodyPart, ...]
    size: float
    """Body size: standing hip height / 0.95 m."""
    positions: np.ndarray
    """(F, J, 3) world joint positions."""
    rotations: np.ndarray
    """(F, J, 4) global joint rotations."""
    capsules: np.ndarray
    """(F, P, 2, 3) world capsule end points."""
    floor: float
    """Height of the floor in the world (the feet's usual lowest point), metres."""
    stand_height: float
    """The root's usual height above the floor when standing on both feet, metres."""
    speed: np.ndarray
    """(F,) root-mean-square joint speed, m/s, divided by ``size``."""
    accel: np.ndarray
    """(F,) root-mean-square joint acceleration, m/s^2, divided by ``size``."""
    planted: np.ndarray
    """(F, 2) bool: left and right foot down."""
    foot_height: np.ndarray
    """(F, 2) lowest point of each foot above the floor, metres."""
    trunk_heading: np.ndarray
    """(F,) floor heading of the trunk (hips and shoulders, left-right axes), unwrapped, rad."""
    head_heading: np.ndarray
    """(F,) floor heading the head faces, unwrapped to follow the trunk, rad."""
    start: int = 0
    """First frame worth analysing (1 when the file's first frame is a rest pose)."""
    meta: dict = field(default_factory=dict)

    @property
    def fps(self) -> float:
        return self.motion.fps

    @property
    def frames(self) -> int:
        return len(self.speed)

    @property
    def double_support(self) -> np.ndarray:
        """(F,) bool: both feet planted, or the body down on the floor (lying, sitting)."""
        down = self.root_height < LYING_FRACTION * self.stand_height
        return (self.planted[:, 0] & self.planted[:, 1]) | down

    @property
    def root_height(self) -> np.ndarray:
        """(F,) height of the root above the floor, metres."""
        return self.positions[:, 0, 1] - self.floor

    def part(self, name: str) -> int:
        return [p.name for p in self.parts].index(name)

    def heading(self, start: int, end: int) -> np.ndarray:
        """The body's facing over frames ``start..end`` (inclusive): the trunk's heading turned so that it
        equals the head's facing at both ends (a bladed stance faces where the head looks), rad."""
        end = min(end, self.frames - 1)
        trunk = self.trunk_heading[start:end + 1]
        off0 = _wrap(self.head_heading[start] - self.trunk_heading[start])
        off1 = _wrap(self.head_heading[end] - self.trunk_heading[end])
        w = np.linspace(0.0, 1.0, len(trunk))
        return trunk + (1 - w) * off0 + w * off1


def signals(motion: Motion, parts: tuple[BodyPart, ...] | None = None, *,
            thresholds: Thresholds = THRESHOLDS, head_forward: np.ndarray | None = None) -> Signals:
    """Measure a session (see ``Signals``); ``parts`` default to ``map_body_parts``.

    ``head_forward`` is where the face points in the head joint's own frame (``facing_calibration``
    of all the takes of a library); by default the rest pose's forward when the rest pose stands
    upright, else measured on this session's motion.
    """
    sk = motion.skeleton
    if parts is None:
        parts = map_body_parts(sk)
    names = [p.name for p in parts]
    sword = names.index("sword") if "sword" in names else None
    size = body_size(sk, (parts[sword].joint_a,) if sword is not None else ())
    pos, glob = fk(sk, motion.root_positions, motion.rotations)
    caps = part_capsules(sk, parts, pos, glob)
    fps = motion.fps
    sig = thresholds.smooth_frames * fps / 60.0
    F = len(pos)
    start = 1 if motion.meta.get("rest_pose_first_frame") and F > 2 else 0
    ps = smooth(pos, sig)
    if start:  # the file's rest pose is no part of the motion: hold the first real frame in its place
        ps[0] = ps[1]
    if F >= 3:
        vel = np.gradient(ps, axis=0) * fps
        acc = np.gradient(vel, axis=0) * fps
    else:
        vel = np.zeros_like(ps)
        acc = np.zeros_like(ps)
    speed = np.sqrt((vel ** 2).sum(-1).mean(-1)) / size
    accel = np.sqrt((acc ** 2).sum(-1).mean(-1)) / size

    # feet: the lowest point and the slower end of each foot's capsule
    heights = []
    slow = []
    for side in ("left", "right"):
        f = caps[:, names.index(f"{side}_foot")]  # (F, 2, 3)
        heights.append(f[..., 1].min(-1))
        fs = smooth(f, sig)
        if start:
            fs[0] = fs[1]
        fv = np.linalg.norm(np.gradient(fs, axis=0) * fps, axis=-1) if F >= 3 else np.zeros((F, 2))
        slow.append(fv.min(-1))
    low = np.minimum(heights[0], heights[1])
    floor = float(np.percentile(low, 10)) if F else 0.0
    foot_height = np.stack(heights, 1) - floor
    planted = (foot_height < thresholds.contact_height * size) & (np.stack(slow, 1) < thresholds.contact_speed * size)
    root_h = pos[:, 0, 1] - floor
    ds = planted[:, 0] & planted[:, 1]
    stand = float(np.median(root_h[ds])) if ds.sum() >= 5 else float(np.percentile(root_h, 75)) if F else 0.0

    # facing: hips' and shoulders' left-right axes, and the head's forward direction
    left_hip, right_hip = parts[names.index("left_thigh")].joint_a, parts[names.index("right_thigh")].joint_a
    left_sh, right_sh = parts[names.index("left_upper_arm")].joint_a, parts[names.index("right_upper_arm")].joint_a
    lr = _unit(pos[:, left_hip] - pos[:, right_hip]) + _unit(pos[:, left_sh] - pos[:, right_sh])
    up = np.array([0.0, 1.0, 0.0])
    fwd = np.cross(lr, up)
    trunk = np.unwrap(_floor_heading(fwd)) if F else np.zeros(0)
    head_joint = parts[names.index("head")].joint_a
    if head_forward is not None:
        rest_fwd = np.asarray(head_forward, dtype=float)
    elif _rest_upright(sk, left_hip, right_hip, left_sh, right_sh):
        rest_fwd = _rest_forward(sk, left_hip, right_hip, left_sh, right_sh)
    else:
        rest_fwd = _head_forward_of([(pos, glob, fwd)], head_joint, fps, size)
    hf = R.rotate(glob[:, head_joint], np.broadcast_to(rest_fwd, (F, 3)))
    head = _floor_heading(hf)
    head = trunk + _wrap(head - trunk) if F else head
    head = smooth(head, 6.0 * fps / 60.0)
    return Signals(motion, tuple(parts), size, pos, glob, caps, floor, stand, speed, accel, planted,
                   foot_height, trunk, head, start)


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n < 1e-9, 1.0, n)


def _rest_forward(sk, lh: int, rh: int, ls: int, rs: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The rest pose's forward direction (its left-right axis crossed with up), world axes."""
    pos, _ = fk(sk, np.zeros((1, 3)), R.identity((1, sk.joint_count)))
    lr = _unit(pos[0, lh] - pos[0, rh]) + _unit(pos[0, ls] - pos[0, rs])
    f = np.cross(lr, np.array([0.0, 1.0, 0.0]))
    n = np.linalg.norm(f)
    return f / n if n > 1e-9 else np.array([0.0, 0.0, 1.0])


def _rest_upright(sk, lh: int, rh: int, ls: int, rs: int) -> bool:  # type: ignore[no-untyped-def]
    """Whether the rest pose stands up along +Y: hips to shoulders within ``UPRIGHT_ANGLE`` of +Y and
    the left-right axis level within it (a T-pose or an A-pose; Bandai Namco's rest pose lays every
    bone along X, so its joints' frames say nothing of where the face points)."""
    pos, _ = fk(sk, np.zeros((1, 3)), R.identity((1, sk.joint_count)))
    p = pos[0]
    up = 0.5 * (p[ls] + p[rs]) - 0.5 * (p[lh] + p[rh])
    lr = _unit(p[lh] - p[rh]) + _unit(p[ls] - p[rs])
    cos = float(np.cos(UPRIGHT_ANGLE))
    nu, nl = float(np.linalg.norm(up)), float(np.linalg.norm(lr))
    return nu > 1e-9 and nl > 1e-9 and up[1] / nu >= cos and abs(lr[1]) / nl <= float(np.sin(UPRIGHT_ANGLE))


def facing_calibration(motions: "list[Motion] | tuple[Motion, ...]", parts: tuple[BodyPart, ...]) -> np.ndarray | None:
    """Where the face points in the head joint's frame, measured on all the takes of one performer, or
    None when the rest pose stands upright (its forward is then the rest pose's, as for the built-in
    and CMU skeletons).

    The rule: while the body walks or runs forward (the root's floor speed, smoothed over
    ``TRAVEL_SMOOTH`` s, at least ``TRAVEL_SPEED`` m/s for a body of size 1, within ``TRAVEL_ANGLE`` of
    the trunk's forward), the face looks where it goes; the mean of the direction of travel in the
    head's frame over those frames of every take is the face's forward.  Takes with no such travel
    give the trunk's forward (hips' and shoulders' left-right axis crossed with up) instead.
    """
    if not motions:
        return None
    sk = motions[0].skeleton
    names = [p.name for p in parts]
    left_hip, right_hip = parts[names.index("left_thigh")].joint_a, parts[names.index("right_thigh")].joint_a
    left_sh, right_sh = parts[names.index("left_upper_arm")].joint_a, parts[names.index("right_upper_arm")].joint_a
    if _rest_upright(sk, left_hip, right_hip, left_sh, right_sh):
        return None
    size = body_size(sk)
    takes = []
    for m in motions:
        pos, glob = fk(m.skeleton, m.root_positions, m.rotations)
        lr = _unit(pos[:, left_hip] - pos[:, right_hip]) + _unit(pos[:, left_sh] - pos[:, right_sh])
        takes.append((pos, glob, np.cross(lr, np.array([0.0, 1.0, 0.0]))))
    return _head_forward_of(takes, parts[names.index("head")].joint_a, motions[0].fps, size)


def _head_forward_of(takes: list[tuple[np.ndarray, np.ndarray, np.ndarray]], head: int, fps: float,
                     size: float) -> np.ndarray:
    """``facing_calibration``'s rule over (positions, global rotations, trunk forward) of each take."""
    travel: list[np.ndarray] = []
    trunk: list[np.ndarray] = []
    for pos, glob, fwd in takes:
        F = len(pos)
        if F == 0:
            continue
        f = _unit(fwd * np.array([1.0, 0.0, 1.0]))
        trunk.append(R.rotate(R.conjugate(glob[:, head]), f))
        if F < 3:
            continue
        v = np.gradient(pos[:, 0], axis=0) * fps
        v[:, 1] = 0.0
        v = smooth(v, TRAVEL_SMOOTH * fps)
        speed = np.linalg.norm(v, axis=-1)
        d = _unit(v)
        ok = (speed >= TRAVEL_SPEED * size) & (np.sum(d * f, axis=-1) >= np.cos(TRAVEL_ANGLE))
        if ok.any():
            travel.append(R.rotate(R.conjugate(glob[ok, head]), d[ok]))
    for pool, least in ((travel, TRAVEL_SECONDS * fps), (trunk, 1)):
        if pool and sum(len(x) for x in pool) >= least:
            mean = np.concatenate(pool).mean(axis=0)
            n = float(np.linalg.norm(mean))
            if n > 1e-6:
                return mean / n
    return np.array([0.0, 0.0, 1.0])
