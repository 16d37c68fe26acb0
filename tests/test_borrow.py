"""Borrowed reactions (issue 12, item 6): a library whose takes hold no reaction plays the boxing
library's, retargeted to its skeleton (``runtime.motion.retarget``, ``runtime.motion.borrow``) and
linked into its motion graph where the poses meet (``graph.join_foreign``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runtime import cli
from runtime.motion import annotations as ann_io
from runtime.motion import bvh, generate
from runtime.motion import rotations as R
from runtime.motion.bodyparts import map_body_parts
from runtime.motion.borrow import BORROW_KINDS, pick_stretches
from runtime.motion.build import FPS, missing_kinds
from runtime.motion.cachedir import cache_root
from runtime.motion.graph import plan_graph
from runtime.motion.libraries import import_library
from runtime.motion.retarget import retarget
from runtime.motion.skeleton import Motion, Skeleton, end_site_positions, fk

QUIET = lambda _m: None  # noqa: E731


def boxing_take() -> tuple[Motion, list[ann_io.ActionAnnotation]]:
    b, a = generate.session_files("boxing", cache_dir=cache_root(), progress=QUIET)[0]
    m = bvh.load(b, fps=FPS)
    return m, ann_io.read_resampled(a, FPS, FPS, m.frame_count, "boxing")


def other_performer(m: Motion) -> Motion:
    """The same take on a skeleton 15 % taller whose rest pose lies along +X (as the Bandai one does):
    every offset turned a quarter turn about Z, every rotation turned back so the motion is unchanged."""
    q = R.from_axis_angle(np.array([0.0, 0.0, 1.0]), np.array(-np.pi / 2))
    sk = m.skeleton
    offsets = R.rotate(np.broadcast_to(q, (sk.joint_count, 4)), np.asarray(sk.offsets)) * 1.15
    ends = tuple((j, tuple(float(v) for v in R.rotate(q, np.asarray(off)) * 1.15)) for j, off in sk.end_sites)
    other = Skeleton(tuple(f"x_{n}" for n in sk.names), sk.parents, offsets, sk.rotation_orders, ends,
                     sk.root_position_order)
    qi = R.conjugate(q)
    src = np.asarray(m.rotations, float)
    rot = R.qmul(R.qmul(np.broadcast_to(q, src.shape), src), np.broadcast_to(qi, src.shape))  # q r q^-1
    rot[:, 0] = R.qmul(src[:, 0], np.broadcast_to(qi, src[:, 0].shape))  # the root: r q^-1
    return Motion(other, m.fps, np.asarray(m.root_positions) * 1.15, rot, "other")


def test_other_performer_helper_keeps_the_motion() -> None:
    m, _ = boxing_take()
    m = m.slice(0, 120)
    o = other_performer(m)
    a, _ = fk(m.skeleton, m.root_positions, m.rotations)
    b, _ = fk(o.skeleton, o.root_positions, o.rotations)
    assert np.abs(b - 1.15 * a).max() < 1e-6


def test_retargeted_parts_point_as_the_source_parts_and_the_feet_stay_down() -> None:
    m, anns = boxing_take()
    start, end, _ = next(s for s in pick_stretches(anns) if s[2][0].base == "fall")
    target_ref = other_performer(m.slice(0, 2))
    sp, tp = map_body_parts(m.skeleton), map_body_parts(target_ref.skeleton)
    out = retarget(m, sp, 0, target_ref.skeleton, tp, target_ref).slice(start, end + 1)
    src = m.slice(start, end + 1)
    a, ga = fk(src.skeleton, src.root_positions, src.rotations)
    b, gb = fk(out.skeleton, out.root_positions, out.rotations)
    for p, q in zip(sp, tp):
        if p.tip is None and p.joint_a != p.joint_b:
            da, db = a[:, p.joint_b] - a[:, p.joint_a], b[:, q.joint_b] - b[:, q.joint_a]
            cos = (da * db).sum(1) / np.linalg.norm(da, axis=1) / np.linalg.norm(db, axis=1)
            # exact for parts of one bone; within 8 degrees for the trunk, whose spine links are not driven
            assert cos.min() > (0.999 if m.skeleton.parents[p.joint_b] == p.joint_a else 0.99), p.name
    assert out.meta["scale"] == pytest.approx(1.15, rel=1e-3)
    # the lowest point as high as the source's, scaled: the feet on the floor, the fallen body on it
    low_a = np.minimum(a[..., 1].min(1), end_site_positions(src.skeleton, a, ga)[..., 1].min(1))
    low_b = np.minimum(b[..., 1].min(1), end_site_positions(out.skeleton, b, gb)[..., 1].min(1))
    assert np.abs(low_b - 1.15 * low_a).max() < 1e-6
    # the body no bigger from one frame to the next: the head's height over the lowest point scaled once
    assert np.abs(b[0, 4, 1] - b[0, :, 1].min() - 1.15 * (a[0, 4, 1] - a[0, :, 1].min())) < 0.02


def test_one_stretch_of_each_kind_a_fall_with_its_get_up() -> None:
    _, anns = boxing_take()
    got = pick_stretches(anns)
    assert [s[2][0].base for s in got] == list(BORROW_KINDS)
    fall = next(s for s in got if s[2][0].base == "fall")
    assert [a.base for a in fall[2]] == ["fall", "get_up"] and fall[2][0].start == 0
    assert fall[2][-1].end == fall[1] - fall[0]


def test_borrowed_outer_poses_join_the_nearest_own_pose_and_the_floor_stays_apart() -> None:
    # own: two poses A (0) and B (1), far apart; borrowed: a reaction P->Q near A, a fall Q->F, get-up F->Q
    rng = np.random.default_rng(0)
    base = rng.normal(size=(4, 2, 5, 3))
    base[:, 1] = 0.0
    A, B, F = base[0], base[1], base[2]
    P, Q = A + 0.05, A - 0.05
    starts = np.stack([A, B, P, Q, F])
    ends = np.stack([B, A, Q, F, Q])
    keys = [(("a", 0), ("a", 1)), (("a", 1), ("a", 0)), (("p", 0), ("p", 1)), (("f", 0), ("f", 1)), (("f", 1), ("f", 2))]
    plan = plan_graph(starts, ends, [True, True, False, False, True], pose_keys=keys, threshold=0.01,
                      foreign=[False, False, True, True, True])
    assert plan.keep.all()
    assert plan.start[2] == plan.start[0] and plan.end[2] == plan.start[0]  # P and Q join A
    assert plan.end[3] == plan.start[4] and plan.start[4] not in (plan.start[0], plan.start[1])  # the floor
    assert plan.end[4] == plan.start[0]


def test_a_library_without_reactions_borrows_six_and_says_so(tmp_path: Path) -> None:
    m, anns = boxing_take()
    stop = 1500
    # the take's reactions relabelled as guards (annotations must be contiguous): a fighter never hit
    own = [a if a.category != "reaction" else ann_io.ActionAnnotation(a.start, a.end, "guard", "transition")
           for a in anns if a.end <= stop]
    cut = own[-1].end
    clip = other_performer(m.slice(own[0].start, cut + 1))
    b = tmp_path / "tall_01.bvh"
    bvh.save(b, Motion(clip.skeleton, clip.fps, clip.root_positions, clip.rotations, "tall_01"))
    a = tmp_path / "tall_01.annotations.txt"
    ann_io.write(a, [x.shifted(-own[0].start) for x in own], session=b.name, fps=FPS)
    cache = tmp_path / "cache"
    lib = import_library("tall", [b], annotations=[a], vocabulary="boxing", cache_dir=cache, progress=QUIET)
    assert "no reaction" not in missing_kinds(lib)
    assert lib.meta["borrowed"] == {"from": "boxing", "actions": 6,
                                    "kinds": ["fall", "get_up", "hit_body", "hit_head", "lose_balance", "stagger"]}
    borrowed = [x for x in lib.actions if x.source.startswith("boxing:")]
    assert {x.category for x in borrowed} == {"reaction"} and len(borrowed) == 6
    fall = next(x for x in borrowed if x.base == "fall")
    get_up = next(x for x in borrowed if x.base == "get_up")
    assert fall.end_node == get_up.start_node
    assert fall.end_node not in {x.start_node for x in lib.actions if x.source.startswith("tall")}
    # no scale jump: the borrowed actions' bodies are as tall as the performer's own
    own_h = np.median([lib.joints[lib.offsets[x.index], :, 2].max() for x in lib.actions if not x.source.startswith("boxing")])
    for x in borrowed:
        if x.base != "get_up":
            assert lib.joints[lib.offsets[x.index], :, 2].max() == pytest.approx(own_h, rel=0.08), x.name
        assert lib.joints[lib.rows(x.index), :, 2].min(1).max() < 0.12, x.name  # something on the floor


def test_bandai_takes_borrow_reactions(bandai_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STAGEFIGHT_CACHE", str(tmp_path))
    lib = import_library("bandai", sorted(bandai_dir.glob("*.bvh")), cache_dir=tmp_path, progress=QUIET)
    assert lib.meta["borrowed"]["actions"] == 6 and "no reaction" not in missing_kinds(lib)
    assert cli.main(["motions", "info", "bandai"]) == 0
    assert "reactions: 6 borrowed from boxing" in capsys.readouterr().out


def test_a_sword_import_borrows_the_sword_librarys_reactions(bandai_dir: Path, tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str],
                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    """The Bandai slash take imported with the sword vocabulary: no reaction of its own, so six of the
    built-in sword library's, retargeted to the performer's skeleton (which has no sword: the swordsman's
    sword is left behind), their bodies as tall as the performer's and something of them on the floor."""
    monkeypatch.setenv("STAGEFIGHT_CACHE", str(tmp_path))
    lib = import_library("slasher", [bandai_dir / "slash_normal_001.bvh"], vocabulary="sword", cache_dir=tmp_path,
                         progress=QUIET)
    assert lib.meta["vocabulary"] == "sword" and "sword" not in lib.part_names
    assert lib.meta["borrowed"] == {"from": "sword", "actions": 6,
                                    "kinds": ["fall", "get_up", "hit_body", "hit_head", "lose_balance", "stagger"]}
    assert "no reaction" not in missing_kinds(lib)
    borrowed = [x for x in lib.actions if x.source.startswith("sword:")]
    assert len(borrowed) == 6 and {x.category for x in borrowed} == {"reaction"}
    own_h = np.median([lib.joints[lib.offsets[x.index], :, 2].max() for x in lib.actions if not x.source.startswith("sword:")])
    for x in borrowed:
        if x.base != "get_up":
            assert lib.joints[lib.offsets[x.index], :, 2].max() == pytest.approx(own_h, rel=0.08), x.name
        assert lib.joints[lib.rows(x.index), :, 2].min(1).max() < 0.12, x.name  # something on the floor
    assert cli.main(["motions", "info", "slasher"]) == 0
    assert "reactions: 6 borrowed from sword (fall, get_up, hit_body, hit_head, lose_balance, stagger)" \
        in capsys.readouterr().out


def test_a_source_part_the_target_lacks_is_not_its_lowest_point() -> None:
    from runtime.motion.retarget import _unplayed

    b, _ = generate.session_files("sword", cache_dir=cache_root(), progress=QUIET)[0]
    sk = bvh.load(b, fps=FPS).skeleton
    parts = map_body_parts(sk)
    sword = sk.names.index("Sword")
    assert _unplayed(sk, parts, [p for p in parts if p.name != "sword"]) == {sword}
    assert _unplayed(sk, parts, parts) == frozenset()
