"""``report.html``: one self-contained page an animator opens as a plain file to judge the scene.

It is rendered from ``templates/report.html.j2`` with autoescaping on, so no
text of a story (titles, names, headings) ever becomes markup.  It links
only files beside it (the video, PNGs, exports) and loads nothing from the
network.  Every metric is optional: the page says "not recorded" for what
the planner did not write.  The cast comes from the ``CompiledStory`` when
there is one (styles and intelligence per phase); otherwise from the timeline.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from compiler.compiled import CompiledStory
from runtime.timeline import Timeline, atomic_write_text

from .caption import time_code
from .plots import display_colour


@dataclass
class ReportFiles:
    """Paths (relative to the report) of what the page shows or links; None when absent."""

    video: str | None = None
    poster: str | None = None
    contact_sheet: str | None = None
    path_plot: str | None = None
    action_plot: str | None = None
    timeline: str | None = None
    story: str | None = None
    glb: str | None = None
    bvh: dict[str, str] = field(default_factory=dict)


def _hex(c: tuple[float, float, float]) -> str:
    r, g, b = (int(round(v * 255)) for v in display_colour(c))
    return f"#{r:02x}{g:02x}{b:02x}"


def _seconds(v: Any) -> str:
    return "—" if v is None else time_code(float(v))


def _number(v: Any, digits: int = 2) -> str:
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    try:
        return f"{float(v):.{digits}f}"
    except (TypeError, ValueError):
        return str(v)


def cast_rows(timeline: Timeline, story: CompiledStory | None) -> list[dict[str, Any]]:
    rows = []
    for c in timeline.characters:
        row: dict[str, Any] = {"name": c.name, "colour": _hex(c.colour), "library": c.library,
                               "team": c.team or "—", "phases": [], "opponents": "—", "colour_name": "",
                               "enters": None}
        if story is not None:
            try:
                sc = story.character(c.name)
            except KeyError:
                sc = None
            if sc is not None:
                row["colour_name"] = sc.colour_name
                row["phases"] = [{"start": time_code(p.start), "style": p.style, "intelligence": p.intelligence}
                                 for p in sc.phases]
                row["opponents"] = ", ".join(f"{o.role} {o.name}" for o in sc.opponents) or "—"
                row["enters"] = time_code(sc.enters) if sc.enters > 0 else None
        rows.append(row)
    return rows


def checkpoint_rows(timeline: Timeline) -> list[dict[str, Any]]:
    rows = []
    for c in timeline.characters:
        for k, cp in enumerate(c.path):
            if cp.reached is None:
                status = "missed"
            elif cp.time is not None and cp.reached > cp.time + 0.5:
                status = "late"
            else:
                status = "reached"
            late = cp.reached - cp.time if cp.reached is not None and cp.time is not None else None
            rows.append({"who": c.name, "colour": _hex(c.colour), "index": k + 1,
                         "position": f"({cp.position[0]:g}, {cp.position[1]:g})",
                         "planned": _seconds(cp.time), "reached": _seconds(cp.reached),
                         "late": "—" if late is None else f"{late:+.2f} s", "error": _number(cp.error),
                         "status": status})
    return rows


def requirement_rows(metrics: dict[str, Any]) -> list[dict[str, Any]]:
    rows = []
    for r in metrics.get("requirements") or []:
        if not isinstance(r, dict):
            continue
        kind = {"must": "must", "must_not": "must not"}.get(str(r.get("kind")), str(r.get("kind", "—")))
        window = f"{_seconds(r.get('start')) if r.get('start') is not None else 'start'} – " \
                 f"{_seconds(r.get('end')) if r.get('end') is not None else 'end'}"
        met = r.get("met")
        rows.append({"who": r.get("who", "—"), "kind": kind, "tags": " ".join(map(str, r.get("tags") or [])),
                     "window": window, "met": "met" if met else ("missed" if met is not None else "—"),
                     "ok": bool(met), "line": r.get("line") or "—"})
    return rows


STAT_COLUMNS = (
    ("damage_dealt", "damage dealt"), ("damage_taken", "damage taken"), ("hits_landed", "hits landed"),
    ("hits_taken", "hits taken"), ("penetration_frames", "penetration frames"),
    ("actions_before_pruning", "actions per node before pruning"),
    ("actions_after_pruning", "after pruning"), ("nodes", "nodes searched"),
)


def stat_rows(timeline: Timeline) -> list[dict[str, Any]]:
    per = timeline.metrics.get("characters") or {}
    rows = []
    for c in timeline.characters:
        m = per.get(c.name) if isinstance(per, dict) else None
        m = m if isinstance(m, dict) else {}
        rows.append({"who": c.name, "colour": _hex(c.colour),
                     "cells": [_number(m.get(k), 1) for k, _ in STAT_COLUMNS]})
    return rows


def event_rows(timeline: Timeline) -> list[dict[str, Any]]:
    rows = []
    for e in timeline.events:
        detail = ", ".join(f"{k} {v}" for k, v in sorted(e.detail.items()))
        rows.append({"time": time_code(e.time), "kind": e.kind.replace("_", " "), "who": e.who,
                     "other": e.other or "", "detail": detail})
    return rows


def render_report(timeline: Timeline, files: ReportFiles, *, story: CompiledStory | None = None,
                  size: tuple[int, int] | None = None, video_fps: float | None = None, live: bool = False) -> str:
    """The report's HTML text."""
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(Path(__file__).parent / "templates")),
        autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
    )
    m = timeline.metrics or {}
    timings = [
        ("planning", _number(m.get("planning_seconds")) + (" s" if m.get("planning_seconds") is not None else "")),
        ("rendering", _number(m.get("rendering_seconds")) + (" s" if m.get("rendering_seconds") is not None else "")),
        ("real-time factor", _number(m.get("real_time_factor"))),
    ]
    return env.get_template("report.html.j2").render(
        title=timeline.title,
        author=story.author if story is not None else None,
        source=timeline.source, seed=timeline.seed, length=time_code(timeline.length), fps=_number(timeline.fps, 3),
        frames=timeline.frame_count, size=f"{size[0]}×{size[1]}" if size else None,
        video_fps=_number(video_fps, 3) if video_fps else None,
        scenes=[{"start": time_code(s.start), "heading": s.heading} for s in timeline.scenes],
        cast=cast_rows(timeline, story), has_story=story is not None,
        checkpoints=checkpoint_rows(timeline), requirements=requirement_rows(m),
        stat_columns=[label for _, label in STAT_COLUMNS], stats=stat_rows(timeline),
        events=event_rows(timeline), timings=timings, files=files, live=live,
    )


def write_report(path: str | os.PathLike[str], timeline: Timeline, files: ReportFiles, **kwargs: Any) -> Path:
    atomic_write_text(path, render_report(timeline, files, **kwargs))
    return Path(path)
