"""Jakobsen's method for the first frames after a blow, and matching the result to a response motion.

Each joint is a particle (Verlet integration), bones are distance
constraints, a PD controller pulls every particle toward the pose the
motion would have had, the support foot is pinned to the floor, and the
floor holds everything above it; a prop's box, when given, holds every
particle outside it the same way (each sweep pushes a particle that is
inside out through the nearest face; a moving box pushes it along).  A blow adds its velocity to the struck
joint (and, less, to its neighbours).  After ``PHYSICS_TICKS`` the posture
(root-relative, in the body's heading frame) and its velocities are compared
with the first frames of the library's response motions of the kind the blow
calls for; the nearest is blended in.

Positions are floor space (x, y, h) in metres; one step is one tick (1/60 s).
"""

from __future__ import annotations

import math

import numpy as np

from . import constants as K
from .geometry import segment_distance
from .props import Box

DT = 1.0 / K.TICKS_PER_SECOND
KP = 120.0
"""PD stiffness toward the captured pose (1/s^2)."""
KD = 12.0
"""PD damping (1/s)."""
ITERATIONS = 8
"""Constraint relaxation sweeps per step."""
GRAVITY = 9.81


def simulate(positions: np.ndarray, previous: np.ndarray, targets: np.ndarray, parents: tuple[int, ...],
             struck: int, impulse: np.ndarray, support: int | None, ticks: int = K.PHYSICS_TICKS,
             box: Box | None = None, margin: np.ndarray | None = None) -> np.ndarray:
    """Particle trajectories (ticks + 1, J, 3) from ``positions`` (J, 3) after adding ``impulse`` (m/s) at ``struck``.

    ``previous`` is the pose one tick before (it sets the velocities),
    ``targets`` (ticks + 1, J, 3) the poses the PD controller pulls toward;
    ``box`` (its ``centres`` one per tick, ticks + 1) a prop the particles,
    each of radius ``margin`` (J,), stay out of.
    """
    J = positions.shape[0]
    x = positions.astype(np.float64).copy()
    v = (positions - previous) / DT
    kick = np.zeros((J, 3))
    kick[struck] = impulse
    for j, p in enumerate(parents):  # the struck joint's neighbours feel half of it
        if p == struck:
            kick[j] += 0.5 * impulse
        if j == struck and p >= 0:
            kick[p] += 0.5 * impulse
    v = v + kick
    x_prev = x - v * DT
    bones = [(j, p) for j, p in enumerate(parents) if p >= 0]
    bi = np.array([j for j, _ in bones], np.int64)
    bp = np.array([p for _, p in bones], np.int64)
    rest = np.linalg.norm(positions[bi] - positions[bp], axis=1)
    pin = positions[support].copy() if support is not None else None
    # unpinned (a body thrown by a prop), the summed corrections of a joint with many bones would overshoot
    # and diverge: each joint takes the mean of its bones' corrections instead (Jacobi averaging)
    degree = np.bincount(np.concatenate([bi, bp]), minlength=J).astype(np.float64) if pin is None else None
    scale = (1.0 / np.maximum(degree, 1.0))[:, None] if degree is not None else None
    # the particles keep PROP_PARTICLE_CLEARANCE beyond their parts' radii: the drawn pose refits them with
    # the bones' own lengths, which lands a limb pressed against the box back inside it
    held = (np.zeros(J) if margin is None else margin) + K.PROP_PARTICLE_CLEARANCE
    if box is not None:  # contact: the particles start outside the box they met
        x = box_constraint(x, box, 0, held)
    out = [x.copy()]
    for k in range(1, ticks + 1):
        vel = (x - x_prev) / DT
        acc = KP * (targets[k] - x) - KD * (vel - (targets[k] - targets[k - 1]) / DT)
        acc[:, 2] -= GRAVITY * 0.2  # the PD holds most of the weight; a little sag reads as impact
        x_new = x + (x - x_prev) + acc * DT * DT
        x_prev = x
        x = x_new
        for _ in range(ITERATIONS):
            d = x[bi] - x[bp]
            length = np.linalg.norm(d, axis=1)
            length = np.where(length < 1e-9, 1e-9, length)
            corr = (0.5 * (length - rest) / length)[:, None] * d
            if scale is None:
                np.subtract.at(x, bi, corr)
                np.add.at(x, bp, corr)
            else:
                delta = np.zeros_like(x)
                np.subtract.at(delta, bi, corr)
                np.add.at(delta, bp, corr)
                x = x + delta * scale
            if pin is not None:
                x[support] = pin
            x[:, 2] = np.maximum(x[:, 2], 0.0)
            if box is not None:
                x = box_constraint(x, box, k, held)
        out.append(x.copy())
    return np.stack(out)


def box_constraint(x: np.ndarray, box: Box, k: int, margin: np.ndarray) -> np.ndarray:
    """Particles (J, 3) with every one inside ``box`` at its tick k (grown by its margin) moved out
    through the nearest face (front, back, either side or the top)."""
    cx, cy = box.centres[k]
    dx, dy = x[:, 0] - cx, x[:, 1] - cy
    u = dx * box.ca + dy * box.sa
    v = -dx * box.sa + dy * box.ca
    du = box.hl + margin - np.abs(u)
    dv = box.hw + margin - np.abs(v)
    dh = box.height + margin - x[:, 2]
    inside = (du > 0) & (dv > 0) & (dh > 0)
    if not inside.any():
        return x
    x = x.copy()
    face = np.argmin(np.stack([du, dv, dh], axis=1), axis=1)
    u = np.where(inside & (face == 0), u + np.sign(u + 1e-12) * du, u)
    v = np.where(inside & (face == 1), v + np.sign(v + 1e-12) * dv, v)
    x[:, 2] = np.where(inside & (face == 2), x[:, 2] + dh, x[:, 2])
    x[:, 0] = cx + u * box.ca - v * box.sa
    x[:, 1] = cy + u * box.sa + v * box.ca
    return x


def response_costs(sim_rel: np.ndarray, sim_vel: np.ndarray, starts: np.ndarray, start_vel: np.ndarray) -> np.ndarray:
    """``match_response``'s distance (n,) with one simulated posture per candidate: ``sim_rel`` and
    ``sim_vel`` (n, J, 3), each in its candidate's own heading frame."""
    return ((starts - sim_rel) ** 2).sum(axis=(1, 2)) + 0.01 * ((start_vel - sim_vel) ** 2).sum(axis=(1, 2))


def heading_frame(points: np.ndarray, root: np.ndarray, heading: float) -> np.ndarray:
    """Points (..., J, 3) relative to a root floor position and heading (u forward, v left, h)."""
    c, s = np.cos(-heading), np.sin(-heading)
    dx = points[..., 0] - root[0]
    dy = points[..., 1] - root[1]
    return np.stack([c * dx - s * dy, s * dx + c * dy, points[..., 2]], axis=-1)


def match_response(sim_rel: np.ndarray, sim_vel: np.ndarray, starts: np.ndarray, start_vel: np.ndarray) -> int:
    """Index of the candidate whose first pose and velocity are nearest the simulated ones.

    ``sim_rel`` (J, 3) and ``starts`` (n, J, 3) are root-relative in the heading frame;
    velocities in m/s weigh a tenth of a second of motion.
    """
    d = ((starts - sim_rel[None]) ** 2).sum(axis=(1, 2)) + 0.01 * ((start_vel - sim_vel[None]) ** 2).sum(axis=(1, 2))
    return int(np.argmin(d))


def response_blend_weights(m: int) -> np.ndarray:
    """The weight (m,) of the response clip in the drawn pose at each of its first m ticks: the drawn
    response is blended in from the simulated posture over ``RESPONSE_BLEND_TICKS`` by a smoothstep
    (``tracks.tick_poses``, whose weights these are), so its first ticks are mostly the posture of the
    blow, not the clip's."""
    x = (np.arange(m) + 1.0) / (K.RESPONSE_BLEND_TICKS + 1.0)
    return np.minimum(x * x * (3.0 - 2.0 * x), 1.0)


def as_drawn(mine: np.ndarray, start: np.ndarray | None) -> np.ndarray:
    """A response's capsules (n, P, 2, 3) as the drawn blend shows them: over its first ticks mixed from
    ``start`` (m, P, 2, 3: the body as the blow found it, at those ticks) by ``response_blend_weights``
    (capsule ends interpolated: near enough to the slerped rotations over a sixth of a second).  Issue 10:
    the push was measured on the clip alone while the drawn body, still mostly where the blow found it,
    stayed in the striker's arm (spiral-knockdown, 15 cm two ticks after the hit)."""
    if start is None or len(start) == 0:
        return mine
    m = min(len(start), len(mine), K.RESPONSE_BLEND_TICKS)
    w = response_blend_weights(m)[:, None, None, None]
    out = mine.copy()
    out[:m] = start[:m] * (1.0 - w) + mine[:m] * w
    return out


def push_clear(mine: np.ndarray, radii: np.ndarray, theirs: list[tuple[np.ndarray, np.ndarray]],
               direction: np.ndarray, limit: float = K.RESPONSE_PUSH_DEPTH,
               start: np.ndarray | None = None) -> np.ndarray | None:
    """The floor offset (n, 2) that carries a forced response clear of the other bodies, or None when it
    never goes deeper than ``limit`` into them.

    ``mine`` (n, P, 2, 3): the response's floor capsules, one row per tick from the response's start;
    ``theirs``: each other body's capsules over the same ticks (n, Q, 2, 3) and radii (Q,);
    ``direction`` (2,): the floor direction of the push (from the one who struck toward the victim);
    ``start``: the body as the blow found it over the blend's first ticks (``as_drawn``): the push is
    measured on the body as drawn, and the caller carries the simulated posture the blend starts from
    by the same push (``carry_sim``).  The push goes along ``direction`` when that leaves no tick deeper than ``SOLID_DEEP_DEPTH``; when it
    does not (a crowd's neighbour stands on that side, issue 10: tight-ring), along the fan of directions
    turned ``RESPONSE_PUSH_FAN_DEGREES`` at a time up to ``RESPONSE_PUSH_FAN_MAX`` either way, the one
    that leaves fewest ticks that deep, then the least push (then the least turn). A push that leaves
    as many ticks that deep as it found, or carries the body deeper into another than it ever was, is
    not made.
    """
    n = mine.shape[0]
    if n == 0 or not theirs:
        return None
    mine = as_drawn(mine, start)
    base = _push_along(mine, radii, theirs, np.array([float(direction[0]), float(direction[1]), 0.0]), limit)
    if base is None:
        return None
    s, d, before, after, worst_before, worst_after = base
    if before == 0:  # nothing deeper than SOLID_DEEP_DEPTH to leave: no push (as along one direction)
        return None
    if after == 0:
        return s[:, None] * d[None, :2]
    best = (after, float(s.max()), 0.0, s, d, worst_after)
    step = math.radians(K.RESPONSE_PUSH_FAN_DEGREES)
    c0, s0 = float(direction[0]), float(direction[1])
    for k in range(1, int(K.RESPONSE_PUSH_FAN_MAX // K.RESPONSE_PUSH_FAN_DEGREES) + 1):
        for sign in (1.0, -1.0):
            a = sign * k * step
            dk = np.array([c0 * math.cos(a) - s0 * math.sin(a), c0 * math.sin(a) + s0 * math.cos(a), 0.0])
            got = _push_along(mine, radii, theirs, dk, limit)
            if got is None:
                continue
            sk, _, _, ak, _, wk = got
            key = (ak, float(sk.max()), abs(a))
            if key < best[:3]:
                best = (*key, sk, dk, wk)
    if best[0] >= before or best[5] > worst_before:  # no fewer deep ticks, or deeper into someone than before
        return None
    return best[3][:, None] * best[4][None, :2]


def carry_sim(sim: np.ndarray, offset: np.ndarray | None) -> np.ndarray:
    """The simulated particles (k, J, 3) a response's drawn blend starts from, carried by its push
    ``offset`` (n, 2) tick by tick (held after its last row): the blend mixes the particles' posture into
    the pushed clip, so unpushed particles would bring the body back into what the push cleared."""
    if offset is None:
        return sim
    out = np.array(sim, np.float64, copy=True)
    out[..., :2] += offset[np.minimum(np.arange(len(out)), len(offset) - 1)][:, None]
    return out


def _push_along(mine: np.ndarray, radii: np.ndarray, theirs: list[tuple[np.ndarray, np.ndarray]],
                d: np.ndarray, limit: float) -> tuple[np.ndarray, np.ndarray, int, int, float, float] | None:
    """``push_clear`` along one floor direction d (3,): the push s (n,), d, the ticks deeper than
    ``SOLID_DEEP_DEPTH`` before and after it, and the deepest overlap before and after it; None when the response never goes deeper than ``limit``.
    Per tick the push s is found by fixed-point steps (each adds the remaining depth); a body once
    pushed stays pushed (s never decreases), and the push starts early enough that it never moves
    faster than ``RESPONSE_PUSH_SPEED``, from nothing at the response's start (at most that speed
    times k + 1 ticks at row k: where the first ticks need more, the body is left that much short);
    at most ``RESPONSE_PUSH_MAX``."""
    n = mine.shape[0]

    def deepest(s: np.ndarray) -> np.ndarray:
        deep = np.full(n, -np.inf)
        moved = mine + (s[:, None, None, None] * d)
        for caps, r in theirs:
            dist = segment_distance(moved[:, :, None, 0], moved[:, :, None, 1], caps[:, None, :, 0], caps[:, None, :, 1])
            deep = np.maximum(deep, (radii[None, :, None] + r[None, None, :] - dist).max(axis=(1, 2)))
        return deep

    s = np.zeros(n)
    before = deepest(s)
    deep = before
    for _ in range(K.RESPONSE_PUSH_STEPS):
        over = deep > limit
        if not over.any():
            break
        s = np.where(over, np.minimum(s + (deep - limit) + K.RESPONSE_PUSH_EPS, K.RESPONSE_PUSH_MAX), s)
        deep = deepest(s)
    if not (s > 0).any():
        return None
    s = np.maximum.accumulate(s)
    ramp = K.RESPONSE_PUSH_SPEED * DT
    for k in range(n - 2, -1, -1):  # start early enough not to jump
        s[k] = max(s[k], s[k + 1] - ramp)
    # ...but never before the blow: from nothing at the response's start, at most that speed (a push the
    # first ticks need faster is cut to it; measured as drawn, the blend's start no longer hides a jump)
    s = np.minimum(s, ramp * np.arange(1, n + 1))
    after = deepest(s)
    return s, d, int((before > K.SOLID_DEEP_DEPTH).sum()), int((after > K.SOLID_DEEP_DEPTH).sum()), \
        float(before.max()), float(after.max())
