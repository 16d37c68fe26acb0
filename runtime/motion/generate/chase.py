"""Close quarters in the running library: grabs from a standstill and from a walk, short steps.

A chase does not only end at a run.  A chaser who has caught up with a runner
standing still (or walking) closes the last metre with a quick step or a lunge
and grabs with both hands; a runner squares up with a step or two forward,
back or aside.  Every action here is performed from the standing pose and
ends in it again, with a still moment on both feet at either end, except the
grab from a walk, which starts at a left touchdown at walking speed (like
``stop``) and ends standing.

* ``grab``: a quick step forward (0.3-0.55 m, step and close) or a lunge (the
  front foot shoots 0.65-0.9 m forward, the trunk pitched, then recovers
  backwards or brings the rear foot up), both hands reaching out in front at
  chest height and closing on what they hold, back in the standing carriage
  at the end.  Tagged ``catch attack``: the hand reaching farther strikes (the
  planner tests both).  The grab is live from a quarter of the way out until the
  hands close: what the hands meet on their way out is grabbed.
* ``walk_grab``: from a walk, a braking step forward under the reach, the
  other foot closing: standing.
* ``approach``: one step and the other foot closing, 0.3-0.8 m forward or back
  (either foot first) or 0.3-0.6 m sideways (the foot on that side first, so
  the feet never cross), upright: ``step_forward`` ... ``step_right`` with the
  family tag ``step``, as in the fighting libraries.  A ``side_step`` (a
  defence) leans away; these do not.

Each action's knobs are a frozen dataclass (ours, tuned by eye), in the units of
``reactions``; a pair documented as (step, lunge) is picked by the kind of grab.
"""

from __future__ import annotations

from dataclasses import dataclass

from .footwork import moved_body, other
from .gait import Path, Runner, _place, gait_at
from .poses import Pose, Vec

__all__ = ["STEP_WAYS", "approach", "grab", "walk_grab"]

STEP_WAYS = {"forward": (0.0, 1.0), "back": (0.0, -1.0), "left": (1.0, 0.0), "right": (-1.0, 0.0)}
"""Body-frame (x left, z forward) direction of each approach step."""


@dataclass(frozen=True)
class Reach:
    """The two-handed reach of every grab (``_reach_keys``)."""

    strong_reach: float = 0.05
    """The strong hand reaches this much farther ..."""
    reach_scatter: float = 0.015
    """... each hand give or take this standard deviation in reach ..."""
    height_scatter: float = 0.02
    """... and this in height."""
    out_apart: tuple[float, float] = (0.12, 0.17)
    """At full reach a hand is this far from the centre line ..."""
    hold_apart: tuple[float, float] = (0.05, 0.08)
    """... and closing on what it grabs, this far ..."""
    hold_pull: Vec = (0.04, 0.06)
    """... this much lower and nearer."""
    pole: Vec = (0.6, -1.0, -0.4)
    """The left elbow out and down at full reach (x times -1 for the right)."""
    hips_forward: Vec = (0.04, 0.02)
    """The hips go this far forward at full reach, and while holding."""
    hip_pitch: float = 0.35
    """The pelvis pitches this fraction of the trunk's lean."""
    shrug: Vec = (0.04, 0.22, 0.04, 0.22)
    """Both shoulders raised a little and pushed well forward."""
    head: Vec = (-0.05, 0.0, 0.0, 1.0)
    """The head up a little, looking at the grab."""
    hold_kept: float = 0.8
    """Holding, the trunk keeps this fraction of its lean and of the hips' drop."""


REACH = Reach()


def _reach_keys(p: Runner, t_start: float, t_out: float, t_hold: float, t_back: float, *, forward: float, height: float,
                strong: str, lean: float, drop: float, stand: Pose, k: Reach = REACH) -> None:
    """From ``t_start``, both fists out in front (body frame, ``forward`` m ahead at ``height``) at ``t_out``, closing on
    what they grab by ``t_hold`` and back in the standing carriage at ``t_back``; the trunk pitched
    ``lean`` rad and the pelvis ``drop`` m lower at full reach."""
    rng = p.rng
    for s, sx in (("l", 1.0), ("r", -1.0)):
        z = forward + (k.strong_reach if s == strong else 0.0) + rng.normal(0.0, k.reach_scatter)
        y = height + rng.normal(0.0, k.height_scatter)
        out = (sx * rng.uniform(*k.out_apart), y, z)
        hold = (sx * rng.uniform(*k.hold_apart), y - k.hold_pull[0], z - k.hold_pull[1])
        # the weight rests at 0 until the reach starts: a weight left to interpolate from an earlier
        # action would drift the fists forward (see running.catch)
        p.rest(t_start, **{f"{s}hand_body": out, f"{s}hand_w": [0.0]})
        p.key(t_out, **{f"{s}hand_body": out, f"{s}hand_w": [1.0], f"{s}pole": (sx * k.pole[0], k.pole[1], k.pole[2])})
        p.key(t_hold, **{f"{s}hand_body": hold, f"{s}hand_w": [1.0]})
        p.rest(t_back, **{f"{s}hand_w": [0.0], f"{s}pole": stand.lpole if s == "l" else stand.rpole})
    px, py, pz = stand.pelvis
    p.key(t_out, spine=(stand.spine[0] + lean, 0.0, 0.0), pelvis=(px, py - drop, pz + k.hips_forward[0]),
          pelvis_rot=(0.0, stand.pelvis_rot[1] + k.hip_pitch * lean, 0.0), clav=k.shrug, head=k.head)
    p.key(t_hold, spine=(stand.spine[0] + k.hold_kept * lean, 0.0, 0.0),
          pelvis=(px, py - k.hold_kept * drop, pz + k.hips_forward[1]))


@dataclass(frozen=True)
class Grab:
    """``grab`` from standing: a quick step or a lunge forward under a two-handed reach."""

    tempo: tuple[float, float] = (0.9, 1.2)
    step: tuple[float, float] = (0.3, 0.55)
    """Length of a step ..."""
    lunge: tuple[float, float] = (0.65, 0.9)
    """... and of a lunge."""
    start: float = 0.04
    """The front foot leaves this long after the start ..."""
    out: Vec = (0.20, 0.12)
    """... and lands after the first plus the second times the distance ..."""
    out_lift: Vec = (0.05, 0.04)
    """... clearing the first plus the second times the distance ..."""
    out_pitch: Vec = (0.15, -0.1)
    """... toes pitched so at the top (step, lunge)."""
    reach_after: float = 0.02
    """The hands are furthest out this long after it lands ..."""
    hold: tuple[float, float] = (0.07, 0.11)
    """... and close after this."""
    weight: Vec = (0.6, 0.58)
    """The body is this fraction of the way over the front foot as it lands (step, lunge)."""
    back_chance: float = 0.6
    """Chance that a lunge recovers backwards into the old stance (else the rear foot comes up) ..."""
    back_after: float = 0.06
    """... the front foot leaving this long after the hands close ..."""
    back: Vec = (0.22, 0.1)
    """... taking the first plus the second times the distance ..."""
    back_lift: float = 0.05
    """... clearing this height."""
    follow_after: float = 0.04
    """Else the rear foot leaves this long after full reach ..."""
    follow: Vec = (0.18, 0.12)
    """... taking the first plus the second times the distance ..."""
    follow_lift: Vec = (0.04, 0.04)
    """... clearing the first plus the second times the distance."""
    settle: float = 0.10
    """From the last foot down to the end."""
    forward: Vec = (0.74, 1.0)
    """The hands reach this far ahead (step, lunge) ..."""
    forward_scatter: float = 0.02
    """... give or take this standard deviation ..."""
    step_height: tuple[float, float] = (1.24, 1.36)
    """... at this height for a step ..."""
    lunge_height: tuple[float, float] = (1.28, 1.40)
    """... or a lunge."""
    lean: Vec = (0.28, 0.58)
    """The trunk pitches this much at full reach (step, lunge) ..."""
    drop: Vec = (0.04, 0.14)
    """... and the hips drop this much."""
    live_from: float = 0.25
    """The grab is live from this fraction of the way out ..."""
    live_after: float = 0.04
    """... to this long after the hands close."""


GRAB = Grab()


def grab(p: Runner, *, lunge: bool, k: Grab = GRAB) -> None:
    """From standing: a quick step (``lunge`` False) or a lunge forward, grabbing with both hands."""
    rng = p.rng
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    stand = p.take_guard("stand")
    b0 = p.body.copy()
    lead = "l" if rng.random() < 0.5 else "r"
    rear = other(lead)
    strong = rear  # the hand opposite the stepping foot reaches farther
    i = 1 if lunge else 0  # (step, lunge) knobs
    d = rng.uniform(*k.lunge) if lunge else rng.uniform(*k.step)
    b1 = moved_body(b0, 0.0, d)
    ta0 = t0 + k.start / sp
    ta1 = ta0 + (k.out[0] + k.out[1] * d) / sp
    t_out = ta1 + k.reach_after / sp
    t_hold = t_out + rng.uniform(*k.hold) / sp
    home = p.feet[lead].copy()
    p.swing(lead, ta0, ta1, p.stance_foot(lead, b1, stand), height=k.out_lift[0] + k.out_lift[1] * d, pitch=k.out_pitch[i])
    # the weight goes over the stepping foot as it lands
    p.body_key(ta1, b0 + k.weight[i] * (b1 - b0))
    if lunge and rng.random() < k.back_chance:  # recover backwards into the old stance
        tb0 = t_hold + k.back_after / sp
        tb1 = tb0 + (k.back[0] + k.back[1] * d) / sp
        p.swing(lead, tb0, tb1, home, height=k.back_lift)
        end = b0
    else:  # the rear foot comes up beside the front one
        tb0 = t_out + k.follow_after / sp
        tb1 = tb0 + (k.follow[0] + k.follow[1] * d) / sp
        p.swing(rear, tb0, tb1, p.stance_foot(rear, b1, stand), height=k.follow_lift[0] + k.follow_lift[1] * d)
        end = b1
    t_end = tb1 + k.settle / sp
    _reach_keys(p, t0, t_out, t_hold, tb1, forward=k.forward[i] + rng.normal(0.0, k.forward_scatter),
                height=rng.uniform(*k.lunge_height) if lunge else rng.uniform(*k.step_height), strong=strong,
                lean=k.lean[i], drop=k.drop[i], stand=stand)
    p.body_key(t_end, end, rest=True)
    p.body = end
    p.set_pose(t_end, stand)
    p.pose = stand
    side = "left" if strong == "l" else "right"
    p.finish(t_end, "catch", "attack", (), part=f"{side}_hand", targets=("upper_torso",), directions=("front",),
             active=(ta0 + k.live_from * (t_out - ta0), t_hold + k.live_after / sp))


@dataclass(frozen=True)
class WalkGrab:
    """``walk_grab``: from a walk, a braking step forward with the right foot under a grab, the left closing."""

    duration: tuple[float, float] = (0.8, 1.0)
    """How long the action takes, seconds."""
    right_at: float = 0.42
    """The right foot plants at this fraction of it ..."""
    right_lift: float = 0.6
    """... lifted this fraction of the gait's lift ..."""
    left_at: float = 0.8
    """... the left closes at this fraction ..."""
    left_leave: float = 0.22
    """... leaving at least this long before (even after a slow walk's long contact) ..."""
    left_after: float = 0.03
    """... but not before this long after the right lands ..."""
    left_lift: float = 0.5
    """... lifted this fraction."""
    reach_after: float = 0.03
    """The hands are furthest out this long after the right foot lands ..."""
    hold: tuple[float, float] = (0.07, 0.11)
    """... and close after this ..."""
    back_early: float = 0.08
    """... back in the standing carriage this long before the end."""
    forward: float = 0.82
    """The hands reach this far ahead ..."""
    forward_scatter: float = 0.02
    """... give or take this standard deviation ..."""
    height: tuple[float, float] = (1.22, 1.34)
    """... at this height."""
    lean: float = 0.3
    """The trunk pitches this much at full reach ..."""
    drop: float = 0.05
    """... and the hips drop this much."""
    live_from: float = 0.25
    """The grab is live from this fraction of the way out ..."""
    live_after: float = 0.04
    """... to this long after the hands close."""


WALK_GRAB = WalkGrab()


def walk_grab(p: Runner, k: WalkGrab = WALK_GRAB) -> None:
    """From a walk: a braking step forward with the right foot under a two-handed grab, the left closes."""
    rng = p.rng
    p.begin(still=False)
    t0 = p.t
    v0 = p.speed
    g = gait_at(v0)
    D = p.at_frame(t0 + rng.uniform(*k.duration)) - t0
    path = Path(p.body, D, v0, 0.0, brake=True)
    end = path.at(1.0)
    stand = p.take_guard("stand")
    t_r = t0 + k.right_at * D
    rball = p.stance_foot("r", end, stand)
    _place(p, "r", t_r, rball[:3], float(rball[3]), None, g, lift=k.right_lift * g.lift)
    t_l = t0 + k.left_at * D
    lball = p.stance_foot("l", end, stand)
    last = p.last["l"]  # it lifts in time to close, even after a slow walk's long contact
    t_off = max(min(last.t + last.contact, t_l - k.left_leave), t_r + k.left_after)
    _place(p, "l", t_l, lball[:3], float(lball[3]), t_off, g, lift=k.left_lift * g.lift)
    for s_ in (0.25, 0.5, 0.75):
        p.body_key(t0 + s_ * D, path.at(s_), vel=tuple(path.velocity(s_)))
    t_end = p.at_frame(t0 + D)
    t_out = t_r + k.reach_after
    t_hold = t_out + rng.uniform(*k.hold)
    _reach_keys(p, t0, t_out, t_hold, t_end - k.back_early, forward=k.forward + rng.normal(0.0, k.forward_scatter),
                height=rng.uniform(*k.height), strong="l", lean=k.lean, drop=k.drop, stand=stand)
    p.body_key(t_end, end, rest=True)
    p.body = end
    p.speed = 0.0
    p.set_pose(t_end, stand)
    p.pose = stand
    p.finish(t_end, "catch", "attack", (), part="left_hand", targets=("upper_torso",), directions=("front",),
             active=(t0 + k.live_from * (t_out - t0), t_hold + k.live_after))


@dataclass(frozen=True)
class Approach:
    """``step_forward`` ... ``step_right``: one step and the other foot closing beside it, upright."""

    tempo: tuple[float, float] = (0.95, 1.2)
    start: float = 0.04
    """The first foot leaves this long after the start ..."""
    first: Vec = (0.22, 0.16)
    """... taking the first plus the second times the distance ..."""
    first_lift: Vec = (0.05, 0.05)
    """... clearing the first plus the second times the distance; ..."""
    gap: float = 0.03
    """... the second leaves this long after it lands ..."""
    second: Vec = (0.18, 0.10)
    """... taking the first plus the second times the distance ..."""
    second_lift: Vec = (0.04, 0.04)
    """... clearing the first plus the second times the distance."""
    settle: float = 0.08
    """From the second foot down to the end."""
    weight_shift: float = 0.2
    """While a foot is up the hips go this fraction of the way to the standing foot ..."""
    sink: float = 0.012
    """... and this much down."""
    weight: float = 0.6
    """Between the steps the body is this fraction of the way to its new place."""


APPROACH = Approach()


def approach(p: Runner, way: str, distance: float, k: Approach = APPROACH) -> None:
    """One step ``way`` and the other foot closing beside it, upright, from standing to standing."""
    rng = p.rng
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g0 = p.pose
    stand = p.take_guard("stand")
    ux, uz = STEP_WAYS[way]
    b0 = p.body.copy()
    b1 = moved_body(b0, ux * distance, uz * distance)
    first = {"left": "l", "right": "r"}.get(way) or ("l" if rng.random() < 0.5 else "r")
    second = other(first)
    ta0 = t0 + k.start / sp
    ta1 = ta0 + (k.first[0] + k.first[1] * distance) / sp
    tb0 = ta1 + k.gap / sp
    tb1 = tb0 + (k.second[0] + k.second[1] * distance) / sp
    t_end = tb1 + k.settle / sp
    px, py, pz = g0.pelvis
    fx = g0.lfoot[0] if second == "l" else g0.rfoot[0]
    p.key(0.5 * (ta0 + ta1), pelvis=(px + k.weight_shift * (fx - px), py - k.sink, pz))  # towards the standing foot
    p.swing(first, ta0, ta1, p.stance_foot(first, b1, stand), height=k.first_lift[0] + k.first_lift[1] * distance)
    p.body_key(0.5 * (ta1 + tb0), b0 + k.weight * (b1 - b0))
    fx = stand.lfoot[0] if first == "l" else stand.rfoot[0]
    p.key(0.5 * (tb0 + tb1), pelvis=(px + k.weight_shift * (fx - px), py - k.sink, pz))
    p.swing(second, tb0, tb1, p.stance_foot(second, b1, stand), height=k.second_lift[0] + k.second_lift[1] * distance)
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, stand)
    p.pose = stand
    p.finish(t_end, f"step_{way}", "transition", ("step", way))
