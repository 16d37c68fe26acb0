"""Footwork shared by the fighting libraries: guard holds, steps, turns, circling, hops.

Every function performs one action from the guard the performer holds to a
guard (the same one, freshly taken, unless told otherwise) and records it.
Steps move the foot on the side of travel first and the other follows, the
weight shifting onto the supporting foot during each swing, as a boxer's or a
fencer's step-and-drag does.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..annotations import ActionAnnotation
from .performer import Performer
from .poses import Pose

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


def guard_hold(p: Performer, duration: float, *, to: str | None = None) -> ActionAnnotation:
    """Stand in guard: breathing, small weight shifts and hand drift; maybe change guard."""
    t0 = p.begin()
    g0 = p.pose
    if to:
        p.guard = to
    g1 = p.take_guard()
    rng = p.rng
    n = int(duration / rng.uniform(0.35, 0.6))
    for k in range(1, n):
        t = t0 + duration * k / n
        a = min(1.0, 2.0 * min(k, n - k) / max(n, 1))  # quieter near the ends
        mix = k / n
        vals0, vals1 = g0.values(), g1.values()
        for name, sd in (("pelvis", (0.015, 0.006, 0.012)), ("lhand", (0.01,) * 3), ("rhand", (0.01,) * 3),
                         ("head", (0.03, 0.04, 0.02, 0.0)), ("spine", (0.015, 0.01, 0.02))):
            base = (1 - mix) * vals0[name] + mix * vals1[name]
            p.key(t, **{name: base + a * rng.normal(0.0, sd)})
    p.set_pose(t0 + duration, g1)
    p.pose = g1
    return p.finish(t0 + duration, "guard", "transition")


def step(p: Performer, direction: str, distance: float, *, to: str | None = None, turn: float = 0.0,
         base: str | None = None, category: str = "transition", modifiers: tuple[str, ...] | None = None,
         speed: float | None = None, finish: bool = True, fields: dict[str, Any] | None = None,
         lean: tuple[float, float, float] | None = None) -> float:
    """A step-and-drag ``distance`` metres ``forward``/``back``/``left``/``right``; returns the end time.

    ``lean`` adds (pitch, roll, twist) to the spine halfway through (a dodge's lean).
    """
    sp = speed or p.tempo()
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
    if abs(travel["l"] - travel["r"]) > 0.05:  # a switch step: the foot that travels further goes first
        first = max(travel, key=travel.__getitem__)
    second = other(first)
    ta0 = t0 + 0.05 / sp
    ta1 = ta0 + (0.20 + 0.12 * distance) / sp
    tb0 = ta1 + 0.03 / sp
    tb1 = tb0 + (0.18 + 0.10 * distance) / sp
    t_end = tb1 + 0.10 / sp
    _shift(p, g0, second, 0.5 * (ta0 + ta1))
    p.swing(first, ta0, ta1, p.stance_foot(first, b1, g1), height=0.05 + 0.05 * distance)
    mid = p.stance_center(g1, b1[2])
    p.body_key(0.5 * (ta1 + tb0), 0.5 * (mid + 0.5 * (b0 + b1)))
    _shift(p, g1, first, 0.5 * (tb0 + tb1))
    p.swing(second, tb0, tb1, p.stance_foot(second, b1, g1), height=0.04 + 0.04 * distance)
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


def _shift(p: Performer, pose: Pose, support: str, t: float, amount: float = 0.3, drop: float = 0.012) -> None:
    """Key the pelvis moved part of the way over the ``support`` foot."""
    fx, fz = (pose.lfoot if support == "l" else pose.rfoot)[:2]
    px, py, pz = pose.pelvis
    p.key(t, pelvis=(px + amount * (fx - px), py - drop, pz + amount * (fz - pz)))


def turn(p: Performer, angle: float, *, speed: float | None = None) -> ActionAnnotation:
    """Pivot on the ball of the front foot by ``angle`` (rad, > 0 to the left); the rear foot swings round."""
    sp = speed or p.tempo(0.8, 1.15)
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
    dur = (0.35 + 0.25 * abs(angle)) / sp
    tr0, tr1 = t0 + 0.08 / sp, t0 + 0.08 / sp + dur
    _shift(p, g0, lead, 0.5 * (tr0 + tr1), amount=0.3)
    target_lead = p.stance_foot(lead, b1, g1)
    p.pivot(lead, t0 + 0.04 / sp, tr1 + 0.04 / sp, float(target_lead[3]), float(target_lead[4]))
    p.swing(rear, tr0, tr1, p.stance_foot(rear, b1, g1), height=0.07)
    p.body_key(0.5 * (tr0 + tr1), 0.5 * (b0 + b1))
    t_end = tr1 + 0.12 / sp
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, g1)
    p.pose = g1
    return p.finish(t_end, "turn", "transition", ("left" if angle > 0 else "right",))


def circle(p: Performer, side: str, steps: int, *, radius: float = 1.2, speed: float | None = None) -> ActionAnnotation:
    """Circle round an opponent ``radius`` ahead: ``steps`` side steps that keep facing them."""
    sp = speed or p.tempo(0.9, 1.25)
    t0 = p.begin()
    g = p.pose
    sign = 1.0 if side == "left" else -1.0
    first = "l" if side == "left" else "r"
    second = other(first)
    b = p.body.copy()
    centre = moved_body(b, 0.0, radius)[:2]
    t = t0 + 0.04 / sp
    for k in range(steps):
        delta = -sign * p.rng.uniform(0.14, 0.26)  # moving left round the centre turns the body right
        rel = b[:2] - centre
        c, s = np.cos(delta), np.sin(delta)
        nb = np.array([centre[0] + c * rel[0] + s * rel[1], centre[1] - s * rel[0] + c * rel[1], b[2] + delta])
        gk = p.take_guard()
        ta1 = t + 0.20 / sp
        tb0 = ta1 + 0.02 / sp
        tb1 = tb0 + 0.18 / sp
        _shift(p, gk, second, 0.5 * (t + ta1), amount=0.25)
        p.swing(first, t, ta1, p.stance_foot(first, nb, gk), height=0.05)
        _shift(p, gk, first, 0.5 * (tb0 + tb1), amount=0.25)
        p.swing(second, tb0, tb1, p.stance_foot(second, nb, gk), height=0.04)
        if k < steps - 1:
            p.body_key(0.5 * (ta1 + tb0), 0.5 * (b + nb) + np.array([0, 0, 0]))
        b = nb
        t = tb1 + 0.02 / sp
        g = gk
    t_end = t + 0.10 / sp
    p.body_key(t_end, b, rest=True)
    p.body = b
    p.set_pose(t_end, g)
    p.pose = g
    return p.finish(t_end, "circle", "transition", (side,))


def hop_back(p: Performer, distance: float, *, speed: float | None = None) -> float:
    """A quick hop backwards off both feet (the jump back); returns the end time, not recorded."""
    sp = speed or p.tempo(0.9, 1.2)
    t0 = p.begin()
    g0 = p.pose
    g1 = p.take_guard()
    b0 = p.body.copy()
    b1 = moved_body(b0, 0.0, -distance)
    px, py, pz = g0.pelvis
    t_load = t0 + 0.13 / sp
    t_off = t_load + 0.07 / sp
    t_land = t_off + (0.14 + 0.1 * distance) / sp
    t_absorb = t_land + 0.08 / sp
    t_end = t_absorb + 0.22 / sp
    p.key(t_load, pelvis=(px, py - 0.07, pz + 0.02), spine=np.array(g0.spine) + (0.08, 0, 0))
    p.key(0.5 * (t_off + t_land), pelvis=(px, py + 0.015, pz - 0.02))
    p.key(t_absorb, pelvis=(px, py - 0.06, pz + 0.01), spine=np.array(g1.spine) + (0.06, 0, 0))
    p.body_key(t_off, b0 + 0.12 * (b1 - b0))
    p.body_key(t_land, b0 + 0.92 * (b1 - b0))
    for s in ("l", "r"):
        p.swing(s, t_off, t_land, p.stance_foot(s, b1, g1), height=0.06, pitch=0.3)
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, g1)
    p.pose = g1
    return t_end
