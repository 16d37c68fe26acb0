"""The resolved story: characters with their libraries and styles, and the story's directions.

``resolve`` turns the AST into a ``Resolved``: every name looked up, every
style's ``like`` chain folded, every action word turned into tags, every beat
given its time, crowds expanded into characters.  ``validate`` checks it and
``lower`` turns it into the ``CompiledStory``.  Nothing here refers to lark.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Union

from dsl.errors import Span

from .compiled import (
    CameraElevation, CameraShotSize, CameraViewpoint, CombinationRecord, CompetitiveTerms, CooperativeTerms, Prop, Scene,
)
from .libraries import LibraryInfo

Point = tuple[float, float]


@dataclass(frozen=True)
class Style:
    """A style with its ``like`` chain folded in."""

    name: str
    competitive: CompetitiveTerms
    cooperative: CooperativeTerms


@dataclass(frozen=True)
class Member:
    """A character of the story (from the CAST or made by a CROWD)."""

    name: str
    span: Span
    """Where the character is defined."""
    library: str
    info: LibraryInfo
    style: Style
    intelligence: int
    start: Point
    facing: float | None
    facing_target: str | None
    enters: float
    colour_name: str | None
    """A palette name or ``#rrggbb``; None to be given one."""
    team: str | None
    crowd: str | None = None
    side: Literal["red", "blue"] | None = None
    pair: int | None = None
    """0-based pair index within the crowd."""
    first_motions: tuple[str, ...] = ()
    """The libraries chosen from at the start when beats (``fights with the boxing motions``) add
    libraries to the CAST's: the CAST's; empty: every library of ``library``."""


@dataclass(frozen=True)
class Opposition:
    """``first`` fights (or chases) ``second`` from ``start`` on."""

    first: str
    second: str
    role: Literal["fights", "chases"]
    start: float
    span: Span


@dataclass(frozen=True)
class PhaseChange:
    """From ``start`` on, ``character`` fights like ``style`` and/or thinks ``intelligence`` deep."""

    character: str
    start: float
    style: Style | None
    intelligence: int | None
    span: Span
    motions: tuple[str, ...] | None = None
    """``fights with the boxing motions``: the libraries chosen from from ``start`` on (() for all of the
    character's); None: unchanged."""


@dataclass(frozen=True)
class PathPoint:
    position: Point
    time: float | None
    span: Span


@dataclass(frozen=True)
class PathStep:
    """Check points appended to ``character``'s path, in order."""

    character: str
    points: tuple[PathPoint, ...]
    span: Span


@dataclass(frozen=True)
class CheckPointIndex:
    """A check point of ``owner``'s path: 1-based ``index``, or the last one (None)."""

    owner: str
    index: int | None
    span: Span
    alternative: str | None = None
    """Whose path to use when ``owner`` has none (``knocks down ... at the last check point``)."""


@dataclass(frozen=True)
class Need:
    """An action requirement, before the check points it may refer to are known."""

    character: str
    kind: Literal["must", "must_not"]
    tags: tuple[str, ...]
    start: float | None
    end: float | None
    at: Point | None
    at_checkpoint: CheckPointIndex | None
    """``at the last check point``: at that check point's position, once it is reached."""
    after_reaching: CheckPointIndex | None
    by: str | None
    line: int
    span: Span
    appends_checkpoint: bool = False
    """``knocks down ... at (x, y)``: the place joins the paths of ``character`` and ``by``."""
    event: Literal["hit", "catch"] | None = None
    """Kept by a ``hit`` / ``catch`` event of ``character`` (the striker) on ``on`` (None: anyone)."""
    on: str | None = None
    down_until: float | None = None
    """``stays down until T``: the fall is begun in the window and no get_up follows before T."""


@dataclass(frozen=True)
class CameraShot:
    start: float
    mode: Literal["follow", "whole", "orbit"]
    targets: tuple[str, ...]
    center: Point | None
    distance: float | None
    span: Span
    shot: CameraShotSize | None = None
    viewpoint: CameraViewpoint | None = None
    elevation: CameraElevation | None = None
    height: float | None = None


Direction = Union[Opposition, PhaseChange, PathStep, Need, CameraShot]


@dataclass(frozen=True)
class Mention:
    """A beat at ``time`` names ``character`` (checked against its entrance)."""

    character: str
    time: float
    span: Span


@dataclass(frozen=True)
class Resolved:
    title: str
    author: str | None
    source: str
    seed: int
    length: float
    frame_rate: float
    default_library: str
    members: tuple[Member, ...]
    props: tuple[Prop, ...]
    table: tuple[CombinationRecord, ...]
    scenes: tuple[Scene, ...]
    directions: tuple[Direction, ...]
    """In the order the story writes them."""
    mentions: tuple[Mention, ...]

    def member(self, name: str) -> Member:
        for m in self.members:
            if m.name == name:
                return m
        raise KeyError(name)
