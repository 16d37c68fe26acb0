"""Hostile use of the command line (issue 16): every misuse is a located error (exit 2) before any
work, and no input is ever lost or left broken.

One case per kind: each asserts the exact exit code, the error's words, and that the files that
were there before are still there, unchanged.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from runtime.cli import main

ROOT = Path(__file__).resolve().parent.parent
SHORT = ROOT / "tests" / "stories" / "short.story"

pytestmark = pytest.mark.usefixtures("built_in_libraries")


def cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of the command in this process; argparse's exits count too."""
    try:
        code = main(list(argv))
    except SystemExit as e:
        code = int(e.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def story(tmp_path: Path, name: str = "s.story", text: str | None = None) -> Path:
    p = tmp_path / name
    p.write_text(SHORT.read_text(encoding="utf-8") if text is None else text, encoding="utf-8")
    return p


def snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


# ---- 1. outputs: never overwrite an input; refuse a bad -o before any work ----------------------


def test_compile_onto_its_own_story_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path)
    before = snapshot(tmp_path)
    code, out, err = cli(capsys, "compile", str(s), "-o", str(s))
    assert code == 2
    assert f"{s}: is the input file; writing the compiled story there would overwrite it" in err
    assert snapshot(tmp_path) == before


def test_compile_onto_a_folder_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path)
    code, _, err = cli(capsys, "compile", str(s), "-o", str(tmp_path))
    assert code == 2
    assert f"{tmp_path}: is a folder; cannot write the compiled story there" in err


def test_render_a_story_named_story_json_into_its_own_folder_is_refused(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path, "story.json")
    before = snapshot(tmp_path)
    code, _, err = cli(capsys, "render", str(s), "-o", str(tmp_path), "-q")
    assert code == 2
    assert f"{s}: is an input of this run; writing the outputs into {tmp_path} would overwrite it" in err
    assert "planning" not in err
    assert snapshot(tmp_path) == before


def test_plan_a_story_named_story_json_into_its_own_folder_is_refused(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path, "story.json")
    before = snapshot(tmp_path)
    code, _, err = cli(capsys, "plan", str(s), "-o", str(tmp_path))
    assert code == 2
    assert "is an input of this run" in err
    assert snapshot(tmp_path) == before


def test_out_naming_an_existing_file_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path)
    target = tmp_path / "notes.txt"
    target.write_text("keep me\n", encoding="utf-8")
    before = snapshot(tmp_path)
    code, out, err = cli(capsys, "plan", str(s), "-o", str(target))
    assert code == 2
    assert f"{target}: is a file, not a folder; cannot write the outputs there" in err
    assert out == ""  # nothing planned, no summary
    assert snapshot(tmp_path) == before


def test_out_below_a_file_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path)
    target = tmp_path / "notes.txt"
    target.write_text("keep me\n", encoding="utf-8")
    code, _, err = cli(capsys, "render", str(s), "-o", str(target / "sub" / "dir"), "-q")
    assert code == 2
    assert f"{target} is a file, so no folder can be made below it" in err
    assert target.read_text(encoding="utf-8") == "keep me\n"


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root writes into read-only folders")
def test_out_read_only_folder_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path)
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        code, _, err = cli(capsys, "plan", str(s), "-o", str(ro))
    finally:
        ro.chmod(0o755)
    assert code == 2
    assert "is not writable; cannot write the outputs" in err


def test_out_read_only_folder_is_refused_even_as_root(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    """As root every folder is writable, so the check is exercised through os.access."""
    s = story(tmp_path)
    ro = tmp_path / "ro"
    ro.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **kw: False if Path(p) == ro else real(p, mode, **kw))
    code, _, err = cli(capsys, "plan", str(s), "-o", str(ro / "new"))
    assert code == 2
    assert f"{ro / 'new'}: {ro} is not writable; cannot write the outputs" in err
    assert list(ro.iterdir()) == []


def test_a_character_name_too_long_for_a_file_name_is_refused_before_planning(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    name = "R" * 240
    s = story(tmp_path, text=SHORT.read_text(encoding="utf-8").replace("RED", name))
    out_dir = tmp_path / "out"
    code, out, err = cli(capsys, "plan", str(s), "-o", str(out_dir))
    assert code == 2
    assert f"{out_dir / (name + '.bvh')}: the file name is too long for this file system" in err
    assert "shorten the name" in err
    assert out == ""
    assert not out_dir.exists()  # nothing half-written


def test_export_onto_a_file_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "clips"
    target.write_text("x", encoding="utf-8")
    code, _, err = cli(capsys, "motions", "export", "boxing", "--bvh", str(target), "--tag", "jab")
    assert code == 2
    assert f"{target}: is a file, not a folder; cannot write the BVH clips there" in err
    assert target.read_text(encoding="utf-8") == "x"


def test_rerender_in_place_is_allowed_to_rewrite_its_timeline(tmp_path: Path) -> None:
    """`render --from DIR/timeline.json` writes into DIR by default: its own timeline is not an input to protect."""
    from runtime.commands.outputs import check_output_dir, render_names

    (tmp_path / "timeline.json").write_text("{}", encoding="utf-8")
    names = [n for n in render_names(["A"], "x.story") if n not in ("timeline.json", "timeline.npz", "story.json")]
    assert check_output_dir(tmp_path, names, [tmp_path / "timeline.json"]) == tmp_path


# ---- 2. options in range, named in the error, before any work ----------------------------------


@pytest.mark.parametrize(("argv", "message"), [
    (["plan", "S", "--depth", "0"], "argument --depth: 0 is out of range (1 to 6, the range of a character's intelligence)"),
    (["plan", "S", "--depth", "-3"], "argument --depth: -3 is out of range (1 to 6"),
    (["plan", "S", "--depth", "99"], "argument --depth: 99 is out of range (1 to 6"),
    (["plan", "S", "--depth", "x"], "argument --depth: 'x' is not a whole number"),
    (["plan", "S", "--depth", "9" * 400], "argument --depth: 99999999999999999999... is out of range"),
    (["render", "S", "--depth", "0"], "argument --depth: 0 is out of range"),
    (["watch", "S", "--depth", "7"], "argument --depth: 7 is out of range"),
    (["plan", "S", "--jobs", "0"], "argument --jobs: 0 is out of range (1 to 256)"),
    (["plan", "S", "--jobs", "-1"], "argument --jobs: -1 is out of range (1 to 256)"),
    (["render", "S", "--jobs", "0"], "argument --jobs: 0 is out of range (1 to 256)"),
    (["experiment", "chase", "--jobs", "-1"], "argument --jobs: -1 is out of range"),
    (["experiment", "chase", "--seeds", "0"], "argument --seeds: 0 is out of range (1 to 1000000)"),
    (["motions", "import", "a.bvh", "--as", "mine", "--scale", "0"],
     "argument --scale: 0 is out of range (more than 0 to 1e+06 metres per file unit)"),
    (["motions", "import", "a.bvh", "--as", "mine", "--scale", "-1"], "argument --scale: -1 is out of range"),
    (["motions", "import", "a.bvh", "--as", "mine", "--scale", "nan"], "argument --scale: 'nan' is not a finite number"),
    (["watch", "S", "--interval", "-1"], "argument --interval: -1 is out of range (0.05 to 3600 seconds)"),
    (["watch", "S", "--interval", "nan"], "argument --interval: 'nan' is not a finite number"),
    (["bench", "plan", "--depths", "2", "0"], "argument --depths: 0 is out of range"),
    (["bench", "plan", "--seconds", "inf"], "argument --seconds: 'inf' is not a finite number"),
    (["bench", "plan", "--jobs", "0"], "argument --jobs: 0 is out of range"),
    (["bench", "render", "--frames", "0"], "argument --frames: 0 is out of range"),
    (["bench", "render", "--characters", "-2"], "argument --characters: -2 is out of range"),
    (["bench", "render", "--repeat", "0"], "argument --repeat: 0 is out of range"),
    (["bench", "bvh", "--joints", "0"], "argument --joints: 0 is out of range"),
])
def test_an_option_out_of_range_is_refused_naming_it(argv: list[str], message: str, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path)
    argv = [str(s) if a == "S" else a for a in argv]
    code, out, err = cli(capsys, *argv)
    assert code == 2
    assert message in err
    assert "internal error" not in err
    assert out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.story"]  # nothing written


def test_a_bad_size_is_an_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path)
    code, _, err = cli(capsys, "render", str(s), "--size", "0x0", "-o", str(tmp_path / "o"))
    assert code == 2
    assert "size 0x0 is out of range (16x16 to 7680x4320)" in err
    assert not (tmp_path / "o").exists()


# ---- 3. library names cannot shadow; a library gone from the cache is a clear error -----------


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, built_in_libraries: None) -> Path:
    """A cache of its own for imports, sharing the project's built-in libraries and sessions (as links)."""
    from runtime.motion.cachedir import cache_root

    real = cache_root()
    root = tmp_path / "cache"
    (root / "libraries").mkdir(parents=True)
    (root / "sessions").symlink_to(real / "sessions")
    for f in (real / "libraries").iterdir():
        if f.stem in ("boxing", "sword", "running"):
            (root / "libraries" / f.name).symlink_to(f)
    monkeypatch.setenv("STAGEFIGHT_CACHE", str(root))
    return root


@pytest.mark.parametrize(("name", "message"), [
    ("boxer", "'boxer' is the role word of the built-in library 'boxing': every story's 'boxer' would mean the import"),
    ("swordsman", "'swordsman' is the role word of the built-in library 'sword'"),
    ("runner", "'runner' is the role word of the built-in library 'running'"),
    ("boxing", "'boxing' is a built-in library; import under another name"),
    ("outboxer", "'outboxer' is a built-in name of the story language (a fighting style)"),
    ("infighter", "'infighter' is a built-in name of the story language (a fighting style)"),
    ("Boxer", "'Boxer' is not a library name"),
])
def test_an_import_cannot_shadow_a_built_in_name(name: str, message: str, tmp_path: Path, cache: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    from tests.motionkit import write_session

    src, _ = write_session(tmp_path / "src", "boxing", name="b")
    code, out, err = cli(capsys, "motions", "import", str(src), "--as", name)
    assert code == 2
    assert message in err
    assert not (cache / "imports").exists()
    # and the shipped story still compiles as it did
    code, out, err = cli(capsys, "check", str(ROOT / "stories" / "knockout.story"))
    assert code == 0, err


def test_an_imported_library_whose_files_were_removed_is_an_error(tmp_path: Path, cache: Path,
                                                                  capsys: pytest.CaptureFixture[str]) -> None:
    from tests.motionkit import write_session

    src, _ = write_session(tmp_path / "src", "boxing", name="b")
    code, _, err = cli(capsys, "motions", "import", str(src), "--as", "mybox")
    assert code == 0, err
    s = story(tmp_path, text=SHORT.read_text(encoding="utf-8").replace("boxer, infighter", "mybox, infighter"))
    assert cli(capsys, "check", str(s))[0] == 0
    (cache / "imports" / "mybox" / "b.bvh").unlink()
    for argv in (["check", str(s)], ["compile", str(s)], ["plan", str(s), "-o", str(tmp_path / "out")]):
        code, out, err = cli(capsys, *argv)
        assert code == 2, argv
        assert "library 'mybox': an input file is missing" in err and "import it again" in err
        assert "internal error" not in err
    assert not (tmp_path / "out").exists()


# ---- 4. a killed or interrupted run ends its workers --------------------------------------------


def _children(pid: int) -> list[int]:
    kids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            kids.append(int(stat.parent.name))
    return kids


def _running(pid: int) -> bool:
    """Alive and not a zombie (a dead worker whose new parent has not reaped it yet is gone)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


def _interruptible() -> None:
    """In the child, before exec: SIGINT back to its default, so that Python installs its Ctrl-C handler.
    A child inherits an ignored SIGINT (a suite started as a background job of a non-interactive shell,
    ``(make test &)``, ignores it), and Python then rightly leaves it ignored: the test is about what
    stagefight does with a Ctrl-C, not about how the suite was started."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGKILL])
def test_a_killed_plan_leaves_no_worker_running(sig: signal.Signals, tmp_path: Path) -> None:
    proc = subprocess.Popen([sys.executable, "-m", "runtime.cli", "plan", "tests/stories/crowd.story",
                             "-o", str(tmp_path / "out"), "--jobs", "2"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_interruptible)
    try:
        deadline = time.monotonic() + 120
        kids: list[int] = []
        while len(kids) < 2 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.2)
            kids = _children(proc.pid)
        assert len(kids) >= 2, "the plan never started its workers"
        time.sleep(2.0)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for pipe in (proc.stdout, proc.stderr):  # left open, a pipe fails a later test (ResourceWarning)
            if pipe is not None:
                pipe.close()
    expected = {signal.SIGTERM: 143, signal.SIGINT: 130, signal.SIGKILL: -signal.SIGKILL}[sig]
    assert proc.returncode == expected, err
    if sig == signal.SIGTERM:
        assert "stagefight: terminated" in err
    if sig != signal.SIGKILL:
        assert "internal error" not in err and "Traceback" not in err
    deadline = time.monotonic() + 5
    while any(_running(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert [k for k in kids if _running(k)] == []
    assert not (tmp_path / "out" / "timeline.json").exists()  # nothing under a final name


# ---- 5. any locale; watch --once tells its failure ---------------------------------------------

TITLE = "Rüdiger’s Kampf — 東京"


@pytest.mark.parametrize("env", [{"LC_ALL": "C"}, {"PYTHONIOENCODING": "ascii"},
                                 {"LC_ALL": "C", "LANG": "C", "PYTHONIOENCODING": "ascii", "PYTHONUTF8": "0"}])
def test_a_non_ascii_title_in_any_locale(env: dict[str, str], tmp_path: Path) -> None:
    s = story(tmp_path, text=SHORT.read_text(encoding="utf-8").replace("Short Exchange", TITLE))
    environ = {**os.environ, **env}

    def run(*argv: str) -> subprocess.CompletedProcess[bytes]:
        return subprocess.run([sys.executable, "-m", "runtime.cli", *argv], cwd=ROOT, env=environ,
                              capture_output=True, timeout=300)

    done = run("check", str(s))
    assert done.returncode == 0, done.stderr
    done = run("compile", str(s))
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.decode("utf-8"))["title"] == TITLE  # the JSON is UTF-8, not escaped
    out = tmp_path / "out"
    done = run("plan", str(s), "-o", str(out), "--jobs", "1")
    assert done.returncode == 0, done.stderr
    assert b"UnicodeEncodeError" not in done.stderr and b"internal error" not in done.stderr
    assert json.loads((out / "timeline.json").read_text(encoding="utf-8"))["title"] == TITLE
    assert json.loads((out / "story.json").read_text(encoding="utf-8"))["title"] == TITLE
    if env.get("PYTHONIOENCODING") == "ascii":
        assert "R\\xfcdiger".encode() in done.stdout  # the summary degrades with escapes


def test_watch_once_on_a_broken_story_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path, text="Title: Broken\nLength: soon\n")
    code, _, err = cli(capsys, "watch", str(s), "--once", "-o", str(tmp_path / "out"))
    assert code == 2
    assert f"{s}:2:" in err and "error:" in err
    assert not (tmp_path / "out").exists()
    assert s.read_text(encoding="utf-8") == "Title: Broken\nLength: soon\n"


def test_watch_on_a_folder_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = cli(capsys, "watch", str(tmp_path), "--once")
    assert code == 2
    assert f"{tmp_path}: is a folder, not a .story file" in err


def test_watch_once_on_a_missing_file_exits_2_at_once(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    started = time.monotonic()
    code, _, err = cli(capsys, "watch", str(tmp_path / "gone.story"), "--once")
    assert code == 2
    assert f"{tmp_path / 'gone.story'}: no such file" in err
    assert time.monotonic() - started < 5


# ---- 6. numbers out of range in a story: located errors, not hangs or exit 3 --------------------

BIG = "9" * 400


@pytest.mark.parametrize(("old", "new", "line", "column", "message"), [
    ("Length: 2s", "Length: 100000000000000000000 minutes", 4, 9,
     "the story's Length is 0.1 s to 60 minutes, not 6e+21 s"),
    ("Length: 2s", f"Length: {BIG}s", 4, 9, "the story's Length is 0.1 s to 60 minutes, not a number too large"),
    ("Length: 2s", "Length: 0.001s", 4, 9, "the story's Length is 0.1 s to 60 minutes, not 0.001 s"),
    ("Seed: 2", "Seed: 123456789012345678901234567890", 3, 7,
     "a seed is a whole number from 0 to 4294967295, not 123456789012... (30 characters)"),
    ("Seed: 2", f"Seed: {BIG}", 3, 7, "a seed is a whole number"),
    ("at (1, 0)", f"at ({BIG}, 0)", 9, 47, "the point (a number too large to read, 0) is too far: x and y are at most 10000 m either way"),
    ("at (1, 0)", "at (20000, 0)", 9, 47, "the point (20000, 0) is too far"),
    ("intelligence 1", f"intelligence {BIG}", 9, 41, "the number 999999999999... (400 characters) is out of range"),
    ("path (1, 1)", f"path (1, 1) at {BIG}:00", 14, 40, "the time a number too large to read is past the longest story"),
    ("path (1, 1)", "path (1, 1) at 100000:00", 14, 40, "the time 6e+06 s is past the longest story (60 minutes)"),
])
def test_a_number_out_of_range_is_a_located_error(old: str, new: str, line: int, column: int, message: str,
                                                  tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = SHORT.read_text(encoding="utf-8")
    assert old in text
    s = story(tmp_path, text=text.replace(old, new))
    for argv in (["check", str(s)], ["plan", str(s), "-o", str(tmp_path / "out")]):
        code, out, err = cli(capsys, *argv)
        assert code == 2, err
        assert f"{s}:{line}:{column}: error: {message}" in err
        assert "internal error" not in err
    assert not (tmp_path / "out").exists()


def test_a_crowd_of_5000_digits_is_a_located_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path, text=("Title: C\nSeed: 1\nLength: 10s\nMotions: boxing\n\nCROWD SPIRAL:\n"
                              f"    {'9' * 5000} pairs of boxers, infighter against outboxer, intelligence 3\n"
                              "    on a spiral around (0, 0) from 2 m to 12 m\n\nSCENE 1 - X\n\n"
                              "CAMERA orbits (0, 0) at 18 m.\n"))
    code, _, err = cli(capsys, "check", str(s))
    assert code == 2
    assert f"{s}:7:5: error: the number 999999999999... (5000 characters) is out of range (at most 1e+09)" in err


def test_the_largest_seed_compiles_exactly(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = story(tmp_path, text=SHORT.read_text(encoding="utf-8").replace("Seed: 2", "Seed: 4294967295"))
    code, out, err = cli(capsys, "compile", str(s))
    assert code == 0, err
    assert json.loads(out)["seed"] == 4294967295


# ---- 7. one run per folder: the second refuses, naming the first; no broken video ----------------


def test_a_second_run_into_a_held_folder_refuses_naming_the_first(tmp_path: Path,
                                                                  capsys: pytest.CaptureFixture[str]) -> None:
    from runtime.commands.outputs import LOCK_NAME, locked

    s = story(tmp_path)
    out = tmp_path / "out"
    with locked(out):
        (out / "keep.txt").write_text("mine", encoding="utf-8")
        for argv in (["plan", str(s), "-o", str(out), "--jobs", "1"], ["render", str(s), "-o", str(out), "-q"]):
            code, stdout, err = cli(capsys, *argv)
            assert code == 2, err
            assert f"{out}: process {os.getpid()} (stagefight" in err and "is writing into this folder now" in err
            assert "wait for it to finish, or choose another folder with -o" in err
            assert "planning" not in err and "internal error" not in err
            assert sorted(p.name for p in out.iterdir()) == [LOCK_NAME, "keep.txt"]  # nothing written
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]  # the lock is gone with its run


def test_a_lock_file_left_by_a_killed_run_is_taken_over(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from runtime.commands.outputs import LOCK_NAME

    s = story(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / LOCK_NAME).write_text("999999\nstagefight plan x.story\n", encoding="utf-8")  # no one holds it
    code, _, err = cli(capsys, "plan", str(s), "-o", str(out), "--jobs", "1")
    assert code == 0, err
    assert (out / "timeline.json").is_file() and not (out / LOCK_NAME).exists()


def test_a_refused_run_removes_the_folder_it_made(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The lock makes the folder; a run refused after that (here a library missing) leaves none behind."""
    s = story(tmp_path, text=SHORT.read_text(encoding="utf-8").replace("Motions: boxing", "Motions: nosuchlib"))
    code, _, err = cli(capsys, "plan", str(s), "-o", str(tmp_path / "out"))
    assert code == 2
    assert not (tmp_path / "out").exists()


def _video_ok(path: Path) -> bool:
    """ffmpeg decodes the whole file without a complaint ("Invalid mvhd time scale" was the issue's)."""
    import imageio_ffmpeg

    done = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-i", str(path), "-f", "null", "-"],
                          capture_output=True, text=True, timeout=120)
    return done.returncode == 0 and not done.stderr.strip()


@pytest.mark.slow
def test_two_renders_into_one_folder_at_once(tmp_path: Path) -> None:
    """Issue 16: one died on its .partial.mp4 and the other left an MP4 ffmpeg could not read, under exit 0."""
    s = story(tmp_path)
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "runtime.cli", "render", str(s), "-o", str(out), "-q", "--no-glb",
            "--size", "160x90"]
    procs = [subprocess.Popen(argv, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    results = [(p.wait(timeout=600), *p.communicate()) for p in procs]
    codes = sorted(code for code, _, _ in results)
    assert codes == [0, 2], results
    refused = next(err for code, _, err in results if code == 2)
    assert "is writing into this folder now" in refused and "internal error" not in refused
    assert _video_ok(out / "s.mp4")
    assert not list(out.glob(".*partial*")) and not (out / ".stagefight.lock").exists()


# ---- 8. input limits: located errors before any work, never a RecursionError or a hang -----------


def _check_story(tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str) -> tuple[Path, str]:
    s = story(tmp_path, text=text)
    started = time.monotonic()
    code, _, err = cli(capsys, "check", str(s))
    assert code == 2, err
    assert "internal error" not in err and "RecursionError" not in err
    assert time.monotonic() - started < 30
    return s, err


def test_a_story_file_too_large_is_an_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = SHORT.read_text(encoding="utf-8") + ("# padding\n" * 120_000)
    s, err = _check_story(tmp_path, capsys, text)
    line = text[:1_000_000].count("\n") + 1
    assert f"{s}:{line}:" in err
    assert f"error: the story is {len(text):,} characters long; a story file is at most 1,000,000 characters" in err


def test_a_line_too_long_is_an_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A beat naming one character 20 000 times took 192 s (every pair of names compared)."""
    beat = "RED" + " and RED" * 20_000 + " fight."
    s, err = _check_story(tmp_path, capsys, SHORT.read_text(encoding="utf-8").replace("RED and BLUE fight.", beat))
    assert f"{s}:13:1: error: this line is {len(beat):,} characters long".replace(",", "") in err.replace(",", "")
    assert "a line (with its continuations) is at most 10,000" in err


def test_too_many_beats_is_an_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = SHORT.read_text(encoding="utf-8") + "RED and BLUE fight.\n" * 3_700
    s, err = _check_story(tmp_path, capsys, text)
    first_beyond = 13 + 3_600  # the story's 3 beats, then the added ones from line 16
    assert f"{s}:{first_beyond - 0}:1: error: the story has 3,703 beats; a story has at most 3,600" in err


def test_a_like_chain_too_deep_is_an_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """3001 STYLE blocks chained by `like` gave RecursionError (exit 3)."""
    styles = "".join(f"STYLE s{i}, like s{i + 1}:\n    keeps 1 m from the opponent, weight 2\n\n" for i in range(3000)) \
        + "STYLE s3000:\n    keeps 1 m from the opponent, weight 2\n\n"
    text = SHORT.read_text(encoding="utf-8").replace("CAST:", styles + "CAST:")
    s, err = _check_story(tmp_path, capsys, text)
    assert f"{s}:7:16: error: the style \"s0\" is like a chain of 3,001 styles; a chain of styles each like " \
           "the next is at most 100 long" in err


def test_a_like_chain_of_100_compiles(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    styles = "".join(f"STYLE s{i}, like s{i + 1}:\n    keeps 1 m from the opponent, weight 2\n\n" for i in range(99)) \
        + "STYLE s99:\n    keeps 1 m from the opponent, weight 2\n\n"
    s = story(tmp_path, text=SHORT.read_text(encoding="utf-8").replace("CAST:", styles + "CAST:"))
    code, _, err = cli(capsys, "check", str(s))
    assert code == 0, err


def test_hundreds_of_broken_lines_are_counted_truthfully(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """300 broken lines: 50 were reported, then "and 1 more problem"."""
    text = SHORT.read_text(encoding="utf-8") + "@ broken\n" * 300
    s, err = _check_story(tmp_path, capsys, text)
    assert err.count(": error: ") == 50
    assert f"{s}:65:1: error: ... and 251 more errors, lines 65 to 315 (not shown)" in err
    assert "more problem" not in err


def test_a_file_of_junk_is_refused_quickly_and_says_what_it_did_not_read(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s, err = _check_story(tmp_path, capsys, "x ~ ?\n" * 150_000)
    assert "... and 951 more errors, lines 50 to 1000 (not shown); lines 1001 to 150001 were not read" in err


# ---- 9. render --from: the same bytes, and a pair that does not belong is refused ---------------


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """short.story planned once (seed 2) and once with seed 3, side by side."""
    base = tmp_path_factory.mktemp("planned")
    for seed in (2, 3):
        s = base / f"seed{seed}.story"
        s.write_text(SHORT.read_text(encoding="utf-8").replace("Seed: 2", f"Seed: {seed}"), encoding="utf-8")
        assert main(["plan", str(s), "-o", str(base / f"seed{seed}"), "--jobs", "1"]) == 0
    return base


def _copy_plan(planned: Path, tmp_path: Path, seed: int = 2) -> Path:
    import shutil

    d = tmp_path / "plan"
    shutil.copytree(planned / f"seed{seed}", d)
    return d


@pytest.mark.parametrize("damage", ["truncated npz", "garbage npz", "other plan's npz", "npz missing",
                                    "truncated json", "json of another format", "other plan's story.json",
                                    "takes.json of another timeline", "broken takes.json"])
def test_render_from_refuses_a_timeline_that_does_not_belong(damage: str, planned: Path, tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    d = _copy_plan(planned, tmp_path)
    npz, js = d / "timeline.npz", d / "timeline.json"
    expected = {
        "truncated npz": f"{npz} does not belong to timeline.json",
        "garbage npz": f"{npz} does not belong to timeline.json",
        "other plan's npz": f"{npz} does not belong to timeline.json",
        "npz missing": f"{js}: its arrays (timeline.npz) are missing beside it",
        "truncated json": f"{js}: cannot read the timeline",
        "json of another format": f"{js}: cannot read the timeline: {js}: not a stagefight timeline",
        "other plan's story.json": f"{d / 'story.json'}: does not belong to timeline.json (its seed and source differ from the timeline's)",
        "takes.json of another timeline": f"{d / 'takes.json'}: does not belong to timeline.json",
        "broken takes.json": f"{d / 'takes.json'}: cannot read the takes",
    }[damage]
    if damage == "truncated npz":
        npz.write_bytes(npz.read_bytes()[:200])
    elif damage == "garbage npz":
        npz.write_bytes(b"PK\x03\x04" + b"\x00" * 100)
    elif damage == "other plan's npz":
        npz.write_bytes((planned / "seed3" / "timeline.npz").read_bytes())
    elif damage == "npz missing":
        npz.unlink()
    elif damage == "truncated json":
        js.write_text(js.read_text(encoding="utf-8")[:500], encoding="utf-8")
    elif damage == "json of another format":
        js.write_text('{"format": "x"}', encoding="utf-8")
    elif damage == "other plan's story.json":
        (d / "story.json").write_bytes((planned / "seed3" / "story.json").read_bytes())
    elif damage == "takes.json of another timeline":
        from runtime.render.report import TakeRow, takes_json

        (d / "takes.json").write_text(takes_json([TakeRow(1, 7, 1, 2, 3, kept=True)]), encoding="utf-8")
    else:
        (d / "takes.json").write_text("{", encoding="utf-8")
    before = snapshot(d)
    code, _, err = cli(capsys, "render", "--from", str(js), "-o", str(tmp_path / "out"), "-q")
    assert code == 2, err
    assert expected in err, err
    assert "internal error" not in err and "Traceback" not in err
    assert snapshot(d) == before and not (tmp_path / "out").exists()


def test_render_from_refuses_arrays_that_do_not_fit(planned: Path, tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """Arrays of the right digest but the wrong frames (a timeline.json edited by hand, its digest with it)."""
    import hashlib

    import numpy as np

    from runtime.files import npz_bytes

    d = _copy_plan(planned, tmp_path)
    with np.load(d / "timeline.npz") as z:
        arrays = {k: z[k][:10] for k in z.files}
    data = npz_bytes(arrays)
    (d / "timeline.npz").write_bytes(data)
    doc = json.loads((d / "timeline.json").read_text(encoding="utf-8"))
    doc["arrays_sha256"] = hashlib.sha256(data).hexdigest()
    (d / "timeline.json").write_text(json.dumps(doc), encoding="utf-8")
    code, _, err = cli(capsys, "render", "--from", str(d / "timeline.json"), "-o", str(tmp_path / "out"), "-q")
    assert code == 2, err
    assert "has 10 frames, the timeline 60: the arrays do not belong to timeline.json" in err


@pytest.mark.slow
def test_identical_renders_and_render_from_give_the_same_bytes(tmp_path: Path) -> None:
    """Issue 16: the poster differed by a pixel level, report.html embedded timings, --from did not reproduce
    the render.  Two renders (one and two workers, so two processes and two hash seeds) and a --from of the
    first: every file the same but timings.json."""
    s = story(tmp_path)

    def run(*argv: str, seed: str) -> None:
        done = subprocess.run([sys.executable, "-m", "runtime.cli", *argv, "-q", "--size", "320x180"], cwd=ROOT,
                              env={**os.environ, "PYTHONHASHSEED": seed}, capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, done.stderr

    run("render", str(s), "-o", str(tmp_path / "a"), "--jobs", "1", seed="1")
    run("render", str(s), "-o", str(tmp_path / "b"), "--jobs", "2", seed="2")
    run("render", "--from", str(tmp_path / "a"), "-o", str(tmp_path / "c"), seed="3")  # --from DIR
    a = {k: v for k, v in snapshot(tmp_path / "a").items() if k != "timings.json"}
    for other in ("b", "c"):
        b = {k: v for k, v in snapshot(tmp_path / other).items() if k != "timings.json"}
        assert sorted(a) == sorted(b)
        assert [k for k in a if a[k] != b[k]] == [], other
    assert "planning_seconds" not in (tmp_path / "a" / "report.html").read_text(encoding="utf-8")


def _descendants(pid: int) -> list[int]:
    found, todo = [], [pid]
    while todo:
        kids = _children(todo.pop())
        found.extend(kids)
        todo.extend(kids)
    return found


def _cmdline(pid: int) -> str:
    """A process's command line, or "" when it has ended since it was listed (a race, not a failure)."""
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
    except OSError:
        return ""


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGKILL])
def test_a_killed_render_leaves_no_worker_running(sig: signal.Signals, tmp_path: Path) -> None:
    """The renderer's spawned workers (and ffmpeg) end with the run, as the planner's do."""
    s = story(tmp_path, text=SHORT.read_text(encoding="utf-8").replace("Length: 2s", "Length: 20s"))
    proc = subprocess.Popen([sys.executable, "-m", "runtime.cli", "render", str(s), "-o", str(tmp_path / "out"),
                             "--jobs", "2", "--depth", "1", "--size", "320x180", "-q"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_interruptible)
    try:
        deadline = time.monotonic() + 300
        workers: list[int] = []
        while time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.2)
            workers = [k for k in _children(proc.pid)
                       if "multiprocessing" in _cmdline(k) and "resource_tracker" not in _cmdline(k)]
            if len(workers) >= 2:
                break
        assert len(workers) >= 2, "the render never started its workers"
        time.sleep(3.0)  # drawing frames
        everyone = _descendants(proc.pid)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for pipe in (proc.stdout, proc.stderr):  # left open, a pipe fails a later test (ResourceWarning)
            if pipe is not None:
                pipe.close()
    expected = {signal.SIGTERM: 143, signal.SIGINT: 130, signal.SIGKILL: -signal.SIGKILL}[sig]
    assert proc.returncode == expected, err
    if sig != signal.SIGKILL:
        assert "internal error" not in err and "Traceback" not in err and "KeyboardInterrupt" not in err, err
    deadline = time.monotonic() + 5
    while any(_running(k) for k in everyone) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert [k for k in everyone if _running(k)] == []
    assert not (tmp_path / "out" / "s.mp4").exists()  # nothing under a final name


def test_a_folder_where_the_lock_goes_is_refused_before_any_work(tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    from runtime.commands.outputs import LOCK_NAME

    s = story(tmp_path)
    (tmp_path / "out" / LOCK_NAME).mkdir(parents=True)
    code, _, err = cli(capsys, "plan", str(s), "-o", str(tmp_path / "out"))
    assert code == 2
    assert f"{tmp_path / 'out' / LOCK_NAME}: is a folder; the run writes a file of that name" in err


# ---- 10. motion files and motion commands: located errors before any work -------------------------


@pytest.mark.parametrize("words, tag, suggestion", [
    ("jabb attack", "unknown action 'jabb' (known in the built-in vocabularies:", 'did you mean "jab"?'),
    ("jab attack lefft", "unknown tag 'lefft' (modifiers: left, right", 'did you mean "left"?'),
])
def test_an_unknown_annotation_tag_is_a_located_error(words: str, tag: str, suggestion: str, tmp_path: Path,
                                                      cache: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Without --vocabulary an import's annotation tags are checked against every built-in vocabulary:
    a misspelt tag used to become an action of its own, and then a suggestion in unrelated stories."""
    from tests.motionkit import write_session

    src, ann = write_session(tmp_path / "src", "boxing", name="b")
    lines = ann.read_text(encoding="utf-8").splitlines()
    number = next(k for k, s in enumerate(lines, start=1) if " jab " in f" {s} " and not s.startswith("#"))
    fields = lines[number - 1].split()
    lines[number - 1] = " ".join(fields[:2] + words.split() + fields[4:])
    ann.write_text("\n".join(lines) + "\n", encoding="utf-8")
    code, out, err = cli(capsys, "motions", "import", str(src), "--as", "mybox", "--annotations", str(ann))
    assert code == 2, err
    assert f"{ann}:{number}: {tag}" in err
    assert suggestion in err
    assert "internal error" not in err
    assert not (cache / "imports").exists()


@pytest.mark.parametrize("command", ["annotate", "export"])
def test_motion_outputs_below_a_file_are_refused_before_any_work(command: str, tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "f"
    blocker.write_text("x", encoding="utf-8")
    target = blocker / "sub" / "draft.txt"
    argv = ["-o", str(target)] if command == "annotate" else ["--bvh", str(blocker / "clips"), "--tag", "jab"]
    code, out, err = cli(capsys, "motions", command, "boxing", *argv)
    assert code == 2, err
    assert f"{blocker} is a file, so no folder can be made below it" in err
    assert "internal error" not in err and out == ""
    assert blocker.read_text(encoding="utf-8") == "x"


def test_annotate_onto_a_folder_or_an_existing_file(tmp_path: Path, cache: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """`motions annotate -o` onto an existing folder writes its file in the folder (it failed before);
    onto an existing file it rewrites it."""
    from tests.motionkit import write_session

    src, _ = write_session(tmp_path / "src", "boxing", name="spar")
    assert cli(capsys, "motions", "import", str(src), "--as", "spar")[0] == 0
    folder = tmp_path / "drafts"
    folder.mkdir()
    code, out, err = cli(capsys, "motions", "annotate", "spar", "-o", str(folder))
    assert code == 0, err
    assert (folder / "spar.annotations.txt").read_text(encoding="utf-8").startswith("# stagefight annotations v1")
    draft = tmp_path / "draft.txt"
    draft.write_text("mine", encoding="utf-8")
    code, out, err = cli(capsys, "motions", "annotate", "spar", "-o", str(draft))
    assert code == 0, err  # an existing file is rewritten, as compile -o does
    assert draft.read_text(encoding="utf-8").startswith("# stagefight annotations v1")


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root writes into read-only folders")
@pytest.mark.parametrize("command", ["annotate", "export"])
def test_motion_outputs_into_a_read_only_folder_are_refused(command: str, tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        argv = ["-o", str(ro / "draft.txt")] if command == "annotate" else ["--bvh", str(ro), "--tag", "jab"]
        code, out, err = cli(capsys, "motions", command, "boxing", *argv)
    finally:
        ro.chmod(0o755)
    assert code == 2, err
    assert "is not writable" in err and "internal error" not in err
    assert list(ro.iterdir()) == []


def test_a_frame_count_of_hundreds_of_digits_is_a_located_error(tmp_path: Path, cache: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """Found by the BVH mutation test: ``Frames: 999...`` (400 digits) was an OverflowError (exit 3)."""
    import re

    from tests.motionkit import write_session

    src, _ = write_session(tmp_path / "src", "boxing", name="b")
    text = src.read_text(encoding="utf-8")
    src.write_text(re.sub(r"Frames: \d+", "Frames: " + "9" * 400, text, count=1), encoding="utf-8")
    line = next(k for k, s in enumerate(text.splitlines(), start=1) if s.startswith("Frame Time:"))
    code, out, err = cli(capsys, "motions", "import", str(src), "--as", "mybox")
    assert code == 2, err
    assert f"{src}:{line}: '999999999999999999999999999...' frames of" in err
    assert "far longer than an hour; a take may last at most 1 hour(s)" in err
    assert "internal error" not in err
    assert not (cache / "imports").exists()
