"""The action-level motion graph: pose grouping, dead-end pruning, strongly connected components."""

from __future__ import annotations

import networkx as nx
import numpy as np

from runtime.motion.graph import (
    POSE_THRESHOLD,
    VELOCITY_WEIGHT,
    group_poses,
    plan_graph,
    pose_distances,
    pose_features,
    to_networkx,
)
from tests.motionkit import small_library


def _pose(x: float, joints: int = 4) -> np.ndarray:
    """(2, J, 3) features of a pose whose joints all sit at height ``x`` (distances are |x - x'|)."""
    f = np.zeros((2, joints, 3))
    f[0, :, 2] = x
    return f


def test_pose_features_are_root_relative() -> None:
    joints = np.zeros((3, 2, 3))
    joints[:, 1] = [1.0, 0.0, 1.0]
    root = np.zeros((3, 3))
    moved = joints + np.array([2.0, 3.0, 0.0])
    moved_root = root + np.array([2.0, 3.0, 0.0])
    assert np.allclose(pose_features(joints, root, 0, 60.0), pose_features(moved, moved_root, 0, 60.0))
    # turned by 90 degrees: the joint in front of the root stays in front
    turned = joints.copy()
    turned[:, 1] = [0.0, 1.0, 1.0]
    turned_root = root.copy()
    turned_root[:, 2] = np.pi / 2
    assert np.allclose(pose_features(joints, root, -1, 60.0), pose_features(turned, turned_root, -1, 60.0), atol=1e-12)


def test_pose_distance_counts_velocity() -> None:
    a = _pose(0.0)
    b = _pose(0.0)
    b[1, :, 0] = 1.0  # every joint moving at 1 m/s
    d = pose_distances(np.stack([a, b]))
    assert np.isclose(d[0, 1], VELOCITY_WEIGHT) and d[0, 0] == 0


def test_average_linkage_groups() -> None:
    xs = [0.0, 0.01, 0.02, 0.5, 0.51, 1.0]
    d = pose_distances(np.stack([_pose(x) for x in xs]))
    labels = group_poses(d, 0.05)
    assert labels[0] == labels[1] == labels[2]
    assert labels[3] == labels[4] != labels[0]
    assert len(set(labels.tolist())) == 3


def test_a_dead_end_joins_a_near_node_or_is_dropped() -> None:
    # guard -> guard (choosable), guard -> lying (fall, forced), lying -> ? nothing starts there
    starts = np.stack([_pose(0.0), _pose(0.0), _pose(0.3)])
    ends = np.stack([_pose(0.0), _pose(0.3), _pose(0.0)])
    choosable = [True, False, True]
    plan = plan_graph(starts, ends, choosable, threshold=0.05)
    assert plan.keep.all() and plan.nodes == 2 and not plan.dropped
    # without the get-up the fall ends in a dead end far from anything: dropped
    plan = plan_graph(starts[:2], ends[:2], choosable[:2], threshold=0.05)
    assert plan.keep.tolist() == [True, False] and 1 in plan.dropped
    # a dead end close to a node with a way out joins it
    plan = plan_graph(np.stack([_pose(0.0), _pose(0.0)]), np.stack([_pose(0.0), _pose(0.07)]), [True, True],
                      threshold=0.05)
    assert plan.keep.all() and plan.nodes == 1 and plan.joined


def test_unreachable_actions_are_reported_and_dropped() -> None:
    # a main loop 0 <-> 1 of three actions and a detached loop 5 <-> 6 of two: the small one is dropped
    s = [5.0, 6.0, 0.0, 1.0, 0.0]
    e = [6.0, 5.0, 1.0, 0.0, 1.0]
    plan = plan_graph(np.stack([_pose(x) for x in s]), np.stack([_pose(x) for x in e]), [True] * 5, threshold=0.05)
    assert plan.keep.tolist() == [False, False, True, True, True]
    assert plan.components == [(2, 3), (2, 2)]
    assert any("dropped" in w for w in plan.warnings)


def test_tiny_libraries_join_dead_ends_at_any_distance() -> None:
    # one action, its end far from its start: keep it by joining, with a warning
    plan = plan_graph(np.stack([_pose(0.0)]), np.stack([_pose(1.0)]), [True], threshold=0.05)
    assert plan.keep.all() and plan.nodes == 1
    assert any("seldom recur" in w for w in plan.warnings)


def test_library_graph_is_one_component_with_metadata() -> None:
    lib = small_library("boxing")
    g = lib.graph
    assert isinstance(g, nx.MultiDiGraph)
    sccs = list(nx.strongly_connected_components(g))
    assert len(sccs) == 1
    a = lib.actions[3]
    data = g.get_edge_data(a.start_node, a.end_node)[a.index]
    assert data["name"] == a.name and data["tags"] == a.tags and data["frames"] == a.frames
    assert data["capsules"].shape == (a.frames, len(lib.parts), 2, 3)
    assert np.shares_memory(data["capsules"], lib.capsules)  # a view, ready for batched transforms
    # node 0 is the one most choosable actions leave
    outs = [g.nodes[n]["choosable_out"] for n in sorted(g.nodes)]
    assert outs == sorted(outs, reverse=True)
    assert to_networkx(lib).number_of_edges() == len(lib.actions)
    assert lib.meta["graph_groups"] >= g.number_of_nodes()


def test_threshold_is_documented_in_metres() -> None:
    assert 0.01 < POSE_THRESHOLD <= 0.2
