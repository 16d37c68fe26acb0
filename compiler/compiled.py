"""The compiled story: the one contract between the compiler and the runtime.

A ``CompiledStory`` holds everything the planner and renderer need, already
resolved: per character and per time span the paper's competitive and
cooperative terms (NOTES.md, Equations 4-11), the ordered check points, the
action requirements, opponents, props, crowds expanded into characters,
camera directives, seed, length and frame rate.  It never refers back to the
AST; the runtime reads nothing else.

Units: seconds, metres, degrees, metres per second.  Floor points are
``(x, y)`` in metres as the story writes them.  Angles are counter-clockwise
from +x on the floor.

The JSON form is versioned (``FORMAT``/``VERSION``), has sorted keys, and
rounds every float to 6 decimals; every constructor input is rounded the same
way by the compiler (``q``), so ``CompiledStory.from_json(s.to_json()) == s``.
Loading is strict: a key that is not a field, a value outside its ``Literal``
or of the wrong kind is a ``CompiledDataError`` naming where it is.
"""

from __future__ import annotations

import dataclasses
import json
import types
import typing
from dataclasses import dataclass
from typing import Any, Literal, Union

FORMAT = "stagefight.compiled-story"
VERSION = 1
FLOAT_DECIMALS = 6

Point = tuple[float, float]


def q(x: float) -> float:
    """A float as the compiled story stores it (rounded to 6 decimals, no -0.0)."""
    v = round(float(x), FLOAT_DECIMALS)
    return 0.0 if v == 0 else v


def qp(p: tuple[float, float]) -> Point:
    return (q(p[0]), q(p[1]))


# --------------------------------------------------------------------------
# Objective terms


@dataclass(frozen=True)
class CompetitiveTerms:
    """F_comp = f_mov + f_score + f_comb (NOTES.md, Eq. 4-8) and the recent-action penalty."""

    w_q: float
    """Weight of the facing term (q - q_d)^2."""
    q_d: float
    """Preferred angle off the opponent, degrees (the paper always uses 0)."""
    w_r: float
    """Weight of the distance term (r - r_d)^2."""
    r_d: float
    """Preferred distance to the opponent, metres."""
    w_b_short: float
    """Weight of damage dealt with short-range attacks (hooks, uppercuts, body shots)."""
    w_b_long: float
    """Weight of damage dealt with long-range attacks (jabs, straights, kicks, thrusts)."""
    w_d: float
    """Weight of damage received."""
    w_s: float
    """Weight of the action combination table, w_s * S."""
    w_catch: float
    """Reward for catching the runaway (chasers)."""
    w_caught: float
    """Penalty for being caught (runaways)."""
    w_repeat: float
    """Penalty per recent use of the same action (keeps pairs out of dull equilibria)."""

    def __repr__(self) -> str:
        return (
            f"Comp(w_q={self.w_q:g}, q_d={self.q_d:g}, w_r={self.w_r:g}, r_d={self.r_d:g}, "
            f"w_b={self.w_b_short:g}/{self.w_b_long:g}, w_d={self.w_d:g}, w_s={self.w_s:g}, "
            f"catch={self.w_catch:g}, caught={self.w_caught:g}, repeat={self.w_repeat:g})"
        )


@dataclass(frozen=True)
class CooperativeTerms:
    """F_coop = f_mov2 + f_req (NOTES.md, Eq. 9-11)."""

    w_q: float
    """Weight of the global heading term (g - g_d)^2; 0 when following paths."""
    w_p: float
    """Weight of the position term |p - p_d|^2 toward the current check point."""
    w_a: float
    """Weight of the action requirement term (+w_a for A+, -w_a for A-)."""

    def __repr__(self) -> str:
        return f"Coop(w_q={self.w_q:g}, w_p={self.w_p:g}, w_a={self.w_a:g})"


_OMIT_DEFAULT = {"omit_default": True}
"""Field metadata: ``to_data`` leaves the field out while it holds its default, so stories that do
not use it compile to the same text as before it existed (``from_data`` fills the default back)."""


@dataclass(frozen=True)
class Phase:
    """From ``start`` on (until the next phase), how a character fights and thinks."""

    start: float
    """Seconds from the start of the story."""
    style: str
    """The style's name, for reports (``brawler``)."""
    competitive: CompetitiveTerms
    cooperative: CooperativeTerms
    intelligence: int
    """Game-tree depth, 1..6."""
    motions: tuple[str, ...] = dataclasses.field(default=(), metadata=_OMIT_DEFAULT)
    """The libraries of the character's (mixed) library it chooses its actions from (``From 0:08, RUNNER
    fights with the boxing motions.``); empty: every one of them."""


# --------------------------------------------------------------------------
# Directions for the cooperative function


@dataclass(frozen=True)
class CheckPoint:
    """A point on the floor a character must pass, in order (NOTES.md, check points)."""

    position: Point
    time: float | None
    """Not before this time: on arrival the character waits until it has passed."""
    actions: tuple[tuple[str, ...], ...] = ()
    """Required actions on arrival, each an all-of set of tags (A+ while there)."""


@dataclass(frozen=True)
class Requirement:
    """An action requirement: A+ (``must``) or A- (``must_not``) with its window."""

    kind: Literal["must", "must_not"]
    tags: tuple[str, ...]
    """All of these tags name the action (``("fall",)``, ``("jab", "right")``)."""
    start: float | None = None
    """Window start in seconds (None: from the beginning)."""
    end: float | None = None
    """Window end in seconds (None: to the end)."""
    at: Point | None = None
    """Only near this floor point (within ``radius``)."""
    radius: float | None = None
    by: str | None = None
    """The action must be caused by a blow of this character (``knocks down``)."""
    after_reaching: tuple[str, int] | None = None
    """Active once this character reaches this check point (0-based index)."""
    line: int = 0
    """The story line the requirement comes from, for reports."""
    event: Literal["hit", "catch"] | None = dataclasses.field(default=None, metadata=_OMIT_DEFAULT)
    """Kept by the timeline's ``hit`` / ``catch`` event of this character (the striker), with a blow
    whose action has ``tags`` (none: any blow), not by an action begun (``HERO hits BRUTE``,
    ``GUARD catches THIEF``)."""
    on: str | None = dataclasses.field(default=None, metadata=_OMIT_DEFAULT)
    """The character an ``event`` requirement's blow or catch must land on (None: anyone)."""
    down_until: float | None = dataclasses.field(default=None, metadata=_OMIT_DEFAULT)
    """``stays down until T``: a fall (``tags``) begun in the window, and no ``get_up`` begun after it
    before this time (the character is still down at T)."""


@dataclass(frozen=True)
class Opponent:
    """Someone a character competes against from ``start`` on."""

    name: str
    role: Literal["fights", "chases", "flees"]
    """What this character does to that one: fights it, chases it, or flees from it."""
    start: float


# --------------------------------------------------------------------------
# Characters, props, camera, scenes


@dataclass(frozen=True)
class Character:
    name: str
    library: str
    """Motion library name (``boxing``, ``sword``, ``running`` or an imported one)."""
    colour: tuple[float, float, float]
    """Linear RGB in 0..1."""
    colour_name: str
    team: str | None
    start: Point
    facing: float | None
    """Initial heading in degrees, or None when ``facing_target`` decides it."""
    facing_target: str | None
    enters: float
    """Seconds; the character is off stage before."""
    phases: tuple[Phase, ...]
    """Ascending ``start``; the first starts at 0."""
    opponents: tuple[Opponent, ...] = ()
    allies: tuple[str, ...] = ()
    """Characters whose objectives are summed with this one's (chasing together, teams)."""
    path: tuple[CheckPoint, ...] = ()
    requirements: tuple[Requirement, ...] = ()
    crowd: str | None = None
    """The crowd this character was made by, if any."""
    side: str | None = None
    """``red``/``blue`` within a crowd."""

    def phase_at(self, t: float) -> Phase:
        current = self.phases[0]
        for p in self.phases:
            if p.start <= t + 1e-9:
                current = p
        return current


@dataclass(frozen=True)
class Prop:
    """A box on the floor, standing or moving along a straight path."""

    name: str
    size: tuple[float, float, float]
    """Length (along its heading), width, height in metres."""
    start: Point
    end: Point | None
    """None for a standing prop."""
    speed: float
    """Metres per second (0 when standing)."""
    start_time: float
    """When it starts moving (moving props) or appears (standing props: 0)."""
    heading: float
    """Degrees; the direction of travel for moving props."""
    colour: tuple[float, float, float] = (0.55, 0.55, 0.6)

    def position_at(self, t: float) -> Point:
        """Where the prop's centre is at ``t``; a moving prop waits at its start, then parks at its end."""
        if self.end is None or self.speed <= 0 or t <= self.start_time:
            return self.start
        dx, dy = self.end[0] - self.start[0], self.end[1] - self.start[1]
        length = (dx * dx + dy * dy) ** 0.5
        s = min(1.0, (t - self.start_time) * self.speed / length) if length > 0 else 1.0
        return (self.start[0] + s * dx, self.start[1] + s * dy)



CameraShotSize = Literal["close-up", "medium", "wide"]
CameraViewpoint = Literal["side", "front", "behind", "north", "south", "east", "west"]
CameraElevation = Literal["above", "below", "eye level"]


@dataclass(frozen=True)
class CameraDirective:
    start: float
    mode: Literal["follow", "whole", "orbit"]
    targets: tuple[str, ...] = ()
    """Characters to keep framed (``follow``)."""
    center: Point | None = None
    """Orbit centre."""
    distance: float | None = None
    """Orbit radius in metres; for ``follow`` and ``whole``, the camera's distance (``at 4 m``)."""
    shot: CameraShotSize | None = dataclasses.field(default=None, metadata=_OMIT_DEFAULT)
    """``follow``: how much of the targets fills the frame (None: their whole bodies, as ``wide``)."""
    viewpoint: CameraViewpoint | None = dataclasses.field(default=None, metadata=_OMIT_DEFAULT)
    """Where the camera stands: ``side`` (side-on to the line between the first two targets, or the
    single target's profile), ``front``/``behind`` (the first target's), or a compass side."""
    elevation: CameraElevation | None = dataclasses.field(default=None, metadata=_OMIT_DEFAULT)
    """``above`` (looking down), ``below`` (a low angle), ``eye level``; None: the mode's usual angle."""
    height: float | None = dataclasses.field(default=None, metadata=_OMIT_DEFAULT)
    """The camera's height above the floor in metres (``at a height of 3 m``)."""


@dataclass(frozen=True)
class Scene:
    heading: str
    """``EXT. STREET - NIGHT``."""
    start: float
    """Seconds; the scene runs until the next one starts."""


@dataclass(frozen=True)
class CombinationRecord:
    """A row of the action combination table, as the story overrides or adds it."""

    action: tuple[str, ...]
    """Tags of the character's action (``("duck",)``)."""
    against: tuple[str, ...]
    """Tags of the opponent's action (``("jab", "right")``)."""
    value: float
    """Suitability S."""


@dataclass(frozen=True)
class CompiledStory:
    title: str
    author: str | None
    source: str
    """The story's file name (no directories), for reports."""
    seed: int
    length: float
    frame_rate: float
    default_library: str
    characters: tuple[Character, ...]
    props: tuple[Prop, ...] = ()
    scenes: tuple[Scene, ...] = ()
    camera: tuple[CameraDirective, ...] = ()
    table: tuple[CombinationRecord, ...] = ()
    version: int = VERSION

    def character(self, name: str) -> Character:
        for c in self.characters:
            if c.name == name:
                return c
        raise KeyError(name)

    # ---- JSON ---------------------------------------------------------

    def to_json(self) -> str:
        payload = {"format": FORMAT, **to_data(self)}
        return json.dumps(payload, sort_keys=True, indent=2, ensure_ascii=False) + "\n"

    @classmethod
    def from_json(cls, text: str) -> "CompiledStory":
        data = json.loads(text)
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise ValueError("not a compiled stagefight story")
        if data.get("version") != VERSION:
            raise ValueError(
                f"compiled story version {data.get('version')} is not supported (expected {VERSION});"
                " compile the story again"
            )
        data = dict(data)
        data.pop("format")
        return from_data(cls, data)


# --------------------------------------------------------------------------
# A small typed codec for the frozen dataclasses above


def to_data(value: Any, tp: Any = None) -> Any:
    """Plain JSON-ready data (dicts, lists, rounded floats) from frozen dataclasses.

    Fields annotated ``float`` are written as floats even when given an int,
    so equal objects always give equal text.
    """
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        hints = _hints(type(value))
        return {f.name: to_data(getattr(value, f.name), hints.get(f.name)) for f in dataclasses.fields(value)
                if not (f.metadata.get("omit_default") and getattr(value, f.name) == f.default)}
    if isinstance(value, (tuple, list)):
        args = typing.get_args(tp) if tp is not None else ()
        if len(args) == 2 and args[1] is Ellipsis:
            return [to_data(v, args[0]) for v in value]
        if args and len(args) == len(value):
            return [to_data(v, a) for v, a in zip(value, args)]
        return [to_data(v) for v in value]
    if isinstance(value, dict):
        return {str(k): to_data(v) for k, v in value.items()}
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int) and not _wants_float(tp):
        return value
    if isinstance(value, (int, float)):
        return q(value)
    if hasattr(value, "item"):  # numpy scalars
        return to_data(value.item(), tp)
    raise TypeError(f"cannot encode {type(value).__name__}")


def _wants_float(tp: Any) -> bool:
    if tp is float:
        return True
    if typing.get_origin(tp) in (Union, types.UnionType):
        return float in typing.get_args(tp)
    return False


def _hints(tp: type) -> dict[str, Any]:
    hints = _HINTS.get(tp)
    if hints is None:
        hints = _HINTS[tp] = typing.get_type_hints(tp)
    return hints


_HINTS: dict[type, dict[str, Any]] = {}


class CompiledDataError(ValueError):
    """Data that is not what ``to_data`` writes for the declared type: an unknown or missing key, a
    value outside a ``Literal``, a value of the wrong kind.  The message says where, as a path
    from the top (``CompiledStory.characters[0].opponents[0].role``), and what was expected."""


def from_data(tp: Any, data: Any) -> Any:
    """The value of type ``tp`` that ``to_data`` made ``data`` from; anything else is a
    ``CompiledDataError`` (a key that is not a field, a value outside a ``Literal``, a string where
    a number belongs), never a silently different object."""
    return _decode(tp, data, getattr(tp, "__name__", None) or "data")


def _decode(tp: Any, data: Any, where: str) -> Any:
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        return _decode_dataclass(tp, data, where)
    if origin in (Union, types.UnionType):
        args = typing.get_args(tp)
        if data is None and type(None) in args:
            return None
        problems = []
        for inner in (a for a in args if a is not type(None)):
            try:
                return _decode(inner, data, where)
            except CompiledDataError as e:
                problems.append(str(e))
        raise CompiledDataError(problems[0] if len(problems) == 1 else
                                f"{where}: {data!r} is none of {_type_name(tp)}")
    if origin is tuple:
        args = typing.get_args(tp)
        items = _sequence(data, where)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_decode(args[0], v, f"{where}[{i}]") for i, v in enumerate(items))
        if len(items) != len(args):
            raise CompiledDataError(f"{where}: expected {len(args)} values, found {len(items)}")
        return tuple(_decode(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, items)))
    if origin is Literal:
        allowed = typing.get_args(tp)
        if not any(type(data) is type(a) and data == a for a in allowed):
            raise CompiledDataError(f"{where}: {data!r} is not one of " + ", ".join(repr(a) for a in allowed))
        return data
    if origin is dict or tp is dict:
        if not isinstance(data, dict):
            raise CompiledDataError(f"{where}: expected an object, found {_kind(data)}")
        vt = typing.get_args(tp)[1] if typing.get_args(tp) else Any
        return {k: _decode(vt, v, f"{where}[{k!r}]") for k, v in data.items()}
    if tp is Any:
        return data
    if tp is float:
        if isinstance(data, bool) or not isinstance(data, (int, float)):
            raise CompiledDataError(f"{where}: expected a number, found {_kind(data)}")
        return float(data)
    if tp is int:
        if isinstance(data, bool) or not isinstance(data, int):
            raise CompiledDataError(f"{where}: expected a whole number, found {_kind(data)}")
        return data
    if tp in (str, bool):
        if not isinstance(data, tp):
            raise CompiledDataError(f"{where}: expected {_type_name(tp)}, found {_kind(data)}")
        return data
    raise TypeError(f"cannot decode {_type_name(tp)}")  # a type the codec was never meant for: our bug


def _decode_dataclass(tp: Any, data: Any, where: str) -> Any:
    if not isinstance(data, dict):
        raise CompiledDataError(f"{where}: expected an object ({tp.__name__}), found {_kind(data)}")
    hints = _hints(tp)
    fields = {f.name: f for f in dataclasses.fields(tp)}
    unknown = sorted(k for k in data if k not in fields)
    if unknown:
        raise CompiledDataError(f"{where}: unknown key {unknown[0]!r} in {tp.__name__} "
                                f"(its keys are {', '.join(fields)})")
    missing = [name for name, f in fields.items() if name not in data
               and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING]
    if missing:
        raise CompiledDataError(f"{where}: {tp.__name__} has no {missing[0]!r}")
    return tp(**{name: _decode(hints[name], value, f"{where}.{name}") for name, value in data.items()})


def _sequence(data: Any, where: str) -> list[Any] | tuple[Any, ...]:
    if not isinstance(data, (list, tuple)):
        raise CompiledDataError(f"{where}: expected a list, found {_kind(data)}")
    return data


def _kind(data: Any) -> str:
    """How a JSON value is named in an error: ``the string 'x'``, ``a list``, ``null``."""
    if data is None:
        return "null"
    if isinstance(data, bool):
        return f"{str(data).lower()}"
    if isinstance(data, (int, float)):
        return f"the number {data!r}"
    if isinstance(data, str):
        return f"the string {data!r}"
    if isinstance(data, (list, tuple)):
        return "a list"
    if isinstance(data, dict):
        return "an object"
    return type(data).__name__


def _type_name(tp: Any) -> str:
    names = {str: "a string", bool: "true or false", int: "a whole number", float: "a number"}
    return names.get(tp) or getattr(tp, "__name__", None) or str(tp)


__all__ = [
    "FORMAT",
    "VERSION",
    "CompiledStory",
    "Character",
    "Phase",
    "CompetitiveTerms",
    "CooperativeTerms",
    "CheckPoint",
    "Requirement",
    "Opponent",
    "Prop",
    "CameraDirective",
    "Scene",
    "CombinationRecord",
    "q",
    "qp",
    "to_data",
    "from_data",
    "CompiledDataError",
]
