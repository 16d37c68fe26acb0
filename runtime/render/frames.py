"""Frames of a timeline as RGB arrays, drawn in this process or in spawned worker processes.

A ``FrameJob`` is everything a worker needs (the timeline, which of its
frames to draw, the camera pose of each, the size); ``iter_frames`` yields
the frames in order.  Workers use the ``spawn`` start method and make one
renderer each: a forked child of a process that ever made an EGL renderer
hangs, and one renderer per process is all pyrender 0.1.45 handles safely
(``runtime.render.gl``).

No worker outlives its run (as the planner's, ``runtime.planner.fanout``): a worker ignores SIGINT
(Ctrl-C reaches the whole process group; the parent ends the pool), takes SIGTERM's default, and
dies with its parent, by ``PR_SET_PDEATHSIG`` on Linux and a thread that polls ``os.getppid()``.
The pool is ended (not waited for) when the frames stop being asked for: an exception in the
caller, Ctrl-C or SIGTERM.
"""

from __future__ import annotations

import multiprocessing
import os
from dataclasses import dataclass
from typing import Any, Iterator

import numpy as np

from runtime.timeline import Timeline
from runtime.workers import die_with_parent

from .camera import YFOV
from .caption import Caption
from .geometry import SceneLayout


@dataclass(frozen=True)
class FrameJob:
    timeline: Timeline
    frames: np.ndarray
    """Timeline frame index of each video frame."""
    poses: np.ndarray
    """(video frames, 4, 4) camera-to-world poses."""
    size: tuple[int, int]
    """Width, height in pixels."""
    caption: bool = True
    antialiasing: int = 4
    """Multisamples per pixel (0: off)."""


class FrameRenderer:
    """Draws frames of one timeline: scene layout, GL scene and caption, made once."""

    def __init__(self, timeline: Timeline, size: tuple[int, int], *, caption: bool = True, antialiasing: int = 4) -> None:
        from .gl import GLScene, set_antialiasing

        set_antialiasing(antialiasing)
        self.timeline = timeline
        self.layout = SceneLayout(timeline)
        self.scene = GLScene(self.layout.layers, size[0], size[1], yfov=YFOV)
        self.caption = Caption(timeline, size[0], size[1]) if caption else None

    def render(self, frame: int, pose: np.ndarray) -> np.ndarray:
        image = self.scene.render(pose, self.layout.instances(frame))
        if self.caption is not None:
            self.caption.apply(image, frame / self.timeline.fps)
        return image


# ---- workers ----------------------------------------------------------------

_WORKER: dict[str, Any] = {}
def _init_worker(job: FrameJob, threads: int | None, parent: int) -> None:
    die_with_parent(parent)
    if threads:
        os.environ["LP_NUM_THREADS"] = str(threads)  # llvmpipe's rasteriser threads, read at context creation
    _WORKER["job"] = job
    _WORKER["renderer"] = FrameRenderer(job.timeline, job.size, caption=job.caption, antialiasing=job.antialiasing)


def _render_one(k: int) -> np.ndarray:
    job: FrameJob = _WORKER["job"]
    return _WORKER["renderer"].render(int(job.frames[k]), job.poses[k])


_LOCAL: dict[tuple[int, tuple[int, int], bool, int], FrameRenderer] = {}


def local_renderer(timeline: Timeline, size: tuple[int, int], caption: bool = True, antialiasing: int = 4) -> FrameRenderer:
    """A renderer in this process for ``timeline`` (the last one is kept for repeated calls)."""
    key = (id(timeline), size, caption, antialiasing)
    r = _LOCAL.get(key)
    if r is None or r.timeline is not timeline:
        _LOCAL.clear()
        r = _LOCAL[key] = FrameRenderer(timeline, size, caption=caption, antialiasing=antialiasing)
    return r


def iter_frames(job: FrameJob, jobs: int = 1, *, worker_threads: int | None = None) -> Iterator[np.ndarray]:
    """The job's frames in order, from ``jobs`` worker processes (1: this process)."""
    n = len(job.frames)
    if jobs <= 1 or n < 2:
        renderer = local_renderer(job.timeline, job.size, job.caption, job.antialiasing)
        for k in range(n):
            yield renderer.render(int(job.frames[k]), job.poses[k])
        return
    ctx = multiprocessing.get_context("spawn")
    chunk = max(1, min(8, n // (jobs * 4)))
    pool = ctx.Pool(jobs, initializer=_init_worker, initargs=(job, worker_threads, os.getpid()))
    try:
        yield from pool.imap(_render_one, range(n), chunksize=chunk)
        pool.close()
    finally:
        pool.terminate()  # at once, whether the frames are all done or the caller stopped asking
        pool.join()
