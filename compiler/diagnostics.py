"""Collecting the errors and warnings of a compile, one problem per construct.

A pass handles each construct (a CAST line, a beat) inside ``diag.guard()``:
the first problem of that construct is raised with ``fail`` and recorded, and
the pass goes on with the next one, so one run reports every broken construct.
"""

from __future__ import annotations

from contextlib import contextmanager
from typing import Any, Iterator, NoReturn

from dsl.errors import NameKind, Span, StoryError, StoryValidationError, StoryWarning, UnknownNameError


def fail(message: str, node: Any, *, hint: str | None = None, kind: type[StoryError] = StoryValidationError) -> NoReturn:
    """Raise ``kind`` at ``node`` (anything with a ``span``, or a ``Span``)."""
    span = node if isinstance(node, Span) or node is None else node.span
    raise kind(message, span=span, hint=hint)


def fail_unknown(what: NameKind | None, message: str, node: Any, *, hint: str | None = None) -> NoReturn:
    """Raise an ``UnknownNameError`` at ``node`` about a name of the kind ``what``."""
    span = node if isinstance(node, Span) or node is None else node.span
    raise UnknownNameError(message, span=span, hint=hint, what=what)


class Skip(Exception):
    """Stop handling this construct quietly: an error reported elsewhere already explains it."""


class Diagnostics:
    """The errors and warnings found so far."""

    def __init__(self) -> None:
        self.errors: list[StoryError] = []
        self.warnings: list[StoryWarning] = []

    @contextmanager
    def guard(self) -> Iterator[None]:
        """Record a ``StoryError`` raised inside, and carry on after the block."""
        try:
            yield
        except StoryError as e:
            self.errors.append(e)
        except Skip:
            pass

    def error(self, message: str, node: Any, *, hint: str | None = None,
              kind: type[StoryError] = StoryValidationError) -> None:
        span = node if isinstance(node, Span) or node is None else node.span
        self.errors.append(kind(message, span=span, hint=hint))

    def warn(self, message: str, node: Any, *, hint: str | None = None) -> None:
        span = node if isinstance(node, Span) or node is None else node.span
        self.warnings.append(StoryWarning(message, span=span, hint=hint))
