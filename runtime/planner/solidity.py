"""Honest numbers: how far the drawn bodies pass into each other and into props (issue 10 item 5).

Computed after planning from what the video draws: each character's capsules
(``CharacterTrack.capsules``, float32 world end points, and ``part_radii``)
and each prop's box (``PropTrack`` centres and headings, the box standing on
the floor).  Every pair of visible characters is compared, whatever their
relation (opponents, allies, crowd neighbours, bystanders), every part against
every part: two capsules interpenetrate by ``r1 + r2 - distance(segments)``.
A part is inside a prop by ``r - signed distance(segment, box)``.

Nothing is excused (a blow's contact counts like any other overlap): the
numbers say what a viewer sees.  The per-frame value is the deepest overlap of
the frame; ``SOLID_TOUCH_DEPTH`` and ``SOLID_DEEP_DEPTH`` split the frames.

Cost: a broad phase on one sphere per character and frame, vectorised over
all pairs and frames at once, then one sphere per part for the pairs and
frames that remain, and the exact segment distance only for the part pairs
whose spheres meet.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from runtime.timeline import CharacterTrack, Overlap, PropOverlap, PropTrack, Solidity

from . import constants as K
from .geometry import segment_distance


@dataclass
class _Bodies:
    """Every character's capsules padded to one part count: (N, F, P, ...)."""

    names: list[str]
    parts: list[tuple[str, ...]]
    caps: np.ndarray       # (N, F, P, 2, 3) float64
    radii: np.ndarray      # (N, P); padding 0
    valid: np.ndarray      # (N, P) bool
    visible: np.ndarray    # (N, F) bool
    mid: np.ndarray        # (N, F, P, 3) part sphere centres
    reach: np.ndarray      # (N, F, P) part sphere radii (half length + radius); padding -inf
    centre: np.ndarray     # (N, F, 3) body sphere centres
    extent: np.ndarray     # (N, F) body sphere radii


def _bodies(tracks: Sequence[CharacterTrack], frame_count: int) -> _Bodies:
    N, F = len(tracks), frame_count
    P = max((len(t.part_names) for t in tracks), default=0)
    caps = np.zeros((N, F, P, 2, 3))
    radii = np.zeros((N, P))
    valid = np.zeros((N, P), bool)
    visible = np.zeros((N, F), bool)
    for i, t in enumerate(tracks):
        n = len(t.part_names)
        f = min(F, t.capsules.shape[0])
        # the float32 the timeline stores and the renderer draws, not a float64 the planner had before
        caps[i, :f, :n] = np.asarray(t.capsules[:f], np.float32).astype(np.float64)
        if f < F and f > 0:
            caps[i, f:, :n] = caps[i, f - 1, :n]
        radii[i, :n] = t.part_radii
        valid[i, :n] = True
        visible[i, :f] = np.asarray(t.visible[:f], bool)
    mid = 0.5 * (caps[..., 0, :] + caps[..., 1, :])
    half = 0.5 * np.linalg.norm(caps[..., 1, :] - caps[..., 0, :], axis=-1)
    reach = np.where(valid[:, None, :], half + radii[:, None, :], -np.inf)
    w = valid[:, None, :, None].astype(np.float64)
    centre = (mid * w).sum(axis=2) / np.maximum(w.sum(axis=2), 1.0)
    extent = np.where(valid[:, None, :], np.linalg.norm(mid - centre[:, :, None], axis=-1) + reach, -np.inf).max(
        axis=2, initial=-np.inf)
    return _Bodies([t.name for t in tracks], [tuple(t.part_names) for t in tracks], caps, radii, valid, visible,
                   mid, reach, centre, extent)


def _first_max(groups: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each distinct group, the group and the index (into ``values``) of its largest value."""
    order = np.lexsort((-values, groups))
    g = groups[order]
    first = np.r_[True, g[1:] != g[:-1]] if g.size else np.zeros(0, bool)
    return g[first], order[first]


def _bodies_against_bodies(b: _Bodies, fps: float, chunk: int) -> tuple[np.ndarray, list, np.ndarray]:
    """Per frame the deepest overlap of any two characters (-inf: none) and who/which parts; per character
    the frames its body is deeper than ``SOLID_DEEP_DEPTH`` in another's."""
    N, F = b.visible.shape
    best = np.full(F, -np.inf)
    who: list = [None] * F
    deep_frames = np.zeros((N, F), bool)
    if N < 2 or F == 0:
        return best, who, deep_frames
    ia, ib = np.triu_indices(N, 1)
    gap = np.linalg.norm(b.centre[ia] - b.centre[ib], axis=-1)              # (pairs, F)
    near = b.visible[ia] & b.visible[ib] & (gap < b.extent[ia] + b.extent[ib])
    pair, frame = np.nonzero(near)
    cand_depth = np.full(pair.size, -np.inf)
    cand_pa = np.zeros(pair.size, int)
    cand_pb = np.zeros(pair.size, int)
    for s in range(0, pair.size, chunk):
        k = np.arange(s, min(s + chunk, pair.size))
        A, B, f = ia[pair[k]], ib[pair[k]], frame[k]
        ma, mb = b.mid[A, f], b.mid[B, f]                                  # (n, P, 3)
        ra, rb = b.reach[A, f], b.reach[B, f]                              # (n, P)
        close = np.linalg.norm(ma[:, :, None] - mb[:, None, :], axis=-1) < ra[:, :, None] + rb[:, None, :]
        n, pa, pb = np.nonzero(close)
        if n.size == 0:
            continue
        ca, cb = b.caps[A[n], f[n], pa], b.caps[B[n], f[n], pb]           # (m, 2, 3)
        d = segment_distance(ca[:, 0], ca[:, 1], cb[:, 0], cb[:, 1])
        depth = b.radii[A[n], pa] + b.radii[B[n], pb] - d
        g, j = _first_max(n, depth)
        cand_depth[k[g]] = depth[j]
        cand_pa[k[g]], cand_pb[k[g]] = pa[j], pb[j]
    hit = np.isfinite(cand_depth)
    pair, frame, cand_depth, cand_pa, cand_pb = pair[hit], frame[hit], cand_depth[hit], cand_pa[hit], cand_pb[hit]
    deep = cand_depth > K.SOLID_DEEP_DEPTH
    deep_frames[ia[pair[deep]], frame[deep]] = True
    deep_frames[ib[pair[deep]], frame[deep]] = True
    fr, j = _first_max(frame, cand_depth)
    best[fr] = cand_depth[j]
    for f, jj in zip(fr.tolist(), j.tolist()):
        A, B = int(ia[pair[jj]]), int(ib[pair[jj]])
        who[f] = (b.names[A], b.parts[A][cand_pa[jj]], b.names[B], b.parts[B][cand_pb[jj]])
    return best, who, deep_frames


def _box_signed_distance(q: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Signed distance of points (..., 3) in a box's own frame (centred, axis-aligned) to the box."""
    e = np.abs(q) - half
    return np.linalg.norm(np.maximum(e, 0.0), axis=-1) + np.minimum(e.max(axis=-1), 0.0)


GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0

PROP_INSIDE_DEPTH = 1.0e-4
"""A body is counted inside a prop when a part is deeper than this (metres), not merely > 0: a body slid
along a wall (``props.slide``) rests exactly on its face, and there the sign of a depth of a few
micrometres depends on the rounding of the prop's size in timeline.json and on float32 capsules (issue 10:
the planner's count and the independent one from the files differed by 5 frames of wall-duel, all at
depths under 0.01 mm).  0.1 mm is far under anything drawn (ours)."""


def segment_box_depth(p: np.ndarray, q: np.ndarray, radius: np.ndarray, half: np.ndarray) -> np.ndarray:
    """How deep capsules p-q (..., 3, box frame) of ``radius`` are in a box of half extents ``half``:
    ``radius`` minus the least signed distance along the segment (> 0: inside).  The signed distance to
    a convex box is convex along a segment, so a golden-section search finds its least value;
    ``K.SOLID_BOX_ITERATIONS`` steps leave the segment's parameter known to well under 0.1 mm."""
    lo = np.zeros(p.shape[:-1])
    hi = np.ones(p.shape[:-1])
    u = q - p

    def sd(t: np.ndarray) -> np.ndarray:
        return _box_signed_distance(p + t[..., None] * u, half)

    x1 = hi - GOLDEN * (hi - lo)
    x2 = lo + GOLDEN * (hi - lo)
    f1, f2 = sd(x1), sd(x2)
    for _ in range(K.SOLID_BOX_ITERATIONS):
        left = f1 <= f2  # the least value lies in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        nx1, nx2 = hi - GOLDEN * (hi - lo), lo + GOLDEN * (hi - lo)
        nf = sd(np.where(left, nx1, nx2))
        x1, x2 = np.where(left, nx1, x2), np.where(left, x1, nx2)
        f1, f2 = np.where(left, nf, f2), np.where(left, f1, nf)
    least = np.minimum(np.minimum(f1, f2), np.minimum(sd(np.zeros_like(lo)), sd(np.ones_like(lo))))
    return np.asarray(radius) - least


def _bodies_in_props(b: _Bodies, props: Sequence[PropTrack], frame_count: int
                     ) -> tuple[np.ndarray, list]:
    """Per frame the deepest any body part is inside any prop's box (-inf: none near) and which."""
    F = frame_count
    best = np.full(F, -np.inf)
    who: list = [None] * F
    for prop in props:
        half = 0.5 * np.asarray(prop.size, np.float64)
        n = min(F, prop.centres.shape[0])
        cxy = np.asarray(prop.centres[:n], np.float32).astype(np.float64)
        th = np.radians(np.asarray(prop.headings[:n], np.float32).astype(np.float64))
        box_centre = np.stack([cxy[:, 0], np.full(n, half[2]), -cxy[:, 1]], axis=-1)   # world (x, h, -y)
        for i, name in enumerate(b.names):
            near = b.visible[i, :n] & (np.linalg.norm(b.centre[i, :n] - box_centre, axis=-1)
                                       < b.extent[i, :n] + np.linalg.norm(half))
            f = np.flatnonzero(near)
            if f.size == 0:
                continue
            P = int(b.valid[i].sum())
            caps = b.caps[i, f, :P]                                       # (m, P, 2, 3)
            x = caps[..., 0] - cxy[f, None, None, 0]
            y = -caps[..., 2] - cxy[f, None, None, 1]
            c, s = np.cos(th[f])[:, None, None], np.sin(th[f])[:, None, None]
            local = np.stack([c * x + s * y, -s * x + c * y, caps[..., 1] - half[2]], axis=-1)
            depth = segment_box_depth(local[:, :, 0], local[:, :, 1], b.radii[i, :P][None], half)  # (m, P)
            part = depth.argmax(axis=1)
            d = depth[np.arange(f.size), part]
            better = d > best[f]
            for ff, pp, dd in zip(f[better].tolist(), part[better].tolist(), d[better].tolist()):
                best[ff] = dd
                who[ff] = (name, b.parts[i][pp], prop.name)
    return best, who


def solidity(tracks: Sequence[CharacterTrack], props: Sequence[PropTrack], fps: float, frame_count: int,
             *, chunk: int = 2048) -> tuple[Solidity, dict[str, int]]:
    """The scene's ``Solidity`` and, per character, the frames its body is deeper than ``SOLID_DEEP_DEPTH``
    in another's (``CharacterMetrics.penetration_frames``)."""
    b = _bodies(tracks, frame_count)
    best, who, deep_frames = _bodies_against_bodies(b, fps, chunk)
    deepest = None
    if np.isfinite(best).any() and best.max() > 0:
        k = int(np.argmax(best))
        a, pa, o, pb = who[k]
        deepest = Overlap(depth_m=round(float(best[k]), 4), frame=k, time=round(k / fps, 3),
                          a=a, part_a=pa, b=o, part_b=pb)
    in_prop, which = _bodies_in_props(b, props, frame_count)
    deepest_in_prop = None
    if np.isfinite(in_prop).any() and in_prop.max() > PROP_INSIDE_DEPTH:
        k = int(np.argmax(in_prop))
        name, part, prop = which[k]
        deepest_in_prop = PropOverlap(depth_m=round(float(in_prop[k]), 4), frame=k, time=round(k / fps, 3),
                                      who=name, part=part, prop=prop)
    record = Solidity(
        frames=frame_count,
        frames_over_2cm=int((best > K.SOLID_TOUCH_DEPTH).sum()),
        frames_over_5cm=int((best > K.SOLID_DEEP_DEPTH).sum()),
        deepest=deepest,
        prop_frames=int((in_prop > PROP_INSIDE_DEPTH).sum()),
        prop_frames_over_5cm=int((in_prop > K.SOLID_DEEP_DEPTH).sum()),
        deepest_in_prop=deepest_in_prop,
    )
    return record, {name: int(deep_frames[i].sum()) for i, name in enumerate(b.names)}
