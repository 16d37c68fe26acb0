"""Name resolution: styles and their like chains, libraries, characters, props, crowds, action words."""

from __future__ import annotations

import pytest

from compiler.driver import compile_source
from compiler.words import UnknownWord, action_tags, lemmas, spoken_forms, third_person
from dsl.errors import DuplicateNameError, StoryErrors, UnknownNameError

from .catalogs import builtin_catalog, builtin_info

BUILTIN = builtin_catalog()
BOXING = builtin_info("boxing")


def errors(text: str) -> list[tuple[int, str, str | None, type]]:
    with pytest.raises(StoryErrors) as e:
        compile_source(text, "t.story", catalog=BUILTIN)
    return [(x.span.line if x.span else 0, x.message, x.hint, type(x)) for x in e.value.errors]


def messages(text: str) -> list[str]:
    return [m for _, m, _, _ in errors(text)]


# ---- action words -------------------------------------------------------------------------


@pytest.mark.parametrize("words, tags", [
    ("falls", ("fall",)), ("parries", ("parry",)), ("punches", ("punch",)), ("gets up", ("get_up",)),
    ("steps back", ("step_back",)), ("sways back", ("sway_back",)), ("jumps back", ("jump_back",)),
    ("right jab", ("jab", "right")), ("jab right", ("jab", "right")), ("throws a left hook", ("hook", "left")),
    ("lands a body shot", ("body_shot",)), ("falls down", ("fall",)), ("loses balance", ("lose_balance",)),
    ("ducks", ("duck",)), ("high kick", ("kick", "high")), ("fell", ("fall",)), ("staggering", ("stagger",)),
])
def test_action_words_to_tags(words: str, tags: tuple[str, ...]) -> None:
    assert action_tags(tuple(words.split()), BOXING.tags, BOXING.categories) == tags


def test_unknown_action_word() -> None:
    assert action_tags(("throws", "a", "rigth", "jab"), BOXING.tags, BOXING.categories) == UnknownWord(2, "rigth")
    assert action_tags(("the",), BOXING.tags, BOXING.categories) == UnknownWord(0, "the")


def test_word_forms() -> None:
    assert lemmas("parries")[:3] == ["parries", "parry", "parri"]
    assert [third_person(v) for v in ("jab", "punch", "parry", "get_up", "stay")] == [
        "jabs", "punches", "parries", "gets up", "stays"]
    assert spoken_forms({"get_up"}) == {"get_up": "get_up", "get up": "get_up", "gets up": "get_up"}


# ---- styles ----------------------------------------------------------------------------------


def test_like_chains_resolve_in_any_order() -> None:
    text = ("STYLE gamma, like beta:\n    avoids damage 3\nSTYLE beta, like alpha:\n    reads defences 2\n"
            "STYLE alpha, like boxer:\n    keeps 1 m from the opponent\nCAST:\n    X: boxer, gamma, at (0, 0).\n")
    (phase,) = compile_source(text, catalog=BUILTIN).story.characters[0].phases
    assert (phase.competitive.w_d, phase.competitive.w_s, phase.competitive.r_d, phase.competitive.w_b_long) == (
        3.0, 2.0, 1.0, 1000.0)


def test_like_cycles_are_errors() -> None:
    text = ("STYLE alpha, like beta:\n    avoids damage 3\nSTYLE beta, like alpha:\n    avoids damage 2\n"
            "CAST:\n    X: boxer, alpha, at (0, 0).\n")
    assert messages(text) == ["the styles are like each other in a circle: alpha -> beta -> alpha"]


def test_style_names() -> None:
    assert errors("STYLE a, like bokser:\n    avoids damage 3\n") == [
        (1, 'unknown style "bokser"', 'did you mean "boxer"?', UnknownNameError)]
    assert errors("STYLE boxer:\n    avoids damage 3\n")[0][1:3] == (
        '"boxer" is a built-in style; give yours another name', "for example: STYLE my_boxer, like boxer:")
    assert errors("STYLE a:\n    avoids damage 3\nSTYLE a:\n    avoids damage 4\n") == [
        (3, 'the style "a" is defined twice', "the first is on line 1", DuplicateNameError)]


def test_style_field_set_twice_is_a_warning() -> None:
    result = compile_source("STYLE a, like boxer:\n    keeps 1 m from the opponent\n    keeps 2 m from the opponent, weight 3\n",
                            catalog=BUILTIN)
    (w,) = result.warnings
    assert (w.span.line if w.span else 0, w.message) == (3, 'the style "a" sets its distance twice; the last one counts')


# ---- libraries and cast words ------------------------------------------------------------------------


@pytest.mark.parametrize("words, library, style", [
    ("boxer, outboxer", "boxing", "outboxer"),
    ("boxing, infighter", "boxing", "infighter"),
    ("sword, swordsman", "sword", "swordsman"),
    ("runner, chaser", "running", "chaser"),
    ("swordsman", "sword", "swordsman"),
    ("outboxer", "boxing", "outboxer"),
    ("sword", "sword", "swordsman"),
    ("", "boxing", "boxer"),
])
def test_cast_words(words: str, library: str, style: str) -> None:
    sep = ", " if words else ""
    c = compile_source(f"CAST:\n    X: {words}{sep}at (0, 0), green.\n", catalog=BUILTIN).story.characters[0]
    assert (c.library, c.phases[0].style, c.colour_name) == (library, style, "green")


@pytest.mark.parametrize("line, message, hint", [
    ("X: boxr, outboxer, at (0, 0).", 'unknown motion library "boxr"', 'did you mean "boxer"?'),
    ("X: boxer, outboxr, at (0, 0).", 'unknown style "outboxr"', 'did you mean "outboxer"?'),
    ("X: swordsmn, at (0, 0).", '"swordsmn" is not a style, a motion library or a colour', 'did you mean "swordsman"?'),
    ("X: outboxer, bleu, at (0, 0).", '"bleu" is not a colour or a motion library', 'did you mean "blue"?'),
    ("X: boxer, red, at (0, 0), blue.", "X has two colours", None),
    ("X: runner, at (0, 0).", "X needs a style", "for example: boxer, chaser, infighter, outboxer, runaway, swordsman"),
    ("X: boxer.", "where does X start? add at (x, y)", None),
    ("X: boxer, at (0, 0), facing Y.", 'unknown character "Y"', None),
    ("X: boxer, at (0, 0), facing X.", "X cannot face itself", None),
    ("CAMERA: boxer, at (0, 0).", '"CAMERA" is a word of the language and cannot name a character', None),
])
def test_cast_errors(line: str, message: str, hint: str | None) -> None:
    ((_, got, got_hint, _),) = errors(f"CAST:\n    {line}\n")
    assert (got, got_hint) == (message, hint)


def test_motions_accepts_role_words() -> None:
    story = compile_source("Motions: swordsman\nCAST:\n    X: swordsman, at (0, 0).\n", catalog=BUILTIN).story
    assert story.default_library == "sword"


# ---- names in beats ------------------------------------------------------------------------------------

HEAD = "CAST:\n    HERO: boxer, at (0, 0).\n    BRUTE: boxer, at (1, 0).\nPROP CAR: box 4 m by 2 m at (9, 9).\nSCENE 1\n"


@pytest.mark.parametrize("beat, message, hint", [
    ("HERO fights BRUTEE.", 'unknown character "BRUTEE"', 'did you mean "BRUTE"?'),
    ("HERO fights CAR.", "CAR is a prop, not a character", None),
    ("HERO fights like a boxr.", 'unknown style "boxr"', 'did you mean "boxer"?'),
    ("SPIRAL's red side falls.", 'unknown crowd "SPIRAL"', "define it with CROWD NAME:"),
    ("HERO slashes.", 'unknown action "slashes": HERO\'s motions (boxing) have no such action',
     '"slashes" is an action of the sword motions'),
    ("HERO never jbas.", 'unknown action "jbas": HERO\'s motions (boxing) have no such action', 'did you mean "jabs"?'),
    ("HERO chasse BRUTE.", 'unknown verb "chasse"', 'did you mean "chase"?'),
    ("When HERO and BRUTE reach the last check point, HERO falls.", "When ... reaches ... names one character", None),
    ("HERO moves along the spiral, 3 m.", "HERO is not in a crowd, so it has no spiral to move along",
     "use: follow the path ..., or: goes to (x, y)"),
    ("At (1, 1), HERO fights BRUTE.", "a fight starts at a time, not at a place or a check point",
     "write it as: From 0:20, ..."),
    ("HERO's intelligence is 0.", "intelligence is a whole number from 1 to 6, not 0",
     "it is how many actions ahead the character thinks (the paper finds 4 is plenty)"),
])
def test_beat_names(beat: str, message: str, hint: str | None) -> None:
    got = errors(HEAD + beat + "\n")
    assert [(m, h) for _, m, h, _ in got] == [(message, hint)]


def test_duplicate_names_across_kinds() -> None:
    text = "CAST:\n    CAR: boxer, at (0, 0).\nPROP CAR: box 4 m by 2 m at (9, 9).\nCROWD CAR:\n    1 pairs of boxers\n    on a circle of radius 2 m around (0, 0)\n"
    assert [(line, m) for line, m, _, _ in errors(text)] == [
        (3, '"CAR" is already the name of a character'), (4, '"CAR" is already the name of a character')]


# ---- crowds ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("body, message", [
    ("    on a circle of radius 2 m around (0, 0)\n", "CROWD C needs a line saying who is in it"),
    ("    2 pairs of boxers\n", "CROWD C needs a layout"),
    ("    0 pairs of boxers\n    on a circle of radius 2 m around (0, 0)\n", "a crowd has from 1 to 500 pairs, not 0"),
    ("    2 pairs of boxrs\n    on a circle of radius 2 m around (0, 0)\n", 'unknown motion library "boxrs"'),
    ("    9 pairs of boxers\n    in a grid of 2 by 2, 3 m apart\n", "a grid of 2 by 2 has room for 4 pairs, not 9"),
    ("    2 pairs of runners\n    in a grid of 2 by 2, 3 m apart\n", "CROWD C needs styles, for example: chaser against runaway"),
    ("    2 pairs of boxers\n    on a spiral around (0, 0) from 5 m to 2 m\n",
     "the spiral must grow outward: from the smaller radius to the larger"),
])
def test_crowd_errors(body: str, message: str) -> None:
    assert messages("CROWD C:\n" + body)[0] == message


def test_the_red_side_needs_a_crowd_when_there_are_several() -> None:
    crowds = "".join(f"CROWD {n}:\n    2 pairs of boxers\n    on a circle of radius 4 m around ({x}, 0)\n"
                     for n, x in (("A", 0), ("B", 20)))
    assert messages(crowds + "SCENE 1\nthe red side falls.\n") == ["which crowd? name it, for example: each pair of SPIRAL"]
    story = compile_source(crowds + "SCENE 1\nB's red side knocks down the blue side.\n", catalog=BUILTIN).story
    assert story.character("B_BLUE_01").requirements[0].by == "B_RED_01"
    assert story.character("A_BLUE_01").requirements == ()


def test_crowded_layout_warns() -> None:
    result = compile_source("CROWD C:\n    8 pairs of boxers\n    on a circle of radius 1 m around (0, 0)\n", catalog=BUILTIN)
    assert [w.message for w in result.warnings] == [
        "fighters of different pairs of C start 0.03 m apart; they may collide"]


@pytest.mark.parametrize("text, what", [
    ("CAST:\n    HERO: boxer, at (0, 0).\nEXT. A\nNOBODY falls.\n", "character"),
    ("CAST:\n    HERO: boxer, at (0, 0).\nEXT. A\nNOWHERE's red side falls.\n", "crowd"),
    ("CAST:\n    HERO: boxer, bokser, at (0, 0).\n", "style"),
    ("Motions: boksing\n", "library"),
    ("CAST:\n    HERO: boxer, outboxer, bleu, at (0, 0).\n", "colour"),
    ("CAST:\n    HERO: boxer, at (0, 0).\nEXT. A\nHERO fites.\n", "verb"),
    ("CAST:\n    HERO: boxer, at (0, 0).\nEXT. A\nHERO must slash.\n", "action"),
])
def test_an_unknown_name_says_what_it_would_name(text: str, what: str) -> None:
    with pytest.raises(StoryErrors) as e:
        compile_source(text, "t.story", catalog=BUILTIN)
    assert [(type(x), x.what) for x in e.value.errors] == [(UnknownNameError, what)]


def test_a_broken_line_hides_the_unknown_names_it_may_define() -> None:
    """The CAST line of HERO is broken: HERO's beat says nothing more; an unknown colour still does."""
    text = "CAST:\n    HERO: boxer at (0, 0).\n    BRUTE: boxer, outboxer, bleu, at (1, 0).\nEXT. A\nHERO falls.\n"
    with pytest.raises(StoryErrors) as e:
        compile_source(text, "t.story", catalog=BUILTIN)
    assert [(x.span.line if x.span else 0, type(x).__name__) for x in e.value.errors] == [
        (2, "StorySyntaxError"), (3, "UnknownNameError")]
