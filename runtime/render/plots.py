"""The report's figures with matplotlib's Agg canvas (no pyplot, no display): paths and action timelines.

* ``path_plot``: top-down floor plan, story axes (x right, y up): each
  character's travelled path from its root joint, its check points numbered,
  filled when reached and hollow with a cross when missed, moving props dashed.
* ``action_plot``: one row per character, its actions as bars coloured by
  category (forced responses hatched, cut actions end in a bar), hits landed
  (star) and taken (cross), check points reached (diamond) and planned (hollow).

Event convention: for a ``hit``, ``who`` struck and ``other`` was struck.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import Any

import numpy as np

from runtime.files import atomic_write_bytes
from runtime.timeline import Timeline

CATEGORY_COLOURS = {
    "attack": "#d1495b",
    "defence": "#2e86ab",
    "transition": "#a8adb4",
    "reaction": "#edae49",
}
OTHER_CATEGORY = "#7d5ba6"


def display_colour(c: tuple[float, float, float]) -> tuple[float, float, float]:
    """A story colour (linear RGB) as the video shows it."""
    return tuple(float(np.clip(v, 0, 1) ** (1 / 2.2)) for v in c)  # type: ignore[return-value]


def _figure(width: float, height: float) -> Any:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=110, layout="constrained")


def _save(fig: Any, path: str | os.PathLike[str]) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    atomic_write_bytes(path, buf.getvalue())
    return Path(path)


def path_plot(timeline: Timeline, path: str | os.PathLike[str]) -> Path:
    fig = _figure(7.5, 6.0)
    ax = fig.add_subplot()
    for p in timeline.props:
        if len(p.centres) > 1 and np.ptp(p.centres, axis=0).max() > 0.01:
            ax.plot(p.centres[:, 0], p.centres[:, 1], "--", color="#888888", lw=1.2, label=f"{p.name} (prop)")
    for c in timeline.characters:
        colour = display_colour(c.colour)
        if c.joints.size:
            floor = np.stack([c.joints[:, 0, 0], -c.joints[:, 0, 2]], 1)
            vis = c.visible.astype(bool) if len(c.visible) == len(floor) else np.ones(len(floor), bool)
            f = floor[vis] if vis.any() else floor
            ax.plot(f[:, 0], f[:, 1], "-", color=colour, lw=2.0, label=c.name)
            ax.plot(f[:1, 0], f[:1, 1], "o", color=colour, ms=5)
        for k, cp in enumerate(c.path):
            x, y = cp.position
            if cp.reached is not None:
                ax.plot([x], [y], "o", ms=11, color=colour, mec="black", mew=0.8)
            else:
                ax.plot([x], [y], "o", ms=11, mfc="white", mec=colour, mew=2.0)
                ax.plot([x], [y], "x", ms=7, color="black")
            ax.annotate(str(k + 1), (x, y), textcoords="offset points", xytext=(8, 6), fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, color="#dddddd", lw=0.6)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Paths against check points (filled: reached, crossed: missed)", fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize=8, framealpha=0.85)
    return _save(fig, path)


def action_plot(timeline: Timeline, path: str | os.PathLike[str]) -> Path:
    from matplotlib.patches import Patch

    chars = timeline.characters
    fig = _figure(10.0, max(1.6, 0.55 * len(chars) + 1.2))
    ax = fig.add_subplot()
    rows = {c.name: i for i, c in enumerate(chars)}
    used: set[str] = set()
    for c in chars:
        y = rows[c.name]
        for a in c.actions:
            colour = CATEGORY_COLOURS.get(a.category, OTHER_CATEGORY)
            used.add(a.category)
            ax.broken_barh([(a.start, max(a.end - a.start, 1e-3))], (y - 0.32, 0.64), facecolors=colour,
                           edgecolor="white", linewidth=0.6, hatch="///" if a.forced else None)
            if a.cut:
                ax.plot([a.end, a.end], [y - 0.38, y + 0.38], color="black", lw=1.4)
        for k, cp in enumerate(c.path):
            if cp.time is not None:
                ax.plot([cp.time], [y + 0.45], "D", mfc="white", mec="black", ms=5)
            if cp.reached is not None:
                ax.plot([cp.reached], [y + 0.45], "D", color="black", ms=5)
                ax.annotate(f"{k + 1}", (cp.reached, y + 0.45), textcoords="offset points", xytext=(3, 2), fontsize=7)
    for e in timeline.events:
        if e.kind != "hit":
            continue
        if e.who in rows:
            ax.plot([e.time], [rows[e.who]], "*", color="black", ms=10, mec="white", mew=0.6)
        if e.other in rows:
            ax.plot([e.time], [rows[e.other]], "X", color="black", ms=8, mec="white", mew=0.6)
    ax.set_yticks(range(len(chars)), [c.name for c in chars])
    ax.set_ylim(-0.7, len(chars) - 0.2)
    ax.invert_yaxis()
    ax.set_xlim(0, max(timeline.length, 1e-3))
    ax.set_xlabel("time (s)")
    ax.grid(True, axis="x", color="#dddddd", lw=0.6)
    from matplotlib.lines import Line2D

    handles: list[Any] = [Patch(facecolor=CATEGORY_COLOURS.get(k, OTHER_CATEGORY), label=k) for k in sorted(used)]
    handles += [Patch(facecolor="white", edgecolor="black", hatch="///", label="forced"),
                Line2D([], [], marker="*", color="black", ls="", label="hit landed"),
                Line2D([], [], marker="X", color="black", ls="", label="hit taken"),
                Line2D([], [], marker="D", color="black", ls="", label="check point reached"),
                Line2D([], [], marker="D", mfc="white", mec="black", ls="", label="check point planned")]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.28 if len(chars) < 4 else -0.12),
              ncol=5, fontsize=7, frameon=False)
    return _save(fig, path)
