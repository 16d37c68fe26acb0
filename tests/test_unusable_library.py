"""A library with nothing a character can choose: import warns, `motions info` says so, `check` and `plan`
refuse a story that uses it with a located error (exit 2), never an internal error (issue 12)."""

from __future__ import annotations

import io
from collections.abc import Iterator
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from runtime import cli
from runtime.commands.catalog import unusable
from runtime.motion import bvh
from tests.motionkit import write_session

STORY = """Title: Falls Only
Seed: 1
Length: 2s

CAST:
    RED: falls, infighter, at (0, 0), facing BLUE, red.
    BLUE: boxer, outboxer, at (1, 0), blue.

INT. GYM - DAY

RED and BLUE fight.
"""


@pytest.fixture(scope="module")
def falls(tmp_path_factory: pytest.TempPathFactory, built_in_libraries: None) -> Iterator[Path]:
    """A cache holding ``falls``: one session annotated as nothing but falls, made once for the module.  The
    story's other fighter uses the built-in boxing library, linked from the project's cache (an empty cache
    compiled it again, a few seconds, for each test), as tests/test_hostile.py's ``cache`` does."""
    from runtime.motion.cachedir import cache_root

    tmp = tmp_path_factory.mktemp("falls")
    real, root = cache_root(), tmp / "cache"
    (root / "libraries").mkdir(parents=True)
    (root / "sessions").symlink_to(real / "sessions")
    for f in (real / "libraries").iterdir():
        if f.stem in ("boxing", "sword", "running"):
            (root / "libraries" / f.name).symlink_to(f)
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("STAGEFIGHT_CACHE", str(root))
        src, _ = write_session(tmp / "src", "boxing", name="falls")
        frames = bvh.load(src).frame_count
        ann = tmp / "falls.txt"
        half = frames // 2
        ann.write_text("# stagefight annotations v1\n# session falls.bvh, 60 fps\n"
                       f"0 {half} fall reaction\n{half} {frames} fall reaction\n")
        out, err = io.StringIO(), io.StringIO()
        with redirect_stdout(out), redirect_stderr(err):
            code = cli.main(["motions", "import", str(src), "--as", "falls", "--annotations", str(ann)])
        assert code == 0, err.getvalue()
        assert "nothing a character can choose" in out.getvalue() and "no attack" in out.getvalue()
        yield tmp


def test_info_says_what_is_missing(falls: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["motions", "info", "falls"]) == 0
    out = capsys.readouterr().out
    assert "missing:" in out and "no attack" in out and "no locomotion" in out


@pytest.mark.parametrize("command", ["check", "plan", "render"])
def test_a_story_using_it_is_a_located_error(falls: Path, command: str, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    story = tmp_path / "falls.story"
    story.write_text(STORY)
    args = [command, str(story)] + (["-o", str(tmp_path / "out"), "--jobs", "1"] if command != "check" else [])
    code = cli.main(args)
    err = capsys.readouterr().err
    assert code == 2, err
    assert "falls.story:6:" in err and 'the motion library "falls" cannot fight' in err
    assert "internal error" not in err


def test_unusable_rule() -> None:
    assert unusable({"categories": {"fall": "reaction", "hit_head": "reaction"}, "actions": 3}).startswith(
        "all of its 3 actions are reactions")
    assert unusable({"categories": {"fall": "reaction", "get_up": "reaction"}, "actions": 2}) is None
    assert unusable({"categories": {}, "actions": 0}) == "it has no actions"
