"""Lower: a validated ``Resolved`` story -> the ``CompiledStory`` the runtime reads.

Per character: phases (the CAST style, intelligence and motions from 0, then
each change in time order), opponents, allies, the check points and the action
requirements; colours and default facings are settled here.
"""

from __future__ import annotations

import math

from . import constants as C
from .compiled import (
    CameraDirective, Character, CheckPoint, CompiledStory, Opponent, Phase, Requirement, q,
)
from .directions import CameraShot, Member, Need, Opposition, PhaseChange, Resolved
from .paths import Draft, assemble, locate


def lower(resolved: Resolved) -> CompiledStory:
    paths = assemble(resolved)
    colours = _colours(resolved.members)
    opponents = _opponents(resolved)
    allies = _allies(resolved)
    characters = []
    for m in resolved.members:
        opp = opponents.get(m.name, [])
        path = tuple(CheckPoint(cp.position, cp.time, tuple(cp.actions)) for cp in paths[m.name])
        facing, target = _facing(m, opp, paths[m.name])
        colour_name, colour = colours[m.name]
        characters.append(Character(
            name=m.name, library=m.library, colour=colour, colour_name=colour_name, team=m.team,
            start=m.start, facing=facing, facing_target=target, enters=m.enters,
            phases=_phases(m, resolved), opponents=tuple(opp), allies=allies.get(m.name, ()),
            path=path, requirements=_requirements(m, resolved, paths), crowd=m.crowd, side=m.side,
        ))
    camera = sorted((d for d in resolved.directions if isinstance(d, CameraShot)), key=lambda d: d.start)
    return CompiledStory(
        title=resolved.title, author=resolved.author, source=resolved.source, seed=resolved.seed,
        length=q(resolved.length), frame_rate=q(resolved.frame_rate), default_library=resolved.default_library,
        characters=tuple(characters), props=resolved.props, scenes=resolved.scenes,
        camera=tuple(CameraDirective(d.start, d.mode, d.targets, d.center, d.distance, d.shot, d.viewpoint,
                                     d.elevation, d.height) for d in camera),
        table=resolved.table,
    )


def _phases(m: Member, resolved: Resolved) -> tuple[Phase, ...]:
    phases = [Phase(0.0, m.style.name, m.style.competitive, m.style.cooperative, m.intelligence, m.first_motions)]
    changes = sorted((d for d in resolved.directions if isinstance(d, PhaseChange) and d.character == m.name),
                     key=lambda d: d.start)
    for d in changes:
        current = phases[-1]
        style = d.style
        new = Phase(
            d.start,
            style.name if style else current.style,
            style.competitive if style else current.competitive,
            style.cooperative if style else current.cooperative,
            d.intelligence if d.intelligence is not None else current.intelligence,
            d.motions if d.motions is not None else current.motions,
        )
        if abs(current.start - d.start) < 1e-9:
            phases[-1] = new
        else:
            phases.append(new)
    return tuple(phases)


def _opponents(resolved: Resolved) -> dict[str, list[Opponent]]:
    out: dict[str, dict[tuple[str, str], Opponent]] = {}

    def add(who: str, other: str, role: str, start: float) -> None:
        mine = out.setdefault(who, {})
        key = (other, role)
        if key not in mine or mine[key].start > start:
            mine[key] = Opponent(other, role, start)  # type: ignore[arg-type]

    for d in resolved.directions:
        if isinstance(d, Opposition) and d.first != d.second:
            if d.role == "fights":
                add(d.first, d.second, "fights", d.start)
                add(d.second, d.first, "fights", d.start)
            else:
                add(d.first, d.second, "chases", d.start)
                add(d.second, d.first, "flees", d.start)
    return {k: sorted(v.values(), key=lambda o: o.start) for k, v in out.items()}


def _allies(resolved: Resolved) -> dict[str, tuple[str, ...]]:
    """Chasers of one runaway, and members of one team."""
    friends: dict[str, set[str]] = {}
    chasers: dict[str, set[str]] = {}
    for d in resolved.directions:
        if isinstance(d, Opposition) and d.role == "chases" and d.first != d.second:
            chasers.setdefault(d.second, set()).add(d.first)
    teams: dict[str, set[str]] = {}
    for m in resolved.members:
        if m.team is not None:
            teams.setdefault(m.team, set()).add(m.name)
    for group in [*chasers.values(), *teams.values()]:
        for a in group:
            friends.setdefault(a, set()).update(group - {a})
    order = {m.name: i for i, m in enumerate(resolved.members)}
    return {k: tuple(sorted(v, key=order.__getitem__)) for k, v in friends.items() if v}


def _requirements(m: Member, resolved: Resolved, paths: dict[str, list[Draft]]) -> tuple[Requirement, ...]:
    out = []
    for d in resolved.directions:
        if not isinstance(d, Need) or d.character != m.name:
            continue
        at, after = d.at, None
        if d.after_reaching is not None:
            found = locate(paths, d.after_reaching)
            after = found if isinstance(found, tuple) else None
        if d.at_checkpoint is not None:
            found = locate(paths, d.at_checkpoint)
            if isinstance(found, tuple):
                at = paths[found[0]][found[1]].position
                after = after or found
        out.append(Requirement(
            kind=d.kind, tags=d.tags, start=d.start, end=d.end, at=at,
            radius=C.CHECKPOINT_RADIUS if at is not None else None, by=d.by, after_reaching=after, line=d.line,
            event=d.event, on=d.on, down_until=d.down_until,
        ))
    return tuple(out)


def _facing(m: Member, opponents: list[Opponent], path: list[Draft]) -> tuple[float | None, str | None]:
    """What a character faces at the start: as written, else its first opponent, its first check point, or +x."""
    if m.facing is not None or m.facing_target is not None:
        return m.facing, m.facing_target
    if opponents:
        return None, opponents[0].name
    for cp in path:
        dx, dy = cp.position[0] - m.start[0], cp.position[1] - m.start[1]
        if dx or dy:
            return q(math.degrees(math.atan2(dy, dx))), None
    return 0.0, None


def _colours(members: tuple[Member, ...]) -> dict[str, tuple[str, tuple[float, float, float]]]:
    """Each character's colour: as written, else the next palette colour nobody has asked for."""
    taken = {m.colour_name for m in members if m.colour_name}
    free = [c for c in C.PALETTE if c not in taken] or list(C.PALETTE)
    out = {}
    i = 0
    for m in members:
        name = m.colour_name
        if name is None:
            name = free[i % len(free)]
            i += 1
        hex_colour = name if name.startswith("#") else C.PALETTE[name]
        r, g, b = C.srgb_to_linear(hex_colour)
        out[m.name] = (name, (q(r), q(g), q(b)))
    return out
