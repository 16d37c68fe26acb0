"""The motion generator: deterministic, complete, physically sane sessions with honest ground truth.

Short sessions (``scale=0.15``, a few hundred frames per tag) keep these fast;
one test performs every full library to count its actions.
"""

from __future__ import annotations

import json
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

from runtime.motion import bvh
from runtime.motion.annotations import read as read_annotations
from runtime.motion.generate import LIBRARIES, build_skeleton, generate_session, session_files
from runtime.motion.generate.session import session_dir
from runtime.motion.skeleton import Motion, end_site_positions, forward_kinematics
from runtime.motion.vocabulary import BUILTIN, CATEGORIES, MODIFIERS

LIBS = ("boxing", "sword", "running")
MOVING = frozenset({"walk", "run", "sprint", "turn", "dodge", "catch", "stumble", "fall", "stop"})
"""Running actions that may start or end on the move (at a left touchdown)."""


@pytest.fixture(scope="module", params=LIBS)
def short(request: pytest.FixtureRequest) -> tuple[str, Motion, list, np.ndarray, np.ndarray]:
    lib = request.param
    motion, records = generate_session(lib, np.random.default_rng(7), scale=0.15)
    pos, glob = forward_kinematics(motion)
    return lib, motion, records, pos, end_site_positions(motion.skeleton, pos, glob)


def test_same_seed_same_bytes_other_seed_other_motion() -> None:
    a = generate_session("boxing", np.random.default_rng(3), scale=0.1)
    b = generate_session("boxing", np.random.default_rng(3), scale=0.1)
    c = generate_session("boxing", np.random.default_rng(4), scale=0.1)
    assert bvh.dumps(a[0]) == bvh.dumps(b[0])
    assert a[1] == b[1]
    assert bvh.dumps(a[0]) != bvh.dumps(c[0])


def test_skeleton() -> None:
    sk = build_skeleton(sword=True)
    assert sk.names[:5] == ("Hips", "Spine", "Spine1", "Neck", "Head") and "Sword" in sk.names
    assert sk.parents[sk.index("Sword")] == sk.index("RightHand")
    rest = Motion(sk, 60.0, np.array([[0.0, 0.99, 0.0]]), np.tile([1.0, 0, 0, 0], (1, sk.joint_count, 1)))
    pos, glob = forward_kinematics(rest)
    ends = end_site_positions(sk, pos, glob)
    assert 1.72 < ends[0, :, 1].max() < 1.78  # head top: a 1.75 m actor
    tip = next(k for k, (j, _) in enumerate(sk.end_sites) if j == sk.index("Sword"))
    blade = np.linalg.norm(ends[0, tip] - pos[0, sk.index("Sword")])
    assert 0.85 < blade < 1.0
    assert "Sword" not in build_skeleton().names


def test_every_base_tag_with_its_category(short) -> None:  # type: ignore[no-untyped-def]
    lib, _, records, _, _ = short
    vocab = BUILTIN[lib]
    assert {r.base for r in records} == set(vocab)
    for r in records:
        assert vocab[r.base] == r.category and r.category in CATEGORIES
        assert set(r.modifiers) <= set(MODIFIERS), r
        if r.category == "attack":
            assert r.part and r.targets and r.directions and r.active and r.impact and r.impact > 1.0, r
        if r.category == "defence":
            assert r.covers and r.directions, r


def test_actions_are_contiguous_and_plausibly_long(short) -> None:  # type: ignore[no-untyped-def]
    _, motion, records, _, _ = short
    assert records[0].start == 0 and records[-1].end == motion.frame_count
    assert all(a.end == b.start for a, b in pairwise(records))
    lengths = np.array([r.frames for r in records]) / motion.fps
    assert lengths.min() >= 0.25 and lengths.max() <= 3.5, (lengths.min(), lengths.max())


def test_boundaries_are_still_double_support(short) -> None:  # type: ignore[no-untyped-def]
    """Every boundary is a still moment on both feet (or lying after a fall); in running, a
    boundary on the move is instead the touchdown of the left foot."""
    lib, motion, records, pos, _ = short
    contacts = motion.meta["contacts"]
    speed = np.linalg.norm(pos[2:] - pos[:-2], axis=2) * motion.fps / 2  # central difference
    still = 0
    for prev, nxt in pairwise(records):
        b = nxt.start
        moving = speed[b - 1, 0] > 0.5
        if moving:
            assert lib == "running" and prev.base in MOVING and nxt.base in MOVING, (prev.base, nxt.base, b)
            assert contacts[b + 1, 0] and not contacts[b - 3, 0], (prev.base, nxt.base, b)
            continue
        assert speed[b - 1].max() < 0.05, (prev.base, nxt.base, b, speed[b - 1].max())
        if prev.base != "fall":  # lying on the floor is still too, but not on the feet
            assert contacts[b].all(), (prev.base, nxt.base, b)
        still += 1
    assert still >= 5


def test_planted_feet_do_not_slide(short) -> None:  # type: ignore[no-untyped-def]
    _, motion, _, pos, _ = short
    contacts = motion.meta["contacts"]
    sk = motion.skeleton
    for k, joint in enumerate(("LeftToeBase", "RightToeBase")):
        j = sk.index(joint)
        both = contacts[1:, k] & contacts[:-1, k]
        assert both.mean() > 0.2
        step = np.linalg.norm(pos[1:, j] - pos[:-1, j], axis=1)
        assert step[both].max() < 1e-3  # under a millimetre a frame


def test_bone_lengths_constant_and_nothing_under_the_floor(short) -> None:  # type: ignore[no-untyped-def]
    _, motion, _, pos, ends = short
    sk = motion.skeleton
    for j, p in enumerate(sk.parents):
        if p >= 0:
            length = np.linalg.norm(pos[:, j] - pos[:, p], axis=1)
            assert np.ptp(length) < 1e-9 and abs(length[0] - np.linalg.norm(sk.offsets[j])) < 1e-9
    assert pos[..., 1].min() > 0.0
    assert ends[..., 1].min() > -0.01


def _body_frame(motion: Motion, f: int, point: np.ndarray) -> np.ndarray:
    """A world point in the body frame of frame ``f`` (x left, y up, z forward)."""
    x, z, psi = motion.meta["body"][f]
    dx, dz = point[0] - x, point[2] - z
    return np.array([np.cos(psi) * dx - np.sin(psi) * dz, point[1], np.sin(psi) * dx + np.cos(psi) * dz])


def test_poses_read_right(short) -> None:  # type: ignore[no-untyped-def]
    lib, motion, records, pos, ends = short
    sk = motion.skeleton
    end_of = {sk.names[j]: k for k, (j, _) in enumerate(sk.end_sites)}
    head = sk.index("Head")
    for r in records:
        if r.base == "fall":  # it ends lying on the floor
            assert pos[r.end - 1, 0, 1] < 0.2 and pos[r.end - 1, head, 1] < 0.3
        if lib == "boxing" and r.base == "guard":  # gloves up in front of the face
            for hand in ("LeftHand", "RightHand"):
                fist = _body_frame(motion, r.start, ends[r.start, end_of[hand]])
                assert fist[1] > 1.05 and fist[2] > 0.05, (r, fist)
        if lib == "boxing" and r.category == "attack" and r.base != "kick":
            f = int(np.argmax(np.linalg.norm(ends[r.active[0]:r.active[1] + 6, end_of[
                "LeftHand" if r.part == "left_hand" else "RightHand"]] - pos[r.active[0]:r.active[1] + 6, 0], axis=1)))
            f += r.active[0]
            fist = _body_frame(motion, f, ends[f, end_of["LeftHand" if r.part == "left_hand" else "RightHand"]])
            assert fist[2] > 0.35, (r, fist)  # out in front
            lo, hi = (0.9, 1.35) if r.base == "body_shot" else (1.25, 1.75)
            assert lo < fist[1] < hi, (r, fist)
        if lib == "sword" and r.category == "attack":  # the blade tip goes out in front
            a0, a1 = r.active
            tip = max(_body_frame(motion, f, ends[f, end_of["Sword"]])[2] for f in range(a0, a1))
            assert tip > 0.8, r


WAYS = {("forward",): (0.0, 1.0), ("back",): (0.0, -1.0), ("left",): (1.0, 0.0), ("right",): (-1.0, 0.0),
        ("forward", "left"): (0.7071, 0.7071), ("forward", "right"): (-0.7071, 0.7071),
        ("back", "left"): (0.7071, -0.7071), ("back", "right"): (-0.7071, -0.7071)}
"""The ways a walk in guard goes, as body-frame floor directions (x left, z forward)."""


@pytest.fixture(scope="module", params=("boxing", "sword"))
def full_take(request: pytest.FixtureRequest) -> tuple[str, Motion, list, np.ndarray, np.ndarray]:
    """The first take of a fighting library's default session (about 140 actions)."""
    lib = request.param
    motion, records = generate_session(lib, np.random.default_rng([LIBRARIES[lib].seed, 0]))
    pos, glob = forward_kinematics(motion)
    return lib, motion, records, pos, end_site_positions(motion.skeleton, pos, glob)


def test_fighters_walk_in_guard_every_way_and_fast_enough(full_take) -> None:  # type: ignore[no-untyped-def]
    """Walks of several steps, forward, back, sideways and diagonally, at fighting-footwork speeds: the
    stories need about 0.75 m/s sustained while fighting, so the fastest walks pass 1.3 m/s."""
    _, motion, records, pos, _ = full_take
    walks = [r for r in records if r.base == "walk"]
    assert len(walks) >= 8 and all(r.category == "transition" for r in walks)
    assert {r.modifiers for r in walks} <= set(WAYS)
    assert {("forward",), ("back",)} <= {r.modifiers for r in walks} and len({r.modifiers for r in walks}) >= 4
    body = motion.meta["body"]
    speeds = []
    for r in walks:
        last = min(r.end, motion.frame_count - 1)
        d = pos[last, 0, [0, 2]] - pos[r.start, 0, [0, 2]]
        speeds.append(float(np.hypot(*d)) / ((last - r.start) / motion.fps))  # as the library measures it
        psi = body[r.start, 2]
        local = np.array([np.cos(psi) * d[0] - np.sin(psi) * d[1], np.sin(psi) * d[0] + np.cos(psi) * d[1]])
        assert np.hypot(*local) > 0.5 and local @ WAYS[r.modifiers] > 0.95 * np.hypot(*local), (r, local)
        assert np.ptp(body[r.start:last + 1, 2]) < 1e-9, r  # facing the front whichever way it goes
    assert max(speeds) >= 1.3 and 0.5 < min(speeds) and max(speeds) < 2.0, sorted(speeds)
    assert np.median(speeds) > 0.8, sorted(speeds)


def test_walks_are_steps_on_planted_feet_with_the_guard_up(full_take) -> None:  # type: ignore[no-untyped-def]
    lib, motion, records, _, ends = full_take
    contacts = motion.meta["contacts"]
    sk = motion.skeleton
    end_of = {sk.names[j]: k for k, (j, _) in enumerate(sk.end_sites)}
    for r in (r for r in records if r.base == "walk"):
        c = contacts[r.start:r.end]
        assert c.any(axis=1).all(), r  # never both feet off the floor: steps, not hops
        lifts = int(np.sum(c[:-1] & ~c[1:]))
        assert lifts >= 3, (r, lifts)  # several steps
        assert np.sum(~c.any(axis=1)) == 0 and c[0].all() and contacts[r.end].all(), r
        for f in range(r.start, r.end, 4):
            if lib == "boxing":  # both gloves up in front of the face
                for hand in ("LeftHand", "RightHand"):
                    fist = _body_frame(motion, f, ends[f, end_of[hand]])
                    assert fist[1] > 1.05 and fist[2] > 0.05, (r, f, hand, fist)
            else:  # the blade held out in front
                tip = _body_frame(motion, f, ends[f, end_of["Sword"]])
                assert tip[2] > 0.6 and tip[1] > 0.4, (r, f, tip)


def test_single_steps_some_long_and_walks_longer(full_take) -> None:  # type: ignore[no-untyped-def]
    _, motion, records, pos, _ = full_take
    def travel(r) -> float:  # type: ignore[no-untyped-def]
        return float(np.hypot(*(pos[min(r.end, motion.frame_count - 1), 0, [0, 2]] - pos[r.start, 0, [0, 2]])))
    steps = [travel(r) for r in records if r.base.startswith("step_")]
    walks = [travel(r) for r in records if r.base == "walk"]
    assert max(steps) > 0.42 and max(steps) < 0.6 < np.median(walks), (steps, walks)


def test_running_arms_back_in_their_carriage_after_a_catch() -> None:
    """Only a catch (and a fall or getting up) holds both fists out in front; the catch itself ends
    with the arms swinging again."""
    motion, records = generate_session("running", np.random.default_rng([LIBRARIES["running"].seed, 0]))
    pos, glob = forward_kinematics(motion)
    ends = end_site_positions(motion.skeleton, pos, glob)
    sk = motion.skeleton
    end_of = {sk.names[j]: k for k, (j, _) in enumerate(sk.end_sites)}
    neck = pos[:, sk.index("Neck")][:, [0, 2]]
    psi = motion.meta["body"][:, 2]
    ahead = np.stack([np.sin(psi), np.cos(psi)], axis=1)
    both = np.minimum(*[np.sum((ends[:, end_of[h]][:, [0, 2]] - neck) * ahead, axis=1) for h in ("LeftHand", "RightHand")])
    catches = [r for r in records if r.base == "catch"]
    assert catches
    for r in catches:
        assert both[r.start:r.end].max() > 0.45 and both[r.end] < 0.15, r
    for r in records:
        if r.base not in ("catch", "fall", "get_up"):
            assert both[r.start:r.end].max() < 0.15, (r, both[r.start:r.end].max())


def test_running_falls_at_slow_run_speeds() -> None:
    """A take whose fall came at a slow run once could not be planned (a swing too short)."""
    _, records = generate_session("running", np.random.default_rng([11, 1]))
    assert any(r.base == "fall" for r in records)


def test_running_speeds() -> None:
    _, records = generate_session("running", np.random.default_rng(12))
    # a cycle's speed is its mean: only cycles between two of the same gait are steady
    by = {k: [b.speed for a, b in pairwise(records) if a.base == b.base == k] for k in ("walk", "run", "sprint")}
    assert all(1.1 < v < 1.7 for v in by["walk"]) and by["walk"]
    assert all(3.0 < v < 4.0 for v in by["run"]) and by["run"]
    assert all(5.4 < v < 6.6 for v in by["sprint"]) and by["sprint"]
    assert all(r.speed is not None for r in records if r.base in MOVING and r.base != "fall")


@pytest.mark.slow
def test_full_libraries_have_at_least_200_actions() -> None:
    """Counted in the full sessions the libraries are built from, as ``session_files`` gives them: generated
    on first use and cached (remade when the generator's code changes), so in a whole run the suite has
    usually made them already and this reads them back."""
    for lib in LIBRARIES:
        count = sum(len(read_annotations(a, vocabulary=BUILTIN[lib]).actions) for _, a in session_files(lib))
        assert count >= 200, (lib, count)


@pytest.mark.slow
def test_session_files_are_cached_and_remade_when_stale(tmp_path: Path) -> None:
    messages: list[str] = []
    files = session_files("running", cache_dir=tmp_path, seed=5, progress=messages.append)
    assert len(files) == LIBRARIES["running"].takes and messages
    folder = session_dir("running", 5, tmp_path)
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["seed"] == 5 and manifest["library"] == "running"
    for b, a in files:
        text = b.read_text()
        assert text.startswith("HIERARCHY\nROOT Hips") and "MOTION\nFrames:" in text
        frames = int(text.split("Frames: ")[1].split("\n")[0])
        rows = text.split("Frame Time: ")[1].split("\n")[1:-1]
        assert len(rows) == frames and len(rows[0].split()) == 6 + 3 * text.count("JOINT ")
        ann = read_annotations(a, vocabulary=BUILTIN["running"], frames=frames)
        assert ann.session == b.name and ann.fps == 60.0 and ann.actions[-1].end == frames
    stamp = files[0][0].stat().st_mtime_ns
    messages.clear()
    assert session_files("running", cache_dir=tmp_path, seed=5, progress=messages.append) == files
    assert not messages and files[0][0].stat().st_mtime_ns == stamp  # reused, not remade
    files[1][1].write_text("# stagefight annotations v1\n0 1 stand transition\n")  # corrupt a file
    assert session_files("running", cache_dir=tmp_path, seed=5, progress=messages.append) == files
    assert messages and read_annotations(files[1][1]).actions[-1].end > 1
