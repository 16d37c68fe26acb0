"""`stagefight check` and `stagefight compile`: a story's problems, and its compiled JSON.

``check FILE...`` compiles each file and prints its errors and warnings (each
as ``file:line:column: error: ...``, the line and a caret) on stderr and one
``ok`` line per good file on stdout.  ``compile FILE [-o OUT.json]`` writes the
compiled story's JSON to stdout or to OUT.json.  Both exit 0 when there are no
errors and 2 when there are; neither ever shows a Python traceback for a bad
story (an internal failure prints one line and exits 3).
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import TextIO

from dsl.errors import StagefightError

EXIT_OK = 0
EXIT_ERRORS = 2
EXIT_INTERNAL = 3
MAX_SHOWN = 50
"""Problems printed per file; the rest are counted."""


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    check = sub.add_parser(
        "check", help="report a story's errors and warnings",
        description="Compile each story and report its errors and warnings. Exit status 0 when no file "
                    "has errors, 2 otherwise.",
    )
    check.add_argument("files", nargs="+", metavar="FILE", help="a .story file")
    check.add_argument("--strict", action="store_true", help="count warnings as errors")
    check.add_argument("-q", "--quiet", action="store_true", help="print problems only, no 'ok' lines")
    check.set_defaults(run=run_check)

    comp = sub.add_parser(
        "compile", help="compile a story into its JSON (the runtime's input)",
        description="Compile a story and write the compiled story as JSON (sorted keys, floats to 6 "
                    "decimals), to stdout or to OUT.json. Warnings go to stderr. Exit status 2 on errors.",
    )
    comp.add_argument("file", metavar="FILE", help="a .story file")
    comp.add_argument("-o", "--output", metavar="OUT.json", help="write here instead of stdout")
    comp.set_defaults(run=run_compile)


def write(stream: TextIO, text: str) -> None:
    """Print ``text``, replacing what the terminal's encoding cannot show."""
    try:
        stream.write(text + "\n")
    except UnicodeEncodeError:
        encoding = getattr(stream, "encoding", None) or "ascii"
        stream.write(text.encode(encoding, "backslashreplace").decode(encoding) + "\n")


def _compile(path: str):  # type: ignore[no-untyped-def]
    """(result, problems): the CompileResult or None, and the StoryErrors/warnings to print."""
    from compiler.driver import compile_file
    from dsl.errors import StoryErrors

    from .catalog import default_catalog

    try:
        result = compile_file(path, catalog=default_catalog())
    except StoryErrors as e:
        return None, e.errors, e.warnings
    return result, [], result.warnings


def _internal(path: str, e: BaseException) -> int:
    write(sys.stderr, f"{path}: internal error: {type(e).__name__}: {e} (this is a bug in stagefight; "
                      "please report it with the story)")
    return EXIT_INTERNAL


def run_check(args: argparse.Namespace) -> int:
    status = EXIT_OK
    for path in args.files:
        try:
            result, errors, warnings = _compile(path)
        except StagefightError as e:  # not the story's text: a library it names is missing or broken
            write(sys.stderr, f"{path}: {e.format()}")
            status = max(status, EXIT_ERRORS)
            continue
        except Exception as e:  # a bug must not look like a traceback to an animator
            status = max(status, _internal(path, e))
            continue
        show(path, errors, warnings)
        if errors or (args.strict and warnings):
            status = max(status, EXIT_ERRORS)
        elif not args.quiet and result is not None:
            s = result.story
            parts = [_count(len(s.characters), "character"), _count(len(s.props), "prop"),
                     _count(len(s.scenes), "scene"), f"{s.length:g} s"]
            if warnings:
                parts.append(_count(len(warnings), "warning"))
            write(sys.stdout, f"{path}: ok ({', '.join(parts)})")
    return status


def show(path: str, errors: list, warnings: list) -> None:  # type: ignore[type-arg]
    """Print a file's errors and warnings in source order, at most ``MAX_SHOWN`` of them."""
    problems = sorted([*errors, *warnings], key=lambda p: p.sort_key())
    for p in problems[:MAX_SHOWN]:
        write(sys.stderr, p.format())
    if len(problems) > MAX_SHOWN:
        write(sys.stderr, f"{path}: and {_count(len(problems) - MAX_SHOWN, 'more problem')}")


def _count(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def run_compile(args: argparse.Namespace) -> int:
    path = args.file
    if args.output is not None and args.output != "-":
        from .outputs import check_output_file

        check_output_file(args.output, [path], what="compiled story")
    try:
        result, errors, warnings = _compile(path)
    except StagefightError as e:
        write(sys.stderr, f"{path}: {e.format()}")
        return EXIT_ERRORS
    except Exception as e:
        return _internal(path, e)
    show(path, errors, warnings)
    if errors or result is None:
        return EXIT_ERRORS
    text = result.story.to_json()
    if args.output is None or args.output == "-":
        buffer = getattr(sys.stdout, "buffer", None)
        if buffer is not None:  # the compiled story is UTF-8 whatever the terminal's encoding
            sys.stdout.flush()
            buffer.write(text.encode("utf-8"))
            buffer.flush()
        else:
            sys.stdout.write(text)
        return EXIT_OK
    from runtime.files import atomic_write_text

    try:
        atomic_write_text(args.output, text)
    except OSError as e:
        write(sys.stderr, f"{args.output}: error: cannot write the compiled story: {e.strerror or e}")
        return EXIT_ERRORS
    write(sys.stderr, f"{path}: compiled to {os.fspath(args.output)}")
    return EXIT_OK
