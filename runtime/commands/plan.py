"""`stagefight plan FILE -o DIR`: compile and plan a story; write the timeline, story, BVH and a summary."""

from __future__ import annotations

import argparse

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
    options.add_scheduler(p)
    p.set_defaults(run=options.on_scheduler(run))


def run(args: argparse.Namespace) -> int:
    from runtime.planner import TICKS_PER_SECOND, SearchLimits, plan_story
    from runtime.progress import ProgressBar

    from .common import compile_story, summary, takes_lines, timer, write_plan

    from .outputs import check_output_dir, locked, plan_names

    story = compile_story(args.file)
    out = check_output_dir(args.out, plan_names((c.name for c in story.characters), takes=bool(args.takes)),
                           [args.file])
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
    print(summary(timeline, seconds))
    if rows:
        print("\n".join(takes_lines(rows)))
    print(f"wrote {out / 'timeline.json'}, {out / 'story.json'} and {len(timeline.characters)} BVH files in {out}/")
    return 0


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
