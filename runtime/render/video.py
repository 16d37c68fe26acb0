"""Writing pictures: the H.264 MP4 (temporary file renamed at the end), PNGs, the contact sheet, progress.

The video goes through imageio-ffmpeg's bundled ffmpeg (no system ffmpeg):
libx264, yuv420p, ``+faststart`` so browsers start playing before the end
arrives.  Sizes are even (yuv420p needs it) and passed with
``macro_block_size=2``, so 640x360 stays 640x360 (imageio's default of 16
would pad it to 368).  An interrupted render leaves no broken video: frames
go to ``.NAME.XXXXXXXX.partial.mp4`` (a name of this writer's own, so two renders into one folder
never write one file), renamed when ffmpeg has finished.
"""

from __future__ import annotations

import io
import os
import tempfile
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from runtime.errors import RuntimeFailure
from runtime.files import atomic_write_bytes

from .caption import composite, shared_text, time_code


class VideoWriter:
    """An MP4 being written; ``close()`` renames it into place, ``abort()`` removes it."""

    def __init__(self, path: str | os.PathLike[str], size: tuple[int, int], fps: float, *, crf: int = 20) -> None:
        import imageio_ffmpeg

        self.path = Path(path)
        self.size = size
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, partial = tempfile.mkstemp(prefix=f".{self.path.stem}.", suffix=f".partial{self.path.suffix}",
                                       dir=self.path.parent)
        os.close(fd)  # ffmpeg writes over it (-y)
        self.partial = Path(partial)
        try:
            mask = os.umask(0)
            os.umask(mask)
            os.chmod(self.partial, 0o666 & ~mask)  # mkstemp makes 0600; the video gets the usual mode
            self._gen: Any = imageio_ffmpeg.write_frames(
                str(self.partial), size, fps=float(fps), codec="libx264", pix_fmt_in="rgb24", pix_fmt_out="yuv420p",
                quality=None, macro_block_size=2, ffmpeg_log_level="error",
                output_params=["-crf", str(crf), "-preset", "superfast", "-movflags", "+faststart"],
            )
            self._gen.send(None)
        except BaseException:
            self.partial.unlink(missing_ok=True)
            raise
        self.frames = 0

    def write(self, frame: np.ndarray) -> None:
        if frame.shape != (self.size[1], self.size[0], 3):
            raise ValueError(f"frame is {frame.shape}, video is {self.size[0]}x{self.size[1]}")
        self._gen.send(np.ascontiguousarray(frame))
        self.frames += 1

    def close(self) -> Path:
        try:
            self._gen.close()
        except Exception as e:  # ffmpeg died: say so in the user's words
            self.abort()
            raise RuntimeFailure(f"{self.path}: ffmpeg could not write the video: {e}") from e
        os.replace(self.partial, self.path)
        return self.path

    def abort(self) -> None:
        try:
            self._gen.close()
        except Exception:
            pass
        try:
            self.partial.unlink()
        except FileNotFoundError:
            pass

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None, tb: TracebackType | None) -> None:
        if kind is not None:
            self.abort()


def png_bytes(image: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(buf, format="PNG", optimize=False)
    return buf.getvalue()


def write_png(path: str | os.PathLike[str], image: np.ndarray) -> Path:
    atomic_write_bytes(path, png_bytes(image))
    return Path(path)


def contact_sheet(frames: list[tuple[float, np.ndarray]], columns: int = 4, thumb_width: int = 320) -> np.ndarray:
    """A grid of frames across the scene, each labelled with its time code."""
    from PIL import Image

    if not frames:
        return np.zeros((8, 8, 3), np.uint8)
    h0, w0 = frames[0][1].shape[:2]
    tw = min(thumb_width, w0)
    th = max(2, int(round(h0 * tw / w0)))
    gap, label = 6, max(12, th // 9)
    rows = int(np.ceil(len(frames) / columns))
    cols = min(columns, len(frames))
    sheet = np.full((rows * (th + label + gap) + gap, cols * (tw + gap) + gap, 3), 24, np.uint8)
    text = shared_text()
    for n, (t, img) in enumerate(frames):
        r, c = divmod(n, columns)
        x, y = gap + c * (tw + gap), gap + r * (th + label + gap)
        thumb = np.asarray(Image.fromarray(img).resize((tw, th), Image.Resampling.BILINEAR))
        sheet[y:y + th, x:x + tw] = thumb
        mask, base = text.mask(time_code(t), max(9, int(label * 0.75)))
        composite(sheet, mask, x + 2, y + th + int(label * 0.85) - base, (0.9, 0.9, 0.9))
    return sheet

