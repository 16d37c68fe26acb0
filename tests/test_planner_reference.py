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
