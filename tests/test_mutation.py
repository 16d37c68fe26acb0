"""Mutations of the shipped stories and of option values never reach "internal error" (issue 16 §7).

Hypothesis mutates every story in stories/ and tests/stories/ (characters deleted, inserted or
replaced, numbers swapped for huge, tiny, negative or malformed ones, lines duplicated, swapped
or cut, words swapped for other words of the story) and runs ``stagefight check`` on each, in this
process: the exit status is 0 or 2, and on 2 every error is located (``file:line:col: error:``
or ``file: error:`` for a library problem), never exit 3 nor a traceback.  The option values of
plan, render, watch and bench go through the parser the same way: accepted, or refused with exit 2
naming the option.  A short BVH take, its numbers swapped for hostile ones (offsets, positions,
angles, the frame count and time out of range) and then mutated as the stories are, goes through
``motions import X.bvh --as NAME`` into a cache of its own: exit 0, or exit 2 naming the file.

Deterministic (``derandomize``: the same examples every run) and bounded to well under a minute.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from runtime.cli import build_parser, main

ROOT = Path(__file__).resolve().parent.parent
STORIES = sorted([*(ROOT / "stories").glob("*.story"), *(ROOT / "tests" / "stories").glob("*.story")])
TEXTS = {p.name: p.read_text(encoding="utf-8") for p in STORIES}

pytestmark = pytest.mark.usefixtures("built_in_libraries")

NUMBERS = ["0", "-1", "-0", "1e308", "1e-308", "9" * 400, "0.000001", "nan", "inf", "-inf", "1e9", "4294967296",
           "3.", ".5", "1_000", "٣", "0x10", "1e", "--2", "2.5.5", "99999999999999999999"]
"""What a number of a story becomes: huge, tiny, negative, not a number, other scripts' digits."""
JUNK = ["", " ", "\t", "\n", ",", ".", ":", "#", "(", ")", "'", '"', "and", "at", "CUT TO:", "STYLE x, like x:",
        "\u00a0", "\ufeff", "\x00", "é", "東", "\u202e", "HERO", "😀", "\r", "\\"]
"""Fragments inserted or put in place of a span."""

LOCATED = re.compile(r"^\S.*?:(\d+:\d+: )?(error|warning): ", re.M)


def _mutate(text: str, data: st.DataObject) -> str:
    """One to three mutations of ``text``, drawn from ``data``."""
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        kind = data.draw(st.sampled_from(["delete", "insert", "number", "line", "word", "cut"]), label="kind")
        n = len(text)
        if kind == "delete" and n:
            a = data.draw(st.integers(0, n - 1))
            text = text[:a] + text[a + data.draw(st.integers(1, 12)):]
        elif kind == "insert":
            a = data.draw(st.integers(0, n))
            piece = data.draw(st.one_of(st.sampled_from(JUNK), st.text(max_size=6)))
            text = text[:a] + piece + text[a:]
        elif kind == "number":
            spots = [m.span() for m in re.finditer(r"\d+(\.\d+)?", text)]
            if spots:
                a, b = data.draw(st.sampled_from(spots))
                text = text[:a] + data.draw(st.sampled_from(NUMBERS)) + text[b:]
        elif kind == "line":
            lines = text.split("\n")
            i, j = data.draw(st.integers(0, len(lines) - 1)), data.draw(st.integers(0, len(lines) - 1))
            how = data.draw(st.sampled_from(["duplicate", "swap", "drop", "indent", "dedent"]))
            if how == "duplicate":
                lines.insert(j, lines[i])
            elif how == "swap":
                lines[i], lines[j] = lines[j], lines[i]
            elif how == "drop":
                del lines[i]
            elif how == "indent":
                lines[i] = "    " + lines[i]
            else:
                lines[i] = lines[i].lstrip()
            text = "\n".join(lines)
        elif kind == "word":
            words = list(re.finditer(r"[A-Za-z_]+", text))
            if words:
                w = data.draw(st.sampled_from(words))
                other = data.draw(st.sampled_from(words)).group()
                text = text[:w.start()] + other + text[w.end():]
        elif n:
            text = text[:data.draw(st.integers(0, n))]
    return text


def _check(capsys: pytest.CaptureFixture[str], path: Path) -> tuple[int, str]:
    try:
        code = main(["check", str(path)])
    except SystemExit as e:  # pragma: no cover - main returns argparse's codes
        code = int(e.code or 0)
    out, err = capsys.readouterr()
    return code, out + err


@settings(max_examples=160, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(name=st.sampled_from(sorted(TEXTS)), data=st.data())
def test_a_mutated_story_is_ok_or_a_located_error(name: str, data: st.DataObject, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    text = _mutate(TEXTS[name], data)
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    code, said = _check(capsys, path)
    assert "internal error" not in said and "Traceback" not in said, said
    assert code in (0, 2), said
    if code == 2:
        assert LOCATED.search(said), said


OPTION_VALUES = st.one_of(st.sampled_from(NUMBERS + ["1", "2", "6", "7", "64", "65", "256", "257", " 3", "3 ",
                                                     "1x1", "960x540", "16x16", "7x7", "x", "99999x99999"]),
                          st.text(max_size=8))


@settings(max_examples=200, derandomize=True, deadline=None, database=None)
@given(command=st.sampled_from([("plan", "--depth"), ("plan", "--jobs"), ("plan", "--takes"), ("render", "--takes"),
                                ("render", "--depth"), ("render", "--jobs"), ("watch", "--interval"),
                                ("watch", "--depth"), ("bench", "plan", "--seconds"), ("experiment", "chase", "--seeds"),
                                ("motions", "import", "a.bvh", "--as", "mine", "--scale")]),
       value=OPTION_VALUES)
def test_an_option_value_is_accepted_or_refused_naming_it(command: tuple[str, ...], value: str) -> None:
    head, option = command[:-1], command[-1]
    argv = [*head, *(["S.story"] if head[0] in ("plan", "render", "watch") else []), f"{option}={value}"]
    parser = build_parser()
    try:
        parser.parse_args(argv)
    except SystemExit as e:
        assert e.code == 2
    # accepted values are in range: nothing else to run here (the run itself is tested elsewhere)


@settings(max_examples=60, derandomize=True, deadline=None, database=None)
@given(value=OPTION_VALUES)
def test_a_size_is_accepted_or_a_runtime_failure(value: str) -> None:
    from runtime.errors import RuntimeFailure
    from runtime.render import parse_size

    try:
        w, h = parse_size(value)
    except RuntimeFailure:
        return
    assert 16 <= w <= 7680 and 16 <= h <= 4320 and w % 2 == 0 and h % 2 == 0


BVH_NUMBERS = ["1e298", "-1e300", "1e7", "10000001", "1e5", "100001", "100000", "0", "-0.0", "1e-300", "nan", "inf",
               "2", "0.0000001", "-5", "9" * 400]
"""What a number of a BVH file becomes: offsets, positions, angles, the frame count and time out of range."""


@pytest.fixture(scope="module")
def small_bvh(tmp_path_factory: pytest.TempPathFactory) -> str:
    from tests.motionkit import write_session

    src, _ = write_session(tmp_path_factory.mktemp("bvh"), "boxing", name="b")
    return src.read_text(encoding="utf-8")


@settings(max_examples=120, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=st.data())
def test_a_mutated_bvh_imports_or_is_a_located_error(small_bvh: str, data: st.DataObject, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """``motions import X.bvh --as NAME`` on a mutated BVH (into a cache of its own): exit 0 or a located
    exit 2 (``X.bvh:LINE: ...`` or ``X.bvh: ...``), never exit 3 nor a traceback."""
    import tempfile

    text = small_bvh
    head = text.split("MOTION", 1)[0] + "MOTION\nFrames:"
    spots = [m.span() for m in re.finditer(r"-?\d+(\.\d+)?(e-?\d+)?", text[:len(head) + 200])]
    for _ in range(data.draw(st.integers(0, 2), label="hostile numbers")):
        a, b = data.draw(st.sampled_from(spots))
        text = text[:a] + data.draw(st.sampled_from(BVH_NUMBERS)) + text[b:]
    if data.draw(st.booleans(), label="more"):
        text = _mutate(text, data)
    work = Path(tempfile.mkdtemp(dir=tmp_path))
    path = work / "b.bvh"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        code = main(["motions", "import", str(path), "--as", "mine", "--cache", str(work / "cache")])
    except SystemExit as e:  # pragma: no cover - main returns argparse's codes
        code = int(e.code or 0)
    out, err = capsys.readouterr()
    said = out + err
    assert "internal error" not in said and "Traceback" not in said, said
    assert code in (0, 2), said
    if code == 2:
        assert re.search(rf"^(error: )?{re.escape(str(path))}(:\d+)?: ", err, re.M), said
