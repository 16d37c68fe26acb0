"""Experiment ``path``: the paper's central claim, separate cooperative scores against the folded baseline.

The paper (Section III): under a single min-max objective ([1], cooperative
terms folded in), "the characters consider the benefits of their opponents to
be their own penalties, and thus prevent each other from following the path.
As a result, the deeper the tree is expanded, the smarter they are at
blocking one another, and the worse they are at following the path"; with
the cooperative score summed separately (Eq. 1-3) both follow it.  We plan
``stories/path-following.story`` (two boxers, one path of five timed check
points) with both characters at depth 1..4, once with the paper's scheme and
once with ``folded=True``, for seeds 0..N-1.

Measures, per run, over both fighters:

- **distance to the path**: at every frame, the distance from the character's
  root to the polyline from its start through its check points; the mean and
  the maximum over frames;
- **distance to the schedule**: at every frame, the distance from the root to
  where the timed path says the character should be by then (moving along the
  polyline at constant speed between the start at 0:00 and each timed check
  point at its time, waiting at the last); standing still at the start is
  near the path but far from the schedule;
- **lateness**: for every timed check point due within the planned seconds,
  how late it was reached (0 when on time or early); one never reached counts
  as late by the time left when the run ended (a lower bound), and the share
  reached is reported beside it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from compiler.compiled import CheckPoint, CompiledStory
from runtime.motion.libraries import load_libraries
from runtime.progress import LineProgress
from runtime.timeline import Timeline

from .common import (
    Column,
    Result,
    StoryLoader,
    floor_track,
    mean,
    parallel_map,
    polyline_distance,
    rounded,
    variant,
)

STORY = "path-following"
MODES = ("separate", "folded")


@dataclass(frozen=True)
class Config:
    seeds: int = 4
    length: float | None = 16.0
    """Seconds planned (None: the whole story)."""
    depths: tuple[int, ...] = (1, 2, 3, 4)
    story: str = STORY

    @classmethod
    def full(cls) -> Config:
        return cls()

    @classmethod
    def quick(cls) -> Config:
        return cls(seeds=2, length=9.0)


COLUMNS = [
    Column("depth", "depth"),
    Column("separate_mean_m", "separate: mean (m)", "{:.2f}"),
    Column("folded_mean_m", "folded: mean (m)", "{:.2f}"),
    Column("separate_max_m", "separate: max (m)", "{:.2f}"),
    Column("folded_max_m", "folded: max (m)", "{:.2f}"),
    Column("separate_schedule_m", "separate: off schedule (m)", "{:.2f}"),
    Column("folded_schedule_m", "folded: off schedule (m)", "{:.2f}"),
    Column("separate_late_s", "separate: late (s)", "{:.2f}"),
    Column("folded_late_s", "folded: late (s)", "{:.2f}"),
    Column("separate_reached", "separate: reached", "{:.2f}"),
    Column("folded_reached", "folded: reached", "{:.2f}"),
]


def scheduled_positions(start: tuple[float, float], path: Sequence[CheckPoint], times: np.ndarray) -> np.ndarray | None:
    """Where the timed path puts a character at ``times``: along the polyline at constant speed from the start
    (at 0:00) to each timed check point (at its time; untimed ones in between are passed on the way), then
    waiting at the last timed one.  None when no check point has a time."""
    line = np.array([start] + [cp.position for cp in path], float)
    arc = np.r_[0.0, np.cumsum(np.hypot(*np.diff(line, axis=0).T))]
    knots = [(0.0, 0.0)] + [(float(cp.time), float(arc[k + 1])) for k, cp in enumerate(path) if cp.time is not None]
    if len(knots) == 1:
        return None
    kt, ks = np.array(knots).T
    s = np.interp(times, kt, ks)
    x = np.interp(s, arc, line[:, 0])
    y = np.interp(s, arc, line[:, 1])
    return np.stack([x, y], axis=1)


def path_measures(story: CompiledStory, timeline: Timeline) -> dict[str, float | None]:
    """Distances to the path and to its schedule, and check point lateness, over every character with a path."""
    dists, offs, lates, reached = [], [], [], []
    for c in story.characters:
        if not c.path:
            continue
        track = timeline.character(c.name)
        line = np.array([c.start] + [cp.position for cp in c.path], float)
        seen = np.asarray(track.visible, bool)
        pts = floor_track(track)[seen]
        dists.append(polyline_distance(pts, line))
        due = scheduled_positions(c.start, c.path, np.flatnonzero(seen) / timeline.fps)
        if due is not None:
            offs.append(np.hypot(*(pts - due).T))
        for cp, rec in zip(c.path, track.path):
            if cp.time is None or cp.time > timeline.length:
                continue
            reached.append(rec.reached is not None)
            end = rec.reached if rec.reached is not None else timeline.length
            lates.append(max(0.0, end - cp.time))
    d = np.concatenate(dists) if dists else np.zeros(0)
    off = np.concatenate(offs) if offs else np.zeros(0)
    return {"mean_m": float(d.mean()) if d.size else None, "max_m": float(d.max()) if d.size else None,
            "schedule_m": float(off.mean()) if off.size else None,
            "late_s": float(np.mean(lates)) if lates else None,
            "reached": float(np.mean(reached)) if reached else None}


def path_run(story: CompiledStory, config: Config, depth: int, mode: str, seed: int, libraries: dict) -> dict[str, Any]:
    from runtime.planner import SearchLimits, plan_story

    s = variant(story, seed=seed, length=config.length)
    tl = plan_story(s, libraries, limits=SearchLimits(depth=depth, folded=mode == "folded"), jobs=1)
    return {"depth": depth, "mode": mode, "seed": seed, **path_measures(s, tl)}


def run(config: Config, *, stories: StoryLoader, jobs: int | None = None,
        progress: LineProgress | None = None) -> Result:
    story = stories(config.story)
    libraries = load_libraries(c.library for c in story.characters)
    tasks = sorted(((d, m, s) for d in config.depths for m in MODES for s in range(config.seeds)),
                   key=lambda t: (-t[0], t[1], t[2]))
    runs = parallel_map(lambda t: path_run(story, config, t[0], t[1], t[2], libraries), tasks, jobs=jobs,
                        progress=progress, label=lambda t: f"depth {t[0]} {t[1]}, seed {t[2]}")
    rows = []
    for depth in config.depths:
        row: dict[str, Any] = {"depth": depth}
        for mode in MODES:
            mine = [r for r in runs if r["depth"] == depth and r["mode"] == mode]
            row[f"{mode}_mean_m"] = rounded(mean(r["mean_m"] for r in mine))
            row[f"{mode}_max_m"] = rounded(max((r["max_m"] for r in mine if r["max_m"] is not None), default=None))
            row[f"{mode}_schedule_m"] = rounded(mean(r["schedule_m"] for r in mine))
            row[f"{mode}_late_s"] = rounded(mean(r["late_s"] for r in mine))
            row[f"{mode}_reached"] = rounded(mean(r["reached"] for r in mine))
        rows.append(row)
    seconds = config.length if config.length is not None else story.length
    setup = (f"stories/{config.story}.story, first {seconds:g} s, seeds 0..{config.seeds - 1}; both boxers at "
             f"depth {', '.join(map(str, config.depths))}; separate: the paper's S_comp and S_coop (Eq. 1-3); "
             "folded: side * (F_comp + F_coop) in one min-max score ([1]).")
    return Result(
        name="path", title="Following a path: separate cooperative score against the folded baseline",
        claim="With the cooperative terms folded into min-max ([1]) the characters follow the path worse the deeper "
              "the tree; with the separate cooperative score they follow it (Section III, Fig. 12).",
        setup=setup, columns=COLUMNS, rows=rows, finding=_finding(rows), config=asdict(config))


def _finding(rows: list[dict[str, Any]]) -> str:
    """Lateness first (the claim is about following the path in time), then the schedule and path distances."""
    def m(x: float | None) -> str:
        return "-" if x is None else f"{x:.2f}"

    if not rows:
        return ""
    late = "; ".join(f"depth {r['depth']}: {m(r['separate_late_s'])} s separate against {m(r['folded_late_s'])} s folded"
                     for r in rows)
    off = "; ".join(f"depth {r['depth']}: {m(r['separate_schedule_m'])} against {m(r['folded_schedule_m'])} m" for r in rows)
    near = "; ".join(f"depth {r['depth']}: {m(r['separate_mean_m'])} against {m(r['folded_mean_m'])} m" for r in rows)
    text = (f"Late at the check points: {late}. Off schedule: {off}. Distance to the path itself "
            f"(standing still on it counts as following it): {near}.")
    first, last = rows[0], rows[-1]
    keys = ("separate_late_s", "folded_late_s")
    if any(r[k] is None for r in rows for k in keys):
        return text
    grows = last["folded_late_s"] > first["folded_late_s"]
    better = all(r["separate_late_s"] <= r["folded_late_s"] for r in rows)
    verdict = [f"folded, they fall {'further' if grows else 'no further'} behind from depth {first['depth']} to "
               f"{last['depth']}",
               "with the separate score they are never later" if better
               else "the separate score is not on time at every depth where the folded one is"]
    return text + " So " + " and ".join(verdict) + "."


def plot(result: Result, ax: Any) -> None:
    """Lateness at the check points (solid, right axis) and distance to the schedule (dotted) by depth, both schemes."""
    rows = result.rows
    depths = [r["depth"] for r in rows]
    right = ax.twinx()
    for mode, colour, marker, label in (("separate", "#2e86ab", "o", "separate (paper)"),
                                        ("folded", "#d1495b", "s", "folded ([1])")):
        right.plot(depths, [r[f"{mode}_late_s"] for r in rows], marker + "-", color=colour, label=f"{label}: late")
        ax.plot(depths, [r[f"{mode}_schedule_m"] for r in rows], marker + ":", color=colour, alpha=0.8,
                label=f"{label}: off schedule")
    ax.set_xticks(depths)
    ax.set_xlabel("depth of both fighters' trees")
    ax.set_ylabel("mean distance to the schedule (m, dotted)")
    right.set_ylabel("late at the check points (s, solid)")
    ax.set_ylim(bottom=0)
    right.set_ylim(bottom=0)
    ax.set_title("path following")
    lines = ax.get_legend_handles_labels()
    more = right.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize=8, loc="upper left")