"""Turns lark's parse trees of single lines into the typed AST of ``dsl.ast``.

This is the only place that reads lark trees.  Each logical line is parsed on
its own from a slice of the file, so positions inside the tree are offsets into
that slice; the ``Locator`` turns them back into lines and columns of the file.
Problems that the grammar accepts but the language does not (a time without a
unit, a negative distance, a field given twice) are raised here as
``StorySyntaxError`` at the offending words.
"""

from __future__ import annotations

import bisect
from typing import Any, Literal, Sequence

from lark import Token, Transformer, v_args

from . import ast
from .errors import Span, StorySyntaxError


class Locator:
    """Offsets in the (normalised) text of a file -> ``Span``s of 1-based lines and columns."""

    def __init__(self, text: str, filename: str) -> None:
        self.text = text
        self.filename = filename
        self._starts = [0]
        pos = text.find("\n")
        while pos >= 0:
            self._starts.append(pos + 1)
            pos = text.find("\n", pos + 1)

    def line_column(self, offset: int) -> tuple[int, int]:
        i = bisect.bisect_right(self._starts, offset) - 1
        return i + 1, offset - self._starts[i] + 1

    def span(self, start: int, end: int) -> Span:
        line, column = self.line_column(start)
        end_line, end_column = self.line_column(max(start, end))
        return Span(line, column, end_line, end_column, self.filename)


def _fail(message: str, span: Span, hint: str | None = None) -> StorySyntaxError:
    return StorySyntaxError(message, span=span, hint=hint)


_ORDINAL_WORDS = {
    "first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5,
    "sixth": 6, "seventh": 7, "eighth": 8, "ninth": 9, "tenth": 10,
}

_DIRECTIONS = {
    "inward": "inward", "inwards": "inward", "outward": "outward", "outwards": "outward",
    "clockwise": "clockwise", "counterclockwise": "counter-clockwise",
    "counter-clockwise": "counter-clockwise", "anticlockwise": "counter-clockwise",
    "anti-clockwise": "counter-clockwise",
}


@v_args(meta=True)
class StoryTransformer(Transformer):  # type: ignore[type-arg]
    """One instance per file; ``base`` is set to the slice's offset before each line."""

    def __init__(self, locator: Locator) -> None:
        super().__init__(visit_tokens=False)
        self.locator = locator
        self.base = 0

    # ---- positions --------------------------------------------------

    def _span(self, meta: Any) -> Span:
        return self.locator.span(self.base + meta.start_pos, self.base + meta.end_pos)

    def _tspan(self, token: Token) -> Span:
        start = token.start_pos or 0
        end = token.end_pos if token.end_pos is not None else start + len(token)
        return self.locator.span(self.base + start, self.base + end)

    # ---- values -----------------------------------------------------

    def _float(self, token: Token) -> float:
        return float(str(token))

    def _non_negative(self, token: Token, what: str) -> float:
        value = self._float(token)
        if value < 0:
            raise _fail(f"{what} cannot be negative", self._tspan(token))
        return value

    def number(self, meta: Any, children: Sequence[Token]) -> ast.Number:
        (tok,) = children
        return ast.Number(self._float(tok), str(tok), span=self._span(meta))

    def point(self, meta: Any, children: Sequence[Token]) -> ast.Point:
        x, y = children
        return ast.Point(self._float(x), self._float(y), span=self._span(meta))

    def clock_time(self, meta: Any, children: Sequence[Token]) -> ast.Time:
        (tok,) = children
        minutes, seconds = str(tok).split(":")
        if float(seconds) >= 60:
            raise _fail(f'"{tok}" has {seconds} seconds; a minute has 60', self._tspan(tok),
                        hint=f'write "{int(minutes) + int(float(seconds)) // 60}:{int(float(seconds)) % 60:02d}"')
        return ast.Time(float(minutes) * 60 + float(seconds), span=self._span(meta))

    def seconds_time(self, meta: Any, children: Sequence[Token]) -> ast.Time:
        (tok,) = children
        return ast.Time(self._non_negative(tok, "a time"), span=self._span(meta))

    def minutes_time(self, meta: Any, children: Sequence[Token]) -> ast.Time:
        (tok,) = children
        return ast.Time(60 * self._non_negative(tok, "a time"), span=self._span(meta))

    def bare_time(self, meta: Any, children: Sequence[Token]) -> ast.Time:
        (tok,) = children
        raise _fail(f'"{tok}" needs a unit to be a time', self._tspan(tok),
                    hint=f'write a time like "{tok}s" or "0:{str(tok).zfill(2)}"')

    def metres(self, meta: Any, children: Sequence[Token]) -> ast.Distance:
        (tok,) = children
        return ast.Distance(self._non_negative(tok, "a distance"), span=self._span(meta))

    def centimetres(self, meta: Any, children: Sequence[Token]) -> ast.Distance:
        (tok,) = children
        return ast.Distance(self._non_negative(tok, "a distance") / 100.0, span=self._span(meta))

    def bare_distance(self, meta: Any, children: Sequence[Token]) -> ast.Distance:
        (tok,) = children
        raise _fail(f'"{tok}" needs a unit to be a distance', self._tspan(tok),
                    hint=f'write a distance like "{tok} m" or "{tok} cm"')

    def degrees(self, meta: Any, children: Sequence[Token]) -> ast.Angle:
        (tok,) = children
        return ast.Angle(self._float(tok), span=self._span(meta))

    def bare_angle(self, meta: Any, children: Sequence[Token]) -> ast.Angle:
        (tok,) = children
        raise _fail(f'"{tok}" needs a unit to be an angle', self._tspan(tok),
                    hint=f'write an angle like "{tok} deg"')

    def metres_per_second(self, meta: Any, children: Sequence[Token]) -> ast.Speed:
        (tok,) = children
        return ast.Speed(self._non_negative(tok, "a speed"), span=self._span(meta))

    def bare_speed(self, meta: Any, children: Sequence[Token]) -> ast.Speed:
        (tok,) = children
        raise _fail(f'"{tok}" needs a unit to be a speed', self._tspan(tok),
                    hint=f'write a speed like "{tok} m/s"')

    def _name(self, tok: Token) -> ast.Name:
        return ast.Name(str(tok), span=self._tspan(tok))

    def _word(self, tok: Token) -> ast.Word:
        return ast.Word(str(tok), span=self._tspan(tok))

    # ---- title page -------------------------------------------------

    def title_text(self, meta: Any, children: Sequence[Token]) -> ast.Text:
        (tok,) = children
        return ast.Text(str(tok).strip(), span=self._tspan(tok))

    def seed_value(self, meta: Any, children: Sequence[Token]) -> ast.Number:
        (tok,) = children
        value = self._float(tok)
        if not value.is_integer() or value < 0 or "." in str(tok):
            raise _fail(f'a seed is a whole number, 0 or more, not "{tok}"', self._tspan(tok))
        return ast.Number(value, str(tok), span=self._tspan(tok))

    def length_value(self, meta: Any, children: Sequence[ast.Time]) -> ast.Time:
        (time,) = children
        return time

    def frame_rate_value(self, meta: Any, children: Sequence[Token]) -> ast.Number:
        tok = children[0]
        return ast.Number(self._float(tok), str(tok), span=self._tspan(tok))

    def motions_value(self, meta: Any, children: Sequence[Token]) -> ast.Word:
        (tok,) = children
        return self._word(tok)

    # ---- STYLE ------------------------------------------------------

    def style_header(self, meta: Any, children: Sequence[Token]) -> ast.StyleDef:
        name = self._word(children[0])
        like = self._word(children[1]) if len(children) > 1 else None
        return ast.StyleDef(name, like, (), span=self._span(meta))

    def opponent(self, meta: Any, children: Sequence[Any]) -> None:
        return None

    def weight(self, meta: Any, children: Sequence[ast.Number]) -> ast.Number:
        (value,) = children
        return value

    def ranged_damage(self, meta: Any, children: Sequence[Any]) -> ast.StyleSetting:
        kind, value = children
        key = "w_b_short" if str(kind).lower().startswith("short") else "w_b_long"
        return ast.StyleSetting(key, value.value, f"{str(kind).lower()} damage", span=self._span(meta))

    def _settings(self, meta: Any, sentence: str, pairs: Sequence[tuple[str, Any]]) -> tuple[ast.StyleSetting, ...]:
        out = []
        for key, node in pairs:
            if node is None:
                continue
            value = node.value if isinstance(node, ast.Number) else node
            span = node.span if hasattr(node, "span") else self._span(meta)
            out.append(ast.StyleSetting(key, float(value), sentence, span=span))
        return tuple(out)

    def _weight_of(self, children: Sequence[Any]) -> ast.Number | None:
        for c in children:
            if isinstance(c, ast.Number):
                return c
        return None

    def keeps_distance(self, meta: Any, children: Sequence[Any]) -> tuple[ast.StyleSetting, ...]:
        distance = children[0]
        weight = self._weight_of(children[1:])
        r_d = ast.Number(distance.metres, "", span=distance.span)
        return self._settings(meta, "keeps ... from the opponent", [("r_d", r_d), ("w_r", weight)])

    def faces_opponent(self, meta: Any, children: Sequence[Any]) -> tuple[ast.StyleSetting, ...]:
        weight = self._weight_of(children)
        zero = ast.Number(0.0, "0", span=self._span(meta))
        return self._settings(meta, "faces the opponent", [("q_d", zero), ("w_q", weight)])

    def faces_off(self, meta: Any, children: Sequence[Any]) -> tuple[ast.StyleSetting, ...]:
        angle = children[0]
        weight = self._weight_of(children[1:])
        q_d = ast.Number(angle.degrees, "", span=angle.span)
        return self._settings(meta, "faces ... off the opponent", [("q_d", q_d), ("w_q", weight)])

    def deals_damage(self, meta: Any, children: Sequence[ast.Number]) -> tuple[ast.StyleSetting, ...]:
        (value,) = children
        return self._settings(meta, "deals damage", [("w_b_short", value), ("w_b_long", value)])

    def deals_ranged(self, meta: Any, children: Sequence[ast.StyleSetting]) -> tuple[ast.StyleSetting, ...]:
        return tuple(children)

    def _single(key: str, sentence: str):  # type: ignore[no-untyped-def]  # noqa: N805
        def rule(self: "StoryTransformer", meta: Any, children: Sequence[ast.Number]) -> tuple[ast.StyleSetting, ...]:
            (value,) = children
            return self._settings(meta, sentence, [(key, value)])

        rule.__name__ = sentence
        return rule

    avoids_damage = _single("w_d", "avoids damage")
    reads_defences = _single("w_s", "reads defences")
    catches = _single("w_catch", "catches")
    escapes = _single("w_caught", "escapes")
    follows_paths = _single("w_p", "follows paths")
    keeps_heading = _single("coop_w_q", "keeps heading")
    obeys_directions = _single("w_a", "obeys directions")
    avoids_repeating = _single("w_repeat", "avoids repeating")
    del _single

    # ---- CAST -------------------------------------------------------

    def cast_word(self, meta: Any, children: Sequence[Token]) -> tuple[str, Any]:
        return ("word", self._word(children[0]))

    def cast_libraries(self, meta: Any, children: Sequence[Token]) -> tuple[str, Any]:
        return ("libraries", tuple(self._word(t) for t in children))

    def cast_hex(self, meta: Any, children: Sequence[Token]) -> tuple[str, Any]:
        return ("colour", ast.HexColour(str(children[0]).lower(), span=self._tspan(children[0])))

    def cast_intelligence(self, meta: Any, children: Sequence[ast.Number]) -> tuple[str, Any]:
        return ("intelligence", children[0])

    def cast_at(self, meta: Any, children: Sequence[ast.Point]) -> tuple[str, Any]:
        return ("at", children[0])

    def cast_facing_name(self, meta: Any, children: Sequence[Token]) -> tuple[str, Any]:
        return ("facing", self._name(children[0]))

    def cast_facing_angle(self, meta: Any, children: Sequence[ast.Angle]) -> tuple[str, Any]:
        return ("facing", children[0])

    def cast_enters(self, meta: Any, children: Sequence[ast.Time]) -> tuple[str, Any]:
        return ("enters", children[0])

    def cast_team(self, meta: Any, children: Sequence[Token]) -> tuple[str, Any]:
        tok = children[0]
        node = self._name(tok) if tok.type == "NAME" else self._word(tok)
        return ("team", node)

    _CAST_FIELD_WORDS = {
        "colour": "colour", "intelligence": "intelligence", "at": "start (at ...)",
        "facing": "facing", "enters": "entrance (enters at ...)", "team": "team",
        "libraries": "motion libraries (... and ...)",
    }

    def cast_line(self, meta: Any, children: Sequence[Any]) -> ast.CastMember:
        name = self._name(children[0])
        fields: dict[str, Any] = {}
        words: list[ast.Word] = []
        for key, node in children[1:]:
            if key == "word":
                words.append(node)
                continue
            if key in fields:
                raise _fail(f"{name.text}'s {self._CAST_FIELD_WORDS[key]} is given twice", node.span)
            fields[key] = node
        return ast.CastMember(
            name, tuple(words), fields.get("colour"), fields.get("intelligence"), fields.get("at"),
            fields.get("facing"), fields.get("enters"), fields.get("team"), span=self._span(meta),
            libraries=fields.get("libraries", ()),
        )

    def cast_header(self, meta: Any, children: Sequence[Any]) -> Span:
        return self._span(meta)

    # ---- PROP -------------------------------------------------------

    def prop_route(self, meta: Any, children: Sequence[Any]) -> tuple[str, Any]:
        start, end, speed = children
        return ("route", ast.PropRoute(start, end, speed, span=self._span(meta)))

    def prop_from(self, meta: Any, children: Sequence[ast.Time]) -> tuple[str, Any]:
        return ("starts", children[0])

    def prop_at(self, meta: Any, children: Sequence[ast.Point]) -> tuple[str, Any]:
        return ("at", children[0])

    def prop_facing(self, meta: Any, children: Sequence[ast.Angle]) -> tuple[str, Any]:
        return ("facing", children[0])

    def prop_colour(self, meta: Any, children: Sequence[Token]) -> tuple[str, Any]:
        return ("colour", self._word(children[0]))

    def prop_hex(self, meta: Any, children: Sequence[Token]) -> tuple[str, Any]:
        return ("colour", ast.HexColour(str(children[0]).lower(), span=self._tspan(children[0])))

    _PROP_FIELD_WORDS = {
        "route": "route (from ... to ...)", "starts": "start time (from ...)", "at": "place (at ...)",
        "facing": "facing", "colour": "colour",
    }

    def prop_line(self, meta: Any, children: Sequence[Any]) -> ast.PropDef:
        name = self._name(children[0])
        sizes = [c for c in children[1:] if isinstance(c, ast.Distance)]
        fields: dict[str, Any] = {}
        for c in children[1:]:
            if isinstance(c, tuple):
                key, node = c
                if key in fields:
                    raise _fail(f"{name.text}'s {self._PROP_FIELD_WORDS[key]} is given twice", node.span)
                fields[key] = node
        for size in sizes:
            if size.metres <= 0:
                raise _fail("a prop's size must be more than 0 m", size.span)
        height = sizes[2] if len(sizes) > 2 else None
        if "route" in fields and "at" in fields:
            raise _fail(f"{name.text} both moves (from ... to ...) and stands (at ...); choose one",
                        fields["at"].span)
        if "starts" in fields and "route" not in fields:
            raise _fail(f"{name.text} has a start time but no route; write from (x, y) to (x, y) at 8 m/s",
                        fields["starts"].span)
        if "route" not in fields and "at" not in fields:
            raise _fail(f"where is {name.text}? write at (x, y), or from (x, y) to (x, y) at 8 m/s",
                        self._span(meta))
        return ast.PropDef(
            name, sizes[0], sizes[1], height, fields.get("route"), fields.get("starts"), fields.get("at"),
            fields.get("facing"), fields.get("colour"), span=self._span(meta),
        )

    # ---- TABLE ------------------------------------------------------

    def action_words(self, meta: Any, children: Sequence[Token]) -> ast.ActionWords:
        return ast.ActionWords(tuple(str(t) for t in children), tuple(self._tspan(t) for t in children),
                               span=self._span(meta))

    def table_header(self, meta: Any, children: Sequence[Any]) -> Span:
        return self._span(meta)

    def table_row(self, meta: Any, children: Sequence[Any]) -> ast.TableRow:
        action, against, value = children
        return ast.TableRow(action, against, value, span=self._span(meta))

    # ---- CROWD ------------------------------------------------------

    def crowd_header(self, meta: Any, children: Sequence[Token]) -> ast.CrowdDef:
        return ast.CrowdDef(self._name(children[0]), (), (), (), span=self._span(meta))

    def crowd_line(self, meta: Any, children: Sequence[Any]) -> Any:
        (item,) = children
        return item

    def crowd_styles(self, meta: Any, children: Sequence[Token]) -> tuple[str, Any]:
        return ("styles", tuple(self._word(t) for t in children))

    def crowd_intelligence(self, meta: Any, children: Sequence[ast.Number]) -> tuple[str, Any]:
        return ("intelligence", tuple(children))

    def crowd_enters(self, meta: Any, children: Sequence[ast.Time]) -> tuple[str, Any]:
        return ("enters", children[0])

    def crowd_pairs(self, meta: Any, children: Sequence[Any]) -> ast.CrowdPairs:
        count, performers = children[0], self._word(children[1])
        fields: dict[str, Any] = {}
        for key, node in children[2:]:
            if key in fields:
                span = node[0].span if isinstance(node, tuple) else node.span
                raise _fail(f"the crowd's {key} is given twice", span)
            fields[key] = node
        return ast.CrowdPairs(
            count, performers, fields.get("styles", ()), fields.get("intelligence", ()), fields.get("enters"),
            span=self._span(meta),
        )

    def spiral_layout(self, meta: Any, children: Sequence[Any]) -> ast.SpiralLayout:
        center, inner, outer = children
        return ast.SpiralLayout(center, inner, outer, span=self._span(meta))

    def circle_layout(self, meta: Any, children: Sequence[Any]) -> ast.CircleLayout:
        radius, center = children
        return ast.CircleLayout(radius, center, span=self._span(meta))

    def grid_layout(self, meta: Any, children: Sequence[Any]) -> ast.GridLayout:
        columns, rows, spacing = children[:3]
        center = children[3] if len(children) > 3 else None
        return ast.GridLayout(columns, rows, spacing, center, span=self._span(meta))

    # ---- scenes -----------------------------------------------------

    def scene_heading(self, meta: Any, children: Sequence[Token]) -> ast.SceneBlock:
        (tok,) = children
        return ast.SceneBlock(" ".join(str(tok).split()), (), span=self._tspan(tok))

    def beat(self, meta: Any, children: Sequence[Any]) -> ast.Beat:
        if len(children) == 2:
            prefix, clause = children
        else:
            prefix, (clause,) = None, children
        return ast.Beat(prefix, clause, span=self._span(meta))

    def at_time(self, meta: Any, children: Sequence[ast.Time]) -> ast.AtTime:
        return ast.AtTime(children[0], span=self._span(meta))

    def at_place(self, meta: Any, children: Sequence[ast.Point]) -> ast.AtPlace:
        return ast.AtPlace(children[0], span=self._span(meta))

    def at_prop(self, meta: Any, children: Sequence[Token]) -> ast.AtProp:
        return ast.AtProp(self._name(children[-1]), span=self._span(meta))

    def from_time(self, meta: Any, children: Sequence[ast.Time]) -> ast.FromTime:
        return ast.FromTime(children[0], span=self._span(meta))

    def when_reaches(self, meta: Any, children: Sequence[Any]) -> ast.WhenReaches:
        subject, checkpoint = children
        return ast.WhenReaches(subject, checkpoint, span=self._span(meta))

    def before(self, meta: Any, children: Sequence[ast.Time]) -> ast.Before:
        return ast.Before(children[0], span=self._span(meta))

    def after(self, meta: Any, children: Sequence[ast.Time]) -> ast.After:
        return ast.After(children[0], span=self._span(meta))

    def between(self, meta: Any, children: Sequence[ast.Time]) -> ast.Between:
        start, end = children
        if end.seconds < start.seconds:
            raise _fail("the window ends before it starts", end.span,
                        hint="write the earlier time first: between 0:10 and 0:20")
        return ast.Between(start, end, span=self._span(meta))

    def at_checkpoint(self, meta: Any, children: Sequence[ast.CheckPointRef]) -> ast.AtCheckPoint:
        return ast.AtCheckPoint(children[0], span=self._span(meta))

    def checkpoint_ordinal(self, meta: Any, children: Sequence[Token]) -> ast.CheckPointRef:
        (tok,) = children
        text = str(tok).lower()
        index: int | None
        if text in ("last", "final"):
            index = None
        elif text in _ORDINAL_WORDS:
            index = _ORDINAL_WORDS[text]
        else:
            index = int(text[:-2])
            if index < 1:
                raise _fail("check points are counted from 1", self._tspan(tok))
        return ast.CheckPointRef(index, span=self._span(meta))

    def checkpoint_number(self, meta: Any, children: Sequence[ast.Number]) -> ast.CheckPointRef:
        (number,) = children
        if not float(number.value).is_integer() or number.value < 1:
            raise _fail(f'check points are counted 1, 2, 3, ..., not "{number.text}"', number.span)
        return ast.CheckPointRef(int(number.value), span=self._span(meta))

    def absolute_place(self, meta: Any, children: Sequence[ast.Point]) -> tuple[ast.Point, bool]:
        return (children[0], False)

    def relative_place(self, meta: Any, children: Sequence[ast.Point]) -> tuple[ast.Point, bool]:
        return (children[0], True)

    def prop_place(self, meta: Any, children: Sequence[Token]) -> tuple[ast.Name, bool]:
        return (self._name(children[-1]), False)

    def path_point(self, meta: Any, children: Sequence[Any]) -> ast.PathPoint:
        (place, relative) = children[0]
        time = children[1] if len(children) > 1 else None
        if isinstance(place, ast.Name):
            return ast.PathPoint(None, False, time, prop=place, span=self._span(meta))
        return ast.PathPoint(place, relative, time, span=self._span(meta))

    # ---- subjects -----------------------------------------------------

    def subject(self, meta: Any, children: Sequence[ast.Ref]) -> ast.Subject:
        return ast.Subject(tuple(children), span=self._span(meta))

    def ref_name(self, meta: Any, children: Sequence[Token]) -> ast.Name:
        return self._name(children[0])

    def ref_side(self, meta: Any, children: Sequence[Token]) -> ast.CrowdSide:
        crowd, _, side = children
        return ast.CrowdSide(self._name(crowd), "red" if str(side).lower() == "red" else "blue", span=self._span(meta))

    def ref_side_here(self, meta: Any, children: Sequence[Token]) -> ast.CrowdSide:
        (side,) = children
        return ast.CrowdSide(None, "red" if str(side).lower() == "red" else "blue", span=self._span(meta))

    def ref_pairs(self, meta: Any, children: Sequence[Token]) -> ast.EachPair:
        return ast.EachPair(self._name(children[0]), span=self._span(meta))

    def ref_each_pair(self, meta: Any, children: Sequence[Token]) -> ast.EachPair:
        crowd = self._name(children[0]) if children else None
        return ast.EachPair(crowd, span=self._span(meta))

    # ---- clauses ------------------------------------------------------

    def fight(self, meta: Any, children: Sequence[ast.Subject]) -> ast.Fight:
        fighters = children[0]
        opponents = children[1] if len(children) > 1 else None
        return ast.Fight(fighters, opponents, span=self._span(meta))

    def fights_like(self, meta: Any, children: Sequence[Any]) -> ast.FightsLike:
        subject, style = children
        return ast.FightsLike(subject, self._word(style), span=self._span(meta))

    def fights_with(self, meta: Any, children: Sequence[Any]) -> ast.FightsWith:
        subject, *libraries = children
        return ast.FightsWith(subject, tuple(self._word(w) for w in libraries), span=self._span(meta))

    def chase(self, meta: Any, children: Sequence[ast.Subject]) -> ast.Chase:
        chasers, runaways = children
        return ast.Chase(chasers, runaways, span=self._span(meta))

    def flee(self, meta: Any, children: Sequence[ast.Subject]) -> ast.Chase:
        runaways, chasers = children
        return ast.Chase(chasers, runaways, span=self._span(meta))

    def follow_path(self, meta: Any, children: Sequence[Any]) -> ast.FollowPath:
        return ast.FollowPath(children[0], tuple(children[1:]), span=self._span(meta))

    def go_to(self, meta: Any, children: Sequence[Any]) -> ast.FollowPath:
        return ast.FollowPath(children[0], (children[1],), span=self._span(meta))

    def move_toward(self, meta: Any, children: Sequence[Any]) -> ast.MoveToward:
        subject, target, distance = children[:3]
        by = children[3] if len(children) > 3 else None
        return ast.MoveToward(subject, target, distance, by, span=self._span(meta))

    def move_along(self, meta: Any, children: Sequence[Any]) -> ast.MoveAlong:
        subject, curve = children[0], str(children[1]).lower()
        rest = list(children[2:])
        direction = None
        if rest and isinstance(rest[0], Token):
            direction = _DIRECTIONS[str(rest.pop(0)).lower()]
        distance = rest[0]
        by = rest[1] if len(rest) > 1 else None
        return ast.MoveAlong(subject, "spiral" if curve == "spiral" else "circle", direction, distance, by,
                             span=self._span(meta))

    def knock_down(self, meta: Any, children: Sequence[Any]) -> ast.KnockDown:
        attackers, victims = children[:2]
        return ast.KnockDown(attackers, victims, tuple(children[2:]), span=self._span(meta))

    def intelligence_change(self, meta: Any, children: Sequence[Any]) -> ast.IntelligenceChange:
        name, _, value = children
        return ast.IntelligenceChange(self._name(name), value, span=self._span(meta))

    def camera_follow(self, meta: Any, children: Sequence[Any]) -> ast.CameraFollow:
        return ast.CameraFollow(children[0], tuple(children[1:]), span=self._span(meta))

    def cut_to_follow(self, meta: Any, children: Sequence[Any]) -> ast.CameraFollow:
        return ast.CameraFollow(children[0], tuple(children[1:]), cut=True, span=self._span(meta))

    def camera_shot(self, meta: Any, children: Sequence[Any], cut: bool = False) -> ast.CameraFollow:
        (shot, shot_span), subject = children[:2]
        return ast.CameraFollow(subject, tuple(children[2:]), shot, shot_span, cut, span=self._span(meta))

    def cut_to_shot(self, meta: Any, children: Sequence[Any]) -> ast.CameraFollow:
        return self.camera_shot(meta, children, cut=True)

    def camera_whole(self, meta: Any, children: Sequence[Any]) -> ast.CameraWhole:
        return ast.CameraWhole(tuple(children), span=self._span(meta))

    def cut_to_whole(self, meta: Any, children: Sequence[Any]) -> ast.CameraWhole:
        return ast.CameraWhole(tuple(children), cut=True, span=self._span(meta))

    def shot(self, meta: Any, children: Sequence[Token]) -> tuple[str, Span]:
        tok = children[-1]
        words = " ".join(str(tok).lower().replace("\u2019", "'").replace("-", " ").split())
        if "close" in words:
            kind = "close-up"
        elif words.startswith(("medium", "mid")):
            kind = "medium"
        elif words.startswith(("wide", "long")):
            kind = "wide"
        else:  # overhead shot, top shot, bird's eye view, view from above
            kind = "above"
        return kind, self._span(meta)

    def camera_from(self, meta: Any, children: Sequence[Token]) -> ast.CameraOption:
        word = str(children[0]).lower().split()[-1]
        return ast.CameraOption("viewpoint", "above" if word == "overhead" else word, span=self._span(meta))

    def camera_distance(self, meta: Any, children: Sequence[Any]) -> ast.CameraOption:
        return ast.CameraOption("distance", distance=children[0], span=self._span(meta))

    def camera_eye_level(self, meta: Any, children: Sequence[Any]) -> ast.CameraOption:
        return ast.CameraOption("eye_level", span=self._span(meta))

    def camera_height(self, meta: Any, children: Sequence[Any]) -> ast.CameraOption:
        return ast.CameraOption("height", distance=children[0], span=self._span(meta))

    def camera_orbit(self, meta: Any, children: Sequence[Any]) -> ast.CameraOrbit:
        center, distance = children
        return ast.CameraOrbit(center, distance, span=self._span(meta))

    _NEGATIVE = ("not", "never", "n't", "cannot")

    def _modality(self, rest: list[Any]) -> Literal["must", "must_not"]:
        """Pop a leading MODAL token off ``rest``: ``must_not`` for the negative ones."""
        if rest and isinstance(rest[0], Token) and rest[0].type == "MODAL":
            word = " ".join(str(rest.pop(0)).lower().replace("\u2019", "'").split())
            if any(n in word for n in self._NEGATIVE):
                return "must_not"
        return "must"

    def blow_words(self, meta: Any, children: Sequence[Token]) -> ast.ActionWords:
        return self.action_words(meta, children)

    def _blow(self, meta: Any, children: Sequence[Any], event: Literal["hit", "catch"]) -> ast.Blow:
        rest = list(children[1:])
        modality = self._modality(rest)
        victims = rest.pop(0) if rest and isinstance(rest[0], ast.Subject) else None
        words = rest.pop(0) if rest and isinstance(rest[0], ast.ActionWords) else None
        return ast.Blow(children[0], victims, modality, event, words, tuple(rest), span=self._span(meta))

    def catch_beat(self, meta: Any, children: Sequence[Any]) -> ast.Blow:
        return self._blow(meta, children, "catch")

    def hit_beat(self, meta: Any, children: Sequence[Any]) -> ast.Blow:
        return self._blow(meta, children, "hit")

    def lands_beat(self, meta: Any, children: Sequence[Any]) -> ast.Blow:
        rest = list(children[1:])
        modality = self._modality(rest)
        words, victims = rest[0], rest[1]
        return ast.Blow(children[0], victims, modality, "hit", words, tuple(rest[2:]), span=self._span(meta))

    def stays_down(self, meta: Any, children: Sequence[Any]) -> ast.StaysDown:
        rest = list(children[1:])
        modality = self._modality(rest)
        return ast.StaysDown(children[0], modality, tuple(rest), span=self._span(meta))

    def action(self, meta: Any, children: Sequence[Any]) -> ast.Action:
        subject = children[0]
        rest = list(children[1:])
        modality = "must"
        if rest and isinstance(rest[0], Token):
            word = " ".join(str(rest.pop(0)).lower().replace("\u2019", "'").split())
            if any(n in word for n in self._NEGATIVE):
                modality = "must_not"
        words = rest[0]
        return ast.Action(subject, modality, words, tuple(rest[1:]), span=self._span(meta))  # type: ignore[arg-type]
