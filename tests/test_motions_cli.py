"""`stagefight motions build | import | info | export`, and the catalog the compiler asks."""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler.libraries import DEFAULT_WALK_SPEED
from runtime import cli
from runtime.commands.catalog import Catalog
from runtime.motion import bvh
from tests.motionkit import fake_session_files, write_session


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = cli.main(["motions", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_build_with_score(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    fake_session_files(monkeypatch)
    code, out, err = run(capsys, "build", "boxing", "--score", "--cache", str(tmp_path))
    assert code == 0, err
    assert "boxing:" in out and "actions" in out
    assert "precision" in out and "recall" in out and "labels" in out
    line = next(s for s in out.splitlines() if s.strip().startswith("all"))
    precision, recall, labels = (float(x) for x in line.split()[3:6])
    assert precision >= 0.9 and recall >= 0.9 and labels >= 0.85
    assert "building boxing" in err  # progress on stderr


def test_import_info_export(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src, _ = write_session(tmp_path / "src", "sword", name="fencing")
    cache = str(tmp_path / "cache")
    code, out, err = run(capsys, "import", str(src), "--as", "fence", "--cache", cache)
    assert code == 0, err
    assert out.startswith("imported fence: 1 file(s) ->") and "vocabulary sword" in out
    code, out, err = run(capsys, "info", "fence", "--cache", cache)
    assert code == 0, err
    for words in ("actions", "slash", "graph:", "strongly connected", "top speed", "combination table"):
        assert words in out, words
    code, out, err = run(capsys, "export", "fence", "--bvh", str(tmp_path / "clips"), "--tag", "slash",
                         "--cache", cache)
    assert code == 0, err
    clips = sorted((tmp_path / "clips").glob("*.bvh"))
    assert clips and all(c.name.startswith("slash") for c in clips)
    clip = bvh.load(clips[0])
    assert clip.fps == 60.0 and clip.skeleton.joint_count == 22
    # the clip starts at the origin, facing +Z
    assert abs(clip.root_positions[0, 0]) < 1e-3 and abs(clip.root_positions[0, 2]) < 1e-3


def test_errors_exit_2_with_a_message(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "info", "boxng", "--cache", str(tmp_path))
    assert code == 2 and "no motion library named 'boxng'" in err and 'did you mean "boxing"?' in err
    broken = tmp_path / "broken.bvh"
    broken.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n")
    code, out, err = run(capsys, "import", str(broken), "--as", "broken", "--cache", str(tmp_path))
    assert code == 2 and f"{broken}:" in err
    src, _ = write_session(tmp_path / "src", "boxing", name="b")
    ann = tmp_path / "bad.annotations.txt"
    ann.write_text("0 10 jab attack\n12 20 guard transition\n")
    code, out, err = run(capsys, "import", str(src), "--as", "b", "--annotations", str(ann), "--cache", str(tmp_path))
    assert code == 2 and f"{ann}:2:" in err and "gap" in err
    code, out, err = run(capsys, "export", "b", "--bvh", str(tmp_path / "x"), "--tag", "nothing", "--cache", str(tmp_path))
    assert code == 2


def test_catalog_reads_the_measured_speed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    fake_session_files(monkeypatch)
    lazy = Catalog(cache_dir=tmp_path, build=False)
    assert lazy.info("running").top_speed == 6.0  # nothing built yet: the documented default
    assert lazy.info("nonsense") is None
    cat = Catalog(cache_dir=tmp_path, progress=lambda _m: None)
    info = cat.info("running")
    assert info is not None and 4.0 < info.top_speed < 8.0 and "sprint" in info.tags
    assert Catalog(cache_dir=tmp_path, build=False).info("running").top_speed == info.top_speed
    src, _ = write_session(tmp_path / "src", "boxing", name="b")
    cli.main(["motions", "import", str(src), "--as", "mybox", "--cache", str(tmp_path)])
    mine = Catalog(cache_dir=tmp_path, build=False)
    assert "mybox" in mine.names() and set(mine.names()) >= {"boxing", "sword", "running"}
    got = mine.info("mybox")
    assert got is not None and "jab" in got.tags and got.categories["jab"] == "attack"
    assert 0 < got.top_speed < DEFAULT_WALK_SPEED


def test_annotate_writes_a_draft_that_imports_back(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`motions annotate` (issue 12, item 4): an editable draft of every action, which `import --annotations`
    takes back unchanged; a wrong line is an error at its line."""
    src, _ = write_session(tmp_path / "src", "boxing", name="spar")
    cache = str(tmp_path / "cache")
    assert run(capsys, "import", str(src), "--as", "spar", "--cache", cache)[0] == 0
    draft = tmp_path / "spar.txt"
    code, out, err = run(capsys, "annotate", "spar", "-o", str(draft), "--cache", cache)
    assert code == 0, err
    text = draft.read_text()
    assert "# session spar.bvh, 60 fps" in text and "part=" in text
    code, out, err = run(capsys, "import", str(src), "--as", "spar2", "--annotations", str(draft), "--cache", cache)
    assert code == 0, err
    from runtime.motion.libraries import load_library

    a = load_library("spar", cache_dir=cache, progress=lambda _m: None)
    b = load_library("spar2", cache_dir=cache, progress=lambda _m: None)
    assert [x.tags for x in a.actions] == [x.tags for x in b.actions]
    lines = text.splitlines()
    k = next(i for i, s in enumerate(lines) if " jab " in s or " hook " in s)
    lines[k] = lines[k].replace("attack", "atack", 1)
    draft.write_text("\n".join(lines) + "\n")
    code, out, err = run(capsys, "import", str(src), "--as", "spar3", "--annotations", str(draft), "--cache", cache)
    assert code == 2 and f"spar.txt:{k + 1}:" in err
