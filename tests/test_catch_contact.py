"""A catch's hands rest on the body they hold (issue 10 item 2): the catcher's drawn body held back from the
runaway (``reach._hold_back``) and the hold let go where it would carry an arm into the body
(``reach._hold_limbs``), measured from the written outputs by ``tests.independent`` (its own segment code)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from runtime.motion.libraries import load_library
from runtime.planner import constants as K
from runtime.planner.reach import _arm_parts

ROOT = Path(__file__).resolve().parent.parent

TOUCH = 0.03
"""A hand that rests on a body: its capsule within this much (m) of the body's surface, either way."""


def test_the_hold_watches_the_whole_arm() -> None:
    lib = load_library("running")
    names = lib.part_names
    for side in ("left", "right"):
        arm = {names[i] for i in _arm_parts(lib, [names.index(f"{side}_hand")])}
        assert arm == {f"{side}_hand", f"{side}_lower_arm", f"{side}_upper_arm"}
    assert K.CATCH_ARM_DEPTH < 0.05  # under issue 10's 5 cm


def _surface_gap(hands: np.ndarray, hr: np.ndarray, body: np.ndarray, br: np.ndarray) -> float:
    """The least distance (m) from any hand capsule to the body's surface (negative: inside)."""
    from tests.independent.geometry import segment_segment_distance

    d = segment_segment_distance(hands[:, None, 0], hands[:, None, 1], body[None, :, 0], body[None, :, 1])
    return float((d - hr[:, None] - br[None, :]).min())


@pytest.mark.slow
def test_two_chasers_catch_with_their_hands_on_the_runaway(tmp_path: Path) -> None:
    """two-chasers' first 3 s at depth 2: both chasers grab the runaway, no parts of any two bodies more than
    5 cm in each other (4 frames, 18.4 cm, when the catchers ran on into the runaway), and at each catch
    the catcher's hand touches the runaway."""
    from compiler.driver import compile_file
    from runtime.commands.common import write_plan
    from runtime.planner import SearchLimits, plan_story
    from tests.catalogs import builtin_catalog
    from tests.independent import measure
    from tests.independent.load import load_scene

    story = compile_file(ROOT / "stories" / "two-chasers.story", catalog=builtin_catalog()).story
    story = dataclasses.replace(story, length=3.0)
    libs = {n: load_library(n) for n in sorted({c.library for c in story.characters})}
    tl = plan_story(story, libs, limits=SearchLimits(depth=2), jobs=1)
    write_plan(tl, story, tmp_path)
    m = measure(tmp_path)["interpenetration"]
    assert m["frames_over_5cm"] == 0, m["deepest"]
    scene = load_scene(tmp_path)
    catches = [e for e in scene.events if e["kind"] == "catch"]
    assert len(catches) >= 2
    for e in catches:
        att, vic = scene.char(e["who"]), scene.char(e["other"])
        f = int(round(e["time"] * scene.fps))
        hands = [att.part_names.index(n) for n in ("left_hand", "right_hand")]
        gap = _surface_gap(att.capsules[f, hands], att.radii[hands], vic.capsules[f], vic.radii)
        assert -TOUCH <= gap <= TOUCH, (e, gap)
