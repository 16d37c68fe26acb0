"""``report.html``: one self-contained page an animator opens as a plain file to judge the scene.

It is rendered from ``templates/report.html.j2`` with autoescaping on, so no
text of a story (titles, names, headings) ever becomes markup.  It links
only files beside it (the video, PNGs, exports) and loads nothing from the
network.  It reads the timeline's typed records (``runtime.timeline``) by
attribute; a timeline made by hand may have no metrics or check points, and
the page says so ("—", "not recorded").  Timings are never on the page (nor
in the timeline): they live in ``timings.json``, which the page links, so the same story and seed
give the same page, byte for byte.  The cast comes from the ``CompiledStory`` when
there is one (styles and intelligence per phase); otherwise from the timeline.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from dataclasses import asdict, astuple, dataclass, field
from pathlib import Path
from typing import Any

from compiler.compiled import CompiledStory, to_data
from runtime.files import atomic_write_text
from runtime.timeline import CharacterMetrics, Metrics, Overlap, Solidity, Timeline, requirement_what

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
    timings: str | None = None
    """``timings.json``: how long planning and rendering took (kept off the page, which must not depend on the clock)."""


@dataclass(frozen=True)
class TakeRow:
    """One take of ``--takes N`` (``runtime.planner.takes.TakeScore``'s fields), for the page's Takes panel
    and ``takes.json``."""

    take: int
    seed: int
    directions_kept: int
    directions: int
    blows_landed: int
    kept: bool = False


TAKES_FORMAT = "stagefight.takes"
TAKES_VERSION = 1


def takes_json(rows: Sequence[TakeRow]) -> str:
    """``takes.json``: every take's seed and score, and which was kept (no timing: the same takes, the same bytes)."""
    payload = {"format": TAKES_FORMAT, "version": TAKES_VERSION, "takes": [asdict(r) for r in rows]}
    return json.dumps(payload, sort_keys=True, indent=1) + "\n"


def read_takes(path: str | os.PathLike[str]) -> list[TakeRow]:
    """The takes of a ``takes.json``; raises ValueError when it is not one."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        if data.get("format") != TAKES_FORMAT or data.get("version") != TAKES_VERSION:
            raise ValueError("not a stagefight takes file of this version")
        rows = [TakeRow(**r) for r in data["takes"]]
    except (OSError, TypeError, KeyError, AttributeError) as e:
        raise ValueError(f"not a takes file ({e})") from e
    if not all(isinstance(v, int) for r in rows for v in astuple(r)):
        raise ValueError("a take's numbers are not whole numbers")
    return rows


def take_rows(rows: Sequence[TakeRow]) -> list[dict[str, Any]]:
    return [{"take": r.take, "seed": r.seed, "directions": f"{r.directions_kept} of {r.directions}",
             "blows": r.blows_landed, "kept": r.kept} for r in rows]


LATE_AFTER = 0.5
"""Seconds after its planned time a check point may be reached and still show as "reached" rather than
"late".  A round half second chosen with this page (no measured source), small beside the seconds between
a story's timed check points; the planner has no such threshold (it waits ``REQUIRED_GRACE`` at a check
point for a required action, which is another matter) and the plain-text summary prints the signed
lateness instead."""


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
            elif cp.time is not None and cp.reached > cp.time + LATE_AFTER:
                status = "late"
            else:
                status = "reached"
            late = cp.late
            rows.append({"who": c.name, "colour": _hex(c.colour), "index": k + 1,
                         "position": f"({cp.position[0]:g}, {cp.position[1]:g})",
                         "planned": _seconds(cp.time), "reached": _seconds(cp.reached),
                         "late": "—" if late is None else f"{late:+.2f} s", "error": _number(cp.error),
                         "status": status})
    return rows


def requirement_rows(metrics: Metrics) -> list[dict[str, Any]]:
    rows = []
    for r in metrics.requirements:
        kind = {"must": "must", "must_not": "must not"}[r.kind]
        window = f"{_seconds(r.start) if r.start is not None else 'start'} – " \
                 f"{_seconds(r.end) if r.end is not None else 'end'}"
        rows.append({"who": r.who, "kind": kind, "tags": requirement_what(r),
                     "window": window, "met": "met" if r.met else "missed", "ok": r.met, "line": r.line or "—",
                     "why": r.why, "hint": r.hint})
    return rows


PART_WORDS = {"lower_arm": "forearm", "upper_arm": "upper arm", "upper_torso": "upper torso",
              "lower_torso": "lower torso"}
"""How a capsule's part name reads in a sentence (``right_lower_arm``: "right forearm")."""


def part_words(part: str) -> str:
    for key, words in PART_WORDS.items():
        if part.endswith(key):
            return (part[: -len(key)].replace("_", " ") + words).strip()
    return part.replace("_", " ")


def overlap_words(o: Overlap, radii: dict[tuple[str, str], float] | None = None) -> str:
    """ "HERO's right forearm in BRUTE's upper torso": the thinner part in the thicker one."""
    radii = radii or {}
    first, second = (o.a, o.part_a), (o.b, o.part_b)
    if radii.get(first, 0.0) > radii.get(second, 0.0):
        first, second = second, first
    return f"{first[0]}'s {part_words(first[1])} in {second[0]}'s {part_words(second[1])}"


def _percent(n: int, total: int) -> str:
    return f"{100.0 * n / total:.1f} %" if total else "—"


def solidity_view(timeline: Timeline) -> dict[str, Any] | None:
    """The page's "Solid bodies" panel: a verdict (``ok``, ``warn``: over 2 cm or touching a prop, ``bad``:
    over 5 cm), the counts with their share of the frames, and the deepest overlaps in words."""
    s: Solidity | None = timeline.metrics.solidity
    if s is None:
        return None
    radii = {(c.name, p): r for c in timeline.characters for p, r in zip(c.part_names, c.part_radii)}
    if s.frames_over_5cm or s.prop_frames_over_5cm:
        level = "bad"
    elif s.frames_over_2cm or s.prop_frames:
        level = "warn"
    else:
        level = "ok"
    parts = []
    if s.frames_over_2cm:
        n, cm = (s.frames_over_5cm, 5) if s.frames_over_5cm else (s.frames_over_2cm, 2)
        parts.append(f"bodies pass into each other deeper than {cm} cm in {n} of {s.frames} frames "
                     f"({_percent(n, s.frames)})")
    if s.prop_frames:
        parts.append(f"a body is inside a prop in {s.prop_frames} frames ({s.prop_frames_over_5cm} deeper than 5 cm)")
    headline = ("; ".join(parts) + ".") if parts else "No body passes into another or into a prop by more than 2 cm."
    headline = headline[0].upper() + headline[1:]
    deepest = None
    if s.deepest is not None:
        d = s.deepest
        deepest = {"depth": f"{100 * d.depth_m:.1f} cm", "words": overlap_words(d, radii), "time": time_code(d.time),
                   "frame": d.frame}
    in_prop = None
    if s.deepest_in_prop is not None:
        p = s.deepest_in_prop
        in_prop = {"depth": f"{100 * p.depth_m:.1f} cm", "words": f"{p.who}'s {part_words(p.part)} in {p.prop}",
                   "time": time_code(p.time), "frame": p.frame}
    rows = [("frames with bodies overlapping deeper than 2 cm", s.frames_over_2cm, _percent(s.frames_over_2cm, s.frames)),
            ("frames with bodies overlapping deeper than 5 cm", s.frames_over_5cm, _percent(s.frames_over_5cm, s.frames)),
            ("frames with a body inside a prop", s.prop_frames, _percent(s.prop_frames, s.frames)),
            ("frames with a body deeper than 5 cm inside a prop", s.prop_frames_over_5cm,
             _percent(s.prop_frames_over_5cm, s.frames))]
    return {"level": level, "headline": headline, "deepest": deepest, "in_prop": in_prop, "frames": s.frames,
            "rows": [{"label": label, "count": n, "share": share, "bad": n > 0} for label, n, share in rows]}


STAT_COLUMNS: tuple[tuple[str, Callable[[CharacterMetrics], float]], ...] = (
    ("damage dealt", lambda m: m.damage_dealt), ("damage taken", lambda m: m.damage_taken),
    ("hits landed", lambda m: m.hits_landed), ("hits taken", lambda m: m.hits_taken),
    ("frames > 5 cm in another body", lambda m: m.penetration_frames),
    ("actions per node before pruning", lambda m: m.actions_before_pruning),
    ("after pruning", lambda m: m.actions_after_pruning), ("nodes searched", lambda m: m.nodes),
)
"""The per-character table: heading and value."""


def stat_rows(timeline: Timeline) -> list[dict[str, Any]]:
    rows = []
    for c in timeline.characters:
        m = timeline.metrics.characters.get(c.name)
        rows.append({"who": c.name, "colour": _hex(c.colour),
                     "cells": [_number(None if m is None else value(m), 1) for _, value in STAT_COLUMNS]})
    return rows


def event_rows(timeline: Timeline) -> list[dict[str, Any]]:
    rows = []
    for e in timeline.events:
        facts: dict[str, Any] = to_data(e.detail)  # the detail record's fields, tuples as lists
        detail = ", ".join(f"{k} {v}" for k, v in sorted(facts.items()))
        rows.append({"time": time_code(e.time), "kind": e.kind.replace("_", " "), "who": e.who,
                     "other": e.other or "", "detail": detail})
    return rows


def render_report(timeline: Timeline, files: ReportFiles, *, story: CompiledStory | None = None,
                  size: tuple[int, int] | None = None, video_fps: float | None = None, live: bool = False,
                  takes: Sequence[TakeRow] = ()) -> str:
    """The report's HTML text."""
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(Path(__file__).parent / "templates")),
        autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
    )
    return env.get_template("report.html.j2").render(
        title=timeline.title,
        author=story.author if story is not None else None,
        source=timeline.source, seed=timeline.seed, length=time_code(timeline.length), fps=_number(timeline.fps, 3),
        frames=timeline.frame_count, size=f"{size[0]}×{size[1]}" if size else None,
        video_fps=_number(video_fps, 3) if video_fps else None,
        scenes=[{"start": time_code(s.start), "heading": s.heading} for s in timeline.scenes],
        cast=cast_rows(timeline, story), has_story=story is not None,
        checkpoints=checkpoint_rows(timeline), requirements=requirement_rows(timeline.metrics),
        stat_columns=[label for label, _ in STAT_COLUMNS], stats=stat_rows(timeline),
        events=event_rows(timeline), files=files, live=live,
        solidity=solidity_view(timeline), takes=take_rows(takes),
    )


def write_report(path: str | os.PathLike[str], timeline: Timeline, files: ReportFiles, **kwargs: Any) -> Path:
    atomic_write_text(path, render_report(timeline, files, **kwargs))
    return Path(path)
