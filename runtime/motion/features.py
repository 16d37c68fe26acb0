"""What the classifier measures of one segment: trajectories of the key joints in its action frame.

``measure(sig, start, end)`` expresses the segment's joints in the action
frame of its first frame (u forward, v left, h up; ``library`` module
docstring) and reduces the trajectories of the joints that move (hands,
feet, head, root) to a few numbers a person would name: how far a fist
reaches and how fast, from where to where; how high a foot lifts; how far
the head drops, leans back or slips aside; how far and which way the body
travels and turns; whether it ends lying down.  Lengths are divided by the
body's size (``Signals.size``), so the thresholds in ``classify`` hold for a
child as for an adult.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .signals import LYING_FRACTION, THRESHOLDS, Signals

__all__ = ["Hand", "SegmentFeatures", "measure", "to_action_frame"]


def to_action_frame(points: np.ndarray, origin: np.ndarray, theta0: float, floor: float) -> np.ndarray:
    """World points (..., 3) to (u, v, h) in the action frame at floor point ``origin`` and heading ``theta0``."""
    fx = points[..., 0] - origin[0]
    fy = -points[..., 2] - origin[1]
    c, s = np.cos(theta0), np.sin(theta0)
    return np.stack([c * fx + s * fy, -s * fx + c * fy, points[..., 1] - floor], axis=-1)


@dataclass(frozen=True)
class Hand:
    """One striking end (a fist, a foot, the blade tip) over a segment, in the action frame."""

    side: str
    """``left``, ``right`` or ``sword``."""
    extension: float
    """Largest distance of the tip from its anchor (shoulder, hip or grip) as a fraction of full length."""
    reach: float
    """Largest forward travel (u) of the tip from where it started, metres / size."""
    speed: float
    """Peak speed of the tip, m/s / size."""
    peak: int
    """Frame (within the segment) of the largest extension."""
    height: float
    """Height of the tip at ``peak`` over the standing shoulder height (1 = shoulder level)."""
    rise: float
    """Height gained by the tip from its lowest point before ``peak`` to ``peak``, metres / size."""
    sweep: float
    """Sideways travel of the tip (v) from its start to ``peak``, metres / size (signed, left > 0)."""
    across: float
    """Largest sideways travel of the tip across the body's centre line, metres / size."""
    drop: float
    """How far the tip sinks: start height minus lowest height, metres / size."""
    fall: float
    """Height lost by the tip from its highest point before ``peak`` to ``peak``, metres / size."""
    lift: float
    """Largest height gained by the tip from any earlier low point, metres / size."""
    up_speed: float
    """Peak upward speed of the tip, m/s / size."""
    excursion: float
    """Farthest the tip gets from where it started, relative to the chest, metres / size."""
    away: float
    """How far from where it started the tip ends, relative to the chest, metres / size."""
    path: float
    """Length of the tip's path, metres / size."""


@dataclass(frozen=True)
class SegmentFeatures:
    start: int
    end: int
    duration: float
    """Seconds."""
    displacement: tuple[float, float]
    """(u, v) of the root at the last frame, metres / size."""
    path: float
    """Length of the root's floor path, metres / size."""
    turn: float
    """Heading change, rad (counter-clockwise positive)."""
    height_start: float
    """Root height at the first frame over the standing root height."""
    height_end: float
    height_min: float
    head_drop: float
    """Head top: start height minus lowest height, metres / size."""
    head_back: float
    """Largest backward travel of the head relative to the root's floor point, metres / size."""
    head_forward: float
    head_side: float
    """Largest sideways travel of the head relative to the root, metres / size (absolute)."""
    head_side_signed: float
    """The same, signed (left > 0)."""
    head_snap: float
    """Peak acceleration of the head relative to the chest in the first 0.25 s, m/s^2 / size."""
    hands: tuple[Hand, Hand]
    """Left and right fists."""
    feet: tuple[Hand, Hand]
    """Left and right feet (their toes), anchored at the hips."""
    blade: Hand | None
    """The sword's tip, when the skeleton has a sword."""
    foot_lift: tuple[float, float]
    """Highest lift of each foot's lowest point above the floor, metres / size."""
    lifts: int
    """How many times a foot leaves the floor."""
    flight: int
    """Frames with neither foot down while standing (a hop, a run's flight)."""
    lead: str
    """The foot in front at the first frame: ``left`` or ``right``."""
    hands_low: float
    """How far both fists sink together (the smaller of their drops), metres / size."""
    hands_high: float
    """The lower of both fists' highest points over the standing shoulder height."""
    hands_out: float
    """Largest sideways distance of a fist from the body's centre line, metres / size."""
    hands_close: float
    """Largest forward distance of both fists together (the smaller of their reaches from the chest), metres / size."""
    hands_forward: float
    """Largest forward distance from the chest that both fists hold at the same moment, both at chest
    height or above, in the middle 60 % of the segment (a grab), metres / size."""
    trunk_pitch: float
    """Largest forward bend of the trunk (neck over pelvis), rad; negative bends back."""
    trunk_back: float
    """Largest backward bend of the trunk, rad."""
    trunk_roll: float
    """Largest sideways lean of the trunk, rad."""
    trunk_sway: float
    """Largest sideways lean of the trunk away from the even change between its first and last lean
    (leaning out and back, not standing a little differently at the end), rad."""
    speed_mean: float
    """Mean floor speed of the root, m/s / size."""
    speed_max: float
    """Peak floor speed of the root, m/s / size (smoothed over 0.1 s)."""
    speed_start: float
    """Mean floor speed of the root over the first 15 % of the segment, m/s / size."""
    speed_end: float
    """... and over the last 15 %."""
    still: float
    """Peak mean joint speed over the segment, m/s / size."""
    foot_travel: float = 0.0
    """The farther of the two feet's floor travel from the first frame to the last, metres / size (a step
    sets a foot down somewhere else, however little the root follows it)."""
    trunk_back_sway: float = 0.0
    """Largest backward bend of the trunk away from the even change between its first and last pitch
    (leaning back and up again, not straightening from a bow), rad."""


def _tip_track(tips: np.ndarray, anchor: np.ndarray, length: float, chest_h: float, fps: float,
               side: str, size: float, chest: np.ndarray) -> Hand:
    d = np.linalg.norm(tips - anchor, axis=-1)
    ext = d / max(length, 1e-6)
    k = int(np.argmax(ext))
    vel = np.gradient(tips, axis=0) * fps if len(tips) >= 3 else np.zeros_like(tips)
    sp = np.linalg.norm(vel, axis=-1)
    pre = tips[:k + 1]
    return Hand(
        side=side,
        extension=float(ext.max()),
        reach=float((tips[:, 0] - tips[0, 0]).max() / size),
        speed=float(sp.max() / size),
        peak=k,
        height=float(tips[k, 2] / chest_h),
        rise=float((tips[k, 2] - pre[:, 2].min()) / size),
        sweep=float((tips[k, 1] - tips[0, 1]) / size),
        across=float(np.abs((tips[:, 1] - chest[:, 1]) - (tips[0, 1] - chest[0, 1])).max() / size),
        drop=float((tips[0, 2] - tips[:, 2].min()) / size),
        fall=float((pre[:, 2].max() - tips[k, 2]) / size),
        lift=float((tips[:, 2] - np.minimum.accumulate(tips[:, 2])).max() / size),
        up_speed=float(vel[:, 2].max() / size),
        excursion=float(np.linalg.norm((tips - chest) - (tips[0] - chest[0]), axis=-1).max() / size),
        away=float(np.linalg.norm((tips[-1] - chest[-1]) - (tips[0] - chest[0])) / size),
        path=float(np.linalg.norm(np.diff(tips, axis=0), axis=-1).sum() / size),
    )


def _forward_of(points: np.ndarray, ref: np.ndarray, heading: np.ndarray) -> np.ndarray:
    """How far ``points`` are in front of ``ref`` along the body's current heading (per frame)."""
    d = points[:, :2] - ref[:, :2]
    return d[:, 0] * np.cos(heading) + d[:, 1] * np.sin(heading)


def _reach_out(left: np.ndarray, right: np.ndarray, neck: np.ndarray, heading: np.ndarray, chest_h: float) -> float:
    n = len(left)
    mid = slice(int(0.2 * n), max(int(0.8 * n) + 1, int(0.2 * n) + 1))
    both = np.minimum(_forward_of(left, neck, heading), _forward_of(right, neck, heading))
    high = np.minimum(left[:, 2], right[:, 2]) >= REACH_HEIGHT * chest_h
    vals = np.where(high, both, -1.0)[mid]
    return float(vals.max()) if vals.size else -1.0


REACH_HEIGHT = 0.83
"""A grab holds both fists at this fraction of the standing shoulder height or above."""


def measure(sig: Signals, start: int, end: int) -> SegmentFeatures:
    """The features of frames ``start .. end`` (end exclusive; the frame ``end`` is included as the
    last pose when the session has it)."""
    last = min(end, sig.frames - 1)
    sl = slice(start, last + 1)
    size = sig.size
    fps = sig.fps
    heading = sig.heading(start, last)
    theta0 = float(heading[0])
    pos = sig.positions[sl]
    origin = np.array([pos[0, 0, 0], -pos[0, 0, 2]])
    P = to_action_frame(pos, origin, theta0, sig.floor)
    caps = to_action_frame(sig.capsules[sl], origin, theta0, sig.floor)
    names = [p.name for p in sig.parts]

    def cap(name: str, end_: int) -> np.ndarray:
        return caps[:, names.index(name), end_]

    root = P[:, 0]
    n = len(P)
    stand = max(sig.stand_height, 1e-6)
    head = cap("head", 1)
    neck = cap("upper_torso", 1)
    pelvis = cap("lower_torso", 0)
    rel = head[:, :2] - root[:, :2]
    head_v = head - neck
    acc = np.gradient(np.gradient(head_v, axis=0), axis=0) * fps * fps if n >= 3 else np.zeros_like(head_v)
    early = max(2, min(n, int(0.25 * fps)))
    shoulders = {s: cap(f"{s}_upper_arm", 0) for s in ("left", "right")}
    sh_h = float(np.mean([shoulders[s][0, 2] for s in shoulders]))
    chest_h = max(sh_h, 1e-6)
    sk = sig.motion.skeleton

    def arm_length(side: str) -> float:
        ua, la, hd = (sig.parts[names.index(f"{side}_{p}")] for p in ("upper_arm", "lower_arm", "hand"))
        off = np.asarray(sk.offsets)
        return float(np.linalg.norm(off[la.joint_a]) + np.linalg.norm(off[hd.joint_a]) +
                     (np.linalg.norm(hd.tip) if hd.tip is not None else np.linalg.norm(off[hd.joint_b])))

    hands = tuple(_tip_track(cap(f"{s}_hand", 1), shoulders[s], arm_length(s), chest_h, fps, s, size, neck)
                  for s in ("left", "right"))
    hips = {s: cap(f"{s}_thigh", 0) for s in ("left", "right")}
    leg = {s: float(np.linalg.norm(cap(f"{s}_thigh", 0)[0] - cap(f"{s}_thigh", 1)[0]) +
                    np.linalg.norm(cap(f"{s}_shin", 0)[0] - cap(f"{s}_shin", 1)[0]) +
                    np.linalg.norm(cap(f"{s}_foot", 0)[0] - cap(f"{s}_foot", 1)[0])) for s in hips}
    feet = tuple(_tip_track(cap(f"{s}_foot", 1), hips[s], leg[s], chest_h, fps, s, size, neck)
                 for s in ("left", "right"))
    blade = None
    if "sword" in names:
        grip = cap("sword", 0)
        length = float(np.linalg.norm(cap("sword", 1)[0] - grip[0]))
        blade = _tip_track(cap("sword", 1), shoulders["right"], length + arm_length("right"), chest_h, fps,
                           "sword", size, neck)

    fh = sig.foot_height[sl]
    planted = sig.planted[sl]
    lifted = ~planted
    lifts = 0
    for k in range(2):
        x = lifted[:, k].astype(np.int8)
        starts = np.flatnonzero(np.diff(np.r_[0, x]) == 1)
        stops = np.flatnonzero(np.diff(np.r_[x, 0]) == -1)
        lifts += int(np.sum((stops - starts + 1) >= 3))
    rh = sig.root_height[sl]
    up = rh > LYING_FRACTION * stand
    airborne = lifted[:, 0] & lifted[:, 1] & up
    if "file_fps" in sig.motion.meta and not sig.motion.meta.get("generated"):
        # a captured take: a foot rolling from heel to toe has neither end still for a frame or two of
        # every stride, though it is on the floor; flight is both feet off it (generated feet plant
        # exactly, and keep the rule as it was)
        airborne &= fh.min(axis=1) > THRESHOLDS.contact_height * sig.size
    flight = int(np.sum(airborne))
    feet0 = [cap(f"{s}_foot", 0)[0, 0] for s in ("left", "right")]
    trunk = neck - pelvis
    horiz = np.linalg.norm(trunk[:, :2], axis=-1)
    pitch = np.arctan2(trunk[:, 0], trunk[:, 2])
    roll = np.arctan2(trunk[:, 1], trunk[:, 2])
    floor_v = np.gradient(root[:, :2], axis=0) * fps if n >= 3 else np.zeros((n, 2))
    fsp = np.linalg.norm(floor_v, axis=-1)
    k6 = max(1, int(round(0.1 * fps)))
    fsp_s = np.convolve(fsp, np.ones(k6) / k6, mode="same") if n > k6 else fsp
    d = np.diff(root[:, :2], axis=0)
    chest_u = neck[:, 0]
    return SegmentFeatures(
        start=start, end=end, duration=(end - start) / fps,
        displacement=(float(root[-1, 0] / size), float(root[-1, 1] / size)),
        path=float(np.linalg.norm(d, axis=-1).sum() / size),
        turn=float(heading[-1] - heading[0]),
        height_start=float(rh[0] / stand), height_end=float(rh[-1] / stand), height_min=float(rh.min() / stand),
        head_drop=float((head[0, 2] - head[:, 2].min()) / size),
        head_back=float(-(rel[:, 0] - rel[0, 0]).min() / size),
        head_forward=float((rel[:, 0] - rel[0, 0]).max() / size),
        head_side=float(np.abs(rel[:, 1] - rel[0, 1]).max() / size),
        head_side_signed=float((rel[:, 1] - rel[0, 1])[int(np.argmax(np.abs(rel[:, 1] - rel[0, 1])))] / size),
        head_snap=float(np.linalg.norm(acc[:early], axis=-1).max() / size),
        hands=hands, feet=feet, blade=blade,  # type: ignore[arg-type]
        foot_lift=(float(fh[:, 0].max() / size), float(fh[:, 1].max() / size)),
        lifts=lifts, flight=flight,
        lead="left" if feet0[0] >= feet0[1] else "right",
        hands_low=float(min(h.drop for h in hands)),
        hands_high=float(min(cap(f"{s}_hand", 1)[:, 2].max() for s in ("left", "right")) / chest_h),
        hands_out=float(max(np.abs(cap(f"{s}_hand", 1)[:, 1] - neck[:, 1]).max() for s in ("left", "right")) / size),
        hands_close=float(min((cap(f"{s}_hand", 1)[:, 0] - chest_u).max() for s in ("left", "right")) / size),
        hands_forward=_reach_out(cap("left_hand", 1), cap("right_hand", 1), neck, heading - theta0, chest_h) / size,
        trunk_pitch=float((pitch - pitch[0]).max()),
        trunk_back=float(-(pitch - pitch[0]).min()),
        trunk_roll=float(np.abs(roll - roll[0]).max()) if horiz.size else 0.0,
        trunk_sway=float(np.abs(roll - np.linspace(roll[0], roll[-1], n)).max()) if n else 0.0,
        speed_mean=float(np.linalg.norm(d, axis=-1).sum() / size / max((n - 1) / fps, 1e-6)),
        speed_max=float(fsp_s.max() / size),
        speed_start=float(fsp[:max(3, int(0.15 * n))].mean() / size),
        speed_end=float(fsp[-max(3, int(0.15 * n)):].mean() / size),
        still=float(sig.speed[sl].max()),
        foot_travel=float(max(np.linalg.norm(cap(f"{s}_foot", 0)[-1, :2] - cap(f"{s}_foot", 0)[0, :2])
                              for s in ("left", "right")) / size),
        trunk_back_sway=float(-(pitch - np.linspace(pitch[0], pitch[-1], n)).min()) if n else 0.0,
    )
