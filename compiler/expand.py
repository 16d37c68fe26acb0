"""Resolve, continued: a CROWD block becomes pairs of characters on its layout.

Pair i is ``NAME_RED_0i`` and ``NAME_BLUE_0i`` (red: the first style and
intelligence, blue: the second), standing on either side of the pair's anchor
as far apart as their styles' mean preferred distance, facing each other, and
fighting (or chasing, when a side's style catches) from the crowd's entrance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from dsl import ast
from dsl.errors import DuplicateNameError

from . import constants as C
from . import crowds as geometry
from .compiled import q, qp
from .diagnostics import fail
from .directions import Member, Opposition

if TYPE_CHECKING:
    from .resolve import _Resolver


@dataclass(frozen=True)
class Crowd:
    """A crowd's layout and its pairs, for beats that address it."""

    name: str
    shape: geometry.Shape
    anchors: tuple[geometry.Anchor, ...]
    pairs: tuple[tuple[str, str], ...]
    """(red, blue) names, per pair."""


def expand_crowd(r: "_Resolver", cd: ast.CrowdDef) -> None:
    """Define the crowd and make its characters, their pair oppositions and its geometry."""
    name = cd.name.text
    r.define(cd.name, "crowd")
    r.broken.add(name)
    if not cd.pairs:
        fail(f"CROWD {name} needs a line saying who is in it", cd,
             hint="for example: 12 pairs of boxers, infighter against outboxer, intelligence 3")
    if not cd.layouts:
        fail(f"CROWD {name} needs a layout", cd,
             hint="for example: on a spiral around (0, 0) from 2 m to 12 m")
    if len(cd.pairs) > 1:
        fail(f"CROWD {name} says twice who is in it", cd.pairs[1])
    if len(cd.layouts) > 1:
        fail(f"CROWD {name} has two layouts", cd.layouts[1])
    spec, layout = cd.pairs[0], cd.layouts[0]
    count = spec.count.value
    if count != int(count) or not 1 <= count <= C.MAX_CROWD_PAIRS:
        fail(f"a crowd has from 1 to {C.MAX_CROWD_PAIRS} pairs, not {spec.count.text}", spec.count)
    count = int(count)
    library = r.library(spec.performers)
    info = r.info(library, spec.performers)
    if not spec.styles:
        default = C.LIBRARY_DEFAULT_STYLES.get(library)
        if default is None:
            fail(f"CROWD {name} needs styles, for example: chaser against runaway", spec)
        red_style = blue_style = r.styles[default]
    else:
        red_style = r.style_of(spec.styles[0])
        blue_style = r.style_of(spec.styles[-1])
    smart = [r.intelligence(n) for n in spec.intelligence] or [C.DEFAULT_INTELLIGENCE]
    enters = q(spec.enters.seconds) if spec.enters else 0.0
    shape = _shape(layout, count)
    anchors = geometry.anchors(shape, count)
    spacing = (red_style.competitive.r_d + blue_style.competitive.r_d) / 2
    width = max(2, len(str(count)))
    pairs = []
    for i, anchor in enumerate(anchors):
        red_name, blue_name = f"{name}_RED_{i + 1:0{width}d}", f"{name}_BLUE_{i + 1:0{width}d}"
        for n in (red_name, blue_name):
            if n in r.defined:
                fail(f"CROWD {name} makes a character {n}, but that name is taken", cd.name,
                     kind=DuplicateNameError, hint=f"defined on line {r.defined[n][1].line}")
        red_at, blue_at = geometry.pair_positions(anchor, spacing)
        for n, side, at, style, iq, partner in (
            (red_name, "red", red_at, red_style, smart[0], blue_name),
            (blue_name, "blue", blue_at, blue_style, smart[-1], red_name),
        ):
            r.members[n] = Member(
                name=n, span=cd.name.span, library=library, info=info, style=style, intelligence=iq,
                start=qp(at), facing=None, facing_target=partner, enters=enters, colour_name=side,
                team=None, crowd=name, side=side, pair=i,  # type: ignore[arg-type]
            )
            r.defined[n] = ("character", cd.name.span)
        pairs.append((red_name, blue_name))
        if blue_style.competitive.w_catch > 0 and red_style.competitive.w_catch <= 0:
            r.crowd_oppositions.append(Opposition(blue_name, red_name, "chases", enters, cd.name.span))
        else:
            role = "chases" if red_style.competitive.w_catch > 0 else "fights"
            r.crowd_oppositions.append(Opposition(red_name, blue_name, role, enters, cd.name.span))
    r.crowds[name] = Crowd(name, shape, tuple(anchors), tuple(pairs))
    r.broken.discard(name)
    _check_crowding(r, name, layout)

def _shape(layout: ast.Layout, count: int) -> geometry.Shape:
    if isinstance(layout, ast.SpiralLayout):
        if layout.outer.metres < layout.inner.metres:
            fail("the spiral must grow outward: from the smaller radius to the larger", layout.outer)
        return geometry.Spiral((layout.center.x, layout.center.y), layout.inner.metres, layout.outer.metres)
    if isinstance(layout, ast.CircleLayout):
        if layout.radius.metres <= 0:
            fail("the circle's radius must be more than 0 m", layout.radius)
        return geometry.Circle((layout.center.x, layout.center.y), layout.radius.metres)
    cols, rows = layout.columns.value, layout.rows.value
    for n in (layout.columns, layout.rows):
        if n.value != int(n.value) or n.value < 1:
            fail(f"a grid has whole numbers of columns and rows, not {n.text}", n)
    if cols * rows < count:
        fail(f"a grid of {int(cols)} by {int(rows)} has room for {int(cols * rows)} pairs, not {count}", layout)
    center = (layout.center.x, layout.center.y) if layout.center else (0.0, 0.0)
    return geometry.Grid(center, int(cols), int(rows), layout.spacing.metres)

def _check_crowding(r: "_Resolver", crowd: str, layout: ast.Layout) -> None:
    members = [m for m in r.members.values() if m.crowd == crowd]
    if len(members) > 400:
        return  # too many to compare pairwise quickly; the layout's spacing is the animator's call
    closest = math.inf
    for i, a in enumerate(members):
        for b in members[i + 1:]:
            if a.pair != b.pair:
                closest = min(closest, math.dist(a.start, b.start))
    if closest < C.CROWD_MIN_GAP:
        r.diag.warn(f"fighters of different pairs of {crowd} start {closest:.2f} m apart; they may collide",
                       layout, hint="spread the layout out or use fewer pairs")
