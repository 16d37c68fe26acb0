"""Compiling sessions into a MotionLibrary: action frames, pooled arrays, annotations, speeds, amending."""

from __future__ import annotations

import numpy as np
import pytest

from runtime.errors import LibraryError
from runtime.motion import rotations as R
from runtime.motion.annotations import ActionAnnotation
from runtime.motion.build import amend, build_library, guess_vocabulary
from runtime.motion.skeleton import fk, world_to_floor
from runtime.motion.vocabulary import BUILTIN, FORCED_ONLY
from tests.motionkit import short_session, small_library


@pytest.mark.parametrize("library", ["boxing", "sword", "running"])
def test_pooled_arrays_follow_the_contract(library: str) -> None:
    lib = small_library(library)
    A = len(lib.actions)
    assert A >= 20 and lib.fps == 60.0
    rows = int(lib.offsets[-1])
    assert lib.offsets[0] == 0 and np.all(np.diff(lib.offsets) >= 2)
    P, J = len(lib.parts), lib.skeleton.joint_count
    assert lib.root.shape == (rows, 3) and lib.capsules.shape == (rows, P, 2, 3)
    assert lib.joints.shape == (rows, J, 3) and lib.rotations.shape == (rows, J, 4)
    assert lib.root_height.shape == (rows,)
    for arr in (lib.root, lib.capsules, lib.joints, lib.rotations, lib.root_height):
        assert arr.dtype == np.float32 and np.isfinite(arr).all()
    starts = lib.offsets[:-1]
    # every action starts at the origin of its own frame, facing +u
    assert np.abs(lib.root[starts]).max() < 1e-5
    assert np.abs(lib.joints[starts, 0, :2]).max() < 1e-5
    for a in lib.actions:
        r = lib.rows(a.index)
        assert a.frames == r.stop - r.start
        assert np.allclose(a.displacement, lib.root[r.stop - 1, :2], atol=1e-4)
        assert abs(a.turn - lib.root[r.stop - 1, 2]) < 1e-4
        assert a.tags[0] == a.base and a.tags[1] == a.category == BUILTIN[library][a.base]
    if library == "sword":
        assert "sword" in lib.part_names


def test_placing_an_action_rebuilds_its_joints() -> None:
    """Root (u, v, heading), root height and the re-expressed root rotation place the body exactly where
    the pooled joints say (placed at the origin with heading 0, floor = (u, v))."""
    lib = small_library("boxing")
    for a in lib.actions[::7]:
        r = lib.rows(a.index)
        root_uv = lib.root[r, :2].astype(float)
        world_root = np.stack([root_uv[:, 0], lib.root_height[r], -root_uv[:, 1]], axis=1)
        pos, _ = fk(lib.skeleton, world_root, R.normalize(lib.rotations[r].astype(float)))
        floor = world_to_floor(pos)
        assert np.abs(floor - lib.joints[r, :, :2]).max() < 2e-3
        assert np.abs(pos[..., 1] - lib.joints[r, :, 2]).max() < 2e-3


def test_consecutive_actions_share_their_boundary_pose() -> None:
    lib = small_library("boxing")
    motion, records = short_session("boxing")
    assert [a.source for a in lib.actions][:2] == [f"{motion.name}:{r.start}-{r.end}" for r in records[:2]]
    for a, b in zip(lib.actions[:-1], lib.actions[1:]):
        if a.source.split(":")[1].split("-")[1] == b.source.split(":")[1].split("-")[0]:
            assert a.end_node == b.start_node
            last = lib.joints[lib.rows(a.index).stop - 1]
            first = lib.joints[lib.rows(b.index).start]
            # the same frame seen from two action frames: equal root-relative heights
            assert np.allclose(last[:, 2], first[:, 2], atol=1e-5)


def test_attacks_and_defences_are_annotated() -> None:
    lib = small_library("boxing")
    attacks = [a for a in lib.actions if a.category == "attack"]
    defences = [a for a in lib.actions if a.category == "defence"]
    assert attacks and defences
    for a in attacks:
        t = a.attack
        assert t is not None
        side = "left" if "left" in a.tags else "right"
        assert t.striking_part == (f"{side}_foot" if a.base == "kick" else f"{side}_hand")
        assert 0 <= t.active[0] < t.active[1] <= a.frames
        assert t.impact_speed > 1.0 and t.reach > 0.2
        assert t.targets and t.directions
    for d in defences:
        assert d.defence is not None and d.defence.positions and d.defence.directions
    duck = next(d for d in defences if d.base == "duck")
    assert duck.defence.positions == ("head", "upper_torso")
    assert lib.table and all(0 < s <= 1 for s in lib.table.values())
    assert all(lib.actions[d].defence and lib.actions[a].attack for d, a in lib.table)
    assert lib.attack_range == 1.2 and lib.defence_range == 3.0  # ATTACK_RANGE 1.2 m since issue 11 (paper: 1 m)


def test_sword_attacks_strike_with_the_blade_and_reach_farther() -> None:
    lib = small_library("sword")
    attacks = [a for a in lib.actions if a.attack is not None]
    assert attacks and all(a.attack.striking_part == "sword" for a in attacks)
    assert lib.attack_range > 1.0


def test_top_speed_is_the_fastest_locomotion() -> None:
    boxing, running = small_library("boxing"), small_library("running")
    assert 0.3 < boxing.top_speed < 2.0
    assert running.top_speed > 4.0  # sprints
    fastest = max((np.hypot(*a.displacement) / ((a.frames - 1) / 60.0), a.base) for a in running.actions
                  if a.category == "transition")
    assert abs(fastest[0] - running.top_speed) < 1e-3


def test_graph_nodes_all_have_a_choosable_exit() -> None:
    for library in ("boxing", "sword", "running"):
        lib = small_library(library)
        ends = {a.end_node for a in lib.actions}
        choosable = {a.start_node for a in lib.actions if a.base not in FORCED_ONLY}
        assert ends <= choosable, library
        nodes = {a.start_node for a in lib.actions} | ends
        assert nodes == set(range(len(nodes)))
        assert lib.graph.number_of_edges() == len(lib.actions)


def test_amend_lays_manual_actions_over_a_stretch() -> None:
    analysed = [ActionAnnotation(0, 50, "guard", "transition"), ActionAnnotation(50, 90, "jab", "attack"),
                ActionAnnotation(90, 150, "guard", "transition")]
    manual = [ActionAnnotation(60, 80, "hook", "attack", ("left",)), ActionAnnotation(80, 120, "duck", "defence")]
    out = amend(analysed, manual)
    assert [(a.start, a.end, a.base) for a in out] == [(0, 50, "guard"), (50, 60, "jab"), (60, 80, "hook"),
                                                       (80, 120, "duck"), (120, 150, "guard")]
    assert amend(analysed, []) == analysed


def test_partial_annotations_amend_the_analysis() -> None:
    motion, records = short_session("boxing")
    stretch = [r for r in records[3:6]]
    relabelled = [ActionAnnotation(r.start, r.end, "duck", "defence") for r in stretch]
    lib = build_library("boxing", [motion], [relabelled])
    got = {a.source.split(":")[1]: a.base for a in lib.actions}
    for r in relabelled:
        assert got[f"{r.start}-{r.end}"] == "duck"
    assert len(lib.actions) >= len(records) - 3


def test_sessions_must_share_a_skeleton() -> None:
    box, _ = short_session("boxing")
    sword, _ = short_session("sword")
    with pytest.raises(LibraryError, match="takes of different skeletons"):
        build_library("mixed", [box, sword], [None, None])


def test_vocabulary_guess() -> None:
    box, _ = short_session("boxing")
    from runtime.motion.bodyparts import map_body_parts

    parts = map_body_parts(box.skeleton)
    assert guess_vocabulary("boxing", [box], parts) == "boxing"
    assert guess_vocabulary("cmu_sword", [box], parts) == "sword"
    assert guess_vocabulary("mine", [box], parts, ["02_03_run.bvh"]) == "running"
    assert guess_vocabulary("mine", [box], parts) == "boxing"


def test_a_gait_cycle_also_gives_its_half_steps(monkeypatch: pytest.MonkeyPatch) -> None:
    """``build.half_steps``: a forward gait cycle (left touchdown to left touchdown) is cut again at the right
    foot's touchdown nearest its middle, into two steps offered beside it; a side walk's cycle, a guard and
    a half that travels too little give none."""
    from types import SimpleNamespace

    from runtime.motion import build

    monkeypatch.setattr(build, "classify", lambda sig, pieces, voc: [ActionAnnotation(s, e, "walk", "transition", ())
                                                                     for s, e in pieces])
    F, fps = 300, 60.0
    planted = np.zeros((F, 2), bool)
    for t in (60, 100, 230):  # right touchdowns (each held 10 frames)
        planted[t:t + 10, 1] = True
    pos = np.zeros((F, 1, 3))
    pos[:, 0, 0] = np.r_[np.linspace(0.0, 1.4, 130), np.full(F - 130, 1.4)]  # 1.4 m over the first cycle
    sig = SimpleNamespace(fps=fps, frames=F, size=1.0, planted=planted, positions=pos)
    cycle = ActionAnnotation(0, 129, "walk", "transition", ())
    side = ActionAnnotation(0, 129, "walk", "transition", ("left",))  # the same stretch, walked sideways
    still = ActionAnnotation(200, 299, "walk", "transition", ())  # a right touchdown, but no travel
    guard = ActionAnnotation(0, 129, "guard", "transition", ())
    got = build.half_steps(sig, [cycle, side, still, guard], "boxing")  # type: ignore[arg-type]
    assert [(a.start, a.end) for a in got] == [(0, 60), (60, 129)]  # 60 is nearer the middle than 100 (0.65, 0.75 m)
