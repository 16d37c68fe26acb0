"""The planned scene: what the planner writes and the renderer and exporters read.

A ``Timeline`` has, per character, the sequence of actions (chosen or forced),
the result at each check point, and per-frame arrays at the story's frame
rate: world joint positions, the body-part capsules (two end points and a
radius per part) and the local rotations that a BVH export needs; per prop its
per-frame placement; an event log; and metrics.  It is saved as
``timeline.json`` (everything but the arrays) beside ``timeline.npz`` (the
arrays, float32), and loads back equal.

Everything a consumer reads is a typed record: an ``Event`` has a ``kind``
from ``EventKind`` and the detail record of that kind (``DETAIL_TYPES``);
``Metrics`` holds ``CharacterMetrics`` per character and a
``RequirementOutcome`` per requirement and the scene's ``Solidity`` (bodies
through bodies and props, as drawn).  A misspelt field is an
``AttributeError`` (and a mypy error), never a silent "not recorded".  Each
check point's result is stored once, in ``CharacterTrack.path`` (its
``checkpoint`` event says when, and logs the error and lateness rounded).

Units: seconds, metres, degrees; world axes as ``runtime.motion.skeleton``
(+Y up, floor (x, y) = world (x, 0, -y)).
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Union

import numpy as np

from compiler.compiled import CameraDirective, Scene, from_data, to_data
from runtime.files import atomic_write_bytes, npz_bytes

FORMAT = "stagefight.timeline"
VERSION = 3
"""3: a requirement's outcome says why it was missed and what to try (``why``, ``hint``) and carries
the new kinds' fields (``event``, ``on``, ``down_until``); 2: typed metrics and event details;
check-point results only in the tracks (1 had them in ``metrics["path_error"]`` too)."""


@dataclass(frozen=True)
class ActionRecord:
    start: float
    end: float
    """Seconds; for a cut action, the moment it was interrupted."""
    action: str
    """The action's name in its library."""
    tags: tuple[str, ...]
    category: str
    forced: bool = False
    """A response forced by a hit or a collision, not a choice."""
    cut: bool = False
    """Interrupted before its end (by a hit or a collision)."""
    root: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Floor x, y (m) and heading (deg) of the character when the action started."""


# ---- events ------------------------------------------------------------------

EventKind = Literal["enter", "hit", "catch", "blocked", "prop_collision", "checkpoint",
                    "requirement_met", "requirement_missed", "style_change", "intelligence_change"]


@dataclass(frozen=True)
class NoDetail:
    """``enter``: who walked on and when is all there is."""


@dataclass(frozen=True)
class BlowDetail:
    """``hit`` (``who`` struck ``other``) or ``catch`` (a chaser caught its runaway: no damage)."""

    damage: float
    part: str
    """The body part struck."""
    speed: float
    """Speed of the striking tip, m/s."""
    action: str
    """The striker's action."""
    response: str
    """The response tag forced on the victim (``fall``, ``stagger``...); empty for none."""


@dataclass(frozen=True)
class BlockDetail:
    """``blocked``: ``other`` blocked a blow of ``who``."""

    part: str
    action: str
    """The striker's action."""


@dataclass(frozen=True)
class PropCollisionDetail:
    """``prop_collision``: the prop ``other`` struck ``who``."""

    speed: float
    """The prop's speed, m/s."""


@dataclass(frozen=True)
class CheckPointDetail:
    """``checkpoint``: ``who`` passed a check point of its path (the event's time is when it got within reach).

    The check point's result is ``CharacterTrack.path[index]``; the two figures here are the log's
    rounding of it at the moment it was passed (kept because they cannot be recovered exactly from the
    record's 6 decimals: 0.75285 there may have been 0.7528 here)."""

    index: int
    """0-based, in ``who``'s path."""
    error_m: float
    """Closest distance so far, metres, to 4 decimals."""
    late_s: float | None
    """Seconds after its planned time (negative: early), to 4 decimals; None when untimed."""


@dataclass(frozen=True)
class RequirementDetail:
    """``requirement_met`` / ``requirement_missed``: a requirement of ``who`` was decided (``other``: its ``by``)."""

    kind: Literal["must", "must_not"]
    tags: tuple[str, ...]
    line: int
    """The story line of the requirement."""


@dataclass(frozen=True)
class StyleDetail:
    """``style_change``: ``who`` takes this style from the event's time on."""

    style: str


@dataclass(frozen=True)
class IntelligenceDetail:
    """``intelligence_change``: ``who`` searches this deep from the event's time on."""

    intelligence: int


EventDetail = Union[NoDetail, BlowDetail, BlockDetail, PropCollisionDetail, CheckPointDetail, RequirementDetail,
                    StyleDetail, IntelligenceDetail]

DETAIL_TYPES: dict[str, type] = {
    "enter": NoDetail, "hit": BlowDetail, "catch": BlowDetail, "blocked": BlockDetail,
    "prop_collision": PropCollisionDetail, "checkpoint": CheckPointDetail, "requirement_met": RequirementDetail,
    "requirement_missed": RequirementDetail, "style_change": StyleDetail, "intelligence_change": IntelligenceDetail,
}
"""The detail record each event kind carries (every ``EventKind``, as a test checks)."""


@dataclass(frozen=True)
class Event:
    time: float
    kind: EventKind
    who: str
    other: str | None = None
    detail: EventDetail = NoDetail()
    """The record ``DETAIL_TYPES[kind]``."""

    def __post_init__(self) -> None:
        wanted = DETAIL_TYPES.get(self.kind)
        if wanted is None:
            raise ValueError(f"unknown event kind {self.kind!r}")
        if type(self.detail) is not wanted:
            raise TypeError(f"a {self.kind} event carries a {wanted.__name__}, not a {type(self.detail).__name__}")


def _event_from_data(data: dict[str, Any]) -> Event:
    kind = data["kind"]
    if kind not in DETAIL_TYPES:
        raise ValueError(f"unknown event kind {kind!r}")
    try:
        detail = from_data(DETAIL_TYPES[kind], data.get("detail", {}))
    except (TypeError, ValueError) as e:  # a field missing or unknown: from_data names it
        raise ValueError(f"a {kind} event at {data.get('time')} s: {e}") from e
    return Event(float(data["time"]), kind, data["who"], data.get("other"), detail)


# ---- tracks and metrics --------------------------------------------------------

@dataclass(frozen=True)
class CheckPointRecord:
    position: tuple[float, float]
    time: float | None
    """Planned time (None when the story gave none)."""
    reached: float | None
    """When the character got within reach (None: never)."""
    error: float
    """Closest distance in metres while it was the current check point (-1: it never was)."""

    @property
    def late(self) -> float | None:
        """Seconds after its planned time it was reached (negative: early); None when untimed or never reached."""
        return None if self.time is None or self.reached is None else self.reached - self.time


@dataclass(frozen=True)
class SkeletonData:
    """Enough of a skeleton to write BVH: names, parents, offsets, channel orders, End Sites."""

    names: tuple[str, ...]
    parents: tuple[int, ...]
    offsets: tuple[tuple[float, float, float], ...]
    rotation_orders: tuple[str, ...]
    end_sites: tuple[tuple[int, tuple[float, float, float]], ...] = ()


@dataclass(eq=False)
class CharacterTrack:
    name: str
    colour: tuple[float, float, float]
    library: str
    skeleton: SkeletonData
    part_names: tuple[str, ...]
    """Body parts, in the order of the capsule arrays (``head``, ``upper_torso``, ...)."""
    part_radii: tuple[float, ...]
    highlight_parts: tuple[str, ...] = ()
    """Parts drawn highlighted: gloves (``left_hand``, ``right_hand``), the ``sword``."""
    actions: tuple[ActionRecord, ...] = ()
    path: tuple[CheckPointRecord, ...] = ()
    team: str | None = None
    # per-frame arrays at the timeline's frame rate
    joints: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))
    """(frames, joints, 3) world joint positions."""
    capsules: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 2, 3), np.float32))
    """(frames, parts, 2, 3) world end points of each body part's capsule."""
    root_positions: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.float32))
    """(frames, 3) BVH root position."""
    rotations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))
    """(frames, joints, 4) local rotations (w, x, y, z) for BVH."""
    visible: np.ndarray = field(default_factory=lambda: np.zeros((0,), bool))
    """(frames,) on stage (entered)."""

    _ARRAYS = ("joints", "capsules", "root_positions", "rotations", "visible")


@dataclass(frozen=True)
class CharacterMetrics:
    """What one character did over the scene."""

    damage_dealt: float
    """Sum of the damage of its hits."""
    damage_taken: float
    hits_landed: int
    """Its hits and catches."""
    hits_taken: int
    """Hits and catches it took."""
    blocked: int
    """Blows at it that it blocked."""
    falls: int
    """Forced responses tagged ``fall``."""
    decisions: int
    """Actions it chose by search."""
    nodes: int
    """Game-tree nodes searched for those decisions."""
    actions_before_pruning: float
    """Mean actions per expanded node before pruning (0 when it never searched)."""
    actions_after_pruning: float
    penetration_frames: int
    """Frames in which any of its drawn parts and any part of any other visible character (opponent or not)
    interpenetrate deeper than 5 cm (``planner.constants.SOLID_DEEP_DEPTH``); the scene's totals are
    ``Metrics.solidity``."""


@dataclass(frozen=True)
class RequirementOutcome:
    """A requirement of the story (``must`` / ``must not``) and whether the scene kept it."""

    who: str
    kind: Literal["must", "must_not"]
    tags: tuple[str, ...]
    start: float | None
    """Window in seconds (None: from the beginning / to the end)."""
    end: float | None
    at: tuple[float, float] | None
    """Only near this floor point."""
    by: str | None
    """Caused by a blow of this character."""
    met: bool
    line: int
    """The story line it comes from."""
    event: Literal["hit", "catch"] | None = None
    """Kept by a ``hit`` / ``catch`` event of ``who`` (the striker), not by an action begun."""
    on: str | None = None
    """Whom the blow or catch must land on (None: anyone)."""
    down_until: float | None = None
    """``stays down until``: down (fallen, not getting up) at this time."""
    why: str = ""
    """For a requirement missed: why, in the animator's words (``never within reach: ...``)."""
    hint: str = ""
    """For a requirement missed: what to try."""


def requirement_what(r: RequirementOutcome) -> str:
    """What a requirement asks, without its modality and window: ``hit BRUTE with hook right``,
    ``fall (from a blow of HERO)``, ``stay down until 12s``, ``catch anyone``."""
    words = " ".join(t.replace("_", " ") for t in r.tags)
    if r.event == "catch":
        what = f"catch {r.on or 'anyone'}"
    elif r.event == "hit":
        what = f"hit {r.on or 'anyone'}" + (f" with {words}" if words else "")
    elif r.down_until is not None:
        what = f"stay down until {r.down_until:g}s"
    elif r.by is not None and r.tags == ("fall",):
        what = f"be knocked down by {r.by}"
    else:
        what = words + (f" (from a blow of {r.by})" if r.by is not None else "")
    return what


def describe_requirement(r: RequirementOutcome) -> str:
    """A requirement as the story said it, for summaries and reports: ``must hit BRUTE with hook
    right [2.75s..3.25s]``, ``must not fall [..30s]``, ``must stay down until 12s``."""
    what = requirement_what(r)
    window = ""
    if r.down_until is not None and r.start is None:
        pass  # "until T" says it
    elif r.start is not None or r.end is not None:
        lo = "" if r.start is None else f"{r.start:g}s"
        hi = "" if r.end is None else f"{r.end:g}s"
        window = f" [{lo}..{hi}]"
    at = "" if r.at is None else f" at ({r.at[0]:g}, {r.at[1]:g})"
    return ("must " if r.kind == "must" else "must not ") + what + window + at


def verdict_text(r: RequirementOutcome) -> str:
    """``met``, or ``MISSED: why; try: what to try`` (the why and the hint when the planner gave them)."""
    if r.met:
        return "met"
    text = "MISSED"
    if r.why:
        text += f": {r.why}"
    if r.hint:
        text += f"; try: {r.hint}"
    return text


@dataclass(frozen=True)
class Overlap:
    """Two characters' bodies at their deepest interpenetration: ``part_a`` of ``a`` in ``part_b`` of ``b``."""

    depth_m: float
    """Radii minus the distance of the two capsules' segments, metres (to 0.1 mm)."""
    frame: int
    time: float
    """Seconds (``frame / fps``)."""
    a: str
    part_a: str
    b: str
    part_b: str


@dataclass(frozen=True)
class PropOverlap:
    """A body part at its deepest inside a prop's box."""

    depth_m: float
    """The part's radius minus the signed distance of its segment to the box, metres (to 0.1 mm)."""
    frame: int
    time: float
    who: str
    part: str
    prop: str


@dataclass(frozen=True)
class Solidity:
    """What the drawn bodies do to each other and to props, counted on the timeline's own capsules and
    boxes (``runtime.planner.solidity``): every pair of visible characters, every part, nothing excused.
    A frame counts once however many bodies overlap in it; its depth is the deepest overlap."""

    frames: int
    """Frames in the scene."""
    frames_over_2cm: int
    """Frames where any parts of any two characters interpenetrate deeper than 2 cm."""
    frames_over_5cm: int
    """... deeper than 5 cm."""
    deepest: Overlap | None
    """The deepest interpenetration of the scene; None when no two bodies ever overlap."""
    prop_frames: int
    """Frames with any body part inside a prop's box (deeper than 0)."""
    prop_frames_over_5cm: int
    """... deeper than 5 cm."""
    deepest_in_prop: PropOverlap | None
    """None when no body is ever inside a prop."""

    @property
    def clean(self) -> bool:
        """No overlap over 2 cm and no body inside a prop."""
        return self.frames_over_2cm == 0 and self.frames_over_5cm == 0 and self.prop_frames == 0


@dataclass(frozen=True)
class Metrics:
    """The scene's measures; empty when the planner wrote none (a hand-made timeline)."""

    characters: dict[str, CharacterMetrics] = field(default_factory=dict)
    """By character name."""
    requirements: tuple[RequirementOutcome, ...] = ()
    """In the cast's order, each character's in the story's order."""
    solidity: Solidity | None = None
    """Bodies through bodies and props, as drawn; None when not measured (a hand-made timeline)."""


def _metrics_from_data(data: dict[str, Any]) -> Metrics:
    try:
        metrics: Metrics = from_data(Metrics, data)
    except (TypeError, ValueError) as e:  # a field missing or unknown: from_data names it
        raise ValueError(f"metrics: {e}") from e
    return metrics


@dataclass(eq=False)
class PropTrack:
    name: str
    size: tuple[float, float, float]
    colour: tuple[float, float, float]
    centres: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.float32))
    """(frames, 2) floor position of the box's centre."""
    headings: np.ndarray = field(default_factory=lambda: np.zeros((0,), np.float32))
    """(frames,) degrees."""

    _ARRAYS = ("centres", "headings")


@dataclass(eq=False)
class Timeline:
    title: str
    source: str
    seed: int
    fps: float
    frame_count: int
    length: float
    scenes: tuple[Scene, ...] = ()
    camera: tuple[CameraDirective, ...] = ()
    characters: list[CharacterTrack] = field(default_factory=list)
    props: list[PropTrack] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)
    metrics: Metrics = field(default_factory=Metrics)
    """Damage dealt/taken, hits, falls, penetration frames, actions per node; requirements met; solidity."""

    def character(self, name: str) -> CharacterTrack:
        for c in self.characters:
            if c.name == name:
                return c
        raise KeyError(name)

    def scene_at(self, t: float) -> Scene | None:
        current = None
        for s in self.scenes:
            if s.start <= t + 1e-9:
                current = s
        return current

    # ---- files --------------------------------------------------------

    def to_json(self, arrays_sha256: str | None = None) -> str:
        """The JSON half; ``arrays_sha256`` (``save`` gives it) ties it to its ``.npz`` half."""

        def plain(obj: Any) -> dict:
            return {
                k: to_data(v)
                for k, v in vars(obj).items()
                if k not in getattr(obj, "_ARRAYS", ()) and not k.startswith("_")
            }

        payload = {
            "format": FORMAT,
            "version": VERSION,
            "title": self.title,
            "source": self.source,
            "seed": self.seed,
            "fps": self.fps,
            "frame_count": self.frame_count,
            "length": self.length,
            "scenes": to_data(self.scenes),
            "camera": to_data(self.camera),
            "characters": [plain(c) for c in self.characters],
            "props": [plain(p) for p in self.props],
            "events": to_data(self.events),
            "metrics": to_data(self.metrics),
        }
        if arrays_sha256 is not None:
            payload["arrays_sha256"] = arrays_sha256
        return json.dumps(payload, sort_keys=True, indent=1, ensure_ascii=False) + "\n"

    def arrays(self) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {}
        for i, c in enumerate(self.characters):
            for k in CharacterTrack._ARRAYS:
                a = getattr(c, k)
                out[f"character{i}/{k}"] = a if a.dtype == bool else a.astype(np.float32)
        for i, p in enumerate(self.props):
            for k in PropTrack._ARRAYS:
                out[f"prop{i}/{k}"] = getattr(p, k).astype(np.float32)
        return out

    def save(self, directory: str | os.PathLike[str], stem: str = "timeline") -> tuple[Path, Path]:
        """Write ``stem.json`` and ``stem.npz`` atomically; returns both paths."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        json_path = directory / f"{stem}.json"
        npz_path = directory / f"{stem}.npz"
        arrays = npz_bytes(self.arrays())
        atomic_write_bytes(npz_path, arrays)
        atomic_write_bytes(json_path, self.to_json(hashlib.sha256(arrays).hexdigest()).encode("utf-8"))
        return json_path, npz_path

    @classmethod
    def load(cls, json_path: str | os.PathLike[str]) -> "Timeline":
        json_path = Path(json_path)
        data = json.loads(json_path.read_text(encoding="utf-8"))
        if data.get("format") != FORMAT:
            raise ValueError(f"{json_path}: not a stagefight timeline")
        if data.get("version") != VERSION:
            raise ValueError(f"{json_path}: a timeline of format version {data.get('version')}; this stagefight "
                             f"reads version {VERSION} only: plan the story again (stagefight plan)")
        npz_path = json_path.with_suffix(".npz")
        digest = data.get("arrays_sha256")
        if digest is not None and hashlib.sha256(npz_path.read_bytes()).hexdigest() != digest:
            raise ValueError(f"{npz_path} does not belong to {json_path.name} (another plan's arrays, or changed "
                             "since): plan the story again (stagefight plan)")
        with np.load(npz_path) as z:
            arrays = {k: z[k] for k in z.files}
        chars = []
        for i, c in enumerate(data["characters"]):
            track = CharacterTrack(
                name=c["name"],
                colour=tuple(c["colour"]),
                library=c["library"],
                skeleton=from_data(SkeletonData, c["skeleton"]),
                part_names=tuple(c["part_names"]),
                part_radii=tuple(float(r) for r in c["part_radii"]),
                highlight_parts=tuple(c.get("highlight_parts", ())),
                actions=from_data(tuple[ActionRecord, ...], c.get("actions", [])),
                path=from_data(tuple[CheckPointRecord, ...], c.get("path", [])),
                team=c.get("team"),
            )
            for k in CharacterTrack._ARRAYS:
                setattr(track, k, arrays[f"character{i}/{k}"])
            chars.append(track)
        props = []
        for i, p in enumerate(data["props"]):
            track_p = PropTrack(name=p["name"], size=tuple(p["size"]), colour=tuple(p["colour"]))
            for k in PropTrack._ARRAYS:
                setattr(track_p, k, arrays[f"prop{i}/{k}"])
            props.append(track_p)
        return cls(
            title=data["title"],
            source=data["source"],
            seed=data["seed"],
            fps=data["fps"],
            frame_count=data["frame_count"],
            length=data["length"],
            scenes=from_data(tuple[Scene, ...], data["scenes"]),
            camera=from_data(tuple[CameraDirective, ...], data["camera"]),
            characters=chars,
            props=props,
            events=[_event_from_data(e) for e in data["events"]],
            metrics=_metrics_from_data(data["metrics"]),
        )
