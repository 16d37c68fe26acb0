"""Every number a story writes has a range (docs/language.md, "Ranges"): checked before resolving.

``check_ranges(story, diag)`` walks the parsed story and records a located error for a number
that is not finite (400 digits read as infinity), larger than ``MAX_NUMBER``, a floor point
farther than ``MAX_COORDINATE`` from the origin on either axis, a time past ``MAX_TIME``, a
``Length`` outside ``MIN_LENGTH``..``MAX_LENGTH`` or a ``Seed`` above ``MAX_SEED``.  The driver
stops after these errors, so no later stage ever computes with such a number.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Iterator

from dsl import ast

from .diagnostics import Diagnostics

MAX_LENGTH = 3600.0
"""A story's Length at most, in seconds (one hour).  Ours: planning runs at about real time, and the
issue-16 hostile test saw ``Length: 10^20 minutes`` pass check and then plan hang without a word."""
MIN_LENGTH = 0.1
"""A story's Length at least, in seconds: three video frames at 30 fps.  Ours: a 0.001 s story
planned and then failed in the renderer's exports; 0.1 s renders (measured)."""
MAX_TIME = MAX_LENGTH
"""Any time a story writes (check points, requirements, props, ``From 0:20``), at most: a time past
the Length is only a warning, but past the longest Length there is nothing to warn about."""
MAX_SEED = 2**32 - 1
"""A Seed at most: ours; every seed up to it is exact in the compiled JSON (a float holds whole
numbers to 2^53; the hostile test saw a 30-digit seed silently rounded)."""
MAX_COORDINATE = 10_000.0
"""A floor point's x and y at most, in metres (10 km either way): ours; the planner's grid and the
renderer's camera work far inside this."""
MAX_NUMBER = 1e9
"""Any other number (weights, distances, speeds, angles, counts), at most in size: ours; the paper's
largest weight is 10^5."""


def _nodes(node: Any) -> Iterator[Any]:
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        yield node
        for f in dataclasses.fields(node):
            if f.name != "span":
                yield from _nodes(getattr(node, f.name))
    elif isinstance(node, tuple | list):
        for item in node:
            yield from _nodes(item)


def _shown(value: float, text: str | None = None) -> str:
    if text is not None and len(text) > 24:
        return f"{text[:12]}... ({len(text)} characters)"
    if text is not None:
        return text
    return "a number too large to read" if not math.isfinite(value) else f"{value:g}"


def check_ranges(story: ast.Story, diag: Diagnostics) -> None:
    """Record an error for every number of ``story`` out of its range (module docstring)."""
    length_times = {id(e.value) for e in story.title_page if e.key == "length"}
    seeds = {id(e.value) for e in story.title_page if e.key == "seed"}
    for node in _nodes(story):
        span = getattr(node, "span", None)
        if span is None:
            continue
        if isinstance(node, ast.Point):
            if not all(math.isfinite(v) and abs(v) <= MAX_COORDINATE for v in (node.x, node.y)):
                diag.error(f"the point ({_shown(node.x)}, {_shown(node.y)}) is too far: x and y are "
                           f"at most {MAX_COORDINATE:g} m either way", node)
        elif isinstance(node, ast.Time):
            if id(node) in length_times:
                if not (math.isfinite(node.seconds) and MIN_LENGTH <= node.seconds <= MAX_LENGTH) \
                        and node.seconds > 0:  # 0 and below: the resolver's "more than 0 s"
                    diag.error(f"the story's Length is {MIN_LENGTH:g} s to {MAX_LENGTH / 60:g} minutes, "
                               f"not {_shown(node.seconds)}" + (" s" if math.isfinite(node.seconds) else ""), node,
                               hint="a long story is several stories")
            elif not (math.isfinite(node.seconds) and node.seconds <= MAX_TIME):
                diag.error(f"the time {_shown(node.seconds)}{' s' if math.isfinite(node.seconds) else ''} is past the longest story "
                           f"({MAX_TIME / 60:g} minutes)", node)
        elif isinstance(node, ast.Number):
            if id(node) in seeds:
                if not node.text.isdigit() or len(node.text) > 20 or int(node.text) > MAX_SEED:
                    diag.error(f"a seed is a whole number from 0 to {MAX_SEED}, not {_shown(node.value, node.text)}",
                               node)
            elif not (math.isfinite(node.value) and abs(node.value) <= MAX_NUMBER):
                diag.error(f"the number {_shown(node.value, node.text)} is out of range (at most {MAX_NUMBER:g})",
                           node)
        else:
            for f in dataclasses.fields(node):
                value = getattr(node, f.name)
                if isinstance(value, float) and not (math.isfinite(value) and abs(value) <= MAX_NUMBER):
                    diag.error(f"the number {_shown(value)} is out of range (at most {MAX_NUMBER:g})", node)
                    break


__all__ = ["MAX_COORDINATE", "MAX_LENGTH", "MAX_NUMBER", "MAX_SEED", "MAX_TIME", "MIN_LENGTH", "check_ranges"]
