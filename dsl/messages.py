"""Lark's parse errors told in words an animator knows: what was expected, what was found, a suggestion.

``syntax_error`` turns lark's ``UnexpectedToken``/``UnexpectedCharacters``
for one line into a ``StorySyntaxError``: terminal names become phrases ("a
time like 0:12 or 12s", "a full stop"), a misspelt keyword gets ``did you
mean``, and a word in the wrong case is told so.
"""

from __future__ import annotations

import difflib
import re
from typing import Iterable

from lark import Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from .errors import Span, StorySyntaxError, nearest
from .transformer import Locator

_TERMINAL_WORDS: dict[str, str] = {
    "CLOCK": "a time like 0:12 or 12s",
    "NUMBER": "a number",
    "NAME": "a name in capitals like HERO",
    "WORD": "a word in lower case",
    "HEXCOLOUR": "a colour like #3366ff",
    "POSSESSIVE": '"\'s"',
    "TEXT": "some text",
    "HEADING": "a scene heading like EXT. STREET - NIGHT",
    "RANGE": '"short-range"/"long-range"',
    "SIDE": '"red"/"blue"',
    "ORDINAL": '"last"/"first"/"2nd"/...',
    "MODAL": '"must"/"must not"/"never"',
    "CURVE": '"spiral"/"circle"',
    "DIRECTION": '"inward"/"outward"/"clockwise"/"counter-clockwise"',
    "SHOT": '"close-up"/"medium shot"/"wide shot"/"view from above"',
    "VIEWPOINT": '"the side"/"the front"/"behind"/"above"/"below"/"the north"',
    "EYE_LEVEL": '"eye level"',
    "LPAR": "a point like (2, 0)",
    "RPAR": '")" to close the point',
    "COMMA": 'a comma ","',
    "DOT": "a full stop",
    "COLON": 'a colon ":"',
    "PLUS": '"+"',
    "_SECONDS": "a time unit (s or min)",
    "_MINUTES": "a time unit (s or min)",
    "_METRES": "a distance unit (m or cm)",
    "_CENTIMETRES": "a distance unit (m or cm)",
    "_METRES_PER_SECOND": "a speed unit (m/s)",
    "_DEGREES": "an angle unit (deg)",
    "_FPS": '"fps"',
    "$END": "the end of the line",
}

_KEYWORD_SPELLING: dict[str, str] = {
    "_A": "a", "_CHECKPOINT": "check point", "_THE_OR_ITS": "the", "_FLEE": "flees",
    "_GO": "goes", "_IS": "is", "_DEFENCES": "defences", "_REACHES": "reaches",
    "_CATCHES": "catches", "_FIGHT": "fight", "_CHASE": "chase", "_FOLLOW": "follow",
    "_KNOCK": "knocks", "_SHOW": "shows", "_ORBIT": "orbits", "_TOWARD": "toward",
    "_ENTERS": "enters", "_KEEPS": "keeps", "_FACES": "faces", "_DEALS": "deals",
    "_AVOIDS": "avoids", "_READS": "reads", "_ESCAPES": "escapes", "_OBEYS": "obeys",
    "_PATHS": "paths", "_OPPONENT": "opponent", "_DIRECTIONS": "directions",
    "_CAMERA": "CAMERA", "_CAST": "CAST", "_STYLE": "STYLE", "_PROP": "PROP", "_TABLE": "TABLE",
    "_CROWD": "CROWD", "_CUT": "CUT", "_HITS": "hits", "_LANDS": "lands", "_WITH": "with",
    "_MOTIONS": "motions",
}

_KEYWORD_FORMS: dict[str, tuple[str, ...]] = {
    "_FIGHT": ("fight", "fights"), "_CHASE": ("chase", "chases"), "_FOLLOW": ("follow", "follows"),
    "_KNOCK": ("knock", "knocks"), "_FLEE": ("flee", "flees"), "_GO": ("goes", "moves", "heads"),
    "_SHOW": ("show", "shows"), "_ORBIT": ("orbit", "orbits"), "_CHECKPOINT": ("checkpoint",),
    "_REACHES": ("reach", "reaches"), "_TOWARD": ("toward", "towards"), "MODAL": ("must", "never"),
    "SIDE": ("red", "blue"), "CURVE": ("spiral", "circle"), "ORDINAL": ("last", "first", "second", "third"),
    "RANGE": ("short-range", "long-range"),
    "SHOT": ("close-up", "medium shot", "wide shot", "view from above", "overhead shot"),
    "VIEWPOINT": ("side", "front", "behind", "above", "below", "north", "south", "east", "west"),
    "EYE_LEVEL": ("eye level",), "_CUT": ("cut",), "_HITS": ("hit", "hits"), "_LANDS": ("land", "lands"),
    "_CATCHES": ("catch", "catches"), "_KEEPS": ("keeps", "stays"),
}
"""Spellings a misspelt word is compared with, per keyword terminal."""

_WORD_IN_CONTEXT = {
    "style_header": "a style name in lower case, like brawler",
    "cast_line": "a motion library, a style or a colour, in lower case (boxer, outboxer, blue)",
    "motions_value": "a motion library like boxing, sword or running",
    "table_row": "an action like duck or right jab",
    "prop_line": "a colour like grey",
}

_WORD_AT_POSITION = re.compile(r"[A-Za-z_][\w'\u2019-]*|\d+(?::\d+)?(?:\.\d+)?[A-Za-z]*|\S")


def shorten(text: str, width: int = 24) -> str:
    """``text``, cut to ``width`` characters with an ellipsis, for messages."""
    return text if len(text) <= width else text[:width - 3] + "..."


def _keyword_spelling(terminal: str) -> str:
    if terminal in _KEYWORD_SPELLING:
        return _KEYWORD_SPELLING[terminal]
    return terminal.lstrip("_").lower().replace("_", " ")


def describe_terminal(terminal: str, start: str = "beat", previous: str = "") -> str:
    """A terminal of the grammar in an animator's words."""
    if terminal == "WORD":
        if previous in ("like", "a", "an"):
            return "a style like infighter"
        if start in ("beat", "crowd_line"):
            return "an action like falls"
        return _WORD_IN_CONTEXT.get(start, _TERMINAL_WORDS["WORD"])
    if terminal in _TERMINAL_WORDS:
        return _TERMINAL_WORDS[terminal]
    return f'"{_keyword_spelling(terminal)}"'


def _expected_phrase(expected: set[str], start: str, previous: str) -> str:
    names = set(expected)
    if "CLOCK" in names:  # a time is written as a clock or a number with a unit
        names.discard("NUMBER")
    if "_SECONDS" in names:
        names.discard("_MINUTES")
    if "_METRES" in names:
        names.discard("_CENTIMETRES")
    if "HEXCOLOUR" in names and "WORD" in names:
        names.discard("HEXCOLOUR")
    words = sorted({describe_terminal(t, start, previous) for t in names}, key=lambda w: (w.startswith('"'), w))
    if not words:
        return "something else"
    if len(words) > 6:
        words = words[:5] + ["..."]
        return ", ".join(words)
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def _suggest_keyword(found: str, expected: Iterable[str]) -> str | None:
    spellings: dict[str, str] = {}
    for t in expected:
        if t.startswith("_") or t in _KEYWORD_FORMS:
            for form in _KEYWORD_FORMS.get(t, (_keyword_spelling(t),)):
                spellings[form.lower()] = form
    if not spellings or not found[:1].isalpha():
        return None
    best = nearest(found.lower(), spellings, cutoff=0.6)
    return spellings[best] if best else None


_BEAT_WORDS = ("fight", "fights", "chase", "chases", "follow", "follows", "knocks", "flees", "goes", "moves",
               "catches", "hits", "lands", "stays")
_CONTEXT_WORDS = {
    "beat": _BEAT_WORDS, "crowd_line": _BEAT_WORDS,
    "cast_line": ("intelligence", "facing", "enters", "team"),
    "prop_line": ("box", "from", "facing"),
}
"""Keywords a misspelt word just before a parse error was probably meant to be, per kind of line."""
def _words_before_error(e: UnexpectedInput) -> list[Token]:
    """The lower-case words the parser shifted last, just before the error (none if it shifted a keyword)."""
    ip = getattr(e, "interactive_parser", None)
    stack = list(getattr(getattr(ip, "parser_state", None), "value_stack", None) or [])
    words: list[Token] = []
    while stack:
        top = stack.pop()
        if isinstance(top, Token) and top.type == "WORD":
            words.insert(0, top)
        elif isinstance(top, Tree) and "action_words" in str(top.data):  # lark's helper rule for WORD+
            words[:0] = [t for t in top.scan_values(lambda v: isinstance(v, Token) and v.type == "WORD")]
        else:
            break
    return words


def _misspelt_keyword(e: UnexpectedInput, start: str, found: str) -> tuple[int, str, str] | None:
    """``HERO fites BRUTE.``: the grammar took a misspelt keyword for an action (or a style), so the
    error comes later; the first of the words just before the error that is near a keyword is blamed."""
    if start not in _CONTEXT_WORDS or found[:1].islower():
        return None
    for word in _words_before_error(e):
        suggestion = nearest(str(word), _CONTEXT_WORDS[start], cutoff=0.7)
        if suggestion is not None and suggestion != str(word).lower():
            return word.start_pos or 0, str(word), suggestion
    return None


_CAMERA_PHRASES: dict[str, tuple[str, ...]] = {
    "VIEWPOINT": ("the side", "the front", "behind", "above", "below", "the north", "the south", "the east",
                  "the west"),
    "SHOT": ("close-up", "close up", "medium shot", "wide shot", "long shot", "view from above", "overhead shot"),
    "EYE_LEVEL": ("eye level",),
}
"""The camera's phrases of several words, compared with as many words of the line as they have."""


def _misspelt_camera_words(chunk: str, pos: int, found: str, expected: set[str], start: str,
                           before: str) -> tuple[int, str, str, str] | None:
    """``from teh side``, ``a clsoe up of``, ``at eye levle``: the nearest camera phrase to the words at the
    error; and ``CUTT TO`` (a misspelt CUT read as a name): (start, words, message, suggestion)."""
    if start in ("beat", "crowd_line") and found.lower() == "to" and before:
        prev = before.split()[-1]
        if prev.isupper() and prev != "CUT" and nearest(prev.lower(), ("cut",), cutoff=0.6):
            at = len(before) - len(prev)
            return at, prev, f'unknown verb "{prev}"', "CUT TO"
    phrases = [p for t in expected for p in _CAMERA_PHRASES.get(t, ())]
    if not phrases or not found[:1].isalpha():
        return None
    words = list(re.finditer(r"[A-Za-z'\u2019-]+", chunk[pos:]))
    best: tuple[float, str, str] | None = None
    for n in (1, 2, 3):
        if len(words) < n:
            break
        text = chunk[pos:pos + words[n - 1].end()]
        candidates = [p for p in phrases if len(p.split()) == n]
        guess = nearest(" ".join(text.lower().split()), candidates, cutoff=0.6) if candidates else None
        if guess is not None and guess != " ".join(text.lower().split()):
            score = difflib.SequenceMatcher(None, text.lower(), guess).ratio()
            if best is None or score > best[0]:
                best = (score, text, guess)
    if best is None:
        return None
    _, text, guess = best
    return pos, text, f'expected a camera direction, found "{shorten(text)}"', guess


def syntax_error(e: UnexpectedInput, start: str, chunk: str, base: int, locator: Locator) -> StorySyntaxError:
    """Our error for lark's: where, what was found, what was expected, and a suggestion."""
    if isinstance(e, UnexpectedToken):
        expected = set(e.accepts or e.expected)
        at_end = e.token.type == "$END"
        pos = len(chunk.rstrip()) if at_end else (e.token.start_pos or 0)
    elif isinstance(e, UnexpectedCharacters):
        expected = set(e.allowed or ())
        at_end = False
        pos = e.pos_in_stream
    else:  # pragma: no cover - lark raises only the two above for LALR
        expected, at_end, pos = set(), True, len(chunk)
    if not at_end and len(expected) > 1:
        expected.discard("$END")
    before = chunk[:pos].rstrip()
    previous = before.split()[-1].lower() if before.split() else ""
    phrase = _expected_phrase(expected, start, previous)
    if at_end:
        line, column = locator.line_column(base + pos)
        span = Span(line, column, line, column + 1, locator.filename)
        if "DOT" in expected and start in ("beat", "crowd_line"):
            return StorySyntaxError("a beat ends with a full stop", span=span)
        return StorySyntaxError(f"the line ends too early: expected {phrase}", span=span)
    m = _WORD_AT_POSITION.match(chunk, pos)
    found = m.group(0) if m else chunk[pos:pos + 1]
    camera = _misspelt_camera_words(chunk, pos, found, expected, start, before)
    if camera is not None:
        word_start, word, message, suggestion = camera
        span = locator.span(base + word_start, base + word_start + len(word))
        return StorySyntaxError(message, span=span, hint=f'did you mean "{suggestion}"?')
    misspelt = _misspelt_keyword(e, start, found)
    if misspelt is not None:
        word_start, word, suggestion = misspelt
        span = locator.span(base + word_start, base + word_start + len(word))
        what = "verb" if start in ("beat", "crowd_line") else "word"
        return StorySyntaxError(f'unknown {what} "{word}"', span=span, hint=f'did you mean "{suggestion}"?')
    span = locator.span(base + pos, base + pos + max(len(found), 1))
    shown = shorten(found) if found.isprintable() else " ".join(f"U+{ord(c):04X}" for c in found[:4])
    hint = None
    suggestion = _suggest_keyword(found, expected)
    if suggestion and suggestion.lower() != found.lower():
        hint = f'did you mean "{suggestion}"?'
    elif "WORD" in expected and found[:1].isupper() and found[1:2].islower():
        hint = f'styles, libraries, actions and colours are written in lower case: "{found.lower()}"'
    elif "NAME" in expected and found[:1].islower() and found.isalpha():
        hint = f'names of characters, props and crowds are written in capitals: "{found.upper()}"'
    if found in "()" and "RPAR" not in expected and "LPAR" not in expected:
        message = f'unexpected "{shown}": expected {phrase}'
    else:
        message = f'expected {phrase}, found "{shown}"'
    return StorySyntaxError(message, span=span, hint=hint)
