"""Text on frames without a GUI or network fonts: FreeType through matplotlib, composited in numpy.

The glyphs come from DejaVu Sans, which matplotlib ships; ``TextRenderer``
turns a string into an alpha mask (cached), and ``Caption`` lays the scene
heading and the time code over the bottom of each frame on a translucent band.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from runtime.timeline import Timeline


class TextRenderer:
    """Alpha masks of strings at a pixel size, with their baseline."""

    def __init__(self, family: str = "DejaVu Sans") -> None:
        from matplotlib import font_manager

        self.path = font_manager.findfont(family, fallback_to_default=True)
        self._font = None
        self._cache: dict[tuple[str, int], tuple[np.ndarray, int]] = {}

    def mask(self, text: str, px: int) -> tuple[np.ndarray, int]:
        """(alpha (h, w) float32 in 0..1, pixels from the mask's top down to the baseline)."""
        key = (text, px)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        from matplotlib import ft2font

        if self._font is None:
            self._font = ft2font.FT2Font(self.path)
        font = self._font
        font.set_size(px, 72)
        font.set_text(text, 0.0, flags=ft2font.LoadFlags.FORCE_AUTOHINT)
        font.draw_glyphs_to_bitmap(antialiased=True)
        img = np.asarray(font.get_image(), np.float32) / 255.0
        baseline = img.shape[0] - int(round(font.get_descent() / 64))
        if len(self._cache) > 512:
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
        self.px = max(9, int(round(height / 30)))
        self.band = int(round(self.px * 1.9))
        self.text = shared_text()
        self.total = time_code(timeline.length)

    def apply(self, frame: np.ndarray, t: float) -> np.ndarray:
        """Draw on ``frame`` (in place) for time ``t``; returns it."""
        H, W = frame.shape[:2]
        y0 = H - self.band
        shade(frame, 0, y0, W, H, 0.55)
        margin = self.px
        baseline = y0 + int(round(self.band * 0.68))
        scene = self.timeline.scene_at(t)
        heading = scene.heading if scene is not None else self.timeline.title
        clock = f"{time_code(t)} / {self.total}"
        right, rb = self.text.mask(clock, self.px)
        left, lb = self.text.mask(heading, self.px)
        room = W - right.shape[1] - 3 * margin
        if room > 0:  # the heading gives way to the time code on narrow frames
            composite(frame, left[:, :room], margin, baseline - lb, (1.0, 1.0, 1.0))
        composite(frame, right, W - margin - right.shape[1], baseline - rb, (0.85, 0.88, 0.95))
        return frame
