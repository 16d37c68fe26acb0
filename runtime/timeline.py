"""The planned scene: what the planner writes and the renderer and exporters read.

A ``Timeline`` has, per character, the sequence of actions (chosen or forced)
and per-frame arrays at the story's frame rate: world joint positions, the
body-part capsules (two end points and a radius per part) and the local
rotations that a BVH export needs; per prop its per-frame placement; an event
log; and metrics.  It is saved as ``timeline.json`` (everything but the
arrays) beside ``timeline.npz`` (the arrays, float32), and loads back equal.

Units: seconds, metres, degrees; world axes as ``runtime.motion.skeleton``
(+Y up, floor (x, y) = world (x, 0, -y)).
"""

from __future__ import annotations

import io
import json
import os
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from compiler.compiled import CameraDirective, Scene, from_data, to_data

FORMAT = "stagefight.timeline"
VERSION = 1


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


@dataclass(frozen=True)
class Event:
    time: float
    kind: str
    """``hit``, ``blocked``, ``catch``, ``checkpoint``, ``requirement_met``, ``requirement_missed``,
    ``prop_collision``, ``style_change``, ``intelligence_change``, ``enter``."""
    who: str
    other: str | None = None
    detail: dict[str, Any] = field(default_factory=dict)
    """Small JSON-ready facts: damage, body part, check point index, error in metres..."""


@dataclass(frozen=True)
class CheckPointRecord:
    position: tuple[float, float]
    time: float | None
    """Planned time (None when the story gave none)."""
    reached: float | None
    """When the character got within reach (None: never)."""
    error: float
    """Closest distance in metres while it was the current check point."""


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
    metrics: dict[str, Any] = field(default_factory=dict)
    """Damage dealt/taken, path errors, penetration frames, actions per node, planning time..."""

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

    def to_json(self) -> str:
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
        atomic_write_bytes(npz_path, npz_bytes(self.arrays()))
        atomic_write_bytes(json_path, self.to_json().encode("utf-8"))
        return json_path, npz_path

    @classmethod
    def load(cls, json_path: str | os.PathLike[str]) -> "Timeline":
        json_path = Path(json_path)
        data = json.loads(json_path.read_text(encoding="utf-8"))
        if data.get("format") != FORMAT:
            raise ValueError(f"{json_path}: not a stagefight timeline")
        if data.get("version") != VERSION:
            raise ValueError(f"{json_path}: timeline version {data.get('version')} is not supported")
        npz_path = json_path.with_suffix(".npz")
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
            events=list(from_data(tuple[Event, ...], data["events"])),
            metrics=data["metrics"],
        )


def npz_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """A deterministic .npz (fixed member order and timestamps): same arrays, same bytes."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(arrays):
            member = io.BytesIO()
            np.save(member, np.ascontiguousarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            zf.writestr(info, member.getvalue())
    return buf.getvalue()


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write to a temporary file beside ``path``, then rename: never a half-written file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; a written file gets the usual mode
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))
