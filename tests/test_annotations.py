"""Annotation files: round trip, the documented format, and an error for every malformed line."""

from __future__ import annotations

from pathlib import Path

import pytest

from runtime.errors import MotionFileError
from runtime.motion import annotations as A
from runtime.motion.vocabulary import BOXING

GOOD = """# stagefight annotations v1
# session boxing_01.bvh, 60 fps; frames are 0-based, end exclusive
0    48   guard     transition
48   91   jab       attack left punch part=left_hand targets=head directions=front active=58-70 impact=7.25

91   140  duck      defence  covers=head,upper_torso directions=front,horizontal   # weaving under a hook
140  170  run       transition speed=3.52
"""


def test_parse_reads_fields_tags_and_header() -> None:
    f = A.parse(GOOD, path="b.txt")
    assert f.session == "boxing_01.bvh" and f.fps == 60.0
    assert [a.base for a in f.actions] == ["guard", "jab", "duck", "run"]
    jab = f.actions[1]
    assert jab.tags == ("jab", "attack", "left", "punch")
    assert (jab.part, jab.targets, jab.directions, jab.active, jab.impact) == ("left_hand", ("head",), ("front",), (58, 70), 7.25)
    duck = f.actions[2]
    assert duck.covers == ("head", "upper_torso") and duck.directions == ("front", "horizontal")
    assert f.actions[3].speed == 3.52


def test_round_trip_is_byte_identical(tmp_path: Path) -> None:
    f = A.parse(GOOD)
    path = tmp_path / "a.annotations.txt"
    A.write(path, f.actions, session="boxing_01.bvh", fps=60.0)
    back = A.read(path)
    assert back.actions == f.actions and back.session == "boxing_01.bvh" and back.fps == 60.0
    assert A.dumps(back.actions, session="boxing_01.bvh", fps=60.0) == path.read_text()


def test_shifted_moves_frames_and_active() -> None:
    a = A.parse(GOOD).actions[1].shifted(-48)
    assert (a.start, a.end, a.active) == (0, 43, (10, 22))


def test_header_without_session_and_no_header_at_all() -> None:
    assert A.parse("0 10 guard transition\n").actions[0].end == 10
    assert A.dumps([]).startswith(A.HEADER + "\n")


BAD = [
    ("0 10 jab\n", 1, "expected 'START END BASE CATEGORY [tags] [key=value]', found 3 word(s)"),
    ("x 10 jab attack\n", 1, "start frame 'x' is not a whole number of frames"),
    ("0 -3 jab attack\n", 1, "end frame '-3' is not a whole number of frames"),
    ("12 5 jab attack\n", 1, "end frame 5 is not after start frame 12"),
    ("0 10 Jab attack\n", 1, "'Jab' is not a tag (lowercase letters, digits and _)"),
    ("0 10 jab attacks\n", 1, "unknown category 'attacks' (expected one of attack, defence, transition, reaction)"),
    ("0 10 guard transition\n12 20 jab attack\n", 2,
     ("action starts at frame 12 but the previous one ends at frame 10: it leaves a gap after the previous action"
      " (actions must be contiguous)")),
    ("0 10 guard transition\n# note\n8 20 jab attack\n", 3,
     ("action starts at frame 8 but the previous one ends at frame 10: it overlaps the previous action"
      " (actions must be contiguous)")),
    ("0 10 jab attack foo=bar\n", 1, "unknown field 'foo' (known: part, targets, covers, directions, active, speed, impact)"),
    ("0 10 jab attack part=left_hnd\n", 1, "unknown body part 'left_hnd' (expected one of " + ", ".join(A.STRIKING_PARTS) + ")"),
    ("0 10 jab attack targets=head,hed\n", 1, "unknown target position 'hed' (expected one of head, upper_torso, lower_torso, legs)"),
    ("0 10 duck defence covers=head,head\n", 1, "a position is listed twice in 'head,head'"),
    ("0 10 jab attack directions=sideways\n", 1, "unknown direction 'sideways' (expected one of front, horizontal, upwards, downwards)"),
    ("0 10 jab attack active=3\n", 1, "active frames '3' should be FIRST-LAST, e.g. active=58-70"),
    ("0 10 jab attack active=5-12\n", 1, "active frames 5-12 are not inside the action 0-10"),
    ("0 10 jab attack part=left_hand left\n", 1, "tag 'left' after key=value fields (tags come first)"),
    ("0 10 jab attack left left\n", 1, "tag 'left' given twice"),
    ("0 10 jab attack part=left_hand part=right_hand\n", 1, "field 'part' given twice"),
    ("0 10 jab attack part=\n", 1, "field 'part' has no value"),
    ("0 10 run transition speed=fast\n", 1, "speed 'fast' is not a number"),
    ("0 10 run transition speed=-1\n", 1, "speed '-1' is not a non-negative number"),
    ("# stagefight annotations v2\n0 10 jab attack\n", 1, "annotation format v2 is not supported (this is v1)"),
]


@pytest.mark.parametrize("text, line, message", BAD)
def test_errors_name_the_file_and_line(text: str, line: int, message: str) -> None:
    with pytest.raises(MotionFileError) as info:
        A.parse(text, path="take.txt")
    err = info.value
    assert (err.path, err.line) == ("take.txt", line)
    assert err.message == f"take.txt:{line}: {message}"


VOCAB_BAD = [
    ("0 10 jabb attack\n", "unknown action 'jabb' for this library (known: "),
    ("0 10 jab defence\n", "'jab' is a attack, not a defence"),
    ("0 10 jab attack leftish\n", "unknown tag 'leftish' (modifiers: left, right, high"),
]


@pytest.mark.parametrize("text, message", VOCAB_BAD)
def test_vocabulary_checks(text: str, message: str) -> None:
    with pytest.raises(MotionFileError) as info:
        A.parse(text, path="t.txt", vocabulary=BOXING)
    assert message in info.value.message and info.value.line == 1


def test_frames_beyond_the_session_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(MotionFileError) as info:
        A.parse("0 10 guard transition\n10 30 jab attack\n", path="t.txt", frames=25)
    assert info.value.line == 2 and "ends at frame 30 but the session has only 25 frames" in info.value.message
    with pytest.raises(MotionFileError) as info:
        A.read(tmp_path / "nope.txt")
    assert "annotation file not found" in info.value.message and info.value.line is None
