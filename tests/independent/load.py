"""Reading what ``stagefight plan``/``render`` wrote, with json and numpy only.

``timeline.json`` (everything but the arrays), ``timeline.npz`` (per character
``characterI/{joints,capsules,root_positions,rotations,visible}``, per prop
``propI/{centres,headings}``), ``story.json`` (the compiled story: the
directions) and ``NAME.bvh`` per character.  Nothing here imports the
project, so a change of the planner's or renderer's code cannot change how
the files are read.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np


@dataclass
class Character:
    name: str
    index: int
    part_names: list[str]
    radii: np.ndarray            # (P,)
    capsules: np.ndarray         # (F, P, 2, 3) world
    joints: np.ndarray           # (F, J, 3) world
    root_positions: np.ndarray   # (F, 3) world
    rotations: np.ndarray        # (F, J, 4) local (w, x, y, z)
    visible: np.ndarray          # (F,) bool
    skeleton: dict[str, Any]
    actions: list[dict[str, Any]]
    path: list[dict[str, Any]]
    team: str | None
    library: str

    def floor_root(self) -> np.ndarray:
        """(F, 2) floor (x, y) of the BVH root: world (x, h, -y)."""
        return np.stack([self.root_positions[:, 0], -self.root_positions[:, 2]], axis=-1)


@dataclass
class Prop:
    name: str
    size: tuple[float, float, float]
    centres: np.ndarray          # (F, 2) floor
    headings: np.ndarray         # (F,) degrees
    moving: bool


@dataclass
class Scene:
    directory: Path
    title: str
    source: str
    fps: float
    frame_count: int
    length: float
    characters: list[Character]
    props: list[Prop]
    events: list[dict[str, Any]]
    metrics: dict[str, Any]
    story: dict[str, Any] | None
    timings: dict[str, Any] = field(default_factory=dict)

    def char(self, name: str) -> Character:
        for c in self.characters:
            if c.name == name:
                return c
        raise KeyError(name)

    def story_char(self, name: str) -> dict[str, Any] | None:
        if not self.story:
            return None
        for c in self.story.get("characters", []):
            if c["name"] == name:
                return c
        return None


def safe_name(name: str) -> str:
    """The file name the exporter gives a character's BVH (letters, digits, - and _; the rest _)."""
    return re.sub(r"[^A-Za-z0-9_-]+", "_", name).strip("_") or "character"


def load_scene(directory: str | Path) -> Scene:
    d = Path(directory)
    data = json.loads((d / "timeline.json").read_text(encoding="utf-8"))
    if data.get("format") != "stagefight.timeline":
        raise ValueError(f"{d / 'timeline.json'}: not a stagefight timeline")
    with np.load(d / "timeline.npz") as z:
        arr = {k: z[k] for k in z.files}
    chars = []
    for i, c in enumerate(data["characters"]):
        chars.append(Character(
            name=c["name"], index=i, part_names=list(c["part_names"]),
            radii=np.asarray(c["part_radii"], float),
            capsules=arr[f"character{i}/capsules"].astype(np.float64),
            joints=arr[f"character{i}/joints"].astype(np.float64),
            root_positions=arr[f"character{i}/root_positions"].astype(np.float64),
            rotations=arr[f"character{i}/rotations"].astype(np.float64),
            visible=arr[f"character{i}/visible"].astype(bool),
            skeleton=c["skeleton"], actions=list(c.get("actions", [])), path=list(c.get("path", [])),
            team=c.get("team"), library=c.get("library", ""),
        ))
    story = None
    if (d / "story.json").exists():
        story = json.loads((d / "story.json").read_text(encoding="utf-8"))
    moving = {}
    if story:
        for p in story.get("props", []):
            moving[p["name"]] = p.get("end") is not None and float(p.get("speed") or 0) > 0
    props = []
    for i, p in enumerate(data.get("props", [])):
        props.append(Prop(name=p["name"], size=tuple(float(v) for v in p["size"]),
                          centres=arr[f"prop{i}/centres"].astype(np.float64),
                          headings=arr[f"prop{i}/headings"].astype(np.float64),
                          moving=moving.get(p["name"], bool(np.ptp(arr[f"prop{i}/centres"], axis=0).max() > 1e-6))))
    timings = {}
    if (d / "timings.json").exists():
        try:
            timings = json.loads((d / "timings.json").read_text(encoding="utf-8"))
        except ValueError:
            timings = {}
    return Scene(directory=d, title=data.get("title", ""), source=data.get("source", ""), fps=float(data["fps"]),
                 frame_count=int(data["frame_count"]), length=float(data["length"]), characters=chars, props=props,
                 events=list(data.get("events", [])), metrics=data.get("metrics", {}), story=story, timings=timings)
