"""A game: the characters one search reasons about, their sides, weights and directions.

A decision of character X builds a ``Game`` from the scene at that moment:
X and its allies on the max side (+1), X's current opponents on the min side
(-1), each with the weights of its phase at that moment, its check points
and action requirements in planner ticks, and its library view.  The search
never looks at the ``CompiledStory`` itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from compiler.compiled import CompetitiveTerms, CooperativeTerms

from . import constants as K
from .libview import LibView

NEVER = 1 << 40
"""A tick later than any story."""


@dataclass(frozen=True)
class Rule:
    """An action requirement in ticks: +w_a (sign +1) or -w_a (sign -1) when a matching action starts."""

    sign: int
    mask: np.ndarray
    """(A,) actions that match the requirement's tags."""
    start: int
    end: int
    """Active while start <= tick < end."""
    at: tuple[float, float] | None = None
    radius: float = K.CHECKPOINT_RADIUS
    by: int = -1
    """Only when forced by a blow of this player (-1: any cause; -2: someone outside the game)."""
    after: tuple[int, int] | None = None
    """Only once player ``after[0]`` has passed check point ``after[1]`` (players in the game)."""
    after_static: bool = True
    """For ``after`` conditions on someone outside the game: whether it already holds."""
    index: int = 0
    """Position of the requirement in the character's list (for reports)."""
    cause_mask: np.ndarray | None = None
    """(A of the ``by`` player's view,) only when the blow that forces the action is one of these
    actions of ``by`` (``HERO lands a right hook on BRUTE``: BRUTE's response to a hook of HERO's)."""


@dataclass(eq=False)
class Player:
    name: str
    side: int
    """+1: the planning side (max); -1: its opponents (min)."""
    view: LibView
    comp: CompetitiveTerms
    coop: CooperativeTerms
    role: str = "fights"
    """``fights``, ``chases`` or ``flees``: how it relates to its opponents."""
    opponents: tuple[int, ...] = ()
    """Indices of the players it competes against (always on the other side)."""
    path_xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    path_t: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    """Tick of each check point (-1: no time)."""
    path_needs: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    """Whether each check point requires an action before the character moves on."""
    rules: tuple[Rule, ...] = ()

    @property
    def q_d(self) -> float:
        return math.radians(self.comp.q_d)


@dataclass(frozen=True)
class PlayerState:
    """Where a player stands at the root of a search."""

    action: int
    start: int
    """Tick its current action started (may be before the root)."""
    x: float
    y: float
    heading: float
    """Placement of the current action's frame: floor position and heading (radians)."""
    forced: bool = False
    cause: int = -1
    landed: bool = False
    checkpoint: int = 0
    arrived: bool = False
    req_done: bool = False
    history: tuple[int, ...] = ()
    """Most recent last; the search keeps ``RECENT_ACTIONS`` of them."""
    zero_length: bool = False
    """A start-of-scene placeholder: the player must choose at ``start``."""


@dataclass(eq=False)
class Game:
    players: list[Player]
    root: list[PlayerState]
    time: int
    """The root's tick."""
    mover: int = 0
    """The player deciding at the root."""
    standing_props: tuple[tuple[float, float, float, float, float], ...] = ()
    """(cx, cy, half_length, half_width, heading) boxes that block movement."""
    enemies: np.ndarray | None = None
    """(C, C) who can strike whom; by default players of different sides."""
    prop_heights: tuple[float, ...] = ()
    """Each standing prop's height, metres, in ``standing_props``' order (none given: as tall as a body reaches)."""
    folded: bool = False
    """The baseline of [1]: cooperative terms folded into the single min-max objective
    (S_comp takes side * (F_comp + F_coop), S_coop stays 0) instead of the paper's separate sum."""
    guide: tuple | None = None
    """``guidance.aims(game)`` once computed: the requirements its leaves are guided toward (a cache)."""

    @property
    def size(self) -> int:
        return len(self.players)

    def is_enemy(self, i: int, j: int) -> bool:
        if self.enemies is not None:
            return bool(self.enemies[i, j])
        return self.players[i].side != self.players[j].side
