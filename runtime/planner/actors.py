"""The scene's characters as the simulation tracks them, and how a decision's game is built from them.

An ``Actor`` is a character's committed state: its current action and
placement, its check point progress, its history of performed actions
(``Record``s).  ``build_game`` turns the actors at a decision moment into
the ``Game`` one search reasons about: the decider and its side (+1), its
current opponents (-1), and the opponents' opponents (+1), each with the
weights of its phase at that moment.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from compiler.compiled import Character

from . import constants as K
from .game import NEVER, Game, Player, PlayerState, Rule
from .libview import LibView

MAX_PLAYERS = 4
"""A search reasons about at most this many characters (the decider and the nearest others)."""


def ticks(seconds: float | None) -> int:
    return -1 if seconds is None else int(round(seconds * K.TICKS_PER_SECOND))


@dataclass
class Record:
    """One performed action."""

    act: int
    start: int
    end: int
    x: float
    y: float
    th: float
    forced: bool = False
    cut: bool = False
    cause: str | None = None
    sim: np.ndarray | None = None
    """(n, J, 3) floor-space joints simulated after the blow that forced this response."""


@dataclass(eq=False)
class Actor:
    index: int
    char: Character
    view: LibView
    enter: int
    act: int = 0
    t0: int = 0
    dur: int = 0
    x: float = 0.0
    y: float = 0.0
    th: float = 0.0
    forced: bool = False
    cause: int = -1
    landed: bool = False
    entered: bool = False
    ck: int = 0
    arrived: bool = False
    req_done: bool = False
    history: list[int] = field(default_factory=list)
    records: list[Record] = field(default_factory=list)
    reached: list[int | None] = field(default_factory=list)
    errors: list[float] = field(default_factory=list)
    struck_by_props: set[str] = field(default_factory=set)
    nodes: int = 0
    expanded: int = 0
    fine: int = 0
    before: int = 0
    after: int = 0
    decisions: int = 0

    @property
    def name(self) -> str:
        return self.char.name

    @property
    def end(self) -> int:
        return self.t0 + self.dur

    def pose(self, t: int) -> tuple[float, float, float]:
        """Floor x, y and heading at tick t of the current action (held after its end)."""
        f = min(max(t - self.t0, 0), self.dur)
        u, v, phi = (float(a) for a in self.view.root[self.act, f])
        c, s = math.cos(self.th), math.sin(self.th)
        return self.x + c * u - s * v, self.y + s * u + c * v, self.th + phi

    def begin(self, act: int, t: int, *, forced: bool = False, cause: int = -1, cause_name: str | None = None,
              sim: np.ndarray | None = None) -> Record:
        x, y, h = self.pose(t) if self.records or self.dur else (self.x, self.y, self.th)
        if self.records:
            last = self.records[-1]
            if t < last.end or last.end < 0:
                last.cut = t < last.end
            last.end = t
        self.act, self.t0, self.dur = act, t, int(self.view.dur[act])
        self.x, self.y, self.th = x, y, h
        self.forced, self.cause, self.landed = forced, cause, False
        self.history.append(act)
        rec = Record(act, t, t + self.dur, x, y, h, forced=forced, cause=cause_name, sim=sim)
        self.records.append(rec)
        return rec

    def active_opponents(self, t: int, actors: dict[str, "Actor"]) -> list[tuple["Actor", str]]:
        out = []
        for o in self.char.opponents:
            a = actors.get(o.name)
            if a is not None and a.entered and ticks(o.start) <= t:
                out.append((a, o.role))
        return out


def build_game(decider: Actor, t: int, actors: dict[str, Actor], rules_of, standing_props) -> Game:  # type: ignore[no-untyped-def]
    """The game of ``decider`` at tick ``t`` (the decider is player 0)."""
    members: list[Actor] = [decider]
    side = {decider.name: +1}
    frontier = [decider]
    for _ in range(2):  # opponents, then the opponents' opponents
        nxt = []
        for a in frontier:
            for o, _role in a.active_opponents(t, actors):
                if o.name in side or len(members) >= MAX_PLAYERS:
                    continue
                side[o.name] = -side[a.name]
                members.append(o)
                nxt.append(o)
        frontier = nxt
    for ally in decider.char.allies:
        a = actors.get(ally)
        if a is not None and a.entered and ally not in side and len(members) < MAX_PLAYERS:
            side[ally] = +1
            members.append(a)
    index = {a.name: i for i, a in enumerate(members)}
    players, root = [], []
    for a in members:
        phase = a.char.phase_at(t / K.TICKS_PER_SECOND)
        opps, roles = [], set()
        for o, role in a.active_opponents(t, actors):
            if o.name in index and side[o.name] != side[a.name]:
                opps.append(index[o.name])
                roles.add(role)
        role = "flees" if "flees" in roles else ("chases" if "chases" in roles else "fights")
        path = a.char.path
        players.append(Player(
            name=a.name, side=side[a.name], view=a.view, comp=phase.competitive, coop=phase.cooperative,
            role=role, opponents=tuple(opps),
            path_xy=np.array([cp.position for cp in path], float).reshape(-1, 2),
            path_t=np.array([ticks(cp.time) for cp in path], np.int64),
            path_needs=np.array([bool(cp.actions) for cp in path], bool),
            rules=tuple(rules_of(a, index, actors)),
        ))
        root.append(PlayerState(
            action=a.act, start=a.t0, x=a.x, y=a.y, heading=a.th, forced=a.forced,
            cause=_cause_index(a, index, actors) if a.cause >= 0 else -1,
            landed=a.landed, checkpoint=a.ck, arrived=a.arrived, req_done=a.req_done,
            history=tuple(a.history[-K.RECENT_ACTIONS:]), zero_length=a.dur == 0,
        ))
    enemies = np.zeros((len(members), len(members)), bool)
    for i, a in enumerate(members):
        for o, _ in a.active_opponents(t, actors):
            if o.name in index:
                enemies[i, index[o.name]] = enemies[index[o.name], i] = True
    return Game(players, root, t, 0, tuple(standing_props), enemies)


def _cause_index(a: Actor, index: dict[str, int], actors: dict[str, Actor]) -> int:
    for name, other in actors.items():
        if other.index == a.cause:
            return index.get(name, -2)
    return -2


def requirement_rules(a: Actor, index: dict[str, int], actors: dict[str, Actor]) -> list[Rule]:
    """The actor's requirements as search rules, with names resolved to players of this game."""
    rules = []
    for k, req in enumerate(a.char.requirements):
        start = ticks(req.start) if req.start is not None else -NEVER
        end = ticks(req.end) if req.end is not None else NEVER
        by = -1 if req.by is None else index.get(req.by, -2)
        after = None
        static = True
        if req.after_reaching is not None:
            who, idx = req.after_reaching
            if who in index:
                after = (index[who], idx)
            else:
                other = actors.get(who)
                static = other is not None and other.ck > idx
        rules.append(Rule(
            sign=+1 if req.kind == "must" else -1, mask=a.view.mask(req.tags), start=start, end=end,
            at=req.at, radius=req.radius if req.radius is not None else K.CHECKPOINT_RADIUS,
            by=by, after=after, after_static=static, index=k,
        ))
    return rules
