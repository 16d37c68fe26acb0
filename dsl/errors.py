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
from typing import Iterable, Sequence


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

    @staticmethod
    def point(line: int, column: int, width: int = 1) -> "Span":
        return Span(line, column, line, column + max(width, 1))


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
        filename: str = "<story>",
        source: str | None = None,
        hint: str | None = None,
    ) -> None:
        super().__init__(message, hint=hint)
        self.span = span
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
            lines = self.source.splitlines()
            if 1 <= self.span.line <= len(lines):
                shown = lines[self.span.line - 1].replace("\t", " ")
                width = 1
                if self.span.end_line == self.span.line:
                    width = max(1, self.span.end_column - self.span.column)
                width = max(1, min(width, len(shown) - self.span.column + 1))
                caret = " " * (self.span.column - 1) + "^" + "~" * (width - 1)
                text += f"\n    {shown}\n    {caret}"
        if self.hint:
            text += f"\n{self.hint}"
        return text


class StoryWarning(StoryError):
    """Something worth saying that does not stop the compile."""

    severity = "warning"


def did_you_mean(word: str, choices: Iterable[str], *, cutoff: float = 0.6) -> str | None:
    """``'did you mean "X"?'`` for the nearest choice, or None when none is near."""
    pool = sorted(set(choices))
    found = difflib.get_close_matches(word, pool, n=1, cutoff=cutoff)
    if not found:
        lowered = {c.lower(): c for c in pool}
        found = [lowered[m] for m in difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=cutoff)]
    return f'did you mean "{found[0]}"?' if found else None


class StoryErrors(StagefightError):
    """Several errors of one run, reported together (in source order)."""

    def __init__(self, errors: Sequence[StoryError]) -> None:
        super().__init__(f"{len(errors)} error(s)")
        self.errors = list(errors)

    def format(self) -> str:
        return "\n".join(e.format() for e in self.errors)
