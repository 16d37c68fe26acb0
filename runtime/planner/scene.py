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

Characters linked by fights, chases or teams form a group, and groups that
can come within reach of each other form one *component* (``components``):
inside it, everyone outside a decider's game is an obstacle of its search.
Components never interact, so each is simulated on its own (in parallel processes when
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
from .actors import Actor, PathProgress, build_game, clear_clip, requirement_rules, ticks
from .batch import root_batch
from .contact import Hits, first_hits, response_tag
from .directions import Directions
from .game import Game, Player, PlayerState
from .geometry import place3, segment_distance, turn3
from .libview import LibView, chosen_from
from .physics import heading_frame, match_response, push_clear, response_costs, simulate
from .props import Box, capsule_points, slide, throw, throw_side
from .pruning import Obstacle, begun_depth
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
    """Groups of characters who can interact, each in cast order: those linked by opponents or allies
    (``linked_groups``), merged when they can come within reach of each other (``can_meet``), so that
    crowd neighbours, bystanders and a second chaser are obstacles of each other's searches."""
    groups = linked_groups(story)
    parent = list(range(len(groups)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(len(groups)):
        for j in range(i + 1, len(groups)):
            if find(i) != find(j) and can_meet(story, groups[i], groups[j]):
                parent[find(j)] = find(i)
    order = {c.name: k for k, c in enumerate(story.characters)}
    merged: dict[int, list[str]] = {}
    for i, g in enumerate(groups):
        merged.setdefault(find(i), []).extend(g)
    return [sorted(g, key=order.__getitem__) for g in merged.values()]


def can_meet(story: CompiledStory, a: list[str], b: list[str]) -> bool:
    """Whether two groups may come within reach during the story: either holds a runaway without check
    points (it may run anywhere), or some start or check point of one lies within
    ``SOLID_MEET_DISTANCE`` of one of the other's."""
    def roams(group: list[str]) -> bool:
        return any(not c.path and any(o.role == "flees" for o in c.opponents)
                   for c in (story.character(n) for n in group))

    if roams(a) or roams(b):
        return True

    def points(group: list[str]) -> np.ndarray:
        pts = []
        for n in group:
            c = story.character(n)
            pts.append(c.start[:2])
            pts.extend(cp.position[:2] for cp in c.path)
        return np.asarray(pts, float).reshape(-1, 2)

    pa, pb = points(a), points(b)
    d = np.sqrt(((pa[:, None, :] - pb[None, :, :]) ** 2).sum(axis=-1))
    return bool(d.min() < K.SOLID_MEET_DISTANCE)


def linked_groups(story: CompiledStory) -> list[list[str]]:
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
        self.standing_heights = tuple(p.size[2] for p in story.props if p.end is None or p.speed <= 0)
        self.standing_boxes = [Box.of(p, np.zeros(1)) for p in story.props if p.end is None or p.speed <= 0]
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
            # seeing what the others have just chosen; each predicts its opponents' choices by their
            # own shallower searches and commits them in its tree (``choose``, PREDICT_SHALLOWER)
            due = [a for a in self.order if a.entered and a.end <= t]
            for a in due:  # the motions of its phase (``libview.chosen_from``): what it chooses and its variants
                a.view = chosen_from(a.view, a.char.phase_at(t / K.TICKS_PER_SECOND).motions)
            predicted: dict[tuple[str, int], int] = {}
            chosen = [(a, self.choose(a, t, due, predicted)) for a in due]
            chosen = self.settle_together(chosen, t)
            for a, act in chosen:
                self.begin(a, self.solid_variant(a, act, t), t)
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

    def rules_of(self, a: Actor, index: dict[str, int], actors: dict[str, Actor]) -> list:
        """``actors.requirement_rules`` without the positive requirements the scene has already met: a fall
        required once is not asked for again by the rest of its window (the tree would chase a second one)."""
        return [r for r in requirement_rules(a, index, actors)
                if not (r.sign > 0 and self.directions.req_state.get((a.name, r.index)) == "met")]

    def depth_of(self, a: Actor, t: int) -> int:
        """The depth of ``a``'s tree at tick t: the limits' depth, else its intelligence in its phase."""
        return self.limits.depth or a.char.phase_at(t / K.TICKS_PER_SECOND).intelligence

    def choose(self, a: Actor, t: int, due: list[Actor] | None = None,
               predicted: dict[tuple[str, int], int] | None = None) -> int:
        """The action ``a`` chooses at tick ``t`` by its game tree (its variant is picked on beginning).

        Opponents in ``due`` choose at this same tick and cannot see this choice: each one's choice is
        predicted by its own search ``PREDICT_SHALLOWER`` decisions shallower (which does not see ours
        either) and committed in ``a``'s tree; ``predicted`` keeps those predictions for the tick."""
        game = build_game(a, t, self.actors, self.rules_of, self.standing, self.standing_heights)
        game.folded = self.limits.folded
        # the limits' depth overrides every character's intelligence in its phase
        depth = self.depth_of(a, t)
        # not while anyone in the game still follows a path: the committed prediction is an edge begun before
        # the root, which the tree does not score, so the opponent's path term for it is lost; measured on
        # test_planner_rules' two fighters on one path, the separate score then reached no more check points
        # than the folded baseline (0 and 0 over two seeds, 2 and 0 without the prediction)
        on_path = any(self.actors[pl.name].path.checkpoint < len(self.actors[pl.name].char.path) for pl in game.players)
        for j, pl in enumerate(game.players):
            o = self.actors[pl.name]
            if j == 0 or pl.side > 0 or due is None or o not in due or on_path:
                continue
            o_depth = max(1, self.depth_of(o, t) - K.PREDICT_SHALLOWER)
            key = (o.name, o_depth)
            if predicted is None or key not in predicted:
                og = build_game(o, t, self.actors, self.rules_of, self.standing, self.standing_heights)
                og.folded = self.limits.folded
                guess = search(og, dataclasses.replace(self.limits, depth=o_depth), self.pool)
                a.stats.add(guess.stats)  # the prediction is part of this decision's cost
                act = self.pick_variant(o, guess.action)
                if predicted is not None:
                    predicted[key] = act
            else:
                act = predicted[key]
            x, y, h = o.pose(t)
            game.root[j] = dataclasses.replace(
                game.root[j], action=act, start=t, x=x, y=y, heading=h, forced=False, cause=-1, landed=False,
                zero_length=False, history=tuple((list(o.history) + [act])[-K.RECENT_ACTIONS:]))
        result = search(game, dataclasses.replace(self.limits, depth=depth), self.pool)
        a.stats.decided(result.stats)
        return result.action

    def settle_together(self, chosen: list[tuple[Actor, int]], t: int) -> list[tuple[Actor, int]]:
        """Characters who chose at the same tick without seeing each other's choice, and whose chosen
        actions would pass into each other (``collide``): the later of the cast chooses again, seeing the
        earlier ones' choices as begun (issue 10 item 1).  Opponents too, with the striking parts exempt
        as in the search: they choose together so that neither answers a move it knows, and only when
        the two moves would run into each other does the later see the earlier's (sword-duel: both
        fencers stepped in at 0 s, a blade 18 cm through a torso for a second; tight-crowd: thighs)."""
        out = list(chosen)
        for j in range(1, len(out)):
            b, act_b = out[j]
            earlier = out[:j]
            if not any(self.collide(a, act, b, act_b, t) for a, act in earlier):
                continue
            saved = {a.name: self.actors[a.name] for a, _ in earlier}
            try:
                for a, act in earlier:
                    self.actors[a.name] = self.as_begun(a, self.pick_variant(a, act), t)
                out[j] = (b, self.choose(b, t))
            finally:
                self.actors.update(saved)
        return out

    def as_begun(self, a: Actor, act: int, t: int) -> Actor:
        """A copy of ``a`` that has begun ``act`` at tick t where it stands (``a`` itself is untouched)."""
        x, y, h = a.pose(t) if a.records or a.duration else (a.x, a.y, a.heading)
        return dataclasses.replace(a, action=act, start=t, duration=int(a.view.dur[act]), x=x, y=y, heading=h,
                                   forced=False, cause=-1, landed=False, offset=None, history=a.history + [act],
                                   records=list(a.records))

    def collide(self, a: Actor, act_a: int, b: Actor, act_b: int, t: int) -> bool:
        """Whether the two actions, begun at tick t where each stands, would pass into each other deeper
        than ``TOUCH_DEPTH`` at any ``PERFORMED_STEP`` sample (and the last frame of the shorter)."""
        va, vb = self.pick_variant(a, act_a), self.pick_variant(b, act_b)
        end = t + min(int(a.view.dur[va]), int(b.view.dur[vb]))
        tk = np.unique(np.append(np.arange(t + K.PERFORMED_STEP, end, K.PERFORMED_STEP), end))
        bodies = []
        for x, act in ((a, va), (b, vb)):
            px, py, h = x.pose(t) if x.records or x.duration else (x.x, x.y, x.heading)
            bodies.append(Obstacle(x.view, act, t, int(x.view.dur[act]), px, py, h))
        enemy = a.opposes(b)
        return bool((begun_depth(bodies[0], bodies[1], tk, enemy) > 0).any())

    def solid_variant(self, a: Actor, action: int, t: int) -> int:
        """The clip ``a`` performs for its chosen ``action`` at tick t: the least recently used of its
        variant group (``pick_variant``'s order) that passes into no other body, else the least deep
        (``actors.clear_clip``)."""
        order = self.variant_order(a, action)
        return order[0] if len(order) == 1 else clear_clip(a, order, t, self.actors)

    @staticmethod
    def pick_variant(a: Actor, action: int) -> int:
        """The least recently performed clip of the chosen action's variant group (lowest index on ties)."""
        return Simulation.variant_order(a, action)[0]

    @staticmethod
    def variant_order(a: Actor, action: int) -> list[int]:
        """The clips of the chosen action's variant group, least recently performed first (lowest index
        on ties)."""
        group = [int(g) for g in a.view.variants(action)]
        if len(group) == 1:
            return group
        recent = a.history[-K.VARIANT_MEMORY:]
        last = {g: max((i for i, h in enumerate(recent) if h == g), default=-1) for g in group}
        return sorted(group, key=lambda g: (last[g], g))

    def begin(self, a: Actor, act: int, t: int, *, forced: bool = False, cause: Actor | None = None,
              sim: np.ndarray | None = None, offset: np.ndarray | None = None,
              at: tuple[float, float, float] | None = None) -> None:
        if offset is None and self.standing_boxes:
            offset = self.clear_of_standing(a, act, t, at)
        a.begin(act, t, forced=forced, cause=-1 if cause is None else cause.index,
                cause_name=None if cause is None else cause.name, sim=sim, offset=offset, at=at)
        self.directions.began(a, act, t, forced, cause)

    def clear_of_standing(self, a: Actor, act: int, t: int, at: tuple[float, float, float] | None) -> np.ndarray | None:
        """The scene's safety net for standing props: the offset that slides the action ``act`` begun at
        tick t clear of every standing box (``props.slide``), or None when it never enters one (pruning
        keeps chosen actions out; forced responses and the rule's fallback may not be)."""
        x, y, h = at if at is not None else (a.pose(t) if a.records or a.duration else (a.x, a.y, a.heading))
        frames = np.arange(int(a.view.dur[act]) + 1)
        caps = place3(a.view.caps[act, frames], x, y, math.cos(h), math.sin(h))
        pts, r = capsule_points(caps, a.view.radii)
        return slide(pts, r, self.standing_boxes)

    def clear_of_bodies(self, vic: Actor, clip: int, t: int, att: Actor) -> np.ndarray | None:
        """The offset that carries the response ``clip`` forced on ``vic`` at tick t clear of every other
        body, pushed away from ``att`` (``physics.push_clear``; issue 10: the response was captured alone),
        then slid clear of the standing props (``clear_of_standing``); None when it needs neither."""
        x, y, h = vic.pose(t)
        frames = np.arange(int(vic.view.dur[clip]) + 1)
        mine = place3(vic.view.caps[clip, frames], x, y, math.cos(h), math.sin(h))
        theirs = []
        for o in self.order:
            if o is vic or not o.entered or math.dist(o.pose(t)[:2], (x, y)) >= K.SOLID_OBSTACLE_RADIUS:
                continue
            theirs.append((self.caps_at(o, t + frames), o.view.radii))
        ax, ay, _ = att.pose(t)
        d = np.array([x - ax, y - ay])
        n = float(np.linalg.norm(d))
        d = d / n if n > 1e-9 else np.array([-math.cos(h), -math.sin(h)])
        offset = push_clear(mine, vic.view.radii, theirs, d)
        if self.standing_boxes:
            pts, r = capsule_points(mine if offset is None else mine + np.concatenate(
                [offset, np.zeros((len(offset), 1))], axis=1)[:, None, None], vic.view.radii)
            slid = slide(pts, r, self.standing_boxes)
            if slid is not None:
                offset = slid if offset is None else offset + slid
        return offset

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
        trades = [(a2, v2, h2, a2.action, a2.start) for a2, v2, h2 in self.same_tick_blows(game, present, int(h.attacker[0]), hit_tick)]
        self.blow(att, vic, h, hit_tick)
        for a2, v2, h2, act2, start2 in trades:  # as thrown, even if the first blow has just cut it
            self.blow(a2, v2, h2, hit_tick, striking=(act2, start2))
        self.last_contact = hit_tick
        return hit_tick

    @staticmethod
    def same_tick_blows(game: Game, present: list[Actor], first: int, tick: int) -> list[tuple[Actor, Actor, Hits]]:
        """The other attackers' blows that land at the very tick of the first one found (``first``'s): a
        trade lands both ways, whoever comes first in the cast (``first_hits`` alone keeps the lower index,
        which made the first of the cast win every trade; issue 11, M4)."""
        out = []
        for k in range(len(present)):
            if k == first:
                continue
            b = root_batch(game)
            b.landed[0, :] = True  # only k's blow is looked for
            b.landed[0, k] = game.root[k].landed
            h = first_hits(game, b, np.array([0]), np.array([tick]), np.array([tick]))
            if int(h.tick[0]) == tick:
                out.append((present[k], present[int(h.victim[0])], h))
        return out

    def blow(self, att: Actor, vic: Actor, h: Hits, t: int, striking: tuple[int, int] | None = None) -> None:
        """``att``'s blow ``h`` lands on ``vic`` at tick t; ``striking``: the attack (action, start tick) it
        was thrown with, when a blow of the same tick has already cut it."""
        view = vic.view
        act, start = striking if striking is not None else (att.action, att.start)
        part = view.lib.part_names[int(h.part[0])]
        speed = float(h.speed[0])
        blocked, catch = bool(h.blocked[0]), bool(h.catch[0])
        w = float(view.part_weight[int(h.part[0])])
        damage = 0.0 if blocked or catch else speed / K.VELOCITY_NORMALISER * w
        if striking is None:
            att.landed = True
        sec = t / K.TICKS_PER_SECOND
        if blocked:
            self.events.append(Event(sec, "blocked", att.name, vic.name, BlockDetail(part, att.view.lib.actions[act].name)))
            return
        kind = "catch" if catch else "hit"
        tag = response_tag(view, part, speed, catch, int(view.reeling[vic.action]))
        self.events.append(Event(sec, kind, att.name, vic.name, BlowDetail(
            damage=round(damage, 6), part=part, speed=round(speed, 3),
            action=att.view.lib.actions[act].name, response=tag or "",
        )))
        if tag is None:
            return
        tip_dir = self.tip_direction(att, t, act, start)
        struck = view.lib.parts[int(h.part[0])].joint_a
        clip, sim = self.physical_response(vic, tag, t, struck, tip_dir * speed * K.IMPULSE_TRANSFER)
        self.begin(vic, clip, t, forced=True, cause=att, sim=sim, offset=self.clear_of_bodies(vic, clip, t, att))

    def tip_direction(self, a: Actor, t: int, act: int, start: int) -> np.ndarray:
        """The floor-space direction the striking tip of ``a``'s attack ``act`` (begun at ``start``) moves in at
        tick t (its heading if it is still)."""
        f = int(np.clip(t - start, 0, int(a.view.dur[act])))
        v = a.view.tip[act, f] - a.view.tip[act, max(f - 1, 0)]
        d = turn3(v, math.cos(a.heading), math.sin(a.heading))
        n = float(np.linalg.norm(d))
        return d / n if n > 1e-9 else np.array([math.cos(a.heading), math.sin(a.heading), 0.0])

    def joints_at(self, a: Actor, t: np.ndarray) -> np.ndarray:
        """Floor-space joints (n, J, 3) of the actor's current action at ticks t."""
        lib = a.view.lib
        f = np.clip(t - a.start, 0, a.duration)
        pts = lib.joints[lib.offsets[a.action] + f].astype(np.float64)
        pts = place3(pts, a.x, a.y, math.cos(a.heading), math.sin(a.heading))
        if a.offset is not None:
            pts[..., :2] += a.offset[np.minimum(f, len(a.offset) - 1)][:, None]
        return pts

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
        """The earliest tick in [lo, hi] where a moving prop's box meets any capsule of any character
        (every tick, ``PROP_STEP``), with who and which prop; None when none does."""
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
            box = Box.of(p, tt)
            for a in self.order:
                if not a.entered or a.thrown_by == p.name:
                    continue
                pts, r = capsule_points(self.caps_at(a, tt), a.view.radii)
                hit = (box.depth(pts, r) > 0.0).any(axis=1)
                if hit.any():
                    t = int(tt[int(np.argmax(hit))])
                    if best is None or t < best[0]:
                        best = (t, a, p)
        return best

    def caps_at(self, a: Actor, t: np.ndarray) -> np.ndarray:
        """Floor-space capsules (n, P, 2, 3) of the actor's current action at ticks t (a throw's offset included)."""
        f = np.clip(t - a.start, 0, a.duration)
        caps = place3(a.view.caps[a.action, f], a.x, a.y, math.cos(a.heading), math.sin(a.heading))
        if a.offset is not None:
            caps[..., :2] += a.offset[np.minimum(f, len(a.offset) - 1)][:, None, None]
        return caps

    def prop_collision(self, a: Actor, p: Prop, t: int) -> None:
        """A moving prop strikes ``a`` at tick t: the impulse along its motion through Jakobsen's particles
        (the box a constraint), the response chosen by strength and matched by posture with its heading
        turned so that it falls along the throw, and the body carried clear of the box (``props.throw``).

        The throw goes to the side of the prop's centre line the body stood on, with
        ``PROP_THROW_ASIDE`` of the prop's speed; when that lands it in another body (two fighters struck
        together), the other shares of ``PROP_THROW_ASIDES`` and then the other side are tried, and the
        throw that overlaps the others least is taken (the first on ties)."""
        self.events.append(Event(t / K.TICKS_PER_SECOND, "prop_collision", a.name, p.name, PropCollisionDetail(p.speed)))
        order = ("fall", "lose_balance", "stagger") if p.speed >= K.PROP_FALL_SPEED else ("stagger", "lose_balance", "fall")
        tag = next((c for c in order if a.view.with_tag(c).size), None)
        if tag is None:  # a library without responses: the collision is logged, the body plays on
            a.thrown_by = p.name
            return
        n = max(K.PHYSICS_TICKS, K.RESPONSE_BLEND_TICKS)
        box = Box.of(p, np.arange(t, t + n + 1))
        x, y, _ = a.pose(t)
        side = throw_side(box, (x, y))
        best = None
        for sd in (side, -side):
            for aside in K.PROP_THROW_ASIDES:
                plan = self.throw_plan(a, p, t, tag, sd, aside)
                if best is None or plan[0] < best[0] - 1e-9:
                    best = plan
                if best[0] <= 0.0:
                    break
            if best is not None and best[0] <= 0.0:
                break
        assert best is not None
        _, clip, hc, sim, offset = best
        self.begin(a, clip, t, forced=True, sim=sim, offset=offset, at=(x, y, hc))
        a.thrown_by = p.name

    def throw_plan(self, a: Actor, p: Prop, t: int, tag: str, side: float,
                   aside: float) -> tuple[float, int, float, np.ndarray, np.ndarray]:
        """One throw of ``a`` by ``p`` at tick t toward ``side`` with ``aside`` of the speed:
        (its deepest overlap with the other characters, m, 0 if none; the response clip; its heading;
        the simulated particles; the floor offset over the clip)."""
        lib = a.view.lib
        radii = a.view.radii
        n = max(K.PHYSICS_TICKS, K.RESPONSE_BLEND_TICKS)
        span = np.arange(t, t + n + 1)
        box = Box.of(p, span)
        x, y, h = a.pose(t)
        # Jakobsen's particles: the impulse along the prop's motion at the lower torso, the PD pulling toward
        # the current pose as the throw would carry it, the box holding every particle outside
        pts, r = capsule_points(self.caps_at(a, span), radii)
        carry = throw(pts, r, box, side, aside)
        now, prev = self.joints_at(a, np.array([t, t - 1]))
        targets = self.joints_at(a, span)
        targets[..., :2] += carry[:, None]
        along = np.array([box.ca, box.sa, 0.0])
        impulse = along * p.speed * K.PROP_IMPULSE_TRANSFER
        lower = [q.joint_a for q in lib.parts if q.name == "lower_torso"]
        margin = np.zeros(lib.skeleton.joint_count)
        for q in lib.parts:
            for j in (q.joint_a, q.joint_b):
                if j is not None and j >= 0:
                    margin[j] = max(margin[j], q.radius)
        sim = simulate(now, prev, targets, lib.skeleton.parents, lower[0] if lower else 0, impulse, None, n,
                       box=box, margin=margin)
        # the response: each candidate turned so that its first root travel runs along the throw
        clips = a.view.with_tag(tag)
        throw_dir = math.atan2(box.sa + side * box.ca * aside, box.ca - side * box.sa * aside)
        heads, penalty = [], []
        for c in clips:
            f = min(K.PROP_TRAVEL_FRAMES, int(a.view.dur[c]))
            u, v = (float(q) for q in a.view.root[c, f, :2])
            moves = math.hypot(u, v) > K.PROP_TRAVEL_MIN
            heads.append(throw_dir - math.atan2(v, u) if moves else h)
            penalty.append(0.0 if moves else K.PROP_STILL_PENALTY)
        root = np.array([x, y])
        rel = np.stack([heading_frame(sim[-1], root, hc) for hc in heads])
        vel = np.stack([heading_frame(sim[-1], root, hc) - heading_frame(sim[-2], root, hc) for hc in heads]) * K.TICKS_PER_SECOND
        first = lib.joints[lib.offsets[clips]].astype(np.float64)
        second = lib.joints[lib.offsets[clips] + 1].astype(np.float64)
        cost = response_costs(rel, vel, first, (second - first) * K.TICKS_PER_SECOND) + np.array(penalty)
        k = int(np.argmin(cost))
        clip, hc = int(clips[k]), float(heads[k])
        # the body carried clear of the box over the whole response
        frames = np.arange(int(a.view.dur[clip]) + 1)
        caps = place3(a.view.caps[clip, frames], x, y, math.cos(hc), math.sin(hc))
        pts, r = capsule_points(caps, radii)
        offset = throw(pts, r, Box.of(p, t + frames), side, aside)
        caps[..., :2] += offset[:, None, None]
        deepest = 0.0
        for o in self.order:
            if o is a or not o.entered:
                continue
            theirs = self.caps_at(o, t + frames)
            near = np.linalg.norm(caps[:, :, None, 0, :2] - theirs[:, None, :, 0, :2], axis=-1).min(axis=(1, 2)) < 2.0
            if not near.any():
                continue
            d = segment_distance(caps[near][:, :, None, 0], caps[near][:, :, None, 1],
                                 theirs[near][:, None, :, 0], theirs[near][:, None, :, 1])
            depth = radii[None, :, None] + o.view.radii[None, None, :] - d
            deepest = max(deepest, float(depth.max()))
        return deepest, clip, hc, sim, offset
