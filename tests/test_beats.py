"""Issue 11 items 2-4: the new beats (blows, catches, getting up, staying down, a prop as a place),
requirements judged from the timeline's own events with a reason when missed, and check's warnings.

The compile tests run on the fake catalog.  The end-to-end ones (marked slow) compile and plan a
short story and read what happened from the timeline's events and actions, never from the
planner's ``requirement_met``; each checks one story where the beat is kept and one where it is
missed, with the reason the summary gives.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import pytest

from compiler.compiled import Requirement
from compiler.driver import compile_source
from dsl.errors import StoryErrors

from .catalogs import builtin_catalog

ROOT = Path(__file__).resolve().parent.parent

HEAD = """Title: t
Seed: 1
Length: 12s
Motions: boxing

CAST:
    HERO: boxer, intelligence 2, at (0, 0), facing BRUTE, blue.
    BRUTE: boxer, intelligence 2, at (0.9, 0), red.
    HOUND: runner, chaser, intelligence 3, at (10, 0), facing RABBIT.
    RABBIT: runner, runaway, intelligence 1, at (11.2, 0), facing HOUND.

PROP FOUNTAIN: box 2 m by 2 m at (5, 5).
PROP CAR: box 4 m by 2 m, from (-20, 9) to (20, 9) at 5 m/s.

EXT. YARD - DAY

HERO and BRUTE fight.
HOUND chases RABBIT.
"""
"""Beats are appended from line 19."""


def compiled(beats: str):  # type: ignore[no-untyped-def]
    return compile_source(HEAD + beats, catalog=builtin_catalog())


def reqs(beats: str, who: str) -> tuple[Requirement, ...]:
    return next(c for c in compiled(beats).story.characters if c.name == who).requirements


def problems(beats: str) -> list[tuple[int, int, str]]:
    """(line, column, message) of every error (or, when none, every warning) of the story."""
    try:
        result = compiled(beats)
    except StoryErrors as e:
        return [(x.span.line, x.span.column, str(x.message)) for x in e.errors]
    return [(w.span.line, w.span.column, "warning: " + str(w.message)) for w in result.warnings]


# ---- what each beat compiles to -------------------------------------------


def test_lands_a_blow_on_is_the_strikers_requirement_within_a_quarter_second() -> None:
    (r,) = reqs("HERO lands a right hook on BRUTE at 0:05.\n", "HERO")
    assert (r.kind, r.tags, r.event, r.on, r.start, r.end, r.by) == ("must", ("hook", "right"), "hit", "BRUTE",
                                                                     4.75, 5.25, None)
    assert reqs("HERO lands a right hook on BRUTE at 0:05.\n", "BRUTE") == ()


def test_hits_with_and_without_a_blow() -> None:
    (a,) = reqs("HERO hits BRUTE with a right hook at 0:05.\n", "HERO")
    assert (a.tags, a.event, a.on, a.start, a.end) == (("hook", "right"), "hit", "BRUTE", 4.75, 5.25)
    (b,) = reqs("HERO hits BRUTE by 0:06.\n", "HERO")
    assert (b.tags, b.event, b.on, b.start, b.end) == ((), "hit", "BRUTE", None, 6.0)
    (c,) = reqs("BRUTE never hits HERO before 0:02.\n", "BRUTE")
    assert (c.kind, c.event, c.on, c.end) == ("must_not", "hit", "HERO", 2.0)


def test_catches_with_at_by_between_and_a_place() -> None:
    at, by, between, place, anyone = reqs(
        "At 0:05, HOUND catches RABBIT.\nHOUND catches RABBIT by 0:06.\n"
        "HOUND catches RABBIT between 0:02 and 0:04.\nHOUND catches RABBIT at (11, 0).\n"
        "HOUND catches between 0:09 and 0:12.\n", "HOUND")
    assert all(r.event == "catch" and r.tags == ("catch",) for r in (at, by, between, place, anyone))
    assert (at.start, at.end) == (4.75, 5.25)
    assert (by.start, by.end) == (None, 6.0)
    assert (between.start, between.end) == (2.0, 4.0)
    assert (place.at, place.radius) == ((11.0, 0.0), 1.0)
    assert (anyone.on, anyone.start, anyone.end) == (None, 9.0, 12.0)


def test_gets_up_and_stays_down() -> None:
    up, down = reqs("BRUTE gets up by 0:09.\nFrom 0:02, BRUTE stays down until 0:12.\n", "BRUTE")
    assert (up.kind, up.tags, up.end) == ("must", ("get_up",), 9.0)
    assert (down.kind, down.tags, down.start, down.end, down.down_until) == ("must", ("fall",), 2.0, 12.0, 12.0)


def test_a_prop_as_a_place_is_beside_it_on_the_near_side() -> None:
    story = compiled("HERO goes to the FOUNTAIN by 0:10.\nBRUTE goes to (9, 5).\nBRUTE goes to FOUNTAIN.\n"
                     "At the FOUNTAIN, HERO falls.\n").story
    hero = next(c for c in story.characters if c.name == "HERO")
    brute = next(c for c in story.characters if c.name == "BRUTE")
    # HERO comes from (0, 0): the box's corner (4, 4) and 0.3 m out along the diagonal
    (x, y) = hero.path[0].position
    assert math.isclose(x, 4 - 0.3 / math.sqrt(2), abs_tol=1e-5) and math.isclose(x, y)
    assert hero.path[0].time == 10.0
    # BRUTE was last sent to (9, 5): the east side, 0.3 m out
    assert brute.path[1].position == (6.3, 5.0)
    # a requirement at the prop: at HERO's own point beside it (and so that check point's action)
    (r,) = hero.requirements
    assert r.at == hero.path[0].position and hero.path[0].actions == (("fall",),)


def test_the_old_forms_compile_as_before() -> None:
    (jab,) = reqs("HERO throws a right jab with the left at 0:05.\n", "HERO")  # "with" is still a filler here
    assert jab.event is None and jab.tags[0] == "jab" and (jab.start, jab.end) == (5.0, 8.0)


# ---- errors and warnings: located, in the animator's words --------------------


def test_errors_for_the_impossible() -> None:
    assert problems("HERO catches BRUTE.\n") == [
        (19, 1, "HERO's motions (boxing) have no catch, so HERO cannot catch anyone")]
    assert problems("HERO lands a right duck on BRUTE at 0:05.\n") == [
        (19, 14, '"right duck" is not a blow of HERO\'s motions (boxing)')]
    assert problems("HERO hits HERO.\n") == [(19, 11, "HERO cannot hit itself")]
    assert problems("HERO goes to the FOUNTAN.\n") == [(19, 18, 'unknown prop "FOUNTAN"')]
    assert problems("HERO goes to the CAR.\n") == [(19, 18, "CAR moves, so it is not a place to go to")]
    assert problems("HERO goes to the BRUTE.\n") == [(19, 18, "BRUTE is not a prop, so it is not a place")]
    assert problems("BRUTE stays down.\n") == [(19, 1, "until when? a character stays down until a time")]
    assert problems("BRUTE never stays down until 0:05.\n") == [(19, 1, "a character cannot be told not to stay down")]
    assert problems("At the FOUNTAIN, HERO and BRUTE fight.\n") == [
        (19, 1, "a fight starts at a time, not at a place or a check point")]


def test_a_misspelt_prop_gets_a_suggestion() -> None:
    with pytest.raises(StoryErrors) as e:
        compiled("HERO goes to the FOUNTAN.\n")
    assert e.value.errors[0].hint == 'did you mean "FOUNTAIN"?'


def test_warnings_for_directions_that_cannot_have_their_effect() -> None:
    assert problems("From 0:03, RABBIT fights like a boxer.\n") == [
        (19, 12, "warning: from 0:03, RABBIT's motions (running) have no blows, so fighting like a boxer deals "
                 "no damage")]
    assert problems("HOUND knocks down HERO by 0:10.\n") == [
        (19, 1, "warning: HOUND does not fight HERO, so nothing makes HOUND knock down HERO")]
    assert problems("HERO hits RABBIT at 0:05.\n") == [
        (19, 1, "warning: HERO does not fight RABBIT, so nothing makes HERO hit RABBIT")]
    assert problems("From 0:08, HOUND fights RABBIT.\nHOUND hits RABBIT by 0:05.\n") == []  # chasing counts
    assert problems("RABBIT catches HOUND by 0:05.\n") == [
        (19, 1, "warning: RABBIT flees HOUND but does not chase it: only a chaser catches")]
    assert problems("HERO hits BRUTE by 0:10.\n") == []


def test_a_crowd_told_to_fight_warns_of_the_melee() -> None:
    story = HEAD + "CROWD BRAWL:\n    4 pairs of boxers\n    in a grid of 4 by 1, 3 m apart around (0, 20)\n"
    with_beat = story.replace("HOUND chases RABBIT.\n", "HOUND chases RABBIT.\nBRAWL fights.\n")
    result = compile_source(with_beat, catalog=builtin_catalog())
    (w,) = result.warnings
    assert (w.span.line, w.span.column) == (19, 1)
    assert str(w.message).startswith("this makes BRAWL one 8-way melee")
    assert compile_source(story, catalog=builtin_catalog()).warnings == []


def _timed_catalog():  # type: ignore[no-untyped-def]
    """The built-in catalog with the timings a compiled library reports (falls 1.7-1.8 s, a hook lands
    0.17 s after it starts at the earliest, any attack 0.08 s, a catch 0.1 s)."""
    from compiler.libraries import LibraryInfo

    from .catalogs import FakeCatalog, builtin_info
    from runtime.motion import vocabulary

    timings = {"boxing": {"fall": (1.683, 1.833, None), "get_up": (2.083, 2.233, None), "hook": (0.533, 0.683, 0.167),
                          "attack": (0.317, 1.233, 0.083)},
               "running": {"fall": (2.017, 2.133, None), "catch": (0.6, 1.017, 0.1)}}
    infos = [dataclasses.replace(builtin_info(n), timings=timings.get(n)) for n in vocabulary.BUILTIN]
    assert all(isinstance(i, LibraryInfo) for i in infos)
    return FakeCatalog(infos, vocabulary.ROLE_WORDS)


def test_windows_shorter_than_the_quickest_action_that_keeps_them() -> None:
    def warnings(beats: str) -> list[tuple[int, int, str]]:
        result = compile_source(HEAD + beats, catalog=_timed_catalog())
        return [(w.span.line, w.span.column, str(w.message)) for w in result.warnings]

    assert warnings("BRUTE gets up by 0:01.\n") == [
        (19, 1, "BRUTE cannot get up by 0:01: a get-up comes after a fall, and BRUTE's falls take 1.7 s at least")]
    assert warnings("At 0:08, HERO knocks down BRUTE.\nBRUTE gets up by 0:09.\n") == [
        (20, 1, "this window is shorter than BRUTE's shortest fall: the fall asked from 0:08 (line 19) is over "
                "at 0:09.7 at the earliest, after 0:09")]
    assert warnings("At 0:08, HERO knocks down BRUTE.\nBRUTE gets up by 0:11.\n") == []
    assert warnings("HERO lands a right hook on BRUTE by 0:00.1.\n") == [
        (19, 1, "HERO's quickest right hook lands 0.17 s after it starts, so none can land by 0:00.1")]
    assert warnings("HOUND catches RABBIT by 0:00.05.\n") == [
        (19, 1, "HOUND's quickest catch lands 0.10 s after it starts, so none can land by 0:00.05")]
    assert warnings("HOUND catches RABBIT at 0:00.\n") == []  # 0:00 to 0:00.25
    assert warnings("HERO hits BRUTE by 0:01.\n") == []


def test_check_exits_2_on_an_impossible_beat(tmp_path: Path) -> None:
    f = tmp_path / "bad.story"
    f.write_text(HEAD + "HERO catches BRUTE.\n")
    out = subprocess.run([sys.executable, "-m", "runtime.cli", "check", str(f)], cwd=ROOT, capture_output=True,
                         text=True)
    assert out.returncode == 2
    assert f"{f}:19:1: error: HERO's motions (boxing) have no catch" in out.stderr
    assert "Traceback" not in out.stderr


# ---- end to end: kept or missed as the timeline shows, with the reason ------------


def _plan(text: str, length: float, depth: int | None = 2):  # type: ignore[no-untyped-def]
    """The timeline of ``text`` cut to ``length`` seconds, every character at ``depth`` (None: the
    story's own intelligences, as ``stagefight plan``)."""
    from runtime.motion.libraries import load_library
    from runtime.planner import SearchLimits, plan_story

    story = compile_source(text, catalog=builtin_catalog()).story
    story = dataclasses.replace(story, length=length)
    libraries = {name: load_library(name) for name in sorted({c.library for c in story.characters})}
    return plan_story(story, libraries, limits=SearchLimits(depth=depth), jobs=1)


def _outcome(tl, line: int):  # type: ignore[no-untyped-def]
    return next(r for r in tl.metrics.requirements if r.line == line)


DUEL = """Title: hook
Seed: 1
Length: 6s
Motions: boxing

CAST:
    HERO: boxer, intelligence 2, at (0, 0), facing BRUTE, blue.
    BRUTE: boxer, intelligence 2, at (0.9, 0), red.

EXT. GYM - DAY

HERO and BRUTE fight.
HERO hits BRUTE by 0:05.
HERO lands a right hook on BRUTE at 0:03.
BRUTE never hits HERO before 0:02.
"""
"""Requirements on lines 13-15; more beats from line 16."""

FAR = """Title: far
Seed: 1
Length: 3s
Motions: boxing

CAST:
    HERO: boxer, intelligence 2, at (0, 0), blue.
    FAR: boxer, intelligence 2, at (8, 0), red.

EXT. GYM - DAY

HERO and FAR fight.
FAR lands a right hook on HERO at 0:01.
FAR knocks down HERO by 0:02.
"""
"""8 m apart, at most 3 m/s: nothing can land by 0:02 whatever the planner does."""


def _hits(tl, who: str, on: str, tags: set[str]) -> list[float]:  # type: ignore[no-untyped-def]
    """Times of ``who``'s hit events on ``on`` whose blow has ``tags``, from the timeline alone."""
    actions = {a.action: set(a.tags) for c in tl.characters if c.name == who for a in c.actions}
    return [e.time for e in tl.events if e.kind == "hit" and e.who == who and e.other == on
            and tags <= actions.get(e.detail.action, set())]


@pytest.mark.slow
def test_blows_kept_as_the_hit_events_show_and_a_fall_got_up_from() -> None:
    tl = _plan(DUEL + "BRUTE gets up by 0:06.\nBRUTE stays down until 0:04.\n", 6.0)
    assert _outcome(tl, 13).met == bool([t for t in _hits(tl, "HERO", "BRUTE", set()) if t < 5.0])
    assert _outcome(tl, 14).met == any(2.75 <= t < 3.25 for t in _hits(tl, "HERO", "BRUTE", {"hook", "right"}))
    assert _outcome(tl, 15).met == (not [t for t in _hits(tl, "BRUTE", "HERO", set()) if t < 2.0])
    brute = next(c for c in tl.characters if c.name == "BRUTE")
    falls = [a.start for a in brute.actions if "fall" in a.tags]
    ups = [a.start for a in brute.actions if "get_up" in a.tags]
    assert _outcome(tl, 16).met == any(u < 6.0 for u in ups)
    assert _outcome(tl, 17).met == any(f < 4.0 and not any(f < u < 4.0 for u in ups) for f in falls)
    # what is kept depends on the planner (before the solid rule this seed kept all five; with it
    # HERO knocks BRUTE down at 2.5 s, so the hook due at 0:03 cannot land): every miss says why
    assert all(r.why and r.hint for r in tl.metrics.requirements if not r.met)


@pytest.mark.slow
def test_blows_that_cannot_land_are_missed_with_the_reason() -> None:
    tl = _plan(FAR, 3.0)
    hook, down = _outcome(tl, 13), _outcome(tl, 14)
    assert not _hits(tl, "FAR", "HERO", set())
    assert not hook.met and hook.why.startswith("never within reach: FAR came no closer than")
    assert "its reach is" in hook.why and hook.hint.startswith("bring them together")
    assert not down.met and down.why.startswith("never within reach: FAR came no closer than")


@pytest.mark.slow
def test_getting_up_without_a_fall_and_staying_down_too_long_say_why() -> None:
    tl = _plan(DUEL + "BRUTE stays down until 0:06.\nHERO gets up by 0:06.\n", 6.0)
    brute = next(c for c in tl.characters if c.name == "BRUTE")
    falls = [a.start for a in brute.actions if "fall" in a.tags]
    ups = [a.start for a in brute.actions if "get_up" in a.tags]
    six = _outcome(tl, 16)
    assert six.met == any(f < 6.0 and not any(f < u < 6.0 for u in ups) for f in falls)
    if not six.met:
        assert six.why in ("BRUTE never fell, so it could not stay down",) or "getting up before 0:06" in six.why
    hero = next(c for c in tl.characters if c.name == "HERO")
    up = _outcome(tl, 17)
    assert up.met == any("get_up" in a.tags and a.start < 6.0 for a in hero.actions)
    if not any("fall" in a.tags for a in hero.actions):
        assert up.why == "HERO never fell, so it had nothing to get up from"


CHASE = """Title: chase
Seed: 0
Length: 5s
Motions: running

CAST:
    HOUND: runner, chaser, intelligence 3, at (0, 0), facing RABBIT, orange.
    RABBIT: runner, runaway, intelligence 1, at (1.2, 0), facing HOUND, cyan.

EXT. PARK - DAY

HOUND chases RABBIT.
"""
"""Beats from line 13."""


@pytest.mark.slow
def test_a_catch_is_kept_only_by_a_catch_event() -> None:
    tl = _plan(CHASE + "HOUND catches RABBIT by 0:05.\nHOUND catches RABBIT between 0:04 and 0:05.\n", 5.0, depth=3)
    catches = [e.time for e in tl.events if e.kind == "catch" and e.who == "HOUND" and e.other == "RABBIT"]
    assert catches and _outcome(tl, 13).met
    late = _outcome(tl, 14)
    assert late.met == any(4.0 <= t < 5.0 for t in catches)
    if not late.met:  # grabs that miss keep nothing (issue 11: one was reported met)
        assert late.why
        grabs = [a.start for c in tl.characters if c.name == "HOUND" for a in c.actions
                 if "catch" in a.tags and 4.0 <= a.start < 5.0]
        assert not grabs or "made contact" in late.why or "late" in late.why or "early" in late.why


@pytest.mark.slow
def test_going_to_a_prop_reaches_its_edge() -> None:
    text = DUEL.replace("EXT.", "PROP BENCH: box 2 m by 0.5 m at (3, 0).\n\nEXT.")
    tl = _plan(text + "HERO goes to the BENCH by 0:04.\n", 6.0)
    hero = next(c for c in tl.characters if c.name == "HERO")
    cp = hero.path[0]
    assert cp.position == pytest.approx((1.7, 0.0))  # the bench's west end, 0.3 m out
    assert cp.reached is not None and cp.error <= 1.0


@pytest.mark.slow
def test_a_grab_that_misses_keeps_no_catch() -> None:
    """Issue 11: "GUARD_A catches between 0:09 and 0:12." was reported met by a grab without contact.
    A catch is met exactly when the timeline has HOUND's catch event in the window, never by a grab alone.
    (Until the leaf guidance, HOUND grabbed once at 8.2 s, 2 m short, and this was a miss; now the guidance
    brings it into reach and the grab makes contact: both sides of the rule are checked, whichever it is; since
    session 5's solid and aim rules HOUND grabs at 1.1 s and catches at 1.28 s, so the window opens at 0:01.)"""
    text = (ROOT / "stories" / "the-catch.story").read_text().replace("Length: 20s", "Length: 10s").replace(
        "intelligence 4", "intelligence 3") + "HOUND catches between 0:01 and 0:10.\n"
    tl = _plan(text, 10.0, depth=None)
    r = _outcome(tl, text.count("\n"))
    catches = [e for e in tl.events if e.kind == "catch" and e.who == "HOUND" and 1.0 <= e.time < 10.0]
    grabs = [a.start for c in tl.characters if c.name == "HOUND" for a in c.actions
             if "catch" in a.tags and 1.0 <= a.start < 10.0]
    assert grabs, "the scene: HOUND grabs in the window"
    assert r.met == bool(catches), (r, catches)
    if not catches:
        assert r.why.startswith(f"HOUND threw {len(grabs)} grab") and "none made contact" in r.why, r.why


# ---- the planner scores a blow asked for on the victim's response to it --------------------


def test_a_blow_rule_pays_w_a_only_for_the_required_blow_of_the_striker() -> None:
    """``A lands a jab on B``: B's rule (event_rules) pays +w_a when a response is forced on B by a blow of
    A that is a jab (``Rule.cause_mask``), not by A's other blows; the reference planner agrees."""
    from runtime.planner.game import NEVER, Rule
    from runtime.planner.libview import REACTION
    from runtime.planner.search import SearchLimits, search

    from .planner_scenes import action, duel, view
    from .reference_planner import reference_search

    v = view()
    reactions = v.category == REACTION
    jab_rule = Rule(+1, reactions, -NEVER, NEVER, by=0, cause_mask=v.mask(("jab",)))
    any_rule = Rule(+1, reactions, -NEVER, NEVER, by=0)
    base = {a: so for a, _, so in search(duel(0.7), SearchLimits(2)).root_children}
    for rule in (jab_rule, any_rule):
        game = duel(0.7, rules_b=(rule,))
        fast = search(game, SearchLimits(2))
        ref = reference_search(game, 2)
        assert [a for a, _, _ in fast.root_children] == [a for a, _, _ in ref[3]]
        for (_, fc, fo), (_, rc, ro) in zip(fast.root_children, ref[3]):
            assert fc == pytest.approx(rc, rel=1e-9, abs=1e-9) and fo == pytest.approx(ro, rel=1e-9, abs=1e-9)
    jab_scores = {a: so for a, _, so in search(duel(0.7, rules_b=(jab_rule,)), SearchLimits(2)).root_children}
    any_scores = {a: so for a, _, so in search(duel(0.7, rules_b=(any_rule,)), SearchLimits(2)).root_children}
    jab = action("jab_0")

    def kept(gain: float) -> bool:  # w_a, discounted by how late in the tree it is kept (REQUIREMENT_DISCOUNT, issue 11)
        return 100000 * 0.9 < gain <= 100000 + 1e-6

    assert kept(jab_scores[jab] - base[jab])  # the jab lands on B: kept
    landed = [a for a in base if kept(any_scores[a] - base[a])]
    assert jab in landed
    others = [a for a in landed if a != jab]  # other blows that land score for "any blow", not for "a jab"
    # (up to the leaf estimate of the rule not yet kept, w_a * GUIDE_SHARE = 100: runtime.planner.guidance)
    assert all(abs(jab_scores[a] - base[a]) <= 100 + 1e-6 for a in others)


def test_requirement_rules_put_a_blow_on_the_victim_and_a_stay_down_before_its_time() -> None:
    from compiler.compiled import Requirement
    from runtime.planner.actors import requirement_rules
    from runtime.planner.libview import REACTION

    from .planner_scenes import view

    class _Char:
        def __init__(self, name: str, reqs: tuple[Requirement, ...], opponents: tuple[str, ...]) -> None:
            self.name, self.requirements = name, reqs
            self.opponents = tuple(type("O", (), {"name": o})() for o in opponents)

    class _Actor:
        def __init__(self, char: _Char) -> None:
            self.name, self.char, self.view = char.name, char, view()
            self.path = type("P", (), {"checkpoint": 0})()

    hook = Requirement("must", ("hook",), start=2.75, end=3.25, event="hit", on="B", line=3)
    down = Requirement("must", ("fall",), end=12.0, down_until=12.0, line=4)
    a, b = _Actor(_Char("A", (hook,), ("B",))), _Actor(_Char("B", (down,), ("A",)))
    actors = {"A": a, "B": b}
    index = {"A": 0, "B": 1}
    assert requirement_rules(a, index, actors) == []  # type: ignore[arg-type]
    stay, blow = requirement_rules(b, index, actors)  # type: ignore[arg-type]
    assert blow.by == 0 and (blow.start, blow.end) == (165, 195)
    assert (blow.mask == (view().category == REACTION)).all() and (blow.cause_mask == view().mask(("hook",))).all()
    longest = int(view().dur[view().mask(("fall",))].max())
    assert (stay.start, stay.end, stay.sign) == (720 - longest, 720, 1)


@pytest.mark.parametrize("due0, late", [(300, False), (180, True)])
def test_reaching_a_timed_check_point_never_makes_a_leaf_look_later(due0: int, late: bool) -> None:
    """The timed-check-point estimate is a cost-to-go of the path ahead (``guidance.path_lateness``): a leaf
    that has stepped inside a point's radius (waiting there when early, the next point current when late)
    pays no more than one left 5 cm outside it (issue 11: the one-point estimate charged arriving for the
    next leg or point, and circle-chase's runners stood 1.0-1.1 m short of the second point)."""
    import numpy as np

    from runtime.planner import guidance
    from runtime.planner.batch import pose2d, root_batch

    from .planner_scenes import duel

    game = duel(3.0, goal=None)
    a = game.players[0]
    a.path_xy = np.array([[3.0, 0.0], [9.0, 0.0]])
    a.path_t = np.array([due0, 330], np.int64)
    a.path_needs = np.zeros(2, bool)
    b = root_batch(game).take(np.array([0, 0]))
    b.t0[:, 0] = 240  # both leaves end at 4 s
    x, _, _ = pose2d(b, game.players, 0, b.t0[:, 0])
    b.px[:, 0] += np.array([1.95, 2.05]) - x  # 1.05 m short (outside the radius) and 0.95 m (inside)
    if late:
        b.ck[1, 0] = 1  # its time has passed: arriving makes the next point current
    else:
        b.arrived[1, 0] = True  # early: it waits there
    cost = guidance.path_lateness(game, b)
    assert cost[0] < 0.0
    assert cost[1] >= cost[0]
