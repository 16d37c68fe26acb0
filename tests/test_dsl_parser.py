"""dsl.parser.parse: every construct of the language parses into the typed AST, with true positions."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest
from lark import Lark, logger as lark_logger

import dsl.parser
from dsl import ast
from dsl.errors import Span, StoryErrors
from dsl.parser import START_RULES, describe_terminal, grammar, parse

STORIES = Path(__file__).resolve().parent.parent / "stories"

HEADER = "Title: T\n\nCAST:\n    HERO: boxer, at (0, 0).\n    BRUTE: boxer, at (1, 0).\n\nEXT. STREET - NIGHT\n\n"


def beat(line: str) -> ast.Beat:
    story = parse(HEADER + line + "\n", "t.story")
    (b,) = story.scenes[0].beats
    return b


def clause(line: str) -> ast.Clause:
    return beat(line).clause


def names(subject: ast.Subject) -> list[str]:
    return [r.text for r in subject.refs if isinstance(r, ast.Name)]


# ---- the grammar itself ------------------------------------------------------


def test_grammar_has_no_conflicts() -> None:
    """Shift/reduce conflicts are resolved silently by lark; the grammar must have none."""
    records: list[logging.LogRecord] = []

    class Keep(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            records.append(record)

    handler = Keep(level=logging.WARNING)
    old = lark_logger.level
    lark_logger.addHandler(handler)
    lark_logger.setLevel(logging.WARNING)
    try:
        Lark.open("story.lark", rel_to=dsl.parser.__file__, parser="lalr", start=list(START_RULES), debug=True)
    finally:
        lark_logger.removeHandler(handler)
        lark_logger.setLevel(old)
    assert [r.getMessage() for r in records] == []


def test_every_terminal_has_words_for_animators() -> None:
    for t in grammar().terminals:
        words = describe_terminal(t.name)
        assert t.name not in words and "ANON" not in words, (t.name, words)


# ---- the two stories -----------------------------------------------------------


def test_knockout_parses_with_positions() -> None:
    story = parse((STORIES / "knockout.story").read_text(), "knockout.story")
    assert [e.key for e in story.title_page] == ["title", "seed", "length", "motions"]
    assert story.title_page[2].value == ast.Time(40.0, span=Span(3, 9, 3, 12, "knockout.story"))
    (brawler,) = story.styles
    assert (brawler.name.text, brawler.like.text if brawler.like else None) == ("brawler", "infighter")
    assert [(s.key, s.value) for s in brawler.settings] == [
        ("r_d", 0.6), ("w_r", 10.0), ("w_b_short", 1000.0), ("w_b_long", 1000.0), ("w_d", 10.0)]
    hero, brute = story.cast
    assert hero.name.span == Span(12, 5, 12, 9, "knockout.story")
    assert [w.text for w in hero.words] == ["boxer", "outboxer", "blue"]
    assert hero.intelligence is not None and hero.intelligence.value == 2
    assert isinstance(hero.facing, ast.Name) and hero.facing.text == "BRUTE"
    assert (brute.at.x, brute.at.y) == (1.2, 0.0) if brute.at else False
    (car,) = story.props
    assert car.route is not None and car.route.speed.metres_per_second == 8.0
    assert car.starts is not None and car.starts.seconds == 30.0
    (scene,) = story.scenes
    assert scene.heading == "EXT. STREET - NIGHT"
    kinds = [type(b.clause).__name__ for b in scene.beats]
    assert kinds == ["Fight", "FollowPath", "Action", "FightsLike", "CameraFollow"]
    path = scene.beats[1].clause
    assert isinstance(path, ast.FollowPath)
    assert [(p.point.x, p.point.y, p.time.seconds if p.time else None) for p in path.points] == [
        (2, 0, None), (5, 3, 12), (8, 9, 24), (9, 14, 32)]
    assert path.points[1].time is not None and path.points[1].time.span == Span(20, 50, 20, 54, "knockout.story")


def test_alley_parses() -> None:
    story = parse((STORIES / "alley.story").read_text(), "alley.story")
    assert [s.heading for s in story.scenes] == ["EXT. MARKET - DAY", "INT. ALLEY - CONTINUOUS"]
    ally = story.cast[2]
    assert ally.enters is not None and ally.enters.seconds == 20
    knock = story.scenes[1].beats[1].clause
    assert isinstance(knock, ast.KnockDown)
    assert names(knock.attackers) == ["ALLY"] and names(knock.victims) == ["ENEMY"]
    assert knock.qualifiers == (ast.AtPlace(knock.qualifiers[0].point, span=knock.qualifiers[0].span),)  # type: ignore[union-attr]


# ---- title page ----------------------------------------------------------------


@pytest.mark.parametrize("line, key, value", [
    ("Title: Knockout in the Street", "title", "Knockout in the Street"),
    ("author:   A. Nimator  ", "author", "A. Nimator"),
    ("Seed: 7", "seed", 7.0),
    ("Length: 1:05", "length", 65.0),
    ("Duration: 40 s", "length", 40.0),
    ("Frame rate: 24", "frame_rate", 24.0),
    ("FPS: 60 fps", "frame_rate", 60.0),
    ("Motions: sword", "motions", "sword"),
])
def test_title_page(line: str, key: str, value: object) -> None:
    (entry,) = parse(line + "\n").title_page
    assert entry.key == key
    v = entry.value
    got = v.text if isinstance(v, (ast.Text, ast.Word)) else v.seconds if isinstance(v, ast.Time) else v.value
    assert got == value


# ---- values ---------------------------------------------------------------------


@pytest.mark.parametrize("text, seconds", [
    ("12s", 12), ("1.5s", 1.5), ("0:12", 12), ("1:05", 65), ("2 min", 120), ("3 seconds", 3), ("0:07.5", 7.5),
])
def test_times(text: str, seconds: float) -> None:
    b = beat(f"At {text}, HERO falls.")
    assert isinstance(b.prefix, ast.AtTime) and b.prefix.time.seconds == seconds


@pytest.mark.parametrize("text, metres", [("0.8 m", 0.8), ("80 cm", 0.8), ("2m", 2), ("3 metres", 3)])
def test_distances(text: str, metres: float) -> None:
    c = clause(f"CAMERA orbits (0, 0) at {text}.")
    assert isinstance(c, ast.CameraOrbit) and c.distance.metres == pytest.approx(metres)


# ---- definitions ----------------------------------------------------------------


def test_style_sentences() -> None:
    text = """STYLE s:
    keeps 2 m from the opponent, weight 10
    faces 30 deg off the opponent, weight 4
    faces the opponent
    deals damage 1000
    deals short-range damage 7, long-range damage 8
    avoids damage 9
    reads defences 11
    catches 100000
    escapes 12
    follows paths 13
    keeps heading 14
    obeys directions 15
    avoids repeating 16.
"""
    (style,) = parse(text).styles
    assert [(s.key, s.value) for s in style.settings] == [
        ("r_d", 2), ("w_r", 10), ("q_d", 30), ("w_q", 4), ("q_d", 0), ("w_b_short", 1000), ("w_b_long", 1000),
        ("w_b_short", 7), ("w_b_long", 8), ("w_d", 9), ("w_s", 11), ("w_catch", 100000), ("w_caught", 12),
        ("w_p", 13), ("coop_w_q", 14), ("w_a", 15), ("w_repeat", 16),
    ]


def test_cast_fields_in_any_order() -> None:
    text = "cast:\n    ALLY: sword, team GOOD, #3366FF, enters at 0:20, facing 90 deg, intelligence 3, at (12, 6)\n"
    (ally,) = parse(text).cast
    assert [w.text for w in ally.words] == ["sword"]
    assert ally.colour is not None and ally.colour.text == "#3366ff"
    assert isinstance(ally.facing, ast.Angle) and ally.facing.degrees == 90
    assert ally.enters is not None and ally.enters.seconds == 20
    assert isinstance(ally.team, ast.Name) and ally.team.text == "GOOD"


def test_standing_prop() -> None:
    (bench,) = parse("PROP BENCH: box 2 m by 50 cm by 45 cm at (-4, -3), facing 90 deg, brown.\n").props
    assert (bench.length.metres, bench.width.metres, bench.height.metres if bench.height else None) == (2, .5, .45)
    assert bench.route is None and bench.at is not None and bench.facing is not None
    assert isinstance(bench.colour, ast.Word) and bench.colour.text == "brown"


def test_table_rows() -> None:
    story = parse("TABLE:\n    duck against right jab: 0.75\n    jump back against upwards kick: 0.25\n")
    assert [(r.action.words, r.against.words, r.value.value) for r in story.table] == [
        (("duck",), ("right", "jab"), 0.75), (("jump", "back"), ("upwards", "kick"), 0.25)]


def test_crowd_block() -> None:
    text = """CROWD SPIRAL:
    12 pairs of boxers, infighter against outboxer, intelligence 4 against 2
    on a spiral around (0, 0) from 2 m to 12 m
    each pair moves along the spiral inward, 4 m by 0:20.
    the red side knocks down the blue side at the last check point.
"""
    (crowd,) = parse(text).crowds
    (pairs,) = crowd.pairs
    assert pairs.count.value == 12 and pairs.performers.text == "boxers"
    assert [s.text for s in pairs.styles] == ["infighter", "outboxer"]
    assert [n.value for n in pairs.intelligence] == [4, 2]
    (layout,) = crowd.layouts
    assert isinstance(layout, ast.SpiralLayout) and (layout.inner.metres, layout.outer.metres) == (2, 12)
    move, knock = (b.clause for b in crowd.beats)
    assert isinstance(move, ast.MoveAlong) and move.direction == "inward" and move.by is not None
    assert isinstance(knock, ast.KnockDown)
    assert knock.attackers.refs[0] == ast.CrowdSide(None, "red", span=knock.attackers.refs[0].span)


@pytest.mark.parametrize("line, layout", [
    ("on a circle of radius 6 m around (0, 0)", ast.CircleLayout),
    ("in a grid of 4 by 3, 3 m apart", ast.GridLayout),
    ("in a grid of 4 by 3 3 m apart around (5, 5).", ast.GridLayout),
])
def test_crowd_layouts(line: str, layout: type) -> None:
    (crowd,) = parse(f"CROWD C:\n    2 pairs of runners, chaser against runaway\n    {line}\n").crowds
    assert isinstance(crowd.layouts[0], layout)


# ---- beats ------------------------------------------------------------------------


def test_fight_forms() -> None:
    a = clause("HERO and BRUTE fight.")
    assert isinstance(a, ast.Fight) and names(a.fighters) == ["HERO", "BRUTE"] and a.opponents is None
    b = clause("HERO fights BRUTE.")
    assert isinstance(b, ast.Fight) and b.opponents is not None and names(b.opponents) == ["BRUTE"]


def test_chase_and_flee_are_one_clause() -> None:
    a = clause("A, B and C chase D.")
    assert isinstance(a, ast.Chase) and names(a.chasers) == ["A", "B", "C"] and names(a.runaways) == ["D"]
    b = clause("D runs away from A.")
    assert isinstance(b, ast.Chase) and names(b.chasers) == ["A"] and names(b.runaways) == ["D"]


def test_path_forms() -> None:
    p = clause("HERO follows the path (1, 2), +(3, 4) by 0:10.")
    assert isinstance(p, ast.FollowPath)
    assert [(pt.point.x, pt.relative, pt.time.seconds if pt.time else None) for pt in p.points] == [
        (1, False, None), (3, True, 10)]
    g = clause("HERO goes to (5, 5) at 0:12.")
    assert isinstance(g, ast.FollowPath) and len(g.points) == 1
    t = clause("HERO moves toward (0, 0), 6 m by 0:30.")
    assert isinstance(t, ast.MoveToward) and t.distance.metres == 6


@pytest.mark.parametrize("line, modality, words, qualifiers", [
    ("BRUTE must not fall before 0:30.", "must_not", ("fall",), [ast.Before]),
    ("HERO never kicks.", "must_not", ("kicks",), []),
    ("HERO doesn\u2019t kick after 0:10.", "must_not", ("kick",), [ast.After]),
    ("BRUTE falls between 0:10 and 0:20.", "must", ("falls",), [ast.Between]),
    ("HERO throws a right jab at 0:05.", "must", ("throws", "a", "right", "jab"), [ast.AtTime]),
    ("BRUTE gets up at (9, 14).", "must", ("gets", "up"), [ast.AtPlace]),
    ("BRUTE falls at the last check point.", "must", ("falls",), [ast.AtCheckPoint]),
])
def test_action_forms(line: str, modality: str, words: tuple[str, ...], qualifiers: list[type]) -> None:
    c = clause(line)
    assert isinstance(c, ast.Action)
    assert (c.modality, c.words.words, [type(q) for q in c.qualifiers]) == (modality, words, qualifiers)


@pytest.mark.parametrize("line, prefix", [
    ("At (9, 14), BRUTE falls.", ast.AtPlace),
    ("At 0:30, BRUTE falls.", ast.AtTime),
    ("From 0:20, HERO fights like a brawler.", ast.FromTime),
    ("When HERO reaches the last check point, BRUTE falls.", ast.WhenReaches),
])
def test_prefixes(line: str, prefix: type) -> None:
    assert isinstance(beat(line).prefix, prefix)


@pytest.mark.parametrize("text, index", [
    ("the last check point", None), ("the 2nd check point", 2), ("check point 3", 3), ("the first checkpoint", 1),
    ("the final check-point", None),
])
def test_check_point_references(text: str, index: int | None) -> None:
    b = beat(f"When HERO reaches {text}, BRUTE falls.")
    assert isinstance(b.prefix, ast.WhenReaches) and b.prefix.checkpoint.index == index


def test_other_beats() -> None:
    assert isinstance(clause("ALLY knocks BRUTE down."), ast.KnockDown)
    i = clause("BRUTE's intelligence is 2.")
    assert isinstance(i, ast.IntelligenceChange) and i.value.value == 2
    assert isinstance(clause("CAMERA shows the whole scene."), ast.CameraWhole)
    f = clause("Camera follows HERO, BRUTE and ALLY.")
    assert isinstance(f, ast.CameraFollow) and names(f.targets) == ["HERO", "BRUTE", "ALLY"]


def test_crowd_subjects() -> None:
    c = clause("SPIRAL\u2019s red side knocks down SPIRAL's blue side.")
    assert isinstance(c, ast.KnockDown)
    assert c.attackers.refs[0] == ast.CrowdSide(ast.Name("SPIRAL", span=c.attackers.refs[0].crowd.span),  # type: ignore[union-attr]
                                                "red", span=c.attackers.refs[0].span)
    p = clause("each pair of SPIRAL follows the path +(2, 0).")
    assert isinstance(p, ast.FollowPath) and isinstance(p.subject.refs[0], ast.EachPair)
    q = clause("SPIRAL's pairs move toward (0, 0), 1 m.")
    assert isinstance(q, ast.MoveToward) and isinstance(q.subject.refs[0], ast.EachPair)


# ---- the shape of the file -------------------------------------------------------------


def test_comments_and_hex_colours() -> None:
    text = "# a comment\nCAST: # the cast\n    HERO: boxer, #3366ff, at (0, 0). # blue-ish\n#FFFFFF is a comment\n"
    (hero,) = parse(text).cast
    assert hero.colour is not None and hero.colour.text == "#3366ff"


def test_long_lines_continue_on_deeper_lines() -> None:
    text = HERO_AND_BRUTE = HEADER + "HERO and BRUTE follow the path (2, 0),\n    (5, 3) at 0:12,  # halfway\n    (9, 14) at 0:32.\nBRUTE falls.\n"
    story = parse(text)
    path, fall = (b.clause for b in story.scenes[0].beats)
    assert isinstance(path, ast.FollowPath) and len(path.points) == 3
    assert path.points[2].span.line == 11 and path.points[2].span.column == 5
    assert isinstance(fall, ast.Action)
    del HERO_AND_BRUTE


def test_crlf_bom_tabs_and_case() -> None:
    text = "\ufeffTitle: T\r\ncast:\r\n\tHERO: boxer, at (0, 0).\r\n  \t BRUTE: boxer, at (1, 0).\r\nint. gym\r\nHERO AND BRUTE FIGHT.\r\n"
    story = parse(text)
    assert [c.name.text for c in story.cast] == ["HERO", "BRUTE"]
    assert story.title_page[0].span == Span(1, 1, 1, 9, "<story>")
    assert isinstance(story.scenes[0].beats[0].clause, ast.Fight)


def test_unindented_cast_lines_still_belong_to_the_cast() -> None:
    story = parse("CAST:\nHERO: boxer, at (0, 0).\nBRUTE: boxer, at (1, 0).\n\nEXT. A\n")
    assert [c.name.text for c in story.cast] == ["HERO", "BRUTE"]


def test_definitions_may_follow_scenes() -> None:
    story = parse(HEADER + "HERO falls.\nPROP BOX: box 1 m by 1 m at (3, 3).\nBRUTE falls.\n")
    assert len(story.props) == 1 and len(story.scenes[0].beats) == 2


def test_empty_and_comment_only_files() -> None:
    for text in ("", "\n\n", "# only a comment\n", "\ufeff"):
        story = parse(text)
        assert story.cast == () and story.scenes == ()


def test_parse_reports_every_broken_line() -> None:
    with pytest.raises(StoryErrors) as e:
        parse(HEADER + "HERO fights.\nHERO fites BRUTE.\nBRUTE falls\nHERO @ BRUTE.\n")
    assert [(x.span.line, x.span.column) for x in e.value.errors if x.span] == [(10, 6), (11, 12), (12, 6)]
    assert e.value.errors[0].message == 'unknown verb "fites"'


def test_what_animators_also_write() -> None:
    assert isinstance(clause("HERO and BRUTE fight each other."), ast.Fight)
    until = clause("BRUTE must not fall until 0:30.")
    assert isinstance(until, ast.Action) and isinstance(until.qualifiers[0], ast.Before)
    assert isinstance(clause("The camera follows HERO."), ast.CameraFollow)
    story = parse("STYLE brawler like infighter\n    stays 0.6 m from the opponent\n    deals 1000 damage\n"
                      "    avoids 10 damage\nCAST\n    HERO: boxer, at (0, 0).\n")
    assert [(s.key, s.value) for s in story.styles[0].settings] == [
        ("r_d", 0.6), ("w_b_short", 1000), ("w_b_long", 1000), ("w_d", 10)]
    assert story.styles[0].like is not None and len(story.cast) == 1


def test_fights_with_names_the_motion_libraries() -> None:
    text = "SCENE 1\nFrom 0:08, RUNNER fights with the boxing motions.\nRUNNER fights with running and boxing motion.\n"
    beats = parse(text, "s.story").scenes[0].beats
    assert [type(b.clause).__name__ for b in beats] == ["FightsWith", "FightsWith"]
    assert [[w.text for w in b.clause.libraries] for b in beats] == [["boxing"], ["running", "boxing"]]  # type: ignore[union-attr]
    word = beats[0].clause.libraries[0]  # type: ignore[union-attr]
    assert (word.span.line, word.span.column, word.span.end_column) == (2, 35, 41)
