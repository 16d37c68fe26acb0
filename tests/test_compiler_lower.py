"""Lowering: the terms each construct and each beat form produces in the CompiledStory."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

from compiler import constants as C
from compiler.compiled import (
    CameraDirective, Character, CheckPoint, CombinationRecord, CompetitiveTerms, CompiledStory,
    CooperativeTerms, Opponent, Requirement,
)
from compiler.driver import compile_source
from compiler.libraries import LibraryCatalog, LibraryInfo

from .catalogs import FakeCatalog, builtin_catalog

ROOT = Path(__file__).resolve().parent.parent
BUILTIN = builtin_catalog()

CAST = """CAST:
    HERO: boxer, outboxer, intelligence 2, at (0, 0), blue.
    BRUTE: boxer, infighter, at (1, 0), red.
"""


def story(beats: str = "", *, cast: str = CAST, defs: str = "", title: str = "Title: T\nLength: 60s\n",
          catalog: LibraryCatalog = BUILTIN) -> CompiledStory:
    text = f"{title}\n{defs}\n{cast}\nEXT. STREET - NIGHT\n{beats}\n"
    result = compile_source(text, "t.story", catalog=catalog)
    return result.story


def char(s: CompiledStory, name: str) -> Character:
    return s.character(name)


# ---- built-in styles (paper, Tables III and IV) --------------------------------------


@pytest.mark.parametrize("style, comp, coop", [
    ("infighter", (10, 0, 10, 0.5, 1000, 10, 1, 10, 0, 0, 5), (0, 100, 100000)),
    ("outboxer", (10, 0, 10, 2.0, 10, 1000, 1000, 10, 0, 0, 5), (0, 100, 100000)),
    ("boxer", (10, 0, 10, 0.8, 1000, 1000, 1000, 10, 0, 0, 5), (0, 100, 100000)),
    ("swordsman", (10, 0, 10, 1.5, 1000, 1000, 1, 10, 0, 0, 5), (0, 1000, 1000)),
    ("chaser", (10, 0, 10, 0.1, 0, 0, 0, 0, 100000, 0, 5), (0, 100, 0)),
    ("runaway", (10, 0, 10, 3.0, 0, 0, 0, 0, 0, 10, 5), (0, 100, 0)),
])
def test_builtin_styles(style: str, comp: tuple[float, ...], coop: tuple[float, ...]) -> None:
    s = story(cast=f"CAST:\n    X: boxer, {style}, at (0, 0).\n")
    (phase,) = char(s, "X").phases
    assert phase.style == style
    assert phase.competitive == CompetitiveTerms(*map(float, comp))
    assert phase.cooperative == CooperativeTerms(*map(float, coop))


def test_style_blocks_inherit_and_override() -> None:
    defs = """STYLE base:
    keeps 1.2 m from the opponent, weight 20
    faces 15 deg off the opponent, weight 5
    deals short-range damage 500, long-range damage 800
    avoids damage 2000
    reads defences 40
    catches 7
    escapes 8
    follows paths 20
    keeps heading 1
    obeys directions 50000
    avoids repeating 8
STYLE late, like base:
    deals damage 5000
STYLE fresh:
    reads defences 3
"""
    s = story(defs=defs, cast="CAST:\n    A: boxer, base, at (0, 0).\n    B: boxer, late, at (1, 0).\n"
              "    F: boxer, fresh, at (2, 0).\n")
    a, b, f = (char(s, n).phases[0] for n in "ABF")
    assert a.competitive == CompetitiveTerms(5, 15, 20, 1.2, 500, 800, 2000, 40, 7, 8, 8)
    assert a.cooperative == CooperativeTerms(1, 20, 50000)
    assert b.competitive == CompetitiveTerms(5, 15, 20, 1.2, 5000, 5000, 2000, 40, 7, 8, 8)
    assert b.style == "late"
    base_comp, base_coop = C.BASE_STYLE
    assert f.competitive == CompetitiveTerms(**{**base_comp.__dict__, "w_s": 3.0})
    assert f.cooperative == base_coop


# ---- characters ---------------------------------------------------------------------


def test_character_fields_and_defaults() -> None:
    s = story(cast="CAST:\n    HERO: boxer, at (0, 0).\n    ALLY: sword, swordsman, intelligence 5, at (3, 4), "
                   "facing 90 deg, enters at 0:10, #3366ff, team GOOD.\n")
    hero, ally = char(s, "HERO"), char(s, "ALLY")
    assert (hero.library, hero.phases[0].style, hero.phases[0].intelligence) == ("boxing", "boxer", C.DEFAULT_INTELLIGENCE)
    assert (hero.enters, hero.team, hero.facing, hero.facing_target) == (0.0, None, 0.0, None)
    assert (ally.library, ally.phases[0].intelligence, ally.start, ally.facing) == ("sword", 5, (3.0, 4.0), 90.0)
    assert (ally.enters, ally.colour_name, ally.team) == (10.0, "#3366ff", "GOOD")
    assert ally.colour == pytest.approx((0.033105, 0.132868, 1.0), abs=1e-6)


def test_one_word_that_is_a_role_and_a_style_sets_both() -> None:
    s = story(title="Title: T\nMotions: boxing\n", cast="CAST:\n    D: swordsman, at (0, 0).\n    R: runner, chaser, at (3, 0).\n")
    assert (char(s, "D").library, char(s, "D").phases[0].style) == ("sword", "swordsman")
    assert char(s, "R").library == "running"


def test_colours_are_distinct_in_cast_order() -> None:
    s = story(cast="CAST:\n    A: boxer, at (0, 0).\n    B: boxer, at (2, 0), blue.\n    C: boxer, at (4, 0).\n")
    assert [c.colour_name for c in s.characters] == ["red", "blue", "green"]


def test_default_facing() -> None:
    s = story("HERO fights BRUTE.\nALLY goes to (0, 5).", cast=CAST + "    ALLY: boxer, at (0, -3).\n    LONER: boxer, at (9, 9).\n")
    assert (char(s, "HERO").facing, char(s, "HERO").facing_target) == (None, "BRUTE")
    assert (char(s, "BRUTE").facing, char(s, "BRUTE").facing_target) == (None, "HERO")
    assert char(s, "ALLY").facing == 90.0 and char(s, "LONER").facing == 0.0


def test_title_page_defaults() -> None:
    s = compile_source("CAST:\n    HERO: boxer, at (0, 0).\n", "dir/my.story", catalog=BUILTIN).story
    assert (s.title, s.author, s.seed, s.length, s.frame_rate, s.default_library, s.source) == (
        "my", None, 0, 30.0, 30.0, "boxing", "my.story")
    s = compile_source("Title: A\nAuthor: B\nSeed: 9\nLength: 1:30\nFrame rate: 24 fps\nMotions: sword\n",
                       catalog=BUILTIN).story
    assert (s.title, s.author, s.seed, s.length, s.frame_rate, s.default_library) == ("A", "B", 9, 90.0, 24.0, "sword")


# ---- beats: opponents and phases ------------------------------------------------------


def test_fight_gives_each_the_other() -> None:
    s = story("HERO and BRUTE fight.")
    assert char(s, "HERO").opponents == (Opponent("BRUTE", "fights", 0.0),)
    assert char(s, "BRUTE").opponents == (Opponent("HERO", "fights", 0.0),)


def test_fight_from_a_time_and_no_duplicates() -> None:
    s = story("From 0:12, HERO fights BRUTE.\nBRUTE fights HERO.")
    assert char(s, "HERO").opponents == (Opponent("BRUTE", "fights", 0.0),)
    s = story("At 0:12, HERO fights BRUTE.")
    assert char(s, "BRUTE").opponents == (Opponent("HERO", "fights", 12.0),)


def test_chase_pairs_and_allies() -> None:
    cast = "CAST:\n    A: runner, chaser, at (0, 0).\n    B: runner, chaser, at (0, 5).\n    C: runner, runaway, at (4, 3).\n"
    s = story("A and B chase C.", cast=cast)
    assert char(s, "A").opponents == (Opponent("C", "chases", 0.0),)
    assert char(s, "C").opponents == (Opponent("A", "flees", 0.0), Opponent("B", "flees", 0.0))
    assert (char(s, "A").allies, char(s, "B").allies, char(s, "C").allies) == (("B",), ("A",), ())
    s = story("C flees from A.", cast=cast)
    assert char(s, "A").opponents == (Opponent("C", "chases", 0.0),)


def test_teams_are_allies() -> None:
    s = story(cast="CAST:\n    A: boxer, at (0, 0), team GOOD.\n    B: boxer, at (2, 0), team GOOD.\n"
                   "    C: boxer, at (4, 0), team BAD.\n")
    assert (char(s, "A").allies, char(s, "B").allies, char(s, "C").allies) == (("B",), ("A",), ())


def test_phases() -> None:
    s = story("From 0:30, HERO's intelligence is 4.\nFrom 0:20, HERO fights like an infighter.\n"
              "From 0:30, HERO fights like a boxer.")
    phases = char(s, "HERO").phases
    assert [(p.start, p.style, p.intelligence) for p in phases] == [
        (0.0, "outboxer", 2), (20.0, "infighter", 2), (30.0, "boxer", 4)]
    assert phases[2].competitive.r_d == 0.8


def test_style_change_at_the_start_replaces_the_cast_style() -> None:
    s = story("HERO fights like a boxer.")
    assert [(p.start, p.style) for p in char(s, "HERO").phases] == [(0.0, "boxer")]


# ---- beats: paths -----------------------------------------------------------------------


def test_follow_path_and_later_paths_append() -> None:
    s = story("HERO and BRUTE follow the path (2, 0), (5, 3) at 0:12.\nHERO goes to (6, 6) by 0:20.\n"
              "BRUTE follows the path +(1, 1).")
    assert char(s, "HERO").path == (CheckPoint((2.0, 0.0), None), CheckPoint((5.0, 3.0), 12.0),
                                    CheckPoint((6.0, 6.0), 20.0))
    assert char(s, "BRUTE").path == (CheckPoint((2.0, 0.0), None), CheckPoint((5.0, 3.0), 12.0),
                                     CheckPoint((2.0, 1.0), None))


def test_move_toward() -> None:
    s = story("HERO moves toward (10, 0), 4 m by 0:10.\nBRUTE heads toward (1, 2), 9 m.")
    assert char(s, "HERO").path == (CheckPoint((4.0, 0.0), 10.0),)
    assert char(s, "BRUTE").path == (CheckPoint((1.0, 2.0), None),)


def test_knock_down_appends_the_place_and_requires_the_fall() -> None:
    s = story("HERO and BRUTE follow the path (2, 0), (11, 6).\nHERO knocks down BRUTE at (11, 6).\n"
              "HERO knocks BRUTE down at (12, 6).")
    assert [c.position for c in char(s, "HERO").path] == [(2.0, 0.0), (11.0, 6.0), (12.0, 6.0)]
    assert char(s, "BRUTE").path[1:] == (CheckPoint((11.0, 6.0), None, (("fall",),)),
                                         CheckPoint((12.0, 6.0), None, (("fall",),)))
    assert char(s, "BRUTE").requirements[0] == Requirement(
        "must", ("fall",), None, None, (11.0, 6.0), C.CHECKPOINT_RADIUS, "HERO", None, line=11)
    assert char(s, "HERO").requirements == ()


def test_knock_down_at_the_last_check_point() -> None:
    s = story("HERO and BRUTE follow the path (2, 0), (5, 3) at 0:12.\nHERO knocks down BRUTE at the last check point.")
    (req,) = char(s, "BRUTE").requirements
    assert (req.at, req.after_reaching, req.by) == ((5.0, 3.0), ("BRUTE", 1), "HERO")
    assert char(s, "BRUTE").path[1].actions == (("fall",),)


# ---- beats: action requirements --------------------------------------------------------------


def requirement(beat: str, name: str = "BRUTE", **kw: object) -> Requirement:
    (req,) = char(story(beat, **kw), name).requirements  # type: ignore[arg-type]
    return req


@pytest.mark.parametrize("beat, kind, tags, start, end", [
    ("BRUTE must not fall before 0:30.", "must_not", ("fall",), None, 30.0),
    ("BRUTE never falls after 0:10.", "must_not", ("fall",), 10.0, None),
    ("BRUTE doesn't fall between 0:10 and 0:20.", "must_not", ("fall",), 10.0, 20.0),
    ("BRUTE never kicks.", "must_not", ("kick",), None, None),
    ("BRUTE falls.", "must", ("fall",), None, None),
    ("BRUTE falls by 0:30.", "must", ("fall",), None, 30.0),
    ("At 0:30, BRUTE throws a right jab.", "must", ("jab", "right"), 30.0, 30.0 + C.AT_TIME_WINDOW),
    ("BRUTE gets up at 0:30.", "must", ("get_up",), 30.0, 33.0),
    ("From 0:30, BRUTE steps back.", "must", ("step_back",), 30.0, None),
    ("At 0:30, BRUTE parries before 0:31.", "must", ("parry",), 30.0, 31.0),
])
def test_windows(beat: str, kind: str, tags: tuple[str, ...], start: float | None, end: float | None) -> None:
    req = requirement(beat)
    assert (req.kind, req.tags, req.start, req.end, req.line) == (kind, tags, start, end, 10)


def test_requirement_at_a_place_and_at_a_check_point() -> None:
    s = story("BRUTE follows the path (2, 0), (9, 14).\nAt (9, 14), BRUTE falls.\nAt (3, 3), BRUTE ducks.")
    fall, duck = char(s, "BRUTE").requirements
    assert (fall.at, fall.radius, duck.at) == ((9.0, 14.0), C.CHECKPOINT_RADIUS, (3.0, 3.0))
    assert char(s, "BRUTE").path == (CheckPoint((2.0, 0.0), None), CheckPoint((9.0, 14.0), None, (("fall",),)))


@pytest.mark.parametrize("ref, index", [("the last check point", 2), ("the 2nd check point", 1),
                                        ("check point 1", 0), ("the third check point", 2)])
def test_when_reaching(ref: str, index: int) -> None:
    req = requirement(f"HERO follows the path (1, 0), (2, 0), (3, 0).\nWhen HERO reaches {ref}, BRUTE falls.")
    assert (req.kind, req.tags, req.after_reaching) == ("must", ("fall",), ("HERO", index))


def test_beats_of_a_later_scene_start_with_the_scene() -> None:
    cast = CAST + "    ALLY: boxer, at (5, 5), enters at 0:20.\n"
    s = story("HERO fights BRUTE.\n\nINT. ALLEY\nALLY fights BRUTE.\nBRUTE never falls.\nBRUTE never kicks before 0:10.",
              cast=cast)
    assert [(sc.heading, sc.start) for sc in s.scenes] == [("EXT. STREET - NIGHT", 0.0), ("INT. ALLEY", 20.0)]
    assert Opponent("ALLY", "fights", 20.0) in char(s, "BRUTE").opponents
    fall, kick = char(s, "BRUTE").requirements
    assert (fall.start, fall.end, kick.start, kick.end) == (20.0, None, None, 10.0)


def test_scene_starts_at_its_earliest_time() -> None:
    s = story("HERO fights BRUTE.\nSCENE 2\nBRUTE falls.\nAt 0:25, HERO falls.\nFrom 0:15, HERO ducks.\nSCENE 3\nHERO ducks.")
    assert [sc.start for sc in s.scenes] == [0.0, 15.0, 15.0]


def test_tags_are_checked_against_the_characters_own_library() -> None:
    s = story("HERO slashes.", cast="CAST:\n    HERO: sword, at (0, 0).\n")
    assert char(s, "HERO").requirements[0].tags == ("slash",)


# ---- props, table, camera ----------------------------------------------------------------------


def test_props() -> None:
    s = story(defs="PROP CAR: box 4.5 m by 1.8 m, from (0, -10) to (0, 10) at 8 m/s, from 0:30, grey.\n"
                   "PROP BOX: box 1 m by 1 m by 2 m at (3, 3), facing 30 deg.\n")
    car, box = s.props
    assert (car.size, car.start, car.end, car.speed, car.start_time, car.heading) == (
        (4.5, 1.8, C.DEFAULT_PROP_HEIGHT), (0.0, -10.0), (0.0, 10.0), 8.0, 30.0, 90.0)
    assert car.colour == pytest.approx((0.254152, 0.254152, 0.254152), abs=1e-6)
    assert (box.size, box.start, box.end, box.speed, box.start_time, box.heading, box.colour) == (
        (1.0, 1.0, 2.0), (3.0, 3.0), None, 0.0, 0.0, 30.0, C.DEFAULT_PROP_COLOUR)


def test_table() -> None:
    s = story(defs="TABLE:\n    duck against right jab: 0.75\n    jumps back against kicks: 0.25\n")
    assert s.table == (CombinationRecord(("duck",), ("jab", "right"), 0.75),
                       CombinationRecord(("jump_back",), ("kick",), 0.25))


def test_camera() -> None:
    s = story("CAMERA follows HERO and BRUTE.\nFrom 0:20, CAMERA orbits (1, 2) at 6 m.\nAt 0:10, CAMERA shows the whole scene.")
    assert s.camera == (CameraDirective(0.0, "follow", ("HERO", "BRUTE")), CameraDirective(10.0, "whole"),
                        CameraDirective(20.0, "orbit", (), (1.0, 2.0), 6.0))


# ---- crowds -------------------------------------------------------------------------------------------


CROWD = """CROWD SPIRAL:
    4 pairs of boxers, infighter against outboxer, intelligence 4 against 2
    on a circle of radius 6 m around (0, 0)
    each pair follows the path +(2, 0) at 0:10.
    the red side knocks down the blue side at the last check point.
"""


def test_crowd_expansion() -> None:
    s = story(defs=CROWD, cast="")
    names = [c.name for c in s.characters]
    assert names == ["SPIRAL_RED_01", "SPIRAL_BLUE_01", "SPIRAL_RED_02", "SPIRAL_BLUE_02",
                     "SPIRAL_RED_03", "SPIRAL_BLUE_03", "SPIRAL_RED_04", "SPIRAL_BLUE_04"]
    red, blue = char(s, "SPIRAL_RED_01"), char(s, "SPIRAL_BLUE_01")
    assert (red.crowd, red.side, blue.side, red.colour_name, blue.colour_name) == ("SPIRAL", "red", "blue", "red", "blue")
    assert (red.phases[0].style, red.phases[0].intelligence, blue.phases[0].style, blue.phases[0].intelligence) == (
        "infighter", 4, "outboxer", 2)
    assert math.dist(red.start, blue.start) == pytest.approx((0.5 + 2.0) / 2)
    assert (red.facing_target, blue.facing_target) == ("SPIRAL_BLUE_01", "SPIRAL_RED_01")
    assert red.opponents == (Opponent("SPIRAL_BLUE_01", "fights", 0.0),)
    # Pair 1's anchor is (6, 0): both go to (8, 0); the blue one falls there, knocked down by the red one.
    assert red.path == (CheckPoint((8.0, 0.0), 10.0),)
    assert blue.path == (CheckPoint((8.0, 0.0), 10.0, (("fall",),)),)
    (req,) = blue.requirements
    assert (req.tags, req.by, req.at, req.after_reaching) == (("fall",), "SPIRAL_RED_01", (8.0, 0.0), ("SPIRAL_BLUE_01", 0))


def test_crowd_beats_in_scenes() -> None:
    s = story("SPIRAL's blue side must not fall before 0:08.\nEach pair of SPIRAL moves along the circle, 3 m by 0:20.\n"
              "CAMERA follows SPIRAL.", defs=CROWD, cast="")
    blue = char(s, "SPIRAL_BLUE_02")
    assert [r.kind for r in blue.requirements] == ["must", "must_not"]
    assert len(blue.path) == 1 + 2 and blue.path[-1].time == 20.0
    assert math.dist(blue.path[-1].position, (0.0, 0.0)) == pytest.approx(6.0)
    assert len(s.camera[0].targets) == 8


def test_chasing_crowd() -> None:
    s = story(defs="CROWD RING:\n    2 pairs of runners, runaway against chaser\n    in a grid of 2 by 1, 5 m apart\n", cast="")
    assert char(s, "RING_BLUE_01").opponents == (Opponent("RING_RED_01", "chases", 0.0),)
    assert char(s, "RING_RED_01").opponents == (Opponent("RING_BLUE_01", "flees", 0.0),)
    assert [c.start for c in s.characters] == [(-3.275, 0.0), (-1.725, 0.0), (1.725, 0.0), (3.275, 0.0)]


# ---- the catalog ----------------------------------------------------------------------------------------


CAPOEIRA = FakeCatalog([LibraryInfo("capoeira", frozenset({"ginga", "armada", "fall", "back"}), 1.0)],
                       {"capoeirista": "capoeira"})
"""A library catalog with one imported library: the compiler only uses the protocol."""


def test_a_catalog_supplies_libraries_tags_and_speeds() -> None:
    s = story("A never armadas.\nB gingas back.",
              cast="CAST:\n    A: capoeirista, boxer, at (0, 0).\n    B: capoeira, boxer, at (1, 0).\n",
              title="Title: T\nMotions: capoeira\n", catalog=CAPOEIRA)
    assert char(s, "A").library == "capoeira"
    assert char(s, "A").requirements[0].tags == ("armada",)
    assert char(s, "B").requirements[0].tags == ("back", "ginga")


def test_the_compiler_does_not_import_the_runtime() -> None:
    code = "import compiler.driver, sys; print(sorted(m for m in sys.modules if m.startswith('runtime')))"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
