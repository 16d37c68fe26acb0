"""The motion analyzer: a long session of one actor cut into actions, and the cut scored.

NOTES.md, pipeline step 2.  ``signals`` computes, once per session and
vectorised over all frames, what the analyzer looks at: world joint
positions, which feet are planted, the mean joint speed and acceleration,
the body's facing on the floor.  ``segment`` cuts the session; the
classifier (``runtime.motion.classify``) labels the pieces; ``analyze`` does
both; ``score`` compares a result with ground truth.

Segmentation, as in the paper: candidate cuts are the frames of
*double support* (both feet planted: the foot's lowest point within
``contact_height`` of the floor and its slower end slower than
``contact_speed``; or the body down on the floor, root below
``LYING_FRACTION`` of its standing height) where the body pauses: a local
minimum of the mean joint speed ``v`` within ``window``.  A pause is a cut
when

* the body is nearly still there: ``v <= still = max(rest_factor * v_floor,
  rest_min)``, where ``v_floor`` is the session's own floor of stillness (its
  2nd percentile of ``v``; mocap jitter and sway raise it on real data, exact
  rests lower it on generated data), and ``v <= prominence * (the higher of
  the speed peaks within peak_window on either side)``;
* the paper's merge rule does not apply: the mean squared joint acceleration
  there (the least of the frame and its two neighbours) is not above
  ``accel_factor`` times its median over the session's moving frames (above
  it, the body is mid-attack or mid-defence, e.g. a fist reversing at full
  extension, so the two sides are merged into one action);
* something happens on one side at least: a speed peak of ``significant``
  m/s (body size 1) within ``peak_window``, so a still guard is not chopped
  into pieces by its own sway.

A held stillness (``v <= still`` in support for ``min_length`` or more, such
as lying after a fall) is cut at both ends and then given to the action
before it, so the next action starts when the body starts to move; a short
still start joins the first action.  Cuts closer than ``min_length`` keep
the stiller one; a piece longer than ``max_length`` is split at its
stillest double-support frame (nearest the middle on ties).  With
``cycles`` (the running vocabulary, whose locomotion actions are gait
cycles, as the generator performs them) a stretch of sustained locomotion
(root faster than ``cycle_speed`` for ``cycle_window`` either side) is also
cut at every touchdown of the left foot.  Lengths and speeds scale with the
body's size (``bodyparts.body_size``: hip height / 0.95 m).  All thresholds
live in ``Thresholds``.

Scores (``score``): a boundary is a frame where one action ends and the next
begins; a predicted boundary matches a true one within ``tolerance`` frames
(one to one, nearest first); precision = matched / predicted, recall =
matched / true.  Label accuracy: for each true action, the predicted action
that overlaps it most must carry the same base tag.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from . import rotations as R
from .annotations import ActionAnnotation
from .bodyparts import body_size, map_body_parts, part_capsules
from .library import BodyPart
from .skeleton import Motion, fk

__all__ = ["Score", "Signals", "Thresholds", "THRESHOLDS", "analyze", "score", "segment", "signals", "smooth"]


@dataclass(frozen=True)
class Thresholds:
    """The analyzer's segmentation constants (lengths in metres and speeds in m/s for a body of size 1)."""

    contact_height: float = 0.05
    """A foot is down when its lowest point is this close to the floor, metres."""
    contact_speed: float = 0.30
    """... and the slower of its two ends moves slower than this, m/s (a foot pivoting on its ball is down)."""
    smooth_frames: float = 0.0
    """Gaussian smoothing of positions before differentiating, standard deviation in frames at 60 fps
    (none: central differences already average two frames, and smoothing blurs the sharp start of a
    fast action into the pause before it)."""
    window: float = 0.10
    """A pause is the lowest mean joint speed within this many seconds either side."""
    rest_factor: float = 3.0
    """A pause is still when its speed is at most this times the session's floor of stillness."""
    floor_percentile: float = 2.0
    """The floor of stillness: this percentile of the mean joint speed over the session ..."""
    rest_min: float = 0.005
    """... and a pause at most this fast (m/s) is still whatever the floor (noise-free data, or a session
    with a long, stiller stretch, such as lying after a fall)."""
    prominence: float = 0.35
    """... and at most this fraction of the higher speed peak beside it."""
    accel_factor: float = 4.0
    """The merge rule: no cut where the mean squared acceleration exceeds this times its median over the
    frames where the body moves."""
    significant: float = 0.08
    """A cut needs a speed peak of at least this (m/s, mean over joints) on one side."""
    peak_window: float = 0.6
    """Seconds either side in which the peaks beside a pause are looked for."""
    min_length: float = 0.25
    """Seconds: no action is shorter."""
    max_length: float = 3.0
    """Seconds: a longer piece is split at its stillest frame."""
    cycle_speed: float = 0.6
    """Gait cycles (running vocabulary): a left touchdown starts one when the root moves at least this
    fast (m/s) ..."""
    cycle_window: float = 0.35
    """... all through this many seconds either side of it (locomotion, not a single step)."""


THRESHOLDS = Thresholds()

LYING_FRACTION = 0.5
"""The body is down on the floor (lying, sitting) when its root is lower than this fraction of its
standing height; it is then supported as in double support."""


# --------------------------------------------------------------------------- per-frame signals


def smooth(x: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian smoothing along axis 0 (edges held), ``sigma`` in frames."""
    if sigma <= 0 or len(x) < 2:
        return np.asarray(x, dtype=float)
    r = max(1, int(np.ceil(3 * sigma)))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    k /= k.sum()
    flat = np.asarray(x, dtype=float).reshape(len(x), -1)
    pad = np.concatenate([np.repeat(flat[:1], r, 0), flat, np.repeat(flat[-1:], r, 0)])
    # a cumulative trick would lose precision; a strided dot is exact and fast enough
    windows = np.lib.stride_tricks.sliding_window_view(pad, 2 * r + 1, axis=0)  # (F, D, 2r+1)
    return (windows @ k).reshape(np.shape(x))


def _wrap(a: np.ndarray) -> np.ndarray:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _floor_heading(vec: np.ndarray) -> np.ndarray:
    """Floor heading (CCW from +x, story axes) of world vectors (..., 3)."""
    return np.arctan2(-vec[..., 2], vec[..., 0])


@dataclass(eq=False)
class Signals:
    """What the analyzer measures of a session, per frame (frames at the motion's rate)."""

    motion: Motion
    parts: tuple[BodyPart, ...]
    size: float
    """Body size: standing hip height / 0.95 m."""
    positions: np.ndarray
    """(F, J, 3) world joint positions."""
    rotations: np.ndarray
    """(F, J, 4) global joint rotations."""
    capsules: np.ndarray
    """(F, P, 2, 3) world capsule end points."""
    floor: float
    """Height of the floor in the world (the feet's usual lowest point), metres."""
    stand_height: float
    """The root's usual height above the floor when standing on both feet, metres."""
    speed: np.ndarray
    """(F,) root-mean-square joint speed, m/s, divided by ``size``."""
    accel: np.ndarray
    """(F,) root-mean-square joint acceleration, m/s^2, divided by ``size``."""
    planted: np.ndarray
    """(F, 2) bool: left and right foot down."""
    foot_height: np.ndarray
    """(F, 2) lowest point of each foot above the floor, metres."""
    trunk_heading: np.ndarray
    """(F,) floor heading of the trunk (hips and shoulders, left-right axes), unwrapped, rad."""
    head_heading: np.ndarray
    """(F,) floor heading the head faces, unwrapped to follow the trunk, rad."""
    start: int = 0
    """First frame worth analysing (1 when the file's first frame is a rest pose)."""
    meta: dict = field(default_factory=dict)

    @property
    def fps(self) -> float:
        return self.motion.fps

    @property
    def frames(self) -> int:
        return len(self.speed)

    @property
    def double_support(self) -> np.ndarray:
        """(F,) bool: both feet planted, or the body down on the floor (lying, sitting)."""
        down = self.root_height < LYING_FRACTION * self.stand_height
        return (self.planted[:, 0] & self.planted[:, 1]) | down

    @property
    def root_height(self) -> np.ndarray:
        """(F,) height of the root above the floor, metres."""
        return self.positions[:, 0, 1] - self.floor

    def part(self, name: str) -> int:
        return [p.name for p in self.parts].index(name)

    def heading(self, start: int, end: int) -> np.ndarray:
        """The body's facing over frames ``start..end`` (inclusive): the trunk's heading turned so that it
        equals the head's facing at both ends (a bladed stance faces where the head looks), rad."""
        end = min(end, self.frames - 1)
        trunk = self.trunk_heading[start:end + 1]
        off0 = _wrap(self.head_heading[start] - self.trunk_heading[start])
        off1 = _wrap(self.head_heading[end] - self.trunk_heading[end])
        w = np.linspace(0.0, 1.0, len(trunk))
        return trunk + (1 - w) * off0 + w * off1


def signals(motion: Motion, parts: tuple[BodyPart, ...] | None = None, *,
            thresholds: Thresholds = THRESHOLDS) -> Signals:
    """Measure a session (see ``Signals``); ``parts`` default to ``map_body_parts``."""
    sk = motion.skeleton
    if parts is None:
        parts = map_body_parts(sk)
    names = [p.name for p in parts]
    sword = names.index("sword") if "sword" in names else None
    size = body_size(sk, (parts[sword].joint_a,) if sword is not None else ())
    pos, glob = fk(sk, motion.root_positions, motion.rotations)
    caps = part_capsules(sk, parts, pos, glob)
    fps = motion.fps
    sig = thresholds.smooth_frames * fps / 60.0
    F = len(pos)
    start = 1 if motion.meta.get("rest_pose_first_frame") and F > 2 else 0
    ps = smooth(pos, sig)
    if start:  # the file's rest pose is no part of the motion: hold the first real frame in its place
        ps[0] = ps[1]
    if F >= 3:
        vel = np.gradient(ps, axis=0) * fps
        acc = np.gradient(vel, axis=0) * fps
    else:
        vel = np.zeros_like(ps)
        acc = np.zeros_like(ps)
    speed = np.sqrt((vel ** 2).sum(-1).mean(-1)) / size
    accel = np.sqrt((acc ** 2).sum(-1).mean(-1)) / size

    # feet: the lowest point and the slower end of each foot's capsule
    heights = []
    slow = []
    for side in ("left", "right"):
        f = caps[:, names.index(f"{side}_foot")]  # (F, 2, 3)
        heights.append(f[..., 1].min(-1))
        fs = smooth(f, sig)
        if start:
            fs[0] = fs[1]
        fv = np.linalg.norm(np.gradient(fs, axis=0) * fps, axis=-1) if F >= 3 else np.zeros((F, 2))
        slow.append(fv.min(-1))
    low = np.minimum(heights[0], heights[1])
    floor = float(np.percentile(low, 10)) if F else 0.0
    foot_height = np.stack(heights, 1) - floor
    planted = (foot_height < thresholds.contact_height * size) & (np.stack(slow, 1) < thresholds.contact_speed * size)
    root_h = pos[:, 0, 1] - floor
    ds = planted[:, 0] & planted[:, 1]
    stand = float(np.median(root_h[ds])) if ds.sum() >= 5 else float(np.percentile(root_h, 75)) if F else 0.0

    # facing: hips' and shoulders' left-right axes, and the head's forward direction
    left_hip, right_hip = parts[names.index("left_thigh")].joint_a, parts[names.index("right_thigh")].joint_a
    left_sh, right_sh = parts[names.index("left_upper_arm")].joint_a, parts[names.index("right_upper_arm")].joint_a
    lr = _unit(pos[:, left_hip] - pos[:, right_hip]) + _unit(pos[:, left_sh] - pos[:, right_sh])
    up = np.array([0.0, 1.0, 0.0])
    fwd = np.cross(lr, up)
    trunk = np.unwrap(_floor_heading(fwd)) if F else np.zeros(0)
    rest_fwd = _rest_forward(sk, left_hip, right_hip, left_sh, right_sh)
    head_joint = parts[names.index("head")].joint_a
    hf = R.rotate(glob[:, head_joint], np.broadcast_to(rest_fwd, (F, 3)))
    head = _floor_heading(hf)
    head = trunk + _wrap(head - trunk) if F else head
    head = smooth(head, 6.0 * fps / 60.0)
    return Signals(motion, tuple(parts), size, pos, glob, caps, floor, stand, speed, accel, planted,
                   foot_height, trunk, head, start)


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n < 1e-9, 1.0, n)


def _rest_forward(sk, lh: int, rh: int, ls: int, rs: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The rest pose's forward direction (its left-right axis crossed with up), world axes."""
    pos, _ = fk(sk, np.zeros((1, 3)), R.identity((1, sk.joint_count)))
    lr = _unit(pos[0, lh] - pos[0, rh]) + _unit(pos[0, ls] - pos[0, rs])
    f = np.cross(lr, np.array([0.0, 1.0, 0.0]))
    n = np.linalg.norm(f)
    return f / n if n > 1e-9 else np.array([0.0, 0.0, 1.0])


# --------------------------------------------------------------------------- segmentation


def segment(sig: Signals, *, cycles: bool = False, thresholds: Thresholds = THRESHOLDS) -> list[tuple[int, int]]:
    """Cut a session into actions: ``[(start, end)]``, end exclusive, contiguous, covering
    ``sig.start .. frames``.  The rules are in the module docstring; with ``cycles`` (the running
    vocabulary, whose locomotion actions are gait cycles) a stretch of locomotion is also cut at every
    touchdown of the left foot."""
    th = thresholds
    fps = sig.fps
    F = sig.frames
    first = sig.start
    if F - first < 2:
        return [(first, F)] if F - first >= 1 else []
    v, a = sig.speed, sig.accel
    w = max(1, int(round(th.window * fps)))
    pw = max(1, int(round(th.peak_window * fps)))
    min_len = max(2, int(round(th.min_length * fps)))
    max_len = max(min_len * 2, int(round(th.max_length * fps)))
    body = slice(first, F)
    v_floor = float(np.percentile(v[body], th.floor_percentile))
    still = max(th.rest_factor * v_floor, th.rest_min)
    moving = v[body] > still
    a_merge = th.accel_factor * float(np.median(a[body][moving] if moving.any() else a[body]))

    pad = np.pad(v, w, mode="edge")
    local_min = v <= np.lib.stride_tricks.sliding_window_view(pad, 2 * w + 1).min(-1)
    padp = np.pad(v, pw, mode="edge")
    peaks = np.lib.stride_tricks.sliding_window_view(padp, pw + 1)
    peak_left = peaks[:F].max(-1)          # max over [t - pw, t]
    peak_right = peaks[pw:pw + F].max(-1)  # max over [t, t + pw]
    peak = np.maximum(peak_left, peak_right)
    # the acceleration at a pause: the least of the frame and its neighbours (a fast action may start with a
    # jolt one frame after a rest; the rest is still a rest)
    a_near = np.minimum(a, np.minimum(np.r_[a[1:], a[-1]], np.r_[a[0], a[:-1]]))
    ok = (sig.double_support & local_min & (v <= still) & (v <= th.prominence * peak)
          & (a_near <= a_merge) & (peak >= th.significant))
    ok[:first + min_len] = False
    ok[max(F - min_len, 0):] = False
    cands = np.flatnonzero(ok)
    # a held stillness (lying after a fall) is cut at both of its ends; the merge below gives it to the
    # action before it, so that the next action starts as the body starts to move
    quiet = np.r_[False, (v <= still) & sig.double_support, False]
    run_starts = np.flatnonzero(quiet[1:] & ~quiet[:-1])
    run_ends = np.flatnonzero(quiet[:-1] & ~quiet[1:]) - 1
    held = [(a, b) for a, b in zip(run_starts, run_ends) if b - a + 1 >= min_len]
    plateau = [int(x) for a, b in held for x in (a, b) if first + min_len <= x <= F - min_len]
    cuts: list[int] = []
    for c in plateau:
        if all(abs(c - k) >= min_len for k in cuts):
            cuts.append(c)
    for c in cands[np.argsort(v[cands], kind="stable")]:
        c = int(c)
        if all(abs(c - k) >= min_len for k in cuts):
            cuts.append(c)
    bounds = [first] + sorted(cuts) + [F]
    # a piece that is entirely still (a held pose after a fall) joins the action before it
    merged = [bounds[0]]
    for s, e in zip(bounds[:-1], bounds[1:]):
        if s != first and float(v[s + 1:e].max(initial=0.0)) <= still:
            merged.pop()  # the cut at ``s``: the piece before runs on to ``e``
        merged.append(e)
    if len(merged) > 2 and merged[1] - first < 2 * min_len and float(v[first + 1:merged[1]].max(initial=0.0)) <= still:
        merged.pop(1)  # a short still start joins the first action
    bounds = merged
    if cycles:
        bounds = _cycle_cuts(sig, bounds, min_len, th)

    # split pieces that are too long at their stillest (double-support) frame
    out: list[int] = [bounds[0]]
    stack = list(zip(bounds[:-1], bounds[1:]))[::-1]
    while stack:
        s, e = stack.pop()
        if e - s > max_len and e - s >= 2 * min_len:
            inner = np.arange(s + min_len, e - min_len + 1)
            cost = v[inner] + np.where(sig.double_support[inner], 0.0, 10.0 * (v.max() + 1.0))
            cost = cost + 1e-6 * np.abs(inner - 0.5 * (s + e)) / (e - s)  # ties: nearest the middle
            k = int(inner[int(np.argmin(cost))])
            stack.append((k, e))
            stack.append((s, k))
            continue
        out.append(e)
    return list(zip(out[:-1], out[1:]))


def _cycle_cuts(sig: Signals, bounds: list[int], min_len: int, th: Thresholds) -> list[int]:
    """``bounds`` with the left foot's touchdowns during locomotion added (a gait cycle runs from one
    left touchdown to the next)."""
    fps = sig.fps
    root = sig.positions[:, 0]
    floor_v = np.gradient(root[:, [0, 2]], axis=0) * fps if sig.frames >= 3 else np.zeros((sig.frames, 2))
    k = max(1, int(round(0.1 * fps)))
    speed = np.convolve(np.linalg.norm(floor_v, axis=1), np.ones(k) / k, mode="same") / sig.size
    w = max(1, int(round(th.cycle_window * fps)))
    sustained = np.lib.stride_tricks.sliding_window_view(np.pad(speed, w, mode="edge"), 2 * w + 1).min(-1)
    left = sig.planted[:, 0]
    down = np.flatnonzero(left[1:] & ~left[:-1]) + 1
    cuts = sorted(set(bounds))
    for t in down:
        t = int(t)
        if sustained[t] >= th.cycle_speed and all(abs(t - c) >= min_len for c in cuts):
            cuts.append(t)
            cuts.sort()
    return cuts


# --------------------------------------------------------------------------- the whole analysis


def analyze(motion: Motion, *, vocabulary: str = "boxing", parts: tuple[BodyPart, ...] | None = None,
            thresholds: Thresholds = THRESHOLDS, sig: Signals | None = None) -> list[ActionAnnotation]:
    """Segment and classify a session: one ``ActionAnnotation`` per action (session frames).

    ``vocabulary`` names the built-in library whose tags the classifier uses
    (``boxing``, ``sword`` or ``running``).
    """
    from .classify import classify

    if sig is None:
        sig = signals(motion, parts, thresholds=thresholds)
    return classify(sig, segment(sig, cycles=vocabulary == "running", thresholds=thresholds), vocabulary)


# --------------------------------------------------------------------------- scores


@dataclass(frozen=True)
class Score:
    """How an analysis compares with ground truth."""

    precision: float
    """Predicted boundaries within the tolerance of a true one (one to one), as a fraction of predicted."""
    recall: float
    """True boundaries found, as a fraction of true ones."""
    label_accuracy: float
    """True actions whose most-overlapping predicted action has the same base tag."""
    category_accuracy: float
    """The same for the category."""
    predicted: int
    """Number of predicted actions."""
    truth: int
    """Number of true actions."""
    confusion: dict[tuple[str, str], int] = field(default_factory=dict, compare=False)
    """(true base tag, predicted base tag) -> count, mistakes only."""

    def add(self, other: "Score") -> "Score":
        """Pooled scores of two sessions (weighted by their counts)."""
        def mix(a: float, wa: float, b: float, wb: float) -> float:
            return (a * wa + b * wb) / (wa + wb) if wa + wb else 0.0

        pb = max(self.predicted - 1, 0)
        ob = max(other.predicted - 1, 0)
        tb = max(self.truth - 1, 0)
        otb = max(other.truth - 1, 0)
        conf = dict(self.confusion)
        for k, n in other.confusion.items():
            conf[k] = conf.get(k, 0) + n
        return Score(mix(self.precision, pb, other.precision, ob), mix(self.recall, tb, other.recall, otb),
                     mix(self.label_accuracy, self.truth, other.label_accuracy, other.truth),
                     mix(self.category_accuracy, self.truth, other.category_accuracy, other.truth),
                     self.predicted + other.predicted, self.truth + other.truth, conf)


def _boundaries(actions: Sequence[ActionAnnotation]) -> list[int]:
    """Frames where one action ends and the next begins (a gap counts both of its ends)."""
    out: list[int] = []
    for a, b in zip(actions[:-1], actions[1:]):
        out.append(a.end)
        if b.start != a.end:
            out.append(b.start)
    return out


def score(predicted: Sequence[ActionAnnotation], truth: Sequence[ActionAnnotation], *, tolerance: int = 5) -> Score:
    """Boundary precision and recall within ``tolerance`` frames, and label accuracy (module docstring)."""
    pb, tb = _boundaries(predicted), _boundaries(truth)
    pairs = sorted((abs(p - t), i, j) for i, p in enumerate(pb) for j, t in enumerate(tb) if abs(p - t) <= tolerance)
    used_p: set[int] = set()
    used_t: set[int] = set()
    for _, i, j in pairs:
        if i not in used_p and j not in used_t:
            used_p.add(i)
            used_t.add(j)
    matched = len(used_p)
    precision = matched / len(pb) if pb else (1.0 if not tb else 0.0)
    recall = matched / len(tb) if tb else 1.0
    good = good_cat = 0
    conf: dict[tuple[str, str], int] = {}
    starts = np.array([p.start for p in predicted])
    ends = np.array([p.end for p in predicted])
    for t in truth:
        if not len(starts):
            break
        overlap = np.minimum(ends, t.end) - np.maximum(starts, t.start)
        best = predicted[int(np.argmax(overlap))]
        if overlap.max() > 0 and best.base == t.base:
            good += 1
        elif overlap.max() > 0:
            conf[(t.base, best.base)] = conf.get((t.base, best.base), 0) + 1
        if overlap.max() > 0 and best.category == t.category:
            good_cat += 1
    n = len(truth)
    return Score(precision, recall, good / n if n else 1.0, good_cat / n if n else 1.0, len(predicted), n, conf)
