"""One error hierarchy for every stage, and the way errors are printed.

Every problem the user can cause is a ``StagefightError``.  Problems in a
``.story`` file are ``StoryError``s and carry a ``Span``; they print as::

    knockout.story:12:5: error: unknown character "BRUTEE"
        BRUTEE falls.
        ^~~~~~
    did you mean "BRUTE"?

Runtime failures (a broken BVH file, a missing renderer) have their own
branch in ``runtime.errors`` and name the file and line they concern.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Iterable, Literal, Sequence


@dataclass(frozen=True)
class Span:
    """A stretch of source text: 1-based lines and columns, end exclusive."""

    line: int
    """The first line."""
    column: int
    """The first column on that line."""
    end_line: int
    """The last line."""
    end_column: int
    """The column just past the end on the last line."""
    file: str = "<story>"
    """The file the text comes from."""

    @staticmethod
    def point(line: int, column: int, width: int = 1, file: str = "<story>") -> "Span":
        return Span(line, column, line, column + max(width, 1), file)

    def __repr__(self) -> str:
        return f"Span({self.file}:{self.line}:{self.column}-{self.end_line}:{self.end_column})"


class StagefightError(Exception):
    """Base of every error the user can cause; ``str()`` is the full message."""

    severity = "error"

    def __init__(self, message: str, *, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.hint = hint

    def format(self) -> str:
        text = f"{self.severity}: {self.message}"
        if self.hint:
            text += f"\n{self.hint}"
        return text

    def __str__(self) -> str:  # pragma: no cover - trivial
        return self.format()


class StoryError(StagefightError):
    """A problem at a place in a ``.story`` file."""

    def __init__(
        self,
        message: str,
        *,
        span: Span | None,
        filename: str | None = None,
        source: str | None = None,
        hint: str | None = None,
    ) -> None:
        super().__init__(message, hint=hint)
        self.span = span
        if filename is None:
            filename = span.file if span is not None else "<story>"
        self.filename = filename
        self.source = source

    def located(self, *, filename: str, source: str) -> "StoryError":
        """The same error, told which file it came from."""
        self.filename = filename
        self.source = source
        return self

    def format(self) -> str:
        where = self.filename
        if self.span is not None:
            where += f":{self.span.line}:{self.span.column}"
        text = f"{where}: {self.severity}: {self.message}"
        if self.span is not None and self.source is not None:
            shown = _source_line(self.source, self.span.line)
            if shown is not None:
                width = 1
                if self.span.end_line == self.span.line:
                    width = max(1, self.span.end_column - self.span.column)
                text += "\n" + _caret_lines(shown, self.span.column, width)
        if self.hint:
            text += f"\n{self.hint}"
        return text

    def sort_key(self) -> tuple[str, int, int]:
        if self.span is None:
            return (self.filename, 0, 0)
        return (self.filename, self.span.line, self.span.column)


_SHOWN_WIDTH = 100
"""Long source lines are shown as a window of about this many characters around the caret."""


def _source_line(source: str, number: int) -> str | None:
    """Line ``number`` (1-based) of ``source`` without scanning more of it than needed."""
    if number < 1:
        return None
    start = 0
    for _ in range(number - 1):
        start = source.find("\n", start)
        if start < 0:
            return None
        start += 1
    end = source.find("\n", start)
    return source[start:] if end < 0 else source[start:end]


def _printable(ch: str) -> str:
    """One column per character: tabs and control characters are shown as spaces and marks."""
    if ch == "\t":
        return " "
    if ch.isprintable():
        return ch
    return "\ufffd"


def _caret_lines(line: str, column: int, width: int) -> str:
    """The source line and a caret under ``column`` (1-based), ``width`` characters wide."""
    line = line.rstrip("\r")
    column = max(1, min(column, len(line) + 1))
    width = max(1, min(width, len(line) - column + 1))
    left = 0
    if len(line) > _SHOWN_WIDTH:
        left = max(0, min(column - 1 - _SHOWN_WIDTH // 3, len(line) - _SHOWN_WIDTH))
    right = min(len(line), left + _SHOWN_WIDTH)
    shown = "".join(_printable(c) for c in line[left:right])
    prefix = "..." if left > 0 else ""
    suffix = "..." if right < len(line) else ""
    col = column - 1 - left + len(prefix)
    width = max(1, min(width, right - (column - 1)))
    caret = " " * col + "^" + "~" * (width - 1)
    return f"    {prefix}{shown}{suffix}\n    {caret}"


class StoryWarning(StoryError):
    """Something worth saying that does not stop the compile."""

    severity = "warning"


class StorySyntaxError(StoryError):
    """The text of a line does not follow the language (dsl/)."""


class StoryFileError(StoryError):
    """The story file cannot be read as text: missing, a folder, binary, not UTF-8."""


class StoryNameError(StoryError):
    """A name that is unknown or defined twice: a character, style, prop, crowd, library or action."""


NameKind = Literal["character", "crowd", "style", "library", "colour", "action", "verb"]
"""What an unknown name would name."""


class UnknownNameError(StoryNameError):
    """A name the story uses but never defines (``did you mean ...?`` when one is near)."""

    def __init__(
        self,
        message: str,
        *,
        span: Span | None,
        filename: str | None = None,
        source: str | None = None,
        hint: str | None = None,
        what: NameKind | None = None,
    ) -> None:
        super().__init__(message, span=span, filename=filename, source=source, hint=hint)
        self.what = what
        """What the name would name (None when it could be one of several things)."""


class DuplicateNameError(StoryNameError):
    """A name defined twice."""


class StoryValidationError(StoryError):
    """Well-formed and resolved, but impossible: a character fighting itself, time going backwards, ..."""


def nearest(word: str, choices: Iterable[str], *, cutoff: float = 0.6) -> str | None:
    """The choice nearest to ``word`` (ignoring case when nothing matches as written), or None."""
    pool = sorted(set(choices))
    found = difflib.get_close_matches(word, pool, n=1, cutoff=cutoff)
    if not found:
        lowered: dict[str, str] = {}
        for c in pool:
            lowered.setdefault(c.lower(), c)
        found = [lowered[m] for m in difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=cutoff)]
    return found[0] if found else None


def did_you_mean(word: str, choices: Iterable[str], *, cutoff: float = 0.6) -> str | None:
    """``'did you mean "X"?'`` for the nearest choice, or None when none is near."""
    found = nearest(word, choices, cutoff=cutoff)
    return f'did you mean "{found}"?' if found else None


class StoryErrors(StagefightError):
    """Several errors of one run, reported together (in source order)."""

    def __init__(self, errors: Sequence[StoryError], warnings: Sequence[StoryWarning] = ()) -> None:
        count = len(errors)
        super().__init__(f"{count} error" if count == 1 else f"{count} errors")
        self.errors = list(errors)
        # Warnings found before the errors stopped the compile (not part of ``format``).
        self.warnings = list(warnings)

    def format(self) -> str:
        return "\n".join(e.format() for e in self.errors)
