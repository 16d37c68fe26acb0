"""Camera work from the story's directives: follow (and its shots), whole scene, orbit; one pose per frame.

Poses are pyrender's: a camera-to-world matrix, looking down its -Z with +Y
up.  The camera is placed by a look-at point, a distance, an azimuth (yaw of
the camera's offset from the point; 0 puts it on world +Z, the floor's south,
looking north) and an elevation.

* ``follow``: looks at the centre of the named characters (those on stage),
  from a distance that fits them in the frame (their whole bodies; a
  ``close-up`` their heads and shoulders, a ``medium`` shot from the waist up)
  or the story's ``at 4 m``.  By default, and ``from the side``, from the side
  of the line between the first two, so both read in profile: the line is
  smoothed over a short centred window and looked ahead of by the spring's
  lag, with no dead zone at close range; while a blow is coming (an attack of
  a target starts within ``BLOW_LEAD`` s, or is under way) the line is the
  attacker's to its nearest target and the azimuth spring is stiffer, so the
  blow is seen across, never along the line.  Two or more far apart (side on they would need more
  than ``SPREAD_DISTANCE``) and no blow coming: the goal turns towards their line, up to
  ``SPREAD_TURN``, with the look point slid along it, favouring the nearer.  ``from the front``/``behind``
  the first target, or from a compass side, when the story says so.  Point,
  distance and azimuth are each smoothed by a critically damped spring, so the
  camera glides and never overshoots.
* ``whole``: a wide shot that frames every character on stage tightly
  (``runtime/render/whole.py``: the exact fit of their feet and heads, with a
  margin, where they are and ``WHOLE_AHEAD`` s later), from the view, of 24
  azimuths by 6 elevations, that draws the median body largest (a higher view
  for a deep crowd; a covered body counts half, and for a few fighters a view
  along a coming blow less), chosen every ``WHOLE_SAMPLE`` s with
  hysteresis (``WHOLE_SWITCH_GAIN``, ``WHOLE_HOLD``) and glided to by the same
  springs as a follow shot; the story's compass side, ``from above`` and
  ``at 8 m`` fix the azimuth, elevation or distance.  A crowd too wide for
  ``WHOLE_MIN_SHARE`` is framed on its busiest group (the most characters, and
  blows, within reach of one spot).
* ``orbit``: circles a floor point at a radius (6 m unless given), one turn
  per 24 seconds.
* Heights: ``from above`` looks down at ``ABOVE_ELEVATION``, ``from below``
  from ``BELOW_HEIGHT`` m up, ``at eye level`` from ``EYE_LEVEL_HEIGHT`` m,
  ``at a height of 3 m`` from there.

Props: the camera never stands inside a prop's box (grown by ``PROP_MARGIN``)
nor where a prop hides every target (eye to hips and to shoulders).  The goal
pose is tested first (for moving props, against their path ahead and against
the props and targets at ``SIGHT_TIMES`` ahead), and when blocked the camera
slides along its orbit (azimuth offsets of 15 degrees, nearest first), comes
closer or rises by ``RAISE_STEP``, keeping that place ``KEEP_SECONDS``; what the springs
then make of it is tested again, and an eye still inside a box, or with every
target hidden, is pulled in along its line of sight to the near side of the
prop (the distance spring then glides back out).  All of it is deterministic.

Directives switch at their start times with a cut (the springs restart on
their target); ``CUT TO`` is written for that.  Without directives the camera
follows everyone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from compiler.compiled import CameraDirective
from runtime.render import whole
from runtime.render.whole import body_points
from runtime.timeline import Timeline

YFOV = np.radians(40.0)
ELEVATION = np.radians(22.0)
ABOVE_ELEVATION = np.radians(70.0)
"""``from above`` / ``a view from above``: steep enough to read the floor pattern of a fight (ours)."""
BELOW_HEIGHT = 0.45
"""``from below``: the eye 45 cm above the floor, looking up at the fighters (ours)."""
EYE_LEVEL_HEIGHT = 1.6
"""``at eye level``: a standing person's eyes (ours)."""
LOOK_HEIGHT = 0.9
ORBIT_PERIOD = 24.0
ORBIT_RADIUS = 6.0
MIN_DISTANCE = 3.2
WHOLE_SAMPLE = 0.5
"""Seconds between the whole shot's choices of view (ours: as often as a crowd's layout changes noticeably)."""
WHOLE_WINDOW = (0.0, 1.0, 2.0, 3.0)
"""Seconds ahead at which the bodies a view is chosen for are taken: the view suits the next ``WHOLE_HOLD`` s,
not only now (ours)."""
WHOLE_HOLD = 3.0
"""A whole shot's view is kept at least this long, unless a prop blocks it (ours: the azimuth spring takes
about 2.7 s to turn; a camera that swings round the crowd more often wanders)."""
WHOLE_SWITCH_GAIN = 1.2
"""Another view is taken only when it makes the median body this many times larger (ours: a fifth larger is a
visibly bigger shot; less and the view hops between near equals as the fighters sway)."""
WHOLE_CUT_TURN = np.radians(30.0)
"""A new view this far round the crowd from the old one is cut to, not swung to (the editor's 30-degree rule;
ours: a swing round a crowd 25 m away ran the eye at 43 m/s), and nearer views glide (ours)."""
WHOLE_CUT_RISE = np.radians(20.0)
"""Likewise a new view this much higher or lower (ours)."""
WHOLE_ALONG = np.radians(30.0)
"""A whole shot's view within this of the line from an attacker to its nearest other fighter, while a blow is
coming, looks along the blow (the follow camera's measure of it, tests/diagnostics/issue10_camera.py)."""
WHOLE_ALONG_ELEVATION = np.radians(50.0)
"""Below this elevation a view along the line hides the blow behind the attacker; from higher it is seen."""
WHOLE_ALONG_SHARE = 0.7
"""Such a view's score is this share of its size (ours: a view along a blow must frame the group 1.4 times
larger to be taken; 0.5 turned the camera round a crowd at every jab)."""
WHOLE_BLOW_MEMBERS = 4
"""Only a whole shot of this many or fewer weighs the blows: in a crowd of fighting pairs some pair always
fights along any view (ours: weighing them, crossing-swords' median fighter 14.5 -> 13.2 %)."""
WHOLE_AHEAD = 1.0
"""The whole shot frames the bodies where they are and this many seconds later: its springs' lag (ours)."""
WHOLE_MIN_SHARE = 0.08
"""A crowd so wide that from no view its median body is drawn 8 % of the picture's height (43 px of 540) with
everyone in frame is framed on its busiest group instead (ours: 10 x 10 walkers 18 m across, drawn 10.1 %
from their best view, score under a tenth with the covered ones at half, and at 0.1 were cut to a group
with walkers at the lens; the old 16 m cap gave ~15 % for the nearest)."""
BUSY_RADIUS = 16.0 / 3
"""Metres round the busiest spot whose characters are its group (ours: a third of the old 16 m cap)."""
WHOLE_IN_FRAME_PAD = 0.15
"""Metres round every framed body's feet and head that the whole shot keeps inside the picture after its
springs, backing off at once when it must (ours: half the goal's ``whole.BODY_PAD``, so only a lagging spring
triggers it)."""
PROP_MARGIN = 0.3
"""The eye keeps this far outside a prop's box: more than the 0.25 m near plane, so no box is cut open (ours)."""
BLOW_LEAD = 0.8
"""Seconds before an attack starts that the camera turns to see it side on (ours: the springs' settling time)."""
PROP_LOOKAHEAD = 2.5
"""Seconds of a moving prop's path the camera keeps clear of ahead of time (ours: the distance spring settles
in ~2 s; a car at 8 m/s is then 20 m away)."""
SIGHT_MARGIN = 0.1
"""A line of sight that passes closer than this to a prop counts as hidden (ours: a body's parts are thicker)."""
CLOSER_COST = 2.0
"""Coming a step closer (to 75 %, 55 %, 40 % of the distance) costs as much as turning 30 degrees round the
orbit: a side-on shot blocked by a wall comes in before it turns far from the side (ours)."""
RAISE_STEP = np.radians(12.0)
"""When no place round the orbit, nor closer, sees past a prop (a car crossing between the camera and the
fighters, its path on both sides of them), the camera rises in steps of 12 degrees, up to ``ABOVE_ELEVATION``,
to look over it (ours)."""
RAISE_COST = 1.5
"""Rising a step costs one and a half 15-degree turns: a wall is walked round, a car is looked over (ours)."""
SIGHT_TIMES = (0.0, 0.5, 1.0, 1.5)
"""Seconds ahead at which the goal must see its targets past moving props (each at its own time): the springs
take about that long to get there (ours)."""
IN_FRAME_PAD = 0.1
"""Metres around every target's hips and shoulders that a wide follow shot of two or more keeps inside the
picture after its springs, by backing off at once when it must (ours: beyond the fit's own 8 % edge, a
hand's breadth, so a target at the edge is still a body in the picture; 0.3 m kept the demo's nearer
fighter under a third of the frame's height in more than a tenth of its frames)."""
SPREAD_DISTANCE = 6.5
"""A follow shot of two or more whose side-on view needs to be farther than this (a fighter under ~40 % of the
frame's height) turns towards the line between them, up to ``SPREAD_TURN``, when that frames them closer: the
nearer fills more of the frame, the farther stays in it (ours: the fighters of the demo, thrown 7 m apart by
the car, were 28 % of the frame tall side on)."""
SPREAD_TURN = np.radians(40.0)
"""At most this far from side on (50 degrees from the line: both still read apart), and never while a blow is
coming (ours)."""
SPREAD_TURN_COST = 0.01
"""Metres of distance one degree of turn from side on must save to be taken (ours: 40 degrees for 0.4 m; at
0.02 the demo's thrown fighters were never framed closer)."""
SPREAD_AHEAD = 1.5
"""A turned shot frames the targets where they are and where they are this many seconds later: the springs'
lag (the azimuth settles in ~2.5 s) would otherwise cut the farther one as it walks away (ours: measured on
the demo, BRUTE out of frame 38.6-40 s without it)."""
SPREAD_STAY_COST = 1.0
"""Metres of distance turning to favour the other fighter (the other side of side on from where the camera is
turned now) must save (ours: without it the demo's camera swung 60-80 degrees from one to the other and back)."""
AZIMUTH_ACCEL = 2.5
"""Radians per second squared the camera's azimuth may gain or lose speed at (ours: at 5.5 m, 14 m/s2; before
the props' lookahead the largest in the demo was 12 m/s2, and a goal that jumped to the other side of the pair
kicked the spring at 38 m/s2)."""
KEEP_SECONDS = 1.0
"""A place taken to keep clear of a prop is kept until the place asked for has been clear this long (ours:
at 31.7-32.4 s of the demo the car's path hid the side-on place every other frame, and the goal flipped
from side to side, a jolt of 30-38 m/s2)."""
LINE_WINDOW = 0.4
"""Half-width, seconds, of the centred window smoothing the line between the fighters (ours: a body's sway)."""

SHOTS = {
    # look height, lowest and highest framed point above the floor, padding (m), nearest distance (m)
    "wide": (LOOK_HEIGHT, 0.0, 1.9, 0.8, MIN_DISTANCE),
    "medium": (1.25, 0.8, 1.9, 0.35, 1.6),
    "close-up": (1.5, 1.15, 1.85, 0.2, 0.9),
}
"""What a shot frames: ``wide`` the whole body (the follow camera's usual), ``medium`` from the waist up,
``close-up`` head and shoulders (ours, after the usual screenplay sizes)."""
SHOT_ELEVATION = {"wide": ELEVATION, "medium": np.radians(10.0), "close-up": np.radians(5.0)}

COMPASS = {"south": 0.0, "east": np.pi / 2, "north": np.pi, "west": -np.pi / 2}
"""Azimuth of the camera's side of the target (0: world +Z, the floor's south)."""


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
AZIMUTH_SPRING = Spring(1.5)
BLOW_AZIMUTH_SPRING = Spring(3.0)
"""Stiffer while a blow is coming, so the side-on view is reached before it lands."""
ELEVATION_SPRING = Spring(3.0)
WHOLE_POINT_SPRING = Spring(2.0)
"""The whole shot's look point: calmer than a follow shot's, the tight fit moving with every fighter's sway
(ours: settles in ~2 s)."""
SPREAD_SPRING = Spring(1.5)
"""How a turned shot's slide and turn glide in and out (ours: as slow as the azimuth's own spring)."""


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


def orbit_offset(azimuth: float, elevation: float) -> np.ndarray:
    return np.array([np.sin(azimuth) * np.cos(elevation), np.sin(elevation), np.cos(azimuth) * np.cos(elevation)])


def orbit_pose(target: np.ndarray, distance: float, azimuth: float, elevation: float) -> np.ndarray:
    return look_at(target + distance * orbit_offset(azimuth, elevation), target)


def fit_distance(points: np.ndarray, centre: np.ndarray, azimuth: float, elevation: float, aspect: float,
                 pad: float = 0.5, nearest: float = MIN_DISTANCE) -> float:
    """Distance from ``centre`` at which every point (padded by ``pad`` metres) is inside the view."""
    pose = orbit_pose(centre, 1.0, azimuth, elevation)
    rel = np.asarray(points, float) - centre
    x = np.abs(rel @ pose[:3, 0]) + pad
    y = np.abs(rel @ pose[:3, 1]) + pad
    z = rel @ pose[:3, 2]  # towards the camera
    ty = np.tan(YFOV / 2) * 0.92
    tx = ty * aspect
    need = np.maximum(z + x / tx, z + y / ty) if len(rel) else np.zeros(1)
    return max(nearest, float(need.max()))


def _wrap(a: np.ndarray | float) -> np.ndarray | float:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _floor_heading_azimuth(heading: float) -> float:
    """The azimuth of the camera standing in floor direction ``heading`` (radians, CCW from +x) of a point."""
    return float(np.arctan2(np.cos(heading), -np.sin(heading)))


# ---- props ---------------------------------------------------------------------


@dataclass(frozen=True)
class Boxes:
    """The props' boxes at one frame, in world coordinates: centres (n, 3), unit axes u, v (n, 3) along
    the length and width, half sizes (n, 3) along u, up, v."""

    centres: np.ndarray
    u: np.ndarray
    v: np.ndarray
    half: np.ndarray

    def local(self, p: np.ndarray) -> np.ndarray:
        """(n, ..., 3) coordinates of points ``p`` (..., 3) in each box's frame (u, up, v)."""
        rel = np.asarray(p, float)[None] - self.centres.reshape((-1,) + (1,) * (np.ndim(p) - 1) + (3,))
        u = self.u.reshape(rel.shape[:1] + (1,) * (rel.ndim - 2) + (3,))
        v = self.v.reshape(u.shape)
        return np.stack([(rel * u).sum(-1), rel[..., 1], (rel * v).sum(-1)], -1)

    def inside(self, p: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """(n,) whether point ``p`` (3,) is inside each box."""
        if not len(self.centres):
            return np.zeros(0, bool)
        return np.all(np.abs(self.local(p)) <= self.half + margin, axis=-1)

    def without(self, mask: np.ndarray) -> "Boxes":
        keep = ~np.asarray(mask, bool)
        return Boxes(self.centres[keep], self.u[keep], self.v[keep], self.half[keep])

    def contains(self, p: np.ndarray, margin: float = 0.0) -> bool:
        if not len(self.centres):
            return False
        loc = self.local(p)
        return bool(np.any(np.all(np.abs(loc) <= self.half + margin, axis=-1)))

    def entry(self, a: np.ndarray, b: np.ndarray, margin: float = 0.0) -> float:
        """The first fraction t in [0, 1] of the segment a -> b inside any box (grown by ``margin``); 2 for none."""
        if not len(self.centres):
            return 2.0
        la, lb = self.local(a), self.local(b)
        d = lb - la
        half = self.half + margin
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (-half - la) / d
            t2 = (half - la) / d
        lo = np.where(d == 0, np.where(np.abs(la) <= half, -np.inf, np.inf), np.minimum(t1, t2))
        hi = np.where(d == 0, np.where(np.abs(la) <= half, np.inf, -np.inf), np.maximum(t1, t2))
        t_in = np.maximum(lo.max(-1), 0.0)
        t_out = np.minimum(hi.min(-1), 1.0)
        hit = t_in <= t_out
        return float(t_in[hit].min()) if hit.any() else 2.0


def prop_boxes(timeline: Timeline, f: int, moving: bool = True) -> Boxes:
    cs, us, vs, hs = [], [], [], []
    for p in timeline.props:
        if not len(p.centres):
            continue
        k = min(f, len(p.centres) - 1)
        if not moving and np.any(np.abs(p.centres - p.centres[0]) > 1e-6):
            continue
        c = p.centres[k].astype(float)
        h = np.radians(float(p.headings[min(f, len(p.headings) - 1)])) if len(p.headings) else 0.0
        cs.append([c[0], p.size[2] / 2, -c[1]])
        us.append([np.cos(h), 0.0, -np.sin(h)])
        vs.append([-np.sin(h), 0.0, -np.cos(h)])
        hs.append([p.size[0] / 2, p.size[2] / 2, p.size[1] / 2])
    z = np.zeros((0, 3))
    return Boxes(np.array(cs) if cs else z, np.array(us) if us else z, np.array(vs) if vs else z,
                 np.array(hs) if hs else z)


def sight_clear(eye: np.ndarray, boxes: Boxes, targets: np.ndarray) -> bool:
    """The eye is outside every box (grown by ``PROP_MARGIN``) and sees at least one target point."""
    if not len(boxes.centres):
        return True
    if boxes.contains(eye, PROP_MARGIN):
        return False
    return bool(not len(targets) or any(boxes.entry(eye, q, SIGHT_MARGIN) > 1.0 for q in targets))


@dataclass(frozen=True)
class Obstacles:
    """What a goal pose must keep clear of: ``path``, the boxes the eye must stay out of (a moving prop's
    whole path ahead), and ``views``, the props' boxes at a few times ahead with the target points then:
    at each, some target point must be seen past every box that does not hold it (a target inside a prop,
    struck by a car, cannot be seen better from anywhere)."""

    path: Boxes
    views: tuple[tuple[Boxes, np.ndarray], ...]

    @staticmethod
    def still(boxes: Boxes, targets: np.ndarray) -> "Obstacles":
        return Obstacles(boxes, ((boxes, targets),))

    def clear(self, eye: np.ndarray) -> bool:
        if self.path.contains(eye, PROP_MARGIN):
            return False
        for boxes, targets in self.views:
            if not len(boxes.centres) or not len(targets):
                continue
            if not any(boxes.without(boxes.inside(q)).entry(eye, q, SIGHT_MARGIN) > 1.0 for q in targets):
                return False
        return True


def clear_pose(point: np.ndarray, dist: float, az: float, elev: float, obstacles: Obstacles,
               opposite_first: bool = False, keep: tuple[float, float, int] | None = None, stay: bool = False
               ) -> tuple[float, float, float, tuple[float, float, int]]:
    """The nearest (distance, azimuth, elevation) to the one asked for whose eye is clear of the props:
    azimuth offsets of 15 degrees (nearest first; the opposite side first when both sides of a line are as
    good), closer, and higher in steps of ``RAISE_STEP``, ranked by ``CLOSER_COST`` and ``RAISE_COST``;
    ``keep`` (the last frame's choice: distance scale, azimuth offset, steps up) while it stays clear, so the
    goal does not hop between equally good places; with ``stay``, ``keep`` even when the pose asked for is
    clear again (the asked-for pose has not been clear for ``KEEP_SECONDS`` yet: a prop that hides the
    targets every other frame must not flip the goal).  Returns the distance, azimuth, elevation and the choice."""
    none = (1.0, 0.0, 0)
    if not len(obstacles.path.centres):
        return dist, az, elev, none
    raises = [elev + k * RAISE_STEP for k in range(1, 8) if elev + k * RAISE_STEP < ABOVE_ELEVATION]
    levels = [elev, *raises, max(elev, ABOVE_ELEVATION)]

    def pose(scale: float, o: float, k: int) -> tuple[float, float, float]:
        return max(0.8, dist * scale), float(az + o), float(levels[min(k, len(levels) - 1)])

    if stay and keep is not None:
        d, a, e = pose(*keep)
        if obstacles.clear(point + d * orbit_offset(a, e)):
            return d, a, e, keep
    if obstacles.clear(point + dist * orbit_offset(az, elev)):
        return dist, az, elev, none
    if keep is not None:
        d, a, e = pose(*keep)
        if obstacles.clear(point + d * orbit_offset(a, e)):
            return d, a, e, keep
    steps = [k * np.radians(15.0) for k in range(1, 13)]
    offsets = [o for k in steps for o in (k, -k)]

    def turn(o: float) -> float:  # in steps of 15 degrees; from a line, its other side is as good
        a = abs(float(_wrap(o)))
        return min(a, abs(np.pi - a) + 1e-3) / np.radians(15.0) if opposite_first else a / np.radians(15.0)

    candidates = [(turn(o) + CLOSER_COST * i + RAISE_COST * k, n, scale, o, k)
                  for k in range(len(levels))
                  for i, scale in enumerate((1.0, 0.75, 0.55, 0.4))
                  for n, o in enumerate(([0.0] if i or k else []) + offsets)]
    for _, _, scale, o, k in sorted(candidates):
        d, a, e = pose(scale, o, k)
        if obstacles.clear(point + d * orbit_offset(a, e)):
            return d, a, e, (scale, o, k)
    return dist, az, elev, none


def sight_points(roots: np.ndarray, heads: np.ndarray) -> np.ndarray:
    """The points a camera must see of bodies: hips and shoulders (three quarters of the way to the head); a
    head alone over a car's roof is not a shot of the fighter, and the shoulders over it are (the chest, half
    way, made the camera swing round a car that hid only the legs)."""
    return np.concatenate([roots, roots + 0.75 * (heads - roots)])


def rise_over(point: np.ndarray, dist: float, az: float, elev: float, boxes: Boxes) -> float:
    """The elevation at which the eye is above every prop it would be inside (the last resort: the
    targets themselves are inside a prop, so no line of sight is clear at their height)."""
    eye = point + dist * orbit_offset(az, elev)
    if not boxes.contains(eye, PROP_MARGIN):
        return elev
    top = float((boxes.centres[:, 1] + boxes.half[:, 1]).max()) + PROP_MARGIN + 0.05
    return max(elev, float(np.arcsin(np.clip((top - point[1]) / max(dist, 1e-6), -0.95, 0.95))))


def _union(boxes: list[Boxes]) -> Boxes:
    return Boxes(*(np.concatenate([getattr(b, k) for b in boxes]) for k in ("centres", "u", "v", "half")))


def pull_in(point: np.ndarray, dist: float, az: float, elev: float, boxes: Boxes) -> float:
    """The distance along the line of sight from ``point`` at which the eye is just short of the first prop."""
    eye = point + dist * orbit_offset(az, elev)
    t = boxes.entry(point, eye, PROP_MARGIN)
    if t > 1.0 or boxes.contains(point, PROP_MARGIN):  # clear, or the look point itself is inside: no help
        return dist
    return max(0.3, dist * t - 0.05)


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
        self.frames = frames
        roots, vis, heads, heading = [], [], [], []
        for c in timeline.characters:
            if c.joints.size:
                r = c.joints[:, 0].astype(float)
            elif c.capsules.size:
                r = c.capsules.reshape(len(c.capsules), -1, 3).mean(1).astype(float)
            else:
                r = np.zeros((frames, 3))
            r = _fit_length(r, frames)
            roots.append(r)
            if c.capsules.size and "head" in c.part_names:
                hd = _fit_length(c.capsules[:, c.part_names.index("head")].mean(1).astype(float), frames)
            else:
                hd = r + np.array([0.0, 0.8, 0.0])
            heads.append(hd)
            heading.append(_headings(c, r, frames))
            v = c.visible if len(c.visible) else np.ones(frames, bool)
            vis.append(_fit_length(v.astype(bool), frames))
        self.roots = np.stack(roots, 0) if roots else np.zeros((0, frames, 3))
        self.heads = np.stack(heads, 0) if heads else np.zeros((0, frames, 3))
        self.headings = np.stack(heading, 0) if heading else np.zeros((0, frames))
        self.visible = np.stack(vis, 0) if vis else np.zeros((0, frames), bool)
        self.attacks = self._attack_windows()
        self._lines: dict[tuple[str, ...], tuple[np.ndarray, np.ndarray]] = {}
        self._spread_state: tuple[np.ndarray, np.ndarray] = (np.zeros(2), np.zeros(2))  # (slide, turn), velocity
        self._spread_frame: int | None = None
        self._spread_span = np.zeros(3)
        self.cut_frames: set[int] = set()
        """Frames where the camera cuts inside a directive (a whole shot taking a new view), filled by ``poses``."""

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
        plan: tuple[int, int, list[tuple[float, float, tuple[int, ...], bool]]] = (0, 1, [])
        view = 0  # the whole shot's choice in force
        orbit_centre: tuple[float, float] = (0.0, 0.0)
        keep: tuple[float, float, int] | None = None
        free = 0  # frames the follow goal asked for has been clear of the props in a row
        prev_t = 0.0
        for n, f in enumerate(frames):
            t = f / fps
            k, d = self.directive_at(t)
            cut = k != current
            current = k
            if d.mode == "whole" and not cut and plan[2]:
                j = min(len(plan[2]) - 1, max(0, (min(int(f), self.frames - 1) - plan[0]) // plan[1]))
                if j != view and plan[2][j][3]:  # the whole shot takes a new view: a cut, as an editor makes it
                    cut = True
                    self.cut_frames.add(int(f))
                view = j
            elif cut:
                view = 0
            ff = min(int(f), self.frames - 1)
            boxes = prop_boxes(self.tl, ff)
            if d.mode == "orbit":
                if cut:
                    orbit_centre = d.center or self._centre(f)
                target = np.array([orbit_centre[0], LOOK_HEIGHT, -orbit_centre[1]])
                az = 2 * np.pi * (t - d.start) / ORBIT_PERIOD
                dist = d.distance or ORBIT_RADIUS
                dist = pull_in(target, dist, az, ELEVATION, boxes)
                out[n] = orbit_pose(target, dist, az, rise_over(target, dist, az, ELEVATION, boxes))
            else:
                keep_in = None  # body points the picture must hold whatever the springs lag
                if d.mode == "whole":
                    if cut:
                        plan = self._whole_plan(d, k)
                    point, dist, az, elev, targets, keep_in = self._whole_target(d, ff, plan)
                    omega, point_spring, pad = AZIMUTH_SPRING.omega, WHOLE_POINT_SPRING, WHOLE_IN_FRAME_PAD
                    members = sorted({i for v in plan[2] for i in v[2]})
                else:
                    point, dist, az, elev, omega, targets = self._follow_target(d, ff, state.get("az"))
                    if (d.shot or "wide") == "wide" and len(self._indices(d.targets)) >= 2 and len(targets):
                        keep_in = targets
                    point_spring, pad, members = POINT_SPRING, IN_FRAME_PAD, self._indices(d.targets)
                obstacles = self._obstacles_of(members, ff)
                free = 0 if cut or not obstacles.clear(point + dist * orbit_offset(az, elev)) else free + 1
                dist, az, elev, choice = clear_pose(point, dist, az, elev, obstacles,
                                                    opposite_first=d.mode == "follow" and d.viewpoint in (None, "side"),
                                                    keep=None if cut else keep, stay=free < KEEP_SECONDS * fps)
                keep = choice if choice != (1.0, 0.0, 0) else None
                if cut:
                    state = {"p": point, "vp": np.zeros(3), "d": np.array(dist), "vd": np.zeros(()),
                             "az": np.array(az), "vaz": np.zeros(()), "e": np.array(elev), "ve": np.zeros(())}
                else:
                    dt = t - prev_t
                    state["p"], state["vp"] = point_spring.step(state["p"], state["vp"], point, dt)
                    state["d"], state["vd"] = DISTANCE_SPRING.step(state["d"], state["vd"], np.array(dist), dt)
                    goal = state["az"] + _wrap(az - state["az"])
                    az1, vaz1 = Spring(omega).step(state["az"], state["vaz"], goal, dt)
                    limit = AZIMUTH_ACCEL * dt
                    if abs(float(vaz1 - state["vaz"])) <= limit:
                        state["az"], state["vaz"] = az1, vaz1
                    else:  # a goal gone round to the pair's other side (a prop coming): the swing starts gently
                        v = state["vaz"] + np.sign(vaz1 - state["vaz"]) * limit
                        state["az"], state["vaz"] = state["az"] + 0.5 * (state["vaz"] + v) * dt, v
                    state["e"], state["ve"] = ELEVATION_SPRING.step(state["e"], state["ve"], np.array(elev), dt)
                p, dd, a, e = state["p"], float(state["d"]), float(state["az"]), float(state["e"])
                if keep_in is not None and len(keep_in):
                    # whatever the springs lag behind (two walking apart after a throw, a crowd's view
                    # turning), every target stays in the picture: the distance gives way first (ours: the
                    # demo had a fighter's hips out of frame at 38.0-38.1 s)
                    need = fit_distance(keep_in, p, a, e, self.aspect, pad=pad, nearest=0.0)
                    if need > dd:
                        state["d"], state["vd"] = np.array(need), np.zeros(())
                        dd = need
                eye = p + dd * orbit_offset(a, e)
                # (a target inside a prop, run over by a car, cannot be framed better by diving in: then the
                # camera only keeps out of the box)
                seeable = not any(boxes.contains(q) for q in targets)
                if not sight_clear(eye, boxes, targets) and (seeable or boxes.contains(eye, PROP_MARGIN)):
                    near = pull_in(p, dd, a, e, boxes) if seeable else dd
                    while seeable and near > 0.8 and not sight_clear(p + near * orbit_offset(a, e), boxes, targets):
                        near *= 0.85  # the centre is seen, but a target's line of sight still grazes a prop
                    if near < dd:
                        state["d"], state["vd"] = np.array(near), np.zeros(())
                        dd = near
                    up = rise_over(p, dd, a, e, boxes)
                    if up > e:
                        state["e"], state["ve"] = np.array(up), np.zeros(())
                        e = up
                out[n] = orbit_pose(p, dd, a, e)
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

    def _ahead_boxes(self, f: int) -> Boxes:
        """The props' boxes from frame ``f`` to ``PROP_LOOKAHEAD`` s later (a moving prop's path), so the
        springs have time to take the camera out of a prop's way before it comes."""
        step = max(1, int(round(0.25 * self.tl.fps)))
        moving = any(len(p.centres) and np.any(np.abs(p.centres - p.centres[0]) > 1e-6) for p in self.tl.props)
        if not moving:
            return prop_boxes(self.tl, f)
        frames = range(f, min(self.frames, f + int(PROP_LOOKAHEAD * self.tl.fps) + 1), step)
        return _union([prop_boxes(self.tl, k) for k in frames])

    def _obstacles_of(self, idx: list[int], f: int) -> Obstacles:
        """What the goal at frame ``f`` keeps clear of: the props' path over ``PROP_LOOKAHEAD`` s, and the
        targets' (``idx``) sight points past the props at ``SIGHT_TIMES`` ahead (now only, when no prop moves)."""
        path = self._ahead_boxes(f)
        moving = any(len(p.centres) and np.any(np.abs(p.centres - p.centres[0]) > 1e-6) for p in self.tl.props)
        views = []
        for dt in SIGHT_TIMES if moving else (0.0,):
            k = min(self.frames - 1, f + int(round(dt * self.tl.fps)))
            on = [i for i in idx if self.visible[i, k]] or idx
            views.append((prop_boxes(self.tl, k), sight_points(self.roots[on, k], self.heads[on, k])))
        return Obstacles(path, tuple(views))

    def _attack_windows(self) -> np.ndarray:
        """(characters, frames) bool: an attack of the character starts within ``BLOW_LEAD`` s or is under way."""
        out = np.zeros((len(self.names), self.frames), bool)
        fps = self.tl.fps
        for i, c in enumerate(self.tl.characters):
            for a in c.actions:
                if a.category == "attack":
                    f0 = max(0, int(np.floor((a.start - BLOW_LEAD) * fps)))
                    f1 = min(self.frames, int(np.ceil(a.end * fps)) + 1)
                    out[i, f0:f1] = True
        for e in self.tl.events:
            if e.kind in ("hit", "blocked") and e.who in self.names:
                i = self.names.index(e.who)
                f = int(round(e.time * fps))
                out[i, max(0, f - int(BLOW_LEAD * fps)):min(self.frames, f + 2)] = True
        return out

    def _line_angles(self, idx: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """Per frame, the floor angle (world x-z, radians, mod pi) of the line the camera should see side on,
        smoothed over ``LINE_WINDOW``; and whether a blow is coming between the targets."""
        key = tuple(self.names[i] for i in idx)
        if key in self._lines:
            return self._lines[key]
        F = self.frames
        vec = np.zeros((F, 2))
        blow = np.zeros(F, bool)
        for f in range(F):
            on = [i for i in idx if self.visible[i, f]] or idx
            pts = self.roots[on, f][:, [0, 2]]
            if len(on) < 2:
                h = self.headings[on[0], f] if on else 0.0
                line = np.array([np.cos(h), -np.sin(h)])
                w = 0.3
            else:
                attackers = [i for i in on if self.attacks[i, f]]
                if attackers:
                    a = attackers[0]
                    pa = self.roots[a, f][[0, 2]]
                    others = [i for i in on if i != a]
                    b = min(others, key=lambda i: float(np.linalg.norm(self.roots[i, f][[0, 2]] - pa)))
                    line = self.roots[b, f][[0, 2]] - pa
                    blow[f] = True
                elif len(on) == 2:
                    line = pts[1] - pts[0]
                else:
                    flat = pts - pts.mean(0)
                    _, sv, vt = np.linalg.svd(flat, full_matrices=False)
                    line = vt[0] * max(sv[0] - (sv[1] if len(sv) > 1 else 0.0), 1e-3)
                n = float(np.linalg.norm(line))
                if n < 0.05:  # on top of each other: the first one's facing
                    h = self.headings[on[0], f]
                    line, n = np.array([np.cos(h), -np.sin(h)]), 1.0
                line = line / n
                w = 1.0
            ang = np.arctan2(line[1], line[0])
            vec[f] = w * np.array([np.cos(2 * ang), np.sin(2 * ang)])  # axial: a line, not a direction
        half = max(1, int(round(LINE_WINDOW * self.tl.fps)))
        kernel = np.ones(2 * half + 1)
        padded = np.concatenate([np.repeat(vec[:1], half, 0), vec, np.repeat(vec[-1:], half, 0)])
        sm = np.stack([np.convolve(padded[:, j], kernel, mode="valid") for j in range(2)], 1)
        angles = 0.5 * np.arctan2(sm[:, 1], sm[:, 0])
        self._lines[key] = (angles, blow)
        return angles, blow

    def _follow_target(self, d: CameraDirective, f: int, current_az: np.ndarray | None
                       ) -> tuple[np.ndarray, float, float, float, float, np.ndarray]:
        """The goal: look point, distance, azimuth, elevation, the azimuth spring's omega and the target points."""
        idx = self._indices(d.targets)
        on = [i for i in idx if self.visible[i, f]] or idx
        if not on:
            return np.array([0.0, LOOK_HEIGHT, 0.0]), MIN_DISTANCE * 2, 0.0, ELEVATION, AZIMUTH_SPRING.omega, np.zeros((0, 3))
        shot = d.shot or "wide"
        look, low, high, pad, nearest = SHOTS[shot]
        pts = self.roots[on, f].copy()
        pts[:, 1] = look
        # the look point leads by the point spring's lag (2 / omega for a steady walk), so a moving target
        # stays in the middle of a close shot instead of trailing towards its edge
        ahead = min(self.frames - 1, f + int(round(2.0 / POINT_SPRING.omega * self.tl.fps)))
        centre = self.roots[on, ahead].mean(0)
        centre[1] = look
        targets = sight_points(self.roots[on, f], self.heads[on, f])
        az = float(current_az) if current_az is not None else 0.0
        omega = AZIMUTH_SPRING.omega
        vp = d.viewpoint
        spread = False  # may turn from side on towards the line, to frame a pair far apart closer
        if vp in COMPASS:
            az = COMPASS[vp]
        elif vp in ("front", "behind"):
            h = float(self.headings[on[0], f])
            az = _floor_heading_azimuth(h if vp == "front" else h + np.pi)
        elif vp == "side" or len(on) >= 2:
            angles, blow = self._line_angles(idx)
            lead_omega = BLOW_AZIMUTH_SPRING.omega if blow[f] else AZIMUTH_SPRING.omega
            omega = lead_omega
            ahead = min(self.frames - 1, f + int(round(2.0 / lead_omega * self.tl.fps)))  # the spring's lag
            ang = angles[ahead] if not (blow[f] and not blow[ahead]) else angles[f]
            if len(on) < 2:  # a profile: the line is the target's facing
                ang = float(angles[ahead])
            axis = np.array([np.cos(ang), np.sin(ang)])  # world (x, z)
            side = np.array([-axis[1], axis[0]])
            cand = float(np.arctan2(side[0], side[1]))
            options = np.array([cand, cand + np.pi])
            ref = az if current_az is not None else 0.0
            az = float(options[np.argmin(np.abs(_wrap(options - ref)))])
            spread = vp is None and len(on) >= 2 and not blow[f]
        elev = SHOT_ELEVATION[shot]
        if d.elevation == "above":
            elev = ABOVE_ELEVATION
        if d.distance:
            dist = float(d.distance)
        else:
            body = body_points(pts, low, high)
            dist = fit_distance(body, centre, az, elev, self.aspect, pad=pad, nearest=nearest)
            goal, span = (0.0, 0.0), np.zeros(3)
            if spread and dist > SPREAD_DISTANCE:
                later = self.roots[on, min(self.frames - 1, f + int(round(SPREAD_AHEAD * self.tl.fps)))].copy()
                later[:, 1] = look
                body = np.concatenate([body, body_points(later, low, high)])  # where they walk to, too
                slide, turn, span = self._spread(body, pts, centre, dist, az, elev, pad, nearest)
                goal = (slide, turn)
            # the slide and turn glide (a spring of their own, restarted at a cut), so taking or leaving
            # a turned shot, or its 10-degree steps, never kicks the camera's springs
            (sx, sv), last = self._spread_state, self._spread_frame
            if current_az is None or last is None or f <= last:
                sx, sv = np.array(goal), np.zeros(2)
            else:
                sx, sv = SPREAD_SPRING.step(sx, sv, np.array(goal), (f - last) / self.tl.fps)
            self._spread_state, self._spread_frame = (sx, sv), f
            if abs(sx[0]) > 1e-4 or abs(sx[1]) > 1e-4:
                if not span.any():
                    span = self._spread_span
                centre, az = centre + float(sx[0]) * span, az + float(sx[1])
                dist = fit_distance(body, centre, az, elev, self.aspect, pad=pad, nearest=nearest)
            self._spread_span = span if span.any() else self._spread_span
        height = {"below": BELOW_HEIGHT, "eye level": EYE_LEVEL_HEIGHT}.get(d.elevation or "", d.height)
        if height is not None:
            elev = float(np.arcsin(np.clip((height - look) / max(dist, 1e-6), -0.95, 0.95)))
        return centre, dist, az, elev, omega, targets

    def _spread(self, body: np.ndarray, pts: np.ndarray, centre: np.ndarray, dist: float, az: float, elev: float,
                pad: float, nearest: float) -> tuple[float, float, np.ndarray]:
        """Targets far apart: the side-on goal turned towards their line by up to ``SPREAD_TURN`` (10-degree
        steps, either way) with the look point slid along the line, whichever frames them from nearest (a turn
        costs ``SPREAD_TURN_COST`` m a degree, and favouring the other fighter than now ``SPREAD_STAY_COST``, so
        it does not swing from one to the other on a small gain).  Returns the slide (a share of the span),
        the turn (radians) and the span (first to last target along the line)."""
        side = orbit_offset(az, 0.0)[[0, 2]]
        axis = np.array([side[1], -side[0]])  # floor (x, z) along the targets' line
        along = pts[:, [0, 2]] @ axis
        first, last = pts[int(np.argmin(along))], pts[int(np.argmax(along))]
        span = (last - first) * np.array([1.0, 0.0, 1.0])
        now = float(self._spread_state[1][0])  # the turn the camera has now: the fighter it favours
        best, cost = (0.0, 0.0), dist
        for deg in range(10, int(round(np.degrees(SPREAD_TURN))) + 1, 10):
            for sign in (1.0, -1.0):
                turn = sign * np.radians(deg)
                for slide in (-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3):
                    fd = fit_distance(body, centre + slide * span, az + turn, elev, self.aspect, pad=pad,
                                      nearest=nearest)
                    total = fd + SPREAD_TURN_COST * deg + (SPREAD_STAY_COST if abs(now) > np.radians(5.0)
                                                            and sign * now < 0 else 0.0)
                    if total < cost:
                        cost, best = total, (slide, turn)
        return best[0], best[1], span

    def _whole_plan(self, d: CameraDirective, k: int) -> tuple[int, int, list[tuple[float, float, tuple[int, ...], bool]]]:
        """The whole shot's views over the directive's span, chosen every ``WHOLE_SAMPLE`` s: the view (of
        ``whole.AZIMUTHS`` x ``whole.ELEVATIONS``, or the story's compass side and ``from above``) whose tight
        fit of the bodies now and ``WHOLE_WINDOW`` s ahead makes the median body largest, with its eye clear of
        the props; kept until another is ``WHOLE_SWITCH_GAIN`` times larger and ``WHOLE_HOLD`` s have passed
        (or it is blocked).  A crowd too wide for ``WHOLE_MIN_SHARE`` from any view is framed on its busiest
        group.  Returns the first frame, the frames between choices and per choice (azimuth, elevation,
        the characters framed, and whether the camera cuts to it: ``WHOLE_CUT_TURN`` or ``WHOLE_CUT_RISE``
        from the last)."""
        fps = self.tl.fps
        end = self.directives[k + 1].start if k + 1 < len(self.directives) else self.tl.length
        f0 = min(int(np.floor(d.start * fps)), self.frames - 1)
        f1 = min(self.frames, max(f0 + 1, int(np.ceil(end * fps))))
        az = np.array([COMPASS[d.viewpoint]]) if d.viewpoint in COMPASS else whole.AZIMUTHS
        el = np.array([ABOVE_ELEVATION]) if d.elevation == "above" else whole.ELEVATIONS
        azs, els = (g.ravel() for g in np.meshgrid(az, el))
        step = max(1, int(round(WHOLE_SAMPLE * fps)))
        everyone = list(range(len(self.names)))
        busy: list[int] | None = None
        plan: list[tuple[float, float, tuple[int, ...]]] = []
        cur, since, cut = -1, f0, False
        tan_half = float(np.tan(YFOV / 2))
        for f in range(f0, f1, step):
            on = [i for i in everyone if self.visible[i, f]] or everyone
            window = sorted({min(f1 - 1, f + int(round(s * fps))) for s in WHOLE_WINDOW})
            members = on
            for attempt in range(2):
                hips = np.stack([self.roots[members, w] for w in window])
                scores, eyes, _ = whole.group_scores(body_points(hips.reshape(-1, 3)), hips, azs, els, tan_half,
                                                     self.aspect)
                if attempt or scores.max() >= WHOLE_MIN_SHARE or len(members) <= 2:
                    break
                busy = busy if busy is not None else self._busiest(slice(f0, f1))
                members = [i for i in on if i in busy] or busy
            if len(members) <= WHOLE_BLOW_MEMBERS:
                scores = scores * np.min([self._blow_factor(members, w, azs, els) for w in window], axis=0)
            obstacles = self._obstacles_of(members, f)
            order = np.argsort(-scores, kind="stable")
            best = next((int(c) for c in order if obstacles.clear(eyes[c])), int(order[0]))
            blocked = cur < 0 or not obstacles.clear(eyes[cur])
            if blocked or (scores[best] > WHOLE_SWITCH_GAIN * scores[cur] and f - since >= WHOLE_HOLD * fps):
                if best != cur:
                    far = cur >= 0 and (abs(float(_wrap(azs[best] - azs[cur]))) >= WHOLE_CUT_TURN
                                        or abs(float(els[best] - els[cur])) >= WHOLE_CUT_RISE)
                    cur, since, cut = best, f, far
            if plan and tuple(members) != plan[-1][2]:
                cut = True  # framing another group is another shot
            plan.append((float(azs[cur]), float(els[cur]), tuple(members), cut))
            cut = False
        return f0, step, plan

    def _blow_factor(self, members: list[int], f: int, azs: np.ndarray, els: np.ndarray) -> np.ndarray:
        """(C,) ``WHOLE_ALONG_SHARE`` for the views that look within ``WHOLE_ALONG`` of the line from an
        attacker among ``members`` (a blow coming or under way at frame ``f``) to its nearest other member,
        below ``WHOLE_ALONG_ELEVATION``; 1 elsewhere: a whole shot, too, sees a blow across, not along."""
        out = np.ones(len(azs))
        look = np.stack([-np.sin(azs), -np.cos(azs)], 1)  # the views' floor (x, z) direction
        for a in (i for i in members if self.attacks[i, f]):
            others = [i for i in members if i != a]
            if not others:
                continue
            pa = self.roots[a, f][[0, 2]]
            b = min(others, key=lambda i: float(np.linalg.norm(self.roots[i, f][[0, 2]] - pa)))
            line = self.roots[b, f][[0, 2]] - pa
            n = float(np.linalg.norm(line))
            if n < 1e-3:
                continue
            along = np.abs(look @ (line / n)) > np.cos(WHOLE_ALONG)
            out = np.where(along & (els < WHOLE_ALONG_ELEVATION), WHOLE_ALONG_SHARE, out)
        return out

    def _whole_target(self, d: CameraDirective, f: int, plan: tuple[int, int, list[tuple[float, float, tuple[int, ...], bool]]]
                      ) -> tuple[np.ndarray, float, float, float, np.ndarray, np.ndarray]:
        """The whole shot's goal at frame ``f``: the tight fit, in the view chosen for now, of the framed
        characters where they are and ``WHOLE_AHEAD`` s later (the springs' lag), looking at the depth of their
        hips.  Returns the look point, distance, azimuth, elevation, the sight points and the body points the
        picture must keep."""
        f0, step, views = plan
        az, el, members, _ = views[min(len(views) - 1, max(0, (f - f0) // step))]
        on = [i for i in members if self.visible[i, f]] or list(members)
        ahead = min(self.frames - 1, f + int(round(WHOLE_AHEAD * self.tl.fps)))
        now = self.roots[on, f]
        eyes, fwd = whole.tight_eyes(body_points(np.concatenate([now, self.roots[on, ahead]])),
                                     np.array([az]), np.array([el]), float(np.tan(YFOV / 2)), self.aspect)
        eye, fwd = eyes[0], fwd[0]
        depth = max(1.0, float(((now - eye) @ fwd).mean()))
        point = eye + depth * fwd
        dist = float(d.distance) if d.distance else depth
        return point, dist, az, el, sight_points(now, self.heads[on, f]), body_points(now)

    def _busiest(self, sl: slice) -> list[int]:
        """The characters of the busiest group of a span: sampled every half second, the spot with the most
        characters (and blows, twice) within ``BUSY_RADIUS``, and who comes within it."""
        fps = self.tl.fps
        step = max(1, int(round(0.5 * fps)))
        samples = range(sl.start, min(sl.stop, self.frames), step)
        pts = [(i, self.roots[i, f]) for f in samples for i in range(len(self.names)) if self.visible[i, f]]
        if not pts:
            return list(range(len(self.names)))
        who = np.array([i for i, _ in pts])
        P = np.array([p for _, p in pts])
        weight = np.ones(len(P))
        for e in self.tl.events:
            if e.kind == "hit" and e.who in self.names and sl.start <= e.time * fps < sl.stop:
                i = self.names.index(e.who)
                P = np.concatenate([P, self.roots[i, min(int(e.time * fps), self.frames - 1)][None]])
                who = np.concatenate([who, [i]])
                weight = np.concatenate([weight, [2.0]])
        flat = P[:, [0, 2]]
        d2 = ((flat[:, None] - flat[None]) ** 2).sum(-1)
        score = ((d2 <= BUSY_RADIUS ** 2) * weight[None]).sum(1)
        best = int(np.argmax(score))  # the first of the best: deterministic
        return sorted({int(i) for i in who[d2[best] <= BUSY_RADIUS ** 2]})


def _headings(c: object, roots: np.ndarray, frames: int) -> np.ndarray:
    """(frames,) floor heading (radians, CCW from +x) of a character: from its hips when its joints are
    known (forward is the left-to-right hip line turned a quarter turn), else its direction of travel."""
    joints = getattr(c, "joints", np.zeros((0, 0, 3)))
    names = getattr(getattr(c, "skeleton", None), "names", ())
    if joints.size and "LeftUpLeg" in names and "RightUpLeg" in names:
        j = _fit_length(joints.astype(float), frames)
        right = j[:, names.index("RightUpLeg")] - j[:, names.index("LeftUpLeg")]
        rx, ry = right[:, 0], -right[:, 2]  # floor coordinates
        return np.arctan2(rx, -ry)  # right (rx, ry) turned +90 deg: forward (-ry, rx)
    fl = np.stack([roots[:, 0], -roots[:, 2]], 1)
    step = np.diff(fl, axis=0, prepend=fl[:1])
    return np.arctan2(step[:, 1], step[:, 0])


def _fit_length(a: np.ndarray, frames: int) -> np.ndarray:
    if len(a) >= frames:
        return a[:frames]
    if not len(a):
        return np.zeros((frames,) + a.shape[1:], a.dtype)
    return np.concatenate([a, np.repeat(a[-1:], frames - len(a), axis=0)])
