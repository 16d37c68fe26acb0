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
"""

from __future__ import annotations

import numpy as np

from . import chase
from . import footwork as fw
from .gait import (BRAKE, RUN, SPRINT, WALK, Footstep, Path, Runner, _footstep, _place, cut_limit, cycle, gait_at,
                   stride_time, turn_limit)
from .performer import body_to_world
from .poses import RUNNING_POSES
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


def dodge(p: Runner, side: str) -> None:
    """Cut sideways off the line while running, leaning away, then carry on parallel.

    The cut is one hard plant (at most ``gait.CUT_G`` sideways): at a sprint the stride is too short
    to shift far, so the dodge sheds speed (longer strides) until it can."""
    s = 1.0 if side == "left" else -1.0
    want = p.rng.uniform(0.45, 0.75)
    v0 = p.speed
    v1 = braking_speed(v0, lambda v1, T: cut_limit(T) >= want, floor=0.7 * v0)
    p.begin(still=False)
    t = cycle(p, v1, 0.0, s * want,
               upper={"spine": (0.15, -s * 0.3, 0.0), "pelvis_rot": (0.0, 0.1, -s * 0.15)}, upper_at=0.5)
    p.finish(t, "dodge", "defence", (side,), still=False, covers=("upper_torso", "lower_torso"), directions=("front",))


def catch(p: Runner, aim: float = 0.0) -> None:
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
    z = 0.62 + 0.4 * abs(aim)  # the turning shoulders carry the hands farther out

    def aimed(x: float) -> tuple[float, float, float]:  # body frame: x to the left, z ahead, turned by ``aim``
        return (x * c + z * s_, 1.25, -x * s_ + z * c)

    w = 0.16 - 0.12 * abs(aim)  # the hands close in on what they aim at
    reach = {"lhand_body": aimed(w), "rhand_body": aimed(-w), "lhand_w": [1.0], "rhand_w": [1.0],
             "lpole": (0.6, -1.0, -0.4), "rpole": (-0.6, -1.0, -0.4)}
    if aim:  # the shoulders and the look turn to the grab, the hips a little
        reach.update(spine=(g.lean, 0.0, 0.35 * aim), pelvis_rot=(0.15 * aim, 0.05 + 0.3 * g.lean, 0.0),
                     head=(-0.05, aim, 0.0, 1.0))
    # the reach starts from the running carriage (weights held at 0 until now: a weight key left to
    # interpolate from the last catch would drift the fists forward over every stride in between) and
    # is back in it before the stride ends
    p.rest(t0, lhand_body=reach["lhand_body"], rhand_body=reach["rhand_body"], lhand_w=[0.0], rhand_w=[0.0])
    t = cycle(p, p.speed * 0.85, 0.0, upper=reach, upper_at=0.5)
    for s in ("l", "r"):
        p.key(t0 + 0.62 * T, **{f"{s}hand_w": [0.9]})
        p.rest(t0 + 0.95 * T, **{f"{s}hand_w": [0.0]})
    p.finish(t, "catch", "attack", (), still=False, part="right_hand" if aim <= 0 else "left_hand",
             targets=("upper_torso",), directions=("front",), active=(t0 + 0.2 * T, t0 + 0.62 * T))


def stumble(p: Runner) -> None:
    """Trip: the trunk pitches forward, arms fly out, quick short steps, and the run picks up slower."""
    p.begin(still=False)
    v = p.speed
    arms = {"lhand": (0.30, -0.05, 0.25), "rhand": (-0.30, -0.05, 0.25)}
    t = cycle(p, v * 0.6, p.rng.normal(0.0, 0.2), duration=0.85 * 2.0 / gait_at(v).cadence, step_scale=0.8,
               upper={"spine": (0.55, p.rng.normal(0.0, 0.1), 0.0), "head": (-0.3, 0.0, 0.0, 0.6), **arms}, upper_at=0.5)
    p.finish(t, "stumble", "reaction", (), still=False)


def stop(p: Runner) -> None:
    """Brake and stand: a long braking step with the right foot, the left closes beside it."""
    p.begin(still=False)
    t0 = p.t
    v0 = p.speed
    g = gait_at(v0)
    D = p.at_frame(t0 + float(np.clip(3.2 / max(v0, 0.5), 0.9, 1.4))) - t0
    path = Path(p.body, D, v0, 0.0, brake=True)
    end = path.at(1.0)
    stand = p.take_guard("stand")
    rball = p.stance_foot("r", end, stand)
    lball = p.stance_foot("l", end, stand)
    t_r = t0 + 0.5 * D
    _place(p, "r", t_r, rball[:3], float(rball[3]), None, g, lift=0.7 * g.lift)
    t_l = t0 + 0.85 * D
    _place(p, "l", t_l, lball[:3], float(lball[3]), None, g, lift=0.6 * g.lift)
    for s_ in (0.25, 0.5, 0.75):
        p.body_key(t0 + s_ * D, path.at(s_), vel=tuple(path.velocity(s_)))
    t_end = p.at_frame(t0 + D)
    p.key(t_r, spine=(-0.04, 0.0, 0.0), pelvis=(0.0, g.stance_h - 0.02, -0.02), pelvis_rot=(0.0, -0.02, 0.0),
          head=(0.05, 0.0, 0.0, 1.0))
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


def side_step(p: Runner, side: str) -> None:
    fw.step(p, side, p.rng.uniform(0.4, 0.6), base="side_step", category="defence", modifiers=(side,),
            lean=(0.05, (-0.2 if side == "left" else 0.2), 0.0),
            fields={"covers": ("upper_torso", "lower_torso"), "directions": ("front",)})


def turn_in_place(p: Runner, angle: float) -> None:
    """Turn round on the spot in two steps (from standing)."""
    sp = p.rng.uniform(0.9, 1.15)
    t0 = p.begin()
    g = p.take_guard()
    b1 = np.array([p.body[0], p.body[1], p.body[2] + angle])
    first = "l" if angle > 0 else "r"
    second = fw.other(first)
    t1 = t0 + 0.35 / sp
    p.swing(first, t0 + 0.05, t1, p.stance_foot(first, b1, g), height=0.06)
    p.body_key(t1, 0.5 * (p.body + b1))
    t2 = t1 + 0.32
    p.swing(second, t1 + 0.03, t2, p.stance_foot(second, b1, g), height=0.05)
    t_end = t2 + 0.12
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
"""Ankle height kneeling or lying face down, toes tucked under (foot pitch 1.3)."""


def fall(p: Runner) -> None:
    """Trip at speed: a stumbling step, a lunge, down on the knees and hands, and flat on the front."""
    p.begin(still=False)
    t0 = p.t
    v = p.speed
    g = gait_at(v)
    T = 2.0 / g.cadence
    t_knee = t0 + T + 0.30
    t_plank = t_knee + 0.30
    t_prone = t_plank + 0.35
    t_end = p.at_frame(t_prone + p.rng.uniform(0.35, 0.6))
    path = Path(p.body, t_knee - t0, v, 0.0, p.rng.normal(0.0, 0.15))
    # the right foot catches and lands short, the left lunges to save it
    t_r = t0 + 0.42 * T
    ball, yaw = _footstep(path, (t_r - t0) / path.T * 0.8, g.contact, -1.0, g.width)
    _place(p, "r", t_r, ball, yaw, None, g, lift=0.6 * g.lift)
    t_l = t0 + 0.9 * T
    ball, yaw = _footstep(path, (t_l - t0) / path.T, g.contact, 1.0, 0.12)
    _place(p, "l", t_l, ball, yaw, None, g, lift=0.5 * g.lift)
    for frac in (0.3, 0.6):
        p.body_key(t0 + frac * path.T, path.at(frac), vel=tuple(path.velocity(frac)))
    end = path.at(1.0)
    p.body_key(t_knee, end, rest=True)
    p.body = end
    pose = p.pose
    p.key(t_r, pelvis_rot=(0.0, 0.35, 0.0), spine=(0.45, 0.0, 0.0), pelvis=(0.0, 0.86, 0.05),
          lhand=np.array(pose.lhand) + (0.1, 0.3, 0.3), rhand=np.array(pose.rhand) + (-0.1, 0.3, 0.3), head=(-0.4, 0, 0, 0.8))
    p.key(t_l + 0.05, pelvis=(0.0, 0.66, 0.05), pelvis_rot=(0.0, 0.55, 0.0), spine=(0.35, 0.0, 0.0))
    # knees down: shins along the floor behind, toes tucked; hands take the floor ahead
    for s, x in (("l", 0.11), ("r", -0.11)):
        kneel = _ball_for_ankle(end, x, _KNEEL_ANKLE, -0.46, x * 0.5, 1.3)
        t_down = t_knee - 0.02 + (0.04 if s == "r" else 0.0)
        last = p.last[s]  # the foot leaves in time to kneel, even when its stride's contact is long (slow)
        _place(p, s, t_down, kneel[:3], float(kneel[3]), min(last.t + last.contact, t_down - 0.12), g,
               lift=0.06, toe_off=0.9)
        p.feet[s] = kneel
        p.tracks[f"{s}foot"].rest(t_knee + 0.04 + (0.04 if s == "r" else 0.0), kneel)
        # the fists leave the running carriage only now (a weight left to interpolate from an earlier
        # catch would drift them forward over every stride since)
        p.rest(t_l, **{f"{s}hand_body": (x * 2.3, 0.35, 0.45), f"{s}hand_w": [0.0]})
        p.key(t_knee - 0.1, **{f"{s}hand_w": [1.0], f"{s}hand_body": (x * 2.3, 0.05, 0.48)})
    p.key(t_knee, pelvis=(0.0, 0.55, -0.02), pelvis_rot=(0.0, 0.55, 0.0), spine=(0.35, 0.0, 0.0), head=(-0.5, 0, 0, 0.5))
    # flat on the front, head turned, hands by the head, legs out behind
    # the legs go out behind first (a plank on the hands), then the body lowers to the floor
    for s, x in (("l", 0.12), ("r", -0.12)):
        flat = _ball_for_ankle(end, x, _KNEEL_ANKLE, -1.21, x * 0.8, 1.3)
        p.swing(s, t_knee + 0.06 + (0.04 if s == "r" else 0.0), t_plank + (0.04 if s == "r" else 0.0), flat,
                height=0.05, pitch=0.0)
    p.key(t_plank, pelvis=(0.0, 0.42, -0.25), pelvis_rot=(0.0, 1.15, 0.0), spine=(0.15, 0.0, 0.0), head=(-0.6, 0, 0, 0.3))
    for s, x in (("l", 0.12), ("r", -0.12)):
        p.rest(t_prone, **{f"{s}hand_body": (x * 2.6, 0.06, 0.42), f"{s}hand_w": [1.0],
                           f"{s}pole": (x * 8.0, 0.0, -0.6)})
    p.rest(t_prone, pelvis=(0.0, 0.125, -0.30), pelvis_rot=(0.0, 1.47, 0.0), spine=(0.0, 0.0, 0.0),
           head=(-0.25, 1.1 * (1 if p.rng.random() < 0.5 else -1), 0.0, 0.0))
    p.speed = 0.0
    p.lying = "prone"
    p.finish(t_end, "fall", "reaction", ())


def get_up(p: Runner) -> None:
    """From flat on the front: push up, knees under, one foot forward, stand."""
    t0 = p.begin()
    b = p.body.copy()
    stand_pose = p.take_guard("stand")
    t_push = t0 + 0.50
    t_knees = t_push + 0.45
    t_foot = t_knees + 0.40
    t_rise = t_foot + 0.50
    t_end = t_rise + 0.30
    for s, x in (("l", 0.24), ("r", -0.24)):
        p.key(t0 + 0.2, **{f"{s}hand_body": (x, 0.05, 0.25)})
    p.key(t_push, pelvis=(0.0, 0.40, -0.27), pelvis_rot=(0.0, 1.10, 0.0), spine=(0.10, 0.0, 0.0), head=(-0.3, 0.0, 0.0, 0.6))
    for s, x in (("l", 0.11), ("r", -0.11)):
        kneel = _ball_for_ankle(b, x, _KNEEL_ANKLE, -0.52, x * 0.5, 1.3)
        p.swing(s, t_push - 0.05 + (0.08 if s == "r" else 0.0), t_knees + (0.08 if s == "r" else 0.0), kneel, height=0.05, pitch=0.0)
    p.key(t_knees, pelvis=(0.0, 0.53, -0.05), pelvis_rot=(0.0, 0.80, 0.0), spine=(0.1, 0.0, 0.0), head=(-0.4, 0.0, 0.0, 0.8))
    b1 = fw.moved_body(b, 0.0, 0.10)
    lfoot = p.stance_foot("l", b1, stand_pose)
    p.swing("l", t_knees + 0.12, t_foot, lfoot, height=0.12)
    p.key(t_foot, pelvis=(0.0, 0.60, 0.0), pelvis_rot=(0.0, 0.55, 0.0), spine=(0.25, 0.0, 0.0), lhand_w=[0.4], rhand_w=[0.4])
    p.key(t_rise, pelvis=(0.0, 0.93, 0.02), pelvis_rot=(0.0, 0.12, 0.0), spine=(0.08, 0.0, 0.0), head=(0.0, 0.0, 0.0, 1.0),
          lhand_w=[0.0], rhand_w=[0.0])
    p.swing("r", t_foot + 0.12, t_rise + 0.1, p.stance_foot("r", b1, stand_pose), height=0.08)
    p.body_key(t_knees + 0.1, b, rest=True)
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


def _options(p: Runner) -> list[str]:
    if not p.moving:
        return ["stand", "side_step", "turn", "walk", "run", "grab", *_STEPS]
    if p.speed < 2.2:
        return ["walk", "run", "turn", "stop", "walk_grab"]
    if p.speed < 4.6:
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
    stand(p, rng.uniform(0.8, 1.4))
    quota["stand"] -= 1
    last = "stand"
    budget = 4 * total  # the choices favour what is left to do; this only guards against bad luck
    while sum(max(q, 0) for q in quota.values()) > 0 and budget > 0:
        budget -= 1
        opts = [o for o in _options(p) if not (o == "stand" and last == "stand")]
        # what is left of the quota decides; going on at the same gait is always possible
        w = np.array([max(quota[o], 0) + (0.05 if o in ("walk", "run", "sprint", "turn") else 0.01) for o in opts])
        if "stop" in opts:  # what is left to do standing still needs a stop first
            w[opts.index("stop")] += 0.2 * sum(max(quota[k], 0) for k in _STANDING)
        if p.moving and np.hypot(*p.body[:2]) > _ARENA and "turn" in opts and abs(_homeward(p, 3.2)) > 1.2:
            w[opts.index("turn")] += 3.0  # heading out of the floor: turn back
        name = opts[int(rng.choice(len(opts), p=w / w.sum()))]
        _perform_one(p, name)
        quota[name] -= 1
        last = name
        if callable(progress):
            progress(min(total - sum(max(q, 0) for q in quota.values()), total), total)
    if p.moving:
        if p.speed > 4.6:
            locomote(p, "run", rng.uniform(3.2, 3.8))
        stop(p)
    stand(p, rng.uniform(0.6, 1.2))


def _perform_one(p: Runner, name: str) -> None:
    rng = p.rng
    far = np.hypot(*p.body[:2]) > 0.6 * _ARENA
    drift = _homeward(p, 0.3) if far else rng.normal(0.0, 0.08)
    if name in ("walk", "run", "sprint"):
        speed = {"walk": rng.uniform(1.25, 1.55), "run": rng.uniform(3.2, 3.8), "sprint": rng.uniform(5.7, 6.3)}[name]
        locomote(p, name, speed, drift)
    elif name == "turn":
        if p.moving:
            limit = 0.7 if p.speed > 4.6 else 1.2
            ang = _homeward(p, limit) if far else rng.uniform(0.5, limit) * rng.choice([-1.0, 1.0])
            if abs(ang) < 0.5:
                ang = 0.5 * (1.0 if ang >= 0 else -1.0)
            while sharpest_turn(p.speed) < abs(ang):  # too sharp at this speed: a slowing stride first
                v = max(p.speed - BRAKE * stride_time(p.speed, p.speed), 2.6)
                locomote(p, "run", rng.uniform(v, min(v + 0.4, p.speed)))
            turn_running(p, ang)
        else:
            ang = _homeward(p, 2.6) if far else rng.uniform(0.8, 2.6) * rng.choice([-1.0, 1.0])
            if abs(ang) < 0.6:
                ang = 0.6 * (1.0 if ang >= 0 else -1.0)
            turn_in_place(p, ang)
    elif name == "stop":
        stop(p)
    elif name == "stand":
        stand(p, rng.uniform(0.3, 1.1))
    elif name == "side_step":
        side_step(p, "left" if rng.random() < 0.5 else "right")
    elif name == "dodge":
        dodge(p, "left" if rng.random() < 0.5 else "right")
    elif name == "catch":  # straight ahead, or 15-35 degrees to either side
        catch(p, 0.0 if rng.random() < 0.34 else rng.uniform(0.26, 0.61) * rng.choice([-1.0, 1.0]))
    elif name == "grab":
        chase.grab(p, lunge=rng.random() < 0.45)
    elif name == "walk_grab":
        chase.walk_grab(p)
    elif name in _STEPS:
        way = name.removeprefix("step_")
        far = 0.8 if way in ("forward", "back") else 0.6
        chase.approach(p, way, rng.uniform(0.3, far))
    elif name == "stumble":
        stumble(p)
    elif name == "fall":
        fall(p)
        get_up(p)
