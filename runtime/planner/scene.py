"""The scene: characters decide, act and collide over the story's length.

Time runs in ticks (60 per second).  Whenever a character's action ends it
plans its next one by a game-tree search against its current opponents
(``actors.build_game`` + ``search``) and commits it.  Between decisions the
committed actions play out for real: blows land (the same contact rules as
in the search), Jakobsen's method shapes the first frames after each, and the
nearest response motion is forced; moving props knock down whoever they
meet.  What the committed actions mean for the story's directions (check
points reached, requirements met or missed) is kept apart, in
``directions.Directions``, which the loop feeds every action begun and every
span of ticks played out.

Characters linked by fights, chases or teams form a *component*; components
never interact, so each is simulated on its own (in parallel processes when
asked) and the results are merged in cast order: any ``jobs`` gives the
same bytes.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from compiler.compiled import CompiledStory, Prop
from runtime.progress import Progress
from runtime.timeline import BlockDetail, BlowDetail, Event, PropCollisionDetail

from . import constants as K
from .actors import Actor, PathProgress, build_game, requirement_rules, ticks
from .batch import root_batch
from .contact import Hits, first_hits, response_tag
from .directions import Directions
from .game import Game, Player, PlayerState
from .geometry import place3, turn3
from .libview import LibView
from .physics import heading_frame, match_response, simulate
from .search import SearchLimits, SubtreePool, search


@dataclass
class ComponentResult:
    """One component simulated: its actors as committed, its events, its requirements' verdicts."""

    names: list[str]
    actors: list[Actor]
    events: list[Event] = field(default_factory=list)
    requirements: list[dict] = field(default_factory=list)
    """``Directions.status()``: one ``{"v": "met" | "missed", "who", "index"}`` per requirement."""


def components(story: CompiledStory) -> list[list[str]]:
    """Groups of characters linked by opponents or allies, each in cast order."""
    parent = {c.name: c.name for c in story.characters}

    def find(n: str) -> str:
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    for c in story.characters:
        for o in c.opponents:
            if o.name in parent:
                parent[find(o.name)] = find(c.name)
        for a in c.allies:
            if a in parent:
                parent[find(a)] = find(c.name)
    groups: dict[str, list[str]] = {}
    for c in story.characters:
        groups.setdefault(find(c.name), []).append(c.name)
    return list(groups.values())


def initial_heading(story: CompiledStory, name: str) -> float:
    c = story.character(name)
    if c.facing is not None:
        return math.radians(c.facing)
    target = c.facing_target
    if target is None and c.opponents:
        target = c.opponents[0].name
    if target is not None:
        t = story.character(target)
        return math.atan2(t.start[1] - c.start[1], t.start[0] - c.start[0])
    return 0.0


def jitters(story: CompiledStory) -> dict[str, tuple[float, float, float]]:
    """The seed's small perturbation of every start pose (x, y in metres, heading in radians), in cast order."""
    rng = np.random.default_rng(story.seed)
    out = {}
    for c in story.characters:
        dx, dy = rng.uniform(-K.START_JITTER_METRES, K.START_JITTER_METRES, 2)
        dh = rng.uniform(-math.radians(K.START_JITTER_DEGREES), math.radians(K.START_JITTER_DEGREES))
        out[c.name] = (float(dx), float(dy), float(dh))
    return out


class Simulation:
    """One component's characters over the story: decide, act, collide; ``run()`` returns the result."""

    def __init__(self, story: CompiledStory, names: list[str], views: dict[str, LibView], *,
                 limits: SearchLimits = SearchLimits(), progress: Progress | None = None,
                 pool: SubtreePool | None = None) -> None:
        self.story = story
        self.end_tick = ticks(story.length)
        self.limits = limits
        self.pool = pool
        self.progress = progress
        jit = jitters(story)
        self.actors: dict[str, Actor] = {}
        for i, name in enumerate(names):
            c = story.character(name)
            dx, dy, dh = jit[name]
            self.actors[name] = Actor(index=i, char=c, view=views[c.library], enters=max(0, ticks(c.enters)),
                                      x=c.start[0] + dx, y=c.start[1] + dy, heading=initial_heading(story, name) + dh,
                                      path=PathProgress.along(len(c.path)))
        self.order = [self.actors[n] for n in names]
        self.moving_props = [p for p in story.props if p.end is not None and p.speed > 0]
        self.standing = tuple(
            (p.start[0], p.start[1], p.size[0] / 2, p.size[1] / 2, math.radians(p.heading))
            for p in story.props if p.end is None or p.speed <= 0
        )
        self.events: list[Event] = []
        self.directions = Directions(story, self.order, self.events)
        self.last_contact = 0
        """The tick of the latest blow or collision applied (contacts are searched from there on)."""

    # ---- the loop --------------------------------------------------------
    def run(self) -> ComponentResult:
        t = 0
        while True:
            for a in self.order:
                if not a.entered and a.enters <= t:
                    self.enter(a, t)
            # characters whose actions end together choose together: each from the same state, none
            # seeing what the others have just chosen (each tree lets them answer its choice)
            due = [a for a in self.order if a.entered and a.end <= t]
            chosen = [(a, self.choose(a, t)) for a in due]
            for a, act in chosen:
                self.begin(a, self.pick_variant(a, act), t)
            if self.progress:
                self.progress(min(t, self.end_tick), self.end_tick)
            if t >= self.end_tick:
                break
            t_next = self.play_out(t)
            self.directions.advance(t, t_next)
            t = t_next
        self.directions.finish()
        return ComponentResult([a.name for a in self.order], self.order, self.events, self.directions.status())

    def play_out(self, t: int) -> int:
        """Play the committed actions on from tick t, blows and collisions included, to the next tick
        where someone must choose (or enters, or the story ends); that tick."""
        t_next = min([a.end for a in self.order if a.entered] + [a.enters for a in self.order if not a.entered]
                     + [self.end_tick])
        t_next = max(t_next, t + 1)
        lo = t + 1
        while True:  # a blow forces a response, which may end sooner: the next decision moves up
            t_next = min([t_next] + [a.end for a in self.order if a.entered])
            if self.step_contacts(lo, t_next) is None:
                return t_next
            lo = self.last_contact

    def enter(self, a: Actor, t: int) -> None:
        a.entered = True
        view = a.view
        rest = view.out_actions(view.rest_node)
        a.action, a.start, a.duration = int(rest[0]), t, 0
        if t > 0:
            self.events.append(Event(t / K.TICKS_PER_SECOND, "enter", a.name))

    def choose(self, a: Actor, t: int) -> int:
        """The action ``a`` chooses at tick ``t`` by its game tree (its variant is picked on beginning)."""
        game = build_game(a, t, self.actors, requirement_rules, self.standing)
        game.folded = self.limits.folded
        phase = a.char.phase_at(t / K.TICKS_PER_SECOND)
        # the limits' depth overrides every character's intelligence in its phase
        limits = dataclasses.replace(self.limits, depth=self.limits.depth or phase.intelligence)
        result = search(game, limits, self.pool)
        a.stats.decided(result.stats)
        return result.action

    @staticmethod
    def pick_variant(a: Actor, action: int) -> int:
        """The least recently performed clip of the chosen action's variant group (lowest index on ties)."""
        group = a.view.variants(action)
        if group.size == 1:
            return int(group[0])
        recent = a.history[-K.VARIANT_MEMORY:]
        last = {g: max((i for i, h in enumerate(recent) if h == g), default=-1) for g in group}
        return int(min(group, key=lambda g: (last[int(g)], int(g))))

    def begin(self, a: Actor, act: int, t: int, *, forced: bool = False, cause: Actor | None = None,
              sim: np.ndarray | None = None) -> None:
        a.begin(act, t, forced=forced, cause=-1 if cause is None else cause.index,
                cause_name=None if cause is None else cause.name, sim=sim)
        self.directions.began(a, act, t, forced, cause)

    # ---- blows and props ---------------------------------------------------
    def exec_game(self) -> tuple[Game, list[Actor]]:
        present = [a for a in self.order if a.entered]
        players, root = [], []
        for a in present:
            phase = a.char.phase_at(0)
            players.append(Player(a.name, +1, a.view, phase.competitive, phase.cooperative))
            root.append(PlayerState(a.action, a.start, a.x, a.y, a.heading, a.forced, -1, a.landed,
                                    zero_length=a.duration == 0))
        idx = {a.name: i for i, a in enumerate(present)}
        enemies = np.zeros((len(present), len(present)), bool)
        for a in present:
            for o in a.char.opponents:
                if o.name in idx:
                    enemies[idx[a.name], idx[o.name]] = enemies[idx[o.name], idx[a.name]] = True
        return Game(players, root, 0, 0, (), enemies), present

    def step_contacts(self, lo: int, hi: int) -> int | None:
        """Apply the earliest blow or prop collision in [lo, hi]; its tick, or None when there is none."""
        game, present = self.exec_game()
        hit_tick = None
        h: Hits | None = None
        if len(present) > 1:
            b = root_batch(game)
            h = first_hits(game, b, np.array([0]), np.array([lo]), np.array([hi]))
            if h.tick[0] <= hi:
                hit_tick = int(h.tick[0])
        prop = self.first_prop_collision(lo, hit_tick if hit_tick is not None else hi)
        if prop is not None and (hit_tick is None or prop[0] < hit_tick):
            t, a, p = prop
            self.prop_collision(a, p, t)
            self.last_contact = t
            return t
        if hit_tick is None or h is None:
            return None
        att, vic = present[int(h.attacker[0])], present[int(h.victim[0])]
        self.blow(att, vic, h, hit_tick)
        self.last_contact = hit_tick
        return hit_tick

    def blow(self, att: Actor, vic: Actor, h: Hits, t: int) -> None:
        view = vic.view
        part = view.lib.part_names[int(h.part[0])]
        speed = float(h.speed[0])
        blocked, catch = bool(h.blocked[0]), bool(h.catch[0])
        w = float(view.part_weight[int(h.part[0])])
        damage = 0.0 if blocked or catch else speed / K.VELOCITY_NORMALISER * w
        att.landed = True
        sec = t / K.TICKS_PER_SECOND
        if blocked:
            self.events.append(Event(sec, "blocked", att.name, vic.name, BlockDetail(part, att.view.lib.actions[att.action].name)))
            return
        kind = "catch" if catch else "hit"
        tag = response_tag(view, part, speed, catch, int(view.reeling[vic.action]))
        self.events.append(Event(sec, kind, att.name, vic.name, BlowDetail(
            damage=round(damage, 6), part=part, speed=round(speed, 3),
            action=att.view.lib.actions[att.action].name, response=tag or "",
        )))
        if tag is None:
            return
        tip_dir = self.tip_direction(att, t)
        struck = view.lib.parts[int(h.part[0])].joint_a
        clip, sim = self.physical_response(vic, tag, t, struck, tip_dir * speed * K.IMPULSE_TRANSFER)
        self.begin(vic, clip, t, forced=True, cause=att, sim=sim)

    def tip_direction(self, a: Actor, t: int) -> np.ndarray:
        """The floor-space direction the striking tip of ``a`` moves in at tick t (its heading if it is still)."""
        f = a.frame(t)
        v = a.view.tip[a.action, f] - a.view.tip[a.action, max(f - 1, 0)]
        d = turn3(v, math.cos(a.heading), math.sin(a.heading))
        n = float(np.linalg.norm(d))
        return d / n if n > 1e-9 else np.array([math.cos(a.heading), math.sin(a.heading), 0.0])

    def joints_at(self, a: Actor, t: np.ndarray) -> np.ndarray:
        """Floor-space joints (n, J, 3) of the actor's current action at ticks t."""
        lib = a.view.lib
        f = np.clip(t - a.start, 0, a.duration)
        pts = lib.joints[lib.offsets[a.action] + f].astype(np.float64)
        return place3(pts, a.x, a.y, math.cos(a.heading), math.sin(a.heading))

    def physical_response(self, vic: Actor, tag: str, t: int, struck: int, impulse: np.ndarray) -> tuple[int, np.ndarray]:
        lib = vic.view.lib
        n = K.PHYSICS_TICKS
        now, prev = self.joints_at(vic, np.array([t, t - 1]))
        targets = self.joints_at(vic, np.arange(t, t + n + 1))
        feet = [p.joint_a for p in lib.parts if p.name in ("left_foot", "right_foot")]
        support = min(feet, key=lambda j: now[j, 2]) if feet else None
        sim = simulate(now, prev, targets, lib.skeleton.parents, struck, impulse, support, n)
        x, y, h = vic.pose(t)
        rel = heading_frame(sim[-1], np.array([x, y]), h)
        vel = (heading_frame(sim[-1], np.array([x, y]), h) - heading_frame(sim[-2], np.array([x, y]), h)) * K.TICKS_PER_SECOND
        clips = vic.view.with_tag(tag)
        first = lib.joints[lib.offsets[clips]].astype(np.float64)
        second = lib.joints[lib.offsets[clips] + 1].astype(np.float64)
        k = match_response(rel, vel, first, (second - first) * K.TICKS_PER_SECOND)
        return int(clips[k]), sim

    def first_prop_collision(self, lo: int, hi: int) -> tuple[int, Actor, Prop] | None:
        best = None
        if not self.moving_props or lo > hi:
            return None
        tk = np.arange(lo, hi + 1, K.PROP_STEP)
        if tk[-1] != hi:
            tk = np.append(tk, hi)
        for p in self.moving_props:
            start = ticks(p.start_time)
            tt = tk[tk >= start]
            if tt.size == 0:
                continue
            centres = np.array([p.position_at(x / K.TICKS_PER_SECOND) for x in tt])
            hd = math.radians(p.heading)
            ca, sa = math.cos(hd), math.sin(hd)
            hl, hw, height = p.size[0] / 2, p.size[1] / 2, p.size[2]
            for a in self.order:
                if not a.entered or p.name in a.struck_by_props:
                    continue
                caps = self.caps_at(a, tt)  # (n, P, 2, 3)
                r = a.view.radii[None, :, None]
                dx = caps[..., 0] - centres[:, None, None, 0]
                dy = caps[..., 1] - centres[:, None, None, 1]
                du = dx * ca + dy * sa
                dv = -dx * sa + dy * ca
                inside = (np.abs(du) < hl + r) & (np.abs(dv) < hw + r) & (caps[..., 2] < height + r)
                hit = inside.any(axis=(1, 2))
                if hit.any():
                    t = int(tt[int(np.argmax(hit))])
                    if best is None or t < best[0]:
                        best = (t, a, p)
        return best

    def caps_at(self, a: Actor, t: np.ndarray) -> np.ndarray:
        """Floor-space capsules (n, P, 2, 3) of the actor's current action at ticks t."""
        f = np.clip(t - a.start, 0, a.duration)
        return place3(a.view.caps[a.action, f], a.x, a.y, math.cos(a.heading), math.sin(a.heading))

    def prop_collision(self, a: Actor, p: Prop, t: int) -> None:
        a.struck_by_props.add(p.name)
        self.events.append(Event(t / K.TICKS_PER_SECOND, "prop_collision", a.name, p.name, PropCollisionDetail(p.speed)))
        tag = None
        for cand in ("fall", "lose_balance", "stagger"):
            if a.view.with_tag(cand).size:
                tag = cand
                break
        if tag is None:
            return
        hd = math.radians(p.heading)
        impulse = np.array([math.cos(hd), math.sin(hd), 0.0]) * p.speed * K.PROP_IMPULSE_TRANSFER
        lower = [q.joint_a for q in a.view.lib.parts if q.name == "lower_torso"]
        clip, sim = self.physical_response(a, tag, t, lower[0] if lower else 0, impulse)
        self.begin(a, clip, t, forced=True, sim=sim)
