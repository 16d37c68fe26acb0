"""The ``stagefight`` command: one front door to every stage.

This is the one module of runtime/ that reaches the dsl and the compiler; the
planner and renderer below it only ever see a ``CompiledStory``.  Each command
lives in ``runtime.commands.<name>`` with ``register(subparsers)``; nothing
heavy is imported until a command runs.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from dsl.errors import StagefightError

from . import __version__

COMMAND_MODULES = (
    "runtime.commands.check",
    "runtime.commands.motions",
    "runtime.commands.plan",
    "runtime.commands.render",
    "runtime.commands.watch",
    "runtime.commands.bench",
    "runtime.commands.experiment",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="stagefight",
        description="Fight and chase scenes from a screenplay: compile, plan, render, export.",
    )
    parser.add_argument("--version", action="version", version=f"stagefight {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    try:
        return int(args.run(args) or 0)
    except StagefightError as e:
        print(e.format(), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("stagefight: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except Exception as e:  # a bug of ours, not the user's: one line, and the traceback on request
        if os.environ.get("STAGEFIGHT_DEBUG") == "1":
            raise
        print(f"stagefight: internal error: {type(e).__name__}: {e} (this is a bug in stagefight; "
              "run again with STAGEFIGHT_DEBUG=1 for the traceback)", file=sys.stderr)
        return 3


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
