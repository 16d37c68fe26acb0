"""`--takes N` (issue 11 item 5): seeds derived from the story's, the kept take scored from its timeline,
every take listed in the summary, takes.json and the report, and the same bytes for the same N."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from runtime.cli import main
from runtime.planner import takes as T
from runtime.render.report import ReportFiles, TakeRow, read_takes, render_report, takes_json
from runtime.render.sample import sample_story, sample_timeline
from runtime.timeline import CheckPointRecord, RequirementOutcome, Timeline

ROOT = Path(__file__).resolve().parent.parent
SHORT = ROOT / "tests" / "stories" / "short.story"


def cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# ---- seeds and scores ---------------------------------------------------------------------------


def test_take_one_keeps_the_story_seed_and_the_others_step_by_the_golden_ratio() -> None:
    assert T.take_seed(2, 1) == 2
    assert T.take_seed(2, 2) == 2 + 0x9E3779B9
    assert T.take_seed(2, 3) == (2 + 2 * 0x9E3779B9) % 2 ** 32 == 1013904244
    assert T.take_seed(2 ** 32 - 1, 2) == (2 ** 32 - 1 + 0x9E3779B9) % 2 ** 32
    assert len({T.take_seed(7, k) for k in range(1, 65)}) == 64  # every take of the largest N its own seed


def _requirement(met: bool) -> RequirementOutcome:
    return RequirementOutcome(who="HERO", kind="must", tags=("fall",), start=None, end=None, at=None, by=None,
                              met=met, line=1)


def _timeline(met: tuple[bool, ...], reached: tuple[tuple[float | None, float | None], ...], hits: int) -> Timeline:
    tl = sample_timeline(2.0, 10.0)
    tl.metrics = replace(tl.metrics, requirements=tuple(_requirement(m) for m in met))
    tl.characters[0].path = tuple(CheckPointRecord((0.0, 0.0), t, r, 0.1) for t, r in reached)
    for c in tl.characters[1:]:
        c.path = ()
    hit = next(e for e in sample_timeline(2.0, 10.0).events if e.kind == "hit")
    tl.events = [e for e in tl.events if e.kind != "hit"] + [hit] * hits
    return tl


def test_a_take_scores_directions_kept_then_blows_landed() -> None:
    tl = _timeline((True, False, True), ((1.0, 1.9), (1.0, 2.1), (None, 5.0), (3.0, None)), hits=4)
    # requirements: 2 of 3 met; check points: 0.9 s late kept, 1.1 s late not, untimed reached kept, never not
    assert T.score(tl) == (4, 7, 4)


def test_the_kept_take_keeps_most_directions_then_lands_most_blows_then_comes_first() -> None:
    rows = [T.TakeScore(1, 2, 3, 5, 9), T.TakeScore(2, 5, 4, 5, 1), T.TakeScore(3, 6, 4, 5, 2),
            T.TakeScore(4, 8, 4, 5, 2)]
    assert T.best(rows) == 2  # 4 directions, then 2 blows; take 4 ties and comes later
    assert T.best([T.TakeScore(1, 2, 0, 0, 0), T.TakeScore(2, 3, 0, 0, 0)]) == 0


@pytest.mark.parametrize("jobs", [1, 2])
def test_plan_takes_keeps_the_best_take_in_parallel_or_not(jobs: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """The planner stood in by a function of the seed: the kept take and the scores do not depend on jobs."""
    seeds = [T.take_seed(2, k) for k in range(1, 5)]
    blows = {seeds[0]: 1, seeds[1]: 3, seeds[2]: 3, seeds[3]: 0}

    def fake_plan(story, libraries, *, limits, jobs):  # type: ignore[no-untyped-def]
        return replace_seed(_timeline((True,), (), hits=blows[story.seed]), story.seed)

    monkeypatch.setattr(T, "plan_story", fake_plan)
    story = sample_story(sample_timeline(2.0, 10.0))
    timeline, kept, scores = T.plan_takes(replace(story, seed=2), {}, 4, jobs=jobs)
    assert [(s.take, s.seed, s.directions_kept, s.directions, s.blows_landed, s.kept) for s in scores] == [
        (1, seeds[0], 1, 1, 1, False), (2, seeds[1], 1, 1, 3, True), (3, seeds[2], 1, 1, 3, False),
        (4, seeds[3], 1, 1, 0, False)]
    assert kept.seed == timeline.seed == seeds[1]


def replace_seed(tl: Timeline, seed: int) -> Timeline:
    tl.seed = seed
    return tl


# ---- the command line ---------------------------------------------------------------------------


@pytest.mark.parametrize(("argv", "message"), [
    (["plan", "S", "--takes", "0"], "argument --takes: 0 is out of range (1 to 64)"),
    (["plan", "S", "--takes", "65"], "argument --takes: 65 is out of range (1 to 64)"),
    (["render", "S", "--takes", "-1"], "argument --takes: -1 is out of range (1 to 64)"),
    (["render", "S", "--takes", "two"], "argument --takes: 'two' is not a whole number"),
])
def test_takes_out_of_range_is_refused(argv: list[str], message: str, tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = cli(capsys, *[str(SHORT) if a == "S" else a for a in argv])
    assert code == 2 and message in err and out == ""


def test_takes_with_from_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = cli(capsys, "render", "--from", str(tmp_path / "timeline.json"), "--takes", "2")
    assert code == 2
    assert "--takes plans a story; --from renders a timeline already planned" in err


def test_takes_json_round_trips_and_the_report_lists_every_take() -> None:
    rows = [TakeRow(1, 2, 3, 4, 5), TakeRow(2, 2654435771, 4, 4, 1, kept=True)]
    text = takes_json(rows)
    assert json.loads(text)["format"] == "stagefight.takes"
    html = render_report(sample_timeline(0.5, 10.0), ReportFiles(), takes=rows)
    assert 'id="takes"' in html and "2654435771" in html and "3 of 4" in html and "4 of 4" in html
    assert html.count(">kept<") == 1
    assert 'id="takes"' not in render_report(sample_timeline(0.5, 10.0), ReportFiles())


def test_read_takes_refuses_what_is_not_a_takes_file(tmp_path: Path) -> None:
    for text in ("{", "[]", '{"format": "stagefight.takes", "version": 1, "takes": [{"take": 1}]}',
                 '{"format": "stagefight.takes", "version": 1, "takes": [{"take": 1, "seed": "x", '
                 '"directions_kept": 0, "directions": 0, "blows_landed": 0, "kept": true}]}'):
        (tmp_path / "takes.json").write_text(text, encoding="utf-8")
        with pytest.raises(ValueError):
            read_takes(tmp_path / "takes.json")


@pytest.mark.slow
@pytest.mark.usefixtures("built_in_libraries")
def test_plan_takes_gives_the_same_bytes_whatever_the_jobs(tmp_path: Path) -> None:
    def plan(out: Path, jobs: str) -> str:
        done = subprocess.run([sys.executable, "-m", "runtime.cli", "plan", str(SHORT), "-o", str(out), "--takes", "3",
                               "--jobs", jobs], cwd=ROOT, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        return done.stdout

    said = plan(tmp_path / "a", "1")
    plan(tmp_path / "b", "2")
    files = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert "takes.json" in files
    for name in files:
        if name != "timings.json":
            assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name
    rows = read_takes(tmp_path / "a" / "takes.json")
    assert [r.seed for r in rows] == [T.take_seed(2, k) for k in (1, 2, 3)]
    kept = [r for r in rows if r.kept]
    assert len(kept) == 1
    assert json.loads((tmp_path / "a" / "timeline.json").read_text(encoding="utf-8"))["seed"] == kept[0].seed
    assert json.loads((tmp_path / "a" / "story.json").read_text(encoding="utf-8"))["seed"] == kept[0].seed
    assert "takes: 3 planned (take 1 with the story's seed)" in said
    for r in rows:
        assert f"take {r.take:<3} seed {r.seed:<10} directions kept {r.directions_kept} of {r.directions}" in said
    # a plan without --takes into the same folder: no takes.json of an earlier run is left to mislead
    done = subprocess.run([sys.executable, "-m", "runtime.cli", "plan", str(SHORT), "-o", str(tmp_path / "a"),
                           "--jobs", "1"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert not (tmp_path / "a" / "takes.json").exists()
