"""``render_timeline``: a planned ``Timeline`` in, everything an animator needs out, in one folder.

``DIR/NAME.mp4`` (NAME from the story file), ``poster.png``,
``contact-sheet.png``, ``paths.png``, ``actions.png``, ``report.html``,
``timeline.json`` + ``timeline.npz`` (re-render with ``stagefight render
--from``), ``story.json`` when the compiled story is given, ``CHARACTER.bvh``
per character, ``scene.glb`` and ``scene.usdc`` (or ``.usda``; with the usd extra).
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from collections.abc import Sequence
from contextlib import closing
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from compiler.compiled import CompiledStory
from runtime.errors import RuntimeFailure
from runtime.files import atomic_write_text
from runtime.timeline import Timeline

from .camera import CameraPlanner
from .export import export_bvh, export_glb, safe_name
from .usd import write_usd
from .frames import FrameJob, iter_frames
from .plots import action_plot, path_plot
from .report import ReportFiles, TakeRow, takes_json, write_report
from runtime.progress import ProgressBar

from .video import VideoWriter, contact_sheet, write_png

DEFAULT_SIZE = (960, 540)
PREVIEW_FPS = 15.0
CONTACT_FRAMES = 12


@dataclass(frozen=True)
class RenderResult:
    out_dir: Path
    video: Path
    poster: Path
    contact_sheet: Path
    report: Path
    timeline: Path
    bvh: tuple[Path, ...]
    glb: Path | None
    story: Path | None
    frames: int
    """Video frames written."""
    fps: float
    """Video frame rate."""
    size: tuple[int, int]
    jobs: int
    rendering_seconds: float
    """Wall time of drawing and encoding the video."""
    timings: dict[str, float] = field(default_factory=dict)
    """Seconds per stage: ``video``, ``exports``, ``report``, ``total``."""
    usd: Path | None = None
    """``scene.usdc`` or ``scene.usda`` when written."""

    @property
    def frames_per_second(self) -> float:
        return self.frames / self.rendering_seconds if self.rendering_seconds > 0 else 0.0


def parse_size(text: str) -> tuple[int, int]:
    """``"1280x720"`` -> (1280, 720); even sizes of at least 16 pixels."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise RuntimeFailure(f"size {text!r} is not WIDTHxHEIGHT (e.g. 960x540)") from None
    check_size((w, h))
    return w, h


def check_size(size: tuple[int, int]) -> None:
    w, h = size
    if w < 16 or h < 16 or w > 7680 or h > 4320:
        raise RuntimeFailure(f"size {w}x{h} is out of range (16x16 to 7680x4320)")
    if w % 2 or h % 2:
        raise RuntimeFailure(f"size {w}x{h}: H.264 needs an even width and height")


def default_jobs(frames: int) -> int:
    """Worker processes: llvmpipe already rasterises on every core, so on a 2-core machine one
    process is fastest (docs/rendering.md); with more cores, one per two cores for long renders."""
    cores = os.cpu_count() or 1
    if cores <= 2 or frames < 120:
        return 1
    return max(1, min(cores // 2, 8))


def video_frames(timeline: Timeline, preview: bool) -> tuple[np.ndarray, float]:
    """Timeline frames the video shows and its frame rate (every frame, or fewer for a preview)."""
    step = max(1, int(round(timeline.fps / PREVIEW_FPS))) if preview else 1
    return np.arange(0, max(timeline.frame_count, 1), step), timeline.fps / step


def _poster_index(timeline: Timeline, frames: np.ndarray) -> int:
    """The first hit if there is one (the scene's moment), else a third of the way in."""
    hits = [e.time for e in timeline.events if e.kind == "hit"]
    t = min(hits) if hits else timeline.length / 3
    return int(np.argmin(np.abs(frames / timeline.fps - t)))


def saved_and_loaded(timeline: Timeline) -> Timeline:
    """``timeline`` as ``Timeline.load`` reads it back once saved (float32 arrays, rounded JSON), by way of
    a temporary folder: what a render draws, whether it was planned just now or read with ``--from``."""
    with tempfile.TemporaryDirectory(prefix="stagefight-timeline-") as tmp:
        return Timeline.load(timeline.save(tmp)[0])


def render_timeline(
    timeline: Timeline,
    out_dir: str | os.PathLike[str],
    *,
    size: tuple[int, int] = DEFAULT_SIZE,
    jobs: int | None = None,
    progress: bool = True,
    story: CompiledStory | None = None,
    preview: bool = False,
    glb: bool = True,
    live_report: bool = False,
    timings: dict | None = None,
    takes: Sequence[TakeRow] = (),
    usd: str | None = None,
    crf: int = 20,
) -> RenderResult:
    """Render ``timeline`` into ``out_dir``: video, poster, contact sheet, report and exports.

    ``preview`` halves the size and renders at most 15 frames per second without antialiasing;
    ``jobs`` is the number of worker processes (None: the fastest for this machine).  Workers
    are spawned, so a script calling this with ``jobs`` > 1 needs the ``if __name__ == "__main__":``
    guard (the ``stagefight`` command has it).  ``timings`` (e.g. ``planning_seconds``) go to
    ``timings.json`` only: neither the saved timeline nor the report holds a timing, so their bytes
    depend on the story and seed alone.  ``takes`` (``--takes N``) go to ``takes.json`` and the
    report's Takes panel.  ``usd`` (``"usdc"`` or ``"usda"``) writes ``scene.usdc`` or ``scene.usda``
    (``runtime.render.usd``; the caller checked that the usd extra is there).
    ``crf`` is the video's H.264 constant rate factor (0: lossless, ``--lossless``).
    """
    t_start = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    # Render what the saved files hold (arrays as float32, JSON rounded), not the planner's floats, so
    # `render --from DIR/timeline.json` draws the same frames, byte for byte (issue 16), and so does a
    # planner whose last bits differ with --jobs.
    timeline = saved_and_loaded(timeline)
    story = CompiledStory.from_json(story.to_json()) if story is not None else None
    if preview:
        size = (max(16, size[0] // 4 * 2), max(16, size[1] // 4 * 2))
    check_size(size)
    frames, fps = video_frames(timeline, preview)
    jobs = default_jobs(len(frames)) if jobs is None else max(1, int(jobs))
    poses = CameraPlanner(timeline, size[0] / size[1]).poses(frames)
    job = FrameJob(timeline, frames, poses, size, antialiasing=0 if preview else 4)

    stem = safe_name(Path(timeline.source).stem) if timeline.source else "scene"
    video_path = out / f"{stem}.mp4"
    keep = set(np.linspace(0, len(frames) - 1, min(CONTACT_FRAMES, len(frames))).round().astype(int).tolist())
    poster_k = _poster_index(timeline, frames)
    kept: dict[int, np.ndarray] = {}
    bar = ProgressBar(len(frames), f"rendering {video_path.name}", unit="frames", enabled=progress)
    t_video = time.perf_counter()
    with VideoWriter(video_path, size, fps, crf=crf) as writer, closing(iter_frames(job, jobs)) as drawn:
        for k, image in enumerate(drawn):  # closing: an exception here ends the workers at once
            writer.write(image)
            if k in keep or k == poster_k:
                kept[k] = image.copy()
            bar.update()
        writer.close()
    bar.close()
    rendering = time.perf_counter() - t_video
    poster = write_png(out / "poster.png", kept[poster_k])
    sheet = write_png(out / "contact-sheet.png",
                      contact_sheet([(frames[k] / timeline.fps, kept[k]) for k in sorted(keep)]))
    rendering = time.perf_counter() - t_video

    t_exports = time.perf_counter()
    timeline_json, _ = timeline.save(out)
    story_path = None
    if story is not None:
        story_path = out / "story.json"
        atomic_write_text(story_path, story.to_json())
    bvh_paths = export_bvh(timeline, out)
    glb_path = export_glb(timeline, out / "scene.glb") if glb else None
    usd_path = write_usd(timeline, out, usd, aspect=size[0] / size[1],
                         camera_poses=poses if len(frames) == timeline.frame_count else None)
    exports = time.perf_counter() - t_exports

    t_report = time.perf_counter()
    spent = {**(timings or {}), "rendering_seconds": round(rendering, 3)}
    atomic_write_text(out / "timings.json", json.dumps(spent, indent=1, sort_keys=True) + "\n")
    if takes:
        atomic_write_text(out / "takes.json", takes_json(takes))
    else:
        (out / "takes.json").unlink(missing_ok=True)  # an earlier --takes run's: not this timeline's
    plot_paths = path_plot(timeline, out / "paths.png")
    plot_actions = action_plot(timeline, out / "actions.png")
    files = ReportFiles(
        video=video_path.name, poster=poster.name, contact_sheet=sheet.name, path_plot=plot_paths.name,
        action_plot=plot_actions.name, timeline=timeline_json.name, story=story_path.name if story_path else None,
        glb=glb_path.name if glb_path else None,
        bvh={p.stem: p.name for p in bvh_paths}, timings="timings.json",
    )
    report = write_report(out / "report.html", timeline, files, story=story, size=size, video_fps=fps, live=live_report,
                          takes=takes)
    report_seconds = time.perf_counter() - t_report
    return RenderResult(
        out_dir=out, video=video_path, poster=poster, contact_sheet=sheet, report=report, timeline=timeline_json,
        bvh=tuple(bvh_paths), glb=glb_path, story=story_path, frames=len(frames), fps=fps, size=size, jobs=jobs,
        rendering_seconds=rendering, usd=usd_path,
        timings={"video": rendering, "exports": exports, "report": report_seconds,
                 "total": time.perf_counter() - t_start},
    )
