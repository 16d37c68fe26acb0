"""Running around: walking, running and sprinting, turns, stops, dodges, catches, stumbles and falls.

Every locomotion action is one stride of ``gait.cycle`` (from a touchdown of
the left foot to the next), so boundaries between them are left touchdowns at
speed (single support when running, double support when walking); starts,
stops and everything done from standing begin and end with both feet
planted and the body still, as in the fighting libraries.  A fall trips
forward onto the knees and hands and ends lying on the front; ``get_up``
pushes up from there.  Grabs from a standstill or a walk and short steps
forward, back and aside are in ``chase``.  The take's programme picks actions
by what is left of a quota, among those possible at the current gait, and
turns back towards the middle of the floor.

Each action's choreography is a frozen dataclass of its knobs (ours, tuned by
eye), in the units of ``reactions``: seconds, metres in the body frame, radians
in ``poses.Pose``'s channels; ``s`` is 1 for the left, -1 for the right; a pair
``(lo, hi)`` is the range of a uniform draw.  Speeds are in m/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import chase
from . import footwork as fw
from .gait import (BRAKE, RUN, SPRINT, WALK, Footstep, Path, Runner, _footstep, _place, cut_limit, cycle, gait_at,
                   stride_time, turn_limit)
from .performer import body_to_world
from .poses import RUNNING_POSES, KeyPose, Vec, mirror_x
from .skeleton import TOE

__all__ = ["RUN", "SPRINT", "WALK", "Runner", "new_performer", "perform"]

def _sync_feet(p: Runner) -> None:
    """After actions from standing (which move feet by ``swing``), take the planted feet as footsteps."""
    for s in ("l", "r"):
        p.last[s] = Footstep(p.tracks[f"{s}foot"].last_time, p.feet[s][:3].copy(), float(p.feet[s][3]))
    # standing, both feet stay down until the first stride lifts them


def locomote(p: Runner, kind: str, speed: float, turn: float = 0.0) -> None:
    """A cycle of walking, running or sprinting (accelerating or slowing into ``speed``)."""
    start = not p.moving
    if start:
        _sync_feet(p)
    p.t = p.begin(still=start)
    t = cycle(p, speed, turn, start=start)
    p.finish(t, kind, "transition", (), still=False)


def braking_speed(v0: float, fits, floor: float = 1.0) -> float:
    """The fastest end speed for a stride from ``v0`` (no faster than 0.97 v0, no slower than braking at
    ``BRAKE`` allows) at which ``fits(v1, duration)`` holds; the slowest allowed if none does."""
    slowest = max(v0 - BRAKE * stride_time(v0, v0), min(floor, v0))
    for v1 in np.linspace(0.97 * v0, slowest, 24):
        if fits(v1, stride_time(v0, v1)):
            return float(v1)
    return float(slowest)


def sharpest_turn(v0: float) -> float:
    """The sharpest turn (rad) one stride from ``v0`` can make, braking as hard as it may."""
    v1 = braking_speed(v0, lambda v1, T: False)
    return turn_limit(v0, v1)


def turn_running(p: Runner, angle: float) -> float:
    """A curved stride: the heading changes by ``angle`` as far as grip allows (``gait.turn_limit``),
    braking in the stride as much as the turn needs (a sharp turn at speed comes out slower).
    Returns the turn made."""
    v0 = p.speed
    v1 = braking_speed(v0, lambda v1, T: turn_limit(v0, v1, T) >= abs(angle))
    made = float(np.clip(angle, -turn_limit(v0, v1), turn_limit(v0, v1)))
    p.begin(still=False)
    t = cycle(p, v1, made)
    p.finish(t, "turn", "transition", ("left" if angle > 0 else "right",), still=False)
    return made


@dataclass(frozen=True)
class Dodge:
    """``dodge``: a cut sideways off the line on the run, leaning away, then on parallel."""

    shift: tuple[float, float] = (0.45, 0.75)
    """How far sideways the line moves."""
    slowest: float = 0.7
    """The dodge sheds speed down to this fraction of it, no further."""
    lean_spine: Vec = (0.15, 0.3)
    """The lean: chest pitched forward and rolled into the cut (times ``-s``) ..."""
    lean_pelvis: Vec = (0.1, 0.15)
    """... pelvis pitched forward and rolled (times ``-s``) ..."""
    lean_at: float = 0.5
    """... deepest at this fraction of the stride pair."""


DODGE = Dodge()


def dodge(p: Runner, side: str, k: Dodge = DODGE) -> None:
    """Cut sideways off the line while running, leaning away, then carry on parallel.

    The cut is one hard plant (at most ``gait.CUT_G`` sideways): at a sprint the stride is too short
    to shift far, so the dodge sheds speed (longer strides) until it can."""
    s = 1.0 if side == "left" else -1.0
    want = p.rng.uniform(*k.shift)
    v0 = p.speed
    v1 = braking_speed(v0, lambda v1, T: cut_limit(T) >= want, floor=k.slowest * v0)
    p.begin(still=False)
    t = cycle(p, v1, 0.0, s * want,
               upper={"spine": (k.lean_spine[0], -s * k.lean_spine[1], 0.0),
                      "pelvis_rot": (0.0, k.lean_pelvis[0], -s * k.lean_pelvis[1])}, upper_at=k.lean_at)
    p.finish(t, "dodge", "defence", (side,), still=False, covers=("upper_torso", "lower_torso"), directions=("front",))


@dataclass(frozen=True)
class Catch:
    """``catch``: both hands reach out and grab on the run (``aim`` rad to the left, > 0, or right)."""

    reach: float = 0.62
    """The hands reach this far in front ..."""
    reach_per_aim: float = 0.4
    """... farther by this times the aim (the turning shoulders carry them out) ..."""
    height: float = 1.25
    """... at this height ..."""
    apart: float = 0.16
    """... this far either side of the line ..."""
    close_per_aim: float = 0.12
    """... closer by this times the aim (they close in on what they aim at)."""
    pole: Vec = (0.6, -1.0, -0.4)
    """The left elbow out and down (the right one mirrored)."""
    twist_per_aim: float = 0.35
    """Aimed: the chest twists by this times the aim ..."""
    hips_per_aim: float = 0.15
    """... the pelvis turns by this times it ..."""
    hip_pitch: Vec = (0.05, 0.3)
    """... pitched forward by the first plus the second times the gait's lean ..."""
    head_pitch: float = -0.05
    """... the head up a little, turned by the aim."""
    slow: float = 0.85
    """The grab's stride pair ends at this fraction of the speed."""
    reach_at: float = 0.5
    """The reach is furthest at this fraction of the stride pair."""
    closing: float = 0.62
    """The hands close at this fraction of it (following their targets by ``closing_w``) ..."""
    closing_w: float = 0.9
    back: float = 0.95
    """... and are back in the running carriage at this fraction."""
    live: float = 0.2
    """The grab is live from this fraction (the hands on their way out) until they close."""


CATCH = Catch()


def catch(p: Runner, aim: float = 0.0, k: Catch = CATCH) -> None:
    """Reach out with both hands and grab, on the run: straight ahead, or ``aim`` rad to the left (> 0)
    or right (< 0), the trunk and head turning to it and the reach a little longer.

    The grab is live from when the hands are on their way out (a fifth of the stride pair) until
    they close: a runaway met sooner, nearer, is grabbed sooner (live only from 0.38, the hands
    passed through a runaway within 1.2 m before the grab counted)."""
    p.begin(still=False)
    t0 = p.t
    g = gait_at(p.speed)
    T = p.at_frame(t0 + 2.0 / g.cadence) - t0
    c, s_ = np.cos(aim), np.sin(aim)
    z = k.reach + k.reach_per_aim * abs(aim)  # the turning shoulders carry the hands farther out

    def aimed(x: float) -> tuple[float, float, float]:  # body frame: x to the left, z ahead, turned by ``aim``
        return (x * c + z * s_, k.height, -x * s_ + z * c)

    w = k.apart - k.close_per_aim * abs(aim)  # the hands close in on what they aim at
    reach = {"lhand_body": aimed(w), "rhand_body": aimed(-w), "lhand_w": [1.0], "rhand_w": [1.0],
             "lpole": k.pole, "rpole": mirror_x(k.pole)}
    if aim:  # the shoulders and the look turn to the grab, the hips a little
        reach.update(spine=(g.lean, 0.0, k.twist_per_aim * aim),
                     pelvis_rot=(k.hips_per_aim * aim, k.hip_pitch[0] + k.hip_pitch[1] * g.lean, 0.0),
                     head=(k.head_pitch, aim, 0.0, 1.0))
    # the reach starts from the running carriage (weights held at 0 until now: a weight key left to
    # interpolate from the last catch would drift the fists forward over every stride in between) and
    # is back in it before the stride ends
    p.rest(t0, lhand_body=reach["lhand_body"], rhand_body=reach["rhand_body"], lhand_w=[0.0], rhand_w=[0.0])
    t = cycle(p, p.speed * k.slow, 0.0, upper=reach, upper_at=k.reach_at)
    for s in ("l", "r"):
        p.key(t0 + k.closing * T, **{f"{s}hand_w": [k.closing_w]})
        p.rest(t0 + k.back * T, **{f"{s}hand_w": [0.0]})
    p.finish(t, "catch", "attack", (), still=False, part="right_hand" if aim <= 0 else "left_hand",
             targets=("upper_torso",), directions=("front",), active=(t0 + k.live * T, t0 + k.closing * T))


@dataclass(frozen=True)
class Stumble:
    """``stumble``: a trip, the trunk pitched forward, arms out, quick short steps, the run slower."""

    slow: float = 0.6
    """The run picks up at this fraction of the speed ..."""
    veer: float = 0.2
    """... veering by this standard deviation, rad ..."""
    hurry: float = 0.85
    """... the stride pair this fraction of the gait's ..."""
    short: float = 0.8
    """... its steps this fraction as long."""
    arm: Vec = (0.30, -0.05, 0.25)
    """The left hand flung out, down and forward, chest frame (the right one mirrored)."""
    pitch: float = 0.55
    """The chest pitched forward ..."""
    roll: float = 0.1
    """... rolled at random by this standard deviation ..."""
    head: Vec = (-0.3, 0.6)
    """... the head up to look ahead, and how much it looks to the front ..."""
    at: float = 0.5
    """... all deepest at this fraction of the stride pair."""


STUMBLE = Stumble()


def stumble(p: Runner, k: Stumble = STUMBLE) -> None:
    """Trip: the trunk pitches forward, arms fly out, quick short steps, and the run picks up slower."""
    p.begin(still=False)
    v = p.speed
    arms = {"lhand": k.arm, "rhand": mirror_x(k.arm)}
    t = cycle(p, v * k.slow, p.rng.normal(0.0, k.veer), duration=k.hurry * 2.0 / gait_at(v).cadence, step_scale=k.short,
               upper={"spine": (k.pitch, p.rng.normal(0.0, k.roll), 0.0), "head": (k.head[0], 0.0, 0.0, k.head[1]), **arms},
               upper_at=k.at)
    p.finish(t, "stumble", "reaction", (), still=False)


STOP_BRACE = KeyPose(spine=(-0.04, 0.0, 0.0), pelvis_rot=(0.0, -0.02, 0.0), head=(0.05, 0.0, 0.0, 1.0))
"""As the right foot plants: trunk braced back a little, chin in (the hips: ``Stop.brace_hips``)."""


@dataclass(frozen=True)
class Stop:
    """``stop``: brake and stand, a long braking step with the right foot, the left closing beside it."""

    distance: float = 3.2
    """The stop takes this many metres' worth of seconds at the speed (distance / speed) ..."""
    slowest: float = 0.5
    """... counting a speed of at least this ..."""
    duration: tuple[float, float] = (0.9, 1.4)
    """... kept between these, seconds."""
    right_at: float = 0.5
    """The right foot plants at this fraction of it ..."""
    right_lift: float = 0.7
    """... lifted this fraction of the gait's lift ..."""
    left_at: float = 0.85
    """... the left closes at this fraction ..."""
    left_lift: float = 0.6
    """... lifted this fraction."""
    brace: KeyPose = STOP_BRACE
    """The key pose (default ``STOP_BRACE``)."""
    brace_hips: Vec = (0.02, 0.02)
    """As the right foot plants, the hips this much below the gait's stance height and back."""


STOP = Stop()


def stop(p: Runner, k: Stop = STOP) -> None:
    """Brake and stand: a long braking step with the right foot, the left closes beside it."""
    p.begin(still=False)
    t0 = p.t
    v0 = p.speed
    g = gait_at(v0)
    D = p.at_frame(t0 + float(np.clip(k.distance / max(v0, k.slowest), *k.duration))) - t0
    path = Path(p.body, D, v0, 0.0, brake=True)
    end = path.at(1.0)
    stand = p.take_guard("stand")
    rball = p.stance_foot("r", end, stand)
    lball = p.stance_foot("l", end, stand)
    t_r = t0 + k.right_at * D
    _place(p, "r", t_r, rball[:3], float(rball[3]), None, g, lift=k.right_lift * g.lift)
    t_l = t0 + k.left_at * D
    _place(p, "l", t_l, lball[:3], float(lball[3]), None, g, lift=k.left_lift * g.lift)
    for s_ in (0.25, 0.5, 0.75):
        p.body_key(t0 + s_ * D, path.at(s_), vel=tuple(path.velocity(s_)))
    t_end = p.at_frame(t0 + D)
    p.key(t_r, pelvis=(0.0, g.stance_h - k.brace_hips[0], -k.brace_hips[1]), **k.brace.channels())
    p.body_key(t_end, end, rest=True)
    p.body = end
    p.speed = 0.0
    p.set_pose(t_end, stand)
    p.pose = stand
    p.finish(t_end, "stop", "transition", ())


def stand(p: Runner, duration: float) -> None:
    """Stand still (breathing, shifting the weight): the running library's guard."""
    rec = fw.guard_hold(p, duration)
    p.records[-1] = type(rec)(rec.start, rec.end, "stand", "transition")


SIDE_STEP = (0.4, 0.6)
"""Range of a side step from standing, metres ..."""
SIDE_STEP_LEAN = (0.05, 0.2)
"""... leaning forward by the first, away by the second (``footwork.step``'s lean)."""


def side_step(p: Runner, side: str) -> None:
    fw.step(p, side, p.rng.uniform(*SIDE_STEP), base="side_step", category="defence", modifiers=(side,),
            lean=(SIDE_STEP_LEAN[0], (-SIDE_STEP_LEAN[1] if side == "left" else SIDE_STEP_LEAN[1]), 0.0),
            fields={"covers": ("upper_torso", "lower_torso"), "directions": ("front",)})


@dataclass(frozen=True)
class TurnInPlace:
    """``turn`` from standing: round on the spot in two steps, the foot on the side turned to first."""

    tempo: tuple[float, float] = (0.9, 1.15)
    first_start: float = 0.05
    """The first foot leaves this long after the start (not scaled by the tempo) ..."""
    first: float = 0.35
    """... and lands this long after it ..."""
    first_lift: float = 0.06
    """... clearing this height; ..."""
    second_start: float = 0.03
    """... the second leaves this long after (not scaled) ..."""
    second: float = 0.32
    """... lands this long after the first did (not scaled) ..."""
    second_lift: float = 0.05
    """... clearing this height."""
    settle: float = 0.12
    """From the second foot down to the end."""


TURN_IN_PLACE = TurnInPlace()


def turn_in_place(p: Runner, angle: float, k: TurnInPlace = TURN_IN_PLACE) -> None:
    """Turn round on the spot in two steps (from standing)."""
    sp = p.rng.uniform(*k.tempo)
    t0 = p.begin()
    g = p.take_guard()
    b1 = np.array([p.body[0], p.body[1], p.body[2] + angle])
    first = "l" if angle > 0 else "r"
    second = fw.other(first)
    t1 = t0 + k.first / sp
    p.swing(first, t0 + k.first_start, t1, p.stance_foot(first, b1, g), height=k.first_lift)
    p.body_key(t1, 0.5 * (p.body + b1))
    t2 = t1 + k.second
    p.swing(second, t1 + k.second_start, t2, p.stance_foot(second, b1, g), height=k.second_lift)
    t_end = t2 + k.settle
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, g)
    p.pose = g
    p.finish(t_end, "turn", "transition", ("left" if angle > 0 else "right",))


def new_performer(rng: np.random.Generator, fps: float) -> Runner:
    return Runner(fps, rng, RUNNING_POSES["stand"], guards=dict(RUNNING_POSES), guard="stand")





def _ball_for_ankle(body: np.ndarray, x: float, ankle_y: float, z: float, yaw: float, pitch: float) -> np.ndarray:
    """Foot state (ball, yaw, pitch) whose ankle is at body-frame (x, ankle_y, z)."""
    c, s = np.cos(pitch), np.sin(pitch)
    toe = np.array(TOE)
    rel = np.array([toe[0], c * toe[1] - s * toe[2], s * toe[1] + c * toe[2]])
    ankle = body_to_world(body, (x, ankle_y, z))
    cy, sy = np.cos(body[2] + yaw), np.sin(body[2] + yaw)
    rel = np.array([cy * rel[0] + sy * rel[2], rel[1], -sy * rel[0] + cy * rel[2]])
    return np.r_[ankle + rel, body[2] + yaw, pitch]


_KNEEL_ANKLE = 0.16
"""Ankle height kneeling or lying face down, toes tucked under (foot pitch ``_KNEEL_PITCH``)."""
_KNEEL_PITCH = 1.3
"""Pitch of a foot with its toes tucked under, rad."""


PRONE_FALL_CATCHING = KeyPose(pelvis=(0.0, 0.86, 0.05), pelvis_rot=(0.0, 0.35, 0.0), spine=(0.45, 0.0, 0.0),
                              head=(-0.4, 0, 0, 0.8))
"""As the right foot catches: pitching forward, head up (the fists: ``ProneFall.catching_fist``)."""
PRONE_FALL_LUNGED = KeyPose(pelvis=(0.0, 0.66, 0.05), pelvis_rot=(0.0, 0.55, 0.0), spine=(0.35, 0.0, 0.0))
"""Just after the lunge lands: going down."""
PRONE_FALL_KNEELING = KeyPose(pelvis=(0.0, 0.55, -0.02), pelvis_rot=(0.0, 0.55, 0.0), spine=(0.35, 0.0, 0.0),
                              head=(-0.5, 0, 0, 0.5))
"""On the knees and hands."""
PRONE_FALL_PLANKED = KeyPose(pelvis=(0.0, 0.42, -0.25), pelvis_rot=(0.0, 1.15, 0.0), spine=(0.15, 0.0, 0.0),
                             head=(-0.6, 0, 0, 0.3))
"""A plank on the hands, legs out behind."""
PRONE_FALL_LYING = KeyPose(pelvis=(0.0, 0.125, -0.30), pelvis_rot=(0.0, 1.47, 0.0), spine=(0.0, 0.0, 0.0))
"""Flat on the front (the head: ``ProneFall.lying_head``)."""


@dataclass(frozen=True)
class ProneFall:
    """``fall`` at speed: a stumbling step, a lunge, down on the knees and hands, flat on the front."""

    knees: float = 0.30
    """From the end of a stride pair to the knees down ..."""
    plank: float = 0.30
    """... to a plank on the hands ..."""
    prone: float = 0.35
    """... to flat on the front ..."""
    lie: tuple[float, float] = (0.35, 0.6)
    """... and lying still."""
    veer: float = 0.15
    """The fall veers by this standard deviation, rad."""
    catch_at: float = 0.42
    """The right foot catches and lands short at this fraction of the stride pair ..."""
    catch_short: float = 0.8
    """... this fraction of the way it would have gone ..."""
    catch_lift: float = 0.6
    """... lifted this fraction of the gait's lift; ..."""
    lunge_at: float = 0.9
    """... the left lunges to save it, landing at this fraction ..."""
    lunge_width: float = 0.12
    """... this far to the side ..."""
    lunge_lift: float = 0.5
    """... lifted this fraction of the gait's lift."""
    catching: KeyPose = PRONE_FALL_CATCHING
    """The key pose (default ``PRONE_FALL_CATCHING``)."""
    catching_fist: Vec = (0.1, 0.3, 0.3)
    """As the right foot catches, the left fist thrown out, up and forward (the right one mirrored)."""
    lunged: KeyPose = PRONE_FALL_LUNGED
    """The key pose (default ``PRONE_FALL_LUNGED``)."""
    lunged_after: float = 0.05
    kneel_x: float = 0.11
    """Kneeling: the left knee this far to the left (the right one mirrored) ..."""
    kneel_z: float = -0.46
    """... the ankle this far behind the body frame ..."""
    kneel_yaw: float = 0.5
    """... yawed out by this times its x ..."""
    kneel_early: float = 0.02
    """... down this long before the knees, the right one ``right_late`` later ..."""
    right_late: float = 0.04
    kneel_leave: float = 0.12
    """... leaving at least this long before (even when its stride's contact is long) ..."""
    kneel_lift: float = 0.06
    """... clearing this height ..."""
    kneel_toe_off: float = 0.9
    kneel_still: float = 0.04
    """... still from this long after the knees are down."""
    hand_x: float = 2.3
    """The hands go down this many times the knee's x out ..."""
    hand_from: Vec = (0.35, 0.45)
    """... from this height and forward ..."""
    hand_to: Vec = (0.05, 0.48)
    """... to the floor there ..."""
    hand_early: float = 0.1
    """... this long before the knees."""
    kneeling: KeyPose = PRONE_FALL_KNEELING
    """The key pose (default ``PRONE_FALL_KNEELING``)."""
    flat_x: float = 0.12
    """Lying: the left foot this far to the left (the right one mirrored) ..."""
    flat_z: float = -1.21
    """... the ankle this far behind the body frame ..."""
    flat_yaw: float = 0.8
    """... yawed out by this times its x; ..."""
    legs_out: float = 0.06
    """... the legs go out behind from this long after the knees ..."""
    legs_lift: float = 0.05
    """... clearing this height."""
    planked: KeyPose = PRONE_FALL_PLANKED
    """The key pose (default ``PRONE_FALL_PLANKED``)."""
    prone_hand: Vec = (2.6, 0.06, 0.42)
    """Flat: the hands by the head, this many times the foot's x out, this high, this far forward ..."""
    prone_pole: Vec = (8.0, 0.0, -0.6)
    """... the elbows out (x times the foot's x) and back."""
    lying: KeyPose = PRONE_FALL_LYING
    """The key pose (default ``PRONE_FALL_LYING``)."""
    lying_head: Vec = (-0.25, 1.1)
    """Flat: the head up a little and turned to a side at random."""


PRONE_FALL = ProneFall()


def fall(p: Runner, k: ProneFall = PRONE_FALL) -> None:
    """Trip at speed: a stumbling step, a lunge, down on the knees and hands, and flat on the front."""
    p.begin(still=False)
    t0 = p.t
    v = p.speed
    g = gait_at(v)
    T = 2.0 / g.cadence
    t_knee = t0 + T + k.knees
    t_plank = t_knee + k.plank
    t_prone = t_plank + k.prone
    t_end = p.at_frame(t_prone + p.rng.uniform(*k.lie))
    path = Path(p.body, t_knee - t0, v, 0.0, p.rng.normal(0.0, k.veer))
    # the right foot catches and lands short, the left lunges to save it
    t_r = t0 + k.catch_at * T
    ball, yaw = _footstep(path, (t_r - t0) / path.T * k.catch_short, g.contact, -1.0, g.width)
    _place(p, "r", t_r, ball, yaw, None, g, lift=k.catch_lift * g.lift)
    t_l = t0 + k.lunge_at * T
    ball, yaw = _footstep(path, (t_l - t0) / path.T, g.contact, 1.0, k.lunge_width)
    _place(p, "l", t_l, ball, yaw, None, g, lift=k.lunge_lift * g.lift)
    for frac in (0.3, 0.6):
        p.body_key(t0 + frac * path.T, path.at(frac), vel=tuple(path.velocity(frac)))
    end = path.at(1.0)
    p.body_key(t_knee, end, rest=True)
    p.body = end
    pose = p.pose
    p.key(t_r, lhand=np.array(pose.lhand) + k.catching_fist, rhand=np.array(pose.rhand) + mirror_x(k.catching_fist),
          **k.catching.channels())
    p.key(t_l + k.lunged_after, **k.lunged.channels())
    # knees down: shins along the floor behind, toes tucked; hands take the floor ahead
    for s, x in (("l", k.kneel_x), ("r", -k.kneel_x)):
        late = k.right_late if s == "r" else 0.0
        kneel = _ball_for_ankle(end, x, _KNEEL_ANKLE, k.kneel_z, x * k.kneel_yaw, _KNEEL_PITCH)
        t_down = t_knee - k.kneel_early + late
        last = p.last[s]  # the foot leaves in time to kneel, even when its stride's contact is long (slow)
        _place(p, s, t_down, kneel[:3], float(kneel[3]), min(last.t + last.contact, t_down - k.kneel_leave), g,
               lift=k.kneel_lift, toe_off=k.kneel_toe_off)
        p.feet[s] = kneel
        p.tracks[f"{s}foot"].rest(t_knee + k.kneel_still + late, kneel)
        # the fists leave the running carriage only now (a weight left to interpolate from an earlier
        # catch would drift them forward over every stride since)
        p.rest(t_l, **{f"{s}hand_body": (x * k.hand_x, k.hand_from[0], k.hand_from[1]), f"{s}hand_w": [0.0]})
        p.key(t_knee - k.hand_early, **{f"{s}hand_w": [1.0], f"{s}hand_body": (x * k.hand_x, k.hand_to[0], k.hand_to[1])})
    p.key(t_knee, **k.kneeling.channels())
    # flat on the front, head turned, hands by the head, legs out behind
    # the legs go out behind first (a plank on the hands), then the body lowers to the floor
    for s, x in (("l", k.flat_x), ("r", -k.flat_x)):
        late = k.right_late if s == "r" else 0.0
        flat = _ball_for_ankle(end, x, _KNEEL_ANKLE, k.flat_z, x * k.flat_yaw, _KNEEL_PITCH)
        p.swing(s, t_knee + k.legs_out + late, t_plank + late, flat, height=k.legs_lift, pitch=0.0)
    p.key(t_plank, **k.planked.channels())
    for s, x in (("l", k.flat_x), ("r", -k.flat_x)):
        p.rest(t_prone, **{f"{s}hand_body": (x * k.prone_hand[0], k.prone_hand[1], k.prone_hand[2]), f"{s}hand_w": [1.0],
                           f"{s}pole": (x * k.prone_pole[0], k.prone_pole[1], k.prone_pole[2])})
    p.rest(t_prone, **k.lying.channels(),
           head=(k.lying_head[0], k.lying_head[1] * (1 if p.rng.random() < 0.5 else -1), 0.0, 0.0))
    p.speed = 0.0
    p.lying = "prone"
    p.finish(t_end, "fall", "reaction", ())


PRONE_GET_UP_PUSHED = KeyPose(pelvis=(0.0, 0.40, -0.27), pelvis_rot=(0.0, 1.10, 0.0), spine=(0.10, 0.0, 0.0),
                              head=(-0.3, 0.0, 0.0, 0.6))
"""Pushed up on straight arms."""
PRONE_GET_UP_KNEELING = KeyPose(pelvis=(0.0, 0.53, -0.05), pelvis_rot=(0.0, 0.80, 0.0), spine=(0.1, 0.0, 0.0),
                                head=(-0.4, 0.0, 0.0, 0.8))
"""On the knees, hands still down."""
PRONE_GET_UP_STEPPED = KeyPose(pelvis=(0.0, 0.60, 0.0), pelvis_rot=(0.0, 0.55, 0.0), spine=(0.25, 0.0, 0.0))
"""On one knee, the left foot forward (the hands: ``ProneGetUp.stepped_w``)."""
PRONE_GET_UP_RISEN = KeyPose(pelvis=(0.0, 0.93, 0.02), pelvis_rot=(0.0, 0.12, 0.0), spine=(0.08, 0.0, 0.0),
                             head=(0.0, 0.0, 0.0, 1.0))
"""Standing, still bent a little."""


@dataclass(frozen=True)
class ProneGetUp:
    """``get_up`` from flat on the front: push up, knees under, one foot forward, stand."""

    push: float = 0.50
    """From the start to pushed up on the hands ..."""
    knees: float = 0.45
    """... to the knees under ..."""
    foot: float = 0.40
    """... to the left foot forward ..."""
    rise: float = 0.50
    """... to standing ..."""
    end: float = 0.30
    """... and still."""
    hands_at: float = 0.2
    """The hands come under the shoulders this long after the start ..."""
    hand: Vec = (0.24, 0.05, 0.25)
    """... the left one there, body frame (the right one mirrored)."""
    pushed: KeyPose = PRONE_GET_UP_PUSHED
    """The key pose (default ``PRONE_GET_UP_PUSHED``)."""
    kneel_x: float = 0.11
    """Kneeling: the left knee this far to the left (the right one mirrored) ..."""
    kneel_z: float = -0.52
    """... the ankle this far behind the body frame ..."""
    kneel_yaw: float = 0.5
    """... yawed out by this times its x; ..."""
    kneel_early: float = 0.05
    """... the left foot comes in from this long before pushed up ..."""
    right_late: float = 0.08
    """... the right this much later ..."""
    kneel_lift: float = 0.05
    """... clearing this height."""
    kneeling: KeyPose = PRONE_GET_UP_KNEELING
    """The key pose (default ``PRONE_GET_UP_KNEELING``)."""
    forward: float = 0.10
    """The body frame ends this far ahead of where it lay."""
    foot_after: float = 0.12
    """The left foot steps forward from this long after the knees ..."""
    foot_lift: float = 0.12
    """... clearing this height."""
    stepped: KeyPose = PRONE_GET_UP_STEPPED
    """The key pose (default ``PRONE_GET_UP_STEPPED``)."""
    stepped_w: float = 0.4
    """On one knee the hands leave the floor (following their targets by this much)."""
    risen: KeyPose = PRONE_GET_UP_RISEN
    """The key pose (default ``PRONE_GET_UP_RISEN``)."""
    right_after: float = 0.12
    """The right foot comes up from this long after the left is forward ..."""
    right_until: float = 0.1
    """... to this long after standing ..."""
    right_lift: float = 0.08
    """... clearing this height."""
    body_still: float = 0.1
    """The body frame stays where it lay until this long after the knees are under."""


PRONE_GET_UP = ProneGetUp()


def get_up(p: Runner, k: ProneGetUp = PRONE_GET_UP) -> None:
    """From flat on the front: push up, knees under, one foot forward, stand."""
    t0 = p.begin()
    b = p.body.copy()
    stand_pose = p.take_guard("stand")
    t_push = t0 + k.push
    t_knees = t_push + k.knees
    t_foot = t_knees + k.foot
    t_rise = t_foot + k.rise
    t_end = t_rise + k.end
    for s, x in (("l", k.hand[0]), ("r", -k.hand[0])):
        p.key(t0 + k.hands_at, **{f"{s}hand_body": (x, k.hand[1], k.hand[2])})
    p.key(t_push, **k.pushed.channels())
    for s, x in (("l", k.kneel_x), ("r", -k.kneel_x)):
        late = k.right_late if s == "r" else 0.0
        kneel = _ball_for_ankle(b, x, _KNEEL_ANKLE, k.kneel_z, x * k.kneel_yaw, _KNEEL_PITCH)
        p.swing(s, t_push - k.kneel_early + late, t_knees + late, kneel, height=k.kneel_lift, pitch=0.0)
    p.key(t_knees, **k.kneeling.channels())
    b1 = fw.moved_body(b, 0.0, k.forward)
    lfoot = p.stance_foot("l", b1, stand_pose)
    p.swing("l", t_knees + k.foot_after, t_foot, lfoot, height=k.foot_lift)
    p.key(t_foot, **k.stepped.channels(), lhand_w=[k.stepped_w], rhand_w=[k.stepped_w])
    p.key(t_rise, **k.risen.channels(), lhand_w=[0.0], rhand_w=[0.0])
    p.swing("r", t_foot + k.right_after, t_rise + k.right_until, p.stance_foot("r", b1, stand_pose), height=k.right_lift)
    p.body_key(t_knees + k.body_still, b, rest=True)
    p.body_key(t_rise, b1)
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, stand_pose)
    p.pose = stand_pose
    p.lying = None
    p.finish(t_end, "get_up", "reaction", ())


# ---- the take ---------------------------------------------------------------------------

QUOTA: dict[str, int] = {
    "walk": 10, "run": 30, "sprint": 15, "turn": 12, "stop": 5, "stand": 5, "side_step": 4,
    "dodge": 8, "catch": 9, "stumble": 4, "fall": 1, "grab": 6, "walk_grab": 3,
    "step_forward": 3, "step_back": 3, "step_left": 2, "step_right": 2,
}
"""About how many of each one take performs (about 125 actions in 90 s; steering adds turns).
``catch`` is the grab on the run, ``grab`` from standing (a step or a lunge), ``walk_grab`` from a
walk (all three are ``catch`` actions); ``step_*`` the short steps from standing."""
_STEPS = ("step_forward", "step_back", "step_left", "step_right")
_STANDING = ("stand", "side_step", "grab", *_STEPS)
"""What needs the runner standing still (a stop first)."""
_ARENA = 8.0
"""Metres: beyond this distance from the middle the runner turns back."""
_HOME = 0.6
"""Beyond this fraction of ``_ARENA`` every drift and turn steers towards the middle."""
RUNNING = 2.2
"""Speeds from this up are running (a dodge, a catch, a stumble or a fall is possible), m/s ..."""
SPRINTING = 4.6
"""... and from this up sprinting (no walk, no stop straight from it)."""
SPEED = {"walk": (1.25, 1.55), "run": (3.2, 3.8), "sprint": (5.7, 6.3)}
"""Range of the speed of each gait, m/s."""
STAND = (0.3, 1.1)
"""Range of a stand between actions, seconds ..."""
FIRST_STAND = (0.8, 1.4)
"""... of the stand the take opens with ..."""
LAST_STAND = (0.6, 1.2)
"""... and of the one it ends with."""
BUDGET = 4
"""Actions tried per action of the quota before the take gives up (against bad luck only)."""
GO_ON = 0.05
"""Weight of going on at the same gait (walk, run, sprint, turn) beside what is left of its quota ..."""
OTHER = 0.01
"""... and of anything else."""
STOP_FOR_STANDING = 0.2
"""A stop weighs this times what is left to do standing still."""
TURN_BACK = 3.0
"""Heading out of the floor (more than ``TURN_BACK_ANGLE`` from home): a turn weighs this much more."""
TURN_BACK_ANGLE = 1.2
UNLIMITED = 3.2
"""A limit on ``_homeward`` above pi: the whole heading difference."""
DRIFT = 0.3
"""Near the edge, a stride drifts towards the middle by at most this (rad) ..."""
DRIFT_SCATTER = 0.08
"""... elsewhere at random by this standard deviation."""
RUN_TURN = (0.7, 1.2)
"""The sharpest turn asked of a stride when sprinting, and when running or walking, rad ..."""
RUN_TURN_LEAST = 0.5
"""... and the least."""
SLOWEST_BEFORE_TURN = 2.6
"""A stride slowing for a turn too sharp at the speed goes no slower than this, m/s ..."""
SLOWING = 0.4
"""... and slows by up to this more than it must, at random."""
STANDING_TURN = (0.8, 2.6)
"""Range of a turn on the spot, rad ..."""
STANDING_TURN_LEAST = 0.6
"""... and the least (towards the middle)."""
STRAIGHT_CATCH = 0.34
"""Chance of a catch straight ahead ..."""
CATCH_AIM = (0.26, 0.61)
"""... else aimed this far to a side, rad (15-35 degrees)."""
LUNGE_GRAB = 0.45
"""Chance that a grab from standing is a lunge (else a step)."""
SHORT_STEP = (0.3, 0.8, 0.6)
"""A short step from standing is at least the first long, at most the second forward or back, the
third aside, metres."""


def _options(p: Runner) -> list[str]:
    if not p.moving:
        return ["stand", "side_step", "turn", "walk", "run", "grab", *_STEPS]
    if p.speed < RUNNING:
        return ["walk", "run", "turn", "stop", "walk_grab"]
    if p.speed < SPRINTING:
        return ["run", "sprint", "walk", "turn", "stop", "dodge", "catch", "stumble", "fall"]
    return ["sprint", "run", "turn", "dodge", "catch", "stumble", "fall"]


def _homeward(p: Runner, limit: float) -> float:
    """A heading change towards the middle of the floor, at most ``limit`` rad."""
    pos = p.body[:2]
    want = np.arctan2(-pos[0], -pos[1])
    diff = float((want - p.body[2] + np.pi) % (2 * np.pi) - np.pi)
    return float(np.clip(diff, -limit, limit))


def perform(p: Runner, scale: float = 1.0, progress: object = None) -> None:
    """One take of running around: a walk, runs and sprints that turn back inside the floor, with the rest."""
    rng = p.rng
    quota = {k: max(1, round(n * scale)) for k, n in QUOTA.items()}
    total = sum(quota.values())
    stand(p, rng.uniform(*FIRST_STAND))
    quota["stand"] -= 1
    last = "stand"
    budget = BUDGET * total  # the choices favour what is left to do; this only guards against bad luck
    while sum(max(q, 0) for q in quota.values()) > 0 and budget > 0:
        budget -= 1
        opts = [o for o in _options(p) if not (o == "stand" and last == "stand")]
        # what is left of the quota decides; going on at the same gait is always possible
        w = np.array([max(quota[o], 0) + (GO_ON if o in ("walk", "run", "sprint", "turn") else OTHER) for o in opts])
        if "stop" in opts:  # what is left to do standing still needs a stop first
            w[opts.index("stop")] += STOP_FOR_STANDING * sum(max(quota[k], 0) for k in _STANDING)
        if (p.moving and np.hypot(*p.body[:2]) > _ARENA and "turn" in opts
                and abs(_homeward(p, UNLIMITED)) > TURN_BACK_ANGLE):
            w[opts.index("turn")] += TURN_BACK  # heading out of the floor: turn back
        name = opts[int(rng.choice(len(opts), p=w / w.sum()))]
        _perform_one(p, name)
        quota[name] -= 1
        last = name
        if callable(progress):
            progress(min(total - sum(max(q, 0) for q in quota.values()), total), total)
    if p.moving:
        if p.speed > SPRINTING:
            locomote(p, "run", rng.uniform(*SPEED["run"]))
        stop(p)
    stand(p, rng.uniform(*LAST_STAND))


def _perform_one(p: Runner, name: str) -> None:
    rng = p.rng
    far = np.hypot(*p.body[:2]) > _HOME * _ARENA
    drift = _homeward(p, DRIFT) if far else rng.normal(0.0, DRIFT_SCATTER)
    if name in ("walk", "run", "sprint"):
        # one draw for each gait, in this order, whichever is used (the rng stream depends on it)
        speed = {"walk": rng.uniform(*SPEED["walk"]), "run": rng.uniform(*SPEED["run"]),
                 "sprint": rng.uniform(*SPEED["sprint"])}[name]
        locomote(p, name, speed, drift)
    elif name == "turn":
        if p.moving:
            limit = RUN_TURN[0] if p.speed > SPRINTING else RUN_TURN[1]
            ang = _homeward(p, limit) if far else rng.uniform(RUN_TURN_LEAST, limit) * rng.choice([-1.0, 1.0])
            if abs(ang) < RUN_TURN_LEAST:
                ang = RUN_TURN_LEAST * (1.0 if ang >= 0 else -1.0)
            while sharpest_turn(p.speed) < abs(ang):  # too sharp at this speed: a slowing stride first
                v = max(p.speed - BRAKE * stride_time(p.speed, p.speed), SLOWEST_BEFORE_TURN)
                locomote(p, "run", rng.uniform(v, min(v + SLOWING, p.speed)))
            turn_running(p, ang)
        else:
            ang = _homeward(p, STANDING_TURN[1]) if far else rng.uniform(*STANDING_TURN) * rng.choice([-1.0, 1.0])
            if abs(ang) < STANDING_TURN_LEAST:
                ang = STANDING_TURN_LEAST * (1.0 if ang >= 0 else -1.0)
            turn_in_place(p, ang)
    elif name == "stop":
        stop(p)
    elif name == "stand":
        stand(p, rng.uniform(*STAND))
    elif name == "side_step":
        side_step(p, "left" if rng.random() < 0.5 else "right")
    elif name == "dodge":
        dodge(p, "left" if rng.random() < 0.5 else "right")
    elif name == "catch":  # straight ahead, or 15-35 degrees to either side
        catch(p, 0.0 if rng.random() < STRAIGHT_CATCH else rng.uniform(*CATCH_AIM) * rng.choice([-1.0, 1.0]))
    elif name == "grab":
        chase.grab(p, lunge=rng.random() < LUNGE_GRAB)
    elif name == "walk_grab":
        chase.walk_grab(p)
    elif name in _STEPS:
        way = name.removeprefix("step_")
        far = SHORT_STEP[1] if way in ("forward", "back") else SHORT_STEP[2]
        chase.approach(p, way, rng.uniform(SHORT_STEP[0], far))
    elif name == "stumble":
        stumble(p)
    elif name == "fall":
        fall(p)
        get_up(p)
