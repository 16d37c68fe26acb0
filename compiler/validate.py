"""Validate: what a resolved story may not ask for, and what it should hear about.

Errors: a character fighting, chasing or knocking down itself; check point
times going backwards; a check point that does not exist; a beat that names a
character before it enters; a character that starts inside a prop or inside
another character's body.  Warnings: a time past the story's ``Length``; a
check point no character can reach in time at its library's top speed.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Iterator

from dsl import ast
from dsl.errors import Span

from .diagnostics import Diagnostics
from .directions import Member, Need, Opposition, PhaseChange, Resolved, Style
from .libraries import MIXED
from .paths import assemble, locate

BODY_RADIUS = 0.2
"""Metres a standing body takes round its start point on the floor, for the start checks: a torso's
radius (~0.15 m) and a little of the arms held in guard (ours).  Two starts closer than twice it, or a
start within it of a prop's box, put one body inside another, or inside the prop."""


def clock(seconds: float) -> str:
    """``72.5`` -> ``1:12.5``: times as the story writes them."""
    minutes, rest = divmod(seconds, 60)
    text = f"{int(minutes)}:{int(rest):02d}"
    frac = round(rest - int(rest), 3)
    return text + (f"{frac:.3f}".rstrip("0")[1:] if frac else "")


def validate(story: ast.Story, resolved: Resolved, diag: Diagnostics, *, complete: bool = True) -> None:
    """Record the problems of ``resolved`` in ``diag``.

    When earlier errors left the story ``complete=False``, only the checks that
    cannot be misled by what is missing run (no check point look-ups, no warnings).
    """
    paths = assemble(resolved)
    _themselves(resolved, diag)
    _path_times(resolved, paths, diag)
    _entrances(resolved, paths, diag)
    _starts(story, resolved, diag)
    if not complete:
        return
    _checkpoint_refs(resolved, paths, diag)
    _past_length(story, resolved, diag)
    _reachable(resolved, paths, diag)
    _styles_the_motions_lack(resolved, diag)
    _motions_unchanged(resolved, diag)
    _blows_between_strangers(resolved, diag)
    _windows_too_short(resolved, diag)


def _themselves(resolved: Resolved, diag: Diagnostics) -> None:
    seen: set[tuple[str, Span]] = set()
    for d in resolved.directions:
        if isinstance(d, Opposition) and d.first == d.second and (d.first, d.span) not in seen:
            seen.add((d.first, d.span))
            verb = "fight" if d.role == "fights" else "chase"
            diag.error(f"{d.first} cannot {verb} itself", d.span)
        elif isinstance(d, Need) and d.by is not None and d.by == d.character and (d.by, d.span) not in seen:
            seen.add((d.by, d.span))
            diag.error(f"{d.by} cannot knock itself down", d.span)


def _checkpoint_refs(resolved: Resolved, paths: dict, diag: Diagnostics) -> None:
    seen: set[Span] = set()
    for d in resolved.directions:
        if not isinstance(d, Need):
            continue
        for ref in (d.at_checkpoint, d.after_reaching):
            if ref is None or ref.span in seen:
                continue
            found = locate(paths, ref)
            if isinstance(found, str):
                seen.add(ref.span)
                diag.error(found, ref.span, hint="give check points with: ... follow the path (x, y), ...")


def _path_times(resolved: Resolved, paths: dict, diag: Diagnostics) -> None:
    seen: set[Span] = set()
    for name, path in paths.items():
        last: float | None = None
        for cp in path:
            if cp.time is None:
                continue
            if last is not None and cp.time < last and cp.span not in seen:
                seen.add(cp.span)
                diag.error(f"{name}'s check point times go backwards: {clock(cp.time)} comes after {clock(last)}",
                           cp.span)
            last = cp.time if last is None else max(last, cp.time)


def _entrances(resolved: Resolved, paths: dict, diag: Diagnostics) -> None:
    enters = {m.name: m.enters for m in resolved.members}
    seen: set[tuple[str, Span]] = set()
    for m in resolved.mentions:
        if m.time + 1e-9 < enters[m.character] and (m.character, m.span) not in seen:
            seen.add((m.character, m.span))
            diag.error(f"{m.character} enters at {clock(enters[m.character])}, but this beat happens at {clock(m.time)}",
                       m.span, hint=f"move the beat to a later scene, or write: From {clock(enters[m.character])}, ...")
    for name, path in paths.items():
        for cp in path:
            if cp.time is not None and cp.time + 1e-9 < enters[name] and (name, cp.span) not in seen:
                seen.add((name, cp.span))
                diag.error(f"{name} enters at {clock(enters[name])}, too late for a check point at {clock(cp.time)}",
                           cp.span)


def _start_spans(story: ast.Story, resolved: Resolved) -> dict[str, Span]:
    """Where each character's start is written: a CAST line's ``at (x, y)``, else where it is defined."""
    spans = {m.name: m.span for m in resolved.members}
    for cm in story.cast:
        if cm.at is not None and cm.name.text in spans:
            spans[cm.name.text] = cm.at.span
    return spans


def _inside_box(point: tuple[float, float], centre: tuple[float, float], size: tuple[float, float, float],
                heading: float, grow: float) -> bool:
    dx, dy = point[0] - centre[0], point[1] - centre[1]
    c, s = math.cos(math.radians(heading)), math.sin(math.radians(heading))
    u, v = dx * c + dy * s, -dx * s + dy * c
    return abs(u) < size[0] / 2 + grow and abs(v) < size[1] / 2 + grow


def _starts(story: ast.Story, resolved: Resolved, diag: Diagnostics) -> None:
    """A start inside a prop's box (where it stands, or where a moving one waits), or inside another body
    (of two crowd fighters, the crowd's own layout warning speaks instead)."""
    spans = _start_spans(story, resolved)
    members = resolved.members
    for i, m in enumerate(members):
        at = f"({m.start[0]:g}, {m.start[1]:g})"
        for p in resolved.props:
            if _inside_box(m.start, p.start, p.size, p.heading, BODY_RADIUS):
                diag.error(f"{m.name} starts at {at}, inside {p.name}", spans[m.name],
                           hint=f"start {m.name} at least {BODY_RADIUS:g} m outside {p.name}'s "
                                f"{p.size[0]:g} m by {p.size[1]:g} m box")
                break
        for o in members[:i]:
            if m.crowd is not None and o.crowd is not None:
                continue  # a crowd's layout packing its own fighters is a warning of its own (resolve)
            d = math.dist(m.start, o.start)
            if d < 2 * BODY_RADIUS:
                diag.error(f"{m.name} starts at {at}, {d:.2f} m from {o.name}'s start: inside {o.name}'s body",
                           spans[m.name], hint=f"start them at least {2 * BODY_RADIUS:g} m apart")
                break


def _times(node: Any) -> Iterator[ast.Time]:
    if isinstance(node, ast.Time):
        yield node
    elif dataclasses.is_dataclass(node):
        for f in dataclasses.fields(node):
            if f.name != "span":
                yield from _times(getattr(node, f.name))
    elif isinstance(node, tuple):
        for item in node:
            yield from _times(item)


def _past_length(story: ast.Story, resolved: Resolved, diag: Diagnostics) -> None:
    length = resolved.length
    for t in _times(story):
        if t.seconds > length + 1e-9 and not _is_length(story, t):
            diag.warn(f"{clock(t.seconds)} is after the end of the story (Length {clock(length)})", t)


def _is_length(story: ast.Story, t: ast.Time) -> bool:
    return any(e.key == "length" and e.value is t for e in story.title_page)


def _reachable(resolved: Resolved, paths: dict, diag: Diagnostics) -> None:
    by_span: dict[Span, list[str]] = {}
    messages: dict[Span, str] = {}
    for m in resolved.members:
        speed = m.info.top_speed
        position, since, walked = m.start, max(0.0, m.enters), 0.0
        for cp in paths[m.name]:
            walked += math.dist(position, cp.position)
            position = cp.position
            if cp.time is None:
                continue
            dt = cp.time - since
            if walked > 1e-6 and (dt <= 0 or walked / dt > speed + 1e-9):
                by_span.setdefault(cp.span, []).append(m.name)
                if cp.span not in messages:
                    where = f"{m.name} cannot reach ({cp.position[0]:g}, {cp.position[1]:g}) by {clock(cp.time)}"
                    if dt <= 0:
                        messages[cp.span] = f"{where}: {walked:.1f} m in no time"
                    else:
                        messages[cp.span] = (f"{where}: {walked:.1f} m in {dt:.1f} s needs {walked / dt:.1f} m/s, "
                                             f"and the {m.library} motions reach {speed:g} m/s")
            since, walked = cp.time, 0.0
    for span, names in by_span.items():
        others = names[1:]
        extra = ""
        if len(others) == 1:
            extra = f" (nor can {others[0]})"
        elif others:
            extra = f" (nor can {len(others)} others)"
        diag.warn(messages[span] + extra, span, hint="give it more time or a shorter path")


def _lacks(m: Member, style: Style) -> str | None:
    """What ``style`` asks that ``m``'s motions cannot do (None: nothing)."""
    cats = m.info.categories
    if not cats:
        return None  # an imported library that does not say its categories: nothing to judge by
    blows = sorted(t for t, k in cats.items() if k == "attack" and t != "catch")
    comp = style.competitive
    if (comp.w_b_short > 0 or comp.w_b_long > 0) and not blows:
        return (f"{m.name}'s motions ({m.library}) have no blows, so fighting like {_article(style.name)} "
                f"deals no damage")
    if comp.w_catch > 0 and "catch" not in m.info.tags:
        return f"{m.name}'s motions ({m.library}) have no catch, so {style.name}'s catching reward never pays"
    return None


def _article(word: str) -> str:
    return ("an " if word[:1] in "aeiou" else "a ") + word


def _styles_the_motions_lack(resolved: Resolved, diag: Diagnostics) -> None:
    """A style (in the CAST or from a beat on) that the character's motions cannot perform: no effect."""
    members = {m.name: m for m in resolved.members}
    for m in resolved.members:
        why = _lacks(m, m.style)
        if why is not None:
            diag.warn(why, m.span, hint=_lack_hint(m))
    for d in resolved.directions:
        if isinstance(d, PhaseChange) and d.style is not None and d.character in members:
            m = members[d.character]
            why = _lacks(m, d.style)
            if why is not None:
                diag.warn(f"from {clock(d.start)}, " + why, d.span, hint=_lack_hint(m))


def _motions_unchanged(resolved: Resolved, diag: Diagnostics) -> None:
    """``fights with the boxing motions`` when the character already chooses from exactly those: no effect."""
    for m in resolved.members:
        every = tuple(m.library.split(MIXED))
        current, since = set(m.first_motions or every), None
        changes = sorted((d for d in resolved.directions if isinstance(d, PhaseChange) and d.character == m.name
                          and d.motions is not None), key=lambda d: d.start)
        for d in changes:
            wanted = set(d.motions or every)
            if wanted == current:
                names = " and ".join(x for x in every if x in wanted)
                when = f" (since {clock(since)})" if since is not None else ""
                diag.warn(f"{m.name} already fights with the {names} motions{when}", d.span,
                          hint="leave this beat out, or name other motions")
            else:
                current, since = wanted, d.start


def _lack_hint(m: Member) -> str:
    if "catch" in m.info.tags:
        return f"a runner fights as a chaser or a runaway; or give {m.name} boxing or sword motions"
    return f"give {m.name} motions that have it, or a style that does not ask for it"


def _blows_between_strangers(resolved: Resolved, diag: Diagnostics) -> None:
    """A knock-down, blow or catch asked of someone who never competes with its victim: no term of the
    planner makes it try (its opponents are the only ones its search strikes at)."""
    since: dict[tuple[str, str], tuple[float, str]] = {}
    for d in resolved.directions:
        if isinstance(d, Opposition):
            back = "flees" if d.role == "chases" else d.role
            for pair, role in (((d.first, d.second), d.role), ((d.second, d.first), back)):
                old = since.get(pair)
                if old is None or d.start < old[0]:
                    since[pair] = (d.start, role)
    seen: set[tuple[Span, str, str]] = set()
    for d in resolved.directions:
        if not isinstance(d, Need) or d.kind != "must":
            continue
        if d.by is not None:
            attacker, victim, verb = d.by, d.character, "knock down"
        elif d.event is not None:
            attacker, victim, verb = d.character, d.on, ("catch" if d.event == "catch" else "hit")
        else:
            continue
        if attacker == victim:
            continue  # an error of its own (_themselves)
        if victim is None:
            if not any(a == attacker for a, _ in since):
                diag.warn(f"{attacker} competes with no one, so nothing makes it {verb} anyone", d.span,
                          hint=f"add: {attacker} {'chases' if verb == 'catch' else 'fights'} NAME.")
            continue
        key = (d.span, attacker, victim)
        if key in seen:
            continue
        seen.add(key)
        found = since.get((attacker, victim))
        want = "chases" if verb == "catch" else "fights"
        if found is None:
            diag.warn(f"{attacker} does not {'chase' if want == 'chases' else 'fight'} {victim}, so nothing makes "
                      f"{attacker} {verb} {victim}", d.span, hint=f"add: {attacker} {want} {victim}.")
        elif verb == "catch" and found[1] != "chases":
            diag.warn(f"{attacker} {found[1]} {victim} but does not chase it: only a chaser catches", d.span,
                      hint=f"add: {attacker} chases {victim}.")
        elif d.end is not None and found[0] >= d.end - 1e-9:
            diag.warn(f"{attacker} and {victim} compete only from {clock(found[0])}, after this window ends "
                      f"({clock(d.end)})", d.span, hint="start the fight earlier, or move the window later")


def _windows_too_short(resolved: Resolved, diag: Diagnostics) -> None:
    """A window that closes before the quickest action that can keep it: a get-up needs a fall before
    it (the library's shortest fall), a blow lands some time after the attack starts (its first active
    frame).  Only for libraries whose timings the catalog knows (``LibraryInfo.timings``)."""
    members = {m.name: m for m in resolved.members}
    needs = [d for d in resolved.directions if isinstance(d, Need) and d.kind == "must"]
    seen: set[tuple[Span, str]] = set()
    for d in needs:
        m = members.get(d.character)
        if m is None or m.info.timings is None or d.end is None or (d.span, d.character) in seen:
            continue
        timings = m.info.timings
        begin = max(0.0, m.enters)
        if d.event is not None:
            key = "catch" if d.event == "catch" else (d.tags[0] if d.tags else "attack")
            delay = timings.get(key, (0.0, 0.0, None))[2]
            if delay is not None and d.end <= begin + delay + 1e-9:
                seen.add((d.span, d.character))
                what = "catch" if d.event == "catch" else ("blow" if not d.tags else " ".join(d.tags[1:] + d.tags[:1]))
                diag.warn(f"{d.character}'s quickest {what} lands {delay:.2f} s after it starts, so none can land "
                          f"by {clock(d.end)}", d.span, hint="end the window later")
            continue
        if d.tags != ("get_up",) or "fall" not in timings:
            continue
        shortest = timings["fall"][0]
        if d.end < begin + shortest - 1e-9:
            seen.add((d.span, d.character))
            diag.warn(f"{d.character} cannot get up by {clock(d.end)}: a get-up comes after a fall, and "
                      f"{d.character}'s falls take {shortest:.1f} s at least", d.span, hint="end the window later")
            continue
        for f in needs:
            if f.character == d.character and f.tags == ("fall",) and f.start is not None and f.down_until is None \
                    and f.start < d.end and f.start + shortest > d.end + 1e-9 and (d.start is None or d.start <= f.start):
                seen.add((d.span, d.character))
                diag.warn(f"this window is shorter than {d.character}'s shortest fall: the fall asked from "
                          f"{clock(f.start)} (line {f.line}) is over at {clock(round(f.start + shortest, 1))} at the "
                          f"earliest, after {clock(d.end)}", d.span,
                          hint=f"get up by {clock(math.ceil(f.start + shortest + 0.5))} or later")
                break
