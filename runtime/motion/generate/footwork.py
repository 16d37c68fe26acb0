"""Footwork shared by the fighting libraries: guard holds, steps, turns, circling, hops.

Every function performs one action from the guard the performer holds to a
guard (the same one, freshly taken, unless told otherwise) and records it.
Steps move the foot on the side of travel first and the other follows, the
weight shifting onto the supporting foot during each swing, as a boxer's or a
fencer's step-and-drag does.

Each action's knobs are a frozen dataclass (ours, tuned by eye), in the units
of ``reactions``: seconds at tempo 1, metres, radians.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..annotations import ActionAnnotation
from .performer import Performer
from .poses import Pose, Vec

STEP_DIRECTIONS = {"forward": (0.0, 1.0), "back": (0.0, -1.0), "left": (1.0, 0.0), "right": (-1.0, 0.0)}


def lead_side(pose: Pose) -> str:
    """``l`` when the left foot is the front one, else ``r``."""
    return "l" if pose.lfoot[1] > pose.rfoot[1] else "r"


def other(side: str) -> str:
    return "r" if side == "l" else "l"


def moved_body(body: np.ndarray, dx: float, dz: float, turn: float = 0.0) -> np.ndarray:
    """The body frame moved by (dx, dz) in its own axes and turned by ``turn``."""
    c, s = np.cos(body[2]), np.sin(body[2])
    return np.array([body[0] + c * dx + s * dz, body[1] - s * dx + c * dz, body[2] + turn])


@dataclass(frozen=True)
class GuardHold:
    """``guard``: standing in guard, breathing, small weight shifts and hand drift."""

    breath: tuple[float, float] = (0.35, 0.6)
    """Seconds between drift keys (a breath), drawn once per hold."""
    drift: tuple[tuple[str, Vec], ...] = (("pelvis", (0.015, 0.006, 0.012)), ("lhand", (0.01,) * 3),
                                          ("rhand", (0.01,) * 3), ("head", (0.03, 0.04, 0.02, 0.0)),
                                          ("spine", (0.015, 0.01, 0.02)))
    """Standard deviation of the drift of each channel at a key (drawn in this order)."""


GUARD_HOLD = GuardHold()


def guard_hold(p: Performer, duration: float, *, to: str | None = None, k: GuardHold = GUARD_HOLD) -> ActionAnnotation:
    """Stand in guard: breathing, small weight shifts and hand drift; maybe change guard."""
    t0 = p.begin()
    g0 = p.pose
    if to:
        p.guard = to
    g1 = p.take_guard()
    rng = p.rng
    n = int(duration / rng.uniform(*k.breath))
    for i in range(1, n):
        t = t0 + duration * i / n
        a = min(1.0, 2.0 * min(i, n - i) / max(n, 1))  # quieter near the ends
        mix = i / n
        vals0, vals1 = g0.values(), g1.values()
        for name, sd in k.drift:
            base = (1 - mix) * vals0[name] + mix * vals1[name]
            p.key(t, **{name: base + a * rng.normal(0.0, sd)})
    p.set_pose(t0 + duration, g1)
    p.pose = g1
    return p.finish(t0 + duration, "guard", "transition")


@dataclass(frozen=True)
class Step:
    """A step-and-drag (``step``): the first foot, then the other."""

    tempo: tuple[float, float] = (0.85, 1.2)
    start: float = 0.05
    """The first foot leaves this long after the start ..."""
    first: Vec = (0.20, 0.12)
    """... taking the first plus the second times the distance ..."""
    first_lift: Vec = (0.05, 0.05)
    """... clearing the first plus the second times the distance; ..."""
    gap: float = 0.03
    """... the second leaves this long after it lands ..."""
    second: Vec = (0.18, 0.10)
    """... taking the first plus the second times the distance ..."""
    second_lift: Vec = (0.04, 0.04)
    """... clearing the first plus the second times the distance."""
    settle: float = 0.10
    """From the second foot down to the end."""
    switch: float = 0.05
    """When the feet travel more than this apart (a switch step), the one travelling further goes first."""


STEP = Step()


def step(p: Performer, direction: str, distance: float, *, to: str | None = None, turn: float = 0.0,
         base: str | None = None, category: str = "transition", modifiers: tuple[str, ...] | None = None,
         speed: float | None = None, finish: bool = True, fields: dict[str, Any] | None = None,
         lean: tuple[float, float, float] | None = None, k: Step = STEP) -> float:
    """A step-and-drag ``distance`` metres ``forward``/``back``/``left``/``right``; returns the end time.

    ``lean`` adds (pitch, roll, twist) to the spine halfway through (a dodge's lean).
    """
    sp = speed or p.tempo(*k.tempo)
    t0 = p.begin()
    g0 = p.pose
    if to:
        p.guard = to
    g1 = p.take_guard()
    ux, uz = STEP_DIRECTIONS[direction]
    b0 = p.body.copy()
    b1 = moved_body(b0, ux * distance, uz * distance, turn)
    lead = lead_side(g0)
    first = {"forward": lead, "back": other(lead), "left": "l", "right": "r"}[direction]
    travel = {s: float(np.dot((p.stance_foot(s, b1, g1) - p.feet[s])[[0, 2]], _world_dir(b0, ux, uz))) for s in "lr"}
    if abs(travel["l"] - travel["r"]) > k.switch:  # a switch step: the foot that travels further goes first
        first = max(travel, key=travel.__getitem__)
    second = other(first)
    ta0 = t0 + k.start / sp
    ta1 = ta0 + (k.first[0] + k.first[1] * distance) / sp
    tb0 = ta1 + k.gap / sp
    tb1 = tb0 + (k.second[0] + k.second[1] * distance) / sp
    t_end = tb1 + k.settle / sp
    _shift(p, g0, second, 0.5 * (ta0 + ta1))
    p.swing(first, ta0, ta1, p.stance_foot(first, b1, g1), height=k.first_lift[0] + k.first_lift[1] * distance)
    mid = p.stance_center(g1, b1[2])
    p.body_key(0.5 * (ta1 + tb0), 0.5 * (mid + 0.5 * (b0 + b1)))
    _shift(p, g1, first, 0.5 * (tb0 + tb1))
    p.swing(second, tb0, tb1, p.stance_foot(second, b1, g1), height=k.second_lift[0] + k.second_lift[1] * distance)
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    if lean is not None:
        p.key(ta1, spine=np.array(g0.spine) + lean)
    p.set_pose(t_end, g1)
    p.pose = g1
    if not finish:
        return t_end
    name = base or f"step_{direction}"
    mods = modifiers if modifiers is not None else ("step", direction)
    p.finish(t_end, name, category, mods, **(fields or {}))
    return t_end


def _world_dir(body: np.ndarray, ux: float, uz: float) -> np.ndarray:
    """A body-frame floor direction (x, z) in world (x, z)."""
    c, s = np.cos(body[2]), np.sin(body[2])
    return np.array([c * ux + s * uz, -s * ux + c * uz])


SHIFT = 0.3
"""While a foot is up the hips go this fraction of the way over the supporting foot ..."""
SHIFT_DROP = 0.012
"""... and this much down."""


def _shift(p: Performer, pose: Pose, support: str, t: float, amount: float = SHIFT, drop: float = SHIFT_DROP) -> None:
    """Key the pelvis moved part of the way over the ``support`` foot."""
    fx, fz = (pose.lfoot if support == "l" else pose.rfoot)[:2]
    px, py, pz = pose.pelvis
    p.key(t, pelvis=(px + amount * (fx - px), py - drop, pz + amount * (fz - pz)))


@dataclass(frozen=True)
class Turn:
    """``turn``: a pivot on the ball of the front foot, the rear foot swinging round."""

    tempo: tuple[float, float] = (0.8, 1.15)
    swing: Vec = (0.35, 0.25)
    """The rear foot's swing takes the first plus the second times the angle (rad) ..."""
    start: float = 0.08
    """... leaving this long after the start ..."""
    lift: float = 0.07
    """... clearing this height."""
    pivot_lead: float = 0.04
    """The front foot pivots from this long after the start to this long after the swing."""
    settle: float = 0.12
    """From the rear foot down to the end."""


TURN = Turn()


def turn(p: Performer, angle: float, *, speed: float | None = None, k: Turn = TURN) -> ActionAnnotation:
    """Pivot on the ball of the front foot by ``angle`` (rad, > 0 to the left); the rear foot swings round."""
    sp = speed or p.tempo(*k.tempo)
    t0 = p.begin()
    g0 = p.pose
    g1 = p.take_guard()
    lead = lead_side(g0)
    rear = other(lead)
    b0 = p.body.copy()
    heading = b0[2] + angle
    fx, fz = (g1.lfoot if lead == "l" else g1.rfoot)[:2]
    c, s = np.cos(heading), np.sin(heading)
    ball = p.feet[lead]
    b1 = np.array([ball[0] - (c * fx + s * fz), ball[2] - (-s * fx + c * fz), heading])
    dur = (k.swing[0] + k.swing[1] * abs(angle)) / sp
    tr0, tr1 = t0 + k.start / sp, t0 + k.start / sp + dur
    _shift(p, g0, lead, 0.5 * (tr0 + tr1), amount=SHIFT)
    target_lead = p.stance_foot(lead, b1, g1)
    p.pivot(lead, t0 + k.pivot_lead / sp, tr1 + k.pivot_lead / sp, float(target_lead[3]), float(target_lead[4]))
    p.swing(rear, tr0, tr1, p.stance_foot(rear, b1, g1), height=k.lift)
    p.body_key(0.5 * (tr0 + tr1), 0.5 * (b0 + b1))
    t_end = tr1 + k.settle / sp
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, g1)
    p.pose = g1
    return p.finish(t_end, "turn", "transition", ("left" if angle > 0 else "right",))


@dataclass(frozen=True)
class Circle:
    """``circle``: side steps round an opponent ahead that keep facing them."""

    tempo: tuple[float, float] = (0.9, 1.25)
    start: float = 0.04
    """The first step starts this long after the start."""
    arc: tuple[float, float] = (0.14, 0.26)
    """Each step goes this far round the opponent, rad."""
    first: float = 0.20
    """The first foot's swing ..."""
    gap: float = 0.02
    """... the pause before the other's (and after it, before the next step) ..."""
    second: float = 0.18
    """... and the other's swing."""
    shift: float = 0.25
    """While a foot is up the hips go this fraction of the way over the other."""
    first_lift: float = 0.05
    second_lift: float = 0.04
    """Heights the first and the second foot clear."""
    settle: float = 0.10
    """From the last foot down to the end."""


CIRCLE = Circle()


def circle(p: Performer, side: str, steps: int, *, radius: float = 1.2, speed: float | None = None,
           k: Circle = CIRCLE) -> ActionAnnotation:
    """Circle round an opponent ``radius`` ahead: ``steps`` side steps that keep facing them."""
    sp = speed or p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    sign = 1.0 if side == "left" else -1.0
    first = "l" if side == "left" else "r"
    second = other(first)
    b = p.body.copy()
    centre = moved_body(b, 0.0, radius)[:2]
    t = t0 + k.start / sp
    for i in range(steps):
        delta = -sign * p.rng.uniform(*k.arc)  # moving left round the centre turns the body right
        rel = b[:2] - centre
        c, s = np.cos(delta), np.sin(delta)
        nb = np.array([centre[0] + c * rel[0] + s * rel[1], centre[1] - s * rel[0] + c * rel[1], b[2] + delta])
        gk = p.take_guard()
        ta1 = t + k.first / sp
        tb0 = ta1 + k.gap / sp
        tb1 = tb0 + k.second / sp
        _shift(p, gk, second, 0.5 * (t + ta1), amount=k.shift)
        p.swing(first, t, ta1, p.stance_foot(first, nb, gk), height=k.first_lift)
        _shift(p, gk, first, 0.5 * (tb0 + tb1), amount=k.shift)
        p.swing(second, tb0, tb1, p.stance_foot(second, nb, gk), height=k.second_lift)
        if i < steps - 1:
            p.body_key(0.5 * (ta1 + tb0), 0.5 * (b + nb) + np.array([0, 0, 0]))
        b = nb
        t = tb1 + k.gap / sp
        g = gk
    t_end = t + k.settle / sp
    p.body_key(t_end, b, rest=True)
    p.body = b
    p.set_pose(t_end, g)
    p.pose = g
    return p.finish(t_end, "circle", "transition", (side,))


@dataclass(frozen=True)
class HopBack:
    """``hop_back``: a quick hop backwards off both feet."""

    tempo: tuple[float, float] = (0.9, 1.2)
    load: float = 0.13
    """From the start to the knees loaded ..."""
    push: float = 0.07
    """... to the feet leaving ..."""
    flight: Vec = (0.14, 0.1)
    """... in the air for the first plus the second times the distance ..."""
    absorb: float = 0.08
    """... to the landing absorbed ..."""
    settle: float = 0.22
    """... and back to guard."""
    load_hips: Vec = (0.07, 0.02)
    """Loaded: hips down and forward ..."""
    load_pitch: float = 0.08
    """... chest pitched forward."""
    flight_hips: Vec = (0.015, 0.02)
    """In the air: hips up and back."""
    absorb_hips: Vec = (0.06, 0.01)
    """Absorbing: hips down and forward ..."""
    absorb_pitch: float = 0.06
    """... chest pitched forward."""
    off_share: float = 0.12
    """The body has gone this fraction of the way as the feet leave ..."""
    land_share: float = 0.92
    """... and this as they land."""
    lift: float = 0.06
    """The feet clear this height ..."""
    pitch: float = 0.3
    """... toes pitched so at the top."""


HOP_BACK = HopBack()


def hop_back(p: Performer, distance: float, *, speed: float | None = None, k: HopBack = HOP_BACK) -> float:
    """A quick hop backwards off both feet (the jump back); returns the end time, not recorded."""
    sp = speed or p.tempo(*k.tempo)
    t0 = p.begin()
    g0 = p.pose
    g1 = p.take_guard()
    b0 = p.body.copy()
    b1 = moved_body(b0, 0.0, -distance)
    px, py, pz = g0.pelvis
    t_load = t0 + k.load / sp
    t_off = t_load + k.push / sp
    t_land = t_off + (k.flight[0] + k.flight[1] * distance) / sp
    t_absorb = t_land + k.absorb / sp
    t_end = t_absorb + k.settle / sp
    p.key(t_load, pelvis=(px, py - k.load_hips[0], pz + k.load_hips[1]), spine=np.array(g0.spine) + (k.load_pitch, 0, 0))
    p.key(0.5 * (t_off + t_land), pelvis=(px, py + k.flight_hips[0], pz - k.flight_hips[1]))
    p.key(t_absorb, pelvis=(px, py - k.absorb_hips[0], pz + k.absorb_hips[1]),
          spine=np.array(g1.spine) + (k.absorb_pitch, 0, 0))
    p.body_key(t_off, b0 + k.off_share * (b1 - b0))
    p.body_key(t_land, b0 + k.land_share * (b1 - b0))
    for s in ("l", "r"):
        p.swing(s, t_off, t_land, p.stance_foot(s, b1, g1), height=k.lift, pitch=k.pitch)
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, g1)
    p.pose = g1
    return t_end
