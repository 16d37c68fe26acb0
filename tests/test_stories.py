"""The paper's scenes as stories: each names the figure it recreates, checks clean, and the crowd scenes
keep their pairs apart as the figures show (Fig. 10 right: chasing pairs that never collide; Fig. 11 b:
sword pairs whose trajectories cross apart in time).

Pairs of a crowd that can meet are simulated together and are solid to one another (issue 10), but it is
still the story's layout and timing that must keep them apart; these tests plan the two scenes whole, at their own
depths (about 10 s of planning on 2 cores), and measure the closest two characters of different pairs come.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler.driver import compile_file
from runtime.commands.catalog import default_catalog
from runtime.motion.libraries import load_libraries
from runtime.commands.experiment import project_story
from runtime.experiments.common import closest_between_groups
from runtime.planner import plan_story
from runtime.planner.scene import linked_groups

ROOT = Path(__file__).resolve().parent.parent
STORIES = sorted((ROOT / "stories").glob("*.story"))
KEPT_AS_WRITTEN = {"knockout", "alley"}
"""The two stories of LANGUAGE.md (Fig. 11 c and d), kept exactly as they were written (no header)."""
SOLID_WORLD = {"bystander", "pincer-close", "tight-crowd", "tight-ring", "wall-duel"}
"""Our own scenes for issue 10 (a solid world: tight crowds, walls, a bystander, two chasers of one runaway):
no figure of the paper, so their opening comment names the issue instead."""
APART = 1.0
"""Metres: closer than this, two characters' bodies (about 0.25 m in radius, arms out) may touch."""


@pytest.mark.parametrize("story", STORIES, ids=[s.stem for s in STORIES])
def test_each_story_names_its_figure_and_checks_clean(story: Path) -> None:
    result = compile_file(story, catalog=default_catalog())
    assert result.warnings == []
    if story.stem not in KEPT_AS_WRITTEN:
        first = story.read_text(encoding="utf-8").splitlines()[0]
        if story.stem in SOLID_WORLD:
            assert first.startswith("# ") and "(issue 10)" in first, f"{story.name} should name its issue"
        else:
            assert first.startswith("# Fig. "), f"{story.name} should open with a comment naming its figure"


@pytest.mark.slow
@pytest.mark.parametrize("stem", ["chase-lanes", "crossing-swords"])
def test_crowd_pairs_never_meet(stem: str) -> None:
    story = project_story(stem)
    groups = linked_groups(story)
    assert len(groups) >= 4 and all(len(g) == 2 for g in groups)
    timeline = plan_story(story, load_libraries(c.library for c in story.characters), jobs=2)
    distance, a, b, when = closest_between_groups(timeline, groups)
    assert distance > APART, f"{a} and {b} come within {distance:.2f} m at {when:.1f} s"
