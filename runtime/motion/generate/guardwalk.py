"""Footwork over several steps in guard: advances, retreats, side shuffles, diagonals, walking in guard.

A fighter in a capture session does not only take single steps: he advances
and retreats with two to five quick steps, shuffles sideways, walks in guard
to a new spot.  Every action here is one such run of steps, recorded as the
base tag ``walk`` with the way it goes (``forward``, ``back``, ``left``,
``right``, or two of them for a diagonal).  The body keeps its heading (the
fighter faces the front whichever way he moves), the guard stays up, and the
action starts and ends, like every fighting action, in a recurring guard
with a still moment on both feet.

Two kinds of footwork:

* ``advance``: the step-and-drag of boxers and fencers, repeated.  The foot
  nearer the way of travel steps, the other follows, the stance never
  changes and the feet never cross.  Short quick steps are a shuffle; long
  ones cover ground fast.
* ``walk_in_guard``: alternating (passing) steps forward or back, the gloves
  or the blade held in front in a squarer guard while walking, the last step
  closing into the stance.  An odd number of steps changes the lead foot
  (orthodox <-> southpaw, right <-> left foot forward).

Feet move only while lifted (single support); while down a foot is still,
its heel rising before it leaves the floor and turning on its ball where the
stance asks.  The body moves without stopping between the first lift and the
last landing, so the analyzer finds no still moment inside a walk.

The knobs of each kind are a frozen dataclass (ours, tuned by eye), in seconds
at tempo 1 and metres; ``random_walk``'s odds and ranges are named constants.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..annotations import ActionAnnotation
from .footwork import moved_body, other
from .performer import Performer, body_to_world
from .poses import Pose, Vec
from .skeleton import BALL_HEIGHT

_D = float(np.sqrt(0.5))
WAYS: dict[str, tuple[float, float]] = {
    "forward": (0.0, 1.0), "back": (0.0, -1.0), "left": (1.0, 0.0), "right": (-1.0, 0.0),
    "forward_left": (_D, _D), "forward_right": (-_D, _D), "back_left": (_D, -_D), "back_right": (-_D, -_D),
}
"""Ways a walk goes, as body-frame floor directions (x left, z forward)."""

_DOUBLE = 0.04
"""Seconds: the shortest moment on both feet between two swings (no flight, however quick)."""
_ANKLE = 0.13
"""The ball of a flat foot is this far in front of its ankle, metres."""
_AUTO = float("nan")
_PLANTED = (0.0, 0.0, 0.0, _AUTO, _AUTO)
"""Velocity and acceleration of a foot key whose ball is still on the floor (yaw and heel free)."""
SWING_PROFILE = ((0.3, 0.22, 0.75, 0.55), (0.65, 0.7, 0.8, 0.1))
"""Keys of a lifted foot: (fraction of the swing's time, fraction of the way, fraction of the
clearance, toe pitch; the second pitch is averaged with the landing's)."""
HEEL_MARGIN = 0.02
"""The heel starts to rise only if that leaves at least this long before the foot lifts."""
LEAN_ROLL = 0.6
"""The trunk rolls into a sideways walk by this times its lean."""


def modifiers(way: str) -> tuple[str, ...]:
    """The tags of a way: ``forward_left`` -> (``forward``, ``left``)."""
    return tuple(way.split("_"))


def _foot_at(body: np.ndarray, x: float, z: float, yaw: float, heel: float) -> np.ndarray:
    p = body_to_world(body, (x, BALL_HEIGHT, z))
    return np.array([p[0], p[1], p[2], body[2] + yaw, heel])


def _stride(p: Performer, side: str, t_lift: float, t_land: float, target: np.ndarray, *, height: float,
            toe_off: float = 0.45, heel_from: float | None = None) -> None:
    """Lift a planted foot (heel first, from ``heel_from``) at ``t_lift`` and put it down flat at ``target``."""
    tr = p.tracks[f"{side}foot"]
    start = p.feet[side].copy()
    if heel_from is not None and heel_from > tr.last_time + 1e-3 and heel_from < t_lift - HEEL_MARGIN:
        tr.rest(heel_from, start)
    up = start.copy()
    up[4] = max(start[4], toe_off)
    tr.key(t_lift, up, vel=_PLANTED, acc=_PLANTED)
    span = t_land - t_lift
    for frac, along, rise, pitch in SWING_PROFILE:
        pos = start + along * (target - start)
        pos[1] = max(start[1], target[1]) + rise * height
        pos[4] = pitch if frac < 0.5 else 0.5 * pitch + 0.5 * target[4]
        tr.key(t_lift + frac * span, pos)
    tr.rest(t_land, target)
    p.feet[side] = np.asarray(target, float).copy()


def _pivot_planted(p: Performer, side: str, t0: float, t1: float, yaw: float, heel: float) -> None:
    """Turn a planted foot on its ball to ``yaw`` and set its heel lift, from ``t0`` to ``t1``."""
    tr = p.tracks[f"{side}foot"]
    start = p.feet[side].copy()
    end = start.copy()
    end[3], end[4] = yaw, heel
    if t0 > tr.last_time + 1e-3:
        tr.rest(t0, start)
    tr.rest(t1, end)
    p.feet[side] = end


def _pelvis(p: Performer, t: float, pose: Pose, support: str, *, shift: float, drop: float) -> None:
    """The pelvis moved ``shift`` of the way over the ``support`` foot (half that along) and ``drop`` lower."""
    px, py, pz = pose.pelvis
    fx, fz = (pose.lfoot if support == "l" else pose.rfoot)[:2]
    p.key(t, pelvis=(px + shift * (fx - px), py - drop, pz + 0.5 * shift * (fz - pz)))


def _lean(pose: Pose, ux: float, uz: float, amount: float) -> tuple[float, float, float]:
    """The guard's spine leaning a little into the way of travel (pitch forward, roll aside)."""
    return (pose.spine[0] + amount * uz, pose.spine[1] - LEAN_ROLL * amount * ux, pose.spine[2])


@dataclass(frozen=True)
class Advance:
    """``advance``: the step-and-drag repeated, the stance kept."""

    tempo: tuple[float, float] = (0.85, 1.2)
    spread: tuple[float, float] = (0.9, 1.1)
    """Each step is this fraction of the length asked."""
    start: float = 0.03
    """The first foot leaves this long after the start."""
    first: Vec = (0.10, 0.13)
    """The foot nearer the way swings for the first plus the second times the step ..."""
    first_lift: Vec = (0.04, 0.05)
    """... clearing the first plus the second times the step ..."""
    first_toe_off: float = 0.2
    """... its heel up this much as it leaves; ..."""
    gap: float = 0.035
    """... the other leaves at least this long after it lands (and ``_DOUBLE``) ..."""
    second: Vec = (0.09, 0.10)
    """... swings for the first plus the second times the step ..."""
    second_lift: Vec = (0.03, 0.04)
    """... clearing the first plus the second times the step ..."""
    second_toe_off: float = 0.25
    """... its heel up this much as it leaves."""
    first_shift: Vec = (0.18, 0.004)
    """While the first foot is up the hips go this fraction over the other and this much down ..."""
    second_shift: Vec = (0.12, 0.012)
    """... and while the second is."""
    body_share: float = 0.97
    """The body is this fraction of the way at the end of each step but the last."""
    lean: float = 0.04
    """The trunk leans this much into the way of travel."""
    pause: float = 0.04
    """Between steps the feet are both down at least this long (and ``_DOUBLE``)."""
    settle: float = 0.08
    """From the last foot down to the end."""


ADVANCE = Advance()


def advance(p: Performer, way: str, steps: int, length: float, *, speed: float | None = None,
            k: Advance = ADVANCE) -> ActionAnnotation:
    """Step-and-drag ``steps`` times, ``length`` metres each, the way ``way`` goes; the stance is kept."""
    sp = speed or p.tempo(*k.tempo)
    t0 = p.begin()
    g0 = p.pose
    g1 = p.take_guard()
    ux, uz = WAYS[way]
    proj = {s: ux * f[0] + uz * f[1] for s, f in (("l", g0.lfoot), ("r", g0.rfoot))}
    first = max(proj, key=proj.__getitem__)
    second = other(first)
    b0 = p.body.copy()
    lengths = length * p.rng.uniform(*k.spread, steps)
    along = np.cumsum(lengths)
    t = t0 + k.start / sp
    prev = b0
    end_of_swing = t
    for i in range(steps):
        d = float(lengths[i])
        bk = moved_body(b0, ux * along[i], uz * along[i])
        a = (k.first[0] + k.first[1] * d) / sp
        b = (k.second[0] + k.second[1] * d) / sp
        gap = max(k.gap / sp, _DOUBLE)
        t_a1 = t + a
        t_b0 = t_a1 + gap
        t_b1 = t_b0 + b
        _pelvis(p, 0.5 * (t + t_a1), g0, second, shift=k.first_shift[0], drop=k.first_shift[1])
        _stride(p, first, t, t_a1, p.stance_foot(first, bk, g0), height=k.first_lift[0] + k.first_lift[1] * d,
                toe_off=k.first_toe_off)
        p.body_key(t_a1, prev + 0.5 * (bk - prev))
        _pelvis(p, 0.5 * (t_b0 + t_b1), g0, first, shift=k.second_shift[0], drop=k.second_shift[1])
        _stride(p, second, t_b0, t_b1, p.stance_foot(second, bk, g1 if i == steps - 1 else g0),
                height=k.second_lift[0] + k.second_lift[1] * d, toe_off=k.second_toe_off)
        if i < steps - 1:
            p.body_key(t_b1, prev + k.body_share * (bk - prev))
        p.key(t_b1, spine=_lean(g0, ux, uz, k.lean))
        prev = bk
        end_of_swing = t_b1
        t = t_b1 + max(k.pause / sp, _DOUBLE)
    t_end = end_of_swing + k.settle / sp
    p.body_key(t_end, prev, rest=True)
    p.body = prev
    p.set_pose(t_end, g1)
    p.pose = g1
    return p.finish(t_end, "walk", "transition", modifiers(way))


def _square(a: Pose, b: Pose) -> dict[str, np.ndarray]:
    """The upper body halfway between two guards (the gloves or blade in front, the trunk squarer)."""
    va, vb = a.values(), b.values()
    return {k: 0.5 * (va[k] + vb[k]) for k in ("pelvis_rot", "spine", "clav", "lhand", "rhand", "lpole", "rpole",
                                                 "lwrist", "rwrist", "blade")}


@dataclass(frozen=True)
class WalkInGuard:
    """``walk_in_guard``: alternating (passing) steps in a squarer guard, the last closing into the stance."""

    tempo: tuple[float, float] = (0.85, 1.2)
    first_share: float = 0.85
    """The first footfall is this fraction of the length ..."""
    spread: tuple[float, float] = (0.93, 1.07)
    """... each one (but the last, which makes the stance) this fraction of it, at random."""
    step: Vec = (0.28, 0.22)
    """One step (a swing and a double support) takes the first plus the second times the length ..."""
    swing: float = 0.74
    """... the swing this fraction of it ..."""
    first_swing: float = 1.15
    """... the first swing, from standing, this many times longer."""
    start: float = 0.03
    """The first foot leaves this long after the start."""
    walk_yaw: float = 0.12
    """Walking, the feet turn out this much (the left to the left) ..."""
    walk_x: float = 0.105
    """... and land this far either side of the line."""
    close_late: float = 0.05
    """The foot left behind turns into the stance until this long after the last landing."""
    lift: Vec = (0.06, 0.03)
    """A foot clears the first plus the second times the length ..."""
    toe_off: float = 0.5
    """... its heel up this much as it leaves ..."""
    heel_early: float = 0.6
    """... the heel rising this fraction of the double support before."""
    hips_behind: float = 0.05
    """At a landing the hips are this far short of the middle of the ankles."""
    end_share: float = 0.96
    """The body is this fraction of the way at the last landing ..."""
    settle: float = 0.09
    """... and still this long after."""
    twist: float = 0.06
    """Mid-swing: the pelvis turns this much with the swinging leg, the chest back ..."""
    sway: float = 0.025
    """... the hips sway this far over the stance foot ..."""
    bob: float = 0.006
    """... and rise this much ..."""
    pitch: float = 0.03
    """... the chest pitched into the way of travel; ..."""
    dip: float = 0.014
    """... at a landing the hips are this much lower."""


WALK_IN_GUARD = WalkInGuard()


def walk_in_guard(p: Performer, way: str, steps: int, length: float, *, switch_to: str,
                  speed: float | None = None, k: WalkInGuard = WALK_IN_GUARD) -> ActionAnnotation:
    """Walk ``steps`` (2 or more) alternating steps ``forward`` or ``back``, footfalls ``length`` metres apart.

    ``switch_to`` names the guard with the other foot in front: the stance an odd
    number of steps ends in.  The last step closes into the stance.
    """
    sp = speed or p.tempo(*k.tempo)
    t0 = p.begin()
    g0 = p.pose
    square = _square(p.guards[p.guard], p.guards[switch_to])
    if steps % 2:
        p.guard = switch_to
    g1 = p.take_guard()
    sign = 1.0 if WAYS[way][1] > 0 else -1.0
    b0 = p.body.copy()
    feet0 = {"l": g0.lfoot, "r": g0.rfoot}
    feet1 = {"l": g1.lfoot, "r": g1.rfoot}
    # the foot ahead in the way of travel stays; the one behind passes it first
    ahead = "l" if sign * feet0["l"][1] > sign * feet0["r"][1] else "r"
    order = [other(ahead) if i % 2 == 0 else ahead for i in range(steps)]
    end_ahead, end_behind = order[-1], order[-2]
    gap1 = abs(feet1["l"][1] - feet1["r"][1])  # the length of the stance it ends in
    # footfalls along the way of travel (s = sign * z in the starting body frame)
    s_ahead = sign * feet0[ahead][1]
    falls: list[float] = []
    for i in range(steps):
        step = gap1 if i == steps - 1 else length * (k.first_share if i == 0 else 1.0) * float(p.rng.uniform(*k.spread))
        falls.append((falls[-1] if falls else s_ahead) + step)
    b_end = moved_body(b0, 0.0, sign * falls[-1] - feet1[end_ahead][1])
    T = (k.step[0] + k.step[1] * length) / sp  # one step: a swing and a double support
    swing = k.swing * T
    first = k.first_swing * swing  # from standing the first swing is a little slower
    lifts: list[float] = []
    lands: list[float] = []
    t = t0 + k.start / sp
    for i in range(steps):
        lifts.append(t)
        lands.append(t + (first if i == 0 else swing))
        t = lands[-1] + (T - swing)
    walk_yaw = {"l": k.walk_yaw, "r": -k.walk_yaw}
    for i, foot in enumerate(order):
        stay = other(foot)
        if i >= steps - 2:  # the last two footfalls make the stance it ends in
            fx, fz, fyaw, heel = feet1[foot]
            target = _foot_at(b_end, fx, fz, fyaw if foot == end_ahead else walk_yaw[foot],
                              heel if foot == end_ahead else 0.0)
        else:
            target = _foot_at(b0, (1.0 if foot == "l" else -1.0) * k.walk_x, sign * falls[i], walk_yaw[foot], 0.0)
        if i == 0:  # the foot that stays turns from its stance to walking
            _pivot_planted(p, stay, lifts[0], lands[0], float(b0[2] + walk_yaw[stay]), 0.0)
        if i == steps - 1:  # and the foot left behind turns into the stance as the other closes
            _, _, fyaw, heel = feet1[end_behind]
            _pivot_planted(p, stay, lifts[i], lands[i] + k.close_late / sp, float(b_end[2] + fyaw), heel)
        _stride(p, foot, lifts[i], lands[i], target, height=k.lift[0] + k.lift[1] * length, toe_off=k.toe_off,
                heel_from=lifts[i] - k.heel_early * (T - swing) if i else None)
    # at every landing but the last the hips are a little short of the middle of the ankles (13 cm behind
    # the balls), so that they pass over it in the double support; the body moves on all the time and
    # settles at the end
    on_floor = [s_ahead] + falls
    for i in range(steps - 1):
        ankles = sign * 0.5 * (on_floor[i] + on_floor[i + 1]) - _ANKLE
        p.body_key(lands[i], moved_body(b0, 0.0, ankles - g0.pelvis[2] - k.hips_behind * sign))
    t_end = lands[-1] + k.settle / sp
    p.body_key(lands[-1], b0 + k.end_share * (b_end - b0))
    p.body_key(t_end, b_end, rest=True)
    # the upper body: a squarer guard while walking; the pelvis bobs and sways over the stance foot
    px, py, pz = g0.pelvis
    for i in range(steps - 1):
        sx = 1.0 if order[i] == "r" else -1.0  # the stance foot's side
        twist = k.twist * sx * sign
        keys = dict(square, pelvis=np.array([px + sx * k.sway, py + k.bob, pz]),
                    pelvis_rot=square["pelvis_rot"] + (twist, 0.0, 0.0), spine=square["spine"] + (k.pitch * sign, 0.0, -twist))
        p.key(0.5 * (lifts[i] + lands[i]), **keys)
        p.key(lands[i], pelvis=(px, py - k.dip, pz))
    p.body = b_end
    p.set_pose(t_end, g1)
    p.pose = g1
    return p.finish(t_end, "walk", "transition", modifiers(way))


# ---- choosing a walk --------------------------------------------------------------------

KINDS: dict[str, tuple[str, ...]] = {
    "forward": ("forward",), "back": ("back",), "sideways": ("left", "right"),
    "diagonal": ("forward_left", "forward_right", "back_left", "back_right"),
}
"""The kinds of walk a programme asks for, and the ways each may go."""
HOME = 2.0
"""Metres from the middle of the floor beyond which a walk that would head away turns the other way."""
IN_GUARD = 0.45
"""Chance that a walk forward or back is a walk in guard (passing steps) ..."""
IN_GUARD_STEPS = (3, 6)
"""... of this many steps (upper bound excluded) ..."""
IN_GUARD_LENGTH = (0.55, 0.68)
"""... this far apart, metres ..."""
IN_GUARD_TEMPO = (1.0, 1.25)
"""... at this tempo."""
LONGEST = (0.38, 0.34)
"""The longest advancing step forward or back, and sideways (shorter), metres."""
SHUFFLE = 0.25
"""Chance of a quick shuffle of short steps ..."""
SHUFFLE_STEPS = (3, 6)
SHUFFLE_LENGTH = (0.2, 0.28)
SHUFFLE_TEMPO = (1.3, 1.6)
"""... its steps (upper bound excluded), their length, its tempo."""
COVER = 0.85
"""Up to this (after the shuffle's share): advancing or retreating to cover ground ..."""
COVER_STEPS = (2, 6)
COVER_SHORTEST = 0.28
COVER_TEMPO = (1.1, 1.5)
"""... its steps, the shortest step (the longest is ``LONGEST``), its tempo."""
SLOW_STEPS = (2, 4)
SLOW_LENGTH = (0.28, 0.36)
SLOW_TEMPO = (0.85, 1.0)
"""Otherwise a slow advance: its steps, their length, its tempo."""


def _reversed(way: str) -> str:
    flip = {"forward": "back", "back": "forward", "left": "right", "right": "left"}
    return "_".join(flip[w] for w in way.split("_"))


def random_walk(p: Performer, kind: str, switch_to: str) -> ActionAnnotation:
    """A walk of ``kind`` (``KINDS``): its way, footwork, length and tempo drawn at random.

    Far from the middle of the floor a walk that would head farther away goes
    the other way instead.  ``switch_to`` is the guard with the other foot in
    front (for walks that change the lead).
    """
    rng = p.rng
    ways = KINDS[kind]
    way = ways[int(rng.integers(len(ways)))]
    x, z, psi = p.body
    if np.hypot(x, z) > HOME:
        ux, uz = WAYS[way]
        c, s_ = np.cos(psi), np.sin(psi)
        if (c * ux + s_ * uz) * -x + (-s_ * ux + c * uz) * -z < 0:  # the way, in the world, points away
            way = _reversed(way)
    u = rng.random()
    if way in ("forward", "back") and u < IN_GUARD:  # walking in guard, the feet passing
        return walk_in_guard(p, way, int(rng.integers(*IN_GUARD_STEPS)), rng.uniform(*IN_GUARD_LENGTH),
                             switch_to=switch_to, speed=rng.uniform(*IN_GUARD_TEMPO))
    v = rng.random()
    longest = LONGEST[0] if way in ("forward", "back") else LONGEST[1]  # shorter steps sideways
    if v < SHUFFLE:  # a quick shuffle of short steps
        return advance(p, way, int(rng.integers(*SHUFFLE_STEPS)), rng.uniform(*SHUFFLE_LENGTH),
                       speed=rng.uniform(*SHUFFLE_TEMPO))
    if v < COVER:  # advancing or retreating, covering ground
        return advance(p, way, int(rng.integers(*COVER_STEPS)), rng.uniform(COVER_SHORTEST, longest),
                       speed=rng.uniform(*COVER_TEMPO))
    return advance(p, way, int(rng.integers(*SLOW_STEPS)), rng.uniform(*SLOW_LENGTH), speed=rng.uniform(*SLOW_TEMPO))
