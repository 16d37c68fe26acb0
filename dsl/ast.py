"""The typed syntax tree of a ``.story`` file: one frozen dataclass per construct.

The parser builds these nodes once, at the dsl/ boundary; the compiler reads
nothing else.  Every node carries the ``Span`` it was written at (file, line,
column, end), so any later stage can point at it.  Values are already in the
story's units: seconds, metres, degrees, metres per second.  Names, styles
and action words are kept as written; the compiler resolves them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Union

from .errors import Span

# --------------------------------------------------------------------------
# Values


@dataclass(frozen=True)
class Number:
    value: float
    text: str
    """The number as written (``"1000"``), for messages."""
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Time:
    seconds: float
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Distance:
    metres: float
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Angle:
    degrees: float
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Speed:
    metres_per_second: float
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Point:
    """A floor point ``(x, y)`` in metres."""

    x: float
    y: float
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Name:
    """A capitalised name: a character, a prop, a crowd or a team (``HERO``)."""

    text: str
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Word:
    """A lower-case word: a style, a motion library, a colour, a role word (``boxer``)."""

    text: str
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Text:
    """Free text (a title, an author)."""

    text: str
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class HexColour:
    """A colour written ``#rrggbb``."""

    text: str
    span: Span = field(kw_only=True)


# --------------------------------------------------------------------------
# Title page

TitleKey = Literal["title", "author", "seed", "length", "frame_rate", "motions"]


@dataclass(frozen=True)
class TitleEntry:
    """A ``Key: value`` line of the title page."""

    key: TitleKey
    value: Union[Text, Number, Time, Word]
    key_span: Span
    """Where the key is written."""
    span: Span = field(kw_only=True)


# --------------------------------------------------------------------------
# Definitions

StyleField = Literal[
    "w_q", "q_d", "w_r", "r_d", "w_b_short", "w_b_long", "w_d", "w_s",
    "w_catch", "w_caught", "w_repeat", "coop_w_q", "w_p", "w_a",
]
"""Fields a STYLE sentence may set; ``coop_w_q`` is the cooperative heading weight."""


@dataclass(frozen=True)
class StyleSetting:
    """One field set by a style sentence (``keeps 2 m from the opponent, weight 10`` sets two)."""

    key: StyleField
    value: float
    sentence: str
    """The sentence's first words, for messages (``keeps``)."""
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class StyleDef:
    """``STYLE name[, like other]:`` and its sentences."""

    name: Word
    like: Word | None
    settings: tuple[StyleSetting, ...]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CastMember:
    """A line of a ``CAST:`` block."""

    name: Name
    words: tuple[Word, ...]
    """Bare words in order: the motion library (or role word), the style, a colour."""
    colour: HexColour | None
    intelligence: Number | None
    at: Point | None
    facing: Union[Name, Angle, None]
    enters: Time | None
    team: Union[Name, Word, None]
    span: Span = field(kw_only=True)
    libraries: tuple[Word, ...] = field(default=(), kw_only=True)
    """``running and boxing``: the motion libraries of a mixed library, in order (empty: none given so)."""


@dataclass(frozen=True)
class PropRoute:
    """``from (x, y) to (x, y) at S m/s``."""

    start: Point
    end: Point
    speed: Speed
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class PropDef:
    """``PROP NAME: box L m by W m [by H m], ...``."""

    name: Name
    length: Distance
    width: Distance
    height: Distance | None
    route: PropRoute | None
    starts: Time | None
    """``from 0:30``: when a moving prop sets off."""
    at: Point | None
    facing: Angle | None
    colour: Union[Word, HexColour, None]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class ActionWords:
    """Words naming an action, as written (``("throws", "a", "right", "jab")``)."""

    words: tuple[str, ...]
    word_spans: tuple[Span, ...]
    """Where each word is written."""
    span: Span = field(kw_only=True)

    @property
    def text(self) -> str:
        return " ".join(self.words)


@dataclass(frozen=True)
class TableRow:
    """``duck against right jab: 0.75``."""

    action: ActionWords
    against: ActionWords
    value: Number
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CrowdPairs:
    """``12 pairs of boxers, infighter against outboxer, intelligence 3``."""

    count: Number
    performers: Word
    """A role word or library (``boxers``, ``swordsmen``, ``runners``, ``sword``)."""
    styles: tuple[Word, ...]
    """One style for both sides, or the red side's and the blue side's."""
    intelligence: tuple[Number, ...]
    """One for both sides, or the red side's and the blue side's."""
    enters: Time | None
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class SpiralLayout:
    """``on a spiral around (x, y) from R1 m to R2 m``."""

    center: Point
    inner: Distance
    outer: Distance
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CircleLayout:
    """``on a circle of radius R m around (x, y)``."""

    radius: Distance
    center: Point
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class GridLayout:
    """``in a grid of C by R, D m apart [around (x, y)]``."""

    columns: Number
    rows: Number
    spacing: Distance
    center: Point | None
    span: Span = field(kw_only=True)


Layout = Union[SpiralLayout, CircleLayout, GridLayout]


# --------------------------------------------------------------------------
# Beats: who they are about


@dataclass(frozen=True)
class CrowdSide:
    """``SPIRAL's red side`` (or ``the red side`` inside a crowd's block)."""

    crowd: Name | None
    side: Literal["red", "blue"]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class EachPair:
    """``each pair [of SPIRAL]`` / ``SPIRAL's pairs``: every pair, moving as one."""

    crowd: Name | None
    span: Span = field(kw_only=True)


Ref = Union[Name, CrowdSide, EachPair]


@dataclass(frozen=True)
class Subject:
    """Who a beat is about: ``HERO and BRUTE``, ``SPIRAL's red side``, ``each pair``."""

    refs: tuple[Ref, ...]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CheckPointRef:
    """``the last check point``, ``the 2nd check point``, ``check point 3``."""

    index: int | None
    """1-based as written; None for the last one."""
    span: Span = field(kw_only=True)


# --------------------------------------------------------------------------
# Beats: when and where (prefixes and qualifiers)


@dataclass(frozen=True)
class AtTime:
    """``At 0:30, ...`` / ``... at 0:30``."""

    time: Time
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class AtPlace:
    """``At (9, 14), ...`` / ``... at (9, 14)``."""

    point: Point
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class AtProp:
    """``At the FOUNTAIN, ...`` / ``... at the FOUNTAIN``: beside a standing prop."""

    prop: Name
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class FromTime:
    """``From 0:20, ...``."""

    time: Time
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class WhenReaches:
    """``When HERO reaches the last check point, ...``."""

    subject: Subject
    checkpoint: CheckPointRef
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Before:
    """``before 0:30`` / ``by 0:30``."""

    time: Time
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class After:
    time: Time
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Between:
    start: Time
    end: Time
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class AtCheckPoint:
    """``... at the last check point``."""

    checkpoint: CheckPointRef
    span: Span = field(kw_only=True)


Prefix = Union[AtTime, AtPlace, AtProp, FromTime, WhenReaches]
Qualifier = Union[Before, After, Between, AtTime, AtPlace, AtProp, AtCheckPoint]


# --------------------------------------------------------------------------
# Beats: what happens (clauses)


@dataclass(frozen=True)
class PathPoint:
    """A check point of a path: ``(5, 3) at 0:12``; ``+(2, 0)`` is relative to the start; ``the
    FOUNTAIN`` is beside a prop (``point`` is then None)."""

    point: Point | None
    relative: bool
    time: Time | None
    prop: Name | None = None
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Fight:
    """``HERO and BRUTE fight.`` / ``ALLY fights ENEMY.``"""

    fighters: Subject
    opponents: Subject | None
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class FightsLike:
    """``HERO fights like a brawler.``"""

    subject: Subject
    style: Word
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class FightsWith:
    """``RUNNER fights with the boxing motions.`` (``... with the running and boxing motions.``)"""

    subject: Subject
    libraries: tuple[Word, ...]
    """The motion libraries named, in order (one or more)."""
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Chase:
    """``SEEKER chases RUNNER.`` (``RUNNER flees from SEEKER.`` is written the same way)."""

    chasers: Subject
    runaways: Subject
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class FollowPath:
    """``HERO and BRUTE follow the path (2, 0), (5, 3) at 0:12.`` / ``HERO goes to (3, 1).``"""

    subject: Subject
    points: tuple[PathPoint, ...]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class MoveToward:
    """``each pair moves toward (0, 0), 6 m by 0:30.``"""

    subject: Subject
    target: Point
    distance: Distance
    by: Time | None
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class MoveAlong:
    """``each pair moves along the spiral inward, 6 m by 0:30.``"""

    subject: Subject
    curve: Literal["spiral", "circle"]
    direction: str | None
    """``inward``/``outward``/``clockwise``/``counter-clockwise`` as written, normalised."""
    distance: Distance
    by: Time | None
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class KnockDown:
    """``ALLY knocks down ENEMY at (11, 6).``"""

    attackers: Subject
    victims: Subject
    qualifiers: tuple[Qualifier, ...]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Blow:
    """``GUARD catches THIEF by 0:09.`` / ``HERO hits BRUTE with a right hook at 0:05.`` / ``HERO lands a
    right hook on BRUTE at 0:05.`` / ``HERO never hits BRUTE.``: kept by the timeline's ``hit`` or
    ``catch`` event, not by an action begun."""

    attackers: Subject
    victims: Subject | None
    """None: anyone (``GUARD catches between 0:09 and 0:12.``)."""
    modality: Literal["must", "must_not"]
    event: Literal["hit", "catch"]
    words: ActionWords | None
    """The blow (``right hook``); None: any blow (a catch for ``catches``)."""
    qualifiers: tuple[Qualifier, ...]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class StaysDown:
    """``BRUTE stays down until 0:12.``: fallen and not yet getting up at that time."""

    subject: Subject
    modality: Literal["must", "must_not"]
    qualifiers: tuple[Qualifier, ...]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class IntelligenceChange:
    """``BRUTE's intelligence is 2.``"""

    name: Name
    value: Number
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CameraOption:
    """How the camera stands: ``from the side`` / ``from above`` (``viewpoint``), ``at 4 m``
    (``distance``), ``at eye level`` (``eye_level``), ``at a height of 3 m`` (``height``)."""

    kind: Literal["viewpoint", "distance", "eye_level", "height"]
    viewpoint: str | None = None
    """``side``, ``front``, ``behind``, ``above``, ``below``, ``north``, ``south``, ``east``, ``west``."""
    distance: Distance | None = None
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CameraFollow:
    """``CAMERA follows HERO and BRUTE from the side at 4 m.`` / ``CAMERA shows a close-up of BRUTE.``
    / ``CUT TO a close-up of BRUTE.`` (``shot``: ``close-up``, ``medium``, ``wide``, ``above``)."""

    targets: Subject
    options: tuple[CameraOption, ...] = ()
    shot: str | None = None
    shot_span: Span | None = None
    cut: bool = False
    """Written ``CUT TO``."""
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CameraWhole:
    options: tuple[CameraOption, ...] = ()
    cut: bool = False
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CameraOrbit:
    center: Point
    distance: Distance
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Action:
    """``BRUTE must not fall before 0:30.`` / ``HERO never kicks.`` / ``BRUTE falls.``"""

    subject: Subject
    modality: Literal["must", "must_not"]
    words: ActionWords
    qualifiers: tuple[Qualifier, ...]
    span: Span = field(kw_only=True)


Clause = Union[
    Fight, FightsLike, FightsWith, Chase, FollowPath, MoveToward, MoveAlong, KnockDown,
    IntelligenceChange, CameraFollow, CameraWhole, CameraOrbit, Action, Blow, StaysDown,
]


@dataclass(frozen=True)
class Beat:
    """One sentence of a scene (or of a crowd's block)."""

    prefix: Prefix | None
    clause: Clause
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class CrowdDef:
    """``CROWD NAME:`` and its lines: the pairs, the layout and beats for the crowd."""

    name: Name
    pairs: tuple[CrowdPairs, ...]
    layouts: tuple[Layout, ...]
    beats: tuple[Beat, ...]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class SceneBlock:
    """A scene heading and the beats under it."""

    heading: str
    beats: tuple[Beat, ...]
    span: Span = field(kw_only=True)


@dataclass(frozen=True)
class Story:
    """A whole ``.story`` file."""

    filename: str
    title_page: tuple[TitleEntry, ...]
    styles: tuple[StyleDef, ...]
    cast: tuple[CastMember, ...]
    props: tuple[PropDef, ...]
    table: tuple[TableRow, ...]
    crowds: tuple[CrowdDef, ...]
    scenes: tuple[SceneBlock, ...]


Node = Union[
    Number, Time, Distance, Angle, Speed, Point, Name, Word, Text, HexColour,
    TitleEntry, StyleSetting, StyleDef, CastMember, PropRoute, PropDef, ActionWords, TableRow,
    CrowdPairs, SpiralLayout, CircleLayout, GridLayout, CrowdSide, EachPair, Subject,
    CheckPointRef, AtTime, AtPlace, AtProp, FromTime, WhenReaches, Before, After, Between, AtCheckPoint,
    PathPoint, Fight, FightsLike, FightsWith, Chase, FollowPath, MoveToward, MoveAlong, KnockDown,
    IntelligenceChange, CameraOption, CameraFollow, CameraWhole, CameraOrbit, Action, Blow, StaysDown, Beat, CrowdDef,
    SceneBlock,
]
"""Every node type (the closed union)."""
