"""The error table: broken stories, each with the exact line:column, message and hint it must give.

Each case edits one of the two stories of LANGUAGE.md (replacing the first
occurrence of a piece of text) and lists every problem ``compile_source``
reports, in source order.  Warnings (``warning: ...``) come from stories that
still compile.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler.driver import compile_source
from dsl.errors import StoryErrors

from .catalogs import builtin_catalog

STORIES = Path(__file__).resolve().parent.parent / "stories"
KNOCKOUT = (STORIES / "knockout.story").read_text()
ALLEY = (STORIES / "alley.story").read_text()
BUILTIN = builtin_catalog()

Problem = tuple[str, str, "str | None"]

CASES: list[tuple[str, str, str, list[Problem]]] = [
    (KNOCKOUT, 'HERO and BRUTE fight.', 'HERO and BRUTE figth.', [('19:16', 'unknown verb "figth"', 'did you mean "fight"?')]),
    (KNOCKOUT, 'HERO and BRUTE fight.', 'HERO and BRUTE fight', [('19:21', 'a beat ends with a full stop', None)]),
    (KNOCKOUT, 'Seed: 7', 'Seed: seven', [('2:7', 'expected a number, found "seven"', None)]),
    (KNOCKOUT, 'Length: 40s', 'Length: 40', [('3:9', '"40" needs a unit to be a time', 'write a time like "40s" or "0:40"')]),
    (KNOCKOUT, 'Title: Knockout', 'Titel: Knockout', [('1:1', 'unknown title page key "Titel"', 'did you mean "Title"?')]),
    (KNOCKOUT, 'follow the path', 'follow teh path', [('20:23', 'expected "the", found "teh"', 'did you mean "the"?')]),
    (KNOCKOUT, '(2, 0), (5, 3)', '(2, 0, (5, 3)', [('20:37', 'expected ")" to close the point, found ","', None)]),
    (KNOCKOUT, 'STYLE brawler', 'STYLE Brawler', [('6:7', 'expected a style name in lower case, like brawler, found "Brawler"', 'styles, libraries, actions and colours are written in lower case: "brawler"')]),
    (KNOCKOUT, 'boxer, outboxer,', 'boxer, outboxr,', [('12:18', 'unknown style "outboxr"', 'did you mean "outboxer"?')]),
    (KNOCKOUT, 'BRUTE must not', 'BRUTEE must not', [('21:1', 'unknown character "BRUTEE"', 'did you mean "BRUTE"?')]),
    (KNOCKOUT, 'not fall before', 'not fal before', [('21:16', 'unknown action "fal": BRUTE\'s motions (boxing) have no such action', 'did you mean "fall"?')]),
    (KNOCKOUT, 'intelligence 4', 'intelligence 9', [('13:41', 'intelligence is a whole number from 1 to 6, not 9', 'it is how many actions ahead the character thinks (the paper finds 4 is plenty)')]),
    (KNOCKOUT, 'HERO and BRUTE fight.', 'HERO fights HERO.', [('19:1', 'HERO cannot fight itself', None)]),
    (KNOCKOUT, '(8, 9) at 0:24', '(8, 9) at 0:10', [('20:66', "HERO's check point times go backwards: 0:10 comes after 0:12", None)]),
    (ALLEY, 'HERO and ENEMY fight.', 'HERO and ALLY fight.', [('13:1', 'ALLY enters at 0:20, but this beat happens at 0:00', 'move the beat to a later scene, or write: From 0:20, ...'), ('18:1', 'ALLY enters at 0:20, but this beat happens at 0:00', 'move the beat to a later scene, or write: From 0:20, ...'), ('19:1', 'ALLY enters at 0:20, but this beat happens at 0:00', 'move the beat to a later scene, or write: From 0:20, ...')]),
    (KNOCKOUT, 'BRUTE: boxer', 'HERO: boxer', [('12:62', 'unknown character "BRUTE"', None), ('13:5', '"HERO" is already the name of a character', 'defined on line 12'), ('19:10', 'unknown character "BRUTE"', None), ('20:10', 'unknown character "BRUTE"', None), ('21:1', 'unknown character "BRUTE"', None), ('23:25', 'unknown character "BRUTE"', None)]),
    (KNOCKOUT, 'STYLE brawler, like infighter:', 'STYLE brawler, like brawler:', [('6:21', 'the styles are like each other in a circle: brawler -> brawler', None)]),
    (KNOCKOUT, 'Motions: boxing', 'Motions: boxng', [('4:10', 'unknown motion library "boxng"', 'did you mean "boxing"?')]),
    (KNOCKOUT, 'like a brawler.', 'like a brawlr.', [('22:31', 'unknown style "brawlr"', 'did you mean "brawler"?')]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'At 0:30, HERO jbas.', [('23:15', 'unknown action "jbas": HERO\'s motions (boxing) have no such action', 'did you mean "jabs"?')]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'Seed: 3', [('23:1', 'Seed belongs on the title page, at the top of the file', None)]),
    (KNOCKOUT, ', red.', ', rde.', [('13:57', 'unknown colour "rde"', 'did you mean "red"?')]),
    (KNOCKOUT, 'before 0:30.', 'before .', [('21:28', 'expected a time like 0:12 or 12s, found "."', None)]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'CAMERA orbits (0, 0) at 6.', [('23:25', '"6" needs a unit to be a distance', 'write a distance like "6 m" or "6 cm"')]),
    (KNOCKOUT, 'to (25, 14) at 8 m/s', 'to (25, 14)', [('15:57', 'expected "at", found ","', None)]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'When HERO reaches check point 9, BRUTE falls.', [('23:19', 'HERO has only 4 check points', 'give check points with: ... follow the path (x, y), ...')]),
    (KNOCKOUT, 'before 0:30.', 'before 0:50.', [('21:28', 'warning: 0:50 is after the end of the story (Length 0:40)', None)]),
    (KNOCKOUT, '(9, 14) at 0:32', '(40, 14) at 0:26', [('20:84', 'warning: HERO cannot reach (40, 14) by 0:26: 32.4 m in 2.0 s needs 16.2 m/s, and the boxing motions reach 3 m/s (nor can BRUTE)', 'give it more time or a shorter path')]),
    (KNOCKOUT, '    avoids damage 10', '    avoids damage 10\n    deals damage 5', [('10:18', 'warning: the style "brawler" sets its short-range damage and long-range damage twice; the last one counts', 'first set on line 8')]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'CAMERA follows HERO and CAR.', [('23:25', 'CAR is a prop, not a character', None)]),
    (KNOCKOUT, 'HERO and BRUTE fight.', 'HERO fights.', [('19:1', 'who does HERO fight?', 'write: HERO fights NAME.')]),
    (KNOCKOUT, 'EXT. STREET - NIGHT\n', '', [('18:1', 'this beat comes before the first scene heading', 'open a scene first with a heading like EXT. STREET - NIGHT'), ('19:1', 'this beat comes before the first scene heading', 'open a scene first with a heading like EXT. STREET - NIGHT'), ('20:1', 'this beat comes before the first scene heading', 'open a scene first with a heading like EXT. STREET - NIGHT'), ('21:1', 'this beat comes before the first scene heading', 'open a scene first with a heading like EXT. STREET - NIGHT'), ('22:1', 'this beat comes before the first scene heading', 'open a scene first with a heading like EXT. STREET - NIGHT')]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'At (9, 14), HERO falls at (1, 1).', [('23:24', 'this beat names two places', None)]),
    (KNOCKOUT, 'From 0:20', 'From 1:75', [('22:6', '"1:75" has 75 seconds; a minute has 60', 'write "2:15"')]),
    (KNOCKOUT, 'HERO and BRUTE fight.', 'A and B chase C.', [('19:1', 'unknown character "A"', None)]),
    (KNOCKOUT, 'HERO and BRUTE fight.', 'each pair follows the path (1, 1).', [('19:1', 'which crowd? name it, for example: each pair of SPIRAL', None)]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'HERO knocks down HERO.', [('23:1', 'HERO cannot knock itself down', None)]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'BRUTE falls between 0:20 and 0:10.', [('23:30', 'the window ends before it starts', 'write the earlier time first: between 0:10 and 0:20')]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'HERO fites BRUTE.', [('23:6', 'unknown verb "fites"', 'did you mean "fights"?')]),
    (KNOCKOUT, 'HERO: boxer, outboxer,', 'HERO: boxer, outboxer, intelligence 2, intelligence 3,', [('12:57', "HERO's intelligence is given twice", None)]),
    (KNOCKOUT, 'PROP CAR', 'PROP BRUTE', [('15:6', '"BRUTE" is already the name of a character', 'defined on line 13')]),
    (KNOCKOUT, 'CAMERA follows HERO and BRUTE.', 'CAMERA follows HERO and\nBRUTE.', [('23:24', 'the line ends too early: expected a name in capitals like HERO, "each" or "the"', None), ('24:6', 'expected a comma ",", an action like falls, "\'s", "and", "catches", ..., found "."', None)]),
]


def problems(text: str) -> list[Problem]:
    try:
        result = compile_source(text, "s.story", catalog=BUILTIN)
    except StoryErrors as e:
        return [(f"{x.span.line}:{x.span.column}" if x.span else "", x.message, x.hint) for x in e.errors]
    return [(f"{w.span.line}:{w.span.column}" if w.span else "", "warning: " + w.message, w.hint)
            for w in result.warnings]


@pytest.mark.parametrize("base, old, new, expected", CASES, ids=[c[2][:40] for c in CASES])
def test_error_table(base: str, old: str, new: str, expected: list[Problem]) -> None:
    assert old in base
    assert problems(base.replace(old, new, 1)) == expected


def test_the_misspelt_story_of_the_issue() -> None:
    """``HERO and BRUTE figth.``: one error, with line, column, caret and a suggestion."""
    text = KNOCKOUT.replace("HERO and BRUTE fight.", "HERO and BRUTE figth.")
    with pytest.raises(StoryErrors) as e:
        compile_source(text, "knockout.story", catalog=BUILTIN)
    assert e.value.format() == (
        'knockout.story:19:16: error: unknown verb "figth"\n'
        "    HERO and BRUTE figth.\n"
        "                   ^~~~~\n"
        'did you mean "fight"?'
    )


def test_errors_come_in_source_order_from_every_stage() -> None:
    text = KNOCKOUT.replace("Seed: 7", "Seed: seven").replace("intelligence 4", "intelligence 9").replace(
        "HERO and BRUTE fight.", "HERO fights HERO.").replace("before 0:30", "before 0:30 please")
    lines = [p[0] for p in problems(text)]
    assert lines == ["2:7", "13:41", "19:1", "21:33"]


def test_names_defined_on_broken_lines_are_not_reported_again() -> None:
    text = KNOCKOUT.replace("HERO: boxer, outboxer, intelligence 2,", "HERO: boxer, outboxer, inteligence 2,")
    assert problems(text) == [("12:28", 'unknown word "inteligence"', 'did you mean "intelligence"?')]
