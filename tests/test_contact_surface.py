"""Contact stops at the surface (issue 10 item 2): the IK and the push of ``runtime.planner.reach``, and a duel
measured from its written outputs by ``tests.independent``."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from runtime.motion import rotations as R
from runtime.motion.libraries import load_library
from runtime.motion.skeleton import fk
from runtime.planner import constants as K
from runtime.planner.reach import closest_points, limb_chain, surface_offset, two_bone

ROOT = Path(__file__).resolve().parent.parent


def test_closest_points_match_a_dense_search() -> None:
    rng = np.random.default_rng(3)
    for _ in range(50):
        p0, p1, q0, q1 = rng.normal(size=(4, 3))
        p, q = closest_points(p0, p1, q0, q1)
        s = np.linspace(0, 1, 401)
        a = p0 + (p1 - p0) * s[:, None]
        b = q0 + (q1 - q0) * s[:, None]
        brute = np.linalg.norm(a[:, None] - b[None], axis=-1).min()
        assert np.linalg.norm(p - q) <= brute + 1e-9
        assert np.linalg.norm(p - q) >= brute - 1e-2


@pytest.mark.parametrize("library", ["boxing", "sword"])
def test_two_bone_puts_the_end_joint_on_the_target_and_keeps_the_hand(library: str) -> None:
    lib = load_library(library)
    sk = lib.skeleton
    rows = np.arange(0, lib.rotations.shape[0], max(1, lib.rotations.shape[0] // 40))[:40]
    rots = R.normalize(lib.rotations[rows].astype(np.float64))
    root = np.zeros((rows.size, 3))
    root[:, 1] = 1.0
    pos, glob = fk(sk, root, rots)
    rng = np.random.default_rng(0)
    for part in ("right_hand", "left_foot") + (("sword",) if "sword" in lib.part_names else ()):
        chain = limb_chain(lib, lib.part_names.index(part))
        assert chain is not None
        # targets a few cm to 15 cm away, inside the limb's reach
        target = pos[:, chain.end] + rng.normal(size=(rows.size, 3)) * 0.06
        a = np.linalg.norm(pos[:, chain.mid] - pos[:, chain.root], axis=-1)
        b = np.linalg.norm(pos[:, chain.end] - pos[:, chain.mid], axis=-1)
        reach = np.linalg.norm(target - pos[:, chain.root], axis=-1)
        ok = (reach < a + b - 0.01) & (reach > np.abs(a - b) + 0.01)
        new = two_bone(chain, sk.parents, pos, glob, rots, target)
        p2, g2 = fk(sk, root, new)
        assert np.abs(np.linalg.norm(new, axis=-1) - 1).max() < 1e-9
        assert np.linalg.norm(p2[ok, chain.end] - target[ok], axis=-1).max() < 1e-6
        # the end joint keeps its global rotation: the hand or foot, and a sword in the hand, move rigidly
        dots = np.abs(np.sum(g2[:, chain.end] * glob[:, chain.end], -1))
        assert dots.min() > 1 - 1e-6
        # joints above the chain do not move
        assert np.linalg.norm(p2[:, chain.root] - pos[:, chain.root], axis=-1).max() < 1e-9


def test_surface_offset_brings_a_fist_inside_a_torso_back_to_the_rest_depth() -> None:
    torso = np.array([[[0.0, 0.0, 1.0], [0.0, 0.0, 1.5]]])          # one vertical capsule, radius 0.15
    radii = np.array([0.15])
    depths = np.array([0.0, 0.05, 0.12, 0.18, 0.25])                 # 25 cm: the fist's axis past the torso's
    m = depths.size
    x = 0.15 + 0.05 - depths                                         # fist radius 0.05 coming from +x
    fist = np.stack([np.stack([x + 0.08, np.zeros(m), np.full(m, 1.3)], -1),
                     np.stack([x, np.zeros(m), np.full(m, 1.3)], -1)], 1)
    side = np.tile([[0.6, 0.0, 1.4]], (m, 1))                        # the attacker's shoulder
    body = np.repeat(torso[None], m, 0)
    delta = surface_offset(fist[:, None], np.array([0.05]), body, radii, side, np.zeros(m))
    moved = fist + delta[:, None]
    p, q = closest_points(moved[:, 0], moved[:, 1], body[:, 0, 0], body[:, 0, 1])
    after = 0.2 - np.linalg.norm(p - q, axis=-1)
    assert (after[1:] <= K.CONTACT_REST_DEPTH + 1e-9).all() and (after[1:] > K.CONTACT_REST_DEPTH - 1e-3).all()
    assert after[0] <= K.CONTACT_REST_DEPTH and np.allclose(delta[0], 0)
    assert (moved[:, 1, 0] > 0).all(), "pushed back to the attacker's side, never through"


def test_a_catch_draws_a_hand_onto_the_body_it_holds() -> None:
    body = np.array([[[[0.0, 0.0, 1.0], [0.0, 0.0, 1.5]]]] * 2)
    hand = np.array([[[0.30, 0.0, 1.2], [0.25, 0.0, 1.2]]] * 2)       # 5 cm off the surface
    delta = surface_offset(hand[:, None], np.array([0.05]), body, np.array([0.15]), np.array([[1.0, 0, 1.2]] * 2),
                              np.array([1.0, 0.0]))
    assert np.allclose(delta[0], [-0.05 - K.CONTACT_REST_DEPTH, 0, 0]) and np.allclose(delta[1], 0)


@pytest.mark.slow
def test_landed_blows_stop_at_the_surface_measured_from_the_outputs(tmp_path: Path) -> None:
    """deep-vs-shallow's first 8 s (blows land about every second), written by the command's own writer and
    measured by ``tests.independent`` (its own striking-part and segment code)."""
    from compiler.driver import compile_file
    from runtime.commands.common import write_plan
    from runtime.planner import SearchLimits, plan_story
    from tests.catalogs import builtin_catalog
    from tests.independent import measure

    story = compile_file(ROOT / "stories" / "deep-vs-shallow.story", catalog=builtin_catalog()).story
    story = dataclasses.replace(story, length=8.0)
    libs = {n: load_library(n) for n in sorted({c.library for c in story.characters})}
    tl = plan_story(story, libs, limits=SearchLimits(depth=2), jobs=1)
    write_plan(tl, story, tmp_path)
    st = measure(tmp_path)["strikes"]
    assert st["landed"] >= 3
    assert st["landed_deeper_than_3cm"] == 0, st["deepest"]
    assert st["deepest_m"] <= 0.03
