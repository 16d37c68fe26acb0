"""`stagefight plan FILE -o DIR`: compile and plan a story; write the timeline, story, BVH and a summary."""

from __future__ import annotations

import argparse
import sys

from . import options


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("plan", help="compile and plan a story (timeline, BVH per character, summary)",
                       description="Compile a .story file and plan every character's actions by min-max search.")
    p.add_argument("file", help="the .story file")
    p.add_argument("-o", "--out", default="out", help="output folder (default: out)")
    p.add_argument("--jobs", type=options.jobs, default=None, help="worker processes for independent groups (default: all cores)")
    p.add_argument("--depth", type=options.depth, default=None, help="override every character's intelligence (tree depth)")
    p.add_argument("--folded", action="store_true", help="plan with the baseline objective of [1] (for comparisons)")
    p.add_argument("--takes", type=options.takes, default=None, metavar="N",
                   help="plan N takes (seeds derived from the story's) in parallel and keep the one that keeps the "
                        "most directions, then lands the most blows (1 to 64)")
    p.add_argument("--exact", action="store_true",
                   help="search every variant at every ply (slower; by default far plies take one clip per kind)")
    add_usd_options(p)
    options.add_scheduler(p)
    p.set_defaults(run=options.on_scheduler(run))


def add_usd_options(p: argparse.ArgumentParser) -> None:
    """``--usd FORMAT`` and ``--no-usd`` (``plan`` and ``render``; docs/rendering.md, "OpenUSD")."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--usd", choices=("usdc", "usda"), default=None, metavar="FORMAT",
                   help="write scene.usdc (binary, the default when the usd extra is installed) or scene.usda "
                        "(text); asking for it without the extra is an error")
    g.add_argument("--no-usd", action="store_true", help="skip the OpenUSD export")


def usd_choice(args: argparse.Namespace) -> tuple[str | None, str | None]:
    """The USD format to write (None: none) and the note to print once when it is skipped for want of the extra;
    ``--usd`` without the extra is refused here, before any work (exit 2)."""
    from runtime.render.usd import choose_format

    return choose_format(args.usd, args.no_usd)


def run(args: argparse.Namespace) -> int:
    from runtime.planner import TICKS_PER_SECOND, SearchLimits, plan_story
    from runtime.progress import ProgressBar

    from .common import compile_story, summary, takes_lines, timer, write_plan

    from .outputs import check_output_dir, locked, plan_names

    usd, usd_note = usd_choice(args)
    story = compile_story(args.file)
    out = check_output_dir(args.out, [*plan_names((c.name for c in story.characters), takes=bool(args.takes)),
                                      *usd_names(usd)], [args.file])
    with locked(out):
        from runtime.motion.libraries import load_libraries
        libs = load_libraries(c.library for c in story.characters)
        t0 = timer()
        limits = SearchLimits(depth=args.depth, exact=args.exact, folded=args.folded)
        rows = []
        if args.takes:
            story, timeline, rows = plan_takes(story, libs, args.takes, limits=limits, jobs=args.jobs)
        else:
            bar = ProgressBar(story.length * TICKS_PER_SECOND, "planning", unit="ticks")
            timeline = plan_story(story, libs, limits=limits, jobs=args.jobs or None, progress=bar)
            bar.close()
        seconds = timer() - t0
        write_plan(timeline, story, out, timings={"planning_seconds": round(seconds, 3),
                                                  "real_time_factor": round(seconds / max(story.length, 1e-9), 4)})
        if rows:
            from runtime.files import atomic_write_text
            from runtime.render.report import takes_json

            atomic_write_text(out / "takes.json", takes_json(rows))
        else:
            (out / "takes.json").unlink(missing_ok=True)  # an earlier --takes run's: not this plan's
        from runtime.render.pipeline import DEFAULT_SIZE
        from runtime.render.usd import write_usd
        from runtime.timeline import Timeline

        # from the files just written (float32 arrays), as render draws and exports them: the same scene.usdc
        usd_path = write_usd(Timeline.load(out / "timeline.json"), out, usd, aspect=DEFAULT_SIZE[0] / DEFAULT_SIZE[1])
    print(summary(timeline, seconds))
    if rows:
        print("\n".join(takes_lines(rows)))
    print(f"wrote {out / 'timeline.json'}, {out / 'story.json'}, {len(timeline.characters)} BVH files"
          f"{f' and {usd_path.name}' if usd_path else ''} in {out}/")
    if usd_note:
        print(usd_note, file=sys.stderr)
    return 0


def usd_names(fmt: str | None) -> list[str]:
    """The USD file a run writes (none, or ``scene.usdc`` / ``scene.usda``), for ``check_output_dir``."""
    from runtime.render.usd import file_name

    return [file_name(fmt)] if fmt else []


def plan_takes(story, libs, takes: int, *, limits, jobs: int | None, progress: bool = True):  # type: ignore[no-untyped-def]
    """``--takes N``: the kept take's story (its seed) and timeline, and every take's row for the summary,
    ``takes.json`` and the report."""
    from dataclasses import asdict

    from runtime.planner.takes import plan_takes as plan_all
    from runtime.progress import ProgressBar
    from runtime.render.report import TakeRow

    bar = ProgressBar(takes, f"planning {takes} takes", unit="takes", enabled=progress)
    timeline, kept, scores = plan_all(story, libs, takes, limits=limits, jobs=jobs, progress=bar)
    bar.close()
    return kept, timeline, [TakeRow(**asdict(s)) for s in scores]
