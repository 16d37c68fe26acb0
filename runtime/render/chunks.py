"""A planned scene rendered in chunks and joined: ``render --from DIR --frames A-B`` and ``render --join DIR...``.

A render farm splits a long scene into ranges of video frames, renders each on its own machine and
joins the pieces.  A chunk is ``NAME.A-B.mp4`` (frames A to B of the video, both included, counted
from 0) and its manifest ``NAME.A-B.chunk.json``: the SHA-256 of the timeline it was drawn from, the
whole video's frame count, size, frame rate, preview and CRF, and the SHA-256 of the chunk's MP4.
Several chunks can share one folder.

A chunk draws exactly the frames a whole render draws: the camera is planned over the whole video
(its springs carry state from frame to frame) and then cut to the range, so a chunk's first frame
sees the camera where the whole render has it.  Joining is ffmpeg's concat demuxer with stream copy
(the bundled binary of imageio-ffmpeg): no frame is decoded or encoded again, so the joined video's
frames are the chunks' frames, bit for bit.  Each chunk starts on a key frame of its own, so at the
default CRF the joined file's bytes (not its drawing) differ from one whole encode's; with
``--lossless`` (CRF 0) the decoded frames equal the whole render's exactly.

Joining refuses, naming the file, before writing anything: a folder with no chunk, a damaged
manifest or video, chunks of another timeline or of another size, rate, preview or CRF, ranges that
overlap, and frames no chunk holds.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import subprocess
import tempfile
import time
from collections.abc import Sequence
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path

from runtime.errors import RuntimeFailure
from runtime.files import atomic_write_text
from runtime.progress import ProgressBar
from runtime.timeline import Timeline

from .camera import CameraPlanner
from .export import safe_name
from .frames import FrameJob, iter_frames
from .pipeline import check_size, saved_and_loaded, video_frames
from .video import VideoWriter

CHUNK_FORMAT = "stagefight-chunk/1"
"""The manifest's ``format``: a join reads only manifests it knows."""
CHUNK_SUFFIX = ".chunk.json"
_RANGE = re.compile(r"^\s*(\d+)\s*-\s*(\d+)\s*$")


@dataclass(frozen=True)
class FrameRange:
    """Video frames ``first`` to ``last``, both included, counted from 0."""

    first: int
    last: int

    @property
    def count(self) -> int:
        return self.last - self.first + 1

    def __str__(self) -> str:
        return f"{self.first}-{self.last}"


def parse_range(text: str) -> FrameRange:
    """``"0-299"`` -> frames 0 to 299; a ``RuntimeFailure`` (exit 2) for anything else."""
    m = _RANGE.match(text)
    if not m:
        raise RuntimeFailure(f"--frames {text!r} is not a range A-B of video frames (e.g. 0-299)")
    first, last = int(m.group(1)), int(m.group(2))
    if first > last:
        raise RuntimeFailure(f"--frames {text}: the range ends before it starts ({last} < {first})")
    return FrameRange(first, last)


def check_range(frames: FrameRange, total: int, where: str) -> None:
    if frames.last >= total:
        raise RuntimeFailure(f"--frames {frames}: {where} has video frames 0 to {total - 1}",
                             hint=f"the last range ends at {total - 1}")


def chunk_names(stem: str, frames: FrameRange) -> tuple[str, str]:
    """The chunk's video and manifest names."""
    return f"{stem}.{frames}.mp4", f"{stem}.{frames}{CHUNK_SUFFIX}"


def file_sha256(path: str | os.PathLike[str]) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@dataclass(frozen=True)
class ChunkResult:
    video: Path
    manifest: Path
    frames: FrameRange
    fps: float
    size: tuple[int, int]
    rendering_seconds: float


def render_chunk(timeline: Timeline, out_dir: str | os.PathLike[str], frames: FrameRange, *, timeline_sha256: str,
                 size: tuple[int, int], jobs: int, progress: bool = True, preview: bool = False,
                 crf: int = 20) -> ChunkResult:
    """Render video frames ``frames`` of ``timeline`` (as ``render_timeline`` draws them) into a chunk in
    ``out_dir``; ``timeline_sha256`` names the timeline file it came from, for the join's checks."""
    timeline = saved_and_loaded(timeline)
    if preview:
        size = (max(16, size[0] // 4 * 2), max(16, size[1] // 4 * 2))
    check_size(size)
    all_frames, fps = video_frames(timeline, preview)
    check_range(frames, len(all_frames), "the timeline")
    poses = CameraPlanner(timeline, size[0] / size[1]).poses(all_frames)  # the springs' state: from frame 0
    cut = slice(frames.first, frames.last + 1)
    job = FrameJob(timeline, all_frames[cut], poses[cut], size, antialiasing=0 if preview else 4)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = safe_name(Path(timeline.source).stem) if timeline.source else "scene"
    video_name, manifest_name = chunk_names(stem, frames)
    bar = ProgressBar(frames.count, f"rendering {video_name}", unit="frames", enabled=progress)
    start = time.perf_counter()
    with VideoWriter(out / video_name, size, fps, crf=crf) as writer, closing(iter_frames(job, jobs)) as drawn:
        for image in drawn:
            writer.write(image)
            bar.update()
        writer.close()
    bar.close()
    seconds = time.perf_counter() - start
    manifest = {
        "format": CHUNK_FORMAT, "timeline_sha256": timeline_sha256, "title": timeline.title,
        "source": timeline.source, "seed": timeline.seed, "first": frames.first, "last": frames.last,
        "video_frames": len(all_frames), "fps": fps, "size": list(size), "preview": preview, "crf": crf,
        "video": video_name, "video_sha256": file_sha256(out / video_name),
    }
    atomic_write_text(out / manifest_name, json.dumps(manifest, indent=1, sort_keys=True) + "\n")
    return ChunkResult(out / video_name, out / manifest_name, frames, fps, size, seconds)


# ---- joining ---------------------------------------------------------------------


@dataclass(frozen=True)
class Chunk:
    manifest: Path
    video: Path
    info: dict

    @property
    def frames(self) -> FrameRange:
        return FrameRange(int(self.info["first"]), int(self.info["last"]))


SAME = ("timeline_sha256", "video_frames", "fps", "size", "preview", "crf")
"""What every chunk of one join must share (the first is the timeline's identity)."""
_WORDS = {"timeline_sha256": "timeline", "video_frames": "frame count", "fps": "frame rate", "size": "size",
          "preview": "preview", "crf": "CRF"}


def read_chunk(manifest: Path) -> Chunk:
    """One chunk's manifest and video, checked: readable, of this format, the video present and unchanged."""
    try:
        info = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise RuntimeFailure(f"{manifest}: cannot read the chunk's manifest: {e}") from e
    keys = ("format", "first", "last", "video", "video_sha256", "source", *SAME)
    if not isinstance(info, dict) or info.get("format") != CHUNK_FORMAT or any(k not in info for k in keys):
        raise RuntimeFailure(f"{manifest}: not a chunk manifest of this stagefight ({CHUNK_FORMAT})",
                             hint="render the chunk again (stagefight render --from DIR --frames A-B)")
    try:
        first, last = int(info["first"]), int(info["last"])
    except (TypeError, ValueError):
        raise RuntimeFailure(f"{manifest}: its frame range is not two whole numbers") from None
    if not 0 <= first <= last < int(info["video_frames"]):
        raise RuntimeFailure(f"{manifest}: frames {first}-{last} do not fit a video of {info['video_frames']} frames")
    video = manifest.parent / Path(str(info["video"])).name
    if not video.is_file():
        raise RuntimeFailure(f"{manifest}: its video {video.name} is missing beside it")
    if file_sha256(video) != info["video_sha256"]:
        raise RuntimeFailure(f"{video}: changed since it was rendered (its SHA-256 is not the manifest's)",
                             hint="render the chunk again")
    return Chunk(manifest, video, info)


def find_chunks(paths: Sequence[str | os.PathLike[str]]) -> list[Chunk]:
    """The chunks in the given folders (every ``*.chunk.json``) or manifest files, each read once."""
    seen: dict[Path, Chunk] = {}
    for p in map(Path, paths):
        if p.is_dir():
            found = sorted(p.glob(f"*{CHUNK_SUFFIX}"))
            if not found:
                raise RuntimeFailure(f"{p}: no chunk here (no *{CHUNK_SUFFIX})",
                                     hint="stagefight render --from DIR --frames A-B -o FOLDER writes one")
        elif p.is_file():
            found = [p]
        else:
            raise RuntimeFailure(f"{p}: no such folder or chunk manifest")
        for m in found:
            key = m.resolve()
            if key not in seen:
                seen[key] = read_chunk(m)
    return list(seen.values())


def check_chunks(chunks: list[Chunk]) -> list[Chunk]:
    """The chunks in frame order, or a ``RuntimeFailure`` naming the foreign chunk, the overlap or the gap."""
    if not chunks:
        raise RuntimeFailure("nothing to join", hint="stagefight render --join FOLDER... -o DIR")
    ordered = sorted(chunks, key=lambda c: (c.frames.first, c.frames.last, str(c.manifest)))
    ref = ordered[0]
    for c in ordered[1:]:
        differ = [_WORDS[k] for k in SAME if c.info[k] != ref.info[k]]
        if differ:
            raise RuntimeFailure(f"{c.manifest}: not a chunk of the same render as {ref.manifest} (its "
                                 f"{' and '.join(differ)} differ)",
                                 hint="join chunks rendered from one timeline with one --size, --preview and --lossless")
    total = int(ref.info["video_frames"])
    expected = 0
    for prev, c in zip([None, *ordered[:-1]], ordered):
        r = c.frames
        if r.first < expected:
            assert prev is not None
            raise RuntimeFailure(f"{c.manifest}: frames {r} overlap {prev.manifest.name}'s {prev.frames}",
                                 hint="remove one of the two chunks, or render ranges that do not overlap")
        if r.first > expected:
            raise RuntimeFailure(f"video frames {expected}-{r.first - 1} are in no chunk (the next is {c.manifest})",
                                 hint=f"render them: stagefight render --from DIR --frames {expected}-{r.first - 1}")
        expected = r.last + 1
    if expected < total:
        raise RuntimeFailure(f"video frames {expected}-{total - 1} are in no chunk (the last is {ordered[-1].manifest})",
                             hint=f"render them: stagefight render --from DIR --frames {expected}-{total - 1}")
    return ordered


def joined_name(chunks: list[Chunk]) -> str:
    source = chunks[0].info.get("source")
    return f"{safe_name(Path(source).stem) if source else 'scene'}.mp4"


def _concat_path(p: Path) -> str:
    return "file '" + str(p.resolve()).replace("'", "'\\''") + "'\n"


def _packets(exe: str, path: Path) -> int:
    """Video frames in ``path`` counted without decoding (stream copy to the null muxer)."""
    err = subprocess.run([exe, "-hide_banner", "-nostats", "-i", str(path), "-map", "0:v:0", "-c", "copy", "-f", "null",
                          "-"], capture_output=True, text=True).stderr
    counts = re.findall(r"frame=\s*(\d+)", err)
    return int(counts[-1]) if counts else -1


def join_chunks(chunks: list[Chunk], out_path: str | os.PathLike[str]) -> Path:
    """The checked chunks (``check_chunks``) joined into one MP4 at ``out_path`` by stream copy."""
    import imageio_ffmpeg

    exe = imageio_ffmpeg.get_ffmpeg_exe()
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, partial_name = tempfile.mkstemp(prefix=f".{out.stem}.", suffix=f".partial{out.suffix}", dir=out.parent)
    os.close(fd)
    partial = Path(partial_name)
    listing = partial.with_suffix(".txt")
    try:
        listing.write_text("".join(_concat_path(c.video) for c in chunks), encoding="utf-8")
        run = subprocess.run([exe, "-hide_banner", "-v", "error", "-y", "-f", "concat", "-safe", "0", "-i", str(listing),
                              "-map", "0:v:0", "-c", "copy", "-movflags", "+faststart", str(partial)],
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise RuntimeFailure(f"{out}: ffmpeg could not join the chunks: {run.stderr.strip()[-400:]}")
        want = int(chunks[0].info["video_frames"])
        got = _packets(exe, partial)
        if got != want:
            raise RuntimeFailure(f"{out}: the joined video has {got} frames, the chunks {want}")
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(partial, 0o666 & ~mask)
        os.replace(partial, out)
    finally:
        listing.unlink(missing_ok=True)
        partial.unlink(missing_ok=True)
    return out
