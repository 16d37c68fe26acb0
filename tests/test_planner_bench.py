"""`bench plan`'s rows and the components' schedule (issue 14), on the toy library."""

from __future__ import annotations

import dataclasses

import pytest

from runtime.planner import plan_story
from runtime.planner.bench import bench_plan, bench_scaling, format_table
from runtime.planner.plan import component_cost, schedule
from runtime.planner.scene import components
from runtime.planner.search import SearchLimits

from .test_planner_scene import crowd
from .toylib import build_toy_library

ROW_KEYS = {"scene", "depth", "jobs", "nodes", "nodes_per_second", "nodes_per_cpu_second", "planning_seconds",
            "cpu_seconds", "real_time_factor", "peak_memory_mb", "seconds_per_decision"}


def test_schedule_hands_out_the_costliest_first_ties_in_cast_order() -> None:
    assert schedule([1.0, 5.0, 1.0, 9.0, 5.0]) == [3, 1, 4, 0, 2]
    assert schedule([2.0] * 4) == [0, 1, 2, 3]
    assert schedule([]) == []


def test_component_cost_grows_with_depth_and_cast() -> None:
    story = crowd(2, spacing=12.0)
    deep = dataclasses.replace(story, characters=tuple(
        dataclasses.replace(c, phases=tuple(dataclasses.replace(p, intelligence=4) for p in c.phases))
        if c.name.startswith("P1") else c for c in story.characters))
    groups = components(deep)
    costs = [component_cost(deep, g, SearchLimits()) for g in groups]
    assert costs[1] > costs[0] > 0
    assert schedule(costs) == [1, 0]
    # a depth for everyone makes the pairs alike
    alike = [component_cost(deep, g, SearchLimits(depth=2)) for g in groups]
    assert alike[0] == alike[1]
    assert component_cost(deep, groups[0] + groups[1], SearchLimits(depth=2)) == 2 * alike[0]


@pytest.mark.slow
def test_longest_first_keeps_the_bytes() -> None:
    """Components handed out in another order merge in cast order: the timeline is the one of one job."""
    lib = {"toy": build_toy_library()}
    story = crowd(3, length=2.0, spacing=12.0)
    story = dataclasses.replace(story, characters=tuple(
        dataclasses.replace(c, phases=tuple(dataclasses.replace(p, intelligence=3 if c.name.startswith("P2") else 1)
                                            for p in c.phases)) for c in story.characters))
    one, two = plan_story(story, lib, jobs=1), plan_story(story, lib, jobs=2)
    assert [t.name for t in one.characters] == [t.name for t in two.characters]
    for a, b in zip(one.characters, two.characters):
        assert a.joints.tobytes() == b.joints.tobytes() and a.actions == b.actions
    assert one.events == two.events


def test_bench_rows_name_their_scene_and_report_the_costs() -> None:
    lib = {"toy": build_toy_library()}
    rows = bench_plan(crowd(1, length=1.0), lib, [1, 2], scene="pair", jobs=1)
    assert [r["depth"] for r in rows] == [1, 2]
    for r in rows:
        assert ROW_KEYS <= set(r) and r["scene"] == "pair" and r["jobs"] == 1
        assert r["nodes"] > 0 and r["cpu_seconds"] > 0 and r["peak_memory_mb"] > 0
    assert rows[1]["nodes"] > rows[0]["nodes"]
    assert "pair" in format_table(rows)


def test_bench_scaling_compares_one_job_with_more() -> None:
    lib = {"toy": build_toy_library()}
    one, many = bench_scaling(crowd(2, length=1.0, spacing=12.0), lib, 1, scene="crowd", jobs=2)
    assert (one["jobs"], many["jobs"]) == (1, 2)
    assert one["nodes"] == many["nodes"]
    assert "speedup_over_one_job" in many and "speedup_over_one_job" not in one
    assert "x" in format_table([one, many]).splitlines()[3]
