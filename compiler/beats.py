"""Resolve, continued: each beat form becomes directions at the beat's time.

One function per clause of ``dsl.ast`` (fight, chase, path, knock-down, action
requirement, style and intelligence change, camera).  A beat's time is its
``At``/``From`` time, else the start of its scene (0 for beats in a CROWD
block).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Sequence

from dsl import ast

from . import constants as C
from . import crowds as geometry
from .compiled import q, qp
from .diagnostics import Skip, fail
from .directions import CameraShot, CheckPointIndex, Need, Opposition, PathPoint, PathStep, PhaseChange
from .libraries import MIXED
from .validate import clock

if TYPE_CHECKING:
    from .resolve import _Resolver


@dataclass(frozen=True)
class Window:
    """When and where a requirement applies."""

    start: float | None
    end: float | None
    at: tuple[float, float] | None
    checkpoint: ast.CheckPointRef | None
    after: CheckPointIndex | None
    prop: ast.Name | None = None
    """``at the FOUNTAIN``: beside this prop, on the side nearest each character (``beside``)."""


def beside(r: "_Resolver", name: ast.Name, character: str,
           ref: tuple[float, float] | None = None) -> tuple[float, float]:
    """A point at the edge of the standing prop ``name``, on the side nearest ``ref`` (by default where
    ``character`` is last sent: its last check point so far, else its start), ``BODY_RADIUS`` outside
    the box."""
    prop = r.prop_named(name)
    if prop.end is not None:
        fail(f"{prop.name} moves, so it is not a place to go to", name,
             hint="name a standing prop, or a point: (x, y)")
    if ref is None:
        ref = r.last_place(character)
    h = math.radians(prop.heading)
    c, s_ = math.cos(h), math.sin(h)
    dx, dy = ref[0] - prop.start[0], ref[1] - prop.start[1]
    u, v = c * dx + s_ * dy, -s_ * dx + c * dy
    hl, hw = prop.size[0] / 2, prop.size[1] / 2
    cu, cv = min(max(u, -hl), hl), min(max(v, -hw), hw)
    eu, ev = u - cu, v - cv
    n = math.hypot(eu, ev)
    if n > 1e-9:  # outside the box: straight out from its nearest point
        pu, pv = cu + eu / n * C.BODY_RADIUS, cv + ev / n * C.BODY_RADIUS
    else:  # inside or on it: out through the nearest side
        gaps = {(1, 0): hl - u, (-1, 0): hl + u, (0, 1): hw - v, (0, -1): hw + v}
        (nu, nv) = min(gaps, key=lambda k: (gaps[k], k))
        pu = nu * (hl + C.BODY_RADIUS) if nu else u
        pv = nv * (hw + C.BODY_RADIUS) if nv else v
    return (prop.start[0] + c * pu - s_ * pv, prop.start[1] + s_ * pu + c * pv)


def path_point(p: ast.PathPoint, origin: tuple[float, float], near: tuple[float, float] | None = None,
               r: "_Resolver | None" = None, character: str | None = None) -> PathPoint:
    if p.prop is not None:
        assert r is not None and character is not None
        x, y = beside(r, p.prop, character, near)
    elif p.point is None:
        raise AssertionError("a path point without a point or a prop")
    else:
        x, y = (origin[0] + p.point.x, origin[1] + p.point.y) if p.relative else (p.point.x, p.point.y)
    # Problems with a timed check point (too early, unreachable) are told at its time.
    return PathPoint(qp((x, y)), q(p.time.seconds) if p.time else None, p.time.span if p.time else p.span)

def checkpoint_index(owner: str, ref: ast.CheckPointRef, alternative: str | None = None) -> CheckPointIndex:
    return CheckPointIndex(owner, ref.index, ref.span, alternative)

def need(character: str, kind: str, tags: Sequence[str], window: "Window", by: str | None,
         beat: ast.Beat, appends: bool = False, checkpoint_alternative: str | None = None,
         r: "_Resolver | None" = None, event: str | None = None, on: str | None = None,
         down_until: float | None = None) -> Need:
    cp = None
    if window.checkpoint is not None:
        cp = checkpoint_index(character, window.checkpoint, checkpoint_alternative)
    at = window.at
    if window.prop is not None:
        assert r is not None
        at = qp(beside(r, window.prop, character))
    return Need(character, kind, tuple(tags), window.start, window.end, at, cp,  # type: ignore[arg-type]
                window.after, by, beat.span.line, beat.span, appends or (window.prop is not None and by is not None),
                event, on, down_until)  # type: ignore[arg-type]


def lower_beat(r: "_Resolver", beat: ast.Beat, time: float, crowd: str | None) -> None:
    HANDLERS[type(beat.clause)](r, beat, beat.clause, time, crowd)


def _at_a_time(beat: ast.Beat, what: str) -> None:
    if isinstance(beat.prefix, (ast.AtPlace, ast.AtProp, ast.WhenReaches)):
        fail(f"{what} starts at a time, not at a place or a check point", beat.prefix,
             hint="write it as: From 0:20, ...")


def window(r: "_Resolver", beat: ast.Beat, qualifiers: tuple[ast.Qualifier, ...], time: float,
           crowd: str | None, at_time: tuple[float, float] = (0.0, C.AT_TIME_WINDOW)) -> Window:
    """When and where a requirement applies, from the beat's prefix and qualifiers; ``At T`` gives
    [T + at_time[0], T + at_time[1]]."""
    prop: ast.Name | None = None
    starts: list[float] = []
    ends: list[float] = []
    at: tuple[float, float] | None = None
    checkpoint: ast.CheckPointRef | None = None
    after: CheckPointIndex | None = None
    items: list[object] = ([beat.prefix] if beat.prefix is not None else []) + list(qualifiers)
    for it in items:
        if isinstance(it, ast.AtTime):
            starts.append(max(0.0, it.time.seconds + at_time[0]))
            ends.append(it.time.seconds + at_time[1])
        elif isinstance(it, ast.FromTime):
            starts.append(it.time.seconds)
        elif isinstance(it, ast.Before):
            ends.append(it.time.seconds)
        elif isinstance(it, ast.After):
            starts.append(it.time.seconds)
        elif isinstance(it, ast.Between):
            starts.append(it.start.seconds)
            ends.append(it.end.seconds)
        elif isinstance(it, (ast.AtPlace, ast.AtCheckPoint, ast.AtProp)):
            if at is not None or checkpoint is not None or prop is not None:
                fail("this beat names two places", it)
            if isinstance(it, ast.AtPlace):
                at = qp((it.point.x, it.point.y))
            elif isinstance(it, ast.AtProp):
                r.prop_named(it.prop)
                prop = it.prop
            else:
                checkpoint = it.checkpoint
        elif isinstance(it, ast.WhenReaches):
            names = list(dict.fromkeys(r.names(it.subject, crowd)))
            if len(names) != 1:
                fail("When ... reaches ... names one character", it.subject)
            after = CheckPointIndex(names[0], it.checkpoint.index, it.checkpoint.span)
    explicit = bool(starts or ends)
    start = max(starts) if starts else (None if explicit or time <= 0 else time)
    end = min(ends) if ends else None
    if start is not None and end is not None and start > end:
        fail("this beat's window is empty: it ends before it starts", qualifiers[-1] if qualifiers else beat)
    return Window(None if start is None else q(start), None if end is None else q(end), at, checkpoint, after, prop)


def _limit(pairs: list[tuple[str, str]], node: object) -> list[tuple[str, str]]:
    if len(pairs) > C.MAX_OPPONENT_PAIRS:
        fail(f"this beat pairs {len(pairs)} characters against each other; at most "
             f"{C.MAX_OPPONENT_PAIRS} pairs are allowed", node,
             hint="a crowd's pairs already fight each other")
    return pairs


def fight(r: "_Resolver", beat: ast.Beat, c: ast.Fight, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a fight")
    if c.opponents is None:
        names = r.names(c.fighters, crowd)
        if len(names) < 2:
            who = names[0] if names else "?"
            fail(f"who does {who} fight?", c, hint=f"write: {who} fights NAME.")
        pairs = [(names[i], names[j]) for i in range(len(names)) for j in range(i + 1, len(names))]
        r.mention(names, time, c.fighters.span)
        for ref in c.fighters.refs:
            if isinstance(ref, ast.Name) and ref.text in r.crowds and len(r.crowds[ref.text].pairs) > 1:
                crowd_ = r.crowds[ref.text]
                r.diag.warn(f"this makes {ref.text} one {2 * len(crowd_.pairs)}-way melee: each of its "
                            f"{len(crowd_.pairs)} pairs already fights, and now everyone fights everyone", ref,
                            hint=f"leave it out to keep the pairs, or write: {ref.text}'s red side fights "
                                 f"{ref.text}'s blue side.")
    else:
        pairs = r.matched(c.fighters, c.opponents, crowd)
        r.mention([n for p in pairs for n in p], time, c.span)
    for a, b in _limit(pairs, c):
        r.emit(Opposition(a, b, "fights", time, c.span))


def chase(r: "_Resolver", beat: ast.Beat, c: ast.Chase, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a chase")
    pairs = _limit(r.matched(c.chasers, c.runaways, crowd), c)
    r.mention([n for p in pairs for n in p], time, c.span)
    for a, b in pairs:
        r.emit(Opposition(a, b, "chases", time, c.span))


def fights_like(r: "_Resolver", beat: ast.Beat, c: ast.FightsLike, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a change of style")
    names = r.names(c.subject, crowd)
    style = r.style_of(c.style)
    r.mention(names, time, c.subject.span)
    for n in dict.fromkeys(names):
        r.emit(PhaseChange(n, time, style, None, c.span))


def fights_with(r: "_Resolver", beat: ast.Beat, c: ast.FightsWith, time: float, crowd: str | None) -> None:
    """``From 0:08, RUNNER fights with the boxing motions.``: from then on RUNNER chooses its actions from
    the boxing library's (the resolver has already added boxing to RUNNER's library, ``widen_libraries``)."""
    _at_a_time(beat, "a change of motions")
    names = r.names(c.subject, crowd)
    libraries: list[str] = []
    for w in c.libraries:
        lib = r.library(w)
        if lib in libraries:
            fail(f'this beat names the motion library "{lib}" twice', w)
        r.info(lib, w)
        libraries.append(lib)
    end = min(r.scene_end, r.length)
    where = beat.prefix.time if isinstance(beat.prefix, (ast.AtTime, ast.FromTime)) else c
    if time >= r.length - 1e-9:
        fail(f"{clock(time)} is not before the end of the story (Length {clock(r.length)}): "
             f"the motions would never change", where, hint="give a time within the story")
    if time > end + 1e-9:
        fail(f"{clock(time)} is after the end of this scene (the next one starts at {clock(end)})",
             where, hint="move the beat to the scene it happens in")
    r.mention(names, time, c.subject.span)
    for n in dict.fromkeys(names):
        have = r.members[n].library.split(MIXED)
        for lib, w in zip(libraries, c.libraries):
            if lib not in have:
                why = r.mix_problem(tuple(have + [lib]))
                if why is None:
                    raise Skip()  # left out of the library for a reason another error already gives
                fail(f"{n}'s motions cannot mix {' and '.join(have + [lib])}: {why}", w,
                     hint="mix libraries of one skeleton (the built-in running and boxing are)")
        motions = () if set(libraries) == set(have) else tuple(libraries)
        r.emit(PhaseChange(n, time, None, None, c.span, motions=motions))


def intelligence_change(r: "_Resolver", beat: ast.Beat, c: ast.IntelligenceChange, time: float,
                        crowd: str | None) -> None:
    _at_a_time(beat, "a change of intelligence")
    names = r.names(ast.Subject((c.name,), span=c.name.span), crowd)
    value = r.intelligence(c.value)
    r.mention(names, time, c.name.span)
    for n in dict.fromkeys(names):
        r.emit(PhaseChange(n, time, None, value, c.span))


def follow_path(r: "_Resolver", beat: ast.Beat, c: ast.FollowPath, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a path")
    movers = [m for ref in c.subject.refs for m in r.movers_of(ref, crowd)]
    r.mention([n for m in movers for n in m.names], time, c.subject.span)
    for m in movers:
        for n in m.names:
            points: list[PathPoint] = []
            for p in c.points:
                near = points[-1].position if points else None
                points.append(path_point(p, m.origin, near, r, n))
            r.emit(PathStep(n, tuple(points), c.span))


def move_toward(r: "_Resolver", beat: ast.Beat, c: ast.MoveToward, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a path")
    movers = [m for ref in c.subject.refs for m in r.movers_of(ref, crowd)]
    r.mention([n for m in movers for n in m.names], time, c.subject.span)
    by = q(c.by.seconds) if c.by else None
    for m in movers:
        point = geometry.toward(m.origin, (c.target.x, c.target.y), c.distance.metres)
        for n in m.names:
            r.emit(PathStep(n, (PathPoint(qp(point), by, c.by.span if c.by else c.span),), c.span))


_DIRECTIONS = {"spiral": ("inward", "outward"), "circle": ("clockwise", "counter-clockwise")}


def move_along(r: "_Resolver", beat: ast.Beat, c: ast.MoveAlong, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a path")
    if c.direction is not None and c.direction not in _DIRECTIONS[c.curve]:
        fail(f'along a {c.curve} one moves {" or ".join(_DIRECTIONS[c.curve])}, not {c.direction}', c)
    if c.distance.metres <= 0:
        fail("how far? the distance must be more than 0 m", c.distance)
    movers = [m for ref in c.subject.refs for m in r.movers_of(ref, crowd)]
    r.mention([n for m in movers for n in m.names], time, c.subject.span)
    by = q(c.by.seconds) if c.by else None
    for m in movers:
        if m.crowd is None or m.pair is None:
            fail(f"{m.names[0]} is not in a crowd, so it has no {c.curve} to move along", c.subject,
                 hint="use: follow the path ..., or: goes to (x, y)")
        shape = r.crowds[m.crowd].shape
        wanted = geometry.Spiral if c.curve == "spiral" else geometry.Circle
        if not isinstance(shape, wanted):
            fail(f"{m.crowd} is not laid out on a {c.curve}", c)
        anchor = r.crowds[m.crowd].anchors[m.pair]
        points = geometry.along(shape, anchor, c.distance.metres, c.direction)
        last = len(points) - 1
        path = tuple(PathPoint(qp(p), by if i == last else None, c.by.span if c.by and i == last else c.span)
                     for i, p in enumerate(points))
        for n in m.names:
            r.emit(PathStep(n, path, c.span))


def knock_down(r: "_Resolver", beat: ast.Beat, c: ast.KnockDown, time: float, crowd: str | None) -> None:
    pairs = _limit(r.matched(c.attackers, c.victims, crowd), c)
    w = window(r, beat, c.qualifiers, time, crowd)
    r.mention([n for p in pairs for n in p], time, c.span)
    for attacker, victim in pairs:
        m = r.members[victim]
        if "fall" not in m.info.tags:
            fail(f"{victim}'s motions ({m.library}) have no fall, so {victim} cannot be knocked down", c.victims)
        r.emit(need(victim, "must", ("fall",), w, attacker, beat, appends=w.at is not None,
                      checkpoint_alternative=attacker, r=r))


def action(r: "_Resolver", beat: ast.Beat, c: ast.Action, time: float, crowd: str | None) -> None:
    names = list(dict.fromkeys(r.names(c.subject, crowd)))
    w = window(r, beat, c.qualifiers, time, crowd)
    r.mention(names, time, c.subject.span)
    by_library: dict[str, tuple[str, ...]] = {}
    for n in names:
        m = r.members[n]
        if m.library not in by_library:
            by_library[m.library] = r.tags(c.words, m.info, f"{n}'s motions ({m.library})")
        r.emit(need(n, c.modality, by_library[m.library], w, None, beat, r=r))


def blow(r: "_Resolver", beat: ast.Beat, c: ast.Blow, time: float, crowd: str | None) -> None:
    """``X hits Y [with a right hook]``, ``X lands a right hook on Y``, ``X catches [Y]``: a requirement
    of the striker X, kept by its ``hit`` / ``catch`` event on Y (``Requirement.event``)."""
    if c.victims is not None:
        pairs = _limit(r.matched(c.attackers, c.victims, crowd), c)
    else:
        pairs = [(a, None) for a in dict.fromkeys(r.names(c.attackers, crowd))]  # type: ignore[misc]
    w = window(r, beat, c.qualifiers, time, crowd, at_time=(-C.BLOW_TOLERANCE, C.BLOW_TOLERANCE))
    r.mention([n for p in pairs for n in p if n is not None], time, c.span)
    verb = "catch" if c.event == "catch" else "hit"
    tags_of: dict[str, tuple[str, ...]] = {}
    for attacker, victim in pairs:
        if attacker == victim:
            fail(f"{attacker} cannot {verb} itself", c.victims if c.victims is not None else c)
        m = r.members[attacker]
        if m.library not in tags_of:
            if c.event == "catch":
                if "catch" not in m.info.tags:
                    fail(f"{attacker}'s motions ({m.library}) have no catch, so {attacker} cannot catch anyone",
                         c.attackers, hint="catches are in the running motions: make it a runner")
                tags_of[m.library] = ("catch",)
            elif c.words is not None:
                tags = r.tags(c.words, m.info, f"{attacker}'s motions ({m.library})")
                cats = m.info.categories or {}
                if cats and tags and cats.get(tags[0]) not in (None, "attack"):
                    fail(f'"{" ".join(c.words.words)}" is not a blow of {attacker}\'s motions ({m.library})',
                         c.words, hint="name an attack: " + ", ".join(sorted(t for t, k in cats.items() if k == "attack")))
                tags_of[m.library] = tags
            else:
                tags_of[m.library] = ()
        r.emit(need(attacker, c.modality, tags_of[m.library], w, None, beat, r=r, event=c.event, on=victim))


def stays_down(r: "_Resolver", beat: ast.Beat, c: ast.StaysDown, time: float, crowd: str | None) -> None:
    """``X stays down until 0:12``: X falls in the window and has not begun to get up by its end."""
    names = list(dict.fromkeys(r.names(c.subject, crowd)))
    if c.modality != "must":
        fail("a character cannot be told not to stay down", c, hint="write: X gets up by 0:12.")
    w = window(r, beat, c.qualifiers, time, crowd)
    if w.end is None:
        fail("until when? a character stays down until a time", c, hint="write: X stays down until 0:12.")
    r.mention(names, time, c.subject.span)
    for n in names:
        m = r.members[n]
        if "fall" not in m.info.tags or "get_up" not in m.info.tags:
            fail(f"{n}'s motions ({m.library}) have no fall and get-up, so {n} cannot stay down", c.subject)
        r.emit(need(n, "must", ("fall",), Window(w.start, w.end, w.at, w.checkpoint, w.after, w.prop), None,
                    beat, r=r, down_until=w.end))


_COMPASS = ("north", "south", "east", "west")
_HEIGHT_WORDS = {"above": "from above", "below": "from below", "eye level": "at eye level"}


def camera_options(options: tuple[ast.CameraOption, ...], shot: str | None, whole: bool) -> dict[str, object]:
    """The camera's distance, viewpoint, elevation and height from ``from the side at 4 m`` (each said
    once; ``from above`` and a height or another angle contradict each other: an error at the second)."""
    out: dict[str, object] = {"distance": None, "viewpoint": None, "elevation": "above" if shot == "above" else None,
                              "height": None}
    said: dict[str, ast.CameraOption] = {}
    for o in options:
        if o.kind == "distance":
            key, value = "distance", o.distance.metres if o.distance else 0.0
            if value <= 0:
                fail("the camera's distance must be more than 0 m", o)
        elif o.kind == "height":
            key, value = "height", o.distance.metres if o.distance else 0.0
            if value <= 0:
                fail("the camera's height must be more than 0 m", o, hint="for a low angle write: from below")
        elif o.kind == "eye_level":
            key, value = "height", "eye level"
        elif o.viewpoint in ("above", "below"):
            key, value = "height", o.viewpoint
        else:
            key, value = "viewpoint", o.viewpoint
            if whole and value not in _COMPASS:
                fail(f'the whole scene is not seen "from {"the " if value == "side" or value == "front" else ""}'
                     f'{value}" (it has no one to stand beside)', o,
                     hint="write a compass side (from the north, south, east or west) or from above")
        if key in said or (key == "height" and shot == "above"):
            first = said.get(key)
            before = "the view from above" if first is None else f"line {first.span.line}, column {first.span.column}"
            fail(f"the camera's {'height' if key == 'height' else key} is said twice (first: {before})", o,
                 hint="keep one of them")
        said[key] = o
        if key == "height" and isinstance(value, str):
            out["elevation"] = value
        else:
            out[key] = q(value) if isinstance(value, float) else value
    return out


def camera_follow(r: "_Resolver", beat: ast.Beat, c: ast.CameraFollow, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a cut" if c.cut else "a camera move")
    names = tuple(dict.fromkeys(r.names(c.targets, crowd)))
    o = camera_options(c.options, c.shot, whole=False)
    size = c.shot if c.shot in ("close-up", "medium", "wide") else None
    r.emit(CameraShot(time, "follow", names, None, o["distance"], c.span, size, o["viewpoint"],  # type: ignore[arg-type]
                      o["elevation"], o["height"]))  # type: ignore[arg-type]


def camera_whole(r: "_Resolver", beat: ast.Beat, c: ast.CameraWhole, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a cut" if c.cut else "a camera move")
    o = camera_options(c.options, None, whole=True)
    r.emit(CameraShot(time, "whole", (), None, o["distance"], c.span, None, o["viewpoint"],  # type: ignore[arg-type]
                      o["elevation"], o["height"]))  # type: ignore[arg-type]


def camera_orbit(r: "_Resolver", beat: ast.Beat, c: ast.CameraOrbit, time: float, crowd: str | None) -> None:
    _at_a_time(beat, "a camera move")
    if c.distance.metres <= 0:
        fail("the camera's orbit needs a radius of more than 0 m", c.distance)
    r.emit(CameraShot(time, "orbit", (), qp((c.center.x, c.center.y)), q(c.distance.metres), c.span))


HANDLERS: dict[type, Callable[..., None]] = {
    ast.Fight: fight, ast.Chase: chase, ast.FightsLike: fights_like, ast.FightsWith: fights_with,
    ast.IntelligenceChange: intelligence_change, ast.FollowPath: follow_path,
    ast.MoveToward: move_toward, ast.MoveAlong: move_along, ast.KnockDown: knock_down,
    ast.Action: action, ast.Blow: blow, ast.StaysDown: stays_down, ast.CameraFollow: camera_follow, ast.CameraWhole: camera_whole,
    ast.CameraOrbit: camera_orbit,
}
