"""compile_file: files that cannot be read as stories give clear errors, never an OSError or a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler.driver import compile_file, read_story
from dsl.errors import StoryErrors, StoryFileError

from .catalogs import builtin_catalog

KNOCKOUT = Path(__file__).resolve().parent.parent / "stories" / "knockout.story"
BUILTIN = builtin_catalog()


def error_of(path: Path) -> str:
    with pytest.raises(StoryErrors) as e:
        compile_file(path, catalog=BUILTIN)
    (err,) = e.value.errors
    assert isinstance(err, StoryFileError)
    return err.format()


def test_missing_file(tmp_path: Path) -> None:
    assert error_of(tmp_path / "nope.story") == f"{tmp_path / 'nope.story'}: error: no such file"


def test_folder(tmp_path: Path) -> None:
    assert error_of(tmp_path).startswith(f"{tmp_path}: error: this is a folder, not a story file")


def test_binary_file(tmp_path: Path) -> None:
    p = tmp_path / "a.png"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256)))
    assert "binary file" in error_of(p)


def test_not_utf8(tmp_path: Path) -> None:
    p = tmp_path / "latin1.story"
    p.write_bytes("Title: Caf\u00e9\nSeed: 1\n".encode("latin-1"))
    assert error_of(p) == (
        f"{p}:1:11: error: this file is not UTF-8 text (byte 0xe9)\n"
        "    Title: Caf\ufffd\n"
        "              ^\n"
        "save the story as UTF-8 text")


def test_bom_and_crlf_are_handled(tmp_path: Path) -> None:
    p = tmp_path / "knockout.story"
    p.write_bytes(b"\xef\xbb\xbf" + KNOCKOUT.read_bytes().replace(b"\n", b"\r\n"))
    assert compile_file(p, catalog=BUILTIN).story == compile_file(KNOCKOUT, catalog=BUILTIN).story


def test_errors_name_the_file_and_show_the_line(tmp_path: Path) -> None:
    p = tmp_path / "broken.story"
    p.write_text(KNOCKOUT.read_text().replace("BRUTE must not fall", "BRUTE must not fal"))
    with pytest.raises(StoryErrors) as e:
        compile_file(p, catalog=BUILTIN)
    assert e.value.format().splitlines()[:3] == [
        f"{p}:21:16: error: unknown action \"fal\": BRUTE's motions (boxing) have no such action",
        "    BRUTE must not fal before 0:30.",
        "                   ^~~",
    ]


def test_read_story_returns_text() -> None:
    assert read_story(KNOCKOUT).startswith("Title: Knockout in the Street")


def test_source_is_the_base_name() -> None:
    assert compile_file(KNOCKOUT, catalog=BUILTIN).story.source == "knockout.story"
