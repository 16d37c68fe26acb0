"""Props are solid: a body against a prop's box, and how a moving prop throws a body clear of it.

A prop is a box standing on the floor (length along its heading, width,
height).  Bodies are capsules; a capsule is tested by its two end points and
its middle, each grown by the part's radius (``depth``).  A moving prop that
meets a body gives it its own velocity along its motion and a share of it
aside (``PROP_THROW_ASIDE``), and the body slides to a stop on the floor
(``PROP_FRICTION``); at every tick the whole pose is pushed clear of the box
(ahead of its front face, or out of the side it is on), so it is never
inside (``throw``).

Positions are floor space (x, y, h) in metres, one step one tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from compiler.compiled import Prop

from . import constants as K

DT = 1.0 / K.TICKS_PER_SECOND


@dataclass(frozen=True)
class Box:
    """A prop's box over ticks: centres (n, 2), its heading's cosine and sine, half length/width, height."""

    centres: np.ndarray
    ca: float
    sa: float
    hl: float
    hw: float
    height: float
    speed: float

    @classmethod
    def of(cls, p: Prop, tt: np.ndarray) -> Box:
        hd = math.radians(p.heading)
        centres = np.array([p.position_at(float(x) / K.TICKS_PER_SECOND) for x in tt], float).reshape(-1, 2)
        moving = p.end is not None and p.speed > 0
        return cls(centres, math.cos(hd), math.sin(hd), p.size[0] / 2, p.size[1] / 2, p.size[2],
                   p.speed if moving else 0.0)

    def local(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(u along the heading, v to its left) of floor points (n, M, >=2) in the box frame of each tick."""
        dx = pts[..., 0] - self.centres[:, None, 0]
        dy = pts[..., 1] - self.centres[:, None, 1]
        return dx * self.ca + dy * self.sa, -dx * self.sa + dy * self.ca

    def depth(self, pts: np.ndarray, r: np.ndarray) -> np.ndarray:
        """How deep (n, M) each point of radius r (M,) is inside the box (negative: outside)."""
        u, v = self.local(pts)
        return np.minimum(np.minimum(self.hl + r - np.abs(u), self.hw + r - np.abs(v)), self.height + r - pts[..., 2])


def capsule_points(caps: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Capsules (..., P, 2, 3) as test points (..., 3P, 3): both ends and the middle, with their radii (3P,)."""
    mid = 0.5 * (caps[..., 0, :] + caps[..., 1, :])
    pts = np.concatenate([caps[..., 0, :], caps[..., 1, :], mid], axis=-2)
    return pts, np.concatenate([radii, radii, radii])


def throw_side(box: Box, root: tuple[float, float]) -> float:
    """+1 when the body's root is left of the box's centre line at its first tick, else -1."""
    _, v = box.local(np.array([[[root[0], root[1]]]]))
    return 1.0 if float(v[0, 0]) >= 0.0 else -1.0


def throw(pts: np.ndarray, r: np.ndarray, box: Box, side: float, aside: float = K.PROP_THROW_ASIDE) -> np.ndarray:
    """The floor offset (n, 2) that carries a body of points ``pts`` (n, M, 3), radii r (M,), clear of ``box``.

    Tick 0 is the collision: the body takes the prop's speed along its motion
    and ``aside`` of it (``PROP_THROW_ASIDE``) toward ``side`` (+1 left of the motion);
    while any point would be inside, the body is pushed out (ahead of the
    front face, or out of its side when it is beside the box's back half),
    and out of contact it slows by ``PROP_FRICTION``.
    """
    n = pts.shape[0]
    along = np.array([box.ca, box.sa])
    left = np.array([-box.sa, box.ca])
    w = along * box.speed + left * side * box.speed * aside
    o = np.zeros(2)
    out = np.zeros((n, 2))
    for k in range(n):
        if k:
            o = o + w * DT
        p = pts[k:k + 1].copy()
        p[..., :2] += o
        b = Box(box.centres[k:k + 1], box.ca, box.sa, box.hl, box.hw, box.height, box.speed)
        d = b.depth(p, r)[0]
        inside = d > -K.PROP_CLEARANCE
        if inside.any():
            u, v = b.local(p)
            u, v = u[0][inside], v[0][inside]
            o = o + push_out(box, u, v, r[inside], side)
            if float(w @ along) < box.speed:  # in contact: the body moves with the prop at least
                w = w + along * (box.speed - float(w @ along))
        else:
            s = float(np.linalg.norm(w))
            if s > 0:
                w = w * max(0.0, s - K.PROP_FRICTION * DT) / s
        out[k] = o
    return out


def push_out(box: Box, u: np.ndarray, v: np.ndarray, r: np.ndarray, side: float) -> np.ndarray:
    """The floor push (2,) that carries points at box coordinates (u along, v left; ``Box.local``) with
    radii r out of ``box``, ``PROP_CLEARANCE`` clear: those in its front half ahead of its front face,
    the rest out of the side ``side`` (+1 left of its motion)."""
    along = np.array([box.ca, box.sa])
    left = np.array([-box.sa, box.ca])
    ahead = u >= 0.0
    push_u = float(np.max(box.hl + r[ahead] + K.PROP_CLEARANCE - u[ahead], initial=0.0))
    push_v = float(np.max(box.hw + r[~ahead] + K.PROP_CLEARANCE - side * v[~ahead], initial=0.0))
    return along * push_u + left * side * push_v


def slide(pts: np.ndarray, r: np.ndarray, boxes: list[Box]) -> np.ndarray | None:
    """The floor offset (n, 2) that keeps a body of points ``pts`` (n, M, 3), radii r (M,), out of
    standing boxes (each ``Box`` with one centre): at every tick where a point is deeper than
    ``PROP_CONTACT_DEPTH`` the body is moved out through the face it needs the least to cross, and stays
    moved (it slides along the wall); None when it never touches one."""
    n = pts.shape[0]
    o = np.zeros(2)
    out = np.zeros((n, 2))
    moved = False
    for k in range(n):
        for b in boxes:
            p = pts[k:k + 1].copy()
            p[..., :2] += o
            d = b.depth(p, r)[0]
            inside = d > K.PROP_CONTACT_DEPTH
            if not inside.any():
                continue
            u, v = b.local(p)
            u, v, ri = u[0][inside], v[0][inside], r[inside]
            needs = [float(np.max(b.hl + ri - s * u)) for s in (1.0, -1.0)] + \
                    [float(np.max(b.hw + ri - s * v)) for s in (1.0, -1.0)]
            f = int(np.argmin(needs))
            normal = [np.array([b.ca, b.sa]), -np.array([b.ca, b.sa]),
                      np.array([-b.sa, b.ca]), -np.array([-b.sa, b.ca])][f]
            o = o + normal * needs[f]
            moved = True
        out[k] = o
    return out if moved else None


def _crosses(p: np.ndarray, q: np.ndarray, box: tuple[float, float, float, float, float], grow: float) -> bool:
    """Does the floor segment p-q pass through the footprint of ``box`` (cx, cy, hl, hw, heading) grown by ``grow``?"""
    cx, cy, hl, hw, hd = box
    c, s = math.cos(hd), math.sin(hd)
    def loc(a: np.ndarray) -> tuple[float, float]:
        return (a[0] - cx) * c + (a[1] - cy) * s, -(a[0] - cx) * s + (a[1] - cy) * c
    (u0, v0), (u1, v1) = loc(p), loc(q)
    lo, hi = 0.0, 1.0
    for a0, da, lim in ((u0, u1 - u0, hl + grow), (v0, v1 - v0, hw + grow)):
        if abs(da) < 1e-12:
            if abs(a0) >= lim:
                return False
            continue
        t0, t1 = (-lim - a0) / da, (lim - a0) / da
        lo, hi = max(lo, min(t0, t1)), min(hi, max(t0, t1))
        if lo >= hi:
            return False
    return True


def detour(start: tuple[float, float], goal: tuple[float, float],
           boxes: tuple[tuple[float, float, float, float, float], ...]) -> tuple[float, float]:
    """Where to head for ``goal`` from ``start`` round the standing props: the goal itself when the way is
    clear (nothing within ``PROP_DETOUR_SIGHT`` of the footprint on the way), else the corner of the first
    blocking footprint, grown by ``PROP_DETOUR_MARGIN``, that is in sight and makes the shorter way (a one-corner visibility detour; the body is re-aimed at every decision)."""
    p, q = np.asarray(start, float), np.asarray(goal, float)
    g, sight = K.PROP_DETOUR_MARGIN, K.PROP_DETOUR_SIGHT
    for box in boxes:
        if not _crosses(p, q, box, sight):
            continue
        cx, cy, hl, hw, hd = box
        c, s = math.cos(hd), math.sin(hd)
        if _crosses(p, p, box, sight):  # already at the wall: the pruning rule and the slide keep it out
            return goal
        best, best_len = None, math.inf
        for su, sv in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            u, v = su * (hl + g), sv * (hw + g)
            corner = np.array([cx + u * c - v * s, cy + u * s + v * c])
            if _crosses(p, corner, box, sight) or float(np.linalg.norm(corner - p)) < K.CHECKPOINT_RADIUS / 2:
                continue  # hidden, or reached (the next corner, or the goal, is the aim from there)
            length = float(np.linalg.norm(corner - p) + np.linalg.norm(q - corner))
            if _crosses(corner, q, box, sight):  # the goal is still hidden from it: a corner that sees it is better
                length += 1.0e3
            if length < best_len:
                best, best_len = corner, length
        if best is not None:
            return float(best[0]), float(best[1])
    return goal
