"""Mixed libraries (issue 12, item 7): a CAST line naming two libraries of one skeleton
(``RUNNER: running and boxing, chaser, ...``) gives the character one library holding both, its motion
graph linked where their poses meet (``graph.join_libraries``), and the planner moves between them."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from compiler.driver import compile_file, compile_source
from compiler.libraries import MIXED, LibraryInfo, mixed_info
from dsl.errors import StoryErrors
from dsl.parser import parse
from runtime.commands.catalog import default_catalog
from runtime.errors import LibraryError
from runtime.lsp.document import Position, analyse
from runtime.lsp.features import complete
from runtime.motion.graph import plan_graph
from runtime.motion.libraries import COMBINED, check_combination, combined_names, load_library

from .catalogs import FakeCatalog, builtin_catalog

ROOT = Path(__file__).resolve().parent.parent
STORY = ROOT / "stories" / "run-in-and-fight.story"

TEXT = """Title: t
Length: 10s
CAST:
    RUNNER: running and boxing, chaser, at (0, 0), blue.
    BRUTE: boxer, at (3, 0), red.
EXT. STREET - NIGHT
RUNNER and BRUTE fight.
"""


class MixCatalog(FakeCatalog):
    """The built-in libraries, where sword's skeleton is another (as the real ones are)."""

    def mix_problem(self, names: tuple[str, ...]) -> str | None:
        return "they are of different skeletons (21 and 22 joints)" if "sword" in names else None


def mix_catalog() -> MixCatalog:
    b = builtin_catalog()
    return MixCatalog([b.info(n) for n in b.names()], b.role_words())


def errors(text: str) -> list[tuple[str, str]]:
    with pytest.raises(StoryErrors) as e:
        compile_source(text, "s.story", catalog=mix_catalog())
    return [(f"{x.span.line}:{x.span.column}", x.message) for x in e.value.errors]


def test_the_names_agree_between_the_layers() -> None:
    assert MIXED == COMBINED
    assert combined_names("running+boxing") == ["running", "boxing"] and combined_names("boxing") is None


def test_a_cast_line_names_two_libraries() -> None:
    story = parse(TEXT, "s.story")
    assert [w.text for w in story.cast[0].libraries] == ["running", "boxing"]
    assert [w.text for w in story.cast[0].words] == ["chaser", "blue"]
    compiled = compile_source(TEXT, "s.story", catalog=mix_catalog()).story
    runner = next(c for c in compiled.characters if c.name == "RUNNER")
    assert runner.library == "running+boxing"


def test_without_a_style_a_mixed_library_fights_as_its_last_library() -> None:
    text = TEXT.replace("running and boxing, chaser,", "running and boxing,")
    compile_source(text, "s.story", catalog=mix_catalog())  # boxing's usual style: boxer


def test_mixed_library_errors_are_located() -> None:
    assert errors(TEXT.replace("running and boxing", "running and boxin")) == [
        ("4:25", 'unknown motion library "boxin"')]
    assert errors(TEXT.replace("running and boxing", "running and sword")) == [
        ("4:25", "RUNNER's motions cannot mix running and sword: they are of different skeletons (21 and 22 joints)")]
    assert errors(TEXT.replace("running and boxing", "boxing and boxers")) == [
        ("4:24", 'RUNNER names the motion library "boxing" twice')]
    assert errors(TEXT.replace("running and boxing, chaser", "running and boxing, sword")) == [
        ("4:33", 'RUNNER already has its motion libraries ("running and boxing")')]


def test_mixed_info_is_the_union() -> None:
    a = LibraryInfo("running", frozenset({"run", "catch"}), 6.0, {"run": "transition"}, timings={"run": (0.5, 1.0, None)})
    b = LibraryInfo("boxing", frozenset({"jab"}), 1.5, {"jab": "attack"},
                    timings={"jab": (0.4, 0.9, 0.2), "run": (0.3, 2.0, None)})
    m = mixed_info((a, b))
    assert m.name == "running+boxing" and m.tags == {"run", "catch", "jab"} and m.top_speed == 6.0
    assert m.categories == {"run": "transition", "jab": "attack"}
    assert m.timings == {"run": (0.3, 2.0, None), "jab": (0.4, 0.9, 0.2)}


def test_libraries_whose_poses_never_meet_are_linked_at_their_nearest_hubs() -> None:
    rng = np.random.default_rng(1)
    poses = rng.normal(size=(4, 2, 5, 3))
    poses[:, 1] = 0.0
    poses[2:] += 10.0  # library 1 far from library 0
    A, B, C, D = poses
    starts, ends = np.stack([A, B, C, D]), np.stack([B, A, D, C])
    plan = plan_graph(starts, ends, [True] * 4, threshold=0.01, library=[0, 0, 1, 1])
    assert plan.keep.all() and plan.nodes == 3
    alone = plan_graph(starts, ends, [True] * 4, threshold=0.01)
    assert alone.keep.sum() == 2  # without the link, one library is outside the main component


def test_the_motion_layer_refuses_mixes_of_other_skeletons() -> None:
    with pytest.raises(LibraryError, match="different skeletons"):
        check_combination(["running", "sword"])
    with pytest.raises(LibraryError, match="two or more different libraries"):
        check_combination(["boxing", "boxing"])
    with pytest.raises(LibraryError, match="no motion library named 'boxin'"):
        load_library("running+boxin")


def test_the_running_and_boxing_library_holds_both_in_one_graph() -> None:
    lib = load_library("running+boxing")
    run, box = load_library("running"), load_library("boxing")
    assert len(lib.actions) == len(run.actions) + len(box.actions)
    assert lib.meta["combined"] == ["running", "boxing"]
    from_running = {a.start_node for a in lib.actions if a.source.startswith("running")}
    from_boxing = {a.start_node for a in lib.actions if a.source.startswith("boxing")}
    assert from_running & from_boxing  # a node where the two meet


def test_the_story_checks_clean_and_names_the_mixed_library() -> None:
    result = compile_file(STORY, catalog=default_catalog())
    assert result.warnings == []
    assert {c.name: c.library for c in result.story.characters} == {"RUNNER": "running+boxing", "BRUTE": "boxing"}
    text = STORY.read_text(encoding="utf-8").replace("running and boxing", "running and sword")
    with pytest.raises(StoryErrors) as e:
        compile_source(text, "run.story", catalog=default_catalog())
    (err,) = e.value.errors
    assert (err.span.line, err.span.column) == (13, 25) and "different skeletons" in err.message


def test_the_catalog_and_the_language_server_know_the_mixed_library() -> None:
    catalog = default_catalog()
    info = catalog.info("running+boxing")
    assert info is not None and {"jab", "sprint", "catch"} <= info.tags
    text = STORY.read_text(encoding="utf-8").rstrip("\n") + "\nRUNNER "
    doc = analyse(text, "run.story", catalog)
    labels = {i.label for i in complete(doc, Position(text.count("\n"), len("RUNNER ")))}
    assert {"jabs", "sprints"} <= labels, sorted(labels)[:40]


# ---- mixing from a time on: "From 0:08, RUNNER fights with the boxing motions." ----------------

SWITCH = """Title: t
Length: 20s
CAST:
    RUNNER: running, chaser, at (-9, 0), blue.
    BRUTE: boxer, at (0, 0), red.
EXT. STREET - NIGHT
RUNNER must hit BRUTE with a jab between 0:10 and 0:16.
From 0:08, RUNNER fights with the boxing motions.
From 0:08, RUNNER fights like a boxer.
RUNNER and BRUTE fight.
"""


def phases(text: str) -> tuple[str, list[tuple[float, str, tuple[str, ...]]], list[str]]:
    result = compile_source(text, "s.story", catalog=mix_catalog())
    runner = result.story.character("RUNNER")
    return runner.library, [(p.start, p.style, p.motions) for p in runner.phases], [w.message for w in result.warnings]


def test_a_beat_adds_its_library_and_switches_the_motions_at_its_time() -> None:
    story = parse(SWITCH, "s.story")
    beat = story.scenes[0].beats[1].clause
    assert type(beat).__name__ == "FightsWith" and [w.text for w in beat.libraries] == ["boxing"]
    # the jab, a line before the beat, is checked against running and boxing both
    assert phases(SWITCH) == ("running+boxing", [(0.0, "chaser", ("running",)), (8.0, "boxer", ("boxing",))], [])
    both = SWITCH.replace("the boxing motions", "the running and boxing motions")
    assert phases(both)[1] == [(0.0, "chaser", ("running",)), (8.0, "boxer", ())]  # () is every library
    cast = SWITCH.replace("RUNNER: running,", "RUNNER: running and boxing,")
    assert phases(cast)[1] == [(0.0, "chaser", ()), (8.0, "boxer", ("boxing",))]


def test_the_switch_is_compiled_only_when_used() -> None:
    compiled = compile_source(TEXT, "s.story", catalog=mix_catalog()).story
    assert '"motions"' not in compiled.to_json()
    switched = compile_source(SWITCH, "s.story", catalog=mix_catalog()).story
    data = json.loads(switched.to_json())
    runner = next(c for c in data["characters"] if c["name"] == "RUNNER")
    assert [p.get("motions") for p in runner["phases"]] == [["running"], ["boxing"]]
    assert type(switched).from_json(switched.to_json()) == switched


def test_fights_with_errors_are_located() -> None:
    assert errors(SWITCH.replace("the boxing motions", "the boxin motions")) == [
        ("7:30", "unknown action \"jab\": RUNNER's motions (running) have no such action"),
        ("8:35", 'unknown motion library "boxin"')]
    assert errors(SWITCH.replace("the boxing motions", "the sword motions"))[-1] == (
        "8:35", "RUNNER's motions cannot mix running and sword: they are of different skeletons (21 and 22 joints)")
    assert errors(SWITCH.replace("From 0:08, RUNNER fights with", "From 0:25, RUNNER fights with")) == [
        ("8:6", "0:25 is not before the end of the story (Length 0:20): the motions would never change")]
    assert errors(SWITCH.replace("the boxing motions", "the boxing and boxing motions")) == [
        ("8:46", 'this beat names the motion library "boxing" twice')]
    two = SWITCH.replace("RUNNER and BRUTE fight.\n", "RUNNER and BRUTE fight.\nINT. GARAGE\nAt 0:12, BRUTE falls.\n")
    assert errors(two.replace("From 0:08, RUNNER fights with", "From 0:14, RUNNER fights with")) == [
        ("8:6", "0:14 is after the end of this scene (the next one starts at 0:12)")]


def test_the_same_motions_again_is_a_warning() -> None:
    same = SWITCH.replace("RUNNER: running,", "RUNNER: boxing, chaser,").replace("chaser, chaser", "chaser")
    assert phases(same)[2][-1] == "RUNNER already fights with the boxing motions"
    again = SWITCH + "From 0:12, RUNNER fights with the boxing motions.\n"
    assert phases(again)[2] == ["RUNNER already fights with the boxing motions (since 0:08)"]


def test_the_language_server_offers_the_libraries_after_fights_with() -> None:
    catalog = default_catalog()
    base = SWITCH.rstrip("\n")
    for line, want in (("RUNNER fights with the ", {"boxing", "running"}), ("RUNNER fights with the boxing ", {"motions", "and"}),
                       ("RUNNER fights with the running and ", {"boxing"})):
        text = base + "\n" + line
        doc = analyse(text, "s.story", catalog)
        labels = {i.label for i in complete(doc, Position(text.count("\n"), len(line)))}
        assert want <= labels, (line, sorted(labels)[:20])
    text = base + "\nRUNNER "
    doc = analyse(text, "s.story", catalog)
    labels = {i.label for i in complete(doc, Position(text.count("\n"), len("RUNNER ")))}
    assert {"fights with the", "jabs", "sprints"} <= labels, sorted(labels)[:40]  # the beat widened the library


def test_a_planned_runner_runs_first_and_boxes_after_the_switch() -> None:
    """stories/run-then-box.story planned (depth 2, 8 s): every action RUNNER chooses before 0:03 is
    running's, every one it begins from the first decision after 0:03 on is boxing's (the stop that
    takes it from a stride to the guard, where the libraries meet, may come between), and it throws
    a boxing blow."""
    from runtime.planner import SearchLimits, plan_story

    story = compile_file(ROOT / "stories" / "run-then-box.story", catalog=default_catalog()).story
    story = dataclasses.replace(story, length=8.0)
    libraries = {name: load_library(name) for name in sorted({c.library for c in story.characters})}
    tl = plan_story(story, libraries, limits=SearchLimits(depth=2), jobs=1)
    lib = libraries["running+boxing"]
    owner = {a.name: lib.meta["combined"][lib.meta["action_library"][a.index]] for a in lib.actions}
    runner = next(c for c in tl.characters if c.name == "RUNNER")
    chosen = [(r.start, owner[r.action], r.category) for r in runner.actions if not r.forced]
    before = [o for t, o, _ in chosen if t < 3.0]
    after = [(o, c) for t, o, c in chosen if t >= 3.0]
    assert before and set(before) == {"running"}, chosen
    bridge = 1 if after and after[0][0] == "running" else 0  # a stride's way back to the guard
    assert after[bridge:] and {o for o, _ in after[bridge:]} == {"boxing"}, chosen
    assert "attack" in {c for _, c in after[bridge:]}, chosen


def test_a_phase_view_chooses_only_its_libraries_and_the_way_to_them() -> None:
    from runtime.planner.libview import build_view, chosen_from

    lib = load_library("running+boxing")
    view = build_view(lib)
    assert chosen_from(view, ()) is view
    boxing = chosen_from(view, ("boxing",))
    assert chosen_from(boxing, ("boxing",)) is boxing and chosen_from(boxing, ()) is view
    own = lib.from_libraries(("boxing",))
    starts = set(int(n) for n in view.start_node[own & view.choosable])
    for node in range(len(view.node_ptr) - 1):
        acts = boxing.out_actions(node)
        assert acts.size, node  # never left without a choice
        if node in starts:
            assert own[acts].all(), node
        else:  # a node of running's alone: only the way toward boxing's
            assert not own[acts].any(), node
    assert (boxing.dur == view.dur).all() and boxing.caps is view.caps
