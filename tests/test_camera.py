"""The camera (runtime/render/camera.py) against the scene, without OpenGL: it never stands inside a
prop nor where props hide all its targets, it sees a blow from the side, it takes the story's
directions (distance, height, side, close-ups, from above, cuts), a crowd's whole-scene shot keeps
the fighters a sensible size, and it glides (no jumps without a cut) the same way every run.  The
measures are those of the issue-10 probe (tests/diagnostics/issue10_camera.py), which uses
tests/independent's geometry, not the camera's."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.compiled import CameraDirective
from runtime.render.camera import WHOLE_MIN_SHARE, YFOV, CameraPlanner
from runtime.render.sample import BLUE, RED, crowd_timeline, make_track, sample_timeline
from runtime.timeline import ActionRecord, BlowDetail, Event, PropTrack, Timeline
from tests.diagnostics.camera_framing import measure as framing
from tests.diagnostics.issue10_camera import measure

ASPECT = 16 / 9


def poses(tl: Timeline) -> np.ndarray:
    return CameraPlanner(tl, ASPECT).poses(np.arange(tl.frame_count)).astype(float)


def wall(name: str, centre: tuple[float, float], size: tuple[float, float, float], frames: int,
         heading: float = 0.0) -> PropTrack:
    return PropTrack(name, size, (0.5, 0.4, 0.3), np.tile(np.array(centre, np.float32), (frames, 1)),
                     np.full(frames, heading, np.float32))


def circling_pair(seconds: float = 8.0, fps: float = 30.0, gap: float = 0.45, turn: float = 0.6) -> Timeline:
    """Two boxers 45 cm apart (closer than the old camera's 0.57 m dead zone) turning about their middle
    at 0.6 rad/s, the red one attacking every 1.5 s; the blue one starts at the middle's west."""
    frames = int(seconds * fps)
    t = np.arange(frames) / fps
    ang = turn * t
    tracks = []
    for k, (name, colour) in enumerate((("HERO", BLUE), ("BRUTE", RED))):
        track = make_track(name, colour, [(0.0, 0.0), (0.01, 0.0)], fps, frames)
        sign = -1.0 if k == 0 else 1.0
        floor = np.stack([sign * gap / 2 * np.cos(ang), sign * gap / 2 * np.sin(ang)], 1)
        shift = np.stack([floor[:, 0], np.zeros(frames), -floor[:, 1]], 1) - track.joints[:, 0] * [1, 0, 1]
        track.joints = (track.joints + shift[:, None]).astype(np.float32)
        track.capsules = (track.capsules + shift[:, None, None]).astype(np.float32)
        if name == "BRUTE":
            track.actions = tuple(ActionRecord(s, s + 0.5, "jab_0", ("jab", "attack"), "attack")
                                  for s in np.arange(1.0, seconds - 0.5, 1.5))
        tracks.append(track)
    events = [Event(float(s + 0.35), "hit", "BRUTE", "HERO", BlowDetail(3.0, "head", 5.0, "jab_0", ""))
              for s in np.arange(1.0, seconds - 0.5, 1.5)]
    return Timeline(title="Circling", source="circling.story", seed=1, fps=fps, frame_count=frames,
                    length=seconds, camera=(CameraDirective(0.0, "follow", ("HERO", "BRUTE")),),
                    characters=tracks, events=events)


def test_blows_are_seen_from_the_side_when_the_fighters_stand_close_and_turn() -> None:
    m = measure(circling_pair(), ASPECT)
    assert len(m["blow_angles_deg"]) == 5
    assert min(m["blow_angles_deg"]) > 45.0, m
    assert min(m["min_angle_before_blows_deg"]) > 45.0, m  # turned side on before the blow, not as it lands
    assert m["largest_eye_step_m"] < 0.25


def test_a_wall_where_the_side_on_camera_would_stand() -> None:
    """A wall 4 m high along the fighters' south side, where the side-on camera would stand: it takes the
    other side, still side on."""
    tl = circling_pair(6.0, turn=0.0)
    tl.props = [wall("WALL", (0.0, -2.4), (12.0, 0.4, 4.0), tl.frame_count)]
    m = measure(tl, ASPECT)
    assert m["eye_inside_a_prop_frames"] == 0 and m["every_target_hidden_by_a_prop_frames"] == 0, m
    assert min(m["blow_angles_deg"]) > 60.0
    assert m["largest_eye_step_m"] < 0.25


def test_a_corridor_between_two_walls() -> None:
    """Walls 4 m high 2.4 m south and 2.6 m north of the fighters: no side-on place is clear at any
    distance that frames them, so the camera comes closer or turns along the corridor, never into a wall."""
    tl = circling_pair(6.0, turn=0.0)
    tl.props = [wall("WALL", (0.0, -2.4), (12.0, 0.4, 4.0), tl.frame_count),
                wall("FENCE", (0.0, 2.6), (12.0, 0.4, 4.0), tl.frame_count)]
    m = measure(tl, ASPECT)
    assert m["eye_inside_a_prop_frames"] == 0 and m["every_target_hidden_by_a_prop_frames"] == 0, m
    assert m["largest_eye_step_m"] < 0.25


def test_a_whole_scene_shot_behind_a_wall_comes_round_it() -> None:
    tl = crowd_timeline(4, 2.0)  # walkers in a 2 x 2 grid from (0, 0) to (3, 3); the wide shot looks from the south
    tl.props = [wall("WALL", (1.5, -6.0), (30.0, 0.5, 6.0), tl.frame_count)]
    m = measure(tl, ASPECT)
    assert m["eye_inside_a_prop_frames"] == 0 and m["every_target_hidden_by_a_prop_frames"] == 0, m


def test_a_car_driving_through_the_camera_s_place() -> None:
    """A moving prop: the camera is out of its way before it comes (the springs are warned 1.5 s ahead)."""
    from runtime.render.sample import moving_prop

    tl = circling_pair(6.0, turn=0.0)
    tl.props = [moving_prop("CAR", (4.5, 1.8, 2.5), (-20.0, -3.5), (20.0, -3.5), 10.0, 1.0, tl.fps, tl.frame_count)]
    tl.props += [moving_prop("VAN", (4.5, 1.8, 2.5), (20.0, 3.5), (-20.0, 3.5), 10.0, 1.0, tl.fps, tl.frame_count)]
    m = measure(tl, ASPECT)
    assert m["eye_inside_a_prop_frames"] == 0 and m["every_target_hidden_by_a_prop_frames"] == 0, m
    assert m["largest_eye_step_m"] < 0.4


# ---- directions ------------------------------------------------------------------


def first_two(tl: Timeline, f: int) -> tuple[np.ndarray, np.ndarray]:
    return tl.characters[0].joints[f, 0].astype(float), tl.characters[1].joints[f, 0].astype(float)


def directed(tl: Timeline, *directives: CameraDirective) -> np.ndarray:
    tl.camera = tuple(directives)
    return poses(tl)


def test_distance_height_and_sides() -> None:
    tl = circling_pair(3.0, turn=0.0)
    f = 45
    a, b = first_two(tl, f)
    mid = (a + b) / 2
    p = directed(tl, CameraDirective(0.0, "follow", ("HERO", "BRUTE"), distance=4.0, viewpoint="side"))
    eye = p[f, :3, 3]
    assert np.linalg.norm((eye - mid)[[0, 2]]) == pytest.approx(4.0 * np.cos(np.radians(22)), abs=0.05)
    line = (b - a)[[0, 2]] / np.linalg.norm((b - a)[[0, 2]])
    assert abs(np.dot(line, (eye - mid)[[0, 2]] / np.linalg.norm((eye - mid)[[0, 2]]))) < 0.05  # square to the line
    north = directed(tl, CameraDirective(0.0, "follow", ("HERO",), viewpoint="north"))[f, :3, 3]
    assert -north[2] > a[2] * -1 + 2.0  # floor y = -world z: well north of HERO
    above = directed(tl, CameraDirective(0.0, "follow", ("HERO", "BRUTE"), elevation="above"))[f]
    assert -above[1, 2] < -0.9  # looking steeply down: the view direction's y
    eye_level = directed(tl, CameraDirective(0.0, "follow", ("HERO",), elevation="eye level"))[f, :3, 3]
    assert eye_level[1] == pytest.approx(1.6, abs=0.05)
    high = directed(tl, CameraDirective(0.0, "follow", ("HERO",), height=3.0))[f, :3, 3]
    assert high[1] == pytest.approx(3.0, abs=0.05)
    low = directed(tl, CameraDirective(0.0, "follow", ("HERO",), elevation="below"))[f, :3, 3]
    assert low[1] == pytest.approx(0.45, abs=0.05)


def test_front_and_behind_are_the_first_target_s() -> None:
    tl = sample_timeline(3.0, 30.0)  # HERO walks east (+x) at first
    f = 10
    hero = tl.characters[0].joints[f, 0].astype(float)
    front = directed(tl, CameraDirective(0.0, "follow", ("HERO",), viewpoint="front"))[f, :3, 3]
    behind = directed(tl, CameraDirective(0.0, "follow", ("HERO",), viewpoint="behind"))[f, :3, 3]
    assert front[0] > hero[0] + 2.0 and behind[0] < hero[0] - 2.0


def test_a_close_up_frames_the_head_near() -> None:
    tl = circling_pair(3.0, turn=0.0)
    f = 45
    wide = directed(tl, CameraDirective(0.0, "follow", ("BRUTE",)))[f]
    close = directed(tl, CameraDirective(0.0, "follow", ("BRUTE",), shot="close-up"))[f]
    medium = directed(tl, CameraDirective(0.0, "follow", ("BRUTE",), shot="medium"))[f]
    head = tl.characters[1].capsules[f, 0].mean(0).astype(float)
    dist = {k: float(np.linalg.norm(p[:3, 3] - head)) for k, p in (("wide", wide), ("medium", medium), ("close", close))}
    assert dist["close"] < dist["medium"] < dist["wide"]
    assert dist["close"] < 2.0
    rel = (head - close[:3, 3]) @ close[:3, :3]  # the head near the middle of the frame
    assert abs(rel[1]) / -rel[2] < np.tan(YFOV / 2) * 0.3 and abs(rel[0]) / -rel[2] < np.tan(YFOV / 2) * 0.3


def test_a_cut_at_its_time() -> None:
    tl = circling_pair(4.0)
    p = directed(tl, CameraDirective(0.0, "follow", ("HERO", "BRUTE")),
                 CameraDirective(2.0, "follow", ("BRUTE",), shot="close-up"))
    cut = int(2.0 * tl.fps)
    steps = np.linalg.norm(np.diff(p[:, :3, 3], axis=0), axis=1)
    assert steps[cut - 1] > 1.0 and np.delete(steps, cut - 1).max() < 0.25


def test_a_crowd_s_whole_scene_keeps_the_fighters_a_sensible_size() -> None:
    tl = crowd_timeline(100, 1.0)  # 10 x 10 walkers 2 m apart: 18 m across, every one in the picture
    m = framing(tl, ASPECT)
    assert m["out_of_frame_frames"] == 0 and m["median_median"] >= WHOLE_MIN_SHARE, m
    far = crowd_timeline(16, 1.0)
    for i, c in enumerate(far.characters):  # four groups of four, 40 m apart
        shift = np.array([40.0 * (i // 4 % 2), 0.0, -40.0 * (i // 8)], np.float32)
        c.joints = c.joints + shift
        c.capsules = c.capsules + shift
    for t in (tl, far):
        p = poses(t)
        f = t.frame_count // 2
        pts = np.stack([c.joints[f, 0] for c in t.characters]).astype(float)
        rel = (pts - p[f, :3, 3]) @ p[f, :3, :3]
        seen = (np.abs(rel[:, 1]) <= -rel[:, 2] * np.tan(YFOV / 2)) & (np.abs(rel[:, 0]) <= -rel[:, 2] * np.tan(YFOV / 2) * ASPECT)
        assert seen.sum() >= 4
        assert np.sort(-rel[seen, 2])[3] < 18.0  # a fighter is ~14 % of the frame tall or more


def test_the_same_poses_every_run() -> None:
    tl = circling_pair(3.0)
    tl.props = [wall("WALL", (0.0, -2.4), (12.0, 0.4, 4.0), tl.frame_count)]
    assert np.array_equal(poses(tl), poses(tl))


@pytest.mark.slow
def test_knockout_is_seen_from_the_side_and_never_from_inside_the_car(tmp_path) -> None:
    """The demo, planned: the blows of 30-32 s from the side, the camera never inside the car (it was
    along the line for 83 frames, every blow of that stretch hidden behind HERO)."""
    import subprocess
    import sys

    subprocess.run([sys.executable, "-m", "runtime.cli", "plan", "stories/knockout.story", "-o", str(tmp_path),
                    "--jobs", "1"], check=True, capture_output=True)
    tl = Timeline.load(tmp_path / "timeline.json")
    m = measure(tl, ASPECT)
    assert m["eye_inside_a_prop_frames"] == 0
    assert m["every_target_hidden_by_a_prop_frames"] == 0
    # Along the line only while the car throws the two fighters apart, in opposite directions (the
    # line between them swings round faster than any camera should): never when a blow is coming.
    thrown = [e.time for e in tl.events if e.kind == "prop_collision"]
    # (from a tenth of a second before the car strikes: with every part solid the fighters stand a little
    # differently when it comes, and the line may start to swing the frame before the first is met)
    # ... and while both lie and get up from it no blow can come: a span along the line starts at a
    # collision and no attack begins in it or in the half second after it.
    attacks = [a.start for c in tl.characters for a in c.actions if a.category == "attack"]
    # (or up to 0.6 s before it, while the two walk side by side into the car with no blow coming: the
    # planned fighters of session 5, on time at their last check point, met it 0.5 s after such a span began)
    for a, b in m["along_spans"]:
        assert any(t - 0.6 <= a <= t + 1.0 for t in thrown), (a, b, thrown)
        assert not [s for s in attacks if a - 0.5 <= s <= b + 0.5], (a, b)
    assert m["hits_seen_along_the_line"] == []
    assert min(m["blow_angles_deg"]) > 45.0
    # measured from outside (tests/diagnostics/camera_framing.py): the car never hides both fighters (it did
    # at 32.77-32.87 s) and both are always in the picture.  While they fight, the taller of the two fills
    # at least 33 % of the frame in 90 % of frames (0.40-0.45 on this plan).  Once the car has thrown them
    # apart (7.0-8.4 m on this plan, walking on apart to their check points) the shot must hold both, so
    # the nearer is smaller: it is framed closer than side on (SPREAD_TURN), at least a quarter of the
    # frame (0.275 at the 10th percentile on this plan; the whole scene 0.307, where it was 0.323 before).
    f = framing(tl, ASPECT)
    assert f["all_hidden_frames"] == 0 and f["out_of_frame_frames"] == 0, f
    before = framing(tl, ASPECT, t1=min(thrown))
    assert before["tallest_p10"] >= 0.33, before
    after = framing(tl, ASPECT, t0=min(thrown) + 1.5)
    assert after["tallest_p10"] >= 0.25, after


def pairs_in_a_row(gap: float, pairs: int = 4, seconds: float = 4.0, fps: float = 30.0) -> Timeline:
    """``pairs`` pairs 1.2 m apart in a row along the floor's x, their middles ``gap`` m apart, on the spot."""
    frames = int(seconds * fps)
    tracks = []
    for k in range(pairs):
        for j, dx in enumerate((-0.6, 0.6)):
            x = gap * (k - (pairs - 1) / 2) + dx
            tracks.append(make_track(f"P{k}{j}", (BLUE, RED)[j], [(x, 0.0), (x + 0.01, 0.0)], fps, frames, speed=0.2))
    return Timeline(title="Row", source="row.story", seed=1, fps=fps, frame_count=frames, length=seconds,
                    camera=(CameraDirective(0.0, "whole"),), characters=tracks)


def test_a_small_crowd_s_whole_scene_frames_everyone_large() -> None:
    """Eight walkers in a grid (6 x 4 m) fill the picture: every one in it in every frame and the median one at
    least 35 % of its height (the old fixed shot from the south: 25.8 %); four pairs in a row 6 m apart (19 m
    long) are all in the picture (the old shot cut them at its 16 m cap in every frame), and the shot glides."""
    m = framing(crowd_timeline(8, 4.0), ASPECT)
    assert m["out_of_frame_frames"] == 0 and m["median_median"] >= 0.35 and m["median_p10"] >= 0.33, m
    assert m["largest_eye_step_m"] < 0.1, m
    row = framing(pairs_in_a_row(6.0), ASPECT)
    assert row["out_of_frame_frames"] == 0 and row["median_median"] >= 0.18, row


def test_the_whole_scene_takes_its_side_and_height_from_the_story() -> None:
    tl = crowd_timeline(8, 2.0)
    tl.camera = (CameraDirective(0.0, "whole", viewpoint="north", elevation="above"),)
    p = poses(tl)
    centre = np.mean([c.joints[0, 0] for c in tl.characters], axis=0)
    eye = p[0, :3, 3]
    look = -p[0, :3, 2]  # the camera looks down its -Z
    assert eye[2] < centre[2] and abs(look[0]) < 1e-6  # on the north side (world -Z), looking due south
    assert abs(np.degrees(np.arcsin(-look[1])) - 70.0) < 1.0  # from above
    assert framing(tl, ASPECT)["out_of_frame_frames"] == 0


def test_a_whole_scene_in_a_walled_yard_never_stands_in_or_behind_a_wall() -> None:
    """Eight walkers (0-6 x 0-4 m) in a yard walled on three sides 2 m from them, the walls higher than the
    camera's low views: the whole shot's best view must come from the open side or from above."""
    tl = crowd_timeline(8, 3.0)
    F = tl.frame_count
    tl.props = [wall("NORTH", (3.0, 6.0), (14.0, 0.4, 5.0), F), wall("SOUTH", (3.0, -2.0), (14.0, 0.4, 5.0), F),
                wall("WEST", (-2.0, 2.0), (0.4, 8.0, 5.0), F)]
    m = measure(tl, ASPECT)
    assert m["eye_inside_a_prop_frames"] == 0 and m["every_target_hidden_by_a_prop_frames"] == 0, m
    f = framing(tl, ASPECT)
    assert f["all_hidden_frames"] == 0 and f["out_of_frame_frames"] == 0, f
