"""`stagefight experiment NAME`: rerun one of the paper's claims (or all of them) and report the numbers.

NAME is ``intelligence``, ``chase``, ``path``, ``pruning``, ``cost`` or ``all``.
The table goes to stdout (or, with ``--json``, the numbers as JSON and
nothing else), progress to stderr, and the plot (with the CSV, Markdown and
JSON of the table) to ``-o DIR``; ``all`` also writes ``DIR/index.html``.
The experiments themselves live in ``runtime/experiments/``.
"""

from __future__ import annotations

import argparse
import json
import shlex
from pathlib import Path

from compiler.compiled import CompiledStory

from . import options

CHOICES = ("intelligence", "chase", "path", "pruning", "cost", "all")
STORIES = Path(__file__).resolve().parents[2] / "stories"


def project_story(stem: str) -> CompiledStory:
    """The compiled ``stories/STEM.story`` (the experiments plan the project's own stories)."""
    from .common import compile_story

    return compile_story(str(STORIES / f"{stem}.story"), quiet=True)


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "experiment", help="rerun a claim of the paper: intelligence, chase, path, pruning, cost, or all",
        description="Plan the project's stories many times to check a claim of the paper, and report the numbers: "
                    "a table on stdout, a plot (PNG) and the table (CSV, Markdown, JSON) in DIR. "
                    "Sizes: see docs/results.md (--quick: a smaller run of each).")
    p.add_argument("name", choices=CHOICES, metavar="NAME", help="intelligence, chase, path, pruning, cost or all")
    p.add_argument("--seeds", type=options.count, default=None, metavar="N", help="seeds per configuration (default: per experiment)")
    p.add_argument("--quick", action="store_true", help="smaller sizes (fewer seeds, shorter scenes)")
    p.add_argument("--exact", action="store_true",
                   help="search every variant at every ply (the paper's full tree; chase and pruning, slower)")
    p.add_argument("--json", action="store_true", help="print the numbers as JSON instead of the table")
    p.add_argument("-o", "--out", default="out/experiments", metavar="DIR",
                   help="where the plots and tables go (default: out/experiments)")
    p.add_argument("--jobs", type=options.jobs, default=None, metavar="N", help="worker processes (default: all cores)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    options.add_scheduler(p)
    p.set_defaults(run=options.on_scheduler(run))


def run(args: argparse.Namespace) -> int:
    from runtime.errors import RuntimeFailure
    from runtime.experiments import NAMES
    from runtime.experiments.runner import report_text, run_all, run_experiment, write_result
    from runtime.progress import line_printer

    if args.seeds is not None and args.seeds < 1:
        raise RuntimeFailure("--seeds must be at least 1")
    jobs = args.jobs or None
    if args.name == "all":
        progress = None if args.quiet else line_printer("all")
        results = run_all(args.out, stories=project_story, seeds=args.seeds, quick=args.quick, jobs=jobs, progress=progress,
                          command=command_line(args), exact=args.exact)
        if args.json:
            print(json.dumps({r.name: r.payload() for r in results}, indent=1))
        else:
            for r in results:
                print(report_text(r))
                print()
            print(f"wrote the tables, plots and {args.out}/index.html")
        return 0
    assert args.name in NAMES
    progress = None if args.quiet else line_printer(args.name)
    result = run_experiment(args.name, stories=project_story, seeds=args.seeds, quick=args.quick, jobs=jobs, progress=progress,
                            exact=args.exact)
    paths = write_result(result, args.out)
    if args.json:
        print(json.dumps(result.payload(), indent=1))
    else:
        print(report_text(result))
        print(f"wrote {', '.join(str(p) for p in paths)}")
    return 0


def command_line(args: argparse.Namespace) -> str:
    """The command that reproduces this run, for the results page."""
    words = ["stagefight", "experiment", args.name]
    if args.quick:
        words.append("--quick")
    if args.exact:
        words.append("--exact")
    if args.seeds is not None:
        words += ["--seeds", str(args.seeds)]
    words += ["-o", args.out]
    return shlex.join(words)
