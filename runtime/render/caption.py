"""Text on frames without a GUI or network fonts: FreeType through Pillow, composited in numpy.

The glyphs come from DejaVu Sans, which matplotlib ships in its data folder
(so it is there wherever the renderer's dependencies are installed); Pillow's
``ImageFont`` rasterises a string into an alpha mask (cached) with its basic
layout, which is always built in, so the pixels do not depend on whether
libraqm is installed.  ``Caption`` lays the scene heading and the time code
over the bottom of each frame on a translucent band.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from runtime.timeline import Timeline

if TYPE_CHECKING:
    from PIL.ImageFont import FreeTypeFont

FONT_FILE = "fonts/ttf/DejaVuSans.ttf"
"""The caption font, relative to matplotlib's data folder (``matplotlib.get_data_path()``)."""
MASK_CACHE = 512
"""Masks kept before the cache is emptied (a heading and a time code per distinct frame time)."""
LINES_PER_FRAME = 30
"""The caption's text is a thirtieth of the frame's height ..."""
SMALLEST_PX = 9
"""... but never smaller than this many pixels (below it the digits stop reading)."""
BAND = 1.9
"""The band is this many times the text size high ..."""
BASELINE = 0.68
"""... with the baseline this fraction of the way down it ..."""
SHADE = 0.55
"""... and darkens the frame behind it by this much."""
HEADING_COLOUR = (1.0, 1.0, 1.0)
CLOCK_COLOUR = (0.85, 0.88, 0.95)
"""The heading in white, the time code a cooler grey."""


def font_path() -> Path:
    """DejaVu Sans as matplotlib ships it."""
    import matplotlib  # lazy: only its data folder is needed, and only when a caption is drawn

    return Path(matplotlib.get_data_path()) / FONT_FILE


class TextRenderer:
    """Alpha masks of strings at a pixel size, with their baseline."""

    def __init__(self, path: Path | None = None) -> None:
        self.path = path if path is not None else font_path()
        self._fonts: dict[int, FreeTypeFont] = {}
        self._cache: dict[tuple[str, int], tuple[np.ndarray, int]] = {}

    def _font(self, px: int) -> FreeTypeFont:
        # lazy, as everywhere in the renderer: the report imports this module
        from PIL import ImageFont

        font = self._fonts.get(px)
        if font is None:
            font = ImageFont.truetype(str(self.path), px, layout_engine=ImageFont.Layout.BASIC)
            self._fonts[px] = font
        return font

    def mask(self, text: str, px: int) -> tuple[np.ndarray, int]:
        """(alpha (h, w) float32 in 0..1, pixels from the mask's top down to the baseline).

        The mask is the ink's bounding box (from the tallest glyph's top to the lowest descender)."""
        key = (text, px)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        from PIL import Image, ImageDraw

        font = self._font(px)
        left, top, right, bottom = font.getbbox(text, anchor="ls")  # relative to the left end of the baseline
        image = Image.new("L", (max(right - left, 0), max(bottom - top, 0)))
        ImageDraw.Draw(image).text((-left, -top), text, fill=255, font=font, anchor="ls")
        img = np.asarray(image, np.float32) / 255.0
        baseline = -top
        if len(self._cache) > MASK_CACHE:
            self._cache.clear()
        self._cache[key] = (img, baseline)
        return img, baseline

    def width(self, text: str, px: int) -> int:
        return self.mask(text, px)[0].shape[1]


def composite(frame: np.ndarray, alpha: np.ndarray, x: int, y: int, colour: tuple[float, float, float]) -> None:
    """Blend ``colour`` into ``frame`` (uint8 RGB) through ``alpha`` with its top-left at (x, y), clipped."""
    h, w = alpha.shape
    H, W = frame.shape[:2]
    x0, y0, x1, y1 = max(x, 0), max(y, 0), min(x + w, W), min(y + h, H)
    if x0 >= x1 or y0 >= y1:
        return
    a = alpha[y0 - y:y1 - y, x0 - x:x1 - x, None]
    region = frame[y0:y1, x0:x1].astype(np.float32)
    region += (np.asarray(colour, np.float32) * 255.0 - region) * a
    frame[y0:y1, x0:x1] = np.clip(region + 0.5, 0, 255).astype(np.uint8)


def shade(frame: np.ndarray, x0: int, y0: int, x1: int, y1: int, amount: float) -> None:
    """Darken a rectangle of ``frame`` by ``amount`` (0..1)."""
    region = frame[max(y0, 0):y1, max(x0, 0):x1]
    region[...] = (region.astype(np.uint16) * int(round((1 - amount) * 256)) >> 8).astype(np.uint8)


def time_code(seconds: float) -> str:
    """``m:ss.cc``."""
    cs = int(round(max(seconds, 0.0) * 100))
    return f"{cs // 6000}:{cs // 100 % 60:02d}.{cs % 100:02d}"


@lru_cache(maxsize=1)
def shared_text() -> TextRenderer:
    return TextRenderer()


class Caption:
    """The bottom band of a frame: scene heading on the left, time code on the right."""

    def __init__(self, timeline: Timeline, width: int, height: int) -> None:
        self.timeline = timeline
        self.width, self.height = width, height
        self.px = max(SMALLEST_PX, int(round(height / LINES_PER_FRAME)))
        self.band = int(round(self.px * BAND))
        self.text = shared_text()
        self.total = time_code(timeline.length)

    def apply(self, frame: np.ndarray, t: float) -> np.ndarray:
        """Draw on ``frame`` (in place) for time ``t``; returns it."""
        H, W = frame.shape[:2]
        y0 = H - self.band
        shade(frame, 0, y0, W, H, SHADE)
        margin = self.px
        baseline = y0 + int(round(self.band * BASELINE))
        scene = self.timeline.scene_at(t)
        heading = scene.heading if scene is not None else self.timeline.title
        clock = f"{time_code(t)} / {self.total}"
        right, rb = self.text.mask(clock, self.px)
        left, lb = self.text.mask(heading, self.px)
        room = W - right.shape[1] - 3 * margin
        if room > 0:  # the heading gives way to the time code on narrow frames
            composite(frame, left[:, :room], margin, baseline - lb, HEADING_COLOUR)
        composite(frame, right, W - margin - right.shape[1], baseline - rb, CLOCK_COLOUR)
        return frame
