"""`stagefight check` and `stagefight compile`: output, exit status, and never a traceback."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from compiler.driver import compile_file
from runtime.cli import main
from runtime.commands.catalog import Catalog

from .catalogs import builtin_catalog

ROOT = Path(__file__).resolve().parent.parent
KNOCKOUT = ROOT / "stories" / "knockout.story"
ALLEY = ROOT / "stories" / "alley.story"

pytestmark = pytest.mark.usefixtures("built_in_libraries")
"""The built-in libraries compiled in the cache these commands use, so that their output is the
story's alone (on a cold cache, or after the generator changes, the first check builds them and
says so on stderr)."""


def run(*args: str) -> subprocess.CompletedProcess[str]:
    """The real command line, in a fresh interpreter (so tracebacks would show)."""
    return subprocess.run([sys.executable, "-m", "runtime.cli", *args], cwd=ROOT, capture_output=True, text=True)


def test_check_the_stories() -> None:
    out = run("check", "stories/alley.story", "stories/knockout.story")
    assert out.returncode == 0, out.stderr
    assert out.stdout == ("stories/alley.story: ok (3 characters, 0 props, 2 scenes, 30 s)\n"
                          "stories/knockout.story: ok (2 characters, 1 prop, 1 scene, 40 s)\n")
    assert out.stderr == ""


def test_a_misspelt_story(tmp_path: Path) -> None:
    story = tmp_path / "knockout.story"
    story.write_text(KNOCKOUT.read_text().replace("HERO and BRUTE fight.", "HERO and BRUTE figth."))
    out = run("check", str(story))
    assert out.returncode == 2
    assert out.stdout == ""
    assert out.stderr == (
        f'{story}:19:16: error: unknown verb "figth"\n'
        "    HERO and BRUTE figth.\n"
        "                   ^~~~~\n"
        'did you mean "fight"?\n')


def test_check_reports_every_file_and_warnings(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    late = tmp_path / "late.story"
    late.write_text(KNOCKOUT.read_text().replace("before 0:30", "before 0:50"))
    assert main(["check", str(late), str(tmp_path / "missing.story"), str(ALLEY)]) == 2
    out, err = capsys.readouterr()
    assert out == f"{late}: ok (2 characters, 1 prop, 1 scene, 40 s, 1 warning)\n{ALLEY}: ok (3 characters, 0 props, 2 scenes, 30 s)\n"
    assert err.splitlines() == [
        f"{late}:21:28: warning: 0:50 is after the end of the story (Length 0:40)",
        "    BRUTE must not fall before 0:50.",
        "                               ^~~~",
        f"{tmp_path / 'missing.story'}: error: no such file",
    ]
    assert main(["check", "--strict", "--quiet", str(late)]) == 2
    assert main(["check", "-q", str(ALLEY)]) == 0
    assert capsys.readouterr().out == ""


def test_compile_to_stdout_and_to_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compile", str(KNOCKOUT)]) == 0
    out, err = capsys.readouterr()
    assert out == compile_file(KNOCKOUT, catalog=builtin_catalog()).story.to_json() and err == ""
    target = tmp_path / "deep" / "knockout.json"
    assert main(["compile", str(KNOCKOUT), "-o", str(target)]) == 0
    assert target.read_text() == out
    assert capsys.readouterr().err == f"{KNOCKOUT}: compiled to {target}\n"


def test_compile_shows_the_done_when_directions() -> None:
    out = run("compile", "stories/knockout.story")
    assert out.returncode == 0
    data = json.loads(out.stdout)
    hero = next(c for c in data["characters"] if c["name"] == "HERO")
    brute = next(c for c in data["characters"] if c["name"] == "BRUTE")
    assert [c["position"] for c in hero["path"]] == [[2.0, 0.0], [5.0, 3.0], [8.0, 9.0], [9.0, 14.0]]
    assert (brute["requirements"][0]["kind"], brute["requirements"][0]["end"]) == ("must_not", 30.0)
    assert [p["start"] for p in hero["phases"]] == [0.0, 20.0]


def test_compile_errors_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.story"
    bad.write_text("CAST:\n    HERO: boxer, at (0, 0.\n")
    assert main(["compile", str(bad), "-o", str(tmp_path / "out.json")]) == 2
    assert not (tmp_path / "out.json").exists()
    assert capsys.readouterr().err.startswith(f'{bad}:2:26: error: expected ")" to close the point, found "."')


def test_unwritable_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["compile", str(KNOCKOUT), "-o", str(blocker / "out.json")]) == 2
    assert "cannot write the compiled story" in capsys.readouterr().err


@pytest.mark.parametrize("content", [
    b"", b"\x89PNG\r\n\x1a\n\x00\x00garbage", b"\xff\xfe\x00T\x00i", "((((((\n\t \tHERO".encode(),
    b"\xef\xbb\xbfTitle: BOM\r\nCAST:\r\n\tHERO: boxer, at (0, 0).\r\n", ("x" * 100_000 + "\n").encode() * 3,
])
def test_never_a_traceback(tmp_path: Path, content: bytes, capsys: pytest.CaptureFixture[str]) -> None:
    story = tmp_path / "junk.story"
    story.write_bytes(content)
    assert main(["check", str(story)]) in (0, 2)  # any other exception fails the test
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err) < 20_000


def test_help_and_version() -> None:
    for args in (["--help"], ["check", "--help"], ["compile", "--help"]):
        out = run(*args)
        assert out.returncode == 0 and "usage: stagefight" in out.stdout
    out = run("--version")
    assert out.returncode == 0 and out.stdout.startswith("stagefight ")


def test_long_lists_of_problems_are_cut(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    story = tmp_path / "late.story"
    story.write_text(KNOCKOUT.read_text() + "".join(f"At {50 + i}s, HERO ducks.\n" for i in range(60)))
    assert main(["check", str(story)]) == 0
    err = capsys.readouterr().err
    assert err.count(": warning: ") == 50
    assert err.endswith(f"{story}: and 10 more problems\n")


def test_too_many_compile_errors_stop(capsys: pytest.CaptureFixture[str]) -> None:
    from compiler.driver import compile_source
    from dsl.errors import StoryErrors

    text = KNOCKOUT.read_text() + "".join("HERO fights HERO.\n" for i in range(80))
    with pytest.raises(StoryErrors) as e:
        compile_source(text, "many.story", catalog=builtin_catalog())
    # 80 errors: 49 shown and a last one that counts the other 31 and says where they are
    errs = e.value.errors
    last = errs[-1].message
    assert len(errs) == 50 and last.startswith("... and 31 more errors, lines ") and last.endswith("(not shown)")


def test_the_compiler_tests_catalog_answers_as_the_command_lines(tmp_path: Path) -> None:
    """``tests.catalogs`` stands in for the store's catalog: on an empty cache (default speeds) both
    give the same libraries, role words, tags and categories."""
    real, fake = Catalog(cache_dir=tmp_path, build=False), builtin_catalog()
    assert (real.names(), real.role_words()) == (fake.names(), fake.role_words())
    assert [real.info(name) for name in real.names()] == [fake.info(name) for name in fake.names()]
