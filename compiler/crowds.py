"""Where a crowd's pairs stand and how they move along its layout: plane geometry, no names.

A layout places ``count`` pair *anchors* (the middle of each pair) and gives
each a *direction* (degrees): the pair's two fighters stand on either side of
the anchor along that direction, the red one behind, the blue one ahead.

* spiral: an Archimedean spiral ``r = r1 + k * theta`` around the centre whose
  turns lie ``CROWD_SPIRAL_PITCH`` apart, from r1 out to r2; anchors evenly
  spaced along its length; the direction is the spiral's tangent (outward).
* circle: anchors evenly spaced around it, counter-clockwise from +x; the
  direction is the tangent (counter-clockwise).
* grid: columns along +x, rows along +y, centred on the centre; direction +x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .constants import CROWD_PATH_STEP, CROWD_SPIRAL_PITCH

Point = tuple[float, float]


@dataclass(frozen=True)
class Spiral:
    center: Point
    inner: float
    outer: float


@dataclass(frozen=True)
class Circle:
    center: Point
    radius: float


@dataclass(frozen=True)
class Grid:
    center: Point
    columns: int
    rows: int
    spacing: float


Shape = Spiral | Circle | Grid


@dataclass(frozen=True)
class Anchor:
    position: Point
    direction: float
    """Degrees, counter-clockwise from +x."""
    param: float
    """Where on the layout: spiral angle (radians), circle angle (radians), or grid cell index."""


_K = CROWD_SPIRAL_PITCH / (2 * math.pi)


def _spiral_point(s: Spiral, theta: float) -> Point:
    r = s.inner + _K * theta
    return (s.center[0] + r * math.cos(theta), s.center[1] + r * math.sin(theta))


def _spiral_heading(s: Spiral, theta: float) -> float:
    r = s.inner + _K * theta
    dx = _K * math.cos(theta) - r * math.sin(theta)
    dy = _K * math.sin(theta) + r * math.cos(theta)
    return math.degrees(math.atan2(dy, dx))


def _spiral_advance(s: Spiral, theta: float, distance: float, step: float = 0.05) -> float:
    """The spiral angle ``distance`` metres further along; backwards when negative, into the centre at most."""
    sign = 1.0 if distance >= 0 else -1.0
    left = abs(distance)
    while left > 1e-9:
        r = s.inner + _K * theta
        speed = math.hypot(r, _K)  # metres per radian
        ds = min(step, left)
        new = theta + sign * ds / speed
        centre = -s.inner / _K
        if new < centre:
            return centre
        theta, left = new, left - ds
    return theta


def anchors(shape: Shape, count: int) -> list[Anchor]:
    """The ``count`` pair anchors of ``shape``, in order."""
    if isinstance(shape, Spiral):
        theta_max = max(0.0, (shape.outer - shape.inner) / _K)
        total = _spiral_length(shape, theta_max)
        out, theta, walked = [], 0.0, 0.0
        for i in range(count):
            target = total * i / (count - 1) if count > 1 else 0.0
            theta, walked = _spiral_advance(shape, theta, target - walked), target
            out.append(Anchor(_spiral_point(shape, theta), _spiral_heading(shape, theta), theta))
        return out
    if isinstance(shape, Circle):
        out = []
        for i in range(count):
            a = 2 * math.pi * i / count
            p = (shape.center[0] + shape.radius * math.cos(a), shape.center[1] + shape.radius * math.sin(a))
            out.append(Anchor(p, math.degrees(a) + 90.0, a))
        return out
    out = []
    for i in range(count):
        col, row = i % shape.columns, i // shape.columns
        x = shape.center[0] + (col - (shape.columns - 1) / 2) * shape.spacing
        y = shape.center[1] + (row - (shape.rows - 1) / 2) * shape.spacing
        out.append(Anchor((x, y), 0.0, float(i)))
    return out


def _spiral_length(s: Spiral, theta_max: float, steps: int = 2000) -> float:
    if theta_max <= 0:
        return 0.0
    total, h = 0.0, theta_max / steps
    for i in range(steps):
        t = (i + 0.5) * h
        total += math.hypot(s.inner + _K * t, _K) * h
    return total


def pair_positions(anchor: Anchor, spacing: float) -> tuple[Point, Point]:
    """Red and blue fighters' start: ``spacing`` apart along the anchor's direction, red behind."""
    a = math.radians(anchor.direction)
    dx, dy = math.cos(a) * spacing / 2, math.sin(a) * spacing / 2
    x, y = anchor.position
    return (x - dx, y - dy), (x + dx, y + dy)


def along(shape: Shape, anchor: Anchor, distance: float, direction: str | None) -> list[Point]:
    """Check points every ``CROWD_PATH_STEP`` metres along ``shape`` from ``anchor``; the last at ``distance``."""
    if isinstance(shape, Grid):
        raise ValueError("a grid has no line to move along")
    backwards = direction in ("inward", "clockwise")
    n = max(1, math.ceil(distance / CROWD_PATH_STEP - 1e-9))
    points = []
    for i in range(1, n + 1):
        d = min(distance, i * CROWD_PATH_STEP) * (-1 if backwards else 1)
        if isinstance(shape, Spiral):
            p = _spiral_point(shape, _spiral_advance(shape, anchor.param, d))
        else:
            a = anchor.param + d / shape.radius if shape.radius > 0 else anchor.param
            p = (shape.center[0] + shape.radius * math.cos(a), shape.center[1] + shape.radius * math.sin(a))
        if not points or math.dist(points[-1], p) > 1e-6:
            points.append(p)
    return points


def toward(origin: Point, target: Point, distance: float) -> Point:
    """The point ``distance`` metres from ``origin`` toward ``target`` (not past it)."""
    dx, dy = target[0] - origin[0], target[1] - origin[1]
    length = math.hypot(dx, dy)
    if length <= distance or length == 0:
        return target
    return (origin[0] + dx * distance / length, origin[1] + dy * distance / length)
