"""`stagefight motions preview NAME -o DIR`: a contact sheet (PNG) per action, its output checked before
any work (issue 12, item 4)."""

from __future__ import annotations

from pathlib import Path

import pytest

from runtime import cli


def test_a_sheet_per_chosen_action(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sheets"
    assert cli.main(["motions", "preview", "boxing", "-o", str(out), "--tag", "uppercut"]) == 0
    sheets = sorted(out.glob("*.png"))
    assert sheets and all(p.name.startswith("uppercut") for p in sheets)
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
