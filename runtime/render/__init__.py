"""runtime.render: the planned scene drawn offscreen to video, with a report and exports.

Front door: ``render_timeline(timeline, out_dir, ...) -> RenderResult``.  Nothing
heavy happens at import: OpenGL, ffmpeg and matplotlib load inside the
functions that use them (``runtime.render.gl`` chooses the GL platform first).
"""

from __future__ import annotations

from .pipeline import DEFAULT_SIZE, RenderResult, parse_size, render_timeline

__all__ = ["DEFAULT_SIZE", "RenderResult", "parse_size", "render_timeline"]
