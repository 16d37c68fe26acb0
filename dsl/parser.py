"""Parses the text of a ``.story`` file into a ``dsl.ast.Story``, reporting every broken line.

The file is read line by line, like a screenplay:

1. The text is normalised (a UTF-8 byte order mark dropped; CRLF and CR line
   ends become LF) and split into physical lines.  ``#`` starts a comment,
   except in a colour like ``#3366ff``.
2. Physical lines are gathered into logical lines: a line continues on the
   next line when that one is indented deeper (tabs count to the next
   multiple of 8) and the line ends with a comma or "and", or is a sentence
   that ends with a full stop (a beat, a CAST line, a PROP) and has none yet.
3. Each logical line is classified by its first word and the block it is in
   (title page, a ``STYLE``/``CAST``/``TABLE``/``CROWD`` block, a scene), and
   parsed on its own with the matching start rule of ``story.lark``.  A broken
   line is reported and skipped, so all broken lines of a file are reported in
   one run.
4. The lines' nodes are assembled into a ``Story``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Any, Iterable

from lark import Lark
from lark.exceptions import UnexpectedInput, VisitError

from . import ast
from .errors import Span, StoryError, StoryErrors, StorySyntaxError, nearest
from .messages import describe_terminal, shorten, syntax_error
from .transformer import Locator, StoryTransformer

MAX_ERRORS = 50
"""Errors reported at most: the first ``MAX_ERRORS - 1`` in source order and a last one that says how many
more there are and where ("... and 250 more errors, lines 60 to 340"), so ``check`` (which shows 50
problems) never cuts the count off.  The lines after the 50th error are still parsed (up to
``MAX_COUNTED_ERRORS`` errors), so the count is true, or says which lines were not read."""

# Limits of the input (issue 16), each checked before the story is compiled, and each beyond its limit
# a located error that names it.  Ours, each far beyond any story the language is for: the shipped
# stories are under 2 KB, with lines under 100 characters, a few dozen beats and no ``like`` chain
# longer than 2.
MAX_COUNTED_ERRORS = 1_000
"""Broken lines counted at most: past these the parser stops and says which lines it did not read (a
million characters of junk in short lines would take minutes to parse line by line)."""
MAX_STORY_CHARS = 1_000_000
"""Characters in a story file at most: a million, some 10,000 beats (a 50 MB file read for minutes)."""
MAX_LINE_CHARS = 10_000
"""Characters in one logical line (a beat, a CAST line with its continuations) at most: a beat naming one
character 20,000 times (160 KB) took 192 s, every pair of names being compared; at this limit a beat
names some 1,400 characters, under a second.  A line of a 5000-digit number still gets its own error."""
MAX_BEATS = 3_600
"""Beats in a story at most, counting crowds' beats: one a second for the longest story (60 minutes)."""
MAX_LIKE_DEPTH = 100
"""Styles in one ``STYLE a, like b`` chain at most (3001 chained styles overflowed the compiler's stack)."""

TAB_WIDTH = 8

START_RULES = (
    "title_text", "seed_value", "length_value", "frame_rate_value", "motions_value",
    "style_header", "style_sentence", "cast_header", "cast_line", "prop_line",
    "table_header", "table_row", "crowd_header", "crowd_line", "scene_heading", "beat",
)

TITLE_KEYS: dict[str, ast.TitleKey] = {
    "title": "title", "author": "author", "written by": "author", "seed": "seed",
    "length": "length", "duration": "length", "frame rate": "frame_rate", "framerate": "frame_rate",
    "fps": "frame_rate", "motions": "motions", "motion": "motions", "motion library": "motions",
}
"""Title page keys (lower case, single spaces) and their aliases."""

TITLE_KEY_NAMES = {"title": "Title", "author": "Author", "seed": "Seed", "length": "Length",
                   "frame_rate": "Frame rate", "motions": "Motions"}

_TITLE_RULES: dict[str, str] = {
    "title": "title_text", "author": "title_text", "seed": "seed_value",
    "length": "length_value", "frame_rate": "frame_rate_value", "motions": "motions_value",
}

_BLOCK_ITEM_RULES = {"style": "style_sentence", "cast": "cast_line", "table": "table_row", "crowd": "crowd_line"}
_BLOCK_WORDS = {"style": "a STYLE", "cast": "the CAST", "table": "the TABLE", "crowd": "a CROWD"}

_TITLE_LINE = re.compile(r"([A-Za-z][A-Za-z ]*?)\s*:(.*)\Z", re.S)
_COLOUR_AFTER_HASH = re.compile(r"[0-9a-fA-F]{6}(?![0-9A-Za-z_])")


@lru_cache(maxsize=1)
def grammar() -> Lark:
    """The LALR parser of ``story.lark`` (built once)."""
    return Lark.open(
        "story.lark", rel_to=__file__, parser="lalr", lexer="contextual",
        start=list(START_RULES), propagate_positions=True, maybe_placeholders=False,
    )


@lru_cache(maxsize=1)
def _line_starts() -> dict[str, re.Pattern[str]]:
    """Regexps of the words that open a line of each kind, taken from the grammar itself."""
    g = grammar()

    def terminal(name: str) -> re.Pattern[str]:
        t = g.get_terminal(name)
        return re.compile(t.pattern.to_regexp())

    return {
        "heading": terminal("HEADING"),
        "style": terminal("_STYLE"),
        "cast": terminal("_CAST"),
        "prop": terminal("_PROP"),
        "table": terminal("_TABLE"),
        "crowd": terminal("_CROWD"),
    }


# --------------------------------------------------------------------------
# 1-2. Physical and logical lines


@dataclass
class _Physical:
    number: int
    """1-based line number."""
    indent: int
    """Width of the leading white space, tabs to the next multiple of 8."""
    start: int
    """Offset of the first character that is not white space."""
    end: int
    """Offset just past the last character that is neither white space nor comment."""
    comment: tuple[int, int] | None
    """Offsets of the comment, if any."""


@dataclass
class _Logical:
    first: _Physical
    lines: list[_Physical] = field(default_factory=list)

    @property
    def start(self) -> int:
        return self.first.start

    @property
    def end(self) -> int:
        return self.lines[-1].end if self.lines else self.first.end


def normalise(text: str) -> str:
    """The text as the parser and the error messages see it: no BOM, LF line ends."""
    if text.startswith("\ufeff"):
        text = text[1:]
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


def _indent_width(text: str, start: int, end: int) -> int:
    width = 0
    for ch in text[start:end]:
        width = (width // TAB_WIDTH + 1) * TAB_WIDTH if ch == "\t" else width + 1
    return width


def _physical_lines(text: str) -> Iterable[_Physical]:
    pos, number, n = 0, 1, len(text)
    while pos <= n:
        nl = text.find("\n", pos)
        line_end = n if nl < 0 else nl
        i = pos
        while i < line_end and text[i] in " \t\f\v\u00a0":
            i += 1
        comment = None
        j = text.find("#", i, line_end)
        while j >= 0:
            if j > i and _COLOUR_AFTER_HASH.match(text, j + 1):
                j = text.find("#", j + 1, line_end)
                continue
            comment = (j, line_end)
            break
        content_end = comment[0] if comment else line_end
        while content_end > i and text[content_end - 1].isspace():
            content_end -= 1
        if content_end > i:
            yield _Physical(number, _indent_width(text, pos, i), i, content_end, comment)
        if nl < 0:
            break
        pos, number = nl + 1, number + 1


def _first_word_kind(text: str, start: int) -> str | None:
    starts = _line_starts()
    for kind in ("heading", "style", "cast", "prop", "table", "crowd"):
        if starts[kind].match(text, start):
            return kind
    return None


def _is_title_or_header(text: str, line: _Physical) -> bool:
    if _first_word_kind(text, line.start) is not None:
        return True
    m = _TITLE_LINE.match(text[line.start:line.end])
    return bool(m) and _title_key(m.group(1)) is not None


def _title_key(raw: str) -> ast.TitleKey | None:
    return TITLE_KEYS.get(" ".join(raw.lower().split()))


# --------------------------------------------------------------------------
# 3. Parsing one line


class _LineParser:
    """Parses slices of one file with the shared grammar and one transformer."""

    def __init__(self, text: str, filename: str) -> None:
        self.text = text
        self.locator = Locator(text, filename)
        self.transformer = StoryTransformer(self.locator)
        self.errors: list[StoryError] = []

    def slice_of(self, line: _Logical) -> str:
        chunk = self.text[line.start:line.end]
        # Comments inside a continued line become blanks, so offsets stay true.
        for phys in [line.first, *line.lines][:-1] if line.lines else []:
            if phys.comment:
                a, b = phys.comment
                a, b = max(a, line.start) - line.start, min(b, line.end) - line.start
                if 0 <= a < b:
                    chunk = chunk[:a] + " " * (b - a) + chunk[b:]
        return chunk

    def parse(self, line: _Logical, start: str, *, chunk: str | None = None, base: int | None = None) -> Any:
        """The node of ``line`` by rule ``start``, or None after recording the error."""
        if chunk is None:
            chunk = self.slice_of(line)
        if base is None:
            base = line.start
        try:
            tree = grammar().parse(chunk, start=start)
        except UnexpectedInput as e:
            if len(self.errors) >= MAX_ERRORS:  # past what is shown: counted (and located), not worded
                self.errors.append(StorySyntaxError("not shown", span=self.locator.span(base, base + 1)))
            else:
                self.errors.append(syntax_error(e, start, chunk, base, self.locator))
            return None
        self.transformer.base = base
        try:
            return self.transformer.transform(tree)
        except VisitError as e:
            if isinstance(e.orig_exc, StoryError):
                self.errors.append(e.orig_exc)
                return None
            raise e.orig_exc from None

    def error(self, message: str, start: int, end: int, hint: str | None = None) -> None:
        self.errors.append(StorySyntaxError(message, span=self.locator.span(start, end), hint=hint))


# --------------------------------------------------------------------------
# 4. Assembling the story


@dataclass
class _Block:
    kind: str
    node: Any
    """The header's node (None when the header itself was broken)."""
    items: list[Any] = field(default_factory=list)
    lines: int = 0
    """Lines written in the block, parsed or not."""


class _Assembler:
    def __init__(self, text: str, filename: str) -> None:
        self.text = text
        self.filename = filename
        self.p = _LineParser(text, filename)
        self.title: list[ast.TitleEntry] = []
        self.styles: list[ast.StyleDef] = []
        self.cast: list[ast.CastMember] = []
        self.props: list[ast.PropDef] = []
        self.table: list[ast.TableRow] = []
        self.crowds: list[ast.CrowdDef] = []
        self.scenes: list[ast.SceneBlock] = []
        self.scene_beats: list[list[ast.Beat]] = []
        self.block: _Block | None = None
        self.stopped_at: int | None = None
        """The line the walk stopped at, past ``MAX_COUNTED_ERRORS`` errors (None: it read every line)."""

    # ---- the walk ----------------------------------------------------

    def run(self) -> ast.Story:
        lines = _physical_lines(self.text)
        pending = next(lines, None)
        while pending is not None:
            first, pending = pending, next(lines, None)
            route = self.route(first)
            logical = _Logical(first)
            while pending is not None and self.continues(logical, pending, route):
                logical.lines.append(pending)
                pending = next(lines, None)
            if len(self.p.errors) >= MAX_COUNTED_ERRORS:
                self.stopped_at = first.number
                break
            if logical.end - logical.start > MAX_LINE_CHARS:
                self.p.error(f"this line is {logical.end - logical.start:,} characters long; a line (with its "
                             f"continuations) is at most {MAX_LINE_CHARS:,}", first.start, first.start + 1,
                             hint="split it into several sentences")
                continue
            self.handle(route, logical)
        self.close_block()
        scenes = tuple(replace(s, beats=tuple(b)) for s, b in zip(self.scenes, self.scene_beats))
        return ast.Story(self.filename, tuple(self.title), tuple(self.styles), tuple(self.cast),
                         tuple(self.props), tuple(self.table), tuple(self.crowds), scenes)

    def route(self, first: _Physical) -> tuple[Any, ...]:
        """What kind of line ``first`` opens, given the block and scene it is in."""
        kind = _first_word_kind(self.text, first.start)
        if first.indent > 0 and self.block is not None and kind is None:
            return ("item",)
        if kind is not None:
            return ("header", kind)
        m = _TITLE_LINE.match(self.text[first.start:first.end])
        key = _title_key(m.group(1)) if m else None
        if key is not None:
            return ("title", key, m)
        if self.block is not None and not self.scenes:
            # Before the first scene an unindented line still belongs to the open block.
            return ("item",)
        return ("beat",) if self.scenes else ("outside", m)

    def continues(self, logical: _Logical, nxt: _Physical, route: tuple[Any, ...]) -> bool:
        """Whether ``nxt`` carries on the line ``logical`` so far."""
        if nxt.indent <= logical.first.indent or _is_title_or_header(self.text, nxt):
            return False
        if route[0] == "title" or (route[0] == "header" and route[1] != "prop"):
            return False
        tail = self.text[max(logical.start, logical.end - 4):logical.end]
        if tail.endswith(",") or re.search(r"(^|\W)and$", tail, re.I):
            return True
        sentence = route[0] in ("beat", "outside", "header") or (
            route[0] == "item" and self.block is not None and self.block.kind == "cast")
        return sentence and tail[-1:] not in (".", ":")

    def handle(self, route: tuple[Any, ...], line: _Logical) -> None:
        what = route[0]
        if what == "item":
            self.block_item(line)
            return
        self.close_block()
        if what == "header":
            self.header(route[1], line)
        elif what == "title":
            key, m = route[1], route[2]
            if self.scenes:
                self.p.error(f"{TITLE_KEY_NAMES[key]} belongs on the title page, at the top of the file",
                             line.start, line.start + len(m.group(1)))
            else:
                self.title_line(line, key, m)
        elif what == "beat":
            beat = self.p.parse(line, "beat")
            if beat is not None:
                self.scene_beats[-1].append(beat)
        else:
            self.outside_scene(line, route[1])

    def outside_scene(self, line: _Logical, m: re.Match[str] | None) -> None:
        text = self.text
        word = shorten(text[line.start:line.first.end].split()[0])
        if m and re.fullmatch(r"[A-Z][A-Z0-9_]*", m.group(1).strip()):
            self.p.error(f"{m.group(1).strip()} looks like a cast line, but there is no CAST: above it",
                         line.start, line.start + len(m.group(1).strip()),
                         hint="put the characters in a block under a CAST: line")
            return
        if m:
            raw = m.group(1).strip()
            suggestion = nearest(raw, TITLE_KEY_NAMES.values(), cutoff=0.5)
            hint = f'did you mean "{suggestion}"?' if suggestion else (
                "the title page has " + ", ".join(TITLE_KEY_NAMES.values()))
            self.p.error(f'unknown title page key "{raw}"', line.start, line.start + len(raw), hint=hint)
            return
        before = len(self.p.errors)
        beat = self.p.parse(line, "beat")
        if beat is not None:
            self.p.error("this beat comes before the first scene heading", line.start, line.start + len(word),
                         hint="open a scene first with a heading like EXT. STREET - NIGHT")
            return
        del self.p.errors[before:]
        suggestion = nearest(word.rstrip(":."), ["STYLE", "CAST", "PROP", "TABLE", "CROWD", "INT.", "EXT.", "SCENE"]
                             + list(TITLE_KEY_NAMES.values()), cutoff=0.6)
        self.p.error(f'I don\'t understand "{word}" here', line.start, line.start + len(word),
                     hint=f'did you mean "{suggestion}"?' if suggestion else
                     "before the first scene heading come the title page (Title: ...), STYLE, CAST, PROP, "
                     "TABLE and CROWD")

    def title_line(self, line: _Logical, key: ast.TitleKey, m: re.Match[str]) -> None:
        key_start = line.start
        key_end = key_start + len(m.group(1))
        colon = self.text.index(":", key_end, line.end + 1)
        value_start = colon + 1
        while value_start < line.end and self.text[value_start] in " \t":
            value_start += 1
        key_span = self.p.locator.span(key_start, key_end)
        if value_start >= line.end:
            self.p.error(f"{TITLE_KEY_NAMES[key]} has no value", colon, colon + 1)
            return
        chunk = self.p.slice_of(line)[value_start - line.start:]
        value = self.p.parse(line, _TITLE_RULES[key], chunk=chunk, base=value_start)
        if value is None:
            return
        for entry in self.title:
            if entry.key == key:
                self.p.error(f"{TITLE_KEY_NAMES[key]} is given twice", key_start, key_end,
                             hint=f"the first is on line {entry.span.line}")
                return
        span = self.p.locator.span(line.start, line.end)
        self.title.append(ast.TitleEntry(key, value, key_span, span=span))

    def header(self, kind: str, line: _Logical) -> None:
        if kind == "heading":
            node = self.p.parse(line, "scene_heading")
            if node is None:
                node = ast.SceneBlock("SCENE", (), span=self.p.locator.span(line.start, line.end))
            self.scenes.append(node)
            self.scene_beats.append([])
            return
        if kind == "prop":
            prop = self.p.parse(line, "prop_line")
            if prop is not None:
                self.props.append(prop)
            return
        node = self.p.parse(line, f"{kind}_header")
        self.block = _Block(kind, node)

    def block_item(self, line: _Logical) -> None:
        assert self.block is not None
        self.block.lines += 1
        item = self.p.parse(line, _BLOCK_ITEM_RULES[self.block.kind])
        if item is not None:
            self.block.items.append(item)

    def close_block(self) -> None:
        block, self.block = self.block, None
        if block is None or block.node is None:
            return
        if block.kind == "style":
            settings = tuple(s for item in block.items for s in item)
            self.styles.append(replace(block.node, settings=settings))
        elif block.kind == "cast":
            self.cast.extend(block.items)
        elif block.kind == "table":
            self.table.extend(block.items)
        elif block.kind == "crowd":
            pairs = tuple(i for i in block.items if isinstance(i, ast.CrowdPairs))
            layouts = tuple(i for i in block.items if isinstance(i, (ast.SpiralLayout, ast.CircleLayout,
                                                                     ast.GridLayout)))
            beats = tuple(i for i in block.items if isinstance(i, ast.Beat))
            self.crowds.append(replace(block.node, pairs=pairs, layouts=layouts, beats=beats))
        if not block.lines and block.kind in ("cast", "crowd"):
            self.p.errors.append(StorySyntaxError(
                f"{_BLOCK_WORDS[block.kind]} block is empty",
                span=block.node if isinstance(block.node, Span) else block.node.span,
                hint="indent its lines under the header"))


# --------------------------------------------------------------------------
# 5. The limits of the input


def _too_long(text: str, filename: str) -> StoryError:
    """The error of a story longer than ``MAX_STORY_CHARS``, at the line where it passes the limit."""
    locator = Locator(text, filename)
    return StorySyntaxError(f"the story is {len(text):,} characters long; a story file is at most "
                            f"{MAX_STORY_CHARS:,} characters (it passes the limit on this line)",
                            span=locator.span(MAX_STORY_CHARS, MAX_STORY_CHARS + 1),
                            hint="is this a .story file? Split a long film into several stories")


def _beats(story: ast.Story) -> list[ast.Beat]:
    beats = [b for scene in story.scenes for b in scene.beats]
    beats.extend(b for crowd in story.crowds for b in crowd.beats)
    return sorted(beats, key=lambda b: (b.span.line, b.span.column))


def _limited(story: ast.Story) -> tuple[ast.Story, list[StoryError]]:
    """Too many beats, and ``like`` chains too deep (before the compiler follows them).  A style whose
    chain is too long loses its ``like`` in the story returned, so a compiler reading the partial story
    (``check`` reports what it can) never follows a chain past the limit."""
    errors: list[StoryError] = []
    beats = _beats(story)
    if len(beats) > MAX_BEATS:
        errors.append(StorySyntaxError(f"the story has {len(beats):,} beats; a story has at most {MAX_BEATS:,} "
                                       "(this is the first beyond the limit)", span=beats[MAX_BEATS].span,
                                       hint="split the story into several"))
    likes: dict[str, str | None] = {}
    for d in story.styles:
        likes.setdefault(d.name.text, d.like.text if d.like is not None else None)
    depth: dict[str, int] = {}  # styles in the chain from each style down, the style itself included
    for d in story.styles:
        chain: list[str] = []
        name: str | None = d.name.text
        while name is not None and name in likes and name not in depth and name not in chain:
            chain.append(name)
            name = likes[name]
        below = depth.get(name, 0) if name is not None and name not in chain else 0  # a circle: the compiler's
        for k, n in enumerate(reversed(chain)):
            depth[n] = below + k + 1
    deep = [d for d in story.styles if d.like is not None and depth.get(d.name.text, 0) > MAX_LIKE_DEPTH]
    if deep:
        d = deep[0]
        assert d.like is not None
        errors.append(StorySyntaxError(
            f'the style "{d.name.text}" is like a chain of {depth[d.name.text]:,} styles; a chain of '
            f"styles each like the next is at most {MAX_LIKE_DEPTH} long", span=d.like.span,
            hint="make this style like one nearer the start of the chain"))
        cut = {id(x) for x in deep}
        story = replace(story, styles=tuple(replace(x, like=None) if id(x) in cut else x for x in story.styles))
    return story, errors


def capped(errors: list[StoryError], *, unread: str = "", kind: type[StoryError] = StoryError,
           **located: Any) -> list[StoryError]:
    """At most ``MAX_ERRORS``: the first ones in the order given and a last one of ``kind`` that counts the
    rest and says where they are, then ``unread`` (which lines were not read); ``located`` (``filename``,
    ``source``, ``hint``) go to that last error.  The one spelling of the cap, the parser's and the
    driver's (``compiler.driver``, which caps the syntax and the compile errors together)."""
    if len(errors) <= MAX_ERRORS:
        return errors
    shown, rest = errors[:MAX_ERRORS - 1], errors[MAX_ERRORS - 1:]
    lines = [e.span.line for e in rest if e.span is not None]
    where = f", lines {min(lines)} to {max(lines)}" if lines else ""
    return [*shown, kind(f"... and {len(rest)} more errors{where} (not shown){unread}", span=rest[0].span,
                         **located)]


def _capped(errors: list[StoryError], stopped_at: int | None, last_line: int) -> list[StoryError]:
    """``capped``, saying which lines were not read if the walk stopped."""
    unread = ""
    if stopped_at is not None:
        unread = f"; lines {stopped_at} to {last_line} were not read" if stopped_at < last_line \
            else f"; line {stopped_at} was not read"
    return capped(errors, unread=unread, kind=StorySyntaxError, hint="is this a .story file?")


def parse_partial(text: str, filename: str = "<story>") -> tuple[ast.Story, list[StoryError]]:
    """The story made of the lines that parse, and the errors of those that do not (in source order).

    A text longer than ``MAX_STORY_CHARS`` is not parsed at all (one error, an empty story)."""
    text = normalise(text)
    if len(text) > MAX_STORY_CHARS:
        story = _Assembler("", filename).run()
        errors = [_too_long(text, filename)]
    else:
        assembler = _Assembler(text, filename)
        story, limits = _limited(assembler.run())
        errors = sorted([*assembler.p.errors, *limits], key=lambda e: e.sort_key())
        errors = _capped(errors, assembler.stopped_at, text.count("\n") + 1)
    for e in errors:
        e.located(filename=filename, source=text)
    return story, errors


def parse(text: str, filename: str = "<story>") -> ast.Story:
    """The ``Story`` of ``text``; raises ``StoryErrors`` with every broken line, in source order."""
    story, errors = parse_partial(text, filename)
    if errors:
        raise StoryErrors(errors)
    return story


__all__ = ["parse", "parse_partial", "normalise", "grammar", "describe_terminal", "START_RULES"]
