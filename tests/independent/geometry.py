"""Geometry for the independent measurement, written without the planner's or the renderer's code.

Everything is numpy, batched over leading axes.  The segment distance is not
Ericson's clamped-parameter method (which the planner uses) but the textbook
decomposition: the minimum of |P(s) - Q(t)|^2 over the unit square is either
the unconstrained critical point (when it lies inside the square and the
segments are not parallel) or lies on an edge of the square, and each edge is
a point-to-segment distance.  So two independent derivations must agree.
"""

from __future__ import annotations

import numpy as np

_EPS = 1e-12


def point_segment_distance(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from points x to segments a-b (all (..., 3), broadcast)."""
    ab = b - a
    ax = x - a
    L2 = np.sum(ab * ab, axis=-1)
    t = np.where(L2 > _EPS, np.sum(ax * ab, axis=-1) / np.where(L2 > _EPS, L2, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    c = a + t[..., None] * ab
    return np.linalg.norm(x - c, axis=-1)


def segment_segment_distance(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Closest distance between segments p1-q1 and p2-q2 ((..., 3), broadcast)."""
    p1, q1, p2, q2 = np.broadcast_arrays(*(np.asarray(v, float) for v in (p1, q1, p2, q2)))
    # the four edges of the parameter square: each an end point against the other segment
    best = np.minimum(
        np.minimum(point_segment_distance(p1, p2, q2), point_segment_distance(q1, p2, q2)),
        np.minimum(point_segment_distance(p2, p1, q1), point_segment_distance(q2, p1, q1)),
    )
    # the interior critical point of |p1 + s u - p2 - t v|^2
    u = q1 - p1
    v = q2 - p2
    w = p1 - p2
    a = np.sum(u * u, -1)
    b = np.sum(u * v, -1)
    c = np.sum(v * v, -1)
    d = np.sum(u * w, -1)
    e = np.sum(v * w, -1)
    den = a * c - b * b
    ok = den > 1e-12 * np.maximum(a * c, _EPS)
    sden = np.where(ok, den, 1.0)
    s = (b * e - c * d) / sden
    t = (a * e - b * d) / sden
    inside = ok & (s > 0) & (s < 1) & (t > 0) & (t < 1)
    diff = w + s[..., None] * u - t[..., None] * v
    interior = np.linalg.norm(diff, axis=-1)
    return np.where(inside, np.minimum(best, interior), best)


def capsule_depth(p1, q1, r1, p2, q2, r2) -> np.ndarray:  # type: ignore[no-untyped-def]
    """How deep two capsules interpenetrate (metres, > 0) or the gap between them (< 0)."""
    return np.asarray(r1) + np.asarray(r2) - segment_segment_distance(p1, q1, p2, q2)


# ---- boxes ---------------------------------------------------------------------


def box_signed_distance(points: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Signed distance from points (..., 3) given in the box's own frame (centred, axis-aligned, half
    extents ``half`` (3,)) to the box: negative inside (minus the distance to the nearest face)."""
    q = np.abs(points) - half
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
    inside = np.minimum(np.max(q, axis=-1), 0.0)
    return outside + inside


def capsule_box_depth(a: np.ndarray, b: np.ndarray, radius: np.ndarray, half: np.ndarray,
                      iterations: int = 40) -> np.ndarray:
    """How deep capsules (segments a-b (..., 3) of ``radius``, box frame) sink into a box: the largest
    ``radius - signed distance`` along the segment (> 0: inside).  The signed distance to a convex
    set is convex along a segment, so a ternary search finds its minimum."""
    lo = np.zeros(a.shape[:-1])
    hi = np.ones(a.shape[:-1])
    ab = b - a

    def f(s: np.ndarray) -> np.ndarray:
        return box_signed_distance(a + s[..., None] * ab, half)

    for _ in range(iterations):
        m1 = lo + (hi - lo) / 3.0
        m2 = hi - (hi - lo) / 3.0
        left = f(m1) < f(m2)
        hi = np.where(left, m2, hi)
        lo = np.where(left, lo, m1)
    smin = np.minimum(np.minimum(f(0.5 * (lo + hi)), f(np.zeros_like(lo))), f(np.ones_like(lo)))
    return np.asarray(radius) - smin


def world_to_box(points: np.ndarray, centre_xy: np.ndarray, heading_deg: np.ndarray, height: float) -> np.ndarray:
    """World points (x, h, -y) (..., 3) into a prop box's frame: (along its heading, across, up), origin
    at the box's centre (the box stands on the floor: its centre is at half its height).
    ``centre_xy`` (..., 2) and ``heading_deg`` (...) broadcast against the points' leading axes."""
    x = points[..., 0] - centre_xy[..., 0]
    y = -points[..., 2] - centre_xy[..., 1]
    h = points[..., 1] - 0.5 * height
    th = np.radians(heading_deg)
    c, s = np.cos(th), np.sin(th)
    return np.stack([c * x + s * y, -s * x + c * y, h], axis=-1)


# ---- rotations -----------------------------------------------------------------


def axis_matrix(axis: str, degrees: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) about a principal axis, right-handed."""
    a = np.radians(np.asarray(degrees, float))
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    if axis == "X":
        rows = [[o, z, z], [z, c, -s], [z, s, c]]
    elif axis == "Y":
        rows = [[c, z, s], [z, o, z], [-s, z, c]]
    elif axis == "Z":
        rows = [[c, -s, z], [s, c, z], [z, z, o]]
    else:
        raise ValueError(axis)
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def euler_matrix(order: str, angles: np.ndarray) -> np.ndarray:
    """The BVH convention: channels listed left to right multiply left to right (intrinsic), so
    ``Zrotation Xrotation Yrotation`` is Rz @ Rx @ Ry.  ``angles`` (..., 3) in the channels' order."""
    m = axis_matrix(order[0], angles[..., 0])
    for k in (1, 2):
        m = m @ axis_matrix(order[k], angles[..., k])
    return m


def quat_matrix(q: np.ndarray) -> np.ndarray:
    """Unit quaternions (w, x, y, z) (..., 4) to rotation matrices (..., 3, 3)."""
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def chain_fk(parents: list[int] | tuple[int, ...], offsets: np.ndarray, root_positions: np.ndarray,
             local: np.ndarray) -> np.ndarray:
    """World joint positions (F, J, 3) of a hierarchy: ``local`` (F, J, 3, 3) rotation matrices, each
    joint at its parent's position plus the parent's global rotation applied to its offset; the root
    at ``root_positions`` (F, 3) (the root's own OFFSET is not added, as BVH writers that put the
    root's position in its channels intend, and as this project's writer does with a zero offset)."""
    F, J = local.shape[:2]
    pos = np.zeros((F, J, 3))
    glob = np.zeros((F, J, 3, 3))
    offsets = np.asarray(offsets, float)
    for j, p in enumerate(parents):
        if p < 0:
            glob[:, j] = local[:, j]
            pos[:, j] = root_positions
        else:
            if p >= j:
                raise ValueError("joints must come after their parents")
            glob[:, j] = glob[:, p] @ local[:, j]
            pos[:, j] = pos[:, p] + np.einsum("fij,j->fi", glob[:, p], offsets[j])
    return pos
