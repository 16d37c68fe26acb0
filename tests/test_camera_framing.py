"""The camera (runtime/render/camera.py) against moving props and spread-out fighters, measured from outside by
tests/diagnostics/camera_framing.py (its own projection and tests.independent's boxes): a car that drives
between the camera and a pair, or through the pair itself, never hides them (three quarters of every
target's joints behind it), the camera moves out of its way smoothly (bounded step and acceleration, no goal
that flips side every other frame), and a pair far apart is framed favouring the nearer fighter while both
stay in the picture.  Knockout itself, planned, is measured the same way in tests/test_camera.py's slow test."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.compiled import CameraDirective
from runtime.render.camera import CameraPlanner
from runtime.render.sample import moving_prop
from runtime.timeline import Timeline
from tests.diagnostics.camera_framing import measure
from tests.test_camera import ASPECT, circling_pair

CAR = (4.5, 1.8, 1.5)


def accelerations(tl: Timeline) -> np.ndarray:
    eye = CameraPlanner(tl, ASPECT).poses(np.arange(tl.frame_count)).astype(float)[:, :3, 3]
    v = np.diff(eye, axis=0) * tl.fps
    return np.linalg.norm(np.diff(v, axis=0), axis=1) * tl.fps


def still_pair(seconds: float = 8.0) -> Timeline:
    tl = circling_pair(seconds, turn=0.0)  # along the floor's x, the side-on camera south or north
    for c in tl.characters:
        c.actions = ()
    tl.events = []
    return tl


@pytest.mark.parametrize("lane", [-1.6, 1.6])
def test_a_car_passing_between_the_camera_and_the_pair(lane: float) -> None:
    """A car as tall as a fighter's shoulders drives past 1.6 m to one side of the pair, between it and one
    of the two side-on places: the shoulders are seen over its roof, so the camera stays (it must not swing
    round the pair for legs hidden: with the chest as the point to see, it swung 180 degrees at 8.6 m/s)."""
    tl = still_pair()
    tl.props = [moving_prop("CAR", CAR, (-25.0, lane), (25.0, lane), 8.0, 1.0, tl.fps, tl.frame_count)]
    m = measure(tl, ASPECT)
    assert m["all_hidden_frames"] == 0, m
    assert m["out_of_frame_frames"] == 0, m
    assert m["largest_eye_step_m"] < 0.25, m
    assert accelerations(tl).max() < 20.0


def test_a_car_through_the_pair_s_place() -> None:
    """The car's lane runs through the pair (as knockout's does at 32.6 s), who step out of it as it comes:
    the camera never stands in its path nor lets it hide them (each of them checked at its own time ahead)."""
    tl = still_pair()
    tl.props = [moving_prop("CAR", CAR, (-45.0, 0.0), (45.0, 0.0), 8.0, 0.0, tl.fps, tl.frame_count)]
    for c in tl.characters:  # (the pair steps back out of the lane as the car comes, as a solid world has it)
        k = np.arange(tl.frame_count) / tl.fps
        off = np.where((k > 4.0) & (k < 6.5), 1.4, 0.0).astype(np.float32)
        shift = np.stack([np.zeros_like(off), np.zeros_like(off), off], 1)  # world +z: floor south
        c.joints = c.joints + shift[:, None]
        c.capsules = c.capsules + shift[:, None, None]
    m = measure(tl, ASPECT)
    assert m["all_hidden_frames"] == 0, m
    assert m["largest_eye_step_m"] < 0.35, m


def test_the_goal_does_not_flip_sides_when_a_prop_hides_it_every_other_frame() -> None:
    """Cars on both sides, one after the other: the azimuth gains speed at a bounded rate, so a goal gone to the
    pair's other side starts the swing gently."""
    tl = still_pair()
    tl.props = [moving_prop("CAR", CAR, (-30.0, -1.6), (30.0, -1.6), 6.0, 0.5, tl.fps, tl.frame_count),
                moving_prop("VAN", CAR, (30.0, 1.8), (-30.0, 1.8), 6.0, 4.0, tl.fps, tl.frame_count)]
    m = measure(tl, ASPECT)
    assert m["all_hidden_frames"] <= 3, m  # (two vans each side at once, within 1.5 s: a moment hidden at most)
    assert accelerations(tl).max() < 20.0


def apart_pair(gap: float = 7.0, seconds: float = 6.0) -> Timeline:
    tl = circling_pair(seconds, gap=gap, turn=0.0)
    for c in tl.characters:
        c.actions = ()
    tl.events = []
    return tl


def stand_scale(tl: Timeline, f: int, i: int) -> float:
    pose = CameraPlanner(tl, ASPECT).poses(np.arange(tl.frame_count)).astype(float)[f]
    depth = -(tl.characters[i].joints[f, 0] - pose[:3, 3]) @ pose[:3, 2]
    return float(1.8 / (2 * depth * np.tan(np.radians(20.0))))


def test_a_pair_far_apart_is_framed_favouring_the_nearer() -> None:
    """Seven metres apart, side on, each fighter is 29 % of the frame tall; turned up to 40 degrees with the
    look point slid along their line, the nearer is at least 36 % and the farther still in the picture."""
    tl = apart_pair()
    m = measure(tl, ASPECT)
    assert m["out_of_frame_frames"] == 0, m
    f = tl.frame_count - 1
    scales = sorted(stand_scale(tl, f, i) for i in range(2))
    assert scales[1] >= 0.36, scales
    assert scales[0] >= 0.22, scales
    side = apart_pair()
    side.camera = (CameraDirective(0.0, "follow", ("HERO", "BRUTE"), viewpoint="side"),)  # asked for: side on
    s = sorted(stand_scale(side, f, i) for i in range(2))
    assert s[1] - s[0] < 0.02 and s[1] < 0.33, s


def test_a_pair_close_together_is_still_seen_side_on() -> None:
    tl = apart_pair(gap=1.2)
    f = tl.frame_count - 1
    s = [stand_scale(tl, f, i) for i in range(2)]
    assert abs(s[0] - s[1]) < 0.02
