"""The compiler's front door: read a story, parse it, run the passes, report every error.

::

    compile_source(text, filename="<story>", *, catalog) -> CompileResult
    compile_file(path, *, catalog) -> CompileResult

Both raise ``dsl.errors.StoryErrors`` with every error of the file in source
order (warnings found so far ride along in ``.warnings``).  The passes are
``resolve`` (names, styles, libraries, action tags, beat times), ``validate``
(what may not be asked, and warnings) and ``lower`` (the compiled terms).  The
compiler only knows motion libraries through the ``LibraryCatalog`` protocol
(``compiler.libraries``), which the caller passes in: the command line passes
the motion store's (``runtime.commands.catalog``), the compiler's tests a small
fake (``tests.catalogs``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from dsl.errors import (
    NameKind, Span, StoryError, StoryErrors, StoryFileError, StoryWarning, UnknownNameError,
)
from dsl.parser import capped, normalise, parse_partial

from .compiled import CompiledStory
from .diagnostics import Diagnostics
from .libraries import LibraryCatalog
from .lower import lower
from .ranges import check_ranges
from .resolve import resolve
from .validate import validate

MAX_FILE_BYTES = 64 * 1024 * 1024
"""Larger files are refused before reading (a story is a few kilobytes)."""

DEFINED_ON_THEIR_OWN_LINES: frozenset[NameKind] = frozenset({"character", "crowd", "style"})
"""Names that a line of the story defines (a CAST line, a CROWD or a STYLE header)."""


@dataclass
class CompileResult:
    story: CompiledStory
    warnings: list[StoryWarning] = field(default_factory=list)


def compile_source(text: str, filename: str = "<story>", *, catalog: LibraryCatalog) -> CompileResult:
    """Compile the text of a story; raises ``StoryErrors`` listing every error in source order."""
    source = normalise(text)
    story, syntax_errors = parse_partial(source, filename)
    diag = Diagnostics()
    check_ranges(story, diag)
    if diag.errors:  # no stage after this one computes with a number out of range
        _raise(syntax_errors + list(diag.errors), sorted(diag.warnings, key=lambda w: w.sort_key()),
               filename, source)
    resolved = resolve(story, catalog, diag)
    validate(story, resolved, diag, complete=not diag.errors and not syntax_errors)
    errors = list(diag.errors)
    if syntax_errors:
        errors = [e for e in errors if not _maybe_defined_on_a_broken_line(e)]
    errors = syntax_errors + errors
    warnings = sorted(diag.warnings, key=lambda w: w.sort_key())
    if errors:
        _raise(errors, warnings, filename, source)
    for w in warnings:
        w.located(filename=filename, source=source)
    return CompileResult(lower(resolved), warnings)


def _raise(errors: list[StoryError], warnings: list[StoryWarning], filename: str, source: str) -> None:
    for e in [*errors, *warnings]:
        e.located(filename=filename, source=source)
    errors = sorted(errors, key=lambda e: e.sort_key())
    # the count said truthfully, as the parser's own cap says it (issue 16): how many more, and where
    errors = capped(errors, filename=filename, source=source)
    raise StoryErrors(errors, warnings)


def _maybe_defined_on_a_broken_line(e: StoryError) -> bool:
    """An unknown character, crowd or style, when some line is broken: it may be that line that
    defines it, and that line's syntax error says enough."""
    return isinstance(e, UnknownNameError) and e.what in DEFINED_ON_THEIR_OWN_LINES


def compile_file(path: str | os.PathLike[str], *, catalog: LibraryCatalog) -> CompileResult:
    """Read and compile a ``.story`` file; unreadable files raise ``StoryErrors`` too, never ``OSError``."""
    return compile_source(read_story(path), str(path), catalog=catalog)


def read_story(path: str | os.PathLike[str]) -> str:
    """The text of a story file, or ``StoryErrors`` saying in plain words why it cannot be read."""
    name = str(path)
    p = Path(path)

    def refuse(message: str, hint: str | None = None, span: Span | None = None, source: str | None = None) -> StoryErrors:
        return StoryErrors([StoryFileError(message, span=span, filename=name, source=source, hint=hint)])

    try:
        if p.is_dir():
            raise refuse("this is a folder, not a story file", hint=f"try {name.rstrip('/')}/*.story")
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise refuse(f"this file is {size / 2**20:.0f} MB; a story is a small text file")
        data = p.read_bytes()
    except FileNotFoundError:
        raise refuse("no such file") from None
    except PermissionError:
        raise refuse("permission denied: the file cannot be read") from None
    except OSError as e:
        raise refuse(f"cannot read the file: {e.strerror or e}") from None
    if b"\x00" in data[:8192]:
        raise refuse("this looks like a binary file, not a story (it contains NUL bytes)")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        head = data[:e.start]
        line = head.count(b"\n") + 1
        column = len(head[head.rfind(b"\n") + 1:].decode("utf-8", "replace")) + 1
        shown = data.decode("utf-8", "replace")
        raise refuse(f"this file is not UTF-8 text (byte 0x{data[e.start]:02x})",
                     hint="save the story as UTF-8 text", span=Span.point(line, column, file=name),
                     source=shown) from None


__all__ = ["compile_source", "compile_file", "read_story", "CompileResult"]
