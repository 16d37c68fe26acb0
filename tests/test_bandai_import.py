"""Real capture of one performer (Bandai Namco Research's dataset, eight takes in ../shared/data/bandai; CC
BY-NC 4.0, test data only, never copied into the project) becomes a library two characters fight with
(issue 12).  Skips when the takes are absent.  Our ground-truth annotations of the takes are in
tests/data/bandai (ours, shipped; written by eye from stick figures and limb speeds)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from runtime import cli
from runtime.errors import LibraryError
from runtime.motion import analyzer, bvh
from runtime.motion.annotations import read_resampled
from runtime.motion.bodyparts import map_body_parts
from runtime.motion.build import FPS, merge_takes
from runtime.motion.libraries import import_library
from runtime.motion.signals import THRESHOLDS, Thresholds, facing_calibration, signals
from runtime.motion.skeleton import forward_kinematics
from runtime.motion.vocabulary import FORCED_ONLY
from tests.test_bvh_blender import BLENDER, blender_import

DATA = Path(__file__).resolve().parent / "data" / "bandai"
QUIET = lambda _m: None  # noqa: E731
FIGHT = ("punch", "kick", "walk", "walk-back", "walk-left", "walk-right", "dash")


def takes(d: Path, which: tuple[str, ...] | None = None) -> list[Path]:
    files = sorted(d.glob("*_normal_001.bvh"))
    return [f for f in files if which is None or f.name.removesuffix("_normal_001.bvh") in which]


def test_every_take_reads_with_its_travel(bandai_dir: Path) -> None:
    for f in takes(bandai_dir):
        m = bvh.load(f)
        assert m.meta["dropped_still_roots"] == ["joint_Root"] and m.meta["units"] == "cm", f.name
        assert m.skeleton.names[0] == "Hips" and m.skeleton.joint_count == 21
        assert m.meta["up_axis"] == "+Y" and "varying_translations" not in m.meta
    walk = bvh.load(bandai_dir / "walk_normal_001.bvh")
    assert np.ptp(walk.root_positions[:, 2]) > 7.0  # eight metres of walking (was frozen at its mean)


def test_the_eight_takes_merge_into_a_fighting_library(bandai_dir: Path, tmp_path: Path) -> None:
    lib = import_library("bandai", takes(bandai_dir), cache_dir=tmp_path, progress=QUIET)
    assert lib.meta["vocabulary"] == "boxing" and lib.skeleton.joint_count == 21
    choosable = [a for a in lib.actions if a.base not in FORCED_ONLY]
    attacks = [a for a in lib.actions if a.attack is not None]
    assert len(choosable) >= 30 and len(attacks) >= 8
    assert {"jab", "kick"} <= {a.base for a in attacks}
    jabs = [a for a in attacks if a.base == "jab"]
    assert all(a.attack.striking_part == "left_hand" and "front" in a.attack.directions for a in jabs)
    assert lib.top_speed > 1.0
    ends = {a.end_node for a in lib.actions}
    assert ends <= {a.start_node for a in choosable}


def test_takes_of_other_performers_do_not_merge(bandai_dir: Path, cmu_dir: Path) -> None:
    with pytest.raises(LibraryError, match="takes of different skeletons"):
        merge_takes("mixed", [bvh.load(bandai_dir / "punch_normal_001.bvh"),
                              bvh.load(cmu_dir / "02_09_swordplay.bvh")])


def score(bandai_dir: Path, which: tuple[str, ...], vocabulary: str,
          thresholds: Thresholds = THRESHOLDS) -> analyzer.Score:
    """The analyzer on the takes ``which``; the face's forward is measured on all eight, as an import of
    them all does (the punch take alone has no walk to learn it from)."""
    every = takes(bandai_dir)
    motions = merge_takes("truth", [bvh.load(f, fps=FPS) for f in every])
    parts = map_body_parts(motions[0].skeleton)
    head = facing_calibration(motions, parts)
    files = takes(bandai_dir, which)
    total = None
    for f, m in zip(every, motions):
        if f not in files:
            continue
        truth = read_resampled(DATA / f.name.replace(".bvh", ".annotations.txt"), FPS, 30.0, m.frame_count,
                               vocabulary)
        s = analyzer.score(analyzer.analyze(m, vocabulary=vocabulary, sig=signals(m, parts, head_forward=head),
                                            thresholds=thresholds), truth)
        total = s if total is None else total.add(s)
    assert total is not None
    return total


def test_the_analyzer_against_our_annotations(bandai_dir: Path) -> None:
    """Floors at today's scores with the default (pause) rule: 0.32 / 0.37 / 0.89 on the boxing takes (issue
    12 asks 0.9; not reached yet: docs/motion-library.md says why)."""
    fight = score(bandai_dir, FIGHT, "boxing")
    assert fight.truth == 37 and fight.category_accuracy >= 0.9 and fight.label_accuracy >= 0.88
    assert fight.precision >= 0.3 and fight.recall >= 0.35
    slash = score(bandai_dir, ("slash",), "sword")
    assert slash.truth == 9 and slash.label_accuracy >= 0.5


def test_cutting_captured_takes_by_bursts(bandai_dir: Path) -> None:
    """The burst rule (opt-in, ``Thresholds.bursts``): 0.97 / 0.97 / 0.97 on the boxing takes (0.81 / 0.87 / 0.92
    before session 5; the pause rule: 0.32 / 0.37 / 0.89); its walks are cut into gait cycles at the left touchdowns, as the truth is,
    and a cycle on the move at both ends is a walk with two foot lifts (``Rules.cycle_lifts``)."""
    fight = score(bandai_dir, FIGHT, "boxing", Thresholds(bursts=True))
    assert fight.precision >= 0.95 and fight.recall >= 0.95 and fight.label_accuracy >= 0.95
    punch = score(bandai_dir, ("punch",), "boxing", Thresholds(bursts=True))
    assert punch.precision >= 0.9 and punch.recall >= 0.9 and punch.label_accuracy >= 0.9
    walks = score(bandai_dir, ("walk", "walk-back", "walk-left", "walk-right", "dash"), "boxing",
                  Thresholds(bursts=True))
    assert min(walks.precision, walks.recall, walks.label_accuracy) >= 0.999 and walks.truth == 13, walks
    # the kick take's steps start with a weight shift before the foot leaves (the onset goes back over a hump
    # with a foot lifted), and the slash take's step backs end where the sword has settled (no ledge):
    # 1.0 / 1.0 on both (kick 0.44 / 0.57, slash 0.62 / 0.62 before; session 5)
    # (labels: a captured step also sets a foot down 15 cm away, a dodge leans out and back, a thrust drives
    # the point fast; kick 0.75 -> 1.0, slash 0.78 -> 1.0)
    kick = score(bandai_dir, ("kick",), "boxing", Thresholds(bursts=True))
    assert min(kick.precision, kick.recall, kick.label_accuracy) >= 0.9, kick
    slash = score(bandai_dir, ("slash",), "sword", Thresholds(bursts=True))
    assert min(slash.precision, slash.recall, slash.label_accuracy) >= 0.9, slash


def test_a_take_recorded_apart_is_bridged_not_dropped() -> None:
    """A take whose actions all lie outside the main component (a walk take cut into gait cycles, looping on
    a touchdown pose no guard meets) joins the main component at its nearest poses instead of being
    dropped, even when more than half the library is kept (the burst cutter on the Bandai takes kept 28 of
    53 actions, none of the walks, before)."""
    from runtime.motion.graph import plan_graph

    def pose(x: float) -> np.ndarray:
        f = np.zeros((2, 3, 3))
        f[0, :, 0] = x
        return f

    # session 0: a guard loop 0 <-> 1 of three actions; session 1: a walk loop 5 <-> 6 of two
    s, e = [0.0, 1.0, 0.0, 5.0, 6.0], [1.0, 0.0, 1.0, 6.0, 5.0]
    keys = [((0, 0), (0, 1)), ((0, 1), (0, 2)), ((0, 2), (0, 3)), ((1, 0), (1, 1)), ((1, 1), (1, 2))]
    plan = plan_graph(np.stack([pose(x) for x in s]), np.stack([pose(x) for x in e]), [True] * 5,
                      pose_keys=keys, threshold=0.05)
    assert plan.keep.all() and any("seldom meet" in w for w in plan.warnings)
    # the same poses as one session: the small loop is dropped (a stray piece of a take, not a take)
    one = [((0, 2 * k), (0, 2 * k + 1)) for k in range(5)]
    plan = plan_graph(np.stack([pose(x) for x in s]), np.stack([pose(x) for x in e]), [True] * 5,
                      pose_keys=one, threshold=0.05)
    assert plan.keep.tolist() == [True, True, True, False, False]


@pytest.mark.slow
def test_a_duel_with_the_imported_library(bandai_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    """Two fighters of the library land blows in 20 s, throwing them at each other, and export BVH."""
    from tests.independent.load import load_scene

    monkeypatch.setenv("STAGEFIGHT_CACHE", str(tmp_path / "cache"))
    assert cli.main(["motions", "import", *map(str, takes(bandai_dir)), "--as", "bandai"]) == 0
    out = tmp_path / "duel"
    assert cli.main(["plan", str(DATA / "duel.story"), "-o", str(out), "--jobs", "1"]) == 0
    capsys.readouterr()
    events = json.loads((out / "timeline.json").read_text())["events"]
    assert sum(1 for e in events if e["kind"] == "hit") >= 2
    scene = load_scene(out)
    angles = []
    for c in scene.characters:
        other = next(o for o in scene.characters if o is not c)
        for a in c.actions:
            if a["category"] != "attack" or "kick" in a["tags"]:
                continue
            part = ("left" if "left" in a["tags"] else "right") + "_hand"
            k = c.part_names.index(part)
            f0, f1 = int(round(a["start"] * scene.fps)), min(int(round(a["end"] * scene.fps)), len(c.capsules) - 1)
            if f1 - f0 < 2:  # cut by the end of the story
                continue
            tip = c.capsules[f0:f1 + 1, k, 1]
            v = np.gradient(tip, axis=0)
            i = int(np.argmax(np.linalg.norm(v[:, [0, 2]], axis=1)))
            d = other.capsules[f0 + i, other.part_names.index("upper_torso")].mean(0) - tip[i]
            ang = math.degrees(math.atan2(d[2], d[0]) - math.atan2(v[i, 2], v[i, 0]))
            angles.append(abs((ang + 180) % 360 - 180))
    assert angles and float(np.median(angles)) < 30.0  # punches go at the opponent (were 80-120 degrees off)
    facing = attack_facing(scene)
    # measured: median 19 degrees over 7 attacks, 5 within 30; a spinning kick started 81 degrees off
    assert len(facing) >= 3 and float(np.median(facing)) < 30.0
    for f in sorted(out.glob("*.bvh")):
        motion = bvh.load(f)
        assert motion.frame_count == scene.frame_count
        if BLENDER is not None:  # and Blender takes it: its joints where ours are
            frames = [0, motion.frame_count // 2, motion.frame_count - 1]
            got = blender_import(f, frames)
            assert got["result"] == ["FINISHED"] and got["frames"] == motion.frame_count
            pos, _ = forward_kinematics(motion)
            for k in frames:
                theirs = np.array([got["heads"][str(k)][n] for n in motion.skeleton.names])
                ours = np.stack([pos[k, :, 0], -pos[k, :, 2], pos[k, :, 1]], axis=-1)  # Y-up -> Blender's Z-up
                assert np.abs(theirs - ours).max() < 1e-3, f.name


def attack_facing(scene) -> list[float]:  # type: ignore[no-untyped-def]
    """Degrees between where each attacker's trunk faces (hips' and shoulders' left-right axes crossed
    with up) and the opponent's chest, at each attack's first frame, from the timeline's capsules."""
    out = []
    for c in scene.characters:
        other = next(o for o in scene.characters if o is not c)
        P = c.part_names.index
        for a in c.actions:
            if a["category"] != "attack":
                continue
            f0 = min(int(round(a["start"] * scene.fps)), len(c.capsules) - 1)
            cap = c.capsules[f0]
            lr = (cap[P("left_upper_arm"), 0] - cap[P("right_upper_arm"), 0]
                  + cap[P("left_thigh"), 0] - cap[P("right_thigh"), 0])
            fwd = np.cross(lr, [0.0, 1.0, 0.0])
            d = other.capsules[f0, other.part_names.index("upper_torso")].mean(0) - cap[P("upper_torso")].mean(0)
            ang = math.degrees(math.atan2(d[2], d[0]) - math.atan2(fwd[2], fwd[0]))
            out.append(abs((ang + 180) % 360 - 180))
    return out


@pytest.mark.slow
def test_a_fighter_of_the_library_walks_where_the_story_sends_it(bandai_dir: Path, tmp_path: Path,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    """tests/data/bandai/walk.story: the path (2, 0), (2, 2), measured on the root in the timeline."""
    from tests.independent.load import load_scene

    monkeypatch.setenv("STAGEFIGHT_CACHE", str(tmp_path / "cache"))
    assert cli.main(["motions", "import", *map(str, takes(bandai_dir)), "--as", "bandai"]) == 0
    out = tmp_path / "walk"
    assert cli.main(["plan", str(DATA / "walk.story"), "-o", str(out), "--jobs", "1"]) == 0
    root = load_scene(out).characters[0].root_positions
    x, y = root[:, 0], -root[:, 2]  # story axes: y is the world's -z
    near = [float(np.hypot(x - px, y - py).min()) for px, py in ((2.0, 0.0), (2.0, 2.0))]
    assert near[0] < 0.8 and near[1] < 0.2, near  # measured 0.67 (the corner cut) and 0.04 m


def test_a_captured_walk_gives_its_cycles_and_their_half_steps(bandai_dir: Path) -> None:
    """The burst cutter's gait cycles (1.4 m each) stay, and each cycle also gives the two half-cycle steps
    between the left and right touchdowns (``build.half_steps``): 0.6-0.75 m, what a fighter 2 m from
    its opponent closes in with; the side walks' cycles give none (``build.SIDEWAYS``)."""
    from runtime.motion.build import half_steps

    every = takes(bandai_dir)
    motions = merge_takes("walks", [bvh.load(f, fps=FPS) for f in every])
    parts = map_body_parts(motions[0].skeleton)
    head = facing_calibration(motions, parts)
    got = {}
    for f, m in zip(every, motions):
        if f.name.removesuffix("_normal_001.bvh") not in ("walk", "walk-left"):
            continue
        sig = signals(m, parts, head_forward=head)
        cut = analyzer.analyze(m, vocabulary="boxing", sig=sig, thresholds=Thresholds(bursts=True))
        got[f.name] = (cut, half_steps(sig, cut, "boxing"), sig)
    cycles, halves, sig = got["walk_normal_001.bvh"]
    root = sig.positions[:, 0][:, [0, 2]]
    walk = [a for a in cycles if a.base == "walk"]
    assert len(walk) == 5 and len(halves) >= 2 * (len(walk) - 2)
    for h in halves:
        assert h.base == "walk" and any(a.start <= h.start and h.end <= a.end for a in walk)
        assert 0.5 <= float(np.linalg.norm(root[h.end] - root[h.start])) <= 0.8
    assert not got["walk-left_normal_001.bvh"][1]
