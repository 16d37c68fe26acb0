"""Camera work from the story's directives: follow, whole scene, orbit; one pose per frame.

Poses are pyrender's: a camera-to-world matrix, looking down its -Z with +Y
up.  The camera is placed by a look-at point, a distance, an azimuth (yaw of
the camera's offset from the point; 0 puts it on world +Z, the floor's south,
looking north) and an elevation.

* ``follow``: looks at the centre of the named characters (those on stage),
  from a distance that fits their spread in the frame, from the side of the
  line between the first two so both read in profile.  Point, distance and
  azimuth are each smoothed by a critically damped spring, so the camera
  glides and never overshoots.
* ``whole``: a steady wide shot fitting every character on stage during the
  directive's span, their check points, and props that come near them.
* ``orbit``: circles a floor point at a radius (6 m unless given), one turn
  per 24 seconds.

Directives switch at their start times with a cut (the springs restart on
their target).  Without directives the camera follows everyone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from compiler.compiled import CameraDirective
from runtime.timeline import Timeline

YFOV = np.radians(40.0)
ELEVATION = np.radians(22.0)
WHOLE_ELEVATION = np.radians(38.0)
LOOK_HEIGHT = 0.9
ORBIT_PERIOD = 24.0
ORBIT_RADIUS = 6.0
MIN_DISTANCE = 3.2


@dataclass(frozen=True)
class Spring:
    """A critically damped spring: reaches its target without overshoot, in about 4/omega seconds."""

    omega: float

    def step(self, x: np.ndarray, v: np.ndarray, target: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        # exact solution of x'' = omega^2 (target - x) - 2 omega x' over dt
        w = self.omega
        e = np.exp(-w * dt)
        d = x - target
        j = v + w * d
        return target + (d + j * dt) * e, (v - w * j * dt) * e


POINT_SPRING = Spring(5.0)
DISTANCE_SPRING = Spring(2.0)
AZIMUTH_SPRING = Spring(1.2)


def look_at(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    z = eye - target
    z = z / max(np.linalg.norm(z), 1e-9)
    x = np.cross([0.0, 1.0, 0.0], z)
    if np.linalg.norm(x) < 1e-6:
        x = np.array([1.0, 0.0, 0.0])
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, eye
    return m


def orbit_pose(target: np.ndarray, distance: float, azimuth: float, elevation: float) -> np.ndarray:
    offset = np.array([np.sin(azimuth) * np.cos(elevation), np.sin(elevation), np.cos(azimuth) * np.cos(elevation)])
    return look_at(target + distance * offset, target)


def fit_distance(points: np.ndarray, centre: np.ndarray, azimuth: float, elevation: float, aspect: float,
                 pad: float = 0.5) -> float:
    """Distance from ``centre`` at which every point (padded by ``pad`` metres) is inside the view."""
    pose = orbit_pose(centre, 1.0, azimuth, elevation)
    rel = np.asarray(points, float) - centre
    x = np.abs(rel @ pose[:3, 0]) + pad
    y = np.abs(rel @ pose[:3, 1]) + pad
    z = rel @ pose[:3, 2]  # towards the camera
    ty = np.tan(YFOV / 2) * 0.92
    tx = ty * aspect
    need = np.maximum(z + x / tx, z + y / ty) if len(rel) else np.zeros(1)
    return max(MIN_DISTANCE, float(need.max()))


def body_points(roots: np.ndarray) -> np.ndarray:
    """Feet and head points above floor positions (n, 3): what must stay in frame of a body."""
    feet = roots.copy()
    feet[:, 1] = 0.0
    head = roots.copy()
    head[:, 1] = 1.9
    return np.concatenate([feet, head])


def _wrap(a: np.ndarray | float) -> np.ndarray | float:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


class CameraPlanner:
    """Per-frame camera poses for a timeline, at the frames the video shows."""

    def __init__(self, timeline: Timeline, aspect: float) -> None:
        self.tl = timeline
        self.aspect = aspect
        directives = sorted(timeline.camera, key=lambda d: d.start)
        if not directives or directives[0].start > 1e-9:  # before the story's first word: follow everyone
            directives.insert(0, CameraDirective(0.0, "follow"))
        self.directives = tuple(directives)
        self.names = [c.name for c in timeline.characters]
        frames = max(timeline.frame_count, 1)
        roots, vis = [], []
        for c in timeline.characters:
            if c.joints.size:
                r = c.joints[:, 0].astype(float)
            elif c.capsules.size:
                r = c.capsules.reshape(len(c.capsules), -1, 3).mean(1).astype(float)
            else:
                r = np.zeros((frames, 3))
            r = _fit_length(r, frames)
            roots.append(r)
            v = c.visible if len(c.visible) else np.ones(frames, bool)
            vis.append(_fit_length(v.astype(bool), frames))
        self.roots = np.stack(roots, 0) if roots else np.zeros((0, frames, 3))
        self.visible = np.stack(vis, 0) if vis else np.zeros((0, frames), bool)

    def directive_at(self, t: float) -> tuple[int, CameraDirective]:
        k = 0
        for i, d in enumerate(self.directives):
            if d.start <= t + 1e-9:
                k = i
        return k, self.directives[k]

    def poses(self, frames: np.ndarray) -> np.ndarray:
        """(len(frames), 4, 4) camera poses at the given timeline frames (ascending)."""
        frames = np.asarray(frames, int)
        out = np.zeros((len(frames), 4, 4))
        fps = self.tl.fps
        current = -1
        state: dict[str, np.ndarray] = {}
        whole_pose = np.eye(4)
        orbit_centre: tuple[float, float] = (0.0, 0.0)
        prev_t = 0.0
        for n, f in enumerate(frames):
            t = f / fps
            k, d = self.directive_at(t)
            cut = k != current
            current = k
            if d.mode == "orbit":
                if cut:
                    orbit_centre = d.center or self._centre(f)
                target = np.array([orbit_centre[0], LOOK_HEIGHT, -orbit_centre[1]])
                az = 2 * np.pi * (t - d.start) / ORBIT_PERIOD
                out[n] = orbit_pose(target, d.distance or ORBIT_RADIUS, az, ELEVATION)
            elif d.mode == "whole":
                if cut:
                    whole_pose = self._whole(d, k)
                out[n] = whole_pose
            else:
                point, dist, az = self._follow_target(d, f, state.get("az"))
                if cut:
                    state = {"p": point, "vp": np.zeros(3), "d": np.array(dist), "vd": np.zeros(()),
                             "az": np.array(az), "vaz": np.zeros(())}
                else:
                    dt = t - prev_t
                    state["p"], state["vp"] = POINT_SPRING.step(state["p"], state["vp"], point, dt)
                    state["d"], state["vd"] = DISTANCE_SPRING.step(state["d"], state["vd"], np.array(dist), dt)
                    goal = state["az"] + _wrap(az - state["az"])
                    state["az"], state["vaz"] = AZIMUTH_SPRING.step(state["az"], state["vaz"], goal, dt)
                out[n] = orbit_pose(state["p"], float(state["d"]), float(state["az"]), ELEVATION)
            prev_t = t
        return out.astype(np.float32)

    # -- helpers
    def _indices(self, names: tuple[str, ...]) -> list[int]:
        idx = [self.names.index(n) for n in names if n in self.names]
        return idx or list(range(len(self.names)))

    def _centre(self, f: int) -> tuple[float, float]:
        if not len(self.roots):
            return (0.0, 0.0)
        p = self.roots[:, min(f, self.roots.shape[1] - 1)].mean(0)
        return (float(p[0]), float(-p[2]))

    def _follow_target(self, d: CameraDirective, f: int, current_az: np.ndarray | None) -> tuple[np.ndarray, float, float]:
        f = min(f, self.roots.shape[1] - 1) if len(self.roots) else 0
        idx = self._indices(d.targets)
        on = [i for i in idx if self.visible[i, f]] or idx
        if not on:
            return np.array([0.0, LOOK_HEIGHT, 0.0]), MIN_DISTANCE * 2, 0.0
        pts = self.roots[on, f].copy()
        pts[:, 1] = LOOK_HEIGHT
        centre = pts.mean(0)
        az = float(current_az) if current_az is not None else 0.0
        if len(pts) >= 2:
            flat = pts[:, [0, 2]] - centre[[0, 2]]
            _, s, vt = np.linalg.svd(flat, full_matrices=False)
            if s[0] > 0.4:  # a clear line between them: look at it side on
                axis = vt[0]
                side = np.array([-axis[1], axis[0]])
                cand = np.arctan2(side[0], side[1])
                options = np.array([cand, cand + np.pi])
                ref = az if current_az is not None else 0.0
                az = float(options[np.argmin(np.abs(_wrap(options - ref)))])
        dist = fit_distance(body_points(pts), centre, az, ELEVATION, self.aspect, pad=0.8)
        return centre, dist, az

    def _whole(self, d: CameraDirective, k: int) -> np.ndarray:
        fps = self.tl.fps
        end = self.directives[k + 1].start if k + 1 < len(self.directives) else self.tl.length
        f0 = int(np.floor(d.start * fps))
        f1 = max(f0 + 1, int(np.ceil(end * fps)))
        pts = []
        for i, c in enumerate(self.tl.characters):
            sl = slice(min(f0, self.roots.shape[1] - 1), f1)
            on = self.visible[i, sl]
            if on.any():
                pts.append(self.roots[i, sl][on])
            for cp in c.path:
                pts.append(np.array([[cp.position[0], 0.0, -cp.position[1]]]))
        allp = np.concatenate(pts) if pts else np.zeros((1, 3))
        lo, hi = allp.min(0), allp.max(0)
        for p in self.tl.props:  # props that come within 4 m of the action, clipped to it
            if not len(p.centres):
                continue
            c = p.centres[min(f0, len(p.centres) - 1):f1]
            w = np.stack([c[:, 0], np.zeros(len(c)), -c[:, 1]], 1)
            near = np.all((w[:, [0, 2]] > lo[[0, 2]] - 4) & (w[:, [0, 2]] < hi[[0, 2]] + 4), axis=1)
            if near.any():
                q = np.clip(w[near], lo - 4, hi + 4)
                allp = np.concatenate([allp, q])
        allp = allp.copy()
        allp[:, 1] = LOOK_HEIGHT
        lo, hi = allp.min(0), allp.max(0)
        centre = (lo + hi) / 2
        corners = np.array([[x, LOOK_HEIGHT, z] for x in (lo[0], hi[0]) for z in (lo[2], hi[2])])
        dist = fit_distance(body_points(corners), centre, 0.0, WHOLE_ELEVATION, self.aspect, pad=0.5)
        return orbit_pose(centre, dist, 0.0, WHOLE_ELEVATION)


def _fit_length(a: np.ndarray, frames: int) -> np.ndarray:
    if len(a) >= frames:
        return a[:frames]
    if not len(a):
        return np.zeros((frames,) + a.shape[1:], a.dtype)
    return np.concatenate([a, np.repeat(a[-1:], frames - len(a), axis=0)])
