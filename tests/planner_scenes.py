"""Small scenes on the toy library for the planner tests."""

from __future__ import annotations

import math

import numpy as np

from compiler.compiled import CompetitiveTerms, CooperativeTerms
from runtime.planner.game import Game, Player, PlayerState, Rule
from runtime.planner.libview import LibView, build_view

from .toylib import build_toy_library

BOXER = CompetitiveTerms(10, 0, 10, 0.8, 1000, 1000, 1000, 10, 0, 0, 5)
PATH = CooperativeTerms(0, 10, 100000)
CHASER = CompetitiveTerms(10, 0, 10, 0.1, 0, 0, 0, 0, 100000, 0, 5)
RUNAWAY = CompetitiveTerms(10, 0, 10, 3.0, 0, 0, 0, 0, 0, 10, 5)

_VIEW: LibView | None = None


def view() -> LibView:
    global _VIEW
    if _VIEW is None:
        _VIEW = build_view(build_toy_library())
    return _VIEW


def action(name: str) -> int:
    return next(a.index for a in view().lib.actions if a.name == name)


def path(*points: tuple[float, float]) -> dict:
    return dict(path_xy=np.array(points, float).reshape(-1, 2), path_t=np.full(len(points), -1, np.int64),
                path_needs=np.zeros(len(points), bool))


def duel(distance: float = 1.0, *, heading_a: float = 0.0, heading_b: float = math.pi, b_action: str | None = None,
         b_start: int = 0, goal: tuple[float, float] | None = (5.0, 0.0), rules_b: tuple[Rule, ...] = (),
         folded: bool = False, lib_view: LibView | None = None) -> Game:
    """A facing B along +x; both follow a path to ``goal``."""
    v = lib_view or view()
    kw = path(goal) if goal is not None else {}
    a = Player("A", +1, v, BOXER, PATH, opponents=(1,), **kw)
    b = Player("B", -1, v, BOXER, PATH, opponents=(0,), rules=rules_b, **kw)
    sb = PlayerState(action(b_action), b_start, distance, 0.0, heading_b) if b_action else \
        PlayerState(action("guard_0"), 0, distance, 0.0, heading_b, zero_length=True)
    return Game([a, b], [PlayerState(action("guard_0"), 0, 0.0, 0.0, heading_a, zero_length=True), sb], 0, folded=folded)


def chase(distance: float = 2.0) -> Game:
    """Two chasers (A, B) after one runaway (C)."""
    v = view()
    a = Player("A", +1, v, CHASER, PATH, role="chases", opponents=(2,))
    b = Player("B", +1, v, CHASER, PATH, role="chases", opponents=(2,))
    c = Player("C", -1, v, RUNAWAY, PATH, role="flees", opponents=(0, 1))
    g = action("guard_0")
    return Game([a, b, c], [PlayerState(g, 0, 0.0, 0.0, 0.0, zero_length=True),
                            PlayerState(g, 0, 0.0, 1.0, -0.4, zero_length=True),
                            PlayerState(g, 0, distance, 0.3, 0.0, zero_length=True)], 0)


def random_duels(count: int, seed: int = 0) -> list[Game]:
    rng = np.random.default_rng(seed)
    v = view()
    games = []
    choosable = [a.index for a in v.lib.actions if v.choosable[a.index] and v.start_node[a.index] == 0]
    for k in range(count):
        b_act = v.lib.actions[int(rng.choice(choosable))].name if k % 2 else None
        games.append(duel(float(rng.uniform(0.55, 1.1)), heading_a=float(rng.uniform(-0.3, 0.3)),
                          heading_b=math.pi + float(rng.uniform(-0.3, 0.3)), b_action=b_act,
                          b_start=-int(rng.integers(0, 12)), folded=bool(k % 3 == 2)))
    return games
