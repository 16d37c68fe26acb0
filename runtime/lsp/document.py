"""One open story as the language server sees it: its problems, its names, the node at a place.

``analyse(text, filename, catalog)`` compiles the text with ``compiler.driver.compile_source``
(the compiler's errors and warnings, exactly as ``stagefight check`` prints them) and reads it a
second time with ``dsl.parser.parse_partial`` and the resolver, which keep every line that parses
and every name that resolves even when other lines are broken: completion, hover and definition
work in a story with errors, as one being typed always has.

Positions here are 0-based lines and 0-based columns counted in characters (code points) of the
text as the editor sent it; ``runtime.lsp.server`` converts them to the editor's units (UTF-16 by
default).  The compiler's ``Span`` is 1-based and counts in the normalised text (no byte order
mark), so the first line shifts by one column when the text had one.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any, Literal

from compiler.diagnostics import Diagnostics
from compiler.directions import Member, Resolved
from compiler.driver import compile_source
from compiler.libraries import LibraryCatalog
from compiler.ranges import check_ranges
from compiler.resolve import resolve
from dsl import ast
from dsl.errors import Span, StagefightError, StoryError, StoryErrors
from dsl.parser import normalise, parse_partial

_SUGGESTION = re.compile(r'did you mean "([^"]+)"\?')
_ELSEWHERE = re.compile(r"\b(?:defined|first|set|is) on line (\d+)\b")
"""The compiler's hints that point at another line: ``defined on line 12``, ``the first is on line 3``."""


@dataclass(frozen=True, order=True)
class Position:
    line: int
    """0-based."""
    character: int
    """0-based, in code points."""


@dataclass(frozen=True)
class TextRange:
    start: Position
    end: Position


@dataclass(frozen=True)
class Problem:
    """An error or warning of the compiler, placed in the editor's text."""

    severity: Literal["error", "warning"]
    message: str
    hint: str | None
    range: TextRange
    kind: str
    """The error's class (``UnknownNameError``), the diagnostic's code."""
    suggestion: str | None = None
    """The ``did you mean "X"?`` of the hint: the quick fix's replacement."""
    related_line: int | None = None
    """0-based: the other line the hint names (where a name was first defined), if any."""


@dataclass(frozen=True)
class Leaf:
    """A name, word or action phrase of the story, and the construct it is written in."""

    node: Any
    """``ast.Name``, ``ast.Word``, ``ast.ActionWords`` or ``ast.HexColour``."""
    parent: Any
    """The nearest construct around it (a ``CastMember``, a beat's clause, a ``TableRow``)."""
    beat: Any = None
    """The beat or block item the leaf is in, when it is in one (for the subject's library)."""


@dataclass
class Document:
    """The analysis of one version of a story's text."""

    text: str
    """As the editor sent it."""
    source: str
    """Normalised, as the compiler reads it."""
    filename: str
    bom: bool
    story: ast.Story
    resolved: Resolved | None
    """None when the partial story could not be resolved at all (a number out of range)."""
    problems: list[Problem]
    catalog: LibraryCatalog
    leaves: list[Leaf] = field(default_factory=list)

    # ---- places ---------------------------------------------------------

    def range_of(self, span: Span) -> TextRange:
        """The editor's range of a compiler ``Span`` (never empty: a caret is one character)."""
        start = self.position_of(span.line, span.column)
        end = self.position_of(span.end_line, span.end_column)
        if end <= start:
            end = Position(start.line, start.character + 1)
        return TextRange(start, end)

    def position_of(self, line: int, column: int) -> Position:
        shift = 1 if self.bom and line == 1 else 0
        return Position(max(0, line - 1), max(0, column - 1 + shift))

    def contains(self, span: Span, pos: Position) -> bool:
        r = self.range_of(span)
        return r.start <= pos < r.end or pos == r.end  # the cursor just after a word is on it

    def text_of(self, span: Span) -> str:
        """The source text a span covers (whole lines between its ends)."""
        lines = self.source.split("\n")
        if span.line == span.end_line:
            return lines[span.line - 1][span.column - 1:span.end_column - 1]
        return "\n".join(lines[span.line - 1:span.end_line])

    def line(self, number: int) -> str:
        """Line ``number`` (0-based) of the text, without its end."""
        lines = self.source.split("\n")
        return lines[number] if 0 <= number < len(lines) else ""

    def leaf_at(self, pos: Position) -> Leaf | None:
        """The innermost name, word or action phrase at ``pos``."""
        best: Leaf | None = None
        for leaf in self.leaves:
            if self.contains(leaf.node.span, pos):
                if best is None or _width(leaf.node.span) < _width(best.node.span):
                    best = leaf
        return best

    # ---- names ----------------------------------------------------------

    def member(self, name: str) -> Member | None:
        if self.resolved is None:
            return None
        return next((m for m in self.resolved.members if m.name == name), None)

    def characters(self) -> list[str]:
        names = [cm.name.text for cm in self.story.cast]
        if self.resolved is not None:
            names += [m.name for m in self.resolved.members]
        return list(dict.fromkeys(names))

    def props(self) -> list[ast.PropDef]:
        return list(self.story.props)

    def crowds(self) -> list[ast.CrowdDef]:
        return list(self.story.crowds)

    def defined_styles(self) -> dict[str, ast.StyleDef]:
        out: dict[str, ast.StyleDef] = {}
        for d in self.story.styles:
            out.setdefault(d.name.text, d)
        return out

    def teams(self) -> list[str]:
        return list(dict.fromkeys(cm.team.text for cm in self.story.cast if cm.team is not None))

    def default_library(self) -> str | None:
        if self.resolved is not None:
            return self.resolved.default_library
        for entry in self.story.title_page:
            if entry.key == "motions" and isinstance(entry.value, ast.Word):
                return entry.value.text
        return None

    def library_of(self, name: str | None) -> str | None:
        """The motion library of a character, or of a crowd's first fighter; else the story's."""
        if name is not None:
            m = self.member(name)
            if m is not None:
                return m.library
            if self.resolved is not None:
                crowd = next((m for m in self.resolved.members if m.crowd == name), None)
                if crowd is not None:
                    return crowd.library
        return self.default_library()


def _width(span: Span) -> tuple[int, int]:
    return (span.end_line - span.line, span.end_column - span.column)


def analyse(text: str, filename: str, catalog: LibraryCatalog) -> Document:
    """Compile ``text`` and index its names; never raises for anything in the text."""
    source = normalise(text)
    story, _ = parse_partial(source, filename)
    doc = Document(text=text, source=source, filename=filename, bom=text.startswith("\ufeff"),
                   story=story, resolved=None, problems=[], catalog=catalog)
    doc.problems = _problems(doc, source, filename, catalog)
    doc.resolved = _resolve(story, catalog)
    doc.leaves = list(_leaves(story))
    return doc


def _problems(doc: Document, source: str, filename: str, catalog: LibraryCatalog) -> list[Problem]:
    try:
        result = compile_source(source, filename, catalog=catalog)
        found: list[StagefightError] = [*result.warnings]
    except StoryErrors as e:
        found = [*e.errors, *e.warnings]
    except StagefightError as e:  # not the text: a library it names is missing or broken
        found = [e]
    except Exception as e:  # a bug of ours: said once, at the top, and the server carries on
        found = [StagefightError(f"internal error: {type(e).__name__}: {e} (this is a bug in "
                                 "stagefight; please report it with the story)")]
    out = []
    for p in found:
        span = p.span if isinstance(p, StoryError) else None
        where = doc.range_of(span) if span is not None else TextRange(Position(0, 0), Position(0, 1))
        hint = p.hint
        m = _SUGGESTION.search(hint or "")
        other = _ELSEWHERE.search(hint or "")
        out.append(Problem(
            severity="warning" if p.severity == "warning" else "error",
            message=p.message + (f"\n{hint}" if hint else ""), hint=hint, range=where,
            kind=type(p).__name__, suggestion=m.group(1) if m else None,
            related_line=int(other.group(1)) - 1 if other else None,
        ))
    out.sort(key=lambda p: (p.range.start, p.message))
    return out


def _resolve(story: ast.Story, catalog: LibraryCatalog) -> Resolved | None:
    """The resolved partial story (styles folded, characters with their libraries), as far as it
    resolves; None when a number is out of range (the compiler stops there too) or it cannot."""
    diag = Diagnostics()
    check_ranges(story, diag)
    if diag.errors:
        return None
    try:
        return resolve(story, catalog, diag)
    except Exception:  # the compile above has reported what is wrong; hover and completion go without
        return None


_LEAF_TYPES = (ast.Name, ast.Word, ast.ActionWords, ast.HexColour)
_BEAT_TYPES = (ast.Beat, ast.CastMember, ast.TableRow, ast.CrowdPairs, ast.PropDef, ast.StyleDef)


def _leaves(node: Any, parent: Any = None, beat: Any = None):  # type: ignore[no-untyped-def]
    """Every leaf of the tree, walked generically (a new beat's nodes are found without a change)."""
    if isinstance(node, _LEAF_TYPES):
        yield Leaf(node, parent, beat)
        return
    if isinstance(node, tuple):
        for item in node:
            yield from _leaves(item, parent, beat)
        return
    if not is_dataclass(node) or isinstance(node, Span):
        return
    if isinstance(node, _BEAT_TYPES):
        beat = node
    for f in fields(node):
        if f.name != "span":
            yield from _leaves(getattr(node, f.name), node, beat)


def subject_names(beat: Any) -> list[str]:
    """The names a beat (or block item) is about, first one first."""
    out: list[str] = []
    for leaf in _leaves(beat):
        if isinstance(leaf.node, ast.Name):
            out.append(leaf.node.text)
    return out


__all__ = ["analyse", "Document", "Problem", "Position", "TextRange", "Leaf", "subject_names"]
