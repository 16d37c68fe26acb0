"""The camera's screenplay directions: distance, height and side, close-ups, a view from above, and
cuts at times (docs/language.md, "Camera"): what each compiles to, and the errors a slip gives
(the exact line:column, message and hint)."""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler.compiled import CameraDirective, CompiledStory
from compiler.driver import compile_source
from dsl.errors import StoryErrors

from .catalogs import builtin_catalog

STORIES = Path(__file__).resolve().parent.parent / "stories"
KNOCKOUT = (STORIES / "knockout.story").read_text()
CAMERA_LINE = "CAMERA follows HERO and BRUTE."
BUILTIN = builtin_catalog()


def compiled(camera: str) -> CompiledStory:
    return compile_source(KNOCKOUT.replace(CAMERA_LINE, camera), "knockout.story", catalog=BUILTIN).story


@pytest.mark.parametrize("line, directive", [
    ("CAMERA follows HERO and BRUTE from the side at 4 m.",
     CameraDirective(0.0, "follow", ("HERO", "BRUTE"), distance=4.0, viewpoint="side")),
    ("At 0:20, CUT TO a close-up of BRUTE.", CameraDirective(20.0, "follow", ("BRUTE",), shot="close-up")),
    ("At 0:20, CUT TO a close up of BRUTE from the front.",
     CameraDirective(20.0, "follow", ("BRUTE",), shot="close-up", viewpoint="front")),
    ("From 0:10, CAMERA shows a medium shot of HERO from behind at eye level.",
     CameraDirective(10.0, "follow", ("HERO",), shot="medium", viewpoint="behind", elevation="eye level")),
    ("CAMERA follows HERO and BRUTE from above.", CameraDirective(0.0, "follow", ("HERO", "BRUTE"), elevation="above")),
    ("At 0:05, CUT TO a view from above of HERO and BRUTE.",
     CameraDirective(5.0, "follow", ("HERO", "BRUTE"), elevation="above")),
    ("At 0:05, CUT TO a bird's-eye view of HERO.", CameraDirective(5.0, "follow", ("HERO",), elevation="above")),
    ("At 0:05, CUT TO HERO and BRUTE from below.", CameraDirective(5.0, "follow", ("HERO", "BRUTE"), elevation="below")),
    ("CAMERA follows HERO at a height of 3 m from the north.",
     CameraDirective(0.0, "follow", ("HERO",), viewpoint="north", height=3.0)),
    ("At 0:30, CUT TO the whole scene from the west.", CameraDirective(30.0, "whole", viewpoint="west")),
    ("CAMERA shows the whole scene from above at 20 m.", CameraDirective(0.0, "whole", distance=20.0, elevation="above")),
    ("CAMERA shows a wide shot of HERO and BRUTE.", CameraDirective(0.0, "follow", ("HERO", "BRUTE"), shot="wide")),
])
def test_camera_directions_compile(line: str, directive: CameraDirective) -> None:
    assert compiled(line).camera == (directive,)


def test_cuts_are_sorted_with_the_other_directives_and_round_trip() -> None:
    s = compiled("CAMERA follows HERO and BRUTE from the side.\nAt 0:31, CUT TO a close-up of BRUTE.\n"
                 "At 0:20, CUT TO the whole scene.")
    assert [(d.start, d.mode, d.shot) for d in s.camera] == [(0.0, "follow", None), (20.0, "whole", None),
                                                              (31.0, "follow", "close-up")]
    assert CompiledStory.from_json(s.to_json()) == s


def test_a_plain_directive_writes_no_new_keys() -> None:
    """Stories that use none of the new directions compile to the text they always did."""
    text = compiled(CAMERA_LINE).to_json()
    assert '"shot"' not in text and '"viewpoint"' not in text and '"elevation"' not in text
    assert '"shot": "close-up"' in compiled("CUT TO a close-up of HERO.").to_json()


def problems(line: str) -> list[tuple[str, str, str | None]]:
    with pytest.raises(StoryErrors) as info:
        compiled(line)
    return [(f"{e.span.line}:{e.span.column}", e.message, e.hint) for e in info.value.errors]


@pytest.mark.parametrize("line, expected", [
    ("CAMERA follows HERO and BRUTE from teh side.",
     [("23:36", 'expected a camera direction, found "teh side"', 'did you mean "the side"?')]),
    ("CAMERA follows HERO and BRUTE from abov.",
     [("23:36", 'expected a camera direction, found "abov"', 'did you mean "above"?')]),
    ("At 0:20, CUT TO a clsoe-up of BRUTE.",
     [("23:19", 'expected a camera direction, found "clsoe-up"', 'did you mean "close-up"?')]),
    ("At 0:20, CUTT TO a close-up of BRUTE.", [("23:10", 'unknown verb "CUTT"', 'did you mean "CUT TO"?')]),
    ("CAMERA shows a wide shot of HERO at eye levle.",
     [("23:37", 'expected a camera direction, found "eye levle"', 'did you mean "eye level"?')]),
    ("At 0:20, CUT TO a close-up of BRUTEE.", [("23:31", 'unknown character "BRUTEE"', 'did you mean "BRUTE"?')]),
    ("At 0:20, CUT TO a close-up of brute.",
     [("23:31", 'expected a name in capitals like HERO, "each" or "the", found "brute"',
       'names of characters, props and crowds are written in capitals: "BRUTE"')]),
    ("CAMERA follows HERO and BRUTE from the side at 4.",
     [("23:48", '"4" needs a unit to be a distance', 'write a distance like "4 m" or "4 cm"')]),
    ("CAMERA follows HERO and BRUTE from the side at 0 m.",
     [("23:45", "the camera's distance must be more than 0 m", None)]),
    ("CAMERA follows HERO and BRUTE from the side from the front.",
     [("23:45", "the camera's viewpoint is said twice (first: line 23, column 31)", "keep one of them")]),
    ("CAMERA follows HERO and BRUTE from above at eye level.",
     [("23:42", "the camera's height is said twice (first: line 23, column 31)", "keep one of them")]),
    ("At 0:05, CUT TO a view from above of HERO from below.",
     [("23:43", "the camera's height is said twice (first: the view from above)", "keep one of them")]),
    ("CAMERA shows the whole scene from the side.",
     [("23:30", 'the whole scene is not seen "from the side" (it has no one to stand beside)',
       "write a compass side (from the north, south, east or west) or from above")]),
    ("At (9, 14), CUT TO a close-up of BRUTE.",
     [("23:1", "a cut starts at a time, not at a place or a check point", "write it as: From 0:20, ...")]),
])
def test_camera_direction_errors(line: str, expected: list[tuple[str, str, str | None]]) -> None:
    assert problems(line) == expected


def test_cut_cannot_name_a_character() -> None:
    text = KNOCKOUT.replace("BRUTE", "CUT")
    with pytest.raises(StoryErrors):
        compile_source(text, "knockout.story", catalog=BUILTIN)
