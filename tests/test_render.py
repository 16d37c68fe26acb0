"""runtime.render end to end: video, pictures, exports and the command, on tiny hand-made timelines.

These draw with OpenGL (EGL here); without an offscreen GL they skip, saying
which packages are missing, unless STAGEFIGHT_REQUIRE_GL=1 makes that a failure.

The golden frame: ``tests/golden/render/sample-frame.png``.  Regenerate it on
purpose with ``STAGEFIGHT_REGENERATE_GOLDEN=1 python -m pytest tests/test_render.py -k golden``
and look at the picture before committing it.
"""

from __future__ import annotations

import json
import os
import struct
import sys
from pathlib import Path

import numpy as np
import pytest

from runtime.cli import main
from runtime.errors import RenderUnavailable
from runtime.motion import bvh
from runtime.render import render_timeline
from runtime.render import gl as render_gl
from runtime.render.camera import CameraPlanner
from runtime.render.frames import FrameJob, iter_frames, local_renderer
from runtime.render.sample import sample_story, sample_timeline
from runtime.timeline import Timeline

GOLDEN = Path(__file__).parent / "golden" / "render" / "sample-frame.png"
SIZE = (96, 54)


@pytest.fixture(scope="module")
def gl() -> None:
    try:
        render_gl.offscreen(16, 16)
    except RenderUnavailable as e:
        if os.environ.get("STAGEFIGHT_REQUIRE_GL") == "1":
            raise
        pytest.skip(f"no offscreen OpenGL here: {e.format()}")


@pytest.fixture(scope="module")
def rendered(gl: None, tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    tl = sample_timeline(1.0, 12.0)
    out = tmp_path_factory.mktemp("render")
    result = render_timeline(tl, out, size=SIZE, jobs=1, progress=False, story=sample_story(tl))
    return tl, result


def read_video(path: Path) -> tuple[dict, list[np.ndarray]]:
    """Size, frame rate and frames of a video, through the bundled ffmpeg (imageio-ffmpeg's reader
    leaves its pipes open, a ResourceWarning)."""
    import re
    import subprocess

    import imageio_ffmpeg

    exe = imageio_ffmpeg.get_ffmpeg_exe()
    info = subprocess.run([exe, "-hide_banner", "-i", str(path)], capture_output=True, text=True).stderr
    stream = next(line for line in info.splitlines() if "Video:" in line)
    w, h = (int(v) for v in re.search(r" (\d+)x(\d+)[ ,]", stream).groups())  # type: ignore[union-attr]
    fps = float(re.search(r"([\d.]+) fps", stream).group(1))  # type: ignore[union-attr]
    raw = subprocess.run([exe, "-v", "error", "-i", str(path), "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                         capture_output=True, check=True).stdout
    frames = list(np.frombuffer(raw, np.uint8).reshape(-1, h, w, 3))
    return {"size": (w, h), "fps": fps, "codec": "h264" if "h264" in stream else stream}, frames


def test_video_has_every_frame_at_the_timeline_rate(rendered) -> None:  # type: ignore[no-untyped-def]
    tl, result = rendered
    meta, frames = read_video(result.video)
    assert tuple(meta["size"]) == SIZE and meta["codec"] == "h264"
    assert meta["fps"] == pytest.approx(tl.fps)
    assert len(frames) == tl.frame_count == result.frames
    assert len(frames) / meta["fps"] == pytest.approx(tl.length)
    assert all(f.std() > 10 for f in frames)  # not blank
    assert not list(result.out_dir.glob(".*partial*"))  # the temporary file was renamed


def hue_pixels(image: np.ndarray, channel: int) -> int:
    img = image.astype(int)
    others = [c for c in range(3) if c != channel]
    return int(((img[..., channel] > img[..., others[0]] + 40) & (img[..., channel] > img[..., others[1]] + 40)).sum())


def test_pictures_show_the_characters_in_their_colours(rendered) -> None:  # type: ignore[no-untyped-def]
    import imageio.v3 as iio

    _, result = rendered
    poster = iio.imread(result.poster)
    assert poster.shape[:2] == (SIZE[1], SIZE[0])
    assert hue_pixels(poster, 2) > 20  # HERO is blue
    assert hue_pixels(poster, 0) > 20  # BRUTE is red
    sheet = iio.imread(result.contact_sheet)
    assert sheet.shape[0] > SIZE[1] and sheet.shape[1] > 2 * SIZE[0]


def test_exports(rendered) -> None:  # type: ignore[no-untyped-def]
    tl, result = rendered
    names = sorted(p.name for p in result.bvh)
    assert names == ["BRUTE.bvh", "HERO.bvh"]
    text = (result.out_dir / "HERO.bvh").read_text()
    assert f"Frames: {tl.frame_count}\n" in text
    assert f"Frame Time: {1 / tl.fps:.7f}" in text
    rows = text.split("MOTION\n")[1].splitlines()[2:]
    joints = len(tl.characters[0].skeleton.names)
    assert len(rows) == tl.frame_count and len(rows[0].split()) == 6 + 3 * (joints - 1)
    hips = np.array([float(v) for v in rows[0].split()[:3]])
    assert hips == pytest.approx(tl.characters[0].root_positions[0], abs=1e-4)  # metres, not centimetres
    back = Timeline.load(result.timeline)
    assert "rendering_seconds" not in result.timeline.read_text()  # timings never enter the timeline: its bytes stay the same
    assert json.loads((result.out_dir / "timings.json").read_text())["rendering_seconds"] > 0
    assert np.array_equal(back.characters[0].capsules, tl.characters[0].capsules)
    assert json.loads((result.out_dir / "story.json").read_text())["title"] == tl.title
    assert result.report.is_file()


def test_bvh_loads_back_with_the_projects_reader(rendered) -> None:  # type: ignore[no-untyped-def]
    if not hasattr(bvh, "load"):
        pytest.skip("runtime.motion.bvh.load lands with the BVH reader")
    from runtime.motion.skeleton import forward_kinematics

    tl, result = rendered
    for track in tl.characters:
        motion = bvh.load(result.out_dir / f"{track.name}.bvh")
        assert motion.frame_count == tl.frame_count and motion.fps == pytest.approx(tl.fps)
        positions, _ = forward_kinematics(motion)
        assert positions == pytest.approx(track.joints.astype(float), abs=2e-3)


def test_glb_is_a_valid_animated_gltf(rendered) -> None:  # type: ignore[no-untyped-def]
    tl, result = rendered
    data = result.glb.read_bytes()
    magic, version, length = struct.unpack("<III", data[:12])
    assert (magic, version, length) == (0x46546C67, 2, len(data))
    size, kind = struct.unpack("<II", data[12:20])
    doc = json.loads(data[20:20 + size])
    assert kind == 0x4E4F534A
    names = {n["name"] for n in doc["nodes"]}
    assert {"HERO", "BRUTE", "HERO.right_hand", "CAR"} <= names
    anim = doc["animations"][0]
    assert len(anim["channels"]) >= 2 * 15 * 2
    times = doc["accessors"][anim["samplers"][0]["input"]]
    assert times["count"] == tl.frame_count and times["max"][0] == pytest.approx((tl.frame_count - 1) / tl.fps)


@pytest.mark.slow
def test_workers_draw_the_same_frames(gl: None) -> None:
    tl = sample_timeline(0.5, 8.0)
    frames = np.arange(tl.frame_count)
    job = FrameJob(tl, frames, CameraPlanner(tl, SIZE[0] / SIZE[1]).poses(frames), SIZE)
    here = list(iter_frames(job, 1))
    there = list(iter_frames(job, 2))
    assert len(there) == len(here) == tl.frame_count
    # the same pixels from any process: the draw order is fixed (runtime.render.gl.DRAW_ORDER)
    assert all(np.array_equal(a, b) for a, b in zip(here, there))


def test_golden_frame(gl: None) -> None:
    import imageio.v3 as iio

    if render_gl.choose_platform() != "egl":
        pytest.skip("the golden frame is drawn with EGL and 4x multisampling; OSMesa draws without")

    tl = sample_timeline(2.0, 15.0)
    frame = 12
    pose = CameraPlanner(tl, SIZE[0] / SIZE[1]).poses(np.arange(tl.frame_count))[frame]
    image = local_renderer(tl, SIZE).render(frame, pose)
    if os.environ.get("STAGEFIGHT_REGENERATE_GOLDEN") == "1" or not GOLDEN.exists():
        GOLDEN.parent.mkdir(parents=True, exist_ok=True)
        iio.imwrite(GOLDEN, image)
        if os.environ.get("STAGEFIGHT_REGENERATE_GOLDEN") != "1":
            pytest.fail(f"{GOLDEN} did not exist: written now, look at it and commit it")
    golden = iio.imread(GOLDEN)
    diff = np.abs(golden.astype(int) - image.astype(int))
    # bit-identical on the same Mesa; a small margin for another llvmpipe build
    assert diff.mean() < 1.0, f"frame differs from {GOLDEN} by {diff.mean():.2f} on average"


def test_command_re_renders_a_timeline(rendered, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # type: ignore[no-untyped-def]
    _, result = rendered
    out = tmp_path / "again"
    code = main(["render", "--from", str(result.timeline), "-o", str(out), "--size", "64x36", "--preview", "-q", "--no-glb"])
    assert code == 0
    printed = capsys.readouterr().out
    assert str(out / "sample.mp4") in printed and str(out / "report.html") in printed
    assert (out / "story.json").is_file()  # taken from beside the timeline
    meta, frames = read_video(out / "sample.mp4")
    assert tuple(meta["size"]) == (32, 18) and meta["fps"] == pytest.approx(12.0)


def test_command_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", "--from", str(tmp_path / "nope.json"), "-o", str(tmp_path)]) == 2
    assert "nope.json: no such timeline" in capsys.readouterr().err
    assert main(["render", "--from", str(tmp_path / "x.json"), "--size", "97x54"]) == 2
    assert "even width and height" in capsys.readouterr().err


def test_no_gl_names_the_packages(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(render_gl, "_PLATFORM", None)
    monkeypatch.delenv("PYOPENGL_PLATFORM", raising=False)
    monkeypatch.delitem(sys.modules, "OpenGL", raising=False)
    monkeypatch.setattr(render_gl, "_probe_egl", lambda: "libEGL not found")
    monkeypatch.setattr(render_gl, "_probe_osmesa", lambda: "libOSMesa not found")
    with pytest.raises(RenderUnavailable) as e:
        render_gl.choose_platform()
    text = e.value.format()
    assert "egl: libEGL not found" in text and "libegl1" in text and "libgl1" in text


def test_bench_render_reports_frames_per_second(gl: None, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "render", "--characters", "2", "3", "--sizes", "64x36", "--frames", "4", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["characters"] for r in rows] == [2, 3]
    assert all(r["frames_per_second"] > 0 and r["size"] == "64x36" and r["jobs"] == 1 for r in rows)


def test_glb_loads_in_trimesh_at_the_first_frame(rendered) -> None:  # type: ignore[no-untyped-def]
    import trimesh

    tl, result = rendered
    scene = trimesh.load(result.glb)
    assert len(scene.geometry) == 2 * 15 + 1
    hero_top = tl.characters[0].capsules[0, :, :, 1].max()
    assert scene.bounds[1][1] == pytest.approx(max(hero_top + 0.1, 1.5), abs=0.1)  # standing, not piled at 0


def test_a_bare_timeline_renders(gl: None, tmp_path: Path) -> None:
    """One character, no path, props, events, camera, metrics or skeleton: still a video and a report."""
    from runtime.timeline import Metrics, SkeletonData

    tl = sample_timeline(0.5, 10.0)
    tl.characters = tl.characters[:1]
    c = tl.characters[0]
    c.path, c.actions = (), ()
    c.skeleton = SkeletonData((), (), (), ())
    c.rotations = np.zeros((0, 0, 4), np.float32)
    tl.props, tl.events, tl.camera, tl.metrics, tl.scenes = [], [], (), Metrics(), ()
    result = render_timeline(tl, tmp_path, size=(64, 36), progress=False)
    assert result.video.is_file() and result.report.is_file() and result.bvh == ()
    _, frames = read_video(result.video)
    assert len(frames) == tl.frame_count and hue_pixels(frames[0], 2) > 3


def test_an_interrupted_render_leaves_no_video(gl: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import runtime.render.pipeline as pipeline

    def broken(job, jobs):  # type: ignore[no-untyped-def]
        yield np.zeros((36, 64, 3), np.uint8)
        raise KeyboardInterrupt

    monkeypatch.setattr(pipeline, "iter_frames", broken)
    with pytest.raises(KeyboardInterrupt):
        render_timeline(sample_timeline(0.5, 10.0), tmp_path, size=(64, 36), progress=False)
    assert list(tmp_path.iterdir()) == []
