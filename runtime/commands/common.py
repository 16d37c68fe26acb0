"""What several commands share: compiling a story file, loading its libraries, writing a plan."""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from compiler.compiled import CompiledStory
from runtime.render.export import export_bvh
from runtime.files import atomic_write_text
from runtime.render.report import TakeRow, overlap_words, part_words
from runtime.timeline import Solidity, Timeline, describe_requirement, verdict_text


def compile_story(path: str, *, quiet: bool = False) -> CompiledStory:
    """Compile a .story file, printing its warnings; errors propagate as StoryErrors."""
    from compiler.driver import compile_file

    from .catalog import default_catalog

    result = compile_file(path, catalog=default_catalog())
    if not quiet:
        for w in result.warnings:
            print(w.format(), file=sys.stderr)
    return result.story


def write_plan(timeline: Timeline, story: CompiledStory, out: Path, *, timings: dict | None = None) -> list[Path]:
    """timeline.json/.npz, story.json, one BVH per character, and timings.json (the only non-deterministic file)."""
    out.mkdir(parents=True, exist_ok=True)
    paths = list(timeline.save(out))
    atomic_write_text(out / "story.json", story.to_json())
    paths.append(out / "story.json")
    paths.extend(export_bvh(timeline, out))
    if timings is not None:
        atomic_write_text(out / "timings.json", json.dumps(timings, indent=1, sort_keys=True) + "\n")
    return paths


CHECKPOINT_LATE = 1.0
"""Seconds: a timed check point reached later than this is reported MISSED (issue 11's measure: "a
timed check point counts as kept when reached at most 1 s late")."""


def summary(timeline: Timeline, seconds: float) -> str:
    """A short plain-text account of a planned scene, ending with its solidity and a ``warning:`` line for
    bodies through bodies and for bodies in props when there are any."""
    m = timeline.metrics
    lines = [f"{timeline.title}: {timeline.length:g} s planned in {seconds:.1f} s "
             f"({seconds / max(timeline.length, 1e-9):.2f}x real time)"]
    for name, c in m.characters.items():
        lines.append(f"  {name:<10} {c.decisions:4d} actions  hits {c.hits_landed:3d} landed / {c.hits_taken:3d} taken"
                     f"  damage {c.damage_dealt:.3f} dealt / {c.damage_taken:.3f} taken  falls {c.falls}"
                     f"  actions/node {c.actions_before_pruning:.1f} -> {c.actions_after_pruning:.1f}")
    for track in timeline.characters:
        for k, cp in enumerate(track.path):
            planned = "-" if cp.time is None else f"{cp.time:.1f}s"
            reached = "never" if cp.reached is None else f"{cp.reached:.1f}s"
            # to 0.1 ms before 0.1 s: reached times are whole ticks (1/60 s), so a lateness of exactly
            # n.n5 s is common, and the float a subtraction leaves could round either way
            late = "" if cp.late is None else f" ({round(cp.late, 4):+.1f}s)"
            verdict = ""
            if cp.reached is None:
                verdict = (f": MISSED: never reached (closest {cp.error:.1f} m); try: more time, or a path that "
                           "does not lead through the fight")
            elif cp.late is not None and round(cp.late, 4) > CHECKPOINT_LATE:
                verdict = (f": MISSED: {cp.late:.1f} s late at check point {k + 1}; try: give it more time "
                           f"(at {cp.time + cp.late:.0f}s) or a shorter path")  # type: ignore[operator]
            lines.append(f"  {track.name:<10} check point {k + 1} {tuple(cp.position)}: planned {planned}, "
                         f"reached {reached}{late}, closest {cp.error:.2f} m{verdict}")
    for r in m.requirements:
        lines.append(f"  {r.who:<10} {describe_requirement(r)} (line {r.line}): {verdict_text(r)}")
    props = [e for e in timeline.events if e.kind == "prop_collision"]
    for e in props:
        lines.append(f"  {e.who:<10} hit by {e.other} at {e.time:.1f}s")
    radii = {(c.name, p): r for c in timeline.characters for p, r in zip(c.part_names, c.part_radii)}
    lines.extend(solidity_lines(m.solidity, radii))
    return "\n".join(lines)


def takes_lines(scores: Sequence[TakeRow]) -> list[str]:
    """The summary's account of ``--takes N``: every take's seed and score, the kept one marked."""
    lines = [f"  takes: {len(scores)} planned (take 1 with the story's seed); kept take "
             f"{next((s.take for s in scores if s.kept), 0)}, the most directions kept, then the most blows landed"]
    for s in scores:
        lines.append(f"    take {s.take:<3} seed {s.seed:<10} directions kept {s.directions_kept} of {s.directions}, "
                     f"blows landed {s.blows_landed}{'   <- kept' if s.kept else ''}")
    return lines


def solidity_lines(s: Solidity | None, radii: dict[tuple[str, str], float] | None = None) -> list[str]:
    """The summary's solidity figures, and a warning line for each kind of overlap the scene has."""
    if s is None:
        return ["  solidity: not measured"]
    radii = radii or {}
    lines = [f"  solidity: bodies overlap > 2 cm in {s.frames_over_2cm} of {s.frames} frames, > 5 cm in "
             f"{s.frames_over_5cm}; a body inside a prop in {s.prop_frames} frames, > 5 cm in {s.prop_frames_over_5cm}"]
    if s.frames_over_2cm and s.deepest is not None:
        d = s.deepest
        deep = s.frames_over_5cm > 0
        lines.append(f"warning: bodies overlap deeper than {'5' if deep else '2'} cm in "
                     f"{s.frames_over_5cm if deep else s.frames_over_2cm} of {s.frames} frames "
                     f"(deepest {100 * d.depth_m:.1f} cm: {overlap_words(d, radii)} at {d.time:.1f} s)")
    if s.prop_frames and s.deepest_in_prop is not None:
        p = s.deepest_in_prop
        lines.append(f"warning: a body is inside a prop in {s.prop_frames} of {s.frames} frames, deeper than 5 cm in "
                     f"{s.prop_frames_over_5cm} (deepest {100 * p.depth_m:.1f} cm: {p.who}'s {part_words(p.part)} "
                     f"in {p.prop} at {p.time:.1f} s)")
    return lines


def timer() -> float:
    return time.perf_counter()
