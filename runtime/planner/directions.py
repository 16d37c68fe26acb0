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

Blows and catches (``Requirement.event``: ``HERO lands a right hook on BRUTE at 0:05``) are judged
from the scene's own ``hit`` / ``catch`` events, never from an action begun: a grab that misses keeps
nothing.  ``stays down until T`` is kept when, at T, the character's last fall (begun in the window)
has no get-up begun after it.  Every requirement missed gets a reason in the animator's words and
something to try (``Verdict``), from what the scene did: the nearest matching action and how late it
was, how close the two came, how many blows were thrown and landed.
"""

from __future__ import annotations

import math

import numpy as np

from dataclasses import dataclass

from compiler.compiled import CompiledStory, Requirement
from runtime.timeline import BlowDetail, CheckPointDetail, Event, RequirementDetail

from . import constants as K
from .actors import Actor, ticks
from .geometry import place
from .libview import ATTACK

OUT_OF_RANGE_MOVE = 0.5
"""Metres: an attacker that closed at least this much on its victim in the window, while the victim
backed off at least half as much, was kept out of range (rather than never coming); ours."""

SAMPLE_TICKS = 6
"""Ticks between the positions kept of every actor (0.1 s), for the reasons of a missed blow (how
close two characters came in the window); ours."""


@dataclass(frozen=True)
class Verdict:
    """A requirement decided: ``met`` or ``missed``, and for a miss why (``why``) and what to try."""

    v: str
    why: str = ""
    hint: str = ""


def clock(seconds: float) -> str:
    """``72.5`` -> ``1:12.5``, ``2.75`` -> ``0:02.75`` (the story's way of writing times, to 0.01 s)."""
    if not math.isfinite(seconds):
        return "the end"
    seconds = max(0.0, round(seconds, 2))
    minutes, rest = divmod(seconds, 60)
    text = f"{int(minutes)}:{int(rest):02d}"
    frac = round(rest - int(rest), 2)
    return text + (f"{frac:.2f}".rstrip("0")[1:] if frac else "")


def _window(req: Requirement) -> str:
    if req.start is not None and req.end is not None:
        return f"between {clock(req.start)} and {clock(req.end)}"
    if req.end is not None:
        return f"by {clock(req.end)}"
    if req.start is not None:
        return f"after {clock(req.start)}"
    return "in the whole story"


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
        self.verdicts: dict[tuple[str, int], Verdict] = {}
        self.log: dict[str, list[tuple[int, int, bool, str | None]]] = {a.name: [] for a in order}
        """Per actor, every action begun: (tick, action, forced, the causing character)."""
        self.where: dict[str, list[tuple[int, float, float]]] = {a.name: [] for a in order}
        """Per actor, (tick, x, y) every ``SAMPLE_TICKS`` and at every action begun."""
        self.seen = 0
        """Events of the scene already read for blows and catches."""
        self._tags_by_name: dict[int, dict[str, frozenset[str]]] = {}

    def began(self, a: Actor, act: int, t: int, forced: bool, cause: Actor | None) -> None:
        """``a`` has just begun ``act`` at tick t (``forced`` by a blow of ``cause``, or chosen)."""
        self.log[a.name].append((t, act, forced, None if cause is None else cause.name))
        x, y, _ = a.pose(t)
        self.where[a.name].append((t, x, y))
        self.scan_blows()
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
        self.scan_blows()
        self.sample(tk)
        self.check_down(t1)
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
            if req.event is not None or req.down_until is not None:
                continue  # judged from the blows (scan_blows) and at T (check_down)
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
                if other is None or other.path.reached[req.after_reaching[1]] is None:  # arrived there, or passed it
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
        self.scan_blows()
        self.check_down(None)
        for a in self.order:
            for k, req in enumerate(a.char.requirements):
                key = (a.name, k)
                if key in self.req_state:
                    continue
                when = min(end, req.end) if req.end is not None else end
                other = req.on if req.event is not None else req.by
                if req.kind == "must":
                    self.req_state[key] = "missed"
                    self.events.append(Event(when, "requirement_missed", a.name, other, RequirementDetail(req.kind, req.tags, req.line)))
                else:
                    self.req_state[key] = "met"
                    self.events.append(Event(when, "requirement_met", a.name, None, RequirementDetail(req.kind, req.tags, req.line)))
        for a in self.order:
            for k, req in enumerate(a.char.requirements):
                key = (a.name, k)
                if self.req_state.get(key) == "missed" and key not in self.verdicts:
                    why, hint = self.explain(a, req)
                    self.verdicts[key] = Verdict("missed", why, hint)

    def status(self) -> list[dict]:
        """Every requirement's verdict, sorted by character and index (what the plan's metrics read):
        ``v`` (``met`` / ``missed``), and for a miss ``why`` and ``hint``."""
        out = []
        for k, v in sorted(self.req_state.items()):
            d = self.verdicts.get(k, Verdict(v))
            out.append(dict(v=v, who=k[0], index=k[1], why=d.why, hint=d.hint))
        return out

    # ---- blows, catches and staying down ------------------------------------

    def tags_of(self, a: Actor, action_name: str) -> frozenset[str]:
        """The tags of ``a``'s library action of that name (what a ``hit`` event names)."""
        table = self._tags_by_name.get(id(a.view))
        if table is None:
            table = {x.name: frozenset(a.view.tags[i]) for i, x in enumerate(a.view.lib.actions)}
            self._tags_by_name[id(a.view)] = table
        return table.get(action_name, frozenset())

    def position(self, name: str, t: int) -> tuple[float, float] | None:
        """Where ``name`` was at tick t, from the samples (the nearest one at or before t)."""
        best = None
        for tick, x, y in self.where.get(name, ()):
            if tick > t:
                break
            best = (x, y)
        a = self.actors.get(name)
        if a is not None and a.entered and a.start <= t:
            x, y, _ = a.pose(t)
            return (x, y)
        return best

    def sample(self, tk: np.ndarray) -> None:
        for a in self.order:
            if not a.entered:
                continue
            ts = tk[(tk % SAMPLE_TICKS == 0) & (tk >= a.start)]
            if ts.size == 0:
                continue
            f = np.clip(ts - a.start, 0, a.duration)
            r = a.view.root[a.action, f]
            c, s = math.cos(a.heading), math.sin(a.heading)
            x, y = place(r[:, 0], r[:, 1], a.x, a.y, c, s)
            self.where[a.name].extend((int(t), float(u), float(v)) for t, u, v in zip(ts, x, y))

    def scan_blows(self) -> None:
        """Read the scene's new ``hit`` / ``catch`` events and decide the blows and catches they keep."""
        while self.seen < len(self.events):
            e = self.events[self.seen]
            self.seen += 1
            if e.kind not in ("hit", "catch") or not isinstance(e.detail, BlowDetail):
                continue
            striker = self.actors.get(e.who)
            if striker is None:
                continue
            tags = self.tags_of(striker, e.detail.action)
            tick = int(round(e.time * K.TICKS_PER_SECOND))
            for k, req in enumerate(striker.char.requirements):
                key = (striker.name, k)
                if req.event != e.kind or self.req_state.get(key) in ("met", "missed"):
                    continue
                if req.on is not None and req.on != e.other:
                    continue
                if not set(req.tags) <= tags:
                    continue
                if req.start is not None and e.time < req.start - 1e-9:
                    continue
                if req.end is not None and e.time >= req.end - 1e-9:
                    continue
                if req.at is not None:
                    p = self.position(e.other or "", tick)
                    if p is None or math.hypot(p[0] - req.at[0], p[1] - req.at[1]) > (req.radius or K.CHECKPOINT_RADIUS):
                        continue
                verdict = "met" if req.kind == "must" else "missed"
                self.req_state[key] = verdict
                if verdict == "missed":
                    self.verdicts[key] = Verdict("missed", f"{striker.name} {_landed(e)} {e.other} at {clock(e.time)}",
                                                 "leave the window out, or move it")
                self.events.append(Event(e.time, "requirement_" + verdict, striker.name, e.other,  # type: ignore[arg-type]
                                         RequirementDetail(req.kind, req.tags, req.line)))

    def check_down(self, t1: int | None) -> None:
        """Decide the ``stays down until T`` requirements whose T has come (all of them when t1 is None)."""
        for a in self.order:
            for k, req in enumerate(a.char.requirements):
                key = (a.name, k)
                if req.down_until is None or key in self.req_state:
                    continue
                due = ticks(req.down_until)
                if t1 is not None and t1 < due:
                    continue
                fall = self.down_at(a, req, due)
                if fall is None:
                    continue  # decided (missed) at the end, with its reason
                self.req_state[key] = "met"
                self.events.append(Event(min(req.down_until, self.story.length), "requirement_met", a.name, None,
                                         RequirementDetail(req.kind, req.tags, req.line)))

    def down_at(self, a: Actor, req: Requirement, due: int) -> int | None:
        """The tick of ``a``'s fall (begun in the window) that still has it down at tick ``due``."""
        fall = None
        for t, act, _, _ in self.log[a.name]:
            if t >= due:
                break
            tags = a.view.tags[act]
            if set(req.tags) <= tags and (req.start is None or t >= ticks(req.start)):
                fall = t
            elif "get_up" in tags:
                fall = None
        return fall

    # ---- why a requirement was missed -----------------------------------------

    def explain(self, a: Actor, req: Requirement) -> tuple[str, str]:
        """Why ``a``'s requirement ``req`` was not kept, and what to try, in the animator's words."""
        if req.kind == "must_not":
            return ("", "")
        if req.event is not None:
            return self.explain_blow(a, req)
        what = " ".join(req.tags).replace("_", " ")
        if not a.view.mask(req.tags).any():
            return (f"{a.name}'s motions have no {what}", "name an action its motions have")
        done = [(t, act, forced, cause) for t, act, forced, cause in self.log[a.name] if set(req.tags) <= a.view.tags[act]]
        lo = req.start if req.start is not None else -math.inf
        hi = req.end if req.end is not None else math.inf
        if req.down_until is not None:
            falls = [t / K.TICKS_PER_SECOND for t, *_ in done]
            if not falls:
                return (f"{a.name} never fell, so it could not stay down",
                        f"ask for the fall just before: NAME knocks down {a.name} by {clock(req.down_until)}.")
            last = max(t for t in falls if t < req.down_until) if any(t < req.down_until for t in falls) else None
            if last is None:
                return (f"{a.name} first fell at {clock(min(falls))}, after {clock(req.down_until)}",
                        "move the time later")
            return (f"{a.name} fell at {clock(last)} and was getting up before {clock(req.down_until)}: "
                    "its motions rise from a fall on their own", "ask for the fall closer to that time")
        if not done:
            if req.by is not None:
                return self.explain_reach(req.by, a.name, req, "knock down")
            if "get_up" in req.tags and not any("fall" in a.view.tags[act] for _, act, _, _ in self.log[a.name]):
                return (f"{a.name} never fell, so it had nothing to get up from",
                        "ask for the fall first: NAME knocks down " + a.name
                        + (f" by {clock(max(0.0, hi - 4))}." if hi < math.inf else "."))
            if req.tags == ("fall",):
                return (f"{a.name} never fell", f"a fall comes from a blow: write who knocks {a.name} down "
                        f"({_window(req)}), and make them fight")
            return (f"{a.name} never did it ({what})", "widen the window, or raise obeys directions in its style")
        inside = [d for d in done if lo - 1e-9 <= d[0] / K.TICKS_PER_SECOND < hi - 1e-9]
        if not inside:
            t = min((d[0] / K.TICKS_PER_SECOND for d in done), key=lambda s: min(abs(s - lo), abs(s - hi)))
            if t >= hi:
                return (f"{t - hi:.1f} s late: {a.name} did it ({what}) at {clock(t)}, the window closed at {clock(hi)}",
                        f"give it more time: by {clock(t + 1)}")
            return (f"{lo - t:.1f} s early: {a.name} did it ({what}) at {clock(t)}, before {clock(lo)}",
                    f"start the window earlier: after {clock(max(0.0, t - 1))}")
        t0 = inside[0][0]
        if req.at is not None:
            p = self.position(a.name, t0)
            d = math.dist(p, req.at) if p is not None else math.inf
            return (f"{a.name} did it ({what}) at {clock(t0 / K.TICKS_PER_SECOND)}, {d:.1f} m from "
                    f"({req.at[0]:g}, {req.at[1]:g})", "put the place on its path, with a time: goes to (x, y) by ...")
        if req.by is not None:
            causes = sorted({c or "nobody" for _, _, forced, c in inside})
            return (f"{a.name} fell {_window(req)}, but from {', '.join(causes)}, not from a blow of {req.by}",
                    f"keep the others away from {a.name}, or ask: {req.by} knocks down {a.name} later")
        if req.after_reaching is not None:
            who, idx = req.after_reaching
            return (f"{who} had not reached check point {idx + 1} when {a.name} did it",
                    f"give {who}'s path more time")
        return (f"{a.name} did it ({what}) {_window(req)}, but not as asked", "")

    def explain_blow(self, a: Actor, req: Requirement) -> tuple[str, str]:
        """Why a blow or catch of ``a`` was not landed: no such action, never within reach, thrown and
        missed, landed out of the window, or the wrong blow."""
        verb = "catch" if req.event == "catch" else "hit"
        what = " ".join(req.tags).replace("_", " ") or ("catch" if verb == "catch" else "blow")
        if req.tags and not a.view.mask(req.tags).any():
            return (f"{a.name}'s motions have no {what}", "name a blow its motions have")
        landed = [e for e in self.events if e.kind == req.event and e.who == a.name
                  and (req.on is None or e.other == req.on) and isinstance(e.detail, BlowDetail)]
        lo = req.start if req.start is not None else -math.inf
        hi = req.end if req.end is not None else math.inf
        right = [e for e in landed if set(req.tags) <= self.tags_of(a, e.detail.action)]  # type: ignore[union-attr]
        inside = [e for e in landed if lo - 1e-9 <= e.time < hi - 1e-9]
        if right and not [e for e in right if lo - 1e-9 <= e.time < hi - 1e-9]:
            e = min(right, key=lambda e: min(abs(e.time - lo), abs(e.time - hi)))
            if e.time >= hi:
                return (f"{e.time - hi:.1f} s late: {a.name}'s {what} landed at {clock(e.time)}, the window closed "
                        f"at {clock(hi)}", f"give it more time: by {clock(e.time + 1)}")
            return (f"{lo - e.time:.1f} s early: {a.name}'s {what} landed at {clock(e.time)}, before {clock(lo)}",
                    "move the time earlier")
        inside_right = [e for e in right if lo - 1e-9 <= e.time < hi - 1e-9]
        if inside_right and req.at is not None:
            e = inside_right[0]
            p = self.position(e.other or "", int(round(e.time * K.TICKS_PER_SECOND)))
            far = f", {math.dist(p, req.at):.1f} m from it" if p is not None else ""
            return (f"{a.name}'s {verb} at {clock(e.time)} was not at ({req.at[0]:g}, {req.at[1]:g}){far}",
                    "put the place on both paths, with a time")
        if inside and req.tags and not inside_right:
            e = inside[0]
            return (f"{a.name} landed {e.detail.action} at {clock(e.time)}, not a {what}",  # type: ignore[union-attr]
                    "ask for any blow (X hits Y at ...), or name a blow it lands")
        victim = req.on
        if victim is None:
            foes = [o.name for o in a.char.opponents if o.name in self.actors]
            victim = foes[0] if foes else None
        if victim is None:
            return (f"{a.name} has no one to {verb}", f"add: {a.name} {'chases' if verb == 'catch' else 'fights'} NAME.")
        return self.explain_reach(a.name, victim, req, verb)

    def explain_reach(self, attacker: str, victim: str, req: Requirement, verb: str) -> tuple[str, str]:
        """A blow (or knock-down, or catch) of ``attacker`` on ``victim`` that never came: were they within
        reach in the window, and what did the attacker throw there."""
        a, v = self.actors.get(attacker), self.actors.get(victim)
        if a is None or v is None:
            who = attacker if a is None else victim
            return (f"{who} is not in this fight (they never meet)", f"add: {attacker} fights {victim}.")
        lo = ticks(req.start) if req.start is not None else 0
        hi = ticks(req.end) if req.end is not None else ticks(self.story.length)
        closest, when = math.inf, lo
        mine = {t: (x, y) for t, x, y in self.where[attacker]}
        for t, x, y in self.where[victim]:
            if lo <= t < hi and t in mine:
                d = math.dist(mine[t], (x, y))
                if d < closest:
                    closest, when = d, t
        attacks = a.view.category == ATTACK
        if verb == "catch":
            attacks &= a.view.mask(("catch",))
        reach = float(a.view.action_range[attacks].max()) if attacks.any() else a.view.attack_range
        thrown = [t for t, act, forced, _ in self.log[attacker]
                  if lo <= t < hi and not forced and a.view.category[act] == ATTACK]
        span = _window(req)
        if closest == math.inf:
            return (f"{attacker} and {victim} were not both on stage {span}", "move the window to when both are there")
        if closest > reach:
            closed, backed = self.approach(attacker, victim, lo, hi)
            if closed > OUT_OF_RANGE_MOVE and backed > closed / 2:
                return (f"the opponent kept out of range: {attacker} closed {closed:.1f} m on {victim} {span}, "
                        f"{victim} backed off {backed:.1f} m (closest {closest:.1f} m; {attacker}'s reach is "
                        f"{reach:.1f} m)", f"start them closer, or give {victim} a path to where {attacker} will be")
            return (f"never within reach: {attacker} came no closer than {closest:.1f} m to {victim} {span} "
                    f"(at {clock(when / K.TICKS_PER_SECOND)}; its reach is {reach:.1f} m)",
                    f"bring them together before it: a path to the same place by {clock(max(0.0, lo / K.TICKS_PER_SECOND - 2))}, "
                    "or a wider window")
        blows = [e for e in self.events if e.kind in ("hit", "catch", "blocked") and e.who == attacker
                 and e.other == victim and lo / K.TICKS_PER_SECOND <= e.time < hi / K.TICKS_PER_SECOND]
        if not thrown:
            return (f"{attacker} was within reach of {victim} {span} (closest {closest:.1f} m) but threw nothing",
                    ("raise catches (the catching reward) in its style" if verb == "catch"
                     else "raise obeys directions (or deals damage) in its style") + ", or widen the window")
        blocked = sum(1 for e in blows if e.kind == "blocked")
        hits = sum(1 for e in blows if e.kind != "blocked")
        if verb == "knock down" and hits:
            return (f"{attacker} landed {hits} blow{'s' * (hits != 1)} on {victim} {span}, none hard enough to knock it down",
                    "widen the window: a fall needs a blow on a reeling fighter or a hard one to the head")
        return (f"{attacker} threw {len(thrown)} {'grab' if verb == 'catch' else 'blow'}{'s' * (len(thrown) != 1)} {span}; "
                f"none {'made contact' if verb == 'catch' else 'landed'}"
                + (f" ({blocked} blocked)" if blocked else "") + f", closest {closest:.1f} m",
                "widen the window, or make the other one slower to get away (a lower intelligence then)")


    def approach(self, attacker: str, victim: str, lo: int, hi: int) -> tuple[float, float]:
        """Metres the attacker moved toward the victim and the victim moved away from the attacker,
        summed over the samples in ticks [lo, hi) (each step along the line between them then)."""
        a = {t: (x, y) for t, x, y in self.where[attacker] if lo <= t < hi}
        v = {t: (x, y) for t, x, y in self.where[victim] if lo <= t < hi}
        common = sorted(set(a) & set(v))
        closed = backed = 0.0
        for t0, t1 in zip(common, common[1:]):
            (ax, ay), (vx, vy) = a[t0], v[t0]
            d = math.hypot(vx - ax, vy - ay)
            if d < 1e-9:
                continue
            ux, uy = (vx - ax) / d, (vy - ay) / d
            closed += max(0.0, (a[t1][0] - ax) * ux + (a[t1][1] - ay) * uy)
            backed += max(0.0, (v[t1][0] - vx) * ux + (v[t1][1] - vy) * uy)
        return closed, backed


def _landed(e: Event) -> str:
    return "caught" if e.kind == "catch" else "hit"
