"""One source of poses: every exported BVH, read back and run through FK, is the timeline's joints.

For every story in ``stories/`` (its first ``PLAN_SECONDS`` at depth
``PLAN_DEPTH``, as the plan goldens are planned), and for a hit-heavy duel long
enough that blows land and responses blend in from the simulated posture, the
timeline is planned, each character's BVH is written with the exporter
(``runtime.render.export.export_bvh``), read back with the project's reader
(``runtime.motion.bvh``) and its joints computed by forward kinematics; at
every frame they must equal ``CharacterTrack.joints`` within 1 mm.  The
capsules (what the video and the glTF draw) must be the FK's too.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runtime.motion import bvh
from runtime.motion.bodyparts import part_capsules
from runtime.motion.skeleton import fk
from runtime.render.export import export_bvh, safe_name
from tests.regenerate_golden import PLAN_DEPTH, PLAN_SECONDS, planned

ROOT = Path(__file__).resolve().parent.parent
STORIES = sorted((ROOT / "stories").glob("*.story"))
TOLERANCE = 1e-3
"""Metres: the BVH's joints and the timeline's at every frame."""

HIT_DUEL = ROOT / "stories" / "deep-vs-shallow.story"
"""A duel whose first seconds are full of landed blows (SAGE lands about 30 a minute)."""
HIT_DUEL_SECONDS = 8.0

pytestmark = pytest.mark.slow  # every test plans a story (1-5 s each here)


def _plan(story: Path, seconds: float):  # type: ignore[no-untyped-def]
    # planned once per process: the plan goldens (tests/test_plan_golden.py) plan the same prefix
    tl, libraries, _ = planned(story, seconds, PLAN_DEPTH)
    return tl, libraries


def _check(tl, libraries, out: Path) -> dict[str, float]:  # type: ignore[no-untyped-def]
    """Worst BVH-vs-timeline joint error (m) per character; asserts the tolerance at every frame."""
    written = {p.stem: p for p in export_bvh(tl, out)}
    worst = {}
    for c in tl.characters:
        assert safe_name(c.name) in written, f"{c.name}: no BVH written"
        motion = bvh.load(written[safe_name(c.name)])
        assert motion.frame_count == tl.frame_count and abs(motion.fps - tl.fps) < 1e-6
        pos, glob = fk(motion.skeleton, motion.root_positions, motion.rotations)
        err = np.linalg.norm(pos - np.asarray(c.joints, float), axis=-1).max(axis=1)
        bad = np.flatnonzero(err > TOLERANCE)
        assert not bad.size, (f"{c.name}: {bad.size} of {err.size} frames over 1 mm, worst "
                              f"{err.max() * 100:.2f} cm at frame {int(err.argmax())}")
        # the capsules the video and the glTF draw are the same pose's
        lib = libraries[c.library]
        caps = part_capsules(motion.skeleton, lib.parts, pos, glob)
        cap_err = np.linalg.norm(caps - np.asarray(c.capsules, float), axis=-1).max()
        assert cap_err <= TOLERANCE, f"{c.name}: capsules {cap_err * 100:.2f} cm from the BVH's"
        worst[c.name] = float(err.max())
    return worst


@pytest.mark.parametrize("story", STORIES, ids=[s.stem for s in STORIES])
def test_bvh_fk_equals_timeline_joints(story: Path, tmp_path: Path) -> None:
    tl, libraries = _plan(story, PLAN_SECONDS)
    _check(tl, libraries, tmp_path)


def test_bvh_fk_equals_timeline_joints_after_hits(tmp_path: Path) -> None:
    tl, libraries = _plan(HIT_DUEL, HIT_DUEL_SECONDS)
    landed = [e for e in tl.events if e.kind == "hit"]
    assert len(landed) >= 3, "the duel must land blows for the blends after hits to be covered"
    forced = [a for c in tl.characters for a in c.actions if a.forced and a.start > 0]
    assert forced, "no forced response after a blow"
    _check(tl, libraries, tmp_path)
