"""The story's directions over one scene: check points reached and action requirements met or missed.

The simulation loop (``scene.Simulation``) feeds a ``Directions`` what
happens and nothing else: every action an actor begins (``began``) and every
span of ticks played out (``advance``), then the end of the story
(``finish``).  From those it keeps each actor's ``PathProgress`` (the search
reads it at the next decision) and writes the ``checkpoint``,
``requirement_met`` and ``requirement_missed`` events into the scene's event
list, in the order they happen.

A check point counts as reached within ``CHECKPOINT_RADIUS`` of it; one that
requires an action holds the character there until the action is performed
or ``REQUIRED_GRACE`` seconds have passed.  A ``must`` requirement is met by
the first matching action in its window (and place, and after its
check point, and forced by its ``by`` character); a ``must_not`` is missed by
the first; whatever is still open at the end is decided then.
"""

from __future__ import annotations

import math

import numpy as np

from compiler.compiled import CompiledStory
from runtime.timeline import CheckPointDetail, Event, RequirementDetail

from . import constants as K
from .actors import Actor, ticks
from .geometry import place


class Directions:
    """Check points and requirements of the actors of one component."""

    def __init__(self, story: CompiledStory, order: list[Actor], events: list[Event]) -> None:
        self.story = story
        self.order = order
        self.actors = {a.name: a for a in order}
        self.events = events
        """The scene's event list: these events go in among its blows and collisions, as they happen."""
        self.req_state: dict[tuple[str, int], str] = {}
        """(character, requirement index) -> ``met`` or ``missed``, once decided."""

    def began(self, a: Actor, act: int, t: int, forced: bool, cause: Actor | None) -> None:
        """``a`` has just begun ``act`` at tick t (``forced`` by a blow of ``cause``, or chosen)."""
        self.check_requirements(a, act, t, forced, cause)
        p = a.path
        if p.arrived and p.checkpoint < len(a.char.path) and a.char.path[p.checkpoint].actions:
            for req in a.char.requirements:
                if req.kind == "must" and req.at is not None and set(req.tags) <= a.view.tags[act]:
                    if math.dist(req.at, a.char.path[p.checkpoint].position) < 1e-6:
                        p.required_done = True

    def advance(self, t0: int, t1: int) -> None:
        """The committed actions have played out over ticks (t0, t1]: who reached which check point."""
        tk = np.arange(t0 + 1, t1 + 1)
        if tk.size == 0:
            return
        for a in self.order:
            path = a.char.path
            p = a.path
            if not a.entered or p.checkpoint >= len(path):
                continue
            f = np.clip(tk - a.start, 0, a.duration)
            r = a.view.root[a.action, f]
            c, s = math.cos(a.heading), math.sin(a.heading)
            x, y = place(r[:, 0], r[:, 1], a.x, a.y, c, s)
            i = 0
            while p.checkpoint < len(path) and i < tk.size:
                cp = path[p.checkpoint]
                d = np.hypot(x[i:] - cp.position[0], y[i:] - cp.position[1])
                p.closest[p.checkpoint] = min(p.closest[p.checkpoint], float(d.min()))
                if not p.arrived:
                    near = np.flatnonzero(d <= K.CHECKPOINT_RADIUS)
                    if near.size == 0:
                        break
                    i += int(near[0])
                    p.arrived = True
                    p.reached[p.checkpoint] = int(tk[i])
                due = ticks(cp.time)
                grace = int(K.REQUIRED_GRACE * K.TICKS_PER_SECOND)
                ok_from = max(due, 0)
                if cp.actions and not p.required_done:
                    ok_from = max(ok_from, max(due, 0) + grace)
                j = max(i, int(np.searchsorted(tk, ok_from)))
                if j >= tk.size:
                    break
                reached = p.reached[p.checkpoint]
                late = None if cp.time is None or reached is None else reached / K.TICKS_PER_SECOND - cp.time
                self.events.append(Event(reached / K.TICKS_PER_SECOND if reached is not None else tk[j] / K.TICKS_PER_SECOND,
                                         "checkpoint", a.name, None, CheckPointDetail(
                                             index=p.checkpoint, error_m=round(p.closest[p.checkpoint], 4),
                                             late_s=None if late is None else round(late, 4))))
                p.checkpoint += 1
                p.arrived = False
                p.required_done = False
                i = j

    def check_requirements(self, a: Actor, act: int, t: int, forced: bool, cause: Actor | None) -> None:
        x, y, _ = a.pose(t)
        for k, req in enumerate(a.char.requirements):
            key = (a.name, k)
            if self.req_state.get(key) in ("met", "missed"):
                continue
            if not set(req.tags) <= a.view.tags[act]:
                continue
            sec = t / K.TICKS_PER_SECOND
            if req.start is not None and sec < req.start - 1e-9:
                continue
            if req.end is not None and sec >= req.end - 1e-9:
                continue
            if req.at is not None and math.hypot(x - req.at[0], y - req.at[1]) > (req.radius or K.CHECKPOINT_RADIUS):
                continue
            if req.after_reaching is not None:
                other = self.actors.get(req.after_reaching[0])
                if other is None or other.path.checkpoint <= req.after_reaching[1]:
                    continue
            if req.kind == "must":
                if req.by is not None and (not forced or cause is None or cause.name != req.by):
                    continue
                self.req_state[key] = "met"
                self.events.append(Event(sec, "requirement_met", a.name, req.by, RequirementDetail(req.kind, req.tags, req.line)))
            else:
                self.req_state[key] = "missed"
                self.events.append(Event(sec, "requirement_missed", a.name, None, RequirementDetail(req.kind, req.tags, req.line)))

    def finish(self) -> None:
        """The story is over: decide every requirement still open."""
        end = self.story.length
        for a in self.order:
            for k, req in enumerate(a.char.requirements):
                key = (a.name, k)
                if key in self.req_state:
                    continue
                when = min(end, req.end) if req.end is not None else end
                if req.kind == "must":
                    self.req_state[key] = "missed"
                    self.events.append(Event(when, "requirement_missed", a.name, req.by, RequirementDetail(req.kind, req.tags, req.line)))
                else:
                    self.req_state[key] = "met"
                    self.events.append(Event(when, "requirement_met", a.name, None, RequirementDetail(req.kind, req.tags, req.line)))

    def status(self) -> list[dict]:
        """Every requirement's verdict, sorted by character and index (what the plan's metrics read)."""
        return [dict(v=v, who=k[0], index=k[1]) for k, v in sorted(self.req_state.items())]
