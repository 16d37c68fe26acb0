"""Every story plans to its golden plan summary.

Planning whole stories at their own depths takes minutes (a depth-4 boxer
plans at several times real time), so the summaries pin a SHORT prefix
planned shallowly: the first ``PLAN_SECONDS`` (3 s) of each story with every
character at depth ``PLAN_DEPTH`` (2), all stories together in well under a
minute.  They still pin what the planner does with each story: every
character's actions, event counts by kind, damage, nodes, actions per node,
check points and requirements.

The summaries change whenever the planner or a motion library changes what
the characters do; then regenerate them on purpose and review the diff:
``python -m tests.regenerate_golden --plans`` (``make golden`` rewrites the
compiled stories too).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.regenerate_golden import PLANS, plan_path, plan_text, story_files

STORIES = story_files()


def test_every_story_has_a_plan_summary() -> None:
    for story in STORIES:
        assert plan_path(story).exists(), f"run `python -m tests.regenerate_golden --plans` for {story.name}"
    assert {p.name for p in PLANS.glob("*.json")} == {plan_path(s).name for s in STORIES}


@pytest.mark.slow
@pytest.mark.parametrize("story", STORIES, ids=[s.stem for s in STORIES])
def test_plan_summary(story: Path) -> None:
    text = plan_text(story)
    golden = plan_path(story).read_text(encoding="utf-8")
    if text != golden:
        now, then = json.loads(text), json.loads(golden)
        changed = sorted(k for k in set(now["characters"]) | set(then["characters"])
                         if now["characters"].get(k) != then["characters"].get(k))
        pytest.fail(f"{story.name} no longer plans to its golden summary (characters changed: {changed}; events "
                    f"{then['events']} -> {now['events']}); if the change is meant, run "
                    "`python -m tests.regenerate_golden --plans` and review the diff")
