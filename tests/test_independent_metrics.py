"""The independent measurement's own geometry, on cases worked by hand (tests/independent)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.independent import measure
from tests.independent.bvhread import parse
from tests.independent.geometry import (
    box_signed_distance,
    capsule_box_depth,
    capsule_depth,
    chain_fk,
    euler_matrix,
    point_segment_distance,
    quat_matrix,
    segment_segment_distance,
    world_to_box,
)


def test_parallel_capsules_at_known_distance():
    d = segment_segment_distance(np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([0.0, 1, 0]), np.array([1.0, 1, 0]))
    assert d == pytest.approx(1.0)
    # overlapping by 5 cm: radii 0.15 + 0.1, axes 0.2 apart
    dep = capsule_depth(np.array([0.0, 0, 0]), np.array([0.0, 1, 0]), 0.15, np.array([0.2, 0, 0]), np.array([0.2, 1, 0]), 0.1)
    assert dep == pytest.approx(0.05)


def test_crossing_and_end_to_end_segments():
    # an X seen from above, 0.5 apart in height: closest at the crossing
    d = segment_segment_distance(np.array([-1.0, 0, 0]), np.array([1.0, 0, 0]), np.array([0.0, 0.5, -1]), np.array([0.0, 0.5, 1]))
    assert d == pytest.approx(0.5)
    # collinear with a 0.3 gap between the ends
    d = segment_segment_distance(np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([1.3, 0, 0]), np.array([2.0, 0, 0]))
    assert d == pytest.approx(0.3)
    # a T: the end of one 0.2 from the middle of the other
    d = segment_segment_distance(np.array([0.0, 0, 0]), np.array([2.0, 0, 0]), np.array([1.0, 0.2, 0]), np.array([1.0, 3, 0]))
    assert d == pytest.approx(0.2)
    # points (zero-length capsules: spheres)
    d = segment_segment_distance(np.array([0.0, 0, 0]), np.array([0.0, 0, 0]), np.array([3.0, 4, 0]), np.array([3.0, 4, 0]))
    assert d == pytest.approx(5.0)


def test_segment_distance_against_brute_force():
    rng = np.random.default_rng(0)
    p1, q1, p2, q2 = (rng.normal(size=(60, 3)) for _ in range(4))
    q2[:10] = p2[:10] + 0.5 * (q1[:10] - p1[:10])  # some parallel pairs
    s = np.linspace(0, 1, 201)
    A = p1[:, None] + s[None, :, None] * (q1 - p1)[:, None]
    B = p2[:, None] + s[None, :, None] * (q2 - p2)[:, None]
    brute = np.linalg.norm(A[:, :, None] - B[:, None, :], axis=-1).min(axis=(1, 2))
    ours = segment_segment_distance(p1, q1, p2, q2)
    assert np.all(ours <= brute + 1e-9)
    assert np.allclose(ours, brute, atol=2e-2)
    assert point_segment_distance(np.array([0.5, 1.0, 0]), np.array([0.0, 0, 0]), np.array([1.0, 0, 0])) == pytest.approx(1.0)


def test_point_in_box_and_capsule_depth():
    half = np.array([2.0, 1.0, 0.75])
    assert box_signed_distance(np.zeros(3), half) == pytest.approx(-0.75)  # nearest face: the top
    assert box_signed_distance(np.array([0.0, 0.9, 0]), half) == pytest.approx(-0.1)
    assert box_signed_distance(np.array([3.0, 0, 0]), half) == pytest.approx(1.0)
    assert box_signed_distance(np.array([3.0, 2.0, 0]), half) == pytest.approx(np.sqrt(2.0))
    # a vertical capsule (radius 0.1) whose axis stands 0.3 inside the side face y = 1
    dep = capsule_box_depth(np.array([0.0, 0.7, -0.5]), np.array([0.0, 0.7, 0.5]), 0.1, half)
    assert dep == pytest.approx(0.4, abs=1e-6)
    # a capsule passing 0.05 outside a face touches nothing; one 0.05 from it with radius 0.1 sinks 5 cm
    assert capsule_box_depth(np.array([-1.0, 1.2, 0]), np.array([1.0, 1.2, 0]), 0.1, half) == pytest.approx(-0.1, abs=1e-6)
    assert capsule_box_depth(np.array([-1.0, 1.05, 0]), np.array([1.0, 1.05, 0]), 0.1, half) == pytest.approx(0.05, abs=1e-6)


def test_world_to_box_turns_with_the_heading():
    # a box centred at floor (10, 5), heading 90 deg (its length along floor +y), 1.5 m high
    world = np.array([10.0, 0.75, -7.0])  # floor (10, 7), 0.75 m up: 2 m along the box's length
    p = world_to_box(world, np.array([10.0, 5.0]), np.array(90.0), 1.5)
    assert p == pytest.approx([2.0, 0.0, 0.0], abs=1e-9)


def test_fk_of_a_two_joint_chain():
    parents = [-1, 0, 1]
    offsets = np.array([[0.0, 0, 0], [0.0, 1, 0], [0.0, 0.5, 0]])
    root = np.array([[1.0, 0, 0]])
    local = np.stack([euler_matrix("ZXY", np.array([[90.0, 0, 0], [0.0, 0, 0], [0.0, 0, 0]]))])  # (1, 3, 3, 3)
    pos = chain_fk(parents, offsets, root, local)
    # the root turned 90 deg about Z carries +Y onto -X
    assert pos[0, 1] == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
    assert pos[0, 2] == pytest.approx([-0.5, 0.0, 0.0], abs=1e-12)
    # the elbow bent 90 deg about X: the last bone turns from +Y to +Z (in the turned frame: +Z stays +Z)
    local2 = euler_matrix("ZXY", np.array([[[90.0, 0, 0], [0.0, 90, 0], [0.0, 0, 0]]]))
    pos2 = chain_fk(parents, offsets, root, local2)
    assert pos2[0, 2] == pytest.approx([0.0, 0.0, 0.5], abs=1e-12)
    # a quaternion of 90 deg about Z is the same matrix as the Euler angle
    q = np.array([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)])
    assert quat_matrix(q) == pytest.approx(euler_matrix("ZXY", np.array([90.0, 0, 0])), abs=1e-12)


def test_bvh_reader_and_channel_order():
    text = """HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
\tJOINT Arm
\t{
\t\tOFFSET 0 1 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 0.5 0
\t\t}
\t}
\tJOINT Leg
\t{
\t\tOFFSET 0 -1 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t}
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 0 0 0 0 0 0 0 0 0 0 0
1 2 3 90 0 0 0 0 0 0 0 0
"""
    b = parse(text)
    assert b.names == ["Hips", "Arm", "Leg"] and b.parents == [-1, 0, 0]
    pos = b.fk()
    assert pos[0, 1] == pytest.approx([0, 1, 0]) and pos[0, 2] == pytest.approx([0, -1, 0])
    assert pos[1, 0] == pytest.approx([1, 2, 3])
    assert pos[1, 1] == pytest.approx([0, 2, 3], abs=1e-12)  # +Y turned onto -X about Z
    assert pos[1, 2] == pytest.approx([2, 2, 3], abs=1e-12)


def _write_scene(tmp_path, gap: float):
    """A minimal plan output: two one-capsule characters side by side ``gap`` apart at the surface, a box prop."""
    F = 4
    r = 0.15
    caps0 = np.tile(np.array([[[0.0, 0.5, 0.0], [0.0, 1.5, 0.0]]]), (F, 1, 1, 1))
    caps1 = caps0.copy()
    caps1[..., 0] += 2 * r + gap
    arrays = {}
    chars = []
    for i, caps in enumerate((caps0, caps1)):
        joints = caps[:, 0, :, :]  # two joints: the ends of the capsule
        arrays[f"character{i}/capsules"] = caps.astype(np.float32)
        arrays[f"character{i}/joints"] = joints.astype(np.float32)
        arrays[f"character{i}/root_positions"] = joints[:, 0].astype(np.float32)
        arrays[f"character{i}/rotations"] = np.tile([1.0, 0, 0, 0], (F, 2, 1)).astype(np.float32)
        arrays[f"character{i}/visible"] = np.ones(F, bool)
        chars.append({"name": f"C{i}", "part_names": ["upper_torso"], "part_radii": [r], "library": "toy",
                      "skeleton": {"names": ["Hips", "Head"], "parents": [-1, 0], "offsets": [[0, 0, 0], [0, 1, 0]],
                                   "rotation_orders": ["ZXY", "ZXY"], "end_sites": []},
                      "actions": [{"start": 0.0, "end": 0.1, "action": "jab", "tags": ["jab", "attack"],
                                   "category": "attack", "forced": False, "cut": False, "root": [0, 0, 0]}],
                      "path": [], "team": None})
    # a box 1 m x 1 m x 1 m whose near face is 10 cm into C1's capsule (surface at x = 2r + gap + r)
    far = 3 * r + gap
    arrays["prop0/centres"] = np.tile([far - 0.1 + 0.5, 0.0], (F, 1)).astype(np.float32)
    arrays["prop0/headings"] = np.zeros(F, np.float32)
    data = {"format": "stagefight.timeline", "version": 1, "title": "toy", "source": "toy.story", "seed": 0, "fps": 30.0,
            "frame_count": F, "length": F / 30.0, "scenes": [], "camera": [], "characters": chars,
            "props": [{"name": "BOX", "size": [1.0, 1.0, 1.0], "colour": [0.5, 0.5, 0.5]}],
            "events": [{"time": 0.05, "kind": "hit", "who": "C0", "other": "C1", "detail": {}}],
            "metrics": {"characters": {}, "requirements": []}}
    (tmp_path / "timeline.json").write_text(json.dumps(data))
    np.savez(tmp_path / "timeline.npz", **arrays)
    return tmp_path


@pytest.mark.parametrize("gap, over2, over5", [(-0.03, 4, 0), (-0.06, 4, 4), (0.01, 0, 0)])
def test_measure_reads_a_hand_made_output(tmp_path, gap, over2, over5):
    m = measure(_write_scene(tmp_path, gap))
    pen = m["interpenetration"]
    assert pen["frames_over_2cm"] == over2 and pen["frames_over_5cm"] == over5
    if gap < 0:
        assert pen["deepest"]["depth_m"] == pytest.approx(-gap, abs=1e-4)
    assert m["contacts"]["events"][0]["depth_at_event_m"] == pytest.approx(-gap, abs=1e-4)
    assert m["props"]["frames_inside"] == 4
    assert m["props"]["deepest"]["depth_m"] == pytest.approx(0.1, abs=1e-4)
    assert m["props"]["deepest"]["who"] == "C1"
    assert m["bvh"]["C0"]["rotations"]["frames_over_1mm"] == 0
    assert m["blows"]["C0"]["thrown"] == 1 and m["blows"]["C0"]["landed"] == 1


def test_agrees_with_the_planners_segment_distance():
    """Two derivations, one answer: ours (critical point + edges) and the planner's (Ericson's clamping)."""
    from runtime.planner.geometry import segment_distance

    rng = np.random.default_rng(1)
    p1, q1, p2, q2 = (rng.normal(size=(2000, 3)) for _ in range(4))
    q1[:100] = p1[:100]                           # points
    q2[100:200] = p2[100:200] + (q1 - p1)[100:200]  # parallel
    assert np.allclose(segment_segment_distance(p1, q1, p2, q2), segment_distance(p1, q1, p2, q2), atol=1e-9)
