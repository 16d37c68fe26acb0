"""The compiled story's JSON loads strictly: every golden file loads back, anything else says what is wrong."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from compiler.compiled import CompiledDataError, CompiledStory, Opponent, from_data
from tests.regenerate_golden import golden_path, story_files

STORIES = story_files()
KNOCKOUT = json.loads(golden_path(Path("knockout.story")).read_text(encoding="utf-8"))


@pytest.mark.parametrize("story", STORIES, ids=[s.stem for s in STORIES])
def test_every_golden_file_loads_back_to_the_same_text(story: Path) -> None:
    text = golden_path(story).read_text(encoding="utf-8")
    assert CompiledStory.from_json(text).to_json() == text


def broken(change: Callable[[dict[str, Any]], None]) -> str:
    """The message of loading knockout's golden file after ``change``."""
    data = copy.deepcopy(KNOCKOUT)
    change(data)
    with pytest.raises(CompiledDataError) as e:
        CompiledStory.from_json(json.dumps(data))
    return str(e.value)


def test_an_unknown_key_is_an_error() -> None:
    assert broken(lambda d: d.update(colour="red")) == (
        "CompiledStory: unknown key 'colour' in CompiledStory (its keys are title, author, source, seed, "
        "length, frame_rate, default_library, characters, props, scenes, camera, table, version)")
    assert broken(lambda d: d["characters"][0]["opponents"][0].update(since=3)) == (
        "CompiledStory.characters[0].opponents[0]: unknown key 'since' in Opponent "
        "(its keys are name, role, start)")


def test_a_value_outside_its_literal_is_an_error() -> None:
    assert broken(lambda d: d["characters"][0]["opponents"][0].update(role="punches")) == (
        "CompiledStory.characters[0].opponents[0].role: 'punches' is not one of 'fights', 'chases', 'flees'")
    assert broken(lambda d: d["camera"][0].update(mode="zoom")) == (
        "CompiledStory.camera[0].mode: 'zoom' is not one of 'follow', 'whole', 'orbit'")


def test_a_value_of_the_wrong_kind_is_an_error() -> None:
    assert broken(lambda d: d.update(seed="7")) == "CompiledStory.seed: expected a whole number, found the string '7'"
    assert broken(lambda d: d.update(length=True)) == "CompiledStory.length: expected a number, found true"
    assert broken(lambda d: d["characters"][0].update(start=[1, 2, 3])) == (
        "CompiledStory.characters[0].start: expected 2 values, found 3")
    assert broken(lambda d: d["characters"][0].update(facing="north")) == (
        "CompiledStory.characters[0].facing: expected a number, found the string 'north'")
    assert broken(lambda d: d.update(characters={})) == "CompiledStory.characters: expected a list, found an object"


def test_a_missing_field_is_an_error_and_a_missing_default_is_not() -> None:
    assert broken(lambda d: d["characters"][0].pop("name")) == "CompiledStory.characters[0]: Character has no 'name'"
    assert from_data(Opponent, {"name": "B", "role": "chases", "start": 1}) == Opponent("B", "chases", 1.0)
    data = copy.deepcopy(KNOCKOUT)
    del data["format"], data["table"]
    assert from_data(CompiledStory, data).table == ()


def test_the_error_is_a_value_error() -> None:
    """Readers of story.json beside a timeline catch ValueError (``stagefight render --from``)."""
    assert issubclass(CompiledDataError, ValueError)
