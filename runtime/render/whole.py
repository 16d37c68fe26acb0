"""The whole-scene shot's geometry: for a group of bodies, the camera place that frames them tightly from each
of a set of views (azimuth, elevation), and how large the group is on screen from there; pure functions, no state.

Coordinates are the camera module's (world metres, +Y up; the azimuth of the camera's offset from what it looks
at, 0 on world +Z; the elevation above the floor's plane).  A pinhole camera of vertical half-angle ``tan_half``
(as a tangent) and width-to-height ``aspect`` sees a point when its sideways and upward offsets from the view axis
are within ``tan_half * aspect`` and ``tan_half`` times its depth.  For a fixed orientation each of the four sides
of the picture is a half-space for the eye; the tightest place is where the two sideways sides meet, or the two
upright ones, whichever is farther back: the exact tight fit of the points (asymmetric about the group's middle
where the bodies are, unlike a fit about a centre), found for every view at once.
"""

from __future__ import annotations

import numpy as np

AZIMUTHS = np.radians(np.arange(0.0, 360.0, 15.0))
"""The whole shot's candidate azimuths, every 15 degrees round the group (ours: finer changes little, measured on
crossing-swords' crowd: the best view within 2 % of the 5-degree search's)."""
ELEVATIONS = np.radians([22.0, 30.0, 38.0, 48.0, 58.0, 70.0])
"""Candidate elevations, from the follow camera's 22 degrees (lower, the front fighters hide the rear ones) up to
``from above``'s 70: a wide crowd is seen larger from higher, its depth no longer foreshortened (ours)."""
FRAME_SHARE = 0.9
"""Of the picture's half-width and half-height, the share bodies may fill: a 5 % margin at each edge (ours)."""
BODY_PAD = 0.3
"""Metres round every body's feet and head points kept inside the picture too: arms and a sword out (ours)."""
STANDING = 1.8
"""A fighter's standing height, metres: the size of a body on screen is this at its hips' depth."""
BODY_WIDTH = 0.6
"""A fighter's width on screen, metres: shoulders and arms up (ours)."""
OVERLAP = 0.6
"""A body counts as covered when a nearer one's middle is within 0.6 of their mean width across and of their
mean height up and down (ours: more than about half of it hidden)."""
COVERED_SHARE = 0.5
"""A covered body counts at half its size in a view's score: a view that lines fighters up behind each other
loses to one that shows them side by side unless it is much closer (ours: the screenplay's pair seen from the
north at 22 degrees, one behind the other)."""


def view_axes(az: np.ndarray, elev: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(C, 3) right, up and forward (looking) axes of the views ``az``, ``elev`` (C,), as ``look_at`` builds them."""
    az, elev = np.broadcast_arrays(np.asarray(az, float), np.asarray(elev, float))
    offset = np.stack([np.sin(az) * np.cos(elev), np.sin(elev), np.cos(az) * np.cos(elev)], -1)
    forward = -offset
    right = np.stack([np.cos(az), np.zeros_like(az), -np.sin(az)], -1)
    up = np.cross(right, forward)
    return right, up, forward


def tight_eyes(points: np.ndarray, az: np.ndarray, elev: np.ndarray, tan_half: float, aspect: float,
               pad: float = BODY_PAD, share: float = FRAME_SHARE) -> tuple[np.ndarray, np.ndarray]:
    """(C, 3) eyes from which every point (n, 3), grown by ``pad``, is inside the picture's ``share`` seen in
    each view, each as near as that allows; and (C, 3) the views' forward axes."""
    right, up, forward = view_axes(az, elev)
    p = np.asarray(points, float)
    ty = tan_half * share
    tx = ty * aspect
    px, py, pf = p @ right.T, p @ up.T, p @ forward.T  # (n, C)
    gx, gy = pad * np.sqrt(1.0 + tx * tx), pad * np.sqrt(1.0 + ty * ty)  # a sphere's reach across a side plane
    a1 = (px - tx * pf).max(0) + gx
    a2 = (-px - tx * pf).max(0) + gx
    a3 = (py - ty * pf).max(0) + gy
    a4 = (-py - ty * pf).max(0) + gy
    depth = np.minimum(-(a1 + a2) / (2 * tx), -(a3 + a4) / (2 * ty))  # the eye's forward coordinate
    eyes = ((a1 - a2) / 2)[:, None] * right + ((a3 - a4) / 2)[:, None] * up + depth[:, None] * forward
    return eyes, forward


def screen_sizes(hips: np.ndarray, eyes: np.ndarray, forward: np.ndarray, tan_half: float) -> np.ndarray:
    """(n, C) a standing body's height at each hip point's depth (n, 3), as a share of the picture's height."""
    depth = np.einsum("ncx,cx->nc", np.asarray(hips, float)[:, None] - eyes[None], forward)
    return STANDING / (2.0 * np.maximum(depth, 0.3) * tan_half)


def drawn_heights(hips: np.ndarray, eyes: np.ndarray, up: np.ndarray, forward: np.ndarray, tan_half: float
                  ) -> np.ndarray:
    """(n, C) how tall each body (a ``STANDING`` m upright segment from the floor under its hips) is drawn in
    each view, as a share of the picture's height: seen from above a body is foreshortened, so a steep view
    wins only when it brings the camera much closer (ours: the standing size alone chose 70 degrees for three
    fencers close together, their heads and shoulders filling the frame)."""
    feet = np.asarray(hips, float).copy()
    feet[:, 1] = 0.0
    head = feet.copy()
    head[:, 1] = STANDING

    def screen_y(p: np.ndarray) -> np.ndarray:
        rel = p[:, None] - eyes[None]
        depth = np.maximum(np.einsum("ncx,cx->nc", rel, forward), 0.3)
        return np.einsum("ncx,cx->nc", rel, up) / (depth * tan_half)

    return np.abs(screen_y(head) - screen_y(feet)) / 2.0


def body_points(roots: np.ndarray, low: float = 0.0, high: float = 1.9) -> np.ndarray:
    """Feet and head points (2n, 3) above hip points (n, 3): what must stay in the picture of a body."""
    feet, head = roots.copy(), roots.copy()
    feet[:, 1], head[:, 1] = low, high
    return np.concatenate([feet, head])


def occluded_in(hips: np.ndarray, eyes: np.ndarray, right: np.ndarray, up: np.ndarray, forward: np.ndarray,
                tan_half: float, aspect: float) -> np.ndarray:
    """(n, C) whether a nearer body covers much of each body (hips (n, 3) at one time) on screen in each view:
    their middles closer than ``OVERLAP`` of their mean width across and of their mean height up and down."""
    rel = np.asarray(hips, float)[:, None] - eyes[None]  # (n, C, 3)
    depth = np.maximum(np.einsum("ncx,cx->nc", rel, forward), 0.3)
    sx = np.einsum("ncx,cx->nc", rel, right) / (depth * tan_half * aspect)
    sy = np.einsum("ncx,cx->nc", rel, up) / (depth * tan_half)
    w = BODY_WIDTH / (depth * tan_half * aspect)
    h = STANDING / (depth * tan_half)
    nearer = depth[None] < depth[:, None] - 0.1  # [i, j]: j is nearer than i
    across = np.abs(sx[:, None] - sx[None]) < OVERLAP * (w[:, None] + w[None]) / 2
    upright = np.abs(sy[:, None] - sy[None]) < OVERLAP * (h[:, None] + h[None]) / 2
    return np.any(nearer & across & upright, axis=1)


def group_scores(points: np.ndarray, hips: np.ndarray, az: np.ndarray, elev: np.ndarray, tan_half: float,
                 aspect: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every view: the median body's drawn height (``drawn_heights``), a body mostly covered by a nearer one counting at
    ``COVERED_SHARE`` of its size (the score: how large, and how clearly, the group is seen), and the eyes
    and forward axes of its tight fit.  ``hips`` is (times, n, 3): the bodies at a few times; ``points``
    what must be in the picture at all of them."""
    eyes, forward = tight_eyes(points, az, elev, tan_half, aspect)
    right, up, _ = view_axes(az, elev)
    sizes = []
    for at in np.asarray(hips, float):
        size = drawn_heights(at, eyes, up, forward, tan_half)
        covered = occluded_in(at, eyes, right, up, forward, tan_half, aspect)
        sizes.append(np.where(covered, COVERED_SHARE * size, size))
    return np.median(np.concatenate(sizes), axis=0), eyes, forward
