"""The motion analyzer: a long session of one actor cut into actions, and the cut scored.

NOTES.md, pipeline step 2.  ``runtime.motion.signals`` measures, once per
session and vectorised over all frames, what the analyzer looks at: world
joint positions, which feet are planted, the mean joint speed and
acceleration, the body's facing on the floor.  ``segment`` cuts the session; the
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
live in ``signals.Thresholds``.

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

from .annotations import ActionAnnotation
from .classify import capture_rate, classify
from .library import BodyPart
from .signals import THRESHOLDS, Signals, Thresholds, signals
from .skeleton import Motion

__all__ = ["Score", "analyze", "score", "segment"]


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
    min_len = max(2, int(round(th.min_length * fps)))
    max_len = max(min_len * 2, int(round(th.max_length * fps)))
    if th.bursts and capture_rate(sig) is not None and not cycles:
        return _captured_segment(sig, th, min_len, max_len)
    w = max(1, int(round(th.window * fps)))
    pw = max(1, int(round(th.peak_window * fps)))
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


def _captured_segment(sig: Signals, th: Thresholds, min_len: int, max_len: int) -> list[tuple[int, int]]:
    """``segment`` for a captured take (its file's frame rate is known).

    A performer never rests exactly: the guard bounces, a walk take never pauses, and a blow starts at
    the bottom of the last bounce rather than at the stillest frame of the pause.  So: *bursts* are the
    stretches where the mean joint speed ``v`` is above ``burst_speed`` (body size 1); a burst runs back
    from its first frame down the rising speed to the last local minimum before it (the onset; further
    back over the hump before it when a foot left the floor in that hump: a step's weight shift and first
    foot come before the speed reaches ``burst_speed``; at the end of a held stillness, ``_last_stillest``)
    and on from its last frame down the falling speed to the first quiet local minimum after it that is
    no ledge (the body settled, ``_settled``).  A burst that rises again before the last one settled is
    the same action unless the speed between is a ``dip`` (the fist back before the step back).
    A cut is at every onset and every settling, so a pause between two bursts is an action of its own
    (a guard) when it lasts ``guard_length``, and one cut (in its stillest stretch) when shorter.  Arms
    raised overhead (``overhead``, ``_hands_raised``) are winding up: no onset, settling or dip there.  Inside a burst an
    action also ends at a local minimum of ``v`` in double support at most ``dip`` times the lower of
    the peaks within ``peak_window`` either side (a jab's fist back before the step back).  A piece
    longer than ``max_length`` is cut into the fewest pieces at the left foot's touchdowns nearest
    equal shares (a walk split where a stride begins), at the stillest frame when the foot never
    touches down there.
    """
    fps = sig.fps
    F = sig.frames
    first = sig.start
    v = sig.speed
    pw = max(1, int(round(th.peak_window * fps)))
    burst = np.r_[False, v[first:] > th.burst_speed, False]
    rises = np.flatnonzero(burst[1:] & ~burst[:-1]) + first
    falls = np.flatnonzero(burst[:-1] & ~burst[1:]) + first - 1
    raised = _hands_raised(sig)
    down = sig.planted.all(axis=1)
    onsets, settles = [], []
    for i, r in enumerate(rises):  # down the rising speed to the last local minimum before it
        t = int(r)
        lo = int(falls[i - 1]) + 1 if i else first
        while t > lo and v[t - 1] <= v[t]:
            t -= 1
        # winding up (a sword raised overhead), or a foot lifted in the hump before (a step's first
        # stride: the step started before it): over the hump
        while t > lo:
            k = t
            while k > lo and v[k - 1] >= v[k]:
                k -= 1
            while k > lo and v[k - 1] <= v[k]:
                k -= 1
            if raised[t] > th.overhead or not down[k + 1:t].all():
                t = k
            else:
                break
        onsets.append(_last_stillest(v, t, lo, max(1, int(round(HELD_SPAN * fps)))))
    for i, f in enumerate(falls):  # down the falling speed to the first valley after it where the body settled
        settles.append(_settled(v, int(f), raised, th))
    cuts: list[int] = []
    guard_len = max(min_len, int(round(th.guard_length * fps)))
    for i, (on, off, r) in enumerate(zip(onsets, settles, rises)):
        pause = on - settles[i - 1] if i else guard_len
        if pause >= guard_len:
            cuts.append(on)
        elif pause > 0:  # a breath between two moves, not a guard: one cut, at its stillest frame
            k = settles[i - 1]
            calm = np.flatnonzero(v[k:on + 1] <= STILLEST * float(v[k:on + 1].min()))
            cuts = [c for c in cuts if c != k]  # (bursts that settle together share the cut)
            cuts.append(k + int(calm[len(calm) // 2]))  # the middle of the stillest stretch
        elif on > cuts[-1] and v[on] <= th.dip * min(float(v[max(first, on - pw):on + 1].max()),
                                                      float(v[on:on + pw + 1].max())):
            cuts[-1] = on  # the bursts run into each other: one cut, where the next action starts
        # (else the speed only wavered about ``burst_speed``: one burst, a step whose feet lift in turn)
        cuts.append(off)
        # dips inside the burst (not in a wind-up before it: the sword stops dead overhead before the cut)
        inner = np.arange(max(on + min_len, int(r)), off - min_len + 1)
        if len(inner):
            lm = ((v[inner] <= v[inner - 1]) & (v[inner] <= v[inner + 1]) & sig.double_support[inner]
                  & (raised[inner] <= th.overhead))
            for m in inner[lm]:
                m = int(m)
                left = float(v[max(on, m - pw):m + 1].max())
                right = float(v[m:min(off, m + pw) + 1].max())
                if v[m] <= th.dip * min(left, right):
                    cuts.append(m)
    bounds = [first]
    for c in sorted(set(cuts)):
        if c - bounds[-1] >= min_len and F - c >= min_len:
            bounds.append(c)
    bounds.append(F)
    bounds = _gait_cycles(sig, bounds, min_len, th)
    left_down = np.flatnonzero(sig.planted[1:, 0] & ~sig.planted[:-1, 0]) + 1
    out = [bounds[0]]
    for s, e in zip(bounds[:-1], bounds[1:]):
        n = -(-(e - s) // max_len)
        for k in range(1, n):
            aim = s + (e - s) * k / n
            lo, hi = max(out[-1] + min_len, s + min_len), e - min_len
            ok = left_down[(left_down >= lo) & (left_down <= hi)]
            if len(ok):
                c = int(ok[np.argmin(np.abs(ok - aim))])
            else:
                inner = np.arange(lo, hi + 1)
                if not len(inner):
                    continue
                c = int(inner[np.argmin(v[inner] + 1e-6 * np.abs(inner - aim))])
            out.append(c)
        out.append(e)
    return list(zip(out[:-1], out[1:]))


def _settled(v: np.ndarray, t: int, raised: np.ndarray, th: Thresholds) -> int:
    """Where a burst that falls below ``burst_speed`` at ``t`` has settled: the first local minimum of ``v`` after it below ``settle`` x ``burst_speed`` (a kick's leg comes
    down in two stages, and its first minimum is not the end), the hands not raised overhead (wound up for
    the next cut), and no ledge: a minimum after which the speed falls below ``FURTHER`` of it before it
    rises to ``LEDGE`` times it is the hands still easing down into the guard (the sword lowered at a
    steady 0.25 m/s after a step back), and the body settles at the bottom of that fall."""
    quiet = th.settle * th.burst_speed
    stop = len(v)

    def next_min(t: int) -> int:
        while t < stop - 1 and (v[t + 1] <= v[t] or v[t] > quiet):
            t += 1
        return t

    t = next_min(t)
    while t < stop - 1:
        if raised[t] > th.overhead:  # wound up, not settled: over the next hump (the cut)
            while t < stop - 1 and v[t + 1] >= v[t]:
                t += 1
            t = next_min(t)
            continue
        after = v[t:stop]
        above = np.flatnonzero(after >= LEDGE * v[t])
        below = np.flatnonzero(after < FURTHER * v[t])
        if len(below) and (not len(above) or below[0] < above[0]):
            t = next_min(t + int(below[0]))
            continue
        break
    return t


def _last_stillest(v: np.ndarray, t: int, lo: int, span: int) -> int:
    """The onset at the local minimum ``t`` (no earlier than ``lo``).  Held still there (``v`` under
    ``HELD``), the noise makes the last local minimum up to 0.15 s off where the body stops: the onset is
    the last frame within ``STILLEST`` of the least speed over the ``span`` frames up to ``t``."""
    if v[t] >= HELD:  # a valley of motion (the top of a guard's bounce): its minimum
        return t
    a = max(lo, t - span)
    calm = np.flatnonzero(v[a:t + 1] <= STILLEST * float(v[a:t + 1].min()))
    return a + int(calm[-1])


HELD = 0.05
"""m/s (body size 1): a body held still (ours: the Bandai Namco sword held before the cut, 0.006-0.03;
the bottoms of a guard's bounces, 0.07-0.15)."""
HELD_SPAN = 0.2
"""... over this many seconds before the last local minimum (ours: the Bandai Namco sword held before its
third cut stops at 606, the noise's last minimum is at 614)."""
LEDGE = 1.25
"""A settling minimum is a ledge when the speed rises from it by less than this factor ..."""
FURTHER = 0.5
"""... before falling below this fraction of it (the hands easing down: the Bandai Namco sword lowered at
0.25 m/s for 0.25 s after each step back, mean joint speed 0.10-0.12 m/s, then still at 0.02)."""

STILLEST = 1.25
"""A pause's stillest stretch: its frames at most this many times its least speed (a pause held still
is cut in its middle, not at the first frame the noise makes the least)."""


def _hands_raised(sig: Signals) -> np.ndarray:
    """(F,) how far the higher hand's tip is above the head joint, metres / body size (a boxer's gloves in
    guard reach a few centimetres above it at most; a sword raised overhead for a cut, 30 cm and more)."""
    names = [p.name for p in sig.parts]
    if not {"left_hand", "right_hand", "head"} <= set(names):
        return np.full(sig.frames, -np.inf)
    caps = sig.capsules
    hand = np.maximum(caps[:, names.index("left_hand"), 1, 1], caps[:, names.index("right_hand"), 1, 1])
    return (hand - caps[:, names.index("head"), 0, 1]) / sig.size


def _gait_cycles(sig: Signals, bounds: list[int], min_len: int, th: Thresholds) -> list[int]:
    """``bounds`` with a captured take's gaits cut into cycles: every left touchdown during sustained
    locomotion (``_cycle_cuts``) is a cut, so the walk pieces between start and end at one pose, the
    touchdown, and chain into a walk of any length (a 2.6 s, 3 m walk overshoots a 2 m gap; cut in
    cycles the Bandai Namco walks loop on one node).  A piece at the edge of a gait (from the gait's
    start to its first touchdown, from its last touchdown to its end) shorter than ``cycle_edge`` of
    the cycle beside it is half a stride and joins that cycle."""
    fixed = set(bounds)
    out = sorted(set(_cycle_cuts(sig, bounds, min_len, th)))
    keep = []
    for i, c in enumerate(out):
        if c in fixed:
            keep.append(c)
            continue
        prev, nxt = out[i - 1], out[i + 1]  # the take's first and last frames are fixed: both exist
        if prev in fixed and nxt in fixed:  # one touchdown in the piece: the shorter side is the edge
            edge = min(c - prev, nxt - c) < th.cycle_edge * max(c - prev, nxt - c)
        elif prev in fixed:  # the gait's first touchdown: the piece before it is its start
            edge = c - prev < th.cycle_edge * (nxt - c)
        elif nxt in fixed:  # its last: the piece after it is its end
            edge = nxt - c < th.cycle_edge * (c - prev)
        else:
            edge = False
        if not edge:
            keep.append(c)
    return keep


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
    boundaries: tuple[int, int, int] = (0, 0, 0)
    """(matched, predicted, true) boundary counts, which pooled scores add up."""

    def add(self, other: "Score") -> "Score":
        """Pooled scores of two sessions: boundaries counted over both (a session of one action has none,
        and weighs nothing in precision and recall), labels weighted by the true actions."""
        def mix(a: float, wa: float, b: float, wb: float) -> float:
            return (a * wa + b * wb) / (wa + wb) if wa + wb else 0.0

        m, p, t = (x + y for x, y in zip(self.boundaries, other.boundaries))
        conf = dict(self.confusion)
        for k, n in other.confusion.items():
            conf[k] = conf.get(k, 0) + n
        return Score(m / p if p else (1.0 if not t else 0.0), m / t if t else 1.0,
                     mix(self.label_accuracy, self.truth, other.label_accuracy, other.truth),
                     mix(self.category_accuracy, self.truth, other.category_accuracy, other.truth),
                     self.predicted + other.predicted, self.truth + other.truth, conf, (m, p, t))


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
    return Score(precision, recall, good / n if n else 1.0, good_cat / n if n else 1.0, len(predicted), n, conf,
                 (matched, len(pb), len(tb)))
