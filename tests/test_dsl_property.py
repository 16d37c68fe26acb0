"""Property: whatever is done to a story, only the language's own errors come out, never another exception.

The stories of ``stories/`` are mutated (lines deleted, duplicated and swapped;
characters inserted, deleted, replaced and garbled) and compiled.  Either the
result compiles and round-trips through JSON, or ``StoryErrors`` comes out,
every error of which is a located ``StoryError`` that formats.  Hypothesis runs
derandomized with a bounded number of examples, so the suite stays fast and
never flaky.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.compiled import CompiledStory
from compiler.driver import compile_source
from dsl.errors import StoryError, StoryErrors

from .catalogs import builtin_catalog

STORIES = sorted((Path(__file__).resolve().parent.parent / "stories").glob("*.story"))
TEXTS = [p.read_text(encoding="utf-8") for p in STORIES]
BUILTIN = builtin_catalog()

PROPERTY = settings(max_examples=150, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow])

TRICKY = list("()[],.:;#'\"\t\r\n\\/+-@0123456789 ") + ["\ufeff", "\u2019", "\u00a0", "\x00", "\x1b", "\u00e9",
                                                         "\U0001f94a", "HERO", "BRUTE", "at", "0:", "STYLE ",
                                                         "CAST:", "EXT. ", "    ", "and ", "fights "]
pieces = st.one_of(st.sampled_from(TRICKY), st.characters(codec="utf-8"), st.text(max_size=4))


def check(text: str) -> None:
    try:
        result = compile_source(text, "mutant.story", catalog=BUILTIN)
    except StoryErrors as e:
        assert e.errors
        lines = max(1, text.count("\n") + text.count("\r") + 1)
        for err in e.errors:
            assert isinstance(err, StoryError)
            assert err.format().startswith("mutant.story")
            if err.span is not None:
                assert 1 <= err.span.line <= lines
        return
    story = result.story
    assert CompiledStory.from_json(story.to_json()) == story
    for w in result.warnings:
        w.format()


@st.composite
def line_mutants(draw: st.DrawFn) -> str:
    lines = draw(st.sampled_from(TEXTS)).split("\n")
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "insert"]))
        if op == "delete" and len(lines) > 1:
            del lines[i]
        elif op == "duplicate":
            lines.insert(i, lines[i])
        elif op == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        else:
            lines.insert(i, draw(st.text(max_size=30)))
    return "\n".join(lines)


@st.composite
def char_mutants(draw: st.DrawFn) -> str:
    text = draw(st.sampled_from(TEXTS))
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["insert", "delete", "replace", "garble"]))
        if op == "insert":
            text = text[:i] + draw(pieces) + text[i:]
        elif op == "delete":
            text = text[:i] + text[i + draw(st.integers(1, 8)):]
        elif op == "replace":
            text = text[:i] + draw(pieces) + text[i + 1:]
        else:
            chunk = list(text[i:i + draw(st.integers(2, 12))])
            text = text[:i] + "".join(draw(st.permutations(chunk))) + text[i + len(chunk):]
    return text


@pytest.mark.slow
@PROPERTY
@given(line_mutants())
def test_line_mutations_give_only_story_errors(text: str) -> None:
    check(text)


@pytest.mark.slow
@PROPERTY
@given(char_mutants())
def test_character_mutations_give_only_story_errors(text: str) -> None:
    check(text)


@settings(max_examples=80, deadline=None, derandomize=True, database=None)
@given(st.text(max_size=200))
def test_any_text_gives_only_story_errors(text: str) -> None:
    check(text)
