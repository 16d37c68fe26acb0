"""The motion analyzer: segmentation, classification and its scores, on short generated sessions and
synthetic motions."""

from __future__ import annotations

import numpy as np
import pytest

from runtime.motion import rotations as R
from runtime.motion.analyzer import analyze, score, segment
from runtime.motion.annotations import ActionAnnotation
from runtime.motion.signals import Thresholds, signals
from runtime.motion.skeleton import Motion, Skeleton
from tests.motionkit import short_session


def _a(start: int, end: int, base: str = "guard", category: str = "transition") -> ActionAnnotation:
    return ActionAnnotation(start, end, base, category)


# --------------------------------------------------------------------------- scores


def test_score_counts_boundaries_and_labels() -> None:
    truth = [_a(0, 50), _a(50, 80, "jab", "attack"), _a(80, 130), _a(130, 200, "duck", "defence")]
    # boundaries at 53 (within 5 of 50), 90 (10 off 80: a miss and an extra), 131; labels: guard, jab, guard, slip
    pred = [_a(0, 53), _a(53, 90, "jab", "attack"), _a(90, 131), _a(131, 200, "slip", "defence")]
    s = score(pred, truth)
    assert (s.precision, s.recall) == (2 / 3, 2 / 3)
    assert s.label_accuracy == 0.75
    assert s.category_accuracy == 1.0
    assert s.confusion == {("duck", "slip"): 1}
    assert score(truth, truth).precision == score(truth, truth).recall == score(truth, truth).label_accuracy == 1.0


def test_one_predicted_boundary_matches_one_true_boundary() -> None:
    truth = [_a(0, 50), _a(50, 53), _a(53, 100)]
    pred = [_a(0, 51), _a(51, 100)]
    s = score(pred, truth)
    assert s.precision == 1.0 and s.recall == 0.5


def test_pooled_scores_weigh_by_counts() -> None:
    a = score([_a(0, 10), _a(10, 20)], [_a(0, 10), _a(10, 20)])
    b = score([_a(0, 20)], [_a(0, 10), _a(10, 20)])
    pooled = a.add(b)
    assert pooled.recall == 0.5 and pooled.truth == 4 and pooled.predicted == 3


# --------------------------------------------------------------------------- generated sessions


@pytest.mark.parametrize("library", ["boxing", "sword", "running"])
def test_short_session_scores_above_target(library: str) -> None:
    motion, truth = short_session(library)
    pred = analyze(motion, vocabulary=library)
    s = score(pred, truth)
    assert s.precision >= 0.9 and s.recall >= 0.9, s
    assert s.label_accuracy >= 0.85, s.confusion
    # contiguous, covering the session
    assert pred[0].start == 0 and pred[-1].end == motion.frame_count
    assert all(a.end == b.start for a, b in zip(pred[:-1], pred[1:]))


def test_boxing_classification_names_every_kind() -> None:
    motion, truth = short_session("boxing", seed=7)
    pred = analyze(motion, vocabulary="boxing")
    s = score(pred, truth)
    assert s.label_accuracy >= 0.9, s.confusion
    punches = [a for a in pred if "punch" in a.modifiers]
    assert punches and all(("left" in a.modifiers) != ("right" in a.modifiers) for a in punches)
    steps = [a for a in pred if a.base.startswith("step_")]
    assert all(a.base == f"step_{a.modifiers[1]}" for a in steps)
    walks = [a for a in pred if a.base == "walk"]
    assert walks and all(set(a.modifiers) <= {"forward", "back", "left", "right"} for a in walks)


def _most_overlapping(actions, a):  # type: ignore[no-untyped-def]
    return max(actions, key=lambda b: min(a.end, b.end) - max(a.start, b.start))


@pytest.mark.parametrize("library", ["boxing", "sword"])
@pytest.mark.parametrize("seed", [7, 11])
def test_walks_in_guard_are_found_with_their_way(library: str, seed: int) -> None:
    """Several steps in guard are one walk, labelled with the way it goes; nothing else (a stagger
    back, circling round the opponent, a single step) is taken for one."""
    motion, truth = short_session(library, seed=seed)
    pred = analyze(motion, vocabulary=library)
    walks = [t for t in truth if t.base == "walk"]
    assert len(walks) >= 4
    for t in walks:
        got = _most_overlapping(pred, t)
        assert (got.base, set(got.modifiers)) == ("walk", set(t.modifiers)), (t, got)
        assert abs(got.start - t.start) <= 5 and abs(got.end - t.end) <= 5, (t, got)
    for a in pred:
        if a.base == "walk":
            assert _most_overlapping(truth, a).base == "walk", a


def test_signals_of_a_generated_session() -> None:
    motion, truth = short_session("boxing")
    sig = signals(motion)
    assert sig.frames == motion.frame_count
    assert 0.9 < sig.size < 1.1
    assert abs(sig.floor) < 0.03  # the performer's feet stand on y = 0
    assert 0.8 < sig.stand_height < 1.0
    # the true boundaries are pauses in double support
    cuts = [a.end for a in truth[:-1]]
    assert sig.double_support[cuts].mean() > 0.9
    assert np.median(sig.speed[cuts]) < 0.2 * np.median(sig.speed)


# --------------------------------------------------------------------------- synthetic motions


def _stick_figure() -> Skeleton:
    names = ("Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg", "RightFoot",
             "RightToeBase", "Spine", "Neck", "Head", "LeftArm", "LeftForeArm", "LeftHand", "RightArm",
             "RightForeArm", "RightHand")
    parents = (-1, 0, 1, 2, 3, 0, 5, 6, 7, 0, 9, 10, 9, 12, 13, 9, 15, 16)
    offsets = np.array([
        [0, 0.95, 0], [0.1, -0.05, 0], [0, -0.42, 0], [0, -0.4, 0], [0, -0.06, 0.13],
        [-0.1, -0.05, 0], [0, -0.42, 0], [0, -0.4, 0], [0, -0.06, 0.13],
        [0, 0.45, 0], [0, 0.1, 0], [0, 0.12, 0], [0.18, 0, 0], [0.28, 0, 0], [0.25, 0, 0],
        [-0.18, 0, 0], [-0.28, 0, 0], [-0.25, 0, 0]], float)
    return Skeleton(names, parents, offsets, end_sites=((11, (0.0, 0.12, 0.0)),))


@pytest.mark.parametrize("library", ["boxing", "sword"])
def test_a_generated_session_read_from_its_file_keeps_its_rules(library: str) -> None:
    """``motions build --score`` reads the built-in sessions back from their BVH files (a file rate): marked
    ``generated``, they keep the pause cutter and the rules they were tuned with, whatever the captured
    takes' rules and cutter (session 5: the captured step, dodge and thrust rules changed their scores)."""
    from dataclasses import replace

    motion, _ = short_session(library)
    want = analyze(motion, vocabulary=library)
    read = replace(motion, meta={**motion.meta, "file_fps": 60.0, "generated": True})
    assert analyze(read, vocabulary=library, thresholds=Thresholds(bursts=True)) == want


def _swings(frames: int, bumps: list[tuple[int, int]], joint: int = 15, angle: float = 1.4) -> Motion:
    """A standing figure that raises its right arm and lowers it again during each ``(start, end)``
    while sweeping it across (from rest to rest; at the top it reverses but keeps sweeping), still in
    between."""
    sk = _stick_figure()
    rot = R.identity((frames, sk.joint_count))
    a = np.zeros(frames)
    sweep = np.zeros(frames)
    for s, e in bumps:
        x = np.linspace(0.0, 1.0, e - s + 1)
        a[s:e + 1] = angle * np.sin(np.pi * x) ** 4
        sweep[s:e + 1] = sweep[s - 1] + 0.6 * x ** 3 * (10 - 15 * x + 6 * x ** 2)
        sweep[e + 1:] = sweep[e]
    rot[:, joint] = R.qmul(R.about_axis(1, sweep), R.about_axis(2, -a))
    root = np.tile([0.0, 0.95, 0.0], (frames, 1))
    return Motion(sk, 60.0, root, rot, "swings")


def test_synthetic_swings_are_cut_at_the_pauses() -> None:
    bumps = [(60, 100), (100, 140), (200, 240), (240, 280)]
    sig = signals(_swings(340, bumps))
    assert sig.double_support.all()
    cuts = [e for _, e in segment(sig)[:-1]]
    # a held stillness belongs to the action before it: the stillness 140-200 and the one after 280 add
    # no cut; the still start (a second) is an action of its own
    assert len(cuts) == 4, cuts
    for got, want in zip(cuts, (60, 100, 200, 240)):
        assert abs(got - want) <= 1, cuts


def test_merge_rule_keeps_a_sharp_reversal_inside_one_action() -> None:
    # one punch-like swing that reverses sharply at full extension: no cut at the reversal
    frames = 200
    sk = _stick_figure()
    rot = R.identity((frames, sk.joint_count))
    a = np.zeros(frames)
    x = np.linspace(0, 1, 21)
    up = x ** 0.5  # fast out, stops abruptly: high acceleration at the turn
    a[60:81] = 1.4 * up
    a[80:101] = 1.4 * up[::-1]
    rot[:, 15] = R.about_axis(1, -a)
    sig = signals(Motion(sk, 60.0, np.tile([0.0, 0.95, 0.0], (frames, 1)), rot))
    cuts = [e for _, e in segment(sig)[:-1]]
    assert not any(abs(c - 80) <= 5 for c in cuts), cuts


def test_still_session_is_one_action_and_long_ones_are_split() -> None:
    still = signals(_swings(150, []))
    assert segment(still) == [(0, 150)]
    th = Thresholds(max_length=1.0)
    pieces = segment(signals(_swings(400, [])), thresholds=th)
    assert len(pieces) >= 6 and all(e - s <= 60 for s, e in pieces)


def test_rest_pose_first_frame_is_left_out() -> None:
    m = _swings(200, [(60, 100)])
    rot = m.rotations.copy()
    rot[0, 15] = R.about_axis(2, np.array(1.5))  # a T-pose-like first frame, as CMU files have
    m = Motion(m.skeleton, 60.0, m.root_positions, rot, meta={"rest_pose_first_frame": True})
    sig = signals(m)
    assert sig.start == 1
    pieces = segment(sig)
    assert pieces[0][0] == 1 and pieces[-1][1] == 200
    assert sig.speed[1] < 0.1  # the jump from the rest pose does not count as motion
