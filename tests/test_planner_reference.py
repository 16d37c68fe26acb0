"""The fast planner chooses exactly what the plain reference planner chooses, with the same scores."""

from __future__ import annotations

import pytest

from runtime.planner.search import SearchLimits, search

from .planner_scenes import chase, random_duels
from .reference_planner import reference_search


def _same(fast, ref) -> None:  # type: ignore[no-untyped-def]
    action, sc, so, scored, _ = ref
    assert fast.action == action
    assert fast.s_comp == pytest.approx(sc, rel=1e-9, abs=1e-9)
    assert fast.s_coop == pytest.approx(so, rel=1e-9, abs=1e-9)
    assert [a for a, _, _ in fast.root_children] == [a for a, _, _ in scored]
    for (_, fc, fo), (_, rc, ro) in zip(fast.root_children, scored):
        assert fc == pytest.approx(rc, rel=1e-9, abs=1e-9)
        assert fo == pytest.approx(ro, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("depth", [1, 2, pytest.param(3, marks=pytest.mark.slow)])
@pytest.mark.parametrize("scene", range(6))
def test_duels_match_reference(depth: int, scene: int) -> None:
    game = random_duels(6, seed=11)[scene]
    _same(search(game, SearchLimits(depth)), reference_search(game, depth))


@pytest.mark.parametrize("depth", [1, 2, 3])
def test_two_chasers_match_reference(depth: int) -> None:
    game = chase()
    _same(search(game, SearchLimits(depth)), reference_search(game, depth))


@pytest.mark.slow
@pytest.mark.parametrize("depth, exact", [(3, False), (3, True)])
def test_narrow_far_plies_match_reference(depth: int, exact: bool) -> None:
    """A library with several clips of one kind: beyond the first plies one clip per kind is searched."""
    from runtime.planner.libview import build_view

    from .planner_scenes import duel
    from .toylib import build_toy_library

    v = build_view(build_toy_library(extra_steps=4))
    game = duel(0.9, lib_view=v)
    fast = search(game, SearchLimits(depth, exact=exact))
    ref = reference_search(game, depth, exact=exact)
    _same(fast, ref)
    if not exact:
        assert fast.stats.nodes < search(game, SearchLimits(depth, exact=True)).stats.nodes
    del v


@pytest.mark.parametrize("depth", [1, 2])
@pytest.mark.parametrize("start_s, distance, folded", [(0.5, 0.7, False), (2.5, 2.0, False), (2.5, 2.0, True), (1.0, 1.4, False)])
def test_requirements_and_guidance_match_reference(depth: int, start_s: float, distance: float, folded: bool) -> None:
    """A knock-down of B by A required from ``start_s`` for 3 s: met inside the tree (discounted by its
    lateness, ``REQUIREMENT_DISCOUNT``) or due beyond it (the leaf estimate, ``runtime.planner.guidance``),
    with a must-not on A's fall beside it."""
    import numpy as np

    from runtime.planner.game import Rule

    from .planner_scenes import duel, view

    v = view()
    fall = np.array(["fall" in t for t in v.tags], bool)
    start = int(start_s * 60)
    rules = (Rule(+1, fall, start, start + 180, by=0), Rule(-1, fall, 0, 600, index=1))
    game = duel(distance, rules_b=rules, folded=folded)
    _same(search(game, SearchLimits(depth)), reference_search(game, depth))


@pytest.mark.parametrize("depth", [1, 2])
@pytest.mark.parametrize("first, due, next_due", [((0.5, 0.3), 150, 400), ((0.5, 0.3), 150, 200), ((0.0, 0.0), 100, 130),
                                                  ((4.0, 2.0), 90, 400), ((3.0, -1.0), 200, 400)])
def test_timed_path_like_reference(depth: int, first: tuple[float, float], due: int, next_due: int) -> None:
    """Arrived at a timed check point before its time, a character waits there, paying for the next one
    only as it would be late leaving at this one's time; one too far to reach by its time costs the leaf
    the metres it will be short (``guidance.path_lateness``)."""
    import numpy as np

    from .planner_scenes import duel

    game = duel(0.8)
    for p in game.players:
        p.path_xy = np.array([first, [3.0, 2.0]])
        p.path_t = np.array([due, next_due], np.int64)
        p.path_needs = np.zeros(2, bool)
    _same(search(game, SearchLimits(depth)), reference_search(game, depth))


@pytest.mark.parametrize("depth", [1, 2])
@pytest.mark.parametrize("at, start_s, folded, on_path", [((1.5, 0.5), 0.0, False, False), ((3.0, 1.0), 1.0, False, False),
                                                          ((3.0, 1.0), 1.0, True, False), ((0.8, 0.0), 0.0, False, True)])
def test_placed_knockdown_like_reference(depth: int, at: tuple[float, float], start_s: float, folded: bool,
                                         on_path: bool) -> None:
    """A knock-down of B by A required at a place: the leaf estimate charges the seconds before both could
    be there (``guidance.place_eta``); ``on_path``, the place is B's check point and the knock-down counts
    once B has reached it (arrived, not only passed: ``at the last check point``)."""
    import numpy as np

    from runtime.planner.game import Rule

    from .planner_scenes import duel, view

    v = view()
    fall = np.array(["fall" in t for t in v.tags], bool)
    start = int(start_s * 60)
    after = (1, 0) if on_path else None
    rules = (Rule(+1, fall, start, 600, at=at, by=0, after=after),)
    game = duel(0.8, rules_b=rules, folded=folded)
    if on_path:
        b = game.players[1]
        b.path_xy = np.array([at])
        b.path_t = np.array([-1], np.int64)
        b.path_needs = np.ones(1, bool)
    _same(search(game, SearchLimits(depth)), reference_search(game, depth))
