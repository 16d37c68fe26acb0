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
    "runtime.commands.lsp",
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


class Terminated(BaseException):
    """SIGTERM arrived: unwinds like Ctrl-C (every pool of workers is ended on the way out)."""


def _on_sigterm(signum: int, _frame: object) -> None:
    fanout = sys.modules.get("runtime.planner.fanout")  # loaded only if workers may be running
    if fanout is not None:
        fanout.terminate_all()
    raise Terminated(signum)


def _handle_sigterm() -> object:
    """In the main thread of the command (not when called from a thread, as some tests do); returns
    the handler it replaced, or None."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, _on_sigterm)


def _degrade_streams() -> None:
    """stdout and stderr never raise UnicodeEncodeError: what their encoding (``LC_ALL=C``,
    ``PYTHONIOENCODING=ascii``) cannot show is written as a backslash escape.  Files are always UTF-8."""
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="backslashreplace")
            except (ValueError, OSError):  # a closed or detached stream: nothing to print there anyway
                pass


def main(argv: list[str] | None = None) -> int:
    _degrade_streams()
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, or a usage error (exit 2, the option named): the code, returned
        return e.code if isinstance(e.code, int) else 2
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    previous = _handle_sigterm()
    try:
        return int(args.run(args) or 0)
    except StagefightError as e:
        print(e.format(), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("stagefight: interrupted", file=sys.stderr)
        return 130
    except Terminated:
        print("stagefight: terminated", file=sys.stderr)
        return 143
    except BrokenPipeError:
        return 0
    except Exception as e:  # a bug of ours, not the user's: one line, and the traceback on request
        if os.environ.get("STAGEFIGHT_DEBUG") == "1":
            raise
        print(f"stagefight: internal error: {type(e).__name__}: {e} (this is a bug in stagefight; "
              "run again with STAGEFIGHT_DEBUG=1 for the traceback)", file=sys.stderr)
        return 3
    finally:
        if previous is not None:
            import signal

            signal.signal(signal.SIGTERM, previous)  # type: ignore[arg-type]


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
