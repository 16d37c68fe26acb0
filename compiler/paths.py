"""Each character's check points, in the order the story gives them.

Path beats append their points; ``X knocks down Y at (x, y)`` appends the
place to both paths unless it is already their last point.  Requirements that
name a place on a character's path (``At (9, 14), BRUTE falls.``) or a check
point (``at the last check point``) become actions required there.  Used by
``validate`` (to check) and ``lower`` (to build), so both see the same paths.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from dsl.errors import Span

from .directions import CheckPointIndex, Need, PathStep, Point, Resolved


@dataclass
class Draft:
    position: Point
    time: float | None
    span: Span
    actions: list[tuple[str, ...]] = field(default_factory=list)


def assemble(resolved: Resolved) -> dict[str, list[Draft]]:
    """Character name -> its check points (actions attached)."""
    paths: dict[str, list[Draft]] = {m.name: [] for m in resolved.members}
    for d in resolved.directions:
        if isinstance(d, PathStep):
            paths[d.character].extend(Draft(p.position, p.time, p.span) for p in d.points)
        elif isinstance(d, Need) and d.appends_checkpoint and d.at is not None:
            for name in (d.character, d.by):
                if name is not None and (not paths[name] or paths[name][-1].position != d.at):
                    paths[name].append(Draft(d.at, None, d.span))
    for d in resolved.directions:
        if not isinstance(d, Need) or d.kind != "must":
            continue
        path = paths[d.character]
        if d.at is not None:
            for cp in reversed(path):
                if cp.position == d.at:
                    _require(cp, d.tags)
                    break
        elif d.at_checkpoint is not None:
            found = locate(paths, d.at_checkpoint)
            if isinstance(found, tuple) and found[0] == d.character:
                _require(path[found[1]], d.tags)
    return paths


def _require(cp: Draft, tags: tuple[str, ...]) -> None:
    if tags not in cp.actions:
        cp.actions.append(tags)


def locate(paths: dict[str, list[Draft]], ref: CheckPointIndex) -> tuple[str, int] | str:
    """(owner, 0-based index) of the check point ``ref`` names, or why there is none."""
    owner = ref.owner
    if not paths.get(owner) and ref.alternative and paths.get(ref.alternative):
        owner = ref.alternative
    path = paths.get(owner) or []
    if not path:
        return f"{ref.owner} has no check points" + (
            f", nor has {ref.alternative}" if ref.alternative and ref.alternative != ref.owner else "")
    index = len(path) - 1 if ref.index is None else ref.index - 1
    if index >= len(path):
        count = "one check point" if len(path) == 1 else f"{len(path)} check points"
        return f"{owner} has only {count}"
    return (owner, index)
