"""`stagefight motions preview NAME -o DIR`: a contact sheet (PNG) per action, its output checked before
any work (issue 12, item 4)."""

from __future__ import annotations

from pathlib import Path

import pytest

from runtime import cli


def test_a_sheet_per_chosen_action(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from runtime.motion.libraries import load_library

    out = tmp_path / "sheets"
    # falls: the rarest tag of the library (3 actions; 15 uppercuts took four times as long to draw)
    assert cli.main(["motions", "preview", "boxing", "-o", str(out), "--tag", "fall"]) == 0
    sheets = sorted(out.glob("*.png"))
    chosen = sorted(a.name for a in load_library("boxing").actions if "fall" in a.tags)
    assert chosen and [p.stem for p in sheets] == chosen  # one sheet for each, and nothing else
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in sheets)
    assert f"wrote {len(sheets)} contact sheet(s) of boxing" in capsys.readouterr().out


def test_a_file_in_the_way_is_a_located_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "taken"
    blocker.write_text("not a folder")
    assert cli.main(["motions", "preview", "boxing", "-o", str(blocker)]) == 2
    assert str(blocker) in capsys.readouterr().err


def test_no_action_with_the_tags(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["motions", "preview", "boxing", "-o", str(tmp_path / "x"), "--tag", "nosuchtag"]) == 2
    assert "nosuchtag" in capsys.readouterr().err
