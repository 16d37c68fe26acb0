"""Shadow boxing: punches, a kick, defences, and the take's programme.

Each attack starts and ends in the guard held, with the reversal at full
extension sharp (the fist decelerates hard and comes straight back) and the
body behind it: the chest turns into a rear-hand punch, the rear heel lifts
and pivots, the knees bend for body shots and uppercuts.  The fist flies
along a straight line (jab, straight, body shot) or an arc (hook, uppercut) to
a point at the opponent's head or body height about an arm's length in
front.  Orthodox stance leads with the left, southpaw with the right; the
lead hand jabs, the rear hand throws straights.

Each action's choreography is a frozen dataclass of its knobs (ours, tuned by
eye), passed in with a default, in the units of ``reactions``: seconds at tempo
1, metres in the body frame, radians in ``poses.Pose``'s channels; ``s`` is 1
for the left hand or side, -1 for the right; a pair ``(lo, hi)`` is the range of
a uniform draw, a pair documented as (lead, rear) or (head, body) is picked by
the hand or the target.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import footwork as fw
from . import guardwalk as gw
from . import reactions as rx
from .performer import Performer, body_to_world
from .poses import BOXING_GUARDS, Pose, Vec, mirror_x, posed, shoulder_in_body
from .skeleton import ARM

HEAD = (0.0, 1.50, 0.95)
"""Where the opponent's chin is, in the body frame (an aim point)."""
BODY = (0.0, 1.10, 0.85)
"""Where the opponent's solar plexus is, in the body frame (an aim point)."""

POLE_DOWN = 0.2
"""An elbow pole pointing out to the side (``_pole_out``) also points this much down at full height ..."""
POLE_BACK = 0.2
"""... and this much back."""
PIVOT_START = 0.02
"""A pivoting foot starts turning this long after the action begins ..."""
PIVOT_AT = (0.45, 0.55)
"""... is turned furthest at this weighted mean of the action's start and end ..."""
PIVOT_END = 0.03
"""... and is back this long before the end."""
LEAD_PIVOT = (0.4, 0.35)
"""The foot under a hooking or uppercutting lead hand turns in by this (rad) on its ball, heel raised this much."""


def _sign(side: str) -> float:
    return 1.0 if side == "l" else -1.0


def _target(pose: Pose, side: str, aim: tuple[float, float, float], reach: float) -> np.ndarray:
    sh = shoulder_in_body(pose, side)
    d = np.asarray(aim) - sh
    return sh + d / np.linalg.norm(d) * reach * ARM


def _finish_attack(p: Performer, t_end: float, base: str, side: str, g1: Pose, active: tuple[float, float],
                   targets: tuple[str, ...], directions: tuple[str, ...], mods: tuple[str, ...] = ()) -> None:
    p.set_pose(t_end, g1)
    p.pose = g1
    part = "left_hand" if side == "l" else "right_hand"
    name = "left" if side == "l" else "right"
    p.finish(t_end, base, "attack", (name, "punch") + mods, active=active, part=part,
             targets=targets, directions=directions)


@dataclass(frozen=True)
class Straight:
    """``jab``, ``step_jab``, ``straight``, and the straight ``body_shot``: the fist driven along a line."""

    tempo: tuple[float, float] = (0.85, 1.2)
    chest_turn: Vec = (0.18, 0.55)
    """How far the trunk turns into the punch, rad (lead, rear) ..."""
    hip_share: float = 0.6
    """... this fraction of it in the pelvis (times ``-s``) ..."""
    chest_share: float = 0.4
    """... and this in the chest's twist (times ``-s``)."""
    body_drop: float = 0.07
    """A body shot sinks the hips this much ..."""
    body_drop_spread: float = 0.05
    """... and up to this much more, at random."""
    rear_sink: float = 0.02
    """A rear-hand punch sinks the hips this much more ..."""
    hips_forward: Vec = (0.02, 0.06)
    """... and the hips go forward this much (lead, rear)."""
    hip_pitch: float = 0.03
    """Pelvis pitched forward into the punch."""
    spine_pitch: Vec = (0.03, 0.12)
    """Chest pitched forward (head, body)."""
    spine_roll: Vec = (0.04, 0.10)
    """Chest rolled away from the punching side (head, body; times ``-s``)."""
    shrug: Vec = (0.18, 0.30)
    """The punching shoulder's clavicle raised and pushed forward, rad."""
    aim_scatter: float = 0.04
    """Standard deviation of the aim point across and up."""
    reach: tuple[float, float] = (0.90, 0.985)
    """Distance from shoulder to fist at full extension, in arm lengths."""
    extend: Vec = (0.12, 0.16)
    """From the start to full extension (lead, rear) ..."""
    retract: Vec = (0.17, 0.22)
    """... and from that back to guard."""
    step: tuple[float, float] = (0.18, 0.32)
    """With ``step``: the body moves this far forward; ..."""
    step_start: float = 0.01
    """... the lead foot leaves this long after the start (not scaled by the tempo) ..."""
    step_lands: float = 0.03
    """... and lands this long after full extension, ..."""
    step_body: float = 0.05
    """... the body is mostly over it this long after extension ..."""
    step_body_share: Vec = (0.6, 0.4)
    """... at these weights of the new and the old body frame; ..."""
    follow_after: float = 0.08
    """... the rear foot follows from this long after extension ..."""
    follow_late: float = 0.10
    """... to this long after the fist is back ..."""
    step_extra: float = 0.14
    """... and the punch ends this much later."""
    step_lift: float = 0.04
    """Height the stepping feet clear."""
    step_reach: float = 0.15
    """The stepping punch lands this much further forward."""
    wrist: float = 1.3
    """Wrist turned over at full extension (a corkscrew), rad."""
    pole_up: float = 0.6
    """The punching elbow out to the side by this (``_pole_out``)."""
    rear_pivot: Vec = (0.35, 0.75)
    """Behind a rear-hand punch the rear foot turns in by this (rad, times ``-s``), heel raised this much."""
    active_before: float = 0.35
    """The fist is dangerous from this fraction of the drive before full extension ..."""
    active_after: float = 0.2
    """... to this fraction of the way back."""


STRAIGHT = Straight()


def straight_punch(p: Performer, side: str, base: str, *, body: bool = False, step: bool = False,
                   k: Straight = STRAIGHT) -> None:
    """Jab (lead hand) or straight (rear hand), to the head or, with ``body``, to the body."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    lead = fw.lead_side(g) == side
    i = 0 if lead else 1  # (lead, rear) knobs
    j = 1 if body else 0  # (head, body) knobs
    rot = k.chest_turn[i]  # how far the chest turns into the punch
    drop = (k.body_drop + k.body_drop_spread * p.rng.random()) if body else 0.0
    ext = g.with_(
        pelvis=(g.pelvis[0], g.pelvis[1] - drop - (0.0 if lead else k.rear_sink), g.pelvis[2] + k.hips_forward[i]),
        pelvis_rot=(g.pelvis_rot[0] - s * rot * k.hip_share, g.pelvis_rot[1] + k.hip_pitch, g.pelvis_rot[2]),
        spine=(g.spine[0] + k.spine_pitch[j], g.spine[1] - s * k.spine_roll[j], g.spine[2] - s * rot * k.chest_share),
        clav=_clav(g.clav, side, k.shrug[0], k.shrug[1]),
    )
    aim = np.array(BODY if body else HEAD) + (p.rng.normal(0, k.aim_scatter), p.rng.normal(0, k.aim_scatter), 0.0)
    reach = p.rng.uniform(*k.reach)
    target = _target(ext, side, tuple(aim), reach)
    t_ext = t0 + k.extend[i] / sp
    t_end = t_ext + k.retract[i] / sp
    hand = f"{side}hand"
    if step:  # the front foot steps in with the punch, the rear one follows after
        b1 = fw.moved_body(p.body, 0.0, p.rng.uniform(*k.step))
        lf = fw.lead_side(g)
        p.swing(lf, t0 + k.step_start, t_ext + k.step_lands / sp, p.stance_foot(lf, b1, g1), height=k.step_lift)
        p.body_key(t_ext + k.step_body / sp, k.step_body_share[0] * b1 + k.step_body_share[1] * p.body)
        rf = fw.other(lf)
        p.swing(rf, t_ext + k.follow_after / sp, t_end + k.follow_late / sp, p.stance_foot(rf, b1, g1),
                height=k.step_lift)
        t_end += k.step_extra / sp
        p.body_key(t_end, b1, rest=True)
        p.body = b1
        target = target + np.array([0.0, 0.0, k.step_reach])
    p.rest(t0, **{f"{hand}_body": target})
    keys = {f"{hand}_w": [1.0], "pelvis": ext.pelvis, "pelvis_rot": ext.pelvis_rot, "spine": ext.spine,
            "clav": ext.clav, f"{side}wrist": [k.wrist], f"{side}pole": _pole_out(side, k.pole_up)}
    p.key(t_ext, **keys)
    if not lead:  # the rear heel lifts and the foot turns in behind the punch
        _pivot_foot(p, side, t0, t_end, -s * k.rear_pivot[0], k.rear_pivot[1])
    active = (t_ext - k.active_before * (t_ext - t0), t_ext + k.active_after * (t_end - t_ext))
    mods = ("step", "forward") if step else ()
    _finish_attack(p, t_end, base, side, g1, active, ("upper_torso",) if body else ("head",), ("front",), mods)


def _clav(clav: tuple[float, ...], side: str, elev: float, prot: float) -> tuple[float, ...]:
    c = list(clav)
    k = 0 if side == "l" else 2
    c[k] += elev
    c[k + 1] += prot
    return tuple(c)


def _pole_out(side: str, up: float) -> tuple[float, float, float]:
    """An elbow pole (chest frame) pointing out to the side and down by ``1 - up``."""
    return (_sign(side) * 1.0, -(1.0 - up) - POLE_DOWN, -POLE_BACK)


@dataclass(frozen=True)
class Hook:
    """``hook`` and the hooking ``body_shot``: the elbow up level with the fist, the fist swept round."""

    tempo: tuple[float, float] = (0.85, 1.15)
    drop: Vec = (0.02, 0.08)
    """The hips sink this much (head, body) ..."""
    wind_sink: float = 0.5
    """... this fraction of it already in the wind-up."""
    height: Vec = (1.47, 1.12)
    """Height of the fist's sweep (head, body) ..."""
    height_scatter: float = 0.03
    """... give or take this standard deviation."""
    wind_twist: float = 0.10
    """Wind-up: the chest twists away from the punch (times ``s``)."""
    hips_across: float = 0.02
    """At extension: hips across to the other side (times ``-s``) ..."""
    hips_forward: float = 0.02
    """... and forward, ..."""
    hip_turn: float = 0.35
    """... the pelvis turned into the punch (times ``-s``) ..."""
    hip_pitch: float = 0.04
    """... and pitched forward, ..."""
    spine_pitch: Vec = (0.04, 0.12)
    """... the chest pitched forward (head, body) ..."""
    spine_roll: Vec = (0.05, 0.12)
    """... rolled to the punching side (head, body; times ``s``) ..."""
    spine_twist: float = 0.45
    """... and twisted through (times ``-s``)."""
    shrug: Vec = (0.25, 0.2)
    """The punching shoulder's clavicle raised and pushed forward, rad."""
    reach: tuple[float, float] = (0.38, 0.48)
    """A hook lands with the elbow bent, the fist this far in front."""
    start: Vec = (0.45, 0.03, 0.18)
    """The fist starts out to the side (times ``s``), this far below the sweep and this far in front ..."""
    middle: Vec = (0.36, 0.36)
    """... passes out to the side (times ``s``) at the sweep's height, this far in front ..."""
    end: Vec = (0.08, 0.02)
    """... and lands across the centre line (times ``-s``), this far below it."""
    follow: Vec = (0.05, 0.1)
    """Follow-through: the fist carries on across (times ``s``) and comes back."""
    load: float = 0.08
    """From the start to the wind-up ..."""
    sweep: float = 0.10
    """... to the middle of the sweep ..."""
    land: float = 0.07
    """... to the fist landing ..."""
    recover: float = 0.26
    """... and back to guard."""
    follow_after: float = 0.08
    """The follow-through is this long after landing."""
    load_hand_w: float = 0.55
    """Wind-up: the fist half follows its body-frame path ..."""
    load_pole_up: float = 0.9
    """... the elbow nearly level (``_pole_out``), level at extension."""
    active_before: float = 0.02
    """Dangerous from this long before the middle of the sweep ..."""
    active_after: float = 0.03
    """... to this long after landing."""


HOOK = Hook()


def hook(p: Performer, side: str, *, body: bool = False, k: Hook = HOOK) -> None:
    """A hook: the elbow comes up level with the fist and the fist sweeps round to the centre line."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    j = 1 if body else 0  # (head, body) knobs
    drop = k.drop[j]
    h = k.height[j] + p.rng.normal(0, k.height_scatter)
    wind = g.with_(spine=(g.spine[0], g.spine[1], g.spine[2] + s * k.wind_twist),
                   pelvis=(g.pelvis[0], g.pelvis[1] - drop * k.wind_sink, g.pelvis[2]))
    ext = g.with_(
        pelvis=(g.pelvis[0] - s * k.hips_across, g.pelvis[1] - drop, g.pelvis[2] + k.hips_forward),
        pelvis_rot=(g.pelvis_rot[0] - s * k.hip_turn, g.pelvis_rot[1] + k.hip_pitch, g.pelvis_rot[2]),
        spine=(g.spine[0] + k.spine_pitch[j], g.spine[1] + s * k.spine_roll[j], g.spine[2] - s * k.spine_twist),
        clav=_clav(g.clav, side, k.shrug[0], k.shrug[1]),
    )
    r = p.rng.uniform(*k.reach)  # a hook lands with the elbow bent, the fist this far in front
    start = np.array([s * k.start[0], h - k.start[1], k.start[2]])
    mid = np.array([s * k.middle[0], h, k.middle[1]])
    end = np.array([-s * k.end[0], h - k.end[1], r])
    t_load = t0 + k.load / sp
    t_mid = t_load + k.sweep / sp
    t_ext = t_mid + k.land / sp
    t_end = t_ext + k.recover / sp
    hand = f"{side}hand"
    p.rest(t0, **{f"{hand}_body": start})
    p.key(t_load, spine=wind.spine, pelvis=wind.pelvis,
          **{f"{hand}_w": [k.load_hand_w], f"{side}pole": _pole_out(side, k.load_pole_up)})
    p.key(t_mid, **{f"{hand}_body": mid, f"{hand}_w": [1.0]}, pelvis_rot=(0.5 * (g.pelvis_rot[0] + ext.pelvis_rot[0]),) + tuple(g.pelvis_rot[1:]))
    p.key(t_ext, **{f"{hand}_body": end, f"{hand}_w": [1.0], f"{side}pole": _pole_out(side, 1.0)},
          pelvis=ext.pelvis, pelvis_rot=ext.pelvis_rot, spine=ext.spine, clav=ext.clav)
    p.key(t_ext + k.follow_after / sp, **{f"{hand}_body": end + (s * k.follow[0], 0.0, -k.follow[1])})
    _pivot_lead(p, g, side, t0, t_end, s)
    _finish_attack(p, t_end, "body_shot" if body else "hook", side, g1,
                   (t_mid - k.active_before / sp, t_ext + k.active_after / sp),
                   ("lower_torso",) if body else ("head",), ("horizontal",))


def _pivot_foot(p: Performer, side: str, t0: float, t_end: float, turn: float, heel: float) -> None:
    """Turn a planted foot in on its ball and back, heel raised (the ball does not move)."""
    f = p.feet[side].copy()
    p.foot_key(side, t0 + PIVOT_START, f)
    p.foot_key(side, PIVOT_AT[0] * t0 + PIVOT_AT[1] * t_end, np.r_[f[:3], f[3] + turn, max(f[4], heel)], rest=False)
    p.foot_key(side, t_end - PIVOT_END, f)


def _pivot_lead(p: Performer, g: Pose, side: str, t0: float, t_end: float, s: float) -> None:
    """The foot under a hooking or uppercutting hand turns in on its ball."""
    _pivot_foot(p, side, t0, t_end, -s * LEAD_PIVOT[0], LEAD_PIVOT[1])


@dataclass(frozen=True)
class Uppercut:
    """``uppercut``: dip and turn to the punching side, then drive the fist up to the chin with the legs."""

    tempo: tuple[float, float] = (0.85, 1.15)
    dip_pelvis: Vec = (0.04, 0.09)
    """The dip: hips to the punching side (times ``s``) and down ..."""
    dip_spine: Vec = (0.12, 0.12, 0.12)
    """... chest pitched forward, rolled (times ``-s``) and twisted (times ``s``) to that side."""
    drive_pelvis: Vec = (0.01, 0.005, 0.03)
    """The drive: hips to the other side (times ``-s``), up and forward ..."""
    drive_turn: float = 0.3
    """... pelvis turned into the punch (times ``-s``) ..."""
    drive_spine: Vec = (0.02, 0.05, 0.35)
    """... chest pitched back, rolled (times ``s``) and twisted through (times ``-s``)."""
    shrug: Vec = (0.2, 0.1)
    """The punching shoulder's clavicle raised and pushed forward, rad."""
    low: Vec = (0.14, 1.00, 0.30)
    """The fist starts low: out to its side (times ``s``), height, forward ..."""
    high_across: Vec = (0.02, 0.04)
    """... and lands at ``s`` times the first less ``s`` times the second across ..."""
    high: float = 1.48
    """... at chin height ..."""
    high_scatter: float = 0.03
    """... give or take this standard deviation ..."""
    reach: tuple[float, float] = (0.40, 0.5)
    """... this far in front."""
    dip: float = 0.16
    """From the start to the bottom of the dip ..."""
    drive: float = 0.14
    """... to the fist landing ..."""
    recover: float = 0.25
    """... and back to guard."""
    dip_pole: Vec = (0.2, -1.0, -0.4)
    """The elbow in the dip (x times ``s``), chest frame ..."""
    drive_pole: Vec = (0.3, -1.0, 0.3)
    """... and under the fist at the top (x times ``s``)."""
    wrist: float = -0.4
    """Wrist turned palm in at the top, rad."""
    active_from: float = 0.3
    """Dangerous from this fraction of the drive ..."""
    active_after: float = 0.02
    """... to this long after landing."""


UPPERCUT = Uppercut()


def uppercut(p: Performer, side: str, k: Uppercut = UPPERCUT) -> None:
    """Dip and turn to the punching side, then drive the fist up to the chin with the legs."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    dp, ds, rp, rs = k.dip_pelvis, k.dip_spine, k.drive_pelvis, k.drive_spine
    dip = g.with_(
        pelvis=(g.pelvis[0] + s * dp[0], g.pelvis[1] - dp[1], g.pelvis[2]),
        spine=(g.spine[0] + ds[0], g.spine[1] - s * ds[1], g.spine[2] + s * ds[2]),
    )
    ext = g.with_(
        pelvis=(g.pelvis[0] - s * rp[0], g.pelvis[1] + rp[1], g.pelvis[2] + rp[2]),
        pelvis_rot=(g.pelvis_rot[0] - s * k.drive_turn, g.pelvis_rot[1], g.pelvis_rot[2]),
        spine=(g.spine[0] - rs[0], g.spine[1] + s * rs[1], g.spine[2] - s * rs[2]), clav=_clav(g.clav, side, k.shrug[0], k.shrug[1]),
    )
    low = np.array([s * k.low[0], k.low[1], k.low[2]])
    high = np.array([s * k.high_across[0] - s * k.high_across[1], k.high + p.rng.normal(0, k.high_scatter),
                     p.rng.uniform(*k.reach)])
    t_dip = t0 + k.dip / sp
    t_ext = t_dip + k.drive / sp
    t_end = t_ext + k.recover / sp
    hand = f"{side}hand"
    p.rest(t0, **{f"{hand}_body": low})
    p.key(t_dip, pelvis=dip.pelvis, spine=dip.spine,
          **{f"{hand}_w": [1.0], f"{side}pole": (s * k.dip_pole[0], k.dip_pole[1], k.dip_pole[2])})
    p.key(t_ext, pelvis=ext.pelvis, pelvis_rot=ext.pelvis_rot, spine=ext.spine, clav=ext.clav,
          **{f"{hand}_body": high, f"{hand}_w": [1.0], f"{side}pole": (s * k.drive_pole[0], k.drive_pole[1], k.drive_pole[2]),
             f"{side}wrist": [k.wrist]})
    _pivot_lead(p, g, side, t0, t_end, s)
    _finish_attack(p, t_end, "uppercut", side, g1, (t_dip + k.active_from * (t_ext - t_dip), t_ext + k.active_after / sp),
                   ("head",), ("upwards",))


@dataclass(frozen=True)
class Kick:
    """``kick``: a front kick (knee up, foot driven forward to the body) or a low round kick to the legs.

    Foot keys are (x, height, z, yaw, pitch) of the kicking foot's ball in the body frame."""

    tempo: tuple[float, float] = (0.85, 1.1)
    shift: float = 0.22
    """From the start to the weight over the supporting foot ..."""
    shift_share: Vec = (0.75, 0.6)
    """... the hips this fraction of the way to it across and forward ..."""
    shift_sink: float = 0.02
    """... and this much lower."""
    lift: float = 0.02
    """The kicking foot leaves this long after the weight is over."""
    front_times: tuple[float, float, float, float] = (0.17, 0.13, 0.15, 0.16)
    """Front kick: knee up (chamber), foot out, back to the chamber, foot down."""
    front_hip_x: float = 0.09
    """Front kick: the foot this far to its side (times ``s``) when chambered ..."""
    front_chamber: Vec = (0.50, 0.28, 0.9)
    """... chambered: height, forward, pitch ..."""
    front_out_x: float = 0.3
    """... at full extension: this fraction of that x ..."""
    front_height: tuple[float, float] = (0.88, 1.0)
    """... this high ..."""
    front_out: Vec = (0.80, 0.35)
    """... forward and pitched by this ..."""
    front_back: Vec = (0.48, 0.25, 0.9)
    """... back in the chamber: height, forward, pitch."""
    front_lean_yaw: float = 0.4
    """Front kick at extension: the pelvis keeps this fraction of its yaw ..."""
    front_lean_pitch: float = -0.18
    """... is pitched back to this ..."""
    front_lean_hips: Vec = (0.7, 0.02, 0.4, 0.05)
    """... the hips this fraction of the way to the supporting foot across, this much up, this fraction
    forward, less this much ..."""
    front_lean_spine: Vec = (0.02, 0.5)
    """... the chest pitched to this, its twist kept by this fraction."""
    low_times: tuple[float, float, float, float] = (0.16, 0.12, 0.15, 0.16)
    """Round kick: knee up, foot through, back, down."""
    low_chamber: Vec = (0.35, 0.40, 0.05, 0.6, 0.8)
    """Round kick chambered: x (times ``s``), height, forward, yaw (times ``-s``), pitch ..."""
    low_out: Vec = (0.05, 0.45, 0.72, 1.4, 0.9)
    """... through the line: x (times ``-s``), height (plus up to ``low_rise``), forward, yaw (times ``-s``), pitch ..."""
    low_rise: tuple[float, float] = (0, 0.1)
    """... through the line up to this much higher, at random ..."""
    low_back: Vec = (0.25, 0.35, 0.10, 0.6, 0.8)
    """... back: as chambered."""
    support_turn: Vec = (0.6, 0.2)
    """The supporting foot turns out on its ball by this (rad, times ``-s``), heel raised this much ..."""
    support_late: float = 0.05
    """... and is back this long after the kicking foot lands."""
    low_lean_turn: float = 0.8
    """Round kick at extension: the pelvis turned through (times ``-s``) ..."""
    low_lean_tilt: Vec = (-0.10, 0.3)
    """... pitched back to this and rolled this much (times ``s``) ..."""
    low_lean_hips: Vec = (0.7, 0.5)
    """... the hips this fraction of the way to the supporting foot across and forward ..."""
    low_lean_spine: Vec = (0.2, 0.2)
    """... the chest rolled (times ``-s``) and twisted back (times ``-s``)."""
    settle: float = 0.18
    """From the foot down to the guard."""
    active: Vec = (0.05, 0.04)
    """Dangerous from this long before full extension to this long after."""


KICK = Kick()


def kick(p: Performer, side: str, kind: str, k: Kick = KICK) -> None:
    """A front kick (``front``: knee up, foot driven forward to the body) or a low round kick (``low``)."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    sup = fw.other(side)
    fx, fz = (g.lfoot if sup == "l" else g.rfoot)[:2]
    body = p.body.copy()
    home = p.feet[side].copy()

    def foot(x: float, y: float, z: float, yaw: float, pitch: float) -> np.ndarray:
        w = body_to_world(body, (x, y, z))
        return np.array([w[0], w[1], w[2], body[2] + yaw, pitch])

    t_shift = t0 + k.shift / sp
    t_lift = t_shift + k.lift / sp
    targets: tuple[str, ...]
    directions: tuple[str, ...]
    mods: tuple[str, ...]
    px, py, pz = g.pelvis
    p.key(t_shift, pelvis=(px + k.shift_share[0] * (fx - px), py - k.shift_sink, pz + k.shift_share[1] * (fz - pz)))
    if kind == "front":
        chamber, out, back, down = k.front_times
        t_ch = t_lift + chamber / sp
        t_ext = t_ch + out / sp
        t_re = t_ext + back / sp
        t_land = t_re + down / sp
        hip_x = s * k.front_hip_x
        c, b, h = k.front_chamber, k.front_back, k.front_lean_hips
        p.foot_key(side, t_lift, home)
        p.foot_key(side, t_ch, foot(hip_x, c[0], c[1], 0.0, c[2]), rest=False)
        p.foot_key(side, t_ext, foot(hip_x * k.front_out_x, p.rng.uniform(*k.front_height), k.front_out[0], 0.0,
                                     k.front_out[1]), rest=False)
        p.foot_key(side, t_re, foot(hip_x, b[0], b[1], 0.0, b[2]), rest=False)
        p.foot_key(side, t_land, home)
        lean = g.with_(pelvis_rot=(g.pelvis_rot[0] * k.front_lean_yaw, k.front_lean_pitch, g.pelvis_rot[2]),
                       pelvis=(px + h[0] * (fx - px), py + h[1], pz + h[2] * (fz - pz) - h[3]),
                       spine=(k.front_lean_spine[0], 0.0, g.spine[2] * k.front_lean_spine[1]))
        targets, directions, mods = ("upper_torso", "lower_torso"), ("upwards",), ()
    else:
        chamber, out, back, down = k.low_times
        t_ch = t_lift + chamber / sp
        t_ext = t_ch + out / sp
        t_re = t_ext + back / sp
        t_land = t_re + down / sp
        c, o, b = k.low_chamber, k.low_out, k.low_back
        p.foot_key(side, t_lift, home)
        p.foot_key(side, t_ch, foot(s * c[0], c[1], c[2], -s * c[3], c[4]), rest=False)
        p.foot_key(side, t_ext, foot(-s * o[0], o[1] + p.rng.uniform(*k.low_rise), o[2], -s * o[3], o[4]), rest=False)
        p.foot_key(side, t_re, foot(s * b[0], b[1], b[2], -s * b[3], b[4]), rest=False)
        p.foot_key(side, t_land, home)
        sf = p.feet[sup].copy()
        p.foot_key(sup, t_lift, sf)
        p.foot_key(sup, t_ext, np.r_[sf[:3], sf[3] - s * k.support_turn[0], k.support_turn[1]], rest=False)
        p.foot_key(sup, t_land + k.support_late, sf)
        lean = g.with_(pelvis_rot=(g.pelvis_rot[0] - s * k.low_lean_turn, k.low_lean_tilt[0], s * k.low_lean_tilt[1]),
                       pelvis=(px + k.low_lean_hips[0] * (fx - px), py, pz + k.low_lean_hips[1] * (fz - pz)),
                       spine=(0.0, -s * k.low_lean_spine[0], g.spine[2] - s * k.low_lean_spine[1]))
        targets, directions, mods = ("legs",), ("horizontal",), ("low",)
    p.key(t_ext, pelvis=lean.pelvis, pelvis_rot=lean.pelvis_rot, spine=lean.spine)
    t_end = t_land + k.settle / sp
    p.set_pose(t_end, g1)
    p.pose = g1
    part = "left_foot" if side == "l" else "right_foot"
    p.finish(t_end, "kick", "attack", ("left" if side == "l" else "right",) + mods,
             active=(t_ext - k.active[0] / sp, t_ext + k.active[1] / sp), part=part, targets=targets, directions=directions)


def _defence(p: Performer, t_end: float, base: str, g1: Pose, mods: tuple[str, ...],
             covers: tuple[str, ...], directions: tuple[str, ...]) -> None:
    p.set_pose(t_end, g1)
    p.pose = g1
    p.finish(t_end, base, "defence", mods, covers=covers, directions=directions)


@dataclass(frozen=True)
class Duck:
    """``duck``: knees and waist bent to take the head under a punch; sometimes a weave across."""

    tempo: tuple[float, float] = (0.85, 1.2)
    depth: tuple[float, float] = (0.16, 0.27)
    """How far the hips go down."""
    weave_chance: float = 0.4
    """Chance of weaving across under the punch."""
    down: Vec = (0.22, 0.4)
    """Time to the bottom: this plus this times the depth ..."""
    up: Vec = (0.30, 0.4)
    """... and back up to guard, likewise."""
    weave_hips: float = 0.06
    """A weave ends with the hips this far to its side ..."""
    weave_roll: float = 0.15
    """... the chest rolled this much that way ..."""
    weave_start: Vec = (0.55, 0.04, 0.6)
    """... after first going the other way: at this fraction of the way down, this far across, this fraction of the depth down."""
    hips_back: float = 0.02
    """At the bottom: hips this far back ..."""
    spine_pitch: float = 0.25
    """... the chest pitched forward this much plus the depth ..."""
    head: Vec = (0.25, 0.8)
    """... the head up (pitched back) to keep the eyes on the opponent, and how much it looks to the front."""


DUCK = Duck()


def duck(p: Performer, k: Duck = DUCK) -> None:
    """Bend the knees and the waist to take the head under a punch; sometimes weave across."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    depth = p.rng.uniform(*k.depth)
    weave = p.rng.random() < k.weave_chance
    side = p.rng.choice([-1.0, 1.0])
    t_down = t0 + (k.down[0] + k.down[1] * depth) / sp
    t_end = t_down + (k.up[0] + k.up[1] * depth) / sp
    down = {"pelvis": (g.pelvis[0] + (side * k.weave_hips if weave else 0.0), g.pelvis[1] - depth, g.pelvis[2] - k.hips_back),
            "spine": (g.spine[0] + k.spine_pitch + depth, g.spine[1] + (side * k.weave_roll if weave else 0.0), g.spine[2]),
            "head": (g.head[0] - k.head[0], g.head[1], g.head[2], k.head[1])}
    if weave:
        ws = k.weave_start
        t_a = t0 + ws[0] * (t_down - t0)
        p.key(t_a, pelvis=(g.pelvis[0] - side * ws[1], g.pelvis[1] - ws[2] * depth, g.pelvis[2]))
    p.key(t_down, **down)
    _defence(p, t_end, "duck", g1, (), ("head", "upper_torso"), ("front", "horizontal"))


@dataclass(frozen=True)
class SwayBack:
    """``sway_back``: lean back from the hips, weight on the rear foot, head out of reach."""

    tempo: tuple[float, float] = (0.85, 1.2)
    amount: tuple[float, float] = (0.7, 1.0)
    """How far back, as a fraction of the lean below."""
    back: float = 0.20
    """From the start to the lean ..."""
    recover: float = 0.30
    """... and back to guard."""
    hips: Vec = (0.25, 0.03, 0.35)
    """The hips go this fraction of the rear foot's x, this much down, this fraction of its z."""
    pelvis_pitch: float = 0.12
    """Pelvis pitched back by this times the amount ..."""
    spine_pitch: float = 0.35
    """... the chest by this times it ..."""
    head: Vec = (0.15, 0.7)
    """... the chin tucked by this; how much the head looks to the front."""


SWAY_BACK = SwayBack()


def sway_back(p: Performer, k: SwayBack = SWAY_BACK) -> None:
    """Lean back from the hips, weight on the rear foot, head out of reach."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    amount = p.rng.uniform(*k.amount)
    t_back = t0 + k.back / sp
    t_end = t_back + k.recover / sp
    rear = fw.other(fw.lead_side(g))
    fx, fz = (g.rfoot if rear == "r" else g.lfoot)[:2]
    p.key(t_back, pelvis=(g.pelvis[0] + k.hips[0] * fx, g.pelvis[1] - k.hips[1], g.pelvis[2] + k.hips[2] * fz),
          pelvis_rot=(g.pelvis_rot[0], g.pelvis_rot[1] - k.pelvis_pitch * amount, g.pelvis_rot[2]),
          spine=(g.spine[0] - k.spine_pitch * amount, g.spine[1], g.spine[2]),
          head=(g.head[0] + k.head[0], g.head[1], g.head[2], k.head[1]))
    _defence(p, t_end, "sway_back", g1, (), ("head",), ("front", "horizontal"))


@dataclass(frozen=True)
class Slip:
    """``slip``: the head slipped to one side of a straight punch (``s`` 1 to the left)."""

    tempo: tuple[float, float] = (0.9, 1.25)
    out: float = 0.17
    """From the start to the head out of the line ..."""
    recover: float = 0.24
    """... and back to guard."""
    hips: Vec = (0.05, 0.05)
    """Hips to that side (times ``s``) and down ..."""
    spine: Vec = (0.10, 0.30, 0.15)
    """... chest pitched forward, rolled (times ``-s``) and twisted (times ``s``) ..."""
    head: Vec = (0.1, 0.9)
    """... head rolled (times ``-s``) and looking this much to the front."""


SLIP = Slip()


def slip(p: Performer, side: str, k: Slip = SLIP) -> None:
    """Slip the head to one side of a straight punch: lean, turn and bend the knees a little."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = 1.0 if side == "left" else -1.0
    t_out = t0 + k.out / sp
    t_end = t_out + k.recover / sp
    p.key(t_out, pelvis=(g.pelvis[0] + s * k.hips[0], g.pelvis[1] - k.hips[1], g.pelvis[2]),
          spine=(g.spine[0] + k.spine[0], g.spine[1] - s * k.spine[1], g.spine[2] + s * k.spine[2]),
          head=(g.head[0], g.head[1], g.head[2] - s * k.head[0], k.head[1]))
    _defence(p, t_end, "slip", g1, (side,), ("head",), ("front",))


@dataclass(frozen=True)
class Block:
    """``block``: gloves to the forehead (``high``) or elbows down over the body (``low``), absorb, recover."""

    tempo: tuple[float, float] = (0.9, 1.2)
    high_chin: float = 0.2
    """High: chin tucked by this ..."""
    high_sink: float = 0.03
    """... the hips this much down ..."""
    high_fist: Vec = (0.07, 1.56, 0.16)
    """... the left glove at the forehead, body frame (the right one mirrored) ..."""
    high_pole: Vec = (0.15, -1.0, 0.5)
    """... the left elbow down and forward (the right one mirrored)."""
    low_pitch: float = 0.18
    """Low: chest pitched forward by this ..."""
    low_twist_kept: float = 0.6
    """... its twist kept by this fraction ..."""
    low_sink: float = 0.05
    """... the hips this much down ..."""
    low_fist: Vec = (0.08, 1.33, 0.16)
    """... the left glove at the chin (the right one mirrored) ..."""
    low_pole: Vec = (0.2, -1.0, 0.1)
    """... the left elbow down over the ribs (the right one mirrored)."""
    up: float = 0.13
    """From the start to the cover ..."""
    wait: tuple[float, float] = (0.06, 0.2)
    """... to the blow landing on it ..."""
    absorb: float = 0.10
    """... to the body absorbing it ..."""
    recover: float = 0.28
    """... and back to guard."""
    absorb_hips: Vec = (0.01, 0.04)
    """Absorbing: hips down and back ..."""
    absorb_spine: float = 0.06
    """... chest pitched back."""


BLOCK = Block()


def block(p: Performer, level: str, k: Block = BLOCK) -> None:
    """Cover up: gloves to the forehead (``high``) or elbows down over the body (``low``), absorb, recover."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    covers: tuple[str, ...]
    dirs: tuple[str, ...]
    if level == "high":
        cover = posed(g.with_(head=(g.head[0] + k.high_chin, g.head[1], g.head[2], 1.0), pelvis=(g.pelvis[0], g.pelvis[1] - k.high_sink, g.pelvis[2])),
                      lfist=k.high_fist, rfist=mirror_x(k.high_fist), lpole=k.high_pole, rpole=mirror_x(k.high_pole))
        covers, dirs = ("head",), ("front", "horizontal")
    else:
        cover = posed(g.with_(spine=(g.spine[0] + k.low_pitch, g.spine[1], g.spine[2] * k.low_twist_kept), pelvis=(g.pelvis[0], g.pelvis[1] - k.low_sink, g.pelvis[2])),
                      lfist=k.low_fist, rfist=mirror_x(k.low_fist), lpole=k.low_pole, rpole=mirror_x(k.low_pole))
        covers, dirs = ("upper_torso", "lower_torso"), ("front", "horizontal", "upwards")
    t_up = t0 + k.up / sp
    t_hit = t_up + p.rng.uniform(*k.wait) / sp
    t_rec = t_hit + k.absorb / sp
    t_end = t_rec + k.recover / sp
    p.set_pose(t_up, cover, rest=False)
    p.key(t_hit, pelvis=cover.pelvis)
    p.key(t_rec, pelvis=(cover.pelvis[0], cover.pelvis[1] - k.absorb_hips[0], cover.pelvis[2] - k.absorb_hips[1]),
          spine=np.array(cover.spine) - (k.absorb_spine, 0, 0))
    _defence(p, t_end, "block", g1, (level,), covers, dirs)


@dataclass(frozen=True)
class Parry:
    """``parry``: an incoming punch slapped aside with one glove, a short quick push across and back."""

    tempo: tuple[float, float] = (0.9, 1.25)
    height: Vec = (1.45, 1.18)
    """Height of the glove's push (high, low)."""
    across: float = 0.06
    """The glove pushes across to the other side (times ``-s``) ..."""
    forward: float = 0.42
    """... this far in front."""
    out: float = 0.11
    """From the start to the push ..."""
    recover: float = 0.20
    """... and back to guard."""
    hand_w: float = 0.9
    """The glove follows its body-frame target by this much ..."""
    wrist: float = -0.6
    """... the wrist turned in by this ..."""
    twist: float = 0.12
    """... the chest twisting with it (times ``-s``)."""


PARRY = Parry()


def parry(p: Performer, side: str, level: str, k: Parry = PARRY) -> None:
    """Slap an incoming punch aside with one glove: a short, quick push across and back."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    y = k.height[0] if level == "high" else k.height[1]
    t_out = t0 + k.out / sp
    t_end = t_out + k.recover / sp
    hand = f"{side}hand"
    p.rest(t0, **{f"{hand}_body": (-s * k.across, y, k.forward)})
    p.key(t_out, **{f"{hand}_w": [k.hand_w], f"{side}wrist": [k.wrist]},
          spine=(g.spine[0], g.spine[1], g.spine[2] - s * k.twist))
    mods = ("left" if side == "l" else "right", level)
    covers = ("head",) if level == "high" else ("upper_torso",)
    _defence(p, t_end, "parry", g1, mods, covers, ("front",))


JUMP_BACK = (0.3, 0.5)
"""Range of the length of a hop back, metres."""


def jump_back(p: Performer) -> None:
    t_end = fw.hop_back(p, p.rng.uniform(*JUMP_BACK))
    p.finish(t_end, "jump_back", "defence", (), covers=("upper_torso", "lower_torso"), directions=("horizontal", "upwards"))


# ---- the take ---------------------------------------------------------------------------

DECK: dict[str, int] = {
    "jab": 8, "step_jab": 3, "straight": 8, "hook": 7, "uppercut": 5, "body_shot": 5, "kick": 3,
    "duck": 5, "sway_back": 4, "slip": 5, "block": 5, "parry": 4, "jump_back": 3,
    "walk_forward": 3, "walk_back": 3, "walk_sideways": 2, "walk_diagonal": 2,
    "step_forward": 3, "step_back": 3, "step_left": 2, "step_right": 2, "turn": 3, "circle": 3,
    "hit_head": 3, "hit_body": 3, "stagger": 2, "lose_balance": 2, "fall": 1,
}
"""How many of each the actor performs in one take (about 105 actions and 40 guard holds)."""

OPENING_HOLD = (0.6, 1.2)
"""Range of the guard held at the start of a take, seconds."""
HOLD_CHANCE = (0.2, 0.15, 0.35)
"""Chance of a guard hold between actions: after an attack before another (a combination flows on),
after a walk (a fighter walks in to act, or away, seldom to stand), after anything else.  A reaction
is always followed by one."""
HOLD_SHORT = (0.25, 0.45)
"""Range of a short guard hold, seconds ..."""
HOLD_MEDIUM = (0.45, 1.2)
"""... of a medium one ..."""
HOLD_LONG = (1.2, 2.4)
"""... and of a long one."""
HOLD_SHORT_SHARE = 0.3
"""The share of short holds (and every hold asked to be short) ..."""
HOLD_MEDIUM_UNTIL = 0.9
"""... and of short and medium together: one hold in ten is long."""
LEVEL_CHANGE = 0.2
"""Chance that a guard hold changes the guard's height (high <-> low)."""
SWITCH_CHANCE = 0.3
"""Chance that a step forward or back is a switch step (orthodox <-> southpaw) ..."""
STEP = (0.2, 0.55)
"""... range of a step's length, metres ..."""
SWITCH_STEP = (0.15, 0.3)
"""... and of a switch step's."""
TURN = (0.4, 1.3)
"""Range of a turn's angle, rad (either way) ..."""
HOME_RADIUS = 1.5
"""... unless farther than this from the middle of the floor, metres: then towards it ..."""
HOME_TURN = (0.3, 1.4)
"""... by at least and at most this."""
HOOK_LEAD = 0.65
"""Chance that a hook is thrown with the lead hand."""
FRONT_KICK = 0.6
"""Chance that a kick is a front kick (else a low round kick)."""
HIGH_BLOCK = 0.55
"""Chance that a block covers the head (else the body)."""
HIGH_PARRY = 0.65
"""Chance that a parry is at head height."""
CIRCLE_STEPS = (2, 4)
"""Range of steps in a circle, upper bound excluded."""
ORTHODOX = 0.7
"""Chance that the performer boxes orthodox (left foot forward); southpaw otherwise."""


def perform(p: Performer, scale: float = 1.0, progress: object = None) -> None:
    """One take of shadow boxing: the deck shuffled, with guard holds, combinations and footwork."""
    rng = p.rng
    deck = [name for name, n in DECK.items() for _ in range(max(1, round(n * scale)))]
    order = [deck[i] for i in rng.permutation(len(deck))]
    fw.guard_hold(p, rng.uniform(*OPENING_HOLD))
    stance = p.guard.split("_")[0]
    prev = "guard"
    for k, name in enumerate(order):
        attack = name in ("jab", "step_jab", "straight", "hook", "uppercut", "body_shot")
        walked = p.records[-1].base == "walk"  # a fighter walks in to act, or away, seldom to stand
        chance = HOLD_CHANCE[0] if attack and prev == "attack" else (HOLD_CHANCE[1] if walked else HOLD_CHANCE[2])
        if prev != "guard" and (rng.random() < chance or prev == "reaction"):
            _hold(p)
        _ACTIONS[name](p)
        prev = p.records[-1].category
        if name == "fall":
            rx.get_up(p)
        if callable(progress):
            progress(k + 1, len(order))
    if p.guard.split("_")[0] != stance:  # back to the stance the take began in: both ways between stances
        _step(p, "forward" if rng.random() < 0.5 else "back", switch=True)
    _hold(p)


def _hold(p: Performer, short: bool = False) -> None:
    rng = p.rng
    u = rng.random()
    dur = (rng.uniform(*HOLD_SHORT) if (short or u < HOLD_SHORT_SHARE)
           else (rng.uniform(*HOLD_MEDIUM) if u < HOLD_MEDIUM_UNTIL else rng.uniform(*HOLD_LONG)))
    to = None
    if rng.random() < LEVEL_CHANGE:
        stance = p.guard.split("_")[0]
        to = f"{stance}_{'low' if p.guard.endswith('high') else 'high'}"
    fw.guard_hold(p, dur, to=to)


def _lead(p: Performer) -> str:
    return fw.lead_side(p.pose)


def _step(p: Performer, direction: str, *, switch: bool = False) -> None:
    """A step ``direction``; forward and back are sometimes (``switch``: always) a switch step
    (orthodox <-> southpaw)."""
    rng = p.rng
    to = None
    if direction in ("forward", "back") and (switch or rng.random() < SWITCH_CHANCE):
        to = _switched(p)
    dist = rng.uniform(*STEP) if to is None else rng.uniform(*SWITCH_STEP)
    fw.step(p, direction, dist, to=to)


def _switched(p: Performer) -> str:
    """The guard at the same height with the other foot in front."""
    stance, level = p.guard.split("_")
    return f"{'southpaw' if stance == 'orthodox' else 'orthodox'}_{level}"


def turn_home(p: Performer) -> float:
    """A turn angle, towards the middle of the floor when far from it (the sword take turns so too)."""
    rng = p.rng
    ang = rng.uniform(*TURN) * rng.choice([-1.0, 1.0])
    pos = p.body[:2]
    if np.hypot(*pos) > HOME_RADIUS:
        want = np.arctan2(-pos[0], -pos[1])
        diff = (want - p.body[2] + np.pi) % (2 * np.pi) - np.pi
        least, most = HOME_TURN
        ang = float(np.clip(diff, -most, most))
        if abs(ang) < least:
            ang = least * np.sign(ang or 1.0)
    return ang


_ACTIONS = {
    "jab": lambda p: straight_punch(p, _lead(p), "jab"),
    "step_jab": lambda p: straight_punch(p, _lead(p), "jab", step=True),
    "straight": lambda p: straight_punch(p, fw.other(_lead(p)), "straight"),
    "hook": lambda p: hook(p, _lead(p) if p.rng.random() < HOOK_LEAD else fw.other(_lead(p))),
    "uppercut": lambda p: uppercut(p, "l" if p.rng.random() < 0.5 else "r"),
    "body_shot": lambda p: (straight_punch(p, "l" if p.rng.random() < 0.5 else "r", "body_shot", body=True)
                            if p.rng.random() < 0.5 else hook(p, "l" if p.rng.random() < 0.5 else "r", body=True)),
    "kick": lambda p: kick(p, fw.other(_lead(p)), "front" if p.rng.random() < FRONT_KICK else "low"),
    "duck": duck,
    "sway_back": sway_back,
    "slip": lambda p: slip(p, "left" if p.rng.random() < 0.5 else "right"),
    "block": lambda p: block(p, "high" if p.rng.random() < HIGH_BLOCK else "low"),
    "parry": lambda p: parry(p, "l" if p.rng.random() < 0.5 else "r", "high" if p.rng.random() < HIGH_PARRY else "low"),
    "jump_back": jump_back,
    "step_forward": lambda p: _step(p, "forward"),
    "step_back": lambda p: _step(p, "back"),
    "step_left": lambda p: _step(p, "left"),
    "step_right": lambda p: _step(p, "right"),
    "walk_forward": lambda p: gw.random_walk(p, "forward", _switched(p)),
    "walk_back": lambda p: gw.random_walk(p, "back", _switched(p)),
    "walk_sideways": lambda p: gw.random_walk(p, "sideways", _switched(p)),
    "walk_diagonal": lambda p: gw.random_walk(p, "diagonal", _switched(p)),
    "turn": lambda p: fw.turn(p, turn_home(p)),
    "circle": lambda p: fw.circle(p, "left" if p.rng.random() < 0.5 else "right", int(p.rng.integers(*CIRCLE_STEPS))),
    "hit_head": lambda p: rx.hit_head(p, [None, "left", "right"][int(p.rng.integers(3))]),
    "hit_body": lambda p: rx.hit_body(p, [None, "left", "right"][int(p.rng.integers(3))]),
    "stagger": rx.stagger,
    "lose_balance": lambda p: rx.lose_balance(p, "left" if p.rng.random() < 0.5 else "right"),
    "fall": rx.fall,
}


def new_performer(rng: np.random.Generator, fps: float) -> Performer:
    name = "orthodox_high" if rng.random() < ORTHODOX else "southpaw_high"
    return Performer(fps, rng, BOXING_GUARDS[name], guards=BOXING_GUARDS, guard=name)
