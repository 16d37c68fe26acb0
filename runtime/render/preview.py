"""Contact sheets of a motion library's actions, to check the analyzer's cut and labels by eye (issue 12).

``contact_sheet`` draws one action as a PNG with matplotlib's Agg canvas (no pyplot, no display): a row
of stick figures seen from the side (the action frame's forward ``u`` to the right, up ``h``) at evenly
spaced times from the action's first frame to its last, each over the floor line, with the body's path
on the floor seen from above beneath them; the striking part is drawn red over an attack's active
frames.  The title says the action's name, kind (category), tags, its session and frames, its times
in the session and its length; an attack adds its striking part, targets, directions and impact speed.

It is handed motion data (``MotionLibrary``): like the rest of the renderer it never loads, builds or
analyses a library (``runtime/commands/motions.py`` does, then calls ``contact_sheets``).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from runtime.motion.library import ActionInfo, MotionLibrary

from .plots import CATEGORY_COLOURS, OTHER_CATEGORY, _figure, _save

__all__ = ["PANELS", "contact_sheet", "contact_sheets", "sheet_name"]

PANELS = 8
"""Stick figures per sheet (ours: eight show a jab's wind-up, extension and return at 60 fps)."""
ACTIVE_COLOUR = "#d1495b"
"""The striking part over an attack's active frames."""
BODY_COLOUR = "#333333"


def sheet_name(action: ActionInfo) -> str:
    """The PNG file an action's sheet is written to."""
    return f"{action.name}.png"


def _span(action: ActionInfo, fps: float) -> str:
    where, _, span = action.source.rpartition(":")
    lo, _, hi = span.partition("-")
    if where and lo.isdigit() and hi.isdigit():
        return f"{where} frames {lo}-{hi} ({int(lo) / fps:.2f}-{int(hi) / fps:.2f} s)"
    return action.source or "session frames not recorded"


def contact_sheet(lib: MotionLibrary, action: ActionInfo, path: str | os.PathLike[str], *,
                  panels: int = PANELS) -> Path:
    """Draw one action's contact sheet to ``path`` (module docstring)."""
    rows = lib.rows(action.index)
    caps = np.asarray(lib.capsules[rows], dtype=float)  # (F, P, 2, 3): u, v, h
    F = len(caps)
    picks = np.unique(np.round(np.linspace(0, F - 1, min(panels, F))).astype(int))
    names = lib.part_names
    strike = names.index(action.attack.striking_part) if (
        action.attack is not None and action.attack.striking_part in names) else None
    active = action.attack.active if action.attack is not None else None
    lo = caps[..., 0].min() - 0.3
    hi = caps[..., 0].max() + 0.3
    top = max(float(caps[..., 2].max()) + 0.1, 1.0)
    width = max(2.2 * len(picks), 8.0)
    fig = _figure(width, 4.6)
    grid = fig.add_gridspec(2, len(picks), height_ratios=(3.2, 1.0))
    colour = CATEGORY_COLOURS.get(action.category, OTHER_CATEGORY)
    for k, f in enumerate(picks):
        ax = fig.add_subplot(grid[0, k])
        ax.axhline(0.0, color="#999999", lw=1)
        on = active is not None and active[0] <= f <= active[1]
        for p in range(len(names)):
            seg = caps[f, p]
            red = on and p == strike
            ax.plot(seg[:, 0], seg[:, 2], "-", lw=3.0 if red else 1.8,
                    color=ACTIVE_COLOUR if red else BODY_COLOUR, solid_capstyle="round")
        ax.set_xlim(lo, hi)
        ax.set_ylim(-0.05, top)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"{f / lib.fps:.2f} s" + (" *" if on else ""), fontsize=8)
        for side in ax.spines.values():
            side.set_color(colour)
    floor = fig.add_subplot(grid[1, :])
    root = np.asarray(lib.root[rows], dtype=float)
    floor.plot(root[:, 0], root[:, 1], "-", color=colour, lw=1.5)
    floor.plot(root[picks, 0], root[picks, 1], "o", color=colour, ms=4)
    for f in picks:
        floor.arrow(root[f, 0], root[f, 1], 0.15 * np.cos(root[f, 2]), 0.15 * np.sin(root[f, 2]),
                    width=0.002, head_width=0.03, head_length=0.04, color=BODY_COLOUR, length_includes_head=True)
    floor.set_aspect("equal", adjustable="datalim")
    floor.set_xlabel("forward u, m (the action frame; arrows: facing)", fontsize=8)
    floor.set_ylabel("left v, m", fontsize=8)
    floor.tick_params(labelsize=7)
    title = (f"{action.name}: {action.category}, tags {' '.join(action.tags)}; "
             f"{_span(action, lib.fps)}, {(F - 1) / lib.fps:.2f} s")
    att = action.attack
    if att is not None:
        title += (f"\nstrikes with {att.striking_part} at {', '.join(att.targets) or '-'}, "
                  f"{', '.join(att.directions) or '-'}, {att.impact_speed:.1f} m/s; "
                  f"active {att.active[0] / lib.fps:.2f}-{att.active[1] / lib.fps:.2f} s (*)")
    fig.suptitle(title, fontsize=9)
    return _save(fig, path)


def contact_sheets(lib: MotionLibrary, actions: Sequence[ActionInfo], folder: str | os.PathLike[str], *,
                   panels: int = PANELS, progress: Callable[[int, int], None] | None = None) -> list[Path]:
    """One sheet per action in ``folder`` (which exists), named ``sheet_name``."""
    out = []
    for i, a in enumerate(actions):
        out.append(contact_sheet(lib, a, Path(folder) / sheet_name(a), panels=panels))
        if progress is not None:
            progress(i + 1, len(actions))
    return out
