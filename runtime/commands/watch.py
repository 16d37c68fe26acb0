"""`stagefight watch FILE -o DIR`: re-compile, re-plan and re-render a preview whenever the story is saved.

Errors in the story are printed in the usual form and the watch goes on; the
report page reloads itself when a new render lands.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from dsl.errors import StagefightError
from runtime.errors import RuntimeFailure

from . import options


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("watch", help="re-render a preview of a story whenever it is saved",
                       description="Watch a .story file: on every save, compile, plan and render a preview into DIR. "
                                   "Errors are printed and the watch continues. Stop with Ctrl-C.")
    p.add_argument("file", help="the .story file")
    p.add_argument("-o", "--out", default="out/preview", metavar="DIR", help="output folder (default: out/preview)")
    p.add_argument("--size", default="960x540", metavar="WxH", help="full size; the preview is half of it")
    p.add_argument("--depth", type=options.depth, default=None, metavar="N", help="plan every character at this depth")
    p.add_argument("--interval", type=options.interval, default=0.5, metavar="S", help="seconds between checks (default 0.5)")
    p.add_argument("--once", action="store_true", help="render once and stop (for scripts and tests)")
    p.set_defaults(run=run)


def _stamp(path: Path) -> tuple[float, int] | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime, st.st_size)


def run(args: argparse.Namespace) -> int:
    from runtime.render import parse_size

    from .render import render_story

    path = Path(args.file)
    out = Path(args.out)
    size = parse_size(args.size)
    seen: tuple[float, int] | None = None
    if path.is_dir():
        raise RuntimeFailure(f"{path}: is a folder, not a .story file")
    if args.once and not path.is_file():
        raise RuntimeFailure(f"{path}: no such file")
    print(f"watching {path} (Ctrl-C to stop); previews go to {out}/", file=sys.stderr)
    while True:
        stamp = _stamp(path)
        if stamp is not None and stamp != seen:
            seen = stamp
            started = time.perf_counter()
            failed = True
            try:
                result = render_story(str(path), out, size=size, jobs=None, preview=True, depth=args.depth,
                                      progress=True, glb=False, live_report=True)
                print(f"rendered in {time.perf_counter() - started:.1f} s: {result.report}", file=sys.stderr)
                failed = False
            except StagefightError as e:
                print(e.format(), file=sys.stderr)
            except Exception as e:  # a watch must outlive any one bad edit
                print(f"stagefight: could not render this version ({type(e).__name__}: {e})", file=sys.stderr)
            if args.once:
                return 2 if failed else 0
        elif stamp is None and seen is not None:
            print(f"{path}: missing; waiting for it to come back", file=sys.stderr)
            seen = None
        time.sleep(args.interval)
