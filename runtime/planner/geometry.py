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
    """Floor (x, y) of action-frame points (u, v) placed at (px, py) with heading cos c, sin s."""
    return px + c * u - s * v, py + s * u + c * v


def place3(points: np.ndarray, px: np.ndarray, py: np.ndarray, c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Floor-space points (..., 3) from action-frame points (..., 3); px, py, c, s broadcast
    against ``points[..., 0]``."""
    u = points[..., 0]
    v = points[..., 1]
    x = px + c * u - s * v
    y = py + s * u + c * v
    return np.stack(np.broadcast_arrays(x, y, points[..., 2]), axis=-1)


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - a, 2.0 * np.pi)


def segment_distance(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Closest distance between segments p1-q1 and p2-q2, batched over leading axes (..., 3).

    Degenerate segments (points) are handled, so spheres are capsules of length 0.
    """
    d1 = q1 - p1
    d2 = q2 - p2
    r = p1 - p2
    a = np.einsum("...i,...i->...", d1, d1)
    e = np.einsum("...i,...i->...", d2, d2)
    f = np.einsum("...i,...i->...", d2, r)
    c = np.einsum("...i,...i->...", d1, r)
    b = np.einsum("...i,...i->...", d1, d2)
    denom = a * e - b * b
    a_ok = a > EPS
    e_ok = e > EPS
    safe_a = np.where(a_ok, a, 1.0)
    safe_e = np.where(e_ok, e, 1.0)
    safe_d = np.where(denom > EPS, denom, 1.0)
    s = np.where(denom > EPS, np.clip((b * f - c * e) / safe_d, 0.0, 1.0), 0.0)
    t = (b * s + f) / safe_e
    s = np.where(t < 0.0, np.clip(-c / safe_a, 0.0, 1.0), np.where(t > 1.0, np.clip((b - c) / safe_a, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    # degenerate cases
    s = np.where(~a_ok, 0.0, s)
    t = np.where(~a_ok, np.clip(f / safe_e, 0.0, 1.0), t)
    s = np.where(a_ok & ~e_ok, np.clip(-c / safe_a, 0.0, 1.0), s)
    t = np.where(~e_ok, 0.0, t)
    diff = (p1 + d1 * s[..., None]) - (p2 + d2 * t[..., None])
    return np.sqrt(np.einsum("...i,...i->...", diff, diff))


def segment_distance_scalar(p1, q1, p2, q2) -> float:  # type: ignore[no-untyped-def]
    """The same distance for single segments, written plainly (the reference planner's version)."""
    return float(segment_distance(np.asarray(p1, float), np.asarray(q1, float), np.asarray(p2, float), np.asarray(q2, float)))
