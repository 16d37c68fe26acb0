"""`stagefight render FILE -o DIR`: compile, plan and render a story; `--from` re-renders a planned timeline."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from runtime.errors import RuntimeFailure

from . import options


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("render", help="compile, plan and render a story: video, report, BVH, glTF",
                       description="Compile, plan and render a story (or re-render a planned timeline with --from): "
                                   "DIR gets the MP4, poster, contact sheet, report.html, timeline.json, story.json, "
                                   "one BVH per character and scene.glb.")
    p.add_argument("story", nargs="?", metavar="FILE", help="a .story file: compile, plan and render it")
    p.add_argument("--from", dest="timeline", metavar="TIMELINE", help="re-render DIR/timeline.json without planning")
    p.add_argument("-o", "--out", metavar="DIR", help="output folder (default: out/, or the timeline's folder with --from)")
    p.add_argument("--size", default="960x540", metavar="WxH", help="video size (default 960x540)")
    p.add_argument("--jobs", type=options.jobs, default=None, metavar="N", help="worker processes (default: fastest here)")
    p.add_argument("--preview", action="store_true", help="half size, at most 15 fps, no antialiasing: a quick look")
    p.add_argument("--depth", type=options.depth, default=None, metavar="N",
                   help="plan every character at this depth instead of its intelligence (faster when smaller)")
    p.add_argument("--no-glb", action="store_true", help="skip the glTF export")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def load_timeline(path: Path):  # type: ignore[no-untyped-def]
    from runtime.timeline import Timeline

    if not path.is_file():
        raise RuntimeFailure(f"{path}: no such timeline")
    if not path.with_suffix(".npz").is_file():
        raise RuntimeFailure(f"{path}: its arrays ({path.with_suffix('.npz').name}) are missing beside it")
    try:
        return Timeline.load(path)
    except (ValueError, KeyError, OSError) as e:
        raise RuntimeFailure(f"{path}: cannot read the timeline: {e}") from e


def load_story_beside(path: Path):  # type: ignore[no-untyped-def]
    """The compiled story in ``story.json`` beside a timeline, or None (with a warning if unreadable)."""
    from compiler.compiled import CompiledStory

    candidate = path.parent / "story.json"
    if not candidate.is_file():
        return None
    try:
        return CompiledStory.from_json(candidate.read_text(encoding="utf-8"))
    except (ValueError, KeyError, TypeError) as e:
        print(f"warning: {candidate}: not used ({e})", file=sys.stderr)
        return None


def run(args: argparse.Namespace) -> int:
    from runtime.render import parse_size, render_timeline

    size = parse_size(args.size)
    if args.timeline is None:
        if not args.story:
            raise RuntimeFailure("nothing to render", hint="usage: stagefight render FILE.story -o DIR, "
                                                           "or stagefight render --from DIR/timeline.json")
        render_story(args.story, Path(args.out or "out"), size=size, jobs=args.jobs, preview=args.preview,
                     depth=args.depth, progress=not args.quiet, glb=not args.no_glb)
        return 0
    from .outputs import check_output_dir, render_names

    source = Path(args.timeline)
    timeline = load_timeline(source)
    story = load_story_beside(source)
    out = Path(args.out) if args.out else source.parent
    names = render_names((c.name for c in timeline.characters), timeline.source, glb=not args.no_glb)
    if out.resolve() == source.parent.resolve():  # re-rendering in place rewrites its own timeline and story
        names = [n for n in names if n not in ("timeline.json", "timeline.npz", "story.json")]
    check_output_dir(out, names, [source, source.with_suffix(".npz"), source.parent / "story.json"])
    result = render_timeline(timeline, out, size=size, jobs=args.jobs, progress=not args.quiet, story=story,
                             preview=args.preview, glb=not args.no_glb)
    print(f"video:  {result.video}  ({result.frames} frames, {result.size[0]}x{result.size[1]}, "
          f"{result.fps:g} fps; {result.frames_per_second:.1f} frames rendered per second)")
    print(f"report: {result.report}")
    return 0


def render_story(path: str, out: Path, *, size: tuple[int, int], jobs: int | None, preview: bool,
                 depth: int | None, progress: bool, glb: bool = True, live_report: bool = False):  # type: ignore[no-untyped-def]
    """Compile, plan and render one story into ``out``; returns the render result."""
    from runtime.planner import TICKS_PER_SECOND, SearchLimits, plan_story
    from runtime.progress import ProgressBar
    from runtime.render import render_timeline

    from .common import compile_story, summary, timer
    from .outputs import check_output_dir, render_names

    story = compile_story(path)
    check_output_dir(out, render_names((c.name for c in story.characters), story.source, glb=glb), [path])
    from runtime.motion.libraries import load_libraries
    libs = load_libraries(c.library for c in story.characters)
    bar = ProgressBar(story.length * TICKS_PER_SECOND, "planning", unit="ticks", enabled=progress)
    start = timer()
    timeline = plan_story(story, libs, limits=SearchLimits(depth=depth), jobs=jobs, progress=bar)
    bar.close()
    planning = timer() - start
    timings = {"planning_seconds": round(planning, 3), "real_time_factor": round(planning / max(story.length, 1e-9), 4)}
    result = render_timeline(timeline, out, size=size, jobs=jobs, progress=progress, story=story, preview=preview,
                             glb=glb, live_report=live_report, timings=timings)
    print(summary(timeline, planning))
    print(f"video:  {result.video}  ({result.frames} frames, {result.size[0]}x{result.size[1]}, "
          f"{result.fps:g} fps; {result.frames_per_second:.1f} frames rendered per second)")
    print(f"report: {result.report}")
    return result
