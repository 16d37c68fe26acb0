"""Resolve: looks up every name of a story's AST and gives every beat its time.

Styles fold their ``like`` chains into terms; CAST lines and CROWD blocks
become ``Member``s with a motion library, a style and a start; props and the
TABLE are lowered directly (nothing later refers to them); each beat becomes
``directions`` (oppositions, phase changes, path steps, action requirements,
camera shots) at its time.  Problems are recorded in ``Diagnostics``, one per
construct, and the pass carries on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import PurePath
from typing import Iterable

from dsl import ast
from dsl.errors import DuplicateNameError, Span, StoryError, did_you_mean, nearest

from . import constants as C
from .beats import lower_beat
from .compiled import CombinationRecord, CompetitiveTerms, CooperativeTerms, Prop, Scene, q, qp
from .diagnostics import Diagnostics, Skip, fail, fail_unknown
from .directions import Direction, Member, Mention, Opposition, PathStep, Resolved, Style
from .expand import Crowd, expand_crowd
from .libraries import MIXED, LibraryCatalog, LibraryInfo, mixed_info, mixed_name
from .words import UnknownWord, action_tags, spoken_forms

BEAT_VERBS = (
    "fight", "fights", "chase", "chases", "follow", "follows", "flees", "knocks down", "goes to",
    "moves toward", "moves along", "must", "must not", "never", "catches", "hits", "lands", "stays down",
)
"""Verbs of the beats themselves, offered when an action word is misspelt (``figth``)."""

FIELD_WORDS = {
    "w_q": "facing weight", "q_d": "facing angle", "w_r": "distance weight", "r_d": "distance",
    "w_b_short": "short-range damage", "w_b_long": "long-range damage", "w_d": "damage avoidance",
    "w_s": "defence reading", "w_catch": "catching reward", "w_caught": "escaping penalty",
    "w_repeat": "repeat penalty", "coop_w_q": "heading weight", "w_p": "path following",
    "w_a": "obedience to directions",
}
"""How messages name the style fields (``keeps 2 m`` sets the distance)."""

_COMPETITIVE_FIELDS = {"w_q", "q_d", "w_r", "r_d", "w_b_short", "w_b_long", "w_d", "w_s",
                       "w_catch", "w_caught", "w_repeat"}
_COOPERATIVE_FIELDS = {"coop_w_q": "w_q", "w_p": "w_p", "w_a": "w_a"}


def _colour_word(word: str) -> str | None:
    word = C.COLOUR_ALIASES.get(word, word)
    return word if word in C.PALETTE else None


@dataclass(frozen=True)
class _Mover:
    """Who moves as one in a path beat: a character, or a crowd's pair (both fighters)."""

    names: tuple[str, ...]
    origin: tuple[float, float]
    crowd: str | None
    pair: int | None


def resolve(story: ast.Story, catalog: LibraryCatalog, diag: Diagnostics) -> Resolved:
    """The ``Resolved`` story; problems go to ``diag`` (the result is then incomplete)."""
    return _Resolver(story, catalog, diag).run()


class _Resolver:
    def __init__(self, story: ast.Story, catalog: LibraryCatalog, diag: Diagnostics) -> None:
        self.story = story
        self.catalog = catalog
        self.diag = diag
        self.libraries = list(catalog.names())
        self.roles = dict(catalog.role_words())
        self.members: dict[str, Member] = {}
        self.defined: dict[str, tuple[str, Span]] = {}
        """Every capitalised name defined so far -> (what it is, where)."""
        self.broken: set[str] = set()
        """Names whose definition failed: beats naming them are skipped quietly."""
        self.crowds: dict[str, Crowd] = {}
        self.styles: dict[str, Style] = {n: Style(n, c, k) for n, (c, k) in C.BUILTIN_STYLES.items()}
        self.style_defs: dict[str, ast.StyleDef] = {}
        self.broken_styles: set[str] = set()
        self.crowd_oppositions: list[Opposition] = []
        """Each crowd pair fights (or chases) from the crowd's entrance on."""

    # ---- the whole story ---------------------------------------------

    def run(self) -> Resolved:
        header = self.title_page()
        self.collect_styles()
        for cm in self.story.cast:
            with self.diag.guard():
                self.cast_member(cm)
        for cd in self.story.crowds:
            with self.diag.guard():
                self.crowd(cd)
        self.check_facing()
        props = []
        for pd in self.story.props:
            with self.diag.guard():
                props.append(self.prop(pd))
        self.props = {p.name: p for p in props}
        self.broken_props = {pd.name.text for pd in self.story.props} - set(self.props)
        table = self.table()
        scenes, directions, mentions = self.beats()
        return Resolved(
            title=header["title"], author=header["author"], source=PurePath(self.story.filename).name,
            seed=header["seed"], length=header["length"], frame_rate=header["frame_rate"],
            default_library=header["motions"], members=tuple(self.members.values()), props=tuple(props),
            table=table, scenes=scenes, directions=tuple(directions), mentions=tuple(mentions),
        )

    # ---- title page ----------------------------------------------------

    def title_page(self) -> dict:
        entries = {e.key: e for e in self.story.title_page}
        stem = PurePath(self.story.filename).stem
        out: dict = {
            "title": C.DEFAULT_TITLE if self.story.filename.startswith("<") else stem,
            "author": None, "seed": C.DEFAULT_SEED, "length": C.DEFAULT_LENGTH,
            "frame_rate": C.DEFAULT_FRAME_RATE, "motions": C.DEFAULT_LIBRARY,
        }
        for key, e in entries.items():
            with self.diag.guard():
                v = e.value
                if key in ("title", "author"):
                    assert isinstance(v, ast.Text)
                    out[key] = v.text
                elif key == "seed":
                    assert isinstance(v, ast.Number)
                    out["seed"] = int(v.value)
                elif key == "length":
                    assert isinstance(v, ast.Time)
                    if v.seconds <= 0:
                        fail("the story's Length must be more than 0 s", v)
                    out["length"] = v.seconds
                elif key == "frame_rate":
                    assert isinstance(v, ast.Number)
                    if not 0 < v.value <= C.MAX_FRAME_RATE:
                        fail(f"a frame rate is between 1 and {C.MAX_FRAME_RATE:g} frames per second", v)
                    out["frame_rate"] = v.value
                elif key == "motions":
                    assert isinstance(v, ast.Word)
                    out["motions"] = self.library(v)
        self.default_library = out["motions"]
        self.length = out["length"]
        return out

    def library(self, word: ast.Word) -> str:
        """The library a word names (a library, or a role word, singular or plural)."""
        found = self.library_or_none(word.text)
        if found is None:
            pool = self.libraries + list(self.roles)
            fail_unknown("library", f'unknown motion library "{word.text}"', word,
                         hint=did_you_mean(word.text, pool) or "the libraries are " + ", ".join(sorted(pool)))
        return found

    def library_or_none(self, text: str) -> str | None:
        for form in (text, text[:-3] + "man" if text.endswith("men") else text, text[:-1] if text.endswith("s") else text):
            if form in self.libraries:
                return form
            if form in self.roles:
                return self.roles[form]
        return None

    def mixed_library(self, cm: ast.CastMember) -> tuple[str, LibraryInfo]:
        """``running and boxing``: the mixed library's name and what is known of it; every name a library,
        none twice, and (when the catalog can tell) all of one skeleton."""
        names: list[str] = []
        for w in cm.libraries:
            lib = self.library(w)
            if lib in names:
                fail(f'{cm.name.text} names the motion library "{lib}" twice', w)
            names.append(lib)
        infos = tuple(self.info(n, w) for n, w in zip(names, cm.libraries))
        why = self.mix_problem(tuple(names))
        if why:
            fail(f"{cm.name.text}'s motions cannot mix {' and '.join(names)}: {why}", cm.libraries[-1],
                 hint="mix libraries of one skeleton (the built-in running and boxing are)")
        return mixed_name(tuple(names)), mixed_info(infos)

    def mix_problem(self, names: tuple[str, ...]) -> str | None:
        """Why ``names`` cannot be one character's motions (different skeletons), or None; a catalog
        without ``mix_problem`` lets every mix pass."""
        problem = getattr(self.catalog, "mix_problem", None)
        return problem(names) if problem is not None else None

    def widen_libraries(self) -> None:
        """Add to each character's library the libraries its beats name (``From 0:08, RUNNER fights with
        the boxing motions.``), before any beat is resolved, so that every beat's actions are checked
        against all of them, whichever line comes first.  ``RUNNER: running`` becomes ``running+boxing``,
        chosen from as running alone until the beat (``Member.first_motions``).  Leniently: a library
        unknown, unusable or of another skeleton is left out here, and the beat's own pass reports it."""
        extra: dict[str, list[str]] = {}
        for beat, _, crowd in self.all_beats():
            if not isinstance(beat.clause, ast.FightsWith):
                continue
            libs = [lib for w in beat.clause.libraries if (lib := self.library_or_none(w.text)) is not None]
            for n in self.names_in(beat, crowd):
                extra.setdefault(n, []).extend(libs)
        for n, libs in extra.items():
            m = self.members.get(n)
            if m is None:
                continue
            have = m.library.split(MIXED)
            for lib in libs:
                info = self.catalog.info(lib)
                if lib in have or info is None or info.unusable or self.mix_problem(tuple(have + [lib])):
                    continue
                have.append(lib)
            if len(have) > len(m.library.split(MIXED)):
                infos = tuple(self.catalog.info(x) for x in have)
                self.members[n] = replace(m, library=mixed_name(tuple(have)), info=mixed_info(infos),  # type: ignore[arg-type]
                                          first_motions=tuple(m.library.split(MIXED)))

    def info(self, library: str, node: object) -> LibraryInfo:
        info = self.catalog.info(library)
        if info is None:
            fail_unknown("library", f'the motion library "{library}" cannot be found', node)
        if info.unusable:
            fail(f'the motion library "{library}" cannot fight: {info.unusable}', node,
                 hint="import takes with attacks or locomotion in them, or annotate its actions "
                      "(stagefight motions import --annotations FILE)")
        return info

    # ---- styles ----------------------------------------------------------

    def collect_styles(self) -> None:
        for d in self.story.styles:
            name = d.name.text
            if name in C.BUILTIN_STYLES:
                self.diag.error(f'"{name}" is a built-in style; give yours another name', d.name,
                                kind=DuplicateNameError, hint=f"for example: STYLE my_{name}, like {name}:")
                continue
            if name in self.style_defs:
                first = self.style_defs[name].span.line
                self.diag.error(f'the style "{name}" is defined twice', d.name, kind=DuplicateNameError,
                                hint=f"the first is on line {first}")
                continue
            self.style_defs[name] = d
        for name in self.style_defs:
            with self.diag.guard():
                self.style(name, ())

    def style_names(self) -> list[str]:
        return sorted(set(self.styles) | set(self.style_defs))

    def style(self, name: str, chain: tuple[str, ...]) -> Style:
        if name in self.styles:
            return self.styles[name]
        if name in self.broken_styles:
            raise Skip()
        d = self.style_defs[name]
        base: Style
        if d.like is None:
            comp, coop = C.BASE_STYLE
            base = Style(name, comp, coop)
        else:
            other = d.like.text
            if other in chain or other == name:
                self.broken_styles.update(chain + (name,))
                circle = " -> ".join((*chain, name, other))
                fail(f"the styles are like each other in a circle: {circle}", d.like)
            if other not in self.styles and other not in self.style_defs:
                self.broken_styles.add(name)
                fail_unknown("style", f'unknown style "{other}"', d.like,
                             hint=did_you_mean(other, self.style_names()))
            try:
                base = self.style(other, chain + (name,))
            except Exception:
                self.broken_styles.add(name)
                raise
        comp = {f: getattr(base.competitive, f) for f in _COMPETITIVE_FIELDS}
        coop = {"w_q": base.cooperative.w_q, "w_p": base.cooperative.w_p, "w_a": base.cooperative.w_a}
        seen: dict[str, ast.StyleSetting] = {}
        twice: dict[Span, list[ast.StyleSetting]] = {}
        for s in d.settings:
            if s.key in seen:
                twice.setdefault(s.span, []).append(seen[s.key])
            seen[s.key] = s
            if s.key in _COMPETITIVE_FIELDS:
                comp[s.key] = s.value
            else:
                coop[_COOPERATIVE_FIELDS[s.key]] = s.value
        for span, firsts in twice.items():
            words = " and ".join(dict.fromkeys(FIELD_WORDS[f.key] for f in firsts))
            self.diag.warn(f'the style "{name}" sets its {words} twice; the last one counts', span,
                           hint=f"first set on line {firsts[0].span.line}")
        style = Style(name, CompetitiveTerms(**{k: q(v) for k, v in comp.items()}),
                      CooperativeTerms(**{k: q(v) for k, v in coop.items()}))
        self.styles[name] = style
        return style

    def style_of(self, word: ast.Word) -> Style:
        if word.text not in self.styles and word.text not in self.style_defs:
            fail_unknown("style", f'unknown style "{word.text}"', word,
                         hint=did_you_mean(word.text, self.style_names()))
        return self.style(word.text, ())

    # ---- names -------------------------------------------------------------

    def define(self, name: ast.Name, what: str) -> None:
        if name.text in C.RESERVED_NAMES:
            fail(f'"{name.text}" is a word of the language and cannot name a {what}', name)
        if name.text in self.defined:
            kind, span = self.defined[name.text]
            fail(f'"{name.text}" is already the name of a {kind}', name, kind=DuplicateNameError,
                 hint=f"defined on line {span.line}")
        self.defined[name.text] = (what, name.span)

    def intelligence(self, number: ast.Number | None, default: int = C.DEFAULT_INTELLIGENCE) -> int:
        if number is None:
            return default
        v = number.value
        if v != int(v) or not C.MIN_INTELLIGENCE <= v <= C.MAX_INTELLIGENCE:
            fail(f"intelligence is a whole number from {C.MIN_INTELLIGENCE} to {C.MAX_INTELLIGENCE}, "
                 f"not {number.text}", number,
                 hint="it is how many actions ahead the character thinks (the paper finds 4 is plenty)")
        return int(v)

    # ---- CAST ----------------------------------------------------------

    def cast_member(self, cm: ast.CastMember) -> None:
        self.define(cm.name, "character")
        try:
            self.members[cm.name.text] = self.cast_fields(cm)
        except Exception:
            self.broken.add(cm.name.text)
            raise

    def cast_fields(self, cm: ast.CastMember) -> Member:
        name = cm.name.text
        colour: str | None = cm.colour.text if cm.colour else None
        rest: list[ast.Word] = []
        for w in cm.words:
            c = _colour_word(w.text)
            if c is None:
                rest.append(w)
                continue
            if colour is not None:
                fail(f"{name} has two colours", w)
            colour = c
        library, style = self.default_library, None
        is_style = lambda w: w.text in self.styles or w.text in self.style_defs  # noqa: E731
        mixed: LibraryInfo | None = None
        if cm.libraries:
            library, mixed = self.mixed_library(cm)
            for w in rest:
                if not is_style(w):
                    pool = self.style_names() + list(C.PALETTE)
                    if self.library_or_none(w.text):
                        fail(f'{name} already has its motion libraries ("{" and ".join(x.text for x in cm.libraries)}")',
                             w, hint="name every library in the one list: running and boxing")
                    fail_unknown(None, f'"{w.text}" is not a style or a colour', w, hint=did_you_mean(w.text, pool))
            if len(rest) > 1:
                fail_unknown(None, f'{name} already has a style ("{rest[0].text}")', rest[1],
                             hint="give one list of libraries, one style and one colour")
            if rest:
                style = self.style_of(rest[0])
            rest = []
        if len(rest) == 1:
            (w,) = rest
            if is_style(w) and w.text in self.roles:  # "boxer", "swordsman": the performer and the style
                library, style = self.library(w), self.style_of(w)
            elif is_style(w):
                style = self.style_of(w)
            elif self.library_or_none(w.text):
                library = self.library(w)
            else:
                pool = self.style_names() + self.libraries + list(self.roles) + list(C.PALETTE)
                fail_unknown(None, f'"{w.text}" is not a style, a motion library or a colour', w,
                             hint=did_you_mean(w.text, pool))
        elif len(rest) == 2:
            first, second = rest
            if self.library_or_none(first.text) is None and is_style(first):
                pool = list(C.PALETTE) + self.libraries + list(self.roles)
                fail_unknown(None, f'"{second.text}" is not a colour or a motion library', second,
                             hint=did_you_mean(second.text, pool))
            library = self.library(first)
            style = self.style_of(second)
        elif len(rest) > 2:
            extra = rest[2]
            colour_hint = did_you_mean(extra.text, C.PALETTE)
            if colour_hint:
                fail_unknown("colour", f'unknown colour "{extra.text}"', extra, hint=colour_hint)
            fail_unknown(None, f'{name} already has a motion library ("{rest[0].text}") and a style '
                         f'("{rest[1].text}")', extra, hint="give one library, one style and one colour")
        info = mixed if mixed is not None else self.info(library, cm.name)
        if style is None:
            # a mixed library's usual style is its last library's: running and boxing fight as a boxer
            default = C.LIBRARY_DEFAULT_STYLES.get(library.split(MIXED)[-1])
            if default is None:
                fail(f"{name} needs a style", cm.name,
                     hint="for example: " + ", ".join(sorted(C.BUILTIN_STYLES)))
            style = self.styles[default]
        if cm.at is None:
            fail(f"where does {name} start? add at (x, y)", cm.name)
        facing: float | None = None
        target: str | None = None
        if isinstance(cm.facing, ast.Angle):
            facing = q(cm.facing.degrees)
        elif isinstance(cm.facing, ast.Name):
            target = cm.facing.text
        return Member(
            name=name, span=cm.name.span, library=library, info=info, style=style,
            intelligence=self.intelligence(cm.intelligence), start=qp((cm.at.x, cm.at.y)), facing=facing,
            facing_target=target, enters=q(cm.enters.seconds) if cm.enters else 0.0, colour_name=colour,
            team=cm.team.text if cm.team else None,
        )

    def check_facing(self) -> None:
        for cm in self.story.cast:
            if isinstance(cm.facing, ast.Name) and cm.name.text in self.members:
                with self.diag.guard():
                    self.character(cm.facing)
                    if cm.facing.text == cm.name.text:
                        fail(f"{cm.name.text} cannot face itself", cm.facing)

    def character(self, name: ast.Name) -> Member:
        if name.text in self.members:
            return self.members[name.text]
        if name.text in self.broken:
            raise Skip()
        kind = self.defined.get(name.text, ("", None))[0]
        if kind and kind != "character":
            fail(f"{name.text} is a {kind}, not a character", name)
        fail_unknown("character", f'unknown character "{name.text}"', name,
                     hint=did_you_mean(name.text, list(self.members) + list(self.crowds)))

    # ---- CROWD -----------------------------------------------------------

    def crowd(self, cd: ast.CrowdDef) -> None:
        expand_crowd(self, cd)

    # ---- PROP ------------------------------------------------------------

    def prop(self, pd: ast.PropDef) -> Prop:
        self.define(pd.name, "prop")
        height = pd.height.metres if pd.height else C.DEFAULT_PROP_HEIGHT
        size = (q(pd.length.metres), q(pd.width.metres), q(height))
        colour = self.colour(pd.colour) if pd.colour else C.DEFAULT_PROP_COLOUR
        if pd.route is not None:
            r = pd.route
            if r.speed.metres_per_second <= 0:
                fail(f"{pd.name.text} moves, so its speed must be more than 0 m/s", r.speed)
            dx, dy = r.end.x - r.start.x, r.end.y - r.start.y
            if dx == 0 and dy == 0:
                fail(f"{pd.name.text} goes nowhere: its route starts where it ends", r.end)
            return Prop(pd.name.text, size, qp((r.start.x, r.start.y)), qp((r.end.x, r.end.y)),
                        q(r.speed.metres_per_second), q(pd.starts.seconds) if pd.starts else 0.0,
                        q(math.degrees(math.atan2(dy, dx))), colour)
        assert pd.at is not None
        return Prop(pd.name.text, size, qp((pd.at.x, pd.at.y)), None, 0.0, 0.0,
                    q(pd.facing.degrees) if pd.facing else 0.0, colour)

    def colour(self, node: ast.Word | ast.HexColour) -> tuple[float, float, float]:
        if isinstance(node, ast.HexColour):
            hex_colour = node.text
        else:
            name = _colour_word(node.text)
            if name is None:
                fail_unknown("colour", f'unknown colour "{node.text}"', node,
                             hint=did_you_mean(node.text, C.PALETTE) or "colours: " + ", ".join(C.PALETTE) + ", or #rrggbb")
            hex_colour = C.PALETTE[name]
        r, g, b = C.srgb_to_linear(hex_colour)
        return (q(r), q(g), q(b))

    # ---- TABLE -----------------------------------------------------------

    def table(self) -> tuple[CombinationRecord, ...]:
        rows: dict[tuple[tuple[str, ...], tuple[str, ...]], tuple[CombinationRecord, ast.TableRow]] = {}
        for row in self.story.table:
            with self.diag.guard():
                info = self.info(self.default_library, row)
                mine = self.tags(row.action, info, f"the {info.name} motions")
                theirs = self.tags(row.against, info, f"the {info.name} motions")
                if not 0 <= row.value.value <= 1:
                    fail(f"a combination's suitability is from 0 to 1, not {row.value.text}", row.value,
                         hint="1 means the action answers the other perfectly, 0 not at all")
                key = (mine, theirs)
                if key in rows:
                    self.diag.warn(f'"{row.action.text} against {row.against.text}" is in the table twice '
                                   "(the last one counts)", row, hint=f"first on line {rows[key][1].span.line}")
                rows[key] = (CombinationRecord(mine, theirs, q(row.value.value)), row)
        return tuple(r for r, _ in rows.values())

    def tags(self, words: ast.ActionWords, info: LibraryInfo, whose: str) -> tuple[str, ...]:
        found = action_tags(words.words, info.tags, info.categories)
        if not isinstance(found, UnknownWord):
            return found
        word = found.word
        span = words.word_spans[found.index] if found.index < len(words.word_spans) else words.span
        message = f'unknown action "{word}": {whose} have no such action'
        for other in self.libraries:
            elsewhere = self.catalog.info(other) if other != info.name else None
            if elsewhere is not None and not isinstance(action_tags((word,), elsewhere.tags), UnknownWord):
                fail_unknown("action", message, span, hint=f'"{word}" is an action of the {other} motions')
        forms = spoken_forms(info.categories or info.tags)
        verbs = list(BEAT_VERBS) if found.index == 0 else []
        suggestion = nearest(word, list(forms) + verbs)
        if suggestion in verbs and suggestion not in forms:
            fail_unknown("verb", f'unknown verb "{word}"', span, hint=f'did you mean "{suggestion}"?')
        hint = f'did you mean "{suggestion}"?' if suggestion else (
            f"{whose} have: " + ", ".join(sorted(info.categories or info.tags)))
        fail_unknown("action", message, span, hint=hint)

    # ---- beats -----------------------------------------------------------

    def beats(self) -> tuple[tuple[Scene, ...], list[Direction], list[Mention]]:
        story = self.story
        starts = self.scene_starts()
        scenes = tuple(Scene(s.heading, q(t)) for s, t in zip(story.scenes, starts))
        # a scene ends where the next one starts later, else with the story (a crowd's beats: the story)
        ends = [next((u for u in starts[i + 1:] if u > t), self.length) for i, t in enumerate(starts)]
        todo: list[tuple[ast.Beat, float, str | None, float]] = []
        for cd in story.crowds:
            for b in cd.beats:
                todo.append((b, 0.0, cd.name.text, self.length))
        for s, t, end in zip(story.scenes, starts, ends):
            for b in s.beats:
                todo.append((b, t, None, end))
        todo.sort(key=lambda item: (item[0].span.line, item[0].span.column))
        self.out: list[Direction] = list(self.crowd_oppositions)
        self.mentions: list[Mention] = []
        self.widen_libraries()
        for beat, scene_start, crowd, end in todo:
            self.scene_end = end
            with self.diag.guard():
                self.beat(beat, _explicit_time(beat) if _explicit_time(beat) is not None else scene_start, crowd)
        return scenes, self.out, self.mentions

    def all_beats(self) -> list[tuple[ast.Beat, float, str | None]]:
        """Every beat, the crowds' (with the crowd's name) and the scenes', not yet timed."""
        out: list[tuple[ast.Beat, float, str | None]] = [(b, 0.0, cd.name.text) for cd in self.story.crowds
                                                         for b in cd.beats]
        return out + [(b, 0.0, None) for s in self.story.scenes for b in s.beats]

    def scene_starts(self) -> list[float]:
        first_scene: dict[str, int] = {}
        for i, s in enumerate(self.story.scenes):
            for b in s.beats:
                for n in self.names_in(b):
                    first_scene.setdefault(n, i)
        starts: list[float] = []
        for i, s in enumerate(self.story.scenes):
            if i == 0:
                starts.append(0.0)
                continue
            times = [t for b in s.beats if (t := _explicit_time(b)) is not None]
            times += [self.members[n].enters for n, j in first_scene.items() if j == i]
            starts.append(max(starts[-1], min(times)) if times else starts[-1])
        return starts

    def names_in(self, beat: ast.Beat, crowd_here: str | None = None) -> list[str]:
        """Characters a beat names (leniently: unknown names are left to the full pass)."""
        out: list[str] = []
        for subject in _subjects(beat.clause):
            for ref in subject.refs:
                try:
                    out += [n for m in self.movers_of(ref, _beat_crowd(beat, crowd_here, self)) for n in m.names]
                except (StoryError, Skip):
                    # An unknown or broken name, or an unnamed crowd: the beat's own pass reports it.
                    pass
        return out

    def movers_of(self, ref: ast.Ref, crowd_here: str | None) -> list[_Mover]:
        if isinstance(ref, ast.Name):
            if ref.text in self.crowds:
                c = self.crowds[ref.text]
                return [self.mover(n) for pair in c.pairs for n in pair]
            if ref.text in self.broken:
                raise Skip()
            return [self.mover(self.character(ref).name)]
        crowd = self.crowd_named(ref.crowd, crowd_here, ref)
        if isinstance(ref, ast.CrowdSide):
            side = 0 if ref.side == "red" else 1
            return [self.mover(pair[side]) for pair in crowd.pairs]
        return [_Mover(pair, qp(a.position), crowd.name, i) for i, (pair, a) in enumerate(zip(crowd.pairs, crowd.anchors))]

    def mover(self, name: str) -> _Mover:
        m = self.members[name]
        return _Mover((name,), m.start, m.crowd, m.pair)

    def crowd_named(self, name: ast.Name | None, here: str | None, node: object) -> Crowd:
        if name is not None:
            if name.text in self.crowds:
                return self.crowds[name.text]
            if name.text in self.broken:
                raise Skip()
            fail_unknown("crowd", f'unknown crowd "{name.text}"', name,
                         hint=did_you_mean(name.text, self.crowds) or (
                             "define it with CROWD NAME:" if not self.crowds else None))
        if here is not None:
            if here in self.crowds:
                return self.crowds[here]
            raise Skip()
        if len(self.story.crowds) == 1:
            only = self.story.crowds[0].name.text
            if only in self.crowds:
                return self.crowds[only]
            raise Skip()
        fail("which crowd? name it, for example: each pair of SPIRAL", node)

    def names(self, subject: ast.Subject, crowd_here: str | None) -> list[str]:
        out: list[str] = []
        for ref in subject.refs:
            for m in self.movers_of(ref, crowd_here):
                out += m.names
        return out

    def matched(self, a: ast.Subject, b: ast.Subject, crowd_here: str | None) -> list[tuple[str, str]]:
        """Who acts on whom: pair by pair for two sides of one crowd, else everyone on everyone."""
        if len(a.refs) == 1 and len(b.refs) == 1:
            ra, rb = a.refs[0], b.refs[0]
            if isinstance(ra, ast.CrowdSide) and isinstance(rb, ast.CrowdSide):
                ca = self.crowd_named(ra.crowd, crowd_here, ra)
                cb = self.crowd_named(rb.crowd, crowd_here, rb)
                if ca.name == cb.name:
                    sa, sb = (0 if ra.side == "red" else 1), (0 if rb.side == "red" else 1)
                    return [(pair[sa], pair[sb]) for pair in ca.pairs]
        return [(x, y) for x in self.names(a, crowd_here) for y in self.names(b, crowd_here)]

    def beat(self, beat: ast.Beat, time: float, crowd_here: str | None) -> None:
        crowd = _beat_crowd(beat, crowd_here, self)
        lower_beat(self, beat, q(time), crowd)

    def mention(self, names: Iterable[str], time: float, span: Span) -> None:
        for n in dict.fromkeys(names):
            self.mentions.append(Mention(n, time, span))

    def emit(self, direction: Direction) -> None:
        self.out.append(direction)

    def prop_named(self, name: ast.Name) -> Prop:
        """The prop a beat names as a place (``the FOUNTAIN``)."""
        if name.text in self.props:
            return self.props[name.text]
        if name.text in self.broken_props:
            raise Skip()
        if name.text in self.defined:
            fail(f"{name.text} is not a prop, so it is not a place", name,
                 hint="name a PROP, or a point: (x, y)")
        fail(f'unknown prop "{name.text}"', name,
             hint=did_you_mean(name.text, self.props) or ("define it with PROP NAME: box ..." if not self.props else None))

    def last_place(self, character: str) -> tuple[float, float]:
        """Where ``character`` is sent last by the beats so far: its last check point, else its start."""
        for d in reversed(self.out):
            if isinstance(d, PathStep) and d.character == character and d.points:
                return d.points[-1].position
        return self.members[character].start

def _explicit_time(beat: ast.Beat) -> float | None:
    if isinstance(beat.prefix, (ast.AtTime, ast.FromTime)):
        return beat.prefix.time.seconds
    return None


def _subjects(clause: ast.Clause) -> list[ast.Subject]:
    """The subjects whose characters a beat is about (not the camera's targets)."""
    out = []
    for name in ("subject", "fighters", "opponents", "chasers", "runaways", "attackers", "victims"):
        s = getattr(clause, name, None)
        if isinstance(s, ast.Subject):
            out.append(s)
    return out


def _beat_crowd(beat: ast.Beat, here: str | None, r: _Resolver) -> str | None:
    """The crowd ``the red side`` / ``each pair`` mean in this beat."""
    if here is not None:
        return here
    subjects = _subjects(beat.clause)
    if isinstance(beat.prefix, ast.WhenReaches):
        subjects.append(beat.prefix.subject)
    for s in subjects:
        for ref in s.refs:
            if isinstance(ref, (ast.CrowdSide, ast.EachPair)) and ref.crowd is not None:
                return ref.crowd.text
            if isinstance(ref, ast.Name) and ref.text in r.crowds:
                return ref.text
    return None
