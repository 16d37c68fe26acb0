"""What every experiment shares: its result, the stories it plans, a seeded parallel map, path geometry.

An experiment plans one of the project's stories (``stories/*.story``,
compiled by the command layer and handed in as a ``StoryLoader``) many times,
varying one thing (the seed, a character's intelligence, the objective), and
reduces each planned ``Timeline`` to a few numbers.  Runs are
independent, so they go to forked worker processes (``runtime.planner.fanout``:
the motion libraries are loaded once, before the fork, and inherited); each
run plans with
``jobs=1`` and its result depends only on its own arguments, so any number of
workers gives the same numbers.  Timings are the one exception: they are
measured, not computed, and depend on the machine and its load.

Units: seconds, metres.  Floor points are the story's ``(x, y)``; a timeline's
root positions are world ``(x, height, -y)``.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np

from compiler.compiled import CompiledStory
from runtime.planner.fanout import fan_out, worker_count
from runtime.progress import LineProgress
from runtime.timeline import CharacterTrack, Timeline

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class Column:
    """One column of a result table."""

    key: str
    header: str
    fmt: str = "{}"
    """How a value prints (``"{:.2f}"``); None prints as a dash."""

    def show(self, value: Any) -> str:
        if value is None:
            return "-"
        if isinstance(value, float) and math.isnan(value):
            return "-"
        return self.fmt.format(value)


@dataclass
class Result:
    """What an experiment measured: a table of rows, a summary, and how it was made."""

    name: str
    title: str
    claim: str
    """The paper's claim, in a sentence."""
    setup: str
    """What was planned: story, sizes, seeds (one paragraph)."""
    columns: list[Column]
    rows: list[dict[str, Any]]
    summary: dict[str, Any] = field(default_factory=dict)
    """A few headline numbers (intelligence: the win rate)."""
    finding: str = ""
    """What the numbers say about the claim, worded from the numbers themselves."""
    config: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0
    """Wall-clock seconds the experiment took."""

    def payload(self) -> Any:
        """What ``--json`` prints: the summary (with the rows) when there is one, else the rows."""
        if self.summary:
            return {**self.summary, "rows": self.rows}
        return self.rows


# ---- stories -----------------------------------------------------------------

StoryLoader = Callable[[str], CompiledStory]
"""Gives the compiled story of ``stories/STEM.story`` for a stem.  The command layer provides it (it is
the runtime's only code that calls the compiler); the experiments never see story text."""


def with_intelligence(story: CompiledStory, name: str, depth: int) -> CompiledStory:
    """The story with every phase of character ``name`` thinking ``depth`` decisions ahead."""
    chars = tuple(
        dataclasses.replace(c, phases=tuple(dataclasses.replace(p, intelligence=depth) for p in c.phases))
        if c.name == name else c
        for c in story.characters
    )
    return dataclasses.replace(story, characters=chars)


def variant(story: CompiledStory, *, seed: int | None = None, length: float | None = None) -> CompiledStory:
    """The story with another seed and/or only its first ``length`` seconds."""
    changes: dict[str, Any] = {}
    if seed is not None:
        changes["seed"] = seed
    if length is not None:
        changes["length"] = min(story.length, length)
    return dataclasses.replace(story, **changes)


# ---- running -----------------------------------------------------------------

def parallel_map(fn: Callable[[T], R], items: Sequence[T], *, jobs: int | None = None,
                 progress: LineProgress | None = None, label: Callable[[T], str] = str) -> list[R]:
    """``[fn(x) for x in items]`` in forked worker processes (``fanout.fan_out``), results in order.

    ``fn`` and ``items`` reach the workers by fork, not pickling, so they may hold motion
    libraries; only results travel back.  ``jobs`` defaults to the number of cores; ``progress``
    hears of each item as it is done."""
    start = time.perf_counter()

    def report(k: int, _result: R) -> None:
        if progress:
            progress(f"{label(items[k])} done ({time.perf_counter() - start:.0f} s)")

    return fan_out(fn, items, workers=worker_count(jobs), on_done=report)


# ---- geometry ------------------------------------------------------------------

def floor_track(track: CharacterTrack) -> np.ndarray:
    """(frames, 2) floor positions of a character's root, story axes."""
    r = np.asarray(track.root_positions, np.float64)
    return np.stack([r[:, 0], -r[:, 2]], axis=1)


def polyline_distance(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Distance of each of ``points`` (n, 2) to the polyline through ``polyline`` (m, 2), m >= 1."""
    pts = np.asarray(points, np.float64)
    line = np.asarray(polyline, np.float64).reshape(-1, 2)
    if len(line) == 1:
        return np.hypot(*(pts - line[0]).T)
    a, b = line[:-1], line[1:]
    ab = b - a
    length2 = np.maximum((ab * ab).sum(axis=1), 1e-12)
    ap = pts[:, None, :] - a[None, :, :]
    s = np.clip((ap * ab[None]).sum(axis=2) / length2[None], 0.0, 1.0)
    nearest = a[None] + s[..., None] * ab[None]
    d = np.hypot(*(pts[:, None, :] - nearest).transpose(2, 0, 1))
    return d.min(axis=1)


def mean(values: Iterable[float | None]) -> float | None:
    """Mean of the values that are not None (None when there are none)."""
    xs = [float(v) for v in values if v is not None]
    return float(np.mean(xs)) if xs else None


def rounded(value: float | None, digits: int = 3) -> float | None:
    return None if value is None else round(float(value), digits)


def closest_between_groups(timeline: Timeline, groups: Sequence[Sequence[str]]) -> tuple[float, str, str, float]:
    """The closest two characters of different groups ever come (roots on the floor, while both are on stage):
    (metres, one, the other, seconds).  Groups are e.g. the planner's components (``scene.components``)."""
    best = (math.inf, "", "", 0.0)
    tracks = {t.name: t for t in timeline.characters}
    for i, gi in enumerate(groups):
        for gj in groups[i + 1:]:
            for a in gi:
                pa, va = floor_track(tracks[a]), tracks[a].visible
                for b in gj:
                    both = va & tracks[b].visible
                    if not both.any():
                        continue
                    d = np.hypot(*(pa - floor_track(tracks[b])).T)
                    d = np.where(both, d, np.inf)
                    k = int(np.argmin(d))
                    if d[k] < best[0]:
                        best = (float(d[k]), a, b, k / timeline.fps)
    return best
