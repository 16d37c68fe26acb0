"""Batched geometry for the planner: placing action-frame points on the floor, capsule distances.

The planner works in *floor space*: (x, y) on the floor as the story writes
them, and h, the height.  An action's points are stored in its action frame
(u forward, v left, h up); placed at floor position (px, py) and heading
theta they land at ``(px + cos(theta) u - sin(theta) v, py + sin(theta) u + cos(theta) v, h)``.
"""

from __future__ import annotations

import numpy as np

EPS = 1e-12


def place(u: np.ndarray, v: np.ndarray, px: np.ndarray, py: np.ndarray, c: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Floor (x, y) of action-frame points (u, v) placed at (px, py) with heading cos c, sin s.

    Every placement of the planner goes through here, in this order of operations
    (``px + c u - s v``), so that the scene, the search and the tracks agree to the last bit;
    scalars work as well as arrays."""
    return px + c * u - s * v, py + s * u + c * v


def place3(points: np.ndarray, px: np.ndarray, py: np.ndarray, c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Floor-space points (..., 3) from action-frame points (..., 3); px, py, c, s broadcast
    against ``points[..., 0]``; the height is kept."""
    x, y = place(points[..., 0], points[..., 1], px, py, c, s)
    return np.stack(np.broadcast_arrays(x, y, points[..., 2]), axis=-1)


def turn3(d: np.ndarray, c: float, s: float) -> np.ndarray:
    """A direction (3,) of the action frame in floor space: ``place3`` without the translation
    (``0 + c u`` would not keep the sign of a zero)."""
    return np.array([c * d[0] - s * d[1], s * d[0] + c * d[1], d[2]])


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Angles to (-pi, pi]: ``pi - mod(pi - a, 2 pi)``, the modulo taken only where ``pi - a`` is
    outside [0, 2 pi) (inside, it returns its argument: the same bits, and most headings are
    inside, so the costly ``np.mod`` runs on few of them)."""
    x = np.pi - a
    if np.ndim(x) == 0:
        return np.pi - np.mod(x, 2.0 * np.pi)
    out = np.flatnonzero(~((x >= 0.0) & (x < 2.0 * np.pi)))
    if out.size:
        x = np.asarray(x).copy()
        flat = x.reshape(-1)
        flat[out] = np.mod(flat[out], 2.0 * np.pi)
    return np.pi - x


def segment_distance(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Closest distance between segments p1-q1 and p2-q2, batched over leading axes (..., 3).

    Degenerate segments (points) are handled, so spheres are capsules of length 0.
    (Ericson, Real-Time Collision Detection 5.1.9, with every branch turned into a select.)
    """
    p1x, p1y, p1z = p1[..., 0], p1[..., 1], p1[..., 2]
    p2x, p2y, p2z = p2[..., 0], p2[..., 1], p2[..., 2]
    d1x, d1y, d1z = q1[..., 0] - p1x, q1[..., 1] - p1y, q1[..., 2] - p1z
    d2x, d2y, d2z = q2[..., 0] - p2x, q2[..., 1] - p2y, q2[..., 2] - p2z
    rx, ry, rz = p1x - p2x, p1y - p2y, p1z - p2z
    a = d1x * d1x + d1y * d1y + d1z * d1z
    e = d2x * d2x + d2y * d2y + d2z * d2z
    f = d2x * rx + d2y * ry + d2z * rz
    c = d1x * rx + d1y * ry + d1z * rz
    b = d1x * d2x + d1y * d2y + d1z * d2z
    denom = a * e - b * b
    a_ok = a > EPS
    e_ok = e > EPS
    safe_a = np.where(a_ok, a, 1.0)
    safe_e = np.where(e_ok, e, 1.0)
    d_ok = denom > EPS
    safe_d = np.where(d_ok, denom, 1.0)
    s = np.where(d_ok, np.clip((b * f - c * e) / safe_d, 0.0, 1.0), 0.0)
    t = (b * s + f) / safe_e
    s = np.where(t < 0.0, np.clip(-c / safe_a, 0.0, 1.0), np.where(t > 1.0, np.clip((b - c) / safe_a, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    # degenerate cases
    s = np.where(a_ok, s, 0.0)
    t = np.where(a_ok, t, np.clip(f / safe_e, 0.0, 1.0))
    s = np.where(a_ok & ~e_ok, np.clip(-c / safe_a, 0.0, 1.0), s)
    t = np.where(e_ok, t, 0.0)
    wx = rx + d1x * s - d2x * t
    wy = ry + d1y * s - d2y * t
    wz = rz + d1z * s - d2z * t
    return np.sqrt(wx * wx + wy * wy + wz * wz)



def candidate_pairs(ua: np.ndarray, uo: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pairs of ``np.nonzero(ua[:, :, None] & uo[:, None, :])`` for masks (m, P) and (m, Q), as flat
    indices into ``ua`` (row * P + p) and ``uo`` (row * Q + q), in the same (row, p, q) order: each
    row's true parts of ``ua`` against its true parts of ``uo``, without the (m, P, Q) table.

    For the solid rule's broad phase (``pruning._deepest``): the table and its three-axis ``nonzero``
    were a quarter of a duel's planning time, and the flat indices gather by one ``np.take``."""
    fa = np.flatnonzero(ua)
    fo = np.flatnonzero(uo)
    ca = fa // max(ua.shape[1], 1)
    co = np.bincount(fo // max(uo.shape[1], 1), minlength=ua.shape[0])
    rep = co[ca]
    n = int(rep.sum())
    if n == 0:
        empty = np.zeros(0, np.intp)
        return empty, empty
    # pair k of a-part j takes o-candidate (the row's first) + k: the row's run of fo, per a-part
    first_o = np.cumsum(co) - co
    start = np.cumsum(rep) - rep
    j = np.arange(n) + np.repeat(first_o[ca] - start, rep)
    return np.repeat(fa, rep), fo[j]
