"""runtime.render.geometry, camera and caption: what is drawn and from where, without OpenGL."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.compiled import CameraDirective
from runtime.render.camera import YFOV, CameraPlanner, Spring
from runtime.render.caption import Caption, time_code
from runtime.render.geometry import SceneLayout, capsule_matrices, floor_matrices, unit_box, unit_capsule
from runtime.render.sample import crowd_timeline, sample_timeline


def shader_capsule(m: np.ndarray) -> np.ndarray:
    """What the vertex shader does to the unit capsule for instance matrix ``m``."""
    shape = unit_capsule()
    p = shape.positions.astype(float).copy()
    half = m[3, 1]
    p[:, 1] += np.sign(p[:, 1]) * half
    return p @ m[:3, :3].T + m[:3, 3]


def segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    t = np.clip((p - a) @ d / max(d @ d, 1e-12), 0, 1)
    return np.linalg.norm(p - (a + t[:, None] * d), axis=1)


@pytest.mark.parametrize("a,b,r", [((0, 1, 0), (0.3, 1.4, -0.2), 0.05), ((1, 0, 2), (1, 0, 2.5), 0.1),
                                   ((0, 0, 0), (0, -0.4, 0), 0.07), ((2, 1, 1), (2, 1, 1), 0.1)])
def test_capsule_instance_is_the_capsule_between_its_ends(a, b, r) -> None:  # type: ignore[no-untyped-def]
    ends = np.array([[a, b]], float)
    m = capsule_matrices(ends, np.array([r]))[0]
    pts = shader_capsule(m)
    dist = segment_distance(pts, ends[0, 0], ends[0, 1])
    assert np.allclose(dist, r, atol=2e-4 + 1e-3 * r)  # every surface point is one radius from the bone
    axis = ends[0, 1] - ends[0, 0]
    if np.linalg.norm(axis) > 0:
        u = axis / np.linalg.norm(axis)
        s = (pts - ends[0, 0]) @ u
        assert s.min() == pytest.approx(-r, abs=1e-3) and s.max() == pytest.approx(np.linalg.norm(axis) + r, abs=1e-3)


def test_hidden_capsules_collapse() -> None:
    m = capsule_matrices(np.ones((2, 2, 3)), np.array([0.1, 0.1]), np.array([True, False]))
    assert np.abs(m[1]).max() == 0 and np.abs(m[0]).max() > 0


def test_floor_box_heading_and_size() -> None:
    m = floor_matrices(np.array([[2.0, 3.0]]), np.array([90.0]), np.array([[4.0, 2.0, 1.5]]), 0.0)[0]
    corners = unit_box().positions @ m[:3, :3].T + m[:3, 3]
    # heading 90 deg: length along floor +y (world -z), width along x, bottom on the floor
    assert np.ptp(corners[:, 2]) == pytest.approx(4.0) and np.ptp(corners[:, 0]) == pytest.approx(2.0)
    assert corners[:, 1].min() == pytest.approx(0.0) and corners[:, 1].max() == pytest.approx(1.5)
    assert corners[:, [0, 2]].mean(0) == pytest.approx([2.0, -3.0])
    assert np.linalg.det(m[:3, :3]) > 0  # keeps the winding: back faces stay culled


def test_layout_instances_keep_their_counts_and_mark_reached_points() -> None:
    tl = sample_timeline(2.0, 15.0)
    tl.characters[1].visible[:5] = False
    layout = SceneLayout(tl)
    dyn = {layer.key: len(layer.poses) for layer in layout.layers if layer.dynamic}
    for f in (0, 10, tl.frame_count - 1, tl.frame_count + 5):
        inst = layout.instances(f)
        assert {k: len(v) for k, v in inst.items()} == dyn
    shadows = layout.instances(0)["shadows"]
    assert np.abs(shadows[1]).max() == 0 and np.abs(layout.instances(6)["shadows"][1]).max() > 0
    hero = tl.characters[0]
    cp = hero.path[0]
    before = layout.instances(int(cp.reached * tl.fps) - 1)["reached0"]
    after = layout.instances(int(np.ceil(cp.reached * tl.fps)) + 1)["reached0"]
    assert np.abs(before[0]).max() == 0 and np.abs(after[0]).max() > 0
    x0, y0, x1, y1 = layout.bounds
    assert x0 <= -1 and y0 <= -1 and x1 >= 5 and y1 >= 4


def test_crowd_uses_coarse_capsules() -> None:
    shapes = {layer.shape for layer in SceneLayout(crowd_timeline(12, 0.2)).layers}
    assert "capsule-low" in shapes and "capsule" not in shapes


# ---- camera --------------------------------------------------------------


def test_spring_reaches_without_overshoot() -> None:
    s = Spring(3.0)
    x, v = np.array(0.0), np.array(0.0)
    seen = []
    for _ in range(120):
        x, v = s.step(x, v, np.array(1.0), 1 / 30)
        seen.append(float(x))
    assert max(seen) <= 1.0 + 1e-9 and seen[-1] == pytest.approx(1.0, abs=1e-3)
    assert all(b >= a - 1e-12 for a, b in zip(seen, seen[1:]))


def in_view(pose: np.ndarray, points: np.ndarray, aspect: float) -> np.ndarray:
    rel = (points - pose[:3, 3]) @ pose[:3, :3]  # camera coordinates
    depth = -rel[:, 2]
    ty = np.tan(YFOV / 2)
    return (depth > 0) & (np.abs(rel[:, 1]) <= depth * ty) & (np.abs(rel[:, 0]) <= depth * ty * aspect)


def test_follow_keeps_both_fighters_framed() -> None:
    tl = sample_timeline(4.0, 30.0)
    tl.camera = (CameraDirective(0.0, "follow", ("HERO", "BRUTE")),)
    poses = CameraPlanner(tl, 16 / 9).poses(np.arange(tl.frame_count))
    for f in range(0, tl.frame_count, 3):
        heads = np.stack([c.capsules[f, 0, 1] for c in tl.characters])
        feet = np.stack([c.capsules[f, 11, 1] for c in tl.characters])
        assert in_view(poses[f], np.concatenate([heads, feet]), 16 / 9).all(), f
    steps = np.linalg.norm(np.diff(poses[:, :3, 3], axis=0), axis=1)
    assert steps.max() < 0.25  # glides: no jumps between frames without a cut


def test_whole_fits_everyone_and_cuts_at_its_start() -> None:
    tl = crowd_timeline(9, 1.0)
    tl.camera = (CameraDirective(0.0, "follow", ("C1",)), CameraDirective(0.5, "whole"))
    poses = CameraPlanner(tl, 16 / 9).poses(np.arange(tl.frame_count))
    cut = int(0.5 * tl.fps)
    assert np.linalg.norm(poses[cut, :3, 3] - poses[cut - 1, :3, 3]) > 1.0
    assert np.abs(poses[cut:, :3, 3] - poses[cut, :3, 3]).max() < 0.05  # walkers on the spot: the shot holds
    for f in (cut, tl.frame_count - 1):
        pts = np.concatenate([c.capsules[f, :, 1] for c in tl.characters])
        assert in_view(poses[f], pts, 16 / 9).all()


def test_before_the_first_directive_the_camera_follows_everyone() -> None:
    """A story whose first CAMERA beat comes in a later scene still shows its fighters before then."""
    tl = crowd_timeline(4, 1.0)
    tl.camera = (CameraDirective(0.5, "whole"),)
    poses = CameraPlanner(tl, 16 / 9).poses(np.arange(tl.frame_count))
    for f in range(0, int(0.5 * tl.fps), 3):
        pts = np.concatenate([c.capsules[f, :, 1] for c in tl.characters])
        assert in_view(poses[f], pts, 16 / 9).all(), f


def test_orbit_circles_at_its_radius_and_default_follows_everyone() -> None:
    tl = sample_timeline(2.0, 15.0)
    tl.camera = (CameraDirective(0.0, "orbit", center=(1.0, 2.0), distance=5.0),)
    poses = CameraPlanner(tl, 1.5).poses(np.arange(tl.frame_count))
    centre = np.array([1.0, 0.9, -2.0])
    assert np.allclose(np.linalg.norm(poses[:, :3, 3] - centre, axis=1), 5.0, atol=1e-4)
    tl.camera = ()
    planner = CameraPlanner(tl, 1.5)
    assert planner.directives[0].mode == "follow"
    assert np.isfinite(planner.poses(np.arange(tl.frame_count))).all()


# ---- caption -------------------------------------------------------------


def test_time_code() -> None:
    assert time_code(0) == "0:00.00"
    assert time_code(72.456) == "1:12.46"


def test_caption_draws_text_on_the_band_only() -> None:
    tl = sample_timeline(1.0)
    frame = np.full((180, 320, 3), 128, np.uint8)
    Caption(tl, 320, 180).apply(frame, 0.5)
    assert (frame[:140] == 128).all()  # above the band: untouched
    band = frame[-12:]
    assert band.max() > 200 and band.min() < 80  # white text on a darkened band


def test_sword_is_drawn_in_steel() -> None:
    from runtime.render.geometry import STEEL
    from runtime.render.sample import make_track

    tl = sample_timeline(0.5, 10.0)
    tl.characters[1] = make_track("ENEMY", (0.1, 0.6, 0.2), [(1.2, 0.0), (2.0, 0.0)], tl.fps, tl.frame_count, sword=True)
    layout = SceneLayout(tl)
    steel = [layer for layer in layout.layers if layer.colour == STEEL]
    assert len(steel) == 1 and len(steel[0].poses) == 1
    blade = tl.characters[1].capsules[0, -1]
    assert np.linalg.norm(blade[1] - blade[0]) == pytest.approx(0.9, abs=0.01)
