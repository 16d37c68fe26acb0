"""What is drawn, as plain numpy: the shapes, the layers of instances, and their per-frame matrices.

No OpenGL here.  A scene is a list of ``Layer``s, each one shape in one colour
drawn as many instances (pyrender's ``poses=(N, 4, 4)``); ``SceneLayout``
builds them from a ``Timeline`` and gives each dynamic layer's instance
matrices at any frame.  The GL side (``runtime.render.gl``) makes one mesh
per layer and only uploads matrices per frame.

Capsules are one unit capsule per body part: a sphere of radius 1 split at
its equator.  Its instance matrix is rotation and uniform scale by the
radius, with the cylinder's half length (in radii) carried in the matrix's
otherwise unused bottom row, ``m[3, 1]``; the vertex shader moves the upper
hemisphere up and the lower one down by it.  So caps stay round whatever the
length, and a body part costs one instance rather than a cylinder and two
spheres (measured in docs/rendering.md).

World axes as ``runtime.motion.skeleton``: +Y up, floor (x, y) = world (x, 0, -y).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from runtime.timeline import Timeline

Colour = tuple[float, float, float]

# ---- shapes (positions, normals, triangle indices) ------------------------------


@dataclass(frozen=True)
class Shape:
    positions: np.ndarray
    """(vertices, 3) float32."""
    normals: np.ndarray
    """(vertices, 3) float32."""
    indices: np.ndarray
    """(triangles, 3) uint32."""


def unit_capsule(segments: int = 16, rings: int = 6) -> Shape:
    """A radius-1 sphere split at the equator into two hemispheres (y > 0 and y < 0), seamless."""
    eps = 1e-4  # hemispheres sit at y = +-eps so the shader can tell them apart by sign(y)
    lat = np.linspace(0.0, np.pi / 2, rings + 1)  # 0 = pole, pi/2 = equator
    lon = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    pos, nrm = [], []
    for sign in (1.0, -1.0):
        for a in lat:
            for b in lon:
                n = np.array([np.sin(a) * np.cos(b), sign * np.cos(a), np.sin(a) * np.sin(b)])
                nrm.append(n)
                pos.append(n + np.array([0.0, sign * eps, 0.0]))
    tris = []
    per = (rings + 1) * segments
    for h, sign in enumerate((1.0, -1.0)):
        base = h * per
        for r in range(rings):
            for s in range(segments):
                a = base + r * segments + s
                b = base + r * segments + (s + 1) % segments
                c = a + segments
                d = b + segments
                tris += [(a, c, b), (b, c, d)] if sign < 0 else [(a, b, c), (b, d, c)]
    # the side wall between the two equators
    top = rings * segments
    bot = per + rings * segments
    for s in range(segments):
        a, b = top + s, top + (s + 1) % segments
        c, d = bot + s, bot + (s + 1) % segments
        tris += [(a, b, c), (b, d, c)]
    return Shape(np.asarray(pos, np.float32), np.asarray(nrm, np.float32), _outward(np.asarray(pos), np.asarray(tris, np.uint32)))


def _outward(pos: np.ndarray, tris: np.ndarray) -> np.ndarray:
    """Wind every triangle counter-clockwise seen from outside (for a convex shape around the origin)."""
    a, b, c = pos[tris[:, 0]], pos[tris[:, 1]], pos[tris[:, 2]]
    n = np.cross(b - a, c - a)
    flip = np.einsum("ij,ij->i", n, a + b + c) < 0
    tris = tris.copy()
    tris[flip] = tris[flip][:, [0, 2, 1]]
    return tris


def unit_box() -> Shape:
    """A cube from -0.5 to 0.5 on every axis, flat normals."""
    pos, nrm, tris = [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u, v = np.eye(3)[(axis + 1) % 3], np.eye(3)[(axis + 2) % 3]
            k = len(pos)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                pos.append(0.5 * (n + du * u + dv * v))
                nrm.append(n)
            tris += [(k, k + 1, k + 2), (k, k + 2, k + 3)]
    p = np.asarray(pos, np.float32)
    t = np.asarray(tris, np.uint32)
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    flip = np.einsum("ij,ij->i", np.cross(b - a, c - a), np.asarray(nrm)[t[:, 0]]) < 0
    t[flip] = t[flip][:, [0, 2, 1]]
    return Shape(p, np.asarray(nrm, np.float32), t)


def unit_disc(segments: int = 32, inner: float = 0.0) -> Shape:
    """A flat disc (or ring, when ``inner`` > 0) of radius 1 in the XZ plane, facing +Y."""
    ang = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    outer = np.stack([np.cos(ang), np.zeros_like(ang), -np.sin(ang)], axis=1)
    if inner > 0:
        pos = np.concatenate([outer, outer * inner])
        tris = []
        for s in range(segments):
            a, b = s, (s + 1) % segments
            tris += [(a, b, segments + a), (b, segments + b, segments + a)]
    else:
        pos = np.concatenate([outer, [[0.0, 0.0, 0.0]]])
        tris = [(s, (s + 1) % segments, segments) for s in range(segments)]
    t = np.asarray(tris, np.uint32)
    p = pos.astype(np.float32)
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    flip = np.cross(b - a, c - a)[:, 1] < 0
    t[flip] = t[flip][:, [0, 2, 1]]
    return Shape(p, np.tile(np.float32([0, 1, 0]), (len(p), 1)), t)


SHAPES = {"capsule": unit_capsule, "capsule-low": lambda: unit_capsule(10, 3), "box": unit_box, "disc": unit_disc, "ring": lambda: unit_disc(inner=0.72)}

# ---- instance matrices -----------------------------------------------------------


def capsule_matrices(ends: np.ndarray, radii: np.ndarray, show: np.ndarray | None = None) -> np.ndarray:
    """(n, 4, 4) instance matrices for capsules between ``ends`` (n, 2, 3) of ``radii`` (n,)."""
    a, b = ends[:, 0].astype(np.float64), ends[:, 1].astype(np.float64)
    d = b - a
    length = np.linalg.norm(d, axis=1)
    y = np.where(length[:, None] > 1e-9, d / np.maximum(length, 1e-9)[:, None], [0.0, 1.0, 0.0])
    ref = np.where(np.abs(y[:, 1:2]) < 0.9, [[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]])
    x = np.cross(ref, y)
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    z = np.cross(x, y)
    r = np.asarray(radii, np.float64)
    m = np.zeros((len(a), 4, 4))
    m[:, :3, 0] = x * r[:, None]
    m[:, :3, 1] = y * r[:, None]
    m[:, :3, 2] = z * r[:, None]
    m[:, :3, 3] = (a + b) / 2
    m[:, 3, 1] = 0.5 * length / np.maximum(r, 1e-9)  # half length in radii: read by the vertex shader
    m[:, 3, 3] = 1.0
    if show is not None:
        m[~np.asarray(show, bool)] = 0.0
    return m.astype(np.float32)


def floor_matrices(centres: np.ndarray, headings_deg: np.ndarray, size: np.ndarray, lift: np.ndarray | float) -> np.ndarray:
    """Boxes/discs standing on the floor: centres (n, 2) floor metres, headings (n,) degrees,
    size (n, 3) as (length along the heading, width, height), bottom at ``lift``."""
    c = np.asarray(centres, np.float64).reshape(-1, 2)
    n = len(c)
    h = np.radians(np.broadcast_to(np.asarray(headings_deg, np.float64), (n,)))
    s = np.broadcast_to(np.asarray(size, np.float64), (n, 3))
    m = np.zeros((n, 4, 4))
    fwd = np.stack([np.cos(h), np.zeros(n), -np.sin(h)], axis=1)  # floor heading to world
    left = np.stack([-np.sin(h), np.zeros(n), -np.cos(h)], axis=1)
    m[:, :3, 0] = fwd * s[:, 0:1]
    m[:, :3, 1] = np.array([0.0, 1.0, 0.0]) * s[:, 2:3]
    m[:, :3, 2] = -left * s[:, 1:2]  # keeps the frame right-handed
    m[:, 0, 3] = c[:, 0]
    m[:, 1, 3] = np.broadcast_to(np.asarray(lift, np.float64), (n,)) + 0.5 * s[:, 2]
    m[:, 2, 3] = -c[:, 1]
    m[:, 3, 3] = 1.0
    return m.astype(np.float32)


def flat_matrices(centres: np.ndarray, radius: float | np.ndarray, height: float) -> np.ndarray:
    """Discs/rings of ``radius`` lying on the floor at ``height``, centres (n, 2) floor metres."""
    c = np.asarray(centres, np.float64).reshape(-1, 2)
    r = np.broadcast_to(np.asarray(radius, np.float64), (len(c),))
    m = np.zeros((len(c), 4, 4))
    m[:, 0, 0] = r
    m[:, 1, 1] = 1.0
    m[:, 2, 2] = r
    m[:, 0, 3], m[:, 1, 3], m[:, 2, 3] = c[:, 0], height, -c[:, 1]
    m[:, 3, 3] = 1.0
    return m.astype(np.float32)


# ---- layers -------------------------------------------------------------------------


@dataclass
class Layer:
    key: str
    shape: str
    """A key of ``SHAPES``: ``capsule``, ``capsule-low``, ``box``, ``disc``, ``ring``."""
    colour: Colour
    glow: float = 0.0
    """Emissive share of the colour (highlights read even in shade)."""
    poses: np.ndarray = field(default_factory=lambda: np.eye(4, dtype=np.float32)[None])
    """(n, 4, 4) instance matrices: fixed for static layers, the first frame's for dynamic ones."""
    dynamic: bool = False


FLOOR = (0.11, 0.115, 0.125)
GRID = (0.2, 0.205, 0.22)
GRID_MAJOR = (0.32, 0.33, 0.35)
BACKGROUND = (0.5, 0.54, 0.6)
"""Display colour of the sky (the others are linear)."""
SHADOW = (0.045, 0.047, 0.052)
STEEL = (0.85, 0.88, 0.95)
LOW_DETAIL_CROWD = 8
"""More characters than this get coarser capsules."""
HEIGHT_PATH, HEIGHT_SHADOW, HEIGHT_RING, HEIGHT_DISC = 0.004, 0.007, 0.010, 0.012


def tint(c: Colour, towards: float, target: float = 1.0) -> Colour:
    return tuple(float(v + (target - v) * towards) for v in c)  # type: ignore[return-value]


def scene_bounds(timeline: Timeline, margin: float = 3.0) -> tuple[float, float, float, float]:
    """Floor rectangle (x0, y0, x1, y1) holding every character, check point and nearby prop, padded."""
    pts = [np.zeros((1, 2))]
    for c in timeline.characters:
        if c.capsules.size:
            step = max(1, len(c.capsules) // 200)
            vis = c.visible[::step] if len(c.visible) == len(c.capsules) else slice(None)
            p = c.capsules[::step, :, :, [0, 2]][vis].reshape(-1, 2) * [1, -1]
            if len(p):
                pts.append(p)
        if c.path:
            pts.append(np.array([cp.position for cp in c.path]))
    core = np.concatenate(pts)
    lo, hi = core.min(0) - margin, core.max(0) + margin
    for p in timeline.props:
        if len(p.centres):
            near = np.all((p.centres >= lo - 6) & (p.centres <= hi + 6), axis=1)
            if near.any():
                q = p.centres[near]
                ext = 0.5 * max(p.size[0], p.size[1]) + 1.0
                lo, hi = np.minimum(lo, q.min(0) - ext), np.maximum(hi, q.max(0) + ext)
    lo, hi = np.floor(lo), np.ceil(hi)
    span = np.maximum(hi - lo, 12.0)
    mid = (lo + hi) / 2
    lo, hi = np.floor(mid - span / 2), np.ceil(mid + span / 2)
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


class SceneLayout:
    """The layers of one timeline and the instance matrices of its dynamic layers at any frame."""

    def __init__(self, timeline: Timeline) -> None:
        self.timeline = timeline
        self.bounds = scene_bounds(timeline)
        self.layers: list[Layer] = []
        self._static(timeline)
        self._dynamic(timeline)

    # -- static: floor, grid, paths, check point rings
    def _static(self, tl: Timeline) -> None:
        x0, y0, x1, y1 = self.bounds
        floor = floor_matrices(np.array([[(x0 + x1) / 2, (y0 + y1) / 2]]), np.zeros(1),
                               np.array([[x1 - x0, y1 - y0, 0.02]]), -0.02)
        self.layers.append(Layer("floor", "box", FLOOR, poses=floor))
        # grid lines as thin flat boxes: they antialias with the frame and hold up at any size
        for name, colour, width, keep in (("grid", GRID, 0.025, lambda v: v % 5 != 0),
                                          ("grid-major", GRID_MAJOR, 0.05, lambda v: v % 5 == 0)):
            xs = [x for x in np.arange(x0, x1 + 0.5) if keep(x)]
            ys = [y for y in np.arange(y0, y1 + 0.5) if keep(y)]
            if not xs and not ys:
                continue
            centres = [(x, (y0 + y1) / 2) for x in xs] + [((x0 + x1) / 2, y) for y in ys]
            heads = [90.0] * len(xs) + [0.0] * len(ys)
            size = [(y1 - y0, width, 0.001)] * len(xs) + [(x1 - x0, width, 0.001)] * len(ys)
            self.layers.append(Layer(name, "box", colour, poses=floor_matrices(
                np.asarray(centres), np.asarray(heads), np.asarray(size), 0.001)))
        for i, c in enumerate(tl.characters):
            if not c.path:
                continue
            start = _floor_root(c, 0)
            pts = np.array([start] + [cp.position for cp in c.path])
            seg = np.diff(pts, axis=0)
            length = np.linalg.norm(seg, axis=1)
            keep = length > 1e-6
            if keep.any():
                centres = (pts[:-1] + pts[1:])[keep] / 2
                heads = np.degrees(np.arctan2(seg[keep, 1], seg[keep, 0]))
                size = np.stack([length[keep], np.full(keep.sum(), 0.06), np.full(keep.sum(), 0.002)], axis=1)
                self.layers.append(Layer(f"path{i}", "box", tint(c.colour, 0.35),
                                         poses=floor_matrices(centres, heads, size, HEIGHT_PATH)))
            rings = flat_matrices(pts[1:], 0.32, HEIGHT_RING)
            self.layers.append(Layer(f"ring{i}", "ring", tint(c.colour, 0.2), glow=0.15, poses=rings))

    # -- dynamic: bodies by colour, highlights, shadows, reached check points, props
    def _dynamic(self, tl: Timeline) -> None:
        self._chars = [c for c in tl.characters if c.capsules.size]
        # crowds are small on screen and vertex-bound on llvmpipe: coarser capsules (docs/rendering.md)
        capsule = "capsule-low" if len(self._chars) > LOW_DETAIL_CROWD else "capsule"
        groups: dict[tuple[str, Colour, float], list[int]] = {}
        offset = 0
        radii = []
        for c in self._chars:
            hi = set(c.highlight_parts)
            for k, part in enumerate(c.part_names):
                if part == "sword":
                    key = (capsule, STEEL, 0.35)
                elif part in hi:
                    key = (capsule, tint(c.colour, 0.55), 0.25)
                else:
                    key = (capsule, tuple(c.colour), 0.0)  # type: ignore[assignment]
                groups.setdefault(key, []).append(offset + k)
            radii.extend(c.part_radii)
            offset += len(c.part_names)
        self._radii = np.asarray(radii, np.float32)
        self._part_owner = np.concatenate([np.full(len(c.part_names), i) for i, c in enumerate(self._chars)]) if self._chars else np.zeros(0, int)
        self._groups: list[tuple[Layer, np.ndarray]] = []
        for n, ((shape, colour, glow), idx) in enumerate(sorted(groups.items(), key=lambda kv: kv[1][0])):
            layer = Layer(f"body{n}", shape, colour, glow, dynamic=True)
            self.layers.append(layer)
            self._groups.append((layer, np.asarray(idx)))
        if self._chars:
            self._shadow = Layer("shadows", "disc", SHADOW, dynamic=True)
            self.layers.append(self._shadow)
        self._reached: list[tuple[Layer, np.ndarray, np.ndarray]] = []
        for i, c in enumerate(tl.characters):
            if c.path:
                times = np.array([cp.reached if cp.reached is not None else np.inf for cp in c.path])
                layer = Layer(f"reached{i}", "disc", tuple(c.colour), 0.2, dynamic=True)  # type: ignore[arg-type]
                self.layers.append(layer)
                self._reached.append((layer, np.array([cp.position for cp in c.path]), times))
        self._props: list[tuple[Layer, list[int]]] = []
        by_colour: dict[Colour, list[int]] = {}
        for j, p in enumerate(tl.props):
            by_colour.setdefault(tuple(p.colour), []).append(j)  # type: ignore[arg-type]
        for n, (colour, idx) in enumerate(by_colour.items()):
            layer = Layer(f"props{n}", "box", colour, dynamic=True)
            self.layers.append(layer)
            self._props.append((layer, idx))
        first = self.instances(0)
        for layer in self.layers:
            if layer.dynamic:
                layer.poses = first[layer.key]

    def instances(self, frame: int) -> dict[str, np.ndarray]:
        """Instance matrices of every dynamic layer at ``frame`` (clamped to the timeline)."""
        tl = self.timeline
        out: dict[str, np.ndarray] = {}
        t = frame / tl.fps
        if self._chars:
            caps, show, roots = [], [], []
            for c in self._chars:
                f = min(max(frame, 0), len(c.capsules) - 1)
                caps.append(c.capsules[f])
                vis = bool(c.visible[f]) if len(c.visible) > f else True
                show.append(np.full(len(c.part_names), vis))
                roots.append(_floor_root(c, f) if vis else (np.nan, np.nan))
            m = capsule_matrices(np.concatenate(caps), self._radii, np.concatenate(show))
            for layer, idx in self._groups:
                out[layer.key] = m[idx]
            r = np.asarray(roots)
            sh = flat_matrices(np.nan_to_num(r), 0.38, HEIGHT_SHADOW)
            sh[np.isnan(r[:, 0])] = 0.0
            out[self._shadow.key] = sh
        for layer, pos, times in self._reached:
            m = flat_matrices(pos, 0.22, HEIGHT_DISC)
            m[times > t + 1e-9] = 0.0
            out[layer.key] = m
        for layer, idx in self._props:
            mats = []
            for j in idx:
                p = tl.props[j]
                if not len(p.centres):
                    mats.append(np.zeros((1, 4, 4), np.float32))
                    continue
                f = min(max(frame, 0), len(p.centres) - 1)
                mats.append(floor_matrices(p.centres[f:f + 1], p.headings[f:f + 1], np.asarray([p.size]), 0.0))
            out[layer.key] = np.concatenate(mats)
        return out


def _floor_root(c, frame: int) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """A character's floor point at ``frame``: its root joint, else the middle of its capsules."""
    if c.joints.size:
        p = c.joints[min(frame, len(c.joints) - 1), 0]
    else:
        p = c.capsules[min(frame, len(c.capsules) - 1)].reshape(-1, 3).mean(0)
    return float(p[0]), float(-p[2])
