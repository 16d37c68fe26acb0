"""`stagefight render FILE -o DIR`: compile, plan and render a story; `--from` re-renders a planned timeline,
`--from DIR --frames A-B` renders a chunk of it and `--join FOLDER...` joins chunks into one video."""

from __future__ import annotations

import argparse
import sys
import zipfile
from pathlib import Path

from runtime.errors import RuntimeFailure

from . import options
from .plan import add_usd_options, usd_choice, usd_names


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("render", help="compile, plan and render a story: video, report, BVH, glTF",
                       description="Compile, plan and render a story (or re-render a planned timeline with --from): "
                                   "DIR gets the MP4, poster, contact sheet, report.html, timeline.json, story.json, "
                                   "one BVH per character and scene.glb.")
    p.add_argument("story", nargs="?", metavar="FILE", help="a .story file: compile, plan and render it")
    p.add_argument("--from", dest="timeline", metavar="TIMELINE", help="re-render a planned timeline (DIR or DIR/timeline.json) without planning")
    p.add_argument("-o", "--out", metavar="DIR", help="output folder (default: out/, or the timeline's folder with --from)")
    p.add_argument("--size", default="960x540", metavar="WxH", help="video size (default 960x540)")
    p.add_argument("--jobs", type=options.jobs, default=None, metavar="N", help="worker processes (default: fastest here)")
    p.add_argument("--preview", action="store_true", help="half size, at most 15 fps, no antialiasing: a quick look")
    p.add_argument("--depth", type=options.depth, default=None, metavar="N",
                   help="plan every character at this depth instead of its intelligence (faster when smaller)")
    p.add_argument("--takes", type=options.takes, default=None, metavar="N",
                   help="plan N takes (seeds derived from the story's) in parallel and render the one that keeps the "
                        "most directions, then lands the most blows (1 to 64)")
    p.add_argument("--no-glb", action="store_true", help="skip the glTF export")
    add_usd_options(p)
    p.add_argument("--frames", metavar="A-B", default=None,
                   help="with --from: render only video frames A to B (both included, from 0) as a chunk "
                        "NAME.A-B.mp4 with its manifest, for --join")
    p.add_argument("--join", nargs="+", metavar="FOLDER", default=None,
                   help="join the chunks in these folders (or chunk manifests) into one NAME.mp4 in -o, "
                        "without encoding again")
    p.add_argument("--lossless", action="store_true",
                   help="encode the video losslessly (H.264 CRF 0): larger, and joined chunks equal a whole render")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    options.add_scheduler(p)
    p.set_defaults(run=options.on_scheduler(run, refused={"timeline": "--from"}))


TIMELINE_PROBLEMS = (ValueError, KeyError, TypeError, IndexError, AttributeError, OSError, EOFError,
                     zipfile.BadZipFile)
"""What reading a damaged timeline.json or timeline.npz raises (json, numpy, zipfile, the typed records)."""


def load_timeline(path: Path):  # type: ignore[no-untyped-def]
    """The timeline in ``path`` and the ``.npz`` beside it, or a ``RuntimeFailure`` (exit 2) naming what is wrong:
    missing, truncated, corrupt, arrays of another plan (the JSON holds the arrays' SHA-256), or arrays
    whose shapes do not fit the JSON's cast and frames."""
    from runtime.timeline import Timeline

    if not path.is_file():
        raise RuntimeFailure(f"{path}: no such timeline")
    npz = path.with_suffix(".npz")
    if not npz.is_file():
        raise RuntimeFailure(f"{path}: its arrays ({npz.name}) are missing beside it")
    try:
        timeline = Timeline.load(path)
    except TIMELINE_PROBLEMS as e:
        raise RuntimeFailure(f"{path}: cannot read the timeline: {e}",
                             hint="plan the story again (stagefight plan STORY -o DIR)") from e
    for c in timeline.characters:
        for name in ("joints", "capsules", "root_positions", "rotations", "visible"):
            a = getattr(c, name)
            if a.ndim == 0 or a.shape[0] != timeline.frame_count:
                raise RuntimeFailure(f"{npz}: {c.name}'s {name} has {a.shape[0] if a.ndim else 0} frames, the "
                                     f"timeline {timeline.frame_count}: the arrays do not belong to {path.name}",
                                     hint="plan the story again (stagefight plan STORY -o DIR)")
        if c.joints.ndim != 3 or c.joints.shape[1] != len(c.skeleton.names) or c.capsules.ndim != 4 \
                or c.capsules.shape[1] != len(c.part_names):
            raise RuntimeFailure(f"{npz}: {c.name}'s joints or body parts do not fit the skeleton in {path.name}",
                                 hint="plan the story again (stagefight plan STORY -o DIR)")
    return timeline


def load_story_beside(path: Path, timeline):  # type: ignore[no-untyped-def]
    """The compiled story in ``story.json`` beside a timeline, or None (with a warning if unreadable);
    a story of another plan (title, seed, source or cast differ from the timeline's) is refused."""
    from compiler.compiled import CompiledStory

    candidate = path.parent / "story.json"
    if not candidate.is_file():
        return None
    try:
        story = CompiledStory.from_json(candidate.read_text(encoding="utf-8"))
    except (ValueError, KeyError, TypeError, AttributeError, IndexError, OSError) as e:
        print(f"warning: {candidate}: not used ({e})", file=sys.stderr)
        return None
    mine = (timeline.title, timeline.seed, timeline.source, [c.name for c in timeline.characters])
    theirs = (story.title, story.seed, story.source, [c.name for c in story.characters])
    if mine != theirs:
        what = [w for w, a, b in zip(("title", "seed", "source", "cast"), mine, theirs) if a != b]
        words = " and ".join([", ".join(what[:-1]), what[-1]] if len(what) > 1 else what)
        raise RuntimeFailure(f"{candidate}: does not belong to {path.name} (its {words} differ from the timeline's)",
                             hint="plan the story again, or move the other plan's story.json away")
    return story


def load_takes_beside(path: Path, timeline):  # type: ignore[no-untyped-def]
    """The takes in ``takes.json`` beside a timeline planned with ``--takes`` (empty without one); refused when
    it does not say that this timeline's seed was the kept take."""
    from runtime.render.report import read_takes

    candidate = path.parent / "takes.json"
    if not candidate.is_file():
        return []
    try:
        rows = read_takes(candidate)
    except ValueError as e:
        raise RuntimeFailure(f"{candidate}: cannot read the takes: {e}",
                             hint="plan the story again, or move takes.json away") from e
    kept = [r for r in rows if r.kept]
    if len(kept) != 1 or kept[0].seed != timeline.seed:
        raise RuntimeFailure(f"{candidate}: does not belong to {path.name} (its kept take is not this timeline's "
                             f"seed {timeline.seed})", hint="plan the story again, or move takes.json away")
    return rows


def run(args: argparse.Namespace) -> int:
    from runtime.render import parse_size, render_timeline

    size = parse_size(args.size)
    if args.join is not None:
        return run_join(args)
    if args.frames is not None:
        return run_chunk(args, size)
    usd, usd_note = usd_choice(args)
    if args.timeline is None:
        if not args.story:
            raise RuntimeFailure("nothing to render", hint="usage: stagefight render FILE.story -o DIR, "
                                                           "or stagefight render --from DIR/timeline.json")
        render_story(args.story, Path(args.out or "out"), size=size, jobs=args.jobs, preview=args.preview,
                     depth=args.depth, progress=not args.quiet, glb=not args.no_glb, takes=args.takes, usd=usd,
                     crf=0 if args.lossless else 20)
        if usd_note:
            print(usd_note, file=sys.stderr)
        return 0
    if args.takes:
        raise RuntimeFailure("--takes plans a story; --from renders a timeline already planned",
                             hint="stagefight render FILE.story --takes N -o DIR")
    from .outputs import check_output_dir, locked, render_names

    source = Path(args.timeline)
    if source.is_dir():  # --from DIR: the timeline a plan or render wrote there
        source = source / "timeline.json"
    timeline = load_timeline(source)
    story = load_story_beside(source, timeline)
    takes = load_takes_beside(source, timeline)
    out = Path(args.out) if args.out else source.parent
    names = render_names((c.name for c in timeline.characters), timeline.source, glb=not args.no_glb,
                         takes=bool(takes)) + usd_names(usd)
    if out.resolve() == source.parent.resolve():  # re-rendering in place rewrites its own timeline and story
        names = [n for n in names if n not in ("timeline.json", "timeline.npz", "story.json", "takes.json")]
    check_output_dir(out, names, [source, source.with_suffix(".npz"), source.parent / "story.json",
                                  source.parent / "takes.json"])
    with locked(out):
        result = render_timeline(timeline, out, size=size, jobs=args.jobs, progress=not args.quiet, story=story,
                                 preview=args.preview, glb=not args.no_glb, takes=takes, usd=usd,
                                 crf=0 if args.lossless else 20)
    print(f"video:  {result.video}  ({result.frames} frames, {result.size[0]}x{result.size[1]}, "
          f"{result.fps:g} fps; {result.frames_per_second:.1f} frames rendered per second)")
    print(f"report: {result.report}")
    if usd_note:
        print(usd_note, file=sys.stderr)
    return 0


def _only(args: argparse.Namespace, what: str, allowed: tuple[str, ...]) -> None:
    """Refuse options that mean nothing with ``what`` (a chunk or a join), before any work."""
    given = {"story": args.story, "--from": args.timeline, "--frames": args.frames, "--takes": args.takes,
             "--depth": args.depth, "--no-glb": args.no_glb or None, "--preview": args.preview or None,
             "--lossless": args.lossless or None, "--size": None if args.size == "960x540" else args.size,
             "--jobs": args.jobs}
    extra = [k for k, v in given.items() if v is not None and k not in allowed]
    if extra:
        raise RuntimeFailure(f"{what} does not take {', '.join(extra)}",
                             hint="stagefight render --from DIR --frames A-B -o FOLDER; "
                                  "stagefight render --join FOLDER... -o DIR")


def run_chunk(args: argparse.Namespace, size: tuple[int, int]) -> int:
    """``render --from DIR --frames A-B``: one chunk of a planned timeline, every check before drawing."""
    from runtime.render.chunks import check_range, chunk_names, file_sha256, parse_range, render_chunk
    from runtime.render.export import safe_name
    from runtime.render.pipeline import video_frames

    from .outputs import check_output_dir, locked

    if args.timeline is None:
        raise RuntimeFailure("--frames renders a chunk of a planned timeline",
                             hint="stagefight plan STORY -o DIR, then stagefight render --from DIR --frames A-B")
    _only(args, "--frames", ("--from", "--frames", "--size", "--jobs", "--preview", "--lossless"))
    frames = parse_range(args.frames)
    source = Path(args.timeline)
    if source.is_dir():
        source = source / "timeline.json"
    timeline = load_timeline(source)
    check_range(frames, len(video_frames(timeline, args.preview)[0]), str(source))
    out = Path(args.out) if args.out else source.parent
    stem = safe_name(Path(timeline.source).stem) if timeline.source else "scene"
    video, manifest = chunk_names(stem, frames)
    check_output_dir(out, [video, manifest, f".{Path(video).stem}.XXXXXXXX.partial.mp4"],
                     [source, source.with_suffix(".npz")])
    with locked(out):
        result = render_chunk(timeline, out, frames, timeline_sha256=file_sha256(source), size=size,
                              jobs=args.jobs or 1, progress=not args.quiet, preview=args.preview,
                              crf=0 if args.lossless else 20)
    print(f"chunk:  {result.video}  (frames {frames} of {source}, {result.size[0]}x{result.size[1]}, {result.fps:g} fps)")
    return 0


def run_join(args: argparse.Namespace) -> int:
    """``render --join FOLDER... -o DIR``: the chunks checked (one timeline, no overlap, no gap), then joined."""
    from runtime.render.chunks import check_chunks, find_chunks, join_chunks, joined_name

    from .outputs import check_output_dir, locked

    _only(args, "--join", ())
    chunks = check_chunks(find_chunks(args.join))
    out = Path(args.out or "out")
    name = joined_name(chunks)
    check_output_dir(out, [name, f".{Path(name).stem}.XXXXXXXX.partial.mp4"],
                     [p for c in chunks for p in (c.video, c.manifest)])
    with locked(out):
        video = join_chunks(chunks, out / name)
    print(f"video:  {video}  ({chunks[0].info['video_frames']} frames from {len(chunks)} chunks, not encoded again)")
    return 0


def render_story(path: str, out: Path, *, size: tuple[int, int], jobs: int | None, preview: bool,
                 depth: int | None, progress: bool, glb: bool = True, live_report: bool = False,
                 takes: int | None = None, usd: str | None = None, crf: int = 20):  # type: ignore[no-untyped-def]
    """Compile, plan (``takes`` takes, or once) and render one story into ``out``; returns the render result."""
    from runtime.planner import TICKS_PER_SECOND, SearchLimits, plan_story
    from runtime.progress import ProgressBar
    from runtime.render import render_timeline

    from .common import compile_story, summary, takes_lines, timer
    from .outputs import check_output_dir, locked, render_names
    from .plan import plan_takes

    story = compile_story(path)
    check_output_dir(out, render_names((c.name for c in story.characters), story.source, glb=glb,
                                       takes=bool(takes)) + usd_names(usd), [path])
    with locked(out):
        from runtime.motion.libraries import load_libraries
        libs = load_libraries(c.library for c in story.characters)
        start = timer()
        rows = []
        if takes:
            story, timeline, rows = plan_takes(story, libs, takes, limits=SearchLimits(depth=depth), jobs=jobs,
                                               progress=progress)
        else:
            bar = ProgressBar(story.length * TICKS_PER_SECOND, "planning", unit="ticks", enabled=progress)
            timeline = plan_story(story, libs, limits=SearchLimits(depth=depth), jobs=jobs, progress=bar)
            bar.close()
        planning = timer() - start
        timings = {"planning_seconds": round(planning, 3),
                   "real_time_factor": round(planning / max(story.length, 1e-9), 4)}
        result = render_timeline(timeline, out, size=size, jobs=jobs, progress=progress, story=story, preview=preview,
                                 glb=glb, live_report=live_report, timings=timings, takes=rows, usd=usd, crf=crf)
    print(summary(timeline, planning))
    if rows:
        print("\n".join(takes_lines(rows)))
    print(f"video:  {result.video}  ({result.frames} frames, {result.size[0]}x{result.size[1]}, "
          f"{result.fps:g} fps; {result.frames_per_second:.1f} frames rendered per second)")
    print(f"report: {result.report}")
    return result
