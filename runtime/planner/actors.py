"""The scene's characters as the simulation tracks them, and how a decision's game is built from them.

An ``Actor`` is a character's committed state: the action it performs now
and where, its progress along its check points (``PathProgress``), its
history of performed actions (``Record``s); beside it, apart from that state,
what its searches cost (``SearchTotals``).  ``build_game`` turns the actors
at a decision moment into the ``Game`` one search reasons about: the decider
and its side (+1), its current opponents (-1), and the opponents' opponents
(+1), each with the weights of its phase at that moment.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from compiler.compiled import Character

from . import constants as K
from .game import NEVER, Game, Player, PlayerState, Rule
from .geometry import place
from .libview import REACTION, LibView, chosen_from
from .props import detour
from .pruning import Obstacle, SolidGame, begun_depth
from .search import SearchStats

MAX_PLAYERS = 4
"""A search reasons about at most this many characters (the decider and the nearest others)."""


def ticks(seconds: float | None) -> int:
    """Seconds on the planner's clock (``constants.TICKS_PER_SECOND``), rounded; -1 for None."""
    return -1 if seconds is None else int(round(seconds * K.TICKS_PER_SECOND))


@dataclass
class Record:
    """One performed action."""

    action: int
    start: int
    """Tick it began."""
    end: int
    """Tick it ended: its natural end, or the tick it was cut or the next action began."""
    x: float
    y: float
    heading: float
    """Its action frame on the floor: position, metres, and heading, radians."""
    forced: bool = False
    """Forced by a blow or a collision, not chosen."""
    cut: bool = False
    """Ended before its last frame."""
    cause: str | None = None
    """Who struck the blow that forced it (None: chosen, or forced by a prop)."""
    sim: np.ndarray | None = None
    """(n, J, 3) floor-space joints simulated after the blow that forced this response."""
    offset: np.ndarray | None = None
    """(n, 2) floor displacement of the whole body at each tick from ``start`` (held after its last row):
    a body thrown by a moving prop (``props.throw``); None: none."""


@dataclass
class PathProgress:
    """How far a character has come along its check points (kept by ``directions.Directions``)."""

    checkpoint: int = 0
    """Index of the check point it is heading for (the path's length once all are passed)."""
    arrived: bool = False
    """It is within reach of that check point, waiting for its time or its required action."""
    required_done: bool = False
    """The action that check point requires has been performed there."""
    reached: list[int | None] = field(default_factory=list)
    """Tick each check point was first reached (None: not yet)."""
    closest: list[float] = field(default_factory=list)
    """Closest distance to each check point so far, metres (inf: not tried yet)."""

    @classmethod
    def along(cls, checkpoints: int) -> PathProgress:
        """The progress of a character who has not set out along its ``checkpoints`` yet."""
        return cls(reached=[None] * checkpoints, closest=[math.inf] * checkpoints)


@dataclass
class SearchTotals(SearchStats):
    """An actor's search statistics summed over its decisions (the planner's metrics report them)."""

    decisions: int = 0

    def decided(self, stats: SearchStats) -> None:
        """Count one more decision, which cost ``stats``."""
        self.add(stats)
        self.decisions += 1


@dataclass(eq=False)
class Actor:
    """A character as the scene has committed it so far (the search never edits it)."""

    index: int
    """Position in its component's cast order (``cause`` refers to actors by it)."""
    char: Character
    view: LibView
    enters: int
    """Tick it enters the scene."""
    action: int = 0
    """The action it performs now."""
    start: int = 0
    """Tick the current action began."""
    duration: int = 0
    """Ticks the current action lasts (0: the placeholder before its first choice)."""
    x: float = 0.0
    y: float = 0.0
    heading: float = 0.0
    """The current action's frame on the floor: position, metres, and heading, radians."""
    forced: bool = False
    """The current action was forced by a blow or a collision."""
    cause: int = -1
    """Index of the actor whose blow forced it (-1: none)."""
    landed: bool = False
    """The current attack has landed or been blocked (an attack strikes once)."""
    entered: bool = False
    path: PathProgress = field(default_factory=PathProgress)
    history: list[int] = field(default_factory=list)
    """Every action begun, in order."""
    records: list[Record] = field(default_factory=list)
    offset: np.ndarray | None = None
    """The current action's ``Record.offset`` (a throw by a moving prop), or None."""
    thrown_by: str | None = None
    """The moving prop whose throw the current action is (it is not tested against that prop again)."""
    stats: SearchTotals = field(default_factory=SearchTotals)

    @property
    def name(self) -> str:
        return self.char.name

    @property
    def end(self) -> int:
        return self.start + self.duration

    def frame(self, t: int) -> int:
        """Frame of the current action at tick t (held at its last frame after its end)."""
        return min(max(t - self.start, 0), self.duration)

    def pose(self, t: int) -> tuple[float, float, float]:
        """Floor x, y and heading at tick t of the current action (held after its end)."""
        u, v, phi = (float(a) for a in self.view.root[self.action, self.frame(t)])
        c, s = math.cos(self.heading), math.sin(self.heading)
        x, y = place(u, v, self.x, self.y, c, s)
        if self.offset is not None:
            o = self.offset[min(max(t - self.start, 0), len(self.offset) - 1)]
            x, y = x + float(o[0]), y + float(o[1])
        return x, y, self.heading + phi

    def begin(self, action: int, t: int, *, forced: bool = False, cause: int = -1, cause_name: str | None = None,
              sim: np.ndarray | None = None, offset: np.ndarray | None = None,
              at: tuple[float, float, float] | None = None) -> Record:
        """Begin ``action`` at tick t, placed where the body is now (or at ``at``: x, y, heading)."""
        x, y, h = self.pose(t) if self.records or self.duration else (self.x, self.y, self.heading)
        if self.records:
            last = self.records[-1]
            if t < last.end or last.end < 0:
                last.cut = t < last.end
            last.end = t
        if at is not None:
            x, y, h = at
        self.action, self.start, self.duration = action, t, int(self.view.dur[action])
        self.x, self.y, self.heading = x, y, h
        self.forced, self.cause, self.landed = forced, cause, False
        self.offset, self.thrown_by = offset, None
        self.history.append(action)
        rec = Record(action, t, t + self.duration, x, y, h, forced=forced, cause=cause_name, sim=sim, offset=offset)
        self.records.append(rec)
        return rec

    def carried_frame(self, t: int) -> tuple[float, float]:
        """The current action's floor frame (x, y) carried by its ``offset`` as it stands at tick t: where a
        search, which has no offsets, places the action (a pushed response or a guard driven back is drawn
        there, not where it began; issue 10, spiral-knockdown: a boxer circling onto the hand of a fallen
        fighter pushed 20 cm from where its opponent's search saw it)."""
        if self.offset is None:
            return self.x, self.y
        o = self.offset[min(max(t - self.start, 0), len(self.offset) - 1)]
        return self.x + float(o[0]), self.y + float(o[1])

    def carry(self, t: int, push: np.ndarray) -> None:
        """Carry the body along the floor by ``push`` (n, 2), row k at tick t + k (held after its last row),
        from tick t on through the rest of the current action: its ``offset`` (and its record's) gains the
        push, zero before t.  A guard driven back by the blow it stopped (``Simulation.blow``)."""
        rows = self.duration + 1
        k = np.clip(np.arange(rows) - (t - self.start), 0, len(push) - 1)
        add = np.where((np.arange(rows) >= t - self.start)[:, None], push[k], 0.0)
        self.offset = add if self.offset is None else self.offset[np.minimum(np.arange(rows), len(self.offset) - 1)] + add
        if self.records:
            self.records[-1].offset = self.offset

    def opposes(self, other: Actor) -> bool:
        """Whether either names the other as an opponent (at any time): the solid rule's test for
        exempting a striking part."""
        return (other.name in {o.name for o in self.char.opponents}
                or self.name in {o.name for o in other.char.opponents})

    def active_opponents(self, t: int, actors: dict[str, Actor]) -> list[tuple[Actor, str]]:
        out = []
        for o in self.char.opponents:
            a = actors.get(o.name)
            if a is not None and a.entered and ticks(o.start) <= t:
                out.append((a, o.role))
        return out


def build_game(decider: Actor, t: int, actors: dict[str, Actor], rules_of, standing_props,  # type: ignore[no-untyped-def]
               prop_heights: tuple[float, ...] = ()) -> Game:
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
            name=a.name, side=side[a.name], view=chosen_from(a.view, phase.motions), comp=phase.competitive,
            coop=phase.cooperative,
            role=role, opponents=tuple(opps),
            path_xy=_round_props(a, t, standing_props),
            path_t=np.array([ticks(cp.time) for cp in path], np.int64),
            path_needs=np.array([bool(cp.actions) for cp in path], bool),
            rules=tuple(rules_of(a, index, actors)),
        ))
        ax, ay = a.carried_frame(t)
        root.append(PlayerState(
            action=a.action, start=a.start, x=ax, y=ay, heading=a.heading, forced=a.forced,
            cause=_cause_index(a, index, actors) if a.cause >= 0 else -1,
            landed=a.landed, checkpoint=a.path.checkpoint, arrived=a.path.arrived, req_done=a.path.required_done,
            history=tuple(a.history[-K.RECENT_ACTIONS:]), zero_length=a.duration == 0,
        ))
    enemies = np.zeros((len(members), len(members)), bool)
    for i, a in enumerate(members):
        for o, _ in a.active_opponents(t, actors):
            if o.name in index:
                enemies[i, index[o.name]] = enemies[index[o.name], i] = True
    return SolidGame(players, root, t, 0, tuple(standing_props), enemies, prop_heights=tuple(prop_heights),
                     obstacles=obstacles_near(decider, t, actors, set(index)))


def obstacles_near(decider: Actor, t: int, actors: dict[str, Actor], members: set[str]) -> tuple[Obstacle, ...]:
    """The characters of the scene outside the game whose roots are within ``SOLID_OBSTACLE_RADIUS`` of
    the decider's at tick t, as obstacles of its search (their committed actions), in cast order."""
    x, y, _ = decider.pose(t)
    out = []
    for name, a in actors.items():
        if name in members or not a.entered:
            continue
        ax, ay, _ = a.pose(t)
        if math.hypot(ax - x, ay - y) < K.SOLID_OBSTACLE_RADIUS:
            out.append(Obstacle(a.view, a.action, a.start, a.duration, a.x, a.y, a.heading, a.offset))
    return tuple(out)


def clear_clip(a: Actor, clips: list[int], t: int, actors: dict[str, Actor]) -> int:
    """Of ``clips`` (in order of preference), the first that, begun by ``a`` at tick t where it stands,
    passes into no other body within ``SOLID_OBSTACLE_RADIUS`` as they are committed (the solid rule's
    measure, the striking parts exempt facing an opponent: ``pruning.begun_depth``), tested every
    ``PERFORMED_STEP`` ticks; when every one does, the least deep (the first on ties).

    The search judges one clip per variant group (``LibView.variant_of``) every ``PENETRATION_STEP``
    ticks, and the scene performs one clip of the group: clips of a group move alike
    (``VARIANT_METRES``) but their arms and legs do not, and a limb can cross another between two of
    the search's samples (pincer-close: a turn's arm 9 cm through the ally's at a tick between them),
    so the clip performed is tested itself, finely."""
    x, y, h = a.pose(t) if a.records or a.duration else (a.x, a.y, a.heading)
    others = []
    for o in actors.values():
        if o is a or not o.entered or math.dist(o.pose(t)[:2], (x, y)) >= K.SOLID_OBSTACLE_RADIUS:
            continue
        enemy = a.opposes(o)
        others.append((Obstacle(o.view, o.action, o.start, o.duration, o.x, o.y, o.heading, o.offset), enemy))
    if not others:
        return clips[0]
    best, best_depth = clips[0], math.inf
    for clip in clips:
        d = int(a.view.dur[clip])
        tk = np.append(np.arange(t + K.PERFORMED_STEP, t + d, K.PERFORMED_STEP), t + d)
        me = Obstacle(a.view, clip, t, d, x, y, h)
        depth = max(float(begun_depth(me, ob, tk, enemy).max()) for ob, enemy in others)
        if depth <= 0.0:
            return clip
        if depth < best_depth:
            best, best_depth = clip, depth
    return best


def _round_props(a: Actor, t: int, standing_props) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The actor's check points as its path term aims at them: the one it heads for now, when a standing
    prop is in the way and it asks for no action there, replaced by a corner round it (``props.detour``)."""
    path = a.char.path
    xy = np.array([cp.position for cp in path], float).reshape(-1, 2)
    k = a.path.checkpoint
    if standing_props and k < len(path) and not path[k].actions:
        x, y, _ = a.pose(t)
        xy[k] = detour((x, y), (float(xy[k, 0]), float(xy[k, 1])), tuple(standing_props))
    return xy


def _cause_index(a: Actor, index: dict[str, int], actors: dict[str, Actor]) -> int:
    for name, other in actors.items():
        if other.index == a.cause:
            return index.get(name, -2)
    return -2


def requirement_rules(a: Actor, index: dict[str, int], actors: dict[str, Actor]) -> list[Rule]:
    """The actor's requirements as search rules, with names resolved to players of this game.

    A blow or a catch asked of someone else on this actor (``Requirement.event``, held by the
    striker) is scored here, on the response the blow forces on this actor (``event_rules``); the
    striker's own list gives it no rule.  ``stays down until T`` is a fall begun late enough that the
    get-up, which follows a fall, has not begun by T."""
    rules = []
    for k, req in enumerate(a.char.requirements):
        if req.event is not None:
            continue
        start = ticks(req.start) if req.start is not None else -NEVER
        end = ticks(req.end) if req.end is not None else NEVER
        if req.down_until is not None:
            falls = a.view.mask(req.tags)
            longest = int(a.view.dur[falls].max()) if falls.any() else 0
            start = max(start, ticks(req.down_until) - longest)
        by = -1 if req.by is None else index.get(req.by, -2)
        after = None
        static = True
        if req.after_reaching is not None:
            who, idx = req.after_reaching
            if who in index:
                after = (index[who], idx)
            else:
                other = actors.get(who)
                static = other is not None and other.path.reached[idx] is not None
        rules.append(Rule(
            sign=+1 if req.kind == "must" else -1, mask=a.view.mask(req.tags), start=start, end=end,
            at=req.at, radius=req.radius if req.radius is not None else K.CHECKPOINT_RADIUS,
            by=by, after=after, after_static=static, index=k,
        ))
    return rules + event_rules(a, index, actors)


def event_rules(a: Actor, index: dict[str, int], actors: dict[str, Actor]) -> list[Rule]:
    """Rules on ``a`` for the blows and catches other characters must land on it: any response forced
    on ``a`` by a blow of the striker with the required action, in the window (and place)."""
    rules = []
    reactions = a.view.category == REACTION
    for name in sorted(actors):
        striker = actors[name]
        if striker is a:
            continue
        for k, req in enumerate(striker.char.requirements):
            if req.event is None:
                continue
            if req.on is None:
                if not any(o.name == a.name for o in striker.char.opponents):
                    continue
            elif req.on != a.name:
                continue
            by = index.get(name, -2)
            rules.append(Rule(
                sign=+1 if req.kind == "must" else -1, mask=reactions,
                start=ticks(req.start) if req.start is not None else -NEVER,
                end=ticks(req.end) if req.end is not None else NEVER,
                at=req.at, radius=req.radius if req.radius is not None else K.CHECKPOINT_RADIUS,
                by=by, index=k, cause_mask=striker.view.mask(req.tags),
            ))
    return rules
