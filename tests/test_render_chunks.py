"""`render --from DIR --frames A-B` and `render --join FOLDER...` (issue 15 item 5), as a farm uses them:
chunks of a planned timeline, joined without encoding again, decode to the whole render's frames; bad
ranges, overlaps, gaps, foreign and damaged chunks are errors naming the file (exit 2) before any work."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from runtime.cli import main
from runtime.render import render_timeline
from runtime.render.sample import sample_timeline
from tests.test_render import gl, read_video  # noqa: F401  (gl: the fixture that skips without OpenGL)

SIZE = "64x36"


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A planned folder (timeline.json + .npz) of 30 frames at 12 fps with a moving car."""
    out = tmp_path_factory.mktemp("planned")
    sample_timeline(2.5, 12.0).save(out)
    return out


@pytest.fixture(scope="module")
def whole(gl: None, planned: Path, tmp_path_factory: pytest.TempPathFactory) -> list[np.ndarray]:  # noqa: F811
    """The whole render's frames, lossless, through `render --from`."""
    out = tmp_path_factory.mktemp("whole")
    assert main(["render", "--from", str(planned), "-o", str(out), "--size", SIZE, "--lossless", "-q", "--no-glb"]) == 0
    return read_video(out / "sample.mp4")[1]


def chunk(planned: Path, out: Path, frames: str, *extra: str) -> int:
    return main(["render", "--from", str(planned), "--frames", frames, "-o", str(out), "--size", SIZE, "-q", *extra])


def test_joined_chunks_decode_to_the_whole_render(planned: Path, whole: list[np.ndarray], tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    assert len(whole) == 30
    farm = tmp_path / "farm"
    for r in ("0-6", "7-7", "8-19", "20-29"):  # uneven, one of a single frame, rendered in any order
        assert chunk(planned, farm, r, "--lossless") == 0
    assert sorted(p.name for p in farm.glob("*.mp4")) == ["sample.0-6.mp4", "sample.20-29.mp4", "sample.7-7.mp4",
                                                          "sample.8-19.mp4"]
    capsys.readouterr()
    assert main(["render", "--join", str(farm), "-o", str(tmp_path / "final")]) == 0
    assert "30 frames from 4 chunks" in capsys.readouterr().out
    meta, frames = read_video(tmp_path / "final" / "sample.mp4")
    assert meta["fps"] == pytest.approx(12.0) and tuple(meta["size"]) == (64, 36)
    assert len(frames) == 30
    for k, (a, b) in enumerate(zip(frames, whole)):
        assert np.array_equal(a, b), f"frame {k} differs from the whole render's"


def test_join_copies_the_chunks_frames_at_the_default_quality(gl: None, planned: Path, tmp_path: Path) -> None:  # noqa: F811
    """At the default CRF the join is still exact to its chunks: the joined frames are theirs, bit for bit."""
    a, b = tmp_path / "a", tmp_path / "b"
    assert chunk(planned, a, "0-13") == 0 and chunk(planned, b, "14-29") == 0
    assert main(["render", "--join", str(b), str(a), "-o", str(tmp_path / "final")]) == 0
    joined = read_video(tmp_path / "final" / "sample.mp4")[1]
    parts = read_video(a / "sample.0-13.mp4")[1] + read_video(b / "sample.14-29.mp4")[1]
    assert len(joined) == len(parts) == 30
    assert all(np.array_equal(x, y) for x, y in zip(joined, parts))


def test_a_whole_render_in_one_chunk_is_the_render(planned: Path, whole: list[np.ndarray], tmp_path: Path) -> None:
    assert chunk(planned, tmp_path, "0-29", "--lossless") == 0
    frames = read_video(tmp_path / "sample.0-29.mp4")[1]
    assert all(np.array_equal(x, y) for x, y in zip(frames, whole)) and len(frames) == 30


def test_a_preview_chunk_counts_the_previews_frames(gl: None, tmp_path: Path) -> None:  # noqa: F811
    planned = tmp_path / "p"
    sample_timeline(2.0, 30.0).save(planned)  # 60 frames; a preview shows every second one: 30
    assert chunk(planned, tmp_path / "c", "0-29", "--preview") == 0
    info = json.loads((tmp_path / "c" / "sample.0-29.chunk.json").read_text())
    assert info["video_frames"] == 30 and info["preview"] is True and info["size"] == [32, 18]
    assert chunk(planned, tmp_path / "c", "0-30", "--preview") == 2


@pytest.mark.parametrize("frames, message", [
    ("10", "not a range A-B"), ("a-b", "not a range A-B"), ("3:9", "not a range A-B"),
    ("9-3", "ends before it starts"), ("25-30", "has video frames 0 to 29"),
])
def test_bad_ranges_are_refused_before_any_work(planned: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                frames: str, message: str) -> None:
    assert chunk(planned, tmp_path / "c", frames) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "c").exists() or not any((tmp_path / "c").iterdir())


def test_options_that_do_not_go_with_a_chunk_or_a_join(planned: Path, tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", "stories/knockout.story", "--frames", "0-3", "-o", str(tmp_path)]) == 2
    assert "--frames renders a chunk of a planned timeline" in capsys.readouterr().err
    assert main(["render", "--from", str(planned), "--frames", "0-3", "--takes", "2", "-o", str(tmp_path)]) == 2
    assert "--frames does not take --takes" in capsys.readouterr().err
    assert main(["render", "--join", str(tmp_path), "--size", "64x36", "-o", str(tmp_path)]) == 2
    assert "--join does not take --size" in capsys.readouterr().err


@pytest.fixture(scope="module")
def farm(gl: None, planned: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:  # noqa: F811
    """Chunks 0-9, 10-19, 20-29 and a spare 5-14, each in a folder of its own."""
    root = tmp_path_factory.mktemp("farm")
    for r in ("0-9", "10-19", "20-29", "5-14"):
        assert chunk(planned, root / r, r) == 0
    return root


def join(tmp_path: Path, *folders: Path) -> int:
    return main(["render", "--join", *map(str, folders), "-o", str(tmp_path / "final")])


def test_overlaps_and_gaps_are_located(farm: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert join(tmp_path, farm / "0-9", farm / "5-14", farm / "10-19", farm / "20-29") == 2
    assert "sample.5-14.chunk.json: frames 5-14 overlap sample.0-9.chunk.json's 0-9" in capsys.readouterr().err
    assert join(tmp_path, farm / "0-9", farm / "20-29") == 2
    assert "video frames 10-19 are in no chunk" in capsys.readouterr().err
    assert join(tmp_path, farm / "10-19", farm / "20-29") == 2
    assert "video frames 0-9 are in no chunk" in capsys.readouterr().err
    assert join(tmp_path, farm / "0-9", farm / "10-19") == 2
    err = capsys.readouterr().err
    assert "video frames 20-29 are in no chunk" in err and "--frames 20-29" in err
    assert join(tmp_path, farm / "0-9", farm / "0-9", farm / "10-19", farm / "20-29") == 0  # one folder twice: once
    assert not list((tmp_path / "final").glob(".*partial*"))


def test_foreign_and_damaged_chunks_are_named(farm: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    other = tmp_path / "other"
    sample_timeline(2.5, 12.0, title="Another scene").save(other)
    assert chunk(other, tmp_path / "x", "10-19") == 0
    assert join(tmp_path, farm / "0-9", tmp_path / "x", farm / "20-29") == 2
    assert "not a chunk of the same render" in capsys.readouterr().err
    copy = tmp_path / "copy"
    shutil.copytree(farm / "10-19", copy)
    (copy / "sample.10-19.mp4").write_bytes(b"not a video")
    assert join(tmp_path, farm / "0-9", copy, farm / "20-29") == 2
    assert "changed since it was rendered" in capsys.readouterr().err
    (copy / "sample.10-19.chunk.json").write_text("{")
    assert join(tmp_path, farm / "0-9", copy, farm / "20-29") == 2
    assert "cannot read the chunk's manifest" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert join(tmp_path, empty) == 2
    assert "no chunk here" in capsys.readouterr().err
    assert join(tmp_path, tmp_path / "nowhere") == 2
    assert "no such folder or chunk manifest" in capsys.readouterr().err
    assert not (tmp_path / "final").exists() or not list((tmp_path / "final").iterdir())


def test_a_chunk_of_another_size_is_foreign(gl: None, planned: Path, farm: Path, tmp_path: Path,  # noqa: F811
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", "--from", str(planned), "--frames", "10-19", "-o", str(tmp_path / "big"), "--size", "96x54",
                 "-q"]) == 0
    assert join(tmp_path, farm / "0-9", tmp_path / "big", farm / "20-29") == 2
    assert "its size differ" in capsys.readouterr().err


def test_a_chunk_matches_a_whole_render_at_default_settings(gl: None, planned: Path, tmp_path: Path) -> None:  # noqa: F811
    """The chunk path draws through the same camera, frames and writer as render_timeline: one chunk of every
    frame is the whole render's MP4, byte for byte."""
    from runtime.timeline import Timeline

    tl = Timeline.load(planned / "timeline.json")
    result = render_timeline(tl, tmp_path / "w", size=(64, 36), jobs=1, progress=False, glb=False)
    assert chunk(planned, tmp_path / "c", "0-29") == 0
    assert (tmp_path / "c" / "sample.0-29.mp4").read_bytes() == result.video.read_bytes()
