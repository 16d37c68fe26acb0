"""Every story compiles to its golden JSON, byte for byte, run after run, and the JSON loads back equal.

The golden files change only on purpose: ``make golden`` rewrites them
(``python -m tests.regenerate_golden``); review the diff before committing.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from compiler.compiled import FORMAT, VERSION, CompiledStory
from compiler.driver import compile_file, compile_source
from tests.catalogs import builtin_catalog
from tests.regenerate_golden import compiled_text, golden_path, story_files

STORIES = story_files()
BUILTIN = builtin_catalog()


def test_every_story_has_a_golden_file() -> None:
    assert {p.stem for p in STORIES} >= {"knockout", "alley"}
    for story in STORIES:
        assert golden_path(story).exists(), f"run `make golden` to create {golden_path(story).name}"
    names = {golden_path(s).name for s in STORIES}
    assert {p.name for p in golden_path(STORIES[0]).parent.glob("*.json")} == names


@pytest.mark.parametrize("story", STORIES, ids=[s.stem for s in STORIES])
def test_golden(story: Path) -> None:
    assert compiled_text(story) == golden_path(story).read_text(encoding="utf-8"), (
        f"{story.name} no longer compiles to its golden file; if the change is meant, run `make golden`")


@pytest.mark.parametrize("story", STORIES, ids=[s.stem for s in STORIES])
def test_round_trip(story: Path) -> None:
    compiled = compile_file(story, catalog=BUILTIN).story
    text = compiled.to_json()
    back = CompiledStory.from_json(text)
    assert back == compiled
    assert back.to_json() == text
    data = json.loads(text)
    assert (data["format"], data["version"]) == (FORMAT, VERSION)
    assert list(data) == sorted(data)


@pytest.mark.parametrize("story", STORIES, ids=[s.stem for s in STORIES])
def test_deterministic_and_clean(story: Path) -> None:
    text = story.read_text(encoding="utf-8")
    first = compile_source(text, story.name, catalog=BUILTIN)
    assert first.warnings == []
    assert compile_source(text, story.name, catalog=BUILTIN).story.to_json() == first.story.to_json()
    # The same story with Windows line ends, a byte order mark and tabs compiles the same.
    windows = "\ufeff" + text.replace("    ", "\t").replace("\n", "\r\n")
    assert compile_source(windows, story.name, catalog=BUILTIN).story.to_json() == first.story.to_json()


def test_done_when_knockout_shows_the_directions() -> None:
    """Issue 2's acceptance: HERO's check points, BRUTE's A- window before 0:30, HERO's change at 0:20."""
    knockout = Path(__file__).resolve().parent.parent / "stories" / "knockout.story"
    data = json.loads(compile_file(knockout, catalog=BUILTIN).story.to_json())
    hero, brute = data["characters"]
    assert [(c["position"], c["time"]) for c in hero["path"]] == [
        ([2.0, 0.0], None), ([5.0, 3.0], 12.0), ([8.0, 9.0], 24.0), ([9.0, 14.0], 32.0)]
    assert brute["requirements"] == [{
        "after_reaching": None, "at": None, "by": None, "end": 30.0, "kind": "must_not", "line": 21,
        "radius": None, "start": None, "tags": ["fall"]}]
    assert [(p["start"], p["style"], p["intelligence"]) for p in hero["phases"]] == [
        (0.0, "outboxer", 2), (20.0, "brawler", 2)]
    assert hero["phases"][1]["competitive"]["r_d"] == 0.6
