"""The experiments on tiny configurations (seconds each): they plan, their numbers are shaped as documented,
they are the same run to run and for any number of workers, and the command and the page write what they say.

The real sizes take minutes (``stagefight experiment all --quick``, docs/results.md); here every experiment
plans a second or two at depths 1-3, so the numbers mean nothing about the paper's claims, only that the
machinery measures what it says.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from runtime.cli import main
from runtime.commands.experiment import project_story
from runtime.experiments import NAMES, chase, cost, intelligence, module, path, pruning
from runtime.experiments.common import Column, Result, polyline_distance
from runtime.experiments.runner import (
    csv_text,
    make_config,
    markdown_table,
    run_experiment,
    write_index,
    write_result,
)

TINY: dict[str, Any] = {
    "intelligence": intelligence.Config(seeds=2, length=1.0, deep=2, shallow=1),
    "chase": chase.Config(seeds=1, length=2.0, chaser_depths=(1, 2)),
    "path": path.Config(seeds=1, length=3.5, depths=(1, 2)),
    "pruning": pruning.Config(seeds=1, length=1.0, depth=2, exact=True, libraries=("boxing", "running")),
    "cost": cost.Config(seconds=0.5, deep_seconds=None, deep_from=3, depths=(1, 2, 3)),
}


@pytest.fixture(scope="module")
def results() -> dict[str, Result]:
    return {name: run_experiment(name, stories=project_story, config=TINY[name], jobs=2) for name in NAMES}


@pytest.mark.slow
def test_intelligence_shape(results: dict[str, Result]) -> None:
    r = results["intelligence"]
    payload = r.payload()
    assert set(payload) >= {"win_rate_deeper", "wins", "draws", "losses", "seeds", "rows"}
    assert 0.0 <= payload["win_rate_deeper"] <= 1.0
    assert payload["wins"] + payload["draws"] + payload["losses"] == payload["seeds"] == 2
    # odd seeds swap who is deeper, so both characters take the deeper part
    assert [row["deeper"] for row in payload["rows"]] == ["SAGE", "ROOKIE"]
    for row in payload["rows"]:
        expected = ("deeper" if row["damage_deeper"] > row["damage_shallower"] else
                    "shallower" if row["damage_deeper"] < row["damage_shallower"] else "draw")
        assert row["winner"] == expected


@pytest.mark.slow
def test_chase_shape(results: dict[str, Result]) -> None:
    rows = results["chase"].payload()
    assert isinstance(rows, list) and [r["chaser_depth"] for r in rows] == [1, 2]
    for r in rows:
        assert r["runaway_depth"] == 2 and r["runs"] == 1 and 0 <= r["caught"] <= 1
        assert r["mean_distance_m"] > 0 and r["closest_m"] <= r["mean_distance_m"]
        assert (r["mean_time_to_catch_s"] is None) == (r["caught"] == 0)


@pytest.mark.slow
def test_path_shape(results: dict[str, Result]) -> None:
    rows = results["path"].payload()
    assert [r["depth"] for r in rows] == [1, 2]
    for r in rows:
        assert {"depth", "separate_mean_m", "folded_mean_m", "separate_late_s", "folded_late_s"} <= set(r)
        for mode in ("separate", "folded"):
            assert 0 <= r[f"{mode}_mean_m"] <= r[f"{mode}_max_m"]
            assert r[f"{mode}_late_s"] >= 0


@pytest.mark.slow
def test_pruning_shape(results: dict[str, Result]) -> None:
    rows = results["pruning"].payload()
    assert [r["library"] for r in rows] == ["boxing", "running"]
    for r in rows:
        assert {"library", "before", "after"} <= set(r)
        assert r["before"] >= r["after"] > 0
        assert r["exact_before"] >= r["exact_after"] > 0
        assert (r["paper_before"], r["paper_after"]) == pruning.PAPER[r["library"]]


@pytest.mark.slow
def test_cost_shape(results: dict[str, Result]) -> None:
    rows = results["cost"].payload()
    assert [r["depth"] for r in rows] == [1, 2, 3]
    assert rows[0]["nodes"] < rows[1]["nodes"]
    assert rows[2]["decisions"] == 1 and rows[2]["real_time_factor"] is None  # the first decision only
    assert rows[0]["real_time_factor"] > 0 and rows[1]["growth"] > 1


@pytest.mark.slow
def test_results_are_the_same_for_any_number_of_workers(results: dict[str, Result]) -> None:
    again = run_experiment("intelligence", stories=project_story, config=TINY["intelligence"], jobs=1)
    assert again.rows == results["intelligence"].rows
    again = run_experiment("path", stories=project_story, config=TINY["path"], jobs=1)
    assert again.rows == results["path"].rows


@pytest.mark.slow
def test_files_and_page(results: dict[str, Result], tmp_path: Path) -> None:
    for r in results.values():
        paths = write_result(r, tmp_path)
        assert [p.name for p in paths] == [f"{r.name}.{ext}" for ext in ("csv", "md", "json", "png")]
        assert paths[3].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        header = paths[0].read_text().splitlines()[0].split(",")
        assert header == [c.key for c in r.columns]
        assert len(paths[0].read_text().splitlines()) == len(r.rows) + 1
        assert json.loads(paths[2].read_text())["rows"] == json.loads(json.dumps(r.rows))
    page = write_index(list(results.values()), tmp_path, command="stagefight experiment all --quick").read_text()
    for name in NAMES:
        for ext in ("csv", "md", "png"):
            assert f'href="{name}.{ext}"' in page or f'src="{name}.{ext}"' in page


def test_page_escapes_text(tmp_path: Path) -> None:
    evil = Result(name="cost", title="<script>alert(1)</script>", claim="a & b", setup="<b>", finding="<i>",
                  columns=[Column("depth", "<th>")], rows=[{"depth": "<td>"}], seconds=1.0)
    page = write_index([evil], tmp_path).read_text()
    assert "<script>alert" not in page and "&lt;script&gt;" in page
    assert "<td><td></td>" not in page and "&lt;td&gt;" in page


def test_tables() -> None:
    r = Result(name="x", title="t", claim="c", setup="s", finding="f",
               columns=[Column("a", "A"), Column("b", "B", "{:.2f}")], rows=[{"a": "boxing", "b": 1.234}, {"a": "x", "b": None}])
    assert markdown_table(r).splitlines() == ["| A | B |", "|---|---:|", "| boxing | 1.23 |", "| x | - |"]
    assert csv_text(r) == "a,b\nboxing,1.234\nx,\n"


def test_polyline_distance() -> None:
    line = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    pts = np.array([[1.0, 1.0], [3.0, 1.0], [-1.0, 0.0], [2.0, 3.0], [1.0, 0.0]])
    assert np.allclose(polyline_distance(pts, line), [1.0, 1.0, 1.0, 1.0, 0.0])
    assert np.allclose(polyline_distance(pts[:1], line[:1]), [np.sqrt(2.0)])


@pytest.mark.slow
def test_command_prints_json_and_writes_the_plot(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(module("pruning").Config, "quick", classmethod(lambda cls: TINY["pruning"]))
    assert main(["experiment", "pruning", "--quick", "--json", "-q", "-o", str(tmp_path)]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [set(r) >= {"library", "before", "after"} for r in rows] == [True, True]
    assert (tmp_path / "pruning.png").is_file()
    assert main(["experiment", "pruning", "--quick", "-q", "--seeds", "1", "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "Table V" in out and "boxing" in out and "pruning.png" in out


@pytest.mark.slow
def test_command_all_writes_every_table_plot_and_the_page(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    for name in NAMES:
        monkeypatch.setattr(module(name).Config, "quick", classmethod(lambda cls, n=name: TINY[n]))
    assert main(["experiment", "all", "--quick", "--json", "-q", "-o", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == set(NAMES) and "win_rate_deeper" in data["intelligence"]
    for name in NAMES:
        for ext in ("csv", "md", "json", "png"):
            assert (tmp_path / f"{name}.{ext}").is_file()
    page = (tmp_path / "index.html").read_text()
    assert "stagefight experiment all --quick" in page


def test_bad_seeds_is_an_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["experiment", "chase", "--seeds", "0"]) == 2
    assert "--seeds" in capsys.readouterr().err


def test_intelligence_gap_moves_the_second_boxer() -> None:
    story = intelligence.with_gap(project_story("deep-vs-shallow"), 1.5)
    a, b = story.characters
    assert a.start == (0.0, 0.0) and np.allclose(b.start, (1.5, 0.0))


def test_exact_reaches_only_the_experiments_that_have_the_switch() -> None:
    assert make_config("chase", quick=True, exact=True).exact is True
    assert make_config("chase", quick=True).exact is False
    assert make_config("pruning", quick=True, exact=True).exact is True
    assert make_config("intelligence", quick=True, exact=True) == make_config("intelligence", quick=True)


def test_an_exact_chase_searches_every_variant(monkeypatch: pytest.MonkeyPatch) -> None:
    seen = []
    import runtime.planner as planner

    real = planner.plan_story
    monkeypatch.setattr(planner, "plan_story", lambda *a, **k: seen.append(k["limits"].exact) or real(*a, **k))
    config = chase.Config(seeds=1, length=0.5, chaser_depths=(1,), exact=True)
    run_experiment("chase", stories=project_story, config=config, jobs=1)
    assert seen == [True]
