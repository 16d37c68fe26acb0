"""The scene's contact pass over the clips as performed (issue 10 item 2, ``contact.first_hits(performed=True)``)
and the solid rule's striking limb (``pruning.striking``), on the toy library's jab."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from runtime.planner.batch import root_batch
from runtime.planner.contact import first_hits
from runtime.planner.game import NEVER, Game, PlayerState
from runtime.planner.pruning import striking

from .planner_scenes import action, duel, view

DISTANCES = np.round(np.arange(0.30, 1.01, 0.05), 2)


def jab_at(distance: float) -> Game:
    """A begins the toy jab (active frames 8-16) at tick 0 facing B, who stands in guard ``distance`` away."""
    g = duel(distance)
    g.root[0] = PlayerState(action("jab_0"), 0, 0.0, 0.0, 0.0)
    return g


def contact(distance: float, lo: int, performed: bool) -> tuple[int, bool]:
    g = jab_at(distance)
    h = first_hits(g, root_batch(g), np.array([0]), np.array([lo]), np.array([int(view().dur[action("jab_0")])]),
                   performed=performed)
    return int(h.tick[0]), bool(h.blocked[0])


def test_the_scene_meets_a_blow_that_arrives_before_its_active_frames() -> None:
    """Close in, the jab's fist reaches B before frame 8: the search (active frames) sees the touch only
    from there, the scene where it happens; never later than the search."""
    start = int(view().active[action("jab_0"), 0])
    early = 0
    for d in DISTANCES:
        searched, _ = contact(float(d), 0, False)
        played, _ = contact(float(d), 0, True)
        assert played <= searched
        assert searched == NEVER or searched >= start
        early += played < start
    assert early > 0


def test_a_touch_after_the_active_frames_is_a_block() -> None:
    """After its active frames the jab is coming back: a touch there stops it (a block: no damage, no
    response), where the search sees nothing."""
    end = int(view().active[action("jab_0"), 1])
    seen = 0
    for d in DISTANCES:
        searched, _ = contact(float(d), end, False)
        assert searched == NEVER
        played, blocked = contact(float(d), end, True)
        if played < NEVER:
            assert played >= end and blocked
            seen += 1
    assert seen > 0


def test_a_blows_upper_arm_is_solid_and_a_grabs_is_not() -> None:
    """The boxing library's jab: its hand and forearm are exempt facing an opponent once it strikes, its upper
    arm never (nothing moves an upper arm out of a body after the blow); a grab's arms close round the body."""
    from runtime.motion.libraries import load_library
    from runtime.planner.libview import build_view

    v = build_view(load_library("boxing"))
    names = list(v.lib.part_names)
    jab = np.array([next(a.index for a in v.lib.actions if a.name.startswith("jab"))])
    since = np.array([int(v.active[jab[0], 0])])
    ex = striking(v, jab, since, True)
    assert ex is not None
    assert ex[0, names.index("left_hand")] and ex[0, names.index("left_lower_arm")]
    assert not ex[0, names.index("left_upper_arm")] and ex.sum() == 2
    assert striking(v, jab, since - 1, True) is None  # not before the active frames
    grab = dataclasses.replace(v, is_catch=np.ones_like(v.is_catch))  # the same clip, taken as a grab
    ex = striking(grab, jab, since, True)
    assert ex is not None and ex[0, names.index("left_upper_arm")]


def test_the_search_still_tests_only_the_active_frames() -> None:
    """Without ``performed`` nothing changed: every contact of the jab found from tick 0 lies in its active frames."""
    lo_hi = view().active[action("jab_0")]
    for d in DISTANCES:
        t, _ = contact(float(d), 0, False)
        assert t == NEVER or lo_hi[0] <= t < lo_hi[1]
    assert math.isfinite(float(DISTANCES[0]))
