"""Validation: what a story may not ask for (errors) and what it should hear about (warnings)."""

from __future__ import annotations

import pytest

import dataclasses

from compiler.driver import compile_source
from compiler.libraries import LibraryCatalog
from compiler.validate import clock
from dsl.errors import StoryErrors, StoryValidationError, StoryWarning

from .catalogs import FakeCatalog, builtin_catalog, builtin_info

HEAD = """Title: T
Length: 40s
CAST:
    HERO: boxer, at (0, 0).
    BRUTE: boxer, at (1, 0).
    ALLY: boxer, at (5, 5), enters at 0:20.
EXT. STREET
"""
FIRST_BEAT = 8


BUILTIN = builtin_catalog()


def problems(beats: str, catalog: LibraryCatalog = BUILTIN) -> list[tuple[int, int, str]]:
    try:
        result = compile_source(HEAD + beats, "t.story", catalog=catalog)
    except StoryErrors as e:
        for x in e.errors:
            assert isinstance(x, StoryValidationError), x.format()
        return [(x.span.line - FIRST_BEAT + 1, x.span.column, x.message) for x in e.errors if x.span]
    for w in result.warnings:
        assert isinstance(w, StoryWarning)
    return [(w.span.line - FIRST_BEAT + 1, w.span.column, "warning: " + w.message) for w in result.warnings if w.span]


def test_clock() -> None:
    assert [clock(t) for t in (0, 12, 65, 72.5, 600)] == ["0:00", "0:12", "1:05", "1:12.5", "10:00"]


@pytest.mark.parametrize("beat, message", [
    ("HERO fights HERO.", "HERO cannot fight itself"),
    ("HERO and HERO fight.", "HERO cannot fight itself"),
    ("HERO chases HERO.", "HERO cannot chase itself"),
    ("HERO knocks down HERO.", "HERO cannot knock itself down"),
])
def test_nobody_acts_on_itself(beat: str, message: str) -> None:
    assert problems(beat) == [(1, 1, message)]


def test_check_point_times_must_not_go_backwards() -> None:
    assert problems("HERO follows the path (1, 0) at 0:10, (2, 0) at 0:05, (3, 0) at 0:12.") == [
        (1, 49, "HERO's check point times go backwards: 0:05 comes after 0:10")]
    assert problems("HERO follows the path (1, 0) at 0:10.\nHERO goes to (2, 0) at 0:09.") == [
        (2, 24, "HERO's check point times go backwards: 0:09 comes after 0:10")]
    assert problems("HERO follows the path (1, 0) at 0:10, (2, 0), (3, 0) at 0:10.") == [
        (1, 57, "warning: HERO cannot reach (3, 0) by 0:10: 2.0 m in no time")]


def test_check_points_must_exist() -> None:
    assert problems("When HERO reaches the last check point, BRUTE falls.") == [(1, 19, "HERO has no check points")]
    assert problems("HERO goes to (1, 0).\nWhen HERO reaches the 2nd check point, BRUTE falls.") == [
        (2, 19, "HERO has only one check point")]
    assert problems("BRUTE knocks down HERO at the last check point.") == [
        (1, 27, "HERO has no check points, nor has BRUTE")]
    assert problems("BRUTE goes to (3, 0).\nBRUTE knocks down HERO at the last check point.") == [
        (2, 1, "warning: BRUTE does not fight HERO, so nothing makes BRUTE knock down HERO")]


def test_nobody_acts_before_entering() -> None:
    assert problems("ALLY fights BRUTE.\nBRUTE fights ALLY.") == [
        (1, 1, "ALLY enters at 0:20, but this beat happens at 0:00"),
        (2, 1, "ALLY enters at 0:20, but this beat happens at 0:00")]
    assert problems("From 0:20, ALLY fights BRUTE.\nAt 0:21, ALLY ducks.") == []
    assert problems("ALLY follows the path (6, 6) at 0:10.") == [
        (1, 1, "ALLY enters at 0:20, but this beat happens at 0:00"),
        (1, 33, "ALLY enters at 0:20, too late for a check point at 0:10")]


def test_the_camera_may_frame_someone_before_they_enter() -> None:
    assert problems("CAMERA follows HERO and ALLY.") == []


def test_times_past_the_length_are_warnings() -> None:
    assert problems("BRUTE must not fall before 0:45.\nFrom 0:50, HERO fights like an infighter.") == [
        (1, 28, "warning: 0:45 is after the end of the story (Length 0:40)"),
        (2, 6, "warning: 0:50 is after the end of the story (Length 0:40)")]


def test_unreachable_check_points_are_warnings() -> None:
    assert problems("HERO follows the path (3, 0), (3, 4) at 0:02.") == [
        (1, 41, "warning: HERO cannot reach (3, 4) by 0:02: 7.0 m in 2.0 s needs 3.5 m/s, and the boxing motions "
                "reach 3 m/s")]
    # Measured from the previous timed point (3 m in 1 s is just fast enough); an entrance delays the start.
    assert problems("HERO follows the path (3, 0) at 0:01, (3, 3) at 0:02.") == []
    assert problems("From 0:20, ALLY goes to (5, 15) at 0:22.")[0][2].startswith(
        "warning: ALLY cannot reach (5, 15) by 0:22: 10.0 m in 2.0 s")


SLOW = FakeCatalog([dataclasses.replace(builtin_info("boxing"), top_speed=1.0)], {"boxer": "boxing"})
"""The built-in boxing tags with a top speed of 1 m/s: the warning follows the library's speed."""


def test_reachability_uses_the_librarys_top_speed() -> None:
    beat = "HERO and BRUTE follow the path (4, 0) at 0:02."
    assert problems(beat) == []
    assert problems(beat, SLOW) == [
        (1, 42, "warning: HERO cannot reach (4, 0) by 0:02: 4.0 m in 2.0 s needs 2.0 m/s, and the boxing motions "
                "reach 1 m/s (nor can BRUTE)")]


# ---- start positions: not inside a prop, not inside another body ---------------------------------

def start_problems(cast: str, props: str = "") -> list[tuple[int, int, str, str | None]]:
    src = f"Title: T\nLength: 40s\nCAST:\n{cast}{props}EXT. STREET\nHERO and BRUTE fight.\n"
    try:
        compile_source(src, "t.story", catalog=BUILTIN)
    except StoryErrors as e:
        return [(x.span.line, x.span.column, x.message, x.hint) for x in e.errors if x.span]
    return []


def test_a_start_inside_a_standing_prop_is_an_error_at_its_position():
    errs = start_problems("    HERO: boxer, at (0, 0).\n    BRUTE: boxer, at (3, 0.5).\n",
                          "PROP WALL: box 6 m by 0.3 m by 2.5 m, at (3, 0.6).\n")
    assert len(errs) == 1
    line, column, message, hint = errs[0]
    assert (line, column) == (5, 22)  # BRUTE's "(3, 0.5)"
    assert message == "BRUTE starts at (3, 0.5), inside WALL"
    assert hint is not None and "outside WALL" in hint


def test_a_start_where_a_moving_prop_waits_is_an_error():
    errs = start_problems("    HERO: boxer, at (0, 0).\n    BRUTE: boxer, at (-15, 14).\n",
                          "PROP CAR: box 4.5 m by 1.8 m, from (-15, 14) to (25, 14) at 8 m/s, from 0:30.\n")
    assert [e[2] for e in errs] == ["BRUTE starts at (-15, 14), inside CAR"]


def test_a_start_inside_another_body_is_an_error():
    errs = start_problems("    HERO: boxer, at (0, 0).\n    BRUTE: boxer, at (0.3, 0).\n")
    assert len(errs) == 1
    line, column, message, hint = errs[0]
    assert (line, column) == (5, 22)
    assert message == "BRUTE starts at (0.3, 0), 0.30 m from HERO's start: inside HERO's body"
    assert hint == "start them at least 0.4 m apart"


def test_starts_clear_of_props_and_bodies_are_fine():
    assert start_problems("    HERO: boxer, at (0, 0).\n    BRUTE: boxer, at (1.2, 0).\n",
                          "PROP WALL: box 6 m by 0.3 m by 2.5 m, at (0, 0.9).\n") == []
