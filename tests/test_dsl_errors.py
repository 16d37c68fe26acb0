"""How story errors look: file:line:column, the line, a caret under the words, a hint; all in one run."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from dsl.errors import Span, StoryError, StoryErrors, StorySyntaxError, did_you_mean, nearest
from dsl.parser import MAX_ERRORS, parse

ROOT = Path(__file__).resolve().parent.parent


def formatted(text: str) -> str:
    with pytest.raises(StoryErrors) as e:
        parse(text, "s.story")
    return e.value.format()


def test_caret_under_the_words() -> None:
    err = StorySyntaxError("bad", span=Span(1, 5, 1, 9, "a.story"), source="HERO fihgts BRUTE.\n", hint="a hint")
    assert err.format() == "a.story:1:5: error: bad\n    HERO fihgts BRUTE.\n        ^~~~\na hint"


def test_tabs_and_control_characters_keep_the_caret_in_place() -> None:
    text = "CAST:\n\tHERO: boxer,\x07 at (0, 0).\n"
    assert formatted(text) == (
        's.story:2:14: error: expected a motion library, a style or a colour, in lower case (boxer, outboxer, '
        'blue), "at", "enters", "facing", "intelligence" or "team", found "U+0007"\n'
        "     HERO: boxer,\ufffd at (0, 0).\n"
        "                 ^")


def test_long_lines_are_shown_around_the_caret() -> None:
    text = "SCENE 1\nHERO " + "and HERO " * 40 + "fights @.\n"
    out = formatted(text).splitlines()
    assert out[0] == ('s.story:2:373: error: expected a full stop, a name in capitals like HERO, "each", "like", '
                      '"the" or "with", found "@"')
    assert out[1].startswith("    ...") and out[1].endswith("fights @.")
    assert out[2].index("^") == out[1].index("@")


def test_the_end_of_a_line() -> None:
    assert formatted("SCENE 1\nBRUTE must not fall before\n") == (
        "s.story:2:27: error: the line ends too early: expected a time like 0:12 or 12s\n"
        "    BRUTE must not fall before\n"
        "                              ^")


def test_every_broken_line_is_reported_up_to_a_limit() -> None:
    with pytest.raises(StoryErrors) as e:
        parse("SCENE 1\n" + "@\n" * (MAX_ERRORS + 30), "s.story")
    errors = e.value.errors
    assert len(errors) == MAX_ERRORS  # the first 49 and one that counts the rest truthfully (issue 16)
    assert errors[-1].message == "... and 31 more errors, lines 51 to 81 (not shown)"
    assert [x.span.line for x in errors[:3] if x.span] == [2, 3, 4]


def test_errors_know_their_file() -> None:
    with pytest.raises(StoryErrors) as e:
        parse("Seed: x\n", "here.story")
    (err,) = e.value.errors
    assert isinstance(err, StoryError) and err.filename == "here.story" and err.span is not None
    assert err.span.file == "here.story"


def test_suggestions() -> None:
    assert did_you_mean("BRUTEE", ["HERO", "BRUTE"]) == 'did you mean "BRUTE"?'
    assert did_you_mean("zzz", ["HERO", "BRUTE"]) is None
    assert nearest("title", ["Title", "Seed"]) == "Title"


@pytest.mark.parametrize("line, message, hint", [
    ("HERO and BRUTE fihgt.", None, None),  # an action word: the compiler judges it
    ("HERO and BRUTE folow the path (1, 1).", 'unknown verb "folow"', 'did you mean "follow"?'),
    ("HERO fights BRUTE,", "the line ends too early: expected a name in capitals like HERO, \"each\" or \"the\"", None),
    ("HERO follows the path (1, 1) at 12.", '"12" needs a unit to be a time', 'write a time like "12s" or "0:12"'),
    ("HERO follows the path (1 1).", 'expected a comma ",", found "1"', None),
    ("At 0:60, HERO falls.", '"0:60" has 60 seconds; a minute has 60', 'write "1:00"'),
    ("HERO goes to (1, 1) at -3s.", "a time cannot be negative", None),
    ("CAMERA orbits (0, 0) at -6 m.", "a distance cannot be negative", None),
    ("hero falls.", 'expected a name in capitals like HERO, "CAMERA", "CUT", "at", "each", ..., found "hero"',
     'names of characters, props and crowds are written in capitals: "HERO"'),
    ("HERO fights like a Brawler.", 'expected a style like infighter, found "Brawler"',
     'styles, libraries, actions and colours are written in lower case: "brawler"'),
])
def test_beat_syntax_errors(line: str, message: str | None, hint: str | None) -> None:
    text = "SCENE 1\n" + line + "\n"
    if message is None:
        parse(text)
        return
    with pytest.raises(StoryErrors) as e:
        parse(text)
    (err,) = e.value.errors
    assert (err.message, err.hint) == (message, hint)


@pytest.mark.parametrize("module", ["dsl.errors", "compiler.compiled", "runtime.errors"])
def test_the_error_base_loads_nothing_heavy(module: str) -> None:
    """Every stage raises these errors; importing them must not load the parser, lark or the compiler."""
    code = (f"import json, sys, {module}; "
            "print(json.dumps([m for m in sys.modules if m.split('.')[0] in ('lark', 'dsl', 'compiler', 'runtime')]))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    loaded = set(json.loads(out.stdout))
    assert loaded <= {"dsl", "dsl.errors", "compiler", "compiler.compiled", "runtime", "runtime.errors"}, loaded
