"""Whole scenes on the toy library: determinism across runs and jobs, exports that load back."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from compiler.compiled import (CheckPoint, CompetitiveTerms, CompiledStory, CooperativeTerms, Character, Opponent,
                               Phase, Prop, Requirement)
from runtime.motion import bvh
from runtime.planner import plan_story
from runtime.planner.scene import components, linked_groups
from runtime.commands.common import write_plan

from .toylib import build_toy_library

COMP = CompetitiveTerms(10, 0, 10, 0.8, 1000, 1000, 1000, 10, 0, 0, 5)
COOP = CooperativeTerms(0, 10, 100000)


def crowd(pairs: int = 3, length: float = 4.0, spacing: float = 3.0) -> CompiledStory:
    """``pairs`` boxing pairs ``spacing`` metres apart (3 m: close enough to be one component, solid to
    each other; 12 m: a component each)."""
    chars = []
    for k in range(pairs):
        y = spacing * k
        path = (CheckPoint((1.0, y + 1.0), None), CheckPoint((2.0, y + 2.0), 3.0))
        for side, x, opp in (("R", 0.0, "B"), ("B", 0.9, "R")):
            chars.append(Character(
                name=f"P{k}{side}", library="toy", colour=(1.0, 0.1, 0.1) if side == "R" else (0.1, 0.1, 1.0),
                colour_name="red", team=None, start=(x, y), facing=None, facing_target=f"P{k}{opp}", enters=0.0,
                phases=(Phase(0.0, "boxer", COMP, COOP, 2),), opponents=(Opponent(f"P{k}{opp}", "fights", 0.0),),
                path=path, requirements=(Requirement("must_not", ("fall",), None, 2.0, line=1),)))
    return CompiledStory(title="crowd", author=None, source="crowd.story", seed=5, length=length, frame_rate=30.0,
                         default_library="toy", characters=tuple(chars),
                         props=(Prop("CAR", (4.5, 1.8, 1.5), (-10.0, 1.0), (10.0, 1.0), 8.0, 1.0, 0.0),))


def test_components_are_the_pairs() -> None:
    assert linked_groups(crowd(3)) == [["P0R", "P0B"], ["P1R", "P1B"], ["P2R", "P2B"]]
    # 3 m apart the pairs can come within reach: simulated together, solid to each other (issue 10)
    assert components(crowd(3)) == [["P0R", "P0B", "P1R", "P1B", "P2R", "P2B"]]


@pytest.mark.slow
def test_same_bytes_across_runs_and_jobs(tmp_path: Path) -> None:
    lib = {"toy": build_toy_library()}
    story = crowd(3)
    outs = []
    for k, jobs in enumerate((1, 2, 1)):
        tl = plan_story(story, lib, jobs=jobs)
        d = tmp_path / f"run{k}"
        write_plan(tl, story, d)
        outs.append({p.name: p.read_bytes() for p in sorted(d.iterdir())})
    assert outs[0] == outs[1] == outs[2]
    assert "timeline.npz" in outs[0] and "P0R.bvh" in outs[0]


def test_seed_changes_the_scene() -> None:
    import dataclasses

    lib = {"toy": build_toy_library()}
    a = plan_story(crowd(1), lib)
    b = plan_story(dataclasses.replace(crowd(1), seed=6), lib)
    assert not np.array_equal(a.characters[0].joints, b.characters[0].joints)


def test_exports_load_back(tmp_path: Path) -> None:
    lib = {"toy": build_toy_library()}
    story = crowd(1, length=3.0)
    tl = plan_story(story, lib)
    write_plan(tl, story, tmp_path)
    for track in tl.characters:
        m = bvh.load(tmp_path / f"{track.name}.bvh")
        assert m.frame_count == tl.frame_count == 90
        assert abs(m.fps - 30.0) < 1e-6
        assert np.allclose(m.root_positions, track.root_positions, atol=1e-4)


def test_the_car_knocks_down_whoever_is_in_its_way() -> None:
    lib = {"toy": build_toy_library()}
    tl = plan_story(crowd(1, length=4.0), lib)
    hits = [e for e in tl.events if e.kind == "prop_collision"]
    assert hits, "the car crosses y = 1 where the pair stands"
    victim = tl.character(hits[0].who)
    forced = [a for a in victim.actions if a.forced and a.start >= hits[0].time - 1e-9]
    assert forced and "fall" in forced[0].tags


def test_parallel_subtrees_change_nothing(tmp_path: Path) -> None:
    """One pair (one component) planned with a pool of two workers gives the same bytes as alone."""
    import dataclasses

    lib = {"toy": build_toy_library()}
    story = crowd(1, length=3.0)
    story = dataclasses.replace(story, characters=tuple(
        dataclasses.replace(c, phases=tuple(dataclasses.replace(p, intelligence=3) for p in c.phases))
        for c in story.characters))
    outs = []
    for jobs in (1, 2):
        tl = plan_story(story, lib, jobs=jobs)
        d = tmp_path / f"jobs{jobs}"
        write_plan(tl, story, d)
        outs.append({p.name: p.read_bytes() for p in sorted(d.iterdir())})
    assert outs[0] == outs[1]
