"""Completion, hover and go to definition over a ``runtime.lsp.document.Document``.

Completion reads the line up to the cursor and the block it is in (the title page, a STYLE, CAST,
TABLE or CROWD block, a PROP line, a scene) and offers what may come next there: the keywords and
phrases of ``runtime.lsp.keywords`` (read from the grammar), the story's characters, props,
crowds and styles, the motion libraries and colours, and the action words of the library of the
character the line is about.  Hover shows a style's weights (its ``like`` chain folded in), an
action phrase's tags in its character's library, a character's CAST line (or its crowd's line)
with its library, style and intelligence.  Definition goes from a name to the line that defines
it; a built-in style goes to its row in ``compiler/constants.py``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path

from compiler import constants as C
from compiler.compiled import CompetitiveTerms, CooperativeTerms
from compiler.resolve import FIELD_WORDS
from compiler.words import UnknownWord, action_tags, third_person
from dsl import ast
from dsl.errors import Span
from dsl.parser import TITLE_KEY_NAMES, TITLE_KEYS, grammar

from .document import Document, Position, subject_names
from .keywords import Phrase, around_subject, capitalised, forms, inner_phrases, phrases

HEADINGS = ("INT. ", "EXT. ", "EST. ", "INT./EXT. ", "I/E ", "SCENE ")
"""Ours: how a scene heading opens, as screenplays write it (each matches the grammar's HEADING;
tests/test_lsp.py checks it)."""


@dataclass(frozen=True)
class Item:
    """One completion: its label, what it is, and where it sorts."""

    label: str
    kind: str
    """keyword, character, prop, crowd, style, library, action, colour, team, title key."""
    detail: str | None = None
    insert: str | None = None
    rank: int = 5
    """Lower sorts first: what the place expects before what it merely allows."""


@dataclass(frozen=True)
class Location:
    path: str
    """A file (the story itself, or compiler/constants.py)."""
    span: Span | None
    line: int | None = None
    """0-based line, when there is no span (a line of another file)."""


# --------------------------------------------------------------------------
# Where the cursor is


@lru_cache(maxsize=1)
def _header_patterns() -> dict[str, re.Pattern[str]]:
    """The regexes of the words that open a header line, from the grammar (as the parser reads
    them)."""
    g = grammar()
    names = {"heading": "HEADING", "style": "_STYLE", "cast": "_CAST", "prop": "_PROP",
             "table": "_TABLE", "crowd": "_CROWD"}
    return {k: re.compile(g.get_terminal(t).pattern.to_regexp()) for k, t in names.items()}


def header_kind(line: str) -> str | None:
    """Which header a line is (``heading``, ``style``, ``cast``, ...), or None."""
    text = line.lstrip(" \t\f\v\u00a0\ufeff")
    for kind, pattern in _header_patterns().items():
        if pattern.match(text):
            return kind
    return None


def _content(line: str) -> str:
    """The line without its comment (a ``#rrggbb`` colour is not one)."""
    i = line.find("#")
    while i >= 0:
        if i > 0 and line[:i].strip() and re.match(r"[0-9a-fA-F]{6}(?![0-9A-Za-z_])", line[i + 1:]):
            i = line.find("#", i + 1)
            continue
        return line[:i]
    return line


def _is_title_line(line: str) -> bool:
    m = re.match(r"\s*([A-Za-z][A-Za-z ]*?)\s*:", line)
    return bool(m) and " ".join(m.group(1).lower().split()) in TITLE_KEYS


@dataclass(frozen=True)
class Place:
    block: str | None
    """``style``, ``cast``, ``table``, ``crowd`` when the line is in that block."""
    in_scenes: bool
    """A scene heading comes before the line."""
    head: str
    """The line before the word being typed."""
    prefix: str
    """The word being typed, up to the cursor."""
    in_comment: bool = False
    """The cursor is in a comment: nothing to complete."""


def place_of(doc: Document, pos: Position) -> Place:
    lines = re.split(r"\r\n|\r|\n", doc.text)
    current = lines[pos.line] if pos.line < len(lines) else ""
    before = _content(current[:pos.character])
    in_comment = len(before) < len(current[:pos.character])
    m = re.search(r"[A-Za-z0-9_'\u2019.:/-]*$", before)
    prefix = m.group(0) if m else ""
    # a value being typed (``0:1``, ``(2``) is not a word to complete
    word = re.search(r"[A-Za-z_'\u2019-]*$", prefix)
    prefix = word.group(0) if word else ""
    head = before[:len(before) - len(prefix)]
    block: str | None = None
    decided = False
    in_scenes = False
    for above in reversed(lines[:pos.line]):
        if not _content(above).strip():
            continue
        kind = header_kind(above)
        if kind == "heading":
            in_scenes = True
            break
        if decided:
            continue  # only a scene heading further up matters now
        if kind in ("style", "cast", "table", "crowd"):
            block, decided = kind, True
        elif kind == "prop" or _is_title_line(above):
            decided = True  # a line of its own: no block is open below it
        # any other line is an item of the block above it (flush left too, before the scenes)
    if in_scenes:
        block = None  # blocks come before the first scene heading
    return Place(block, in_scenes, head, prefix, in_comment)


# --------------------------------------------------------------------------
# What the story offers


def _names(doc: Document) -> list[Item]:
    items = [Item(n, "character", _character_detail(doc, n), rank=2) for n in doc.characters()]
    items += [Item(p.name.text, "prop", "prop", rank=3) for p in doc.props()]
    items += [Item(c.name.text, "crowd", "crowd", rank=2) for c in doc.crowds()]
    return items


def _character_detail(doc: Document, name: str) -> str:
    m = doc.member(name)
    if m is None:
        return "character"
    return f"character: {m.library}, {m.style.name}, intelligence {m.intelligence}"


def _styles(doc: Document, rank: int = 1) -> list[Item]:
    items = [Item(n, "style", "built-in style", rank=rank) for n in C.BUILTIN_STYLES]
    items += [Item(n, "style", f"style (line {d.span.line})", rank=rank)
              for n, d in doc.defined_styles().items() if n not in C.BUILTIN_STYLES]
    return items


def _libraries(doc: Document, rank: int = 3) -> list[Item]:
    items = [Item(n, "library", "motion library", rank=rank) for n in doc.catalog.names()]
    items += [Item(w, "library", f"role word: the {lib} motions", rank=rank)
              for w, lib in doc.catalog.role_words().items()]
    return items


def _colours(rank: int = 4) -> list[Item]:
    return [Item(n, "colour", hex_, rank=rank) for n, hex_ in C.PALETTE.items()]


def _keywords(found: list[Phrase], rank: int = 1, *, capital: bool = False) -> list[Item]:
    out: dict[str, Item] = {}
    for p in found:
        text = capitalised(p.text) if capital else p.text
        out.setdefault(text, Item(text, "keyword", p.rule.replace("_", " "), insert=text + " ", rank=rank))
    return list(out.values())


def _actions(doc: Document, library: str | None, *, third: bool, rank: int = 2) -> list[Item]:
    info = doc.catalog.info(library) if library else None
    if info is None:
        return []
    categories = info.categories or {}
    items = []
    for tag in sorted(info.tags):
        what = categories.get(tag)
        # a base action reads as a verb after one name (falls, steps back); a modifier never does
        # (jabs, but body shot: an attack of two words is a noun)
        verb = what is not None and not (what == "attack" and "_" in tag)
        form = third_person(tag) if third and verb else tag.replace("_", " ")
        detail = f"{library}: {what}" if what else f"{library}: modifier"
        items.append(Item(form, "action", detail, rank=rank if what else rank + 1))
    return items


def _ends_with(head: str, phrase: str) -> bool:
    words = head.lower().replace("\u2019", "'").split()
    want = phrase.lower().split()
    return len(words) >= len(want) and words[len(words) - len(want):] == want


# --------------------------------------------------------------------------
# Completion


def complete(doc: Document, pos: Position) -> list[Item]:
    """What may be written at ``pos``, best first (the editor filters by the word typed)."""
    place = place_of(doc, pos)
    if place.in_comment:
        return []
    head = place.head
    stripped = head.strip()
    if not place.in_scenes:
        found = _before_scenes(doc, place, stripped)
    else:
        found = _in_beat(doc, head, stripped)
    seen: dict[str, Item] = {}
    for item in sorted(found, key=lambda i: i.rank):  # a word that is two things: the likelier one
        seen.setdefault(item.label, item)
    return sorted(seen.values(), key=lambda i: (i.rank, i.label.lower()))


def _before_scenes(doc: Document, place: Place, stripped: str) -> list[Item]:
    head = place.head
    kind = header_kind(head) if stripped else None
    title = re.match(r"\s*([A-Za-z][A-Za-z ]*?)\s*:", head)
    if not stripped and (place.block is None or not re.match(r"\s", head)):
        return _line_openers(doc, first_scene=not doc.story.scenes)
    if kind == "style":
        if re.search(r"(^|\W)like(\s+an?)?\s*$", head, re.I):
            return _styles(doc)
        return []
    if kind == "prop":
        return _prop(doc, head)
    if kind == "crowd":
        return []
    key = TITLE_KEYS.get(" ".join(title.group(1).lower().split())) if title else None
    if key == "motions":
        return _libraries(doc, rank=1)
    if key is not None:
        return []
    if place.block == "style":
        return _keywords(phrases("style_sentence")) if not stripped else _style_more(head)
    if place.block == "cast":
        return _cast(doc, head) if re.match(r"\s*[A-Z][A-Z0-9_]*\s*:", head) else []
    if place.block == "table":
        words = _actions(doc, doc.default_library(), third=False)
        if stripped and not re.search(r"\bagainst\b", head, re.I):
            words.append(Item("against", "keyword", "table row", insert="against ", rank=1))
        return words
    if place.block == "crowd":
        return _crowd(doc, head, stripped)
    return _line_openers(doc, first_scene=True)


def _line_openers(doc: Document, *, first_scene: bool) -> list[Item]:
    items = [Item(f"{name}:", "title key", "title page", insert=f"{name}: ", rank=3)
             for name in TITLE_KEY_NAMES.values()]
    for rule in ("style_header", "cast_header", "table_header", "crowd_header", "prop_line"):
        for p in phrases(rule):
            label = p.text.upper() + (":" if p.next in (None, "COLON") else "")
            items.append(Item(label, "keyword", "header", insert=label + " ", rank=2))
    items += [Item(h.strip(), "keyword", "scene heading", insert=h, rank=1 if first_scene else 4)
              for h in HEADINGS]
    return items


def _style_more(head: str) -> list[Item]:
    """After the start of a style sentence: the rest of its phrase (``from the opponent``, ``weight``)."""
    return [i for i in _keywords(inner_phrases("style_sentence") + inner_phrases("opponent")
                                 + inner_phrases("weight") + inner_phrases("ranged_damage"))
            if not _ends_with(head, i.label)]


def _cast(doc: Document, head: str) -> list[Item]:
    if re.search(r"\bfacing\s*$", head, re.I):
        return [i for i in _names(doc) if i.kind == "character"]
    if re.search(r"\bteam\s*$", head, re.I):
        return [Item(t, "team", "team", rank=1) for t in doc.teams()]
    if re.search(r"\b(at|intelligence|enters(\s+(at|from))?)\s*$", head, re.I):
        return []
    fields = [i for i in _keywords(inner_phrases("cast_field"), rank=3)]
    return _styles(doc, rank=1) + _libraries(doc, rank=2) + fields + _colours()


def _prop(doc: Document, head: str) -> list[Item]:
    if not re.search(r":", head):
        return []
    if not re.search(r"\bbox\b", head, re.I):
        return _keywords([p for p in inner_phrases("prop_line") if p.next == "distance"][:1])
    return _keywords(inner_phrases("prop_field"), rank=2) + _colours()


def _crowd(doc: Document, head: str, stripped: str) -> list[Item]:
    if not stripped:
        return (_keywords(phrases("crowd_layout"), rank=1) + _beat_openers(doc, rank=2)
                + [Item("pairs of", "keyword", "crowd pairs", insert="pairs of ", rank=3)])
    if re.match(r"\s*\d+\s*$", head):
        return [Item("pairs of", "keyword", "crowd pairs", insert="pairs of ", rank=1)]
    if re.search(r"\bpairs\s+of\s*$", head, re.I):
        return _libraries(doc, rank=1)
    if re.search(r"\bpairs\s+of\b", head, re.I):
        return _styles(doc) + _keywords(inner_phrases("crowd_field"), rank=2)
    if re.match(r"\s*(on|in)\b", head, re.I):
        return []
    return _in_beat(doc, head, stripped)


def _beat_openers(doc: Document, rank: int = 1) -> list[Item]:
    openers = phrases("prefix") + phrases("clause")
    if doc.crowds():  # each pair, the red side: only where a crowd can be meant
        openers += phrases("subject_part")
    return _names(doc) + _keywords(openers, rank=rank, capital=True)


def _in_beat(doc: Document, head: str, stripped: str) -> list[Item]:
    # the beat after a prefix ("At 0:20, ", "When HERO reaches the last check point, ")
    opened = _PREFIX.match(head)
    if opened:
        head = opened.group(1)
        stripped = head.strip()
    if not stripped:
        return _beat_openers(doc)
    names = subject_names_in(head)
    library = doc.library_of(names[0] if names else None)
    if re.search(r"(^|\W)like(\s+an?)?\s*$", head, re.I):
        return _styles(doc)
    # "fights with the " running and boxing " motions": a library, then "and" another or "motions"
    if _FIGHTS_WITH.search(head):
        return _libraries(doc, rank=1)
    if _FIGHTS_WITH_LIBRARY.search(head):
        return [Item("motions", "keyword", "ends the list of libraries", insert="motions.", rank=1),
                Item("and", "keyword", "another library", insert="and ", rank=2)]
    joined = re.match(r"(.*?)(?:,|\band)\s*\Z", head, re.I | re.S)
    if joined and _only_names_before(joined.group(1)):  # "HERO, " / "HERO and ": another name
        return _names(doc)
    # a keyword phrase that a subject follows (fights, chases, knocks down, CUT TO, of, ...), or
    # an action (a rule's ..._words: "lands a" right hook)
    for p in inner_phrases("clause") + inner_phrases("prefix") + inner_phrases("qualifier"):
        if not _ends_with(head, p.text):
            continue
        if p.next in ("subject", "NAME"):
            return _names(doc)
        if p.next is not None and p.next.endswith("_words"):
            return _actions(doc, library, third=False, rank=1)
    # a subject inside a beat, and the keywords that follow it (When HERO reaches the, knocks BRUTE down)
    after = _after_inner_subject(head)
    if after:
        if re.match(r"\s*when\b", head, re.I):  # a prefix takes no qualifier
            return after
        return after + _keywords([p for p in inner_phrases("qualifier") if p.words[0] != "and"], rank=2)
    modal = any(_ends_with(head, m) for m in forms("MODAL"))
    if modal:
        return _actions(doc, library, third=False, rank=1)
    if _only_names_before(head):
        verbs = phrases("clause", after=("subject", "NAME"))
        single = len(names) == 1
        return (_keywords(verbs, rank=1) + _keywords([Phrase((m,), "action_words", "modality")
                                                       for m in forms("MODAL")], rank=2)
                + _actions(doc, library, third=single, rank=2))
    if re.match(r"\s*(the\s+)?camera\b|\s*cut\b", head, re.I):
        if _ends_with(head, "from"):
            return [Item(v, "keyword", "viewpoint", insert=v + " ", rank=1) for v in forms("VIEWPOINT")]
        return _keywords(inner_phrases("camera_option"), rank=1) + _names(doc)
    qualifiers = [p for p in inner_phrases("qualifier") if p.words[0] != "and"]  # "and" only in between
    return (_keywords(qualifiers, rank=1)
            + _actions(doc, library, third=len(names) == 1, rank=3))


def _after_inner_subject(head: str) -> list[Item]:
    found: list[Phrase] = []
    for rule in ("clause", "prefix"):
        for before, phrase in around_subject(rule):
            pattern = r"(?:^|\s)" + r"\s+".join(re.escape(w) for w in " ".join(before).split()) + r"\s+(.*)\Z"
            m = None
            for m in re.finditer(pattern, head, re.I | re.S):
                pass  # the last occurrence
            if m is not None and _only_names_before(m.group(1)):
                found.append(phrase)
    return _keywords(found, rank=1)


_NAME = re.compile(r"[A-Z][A-Z0-9_]*(?![A-Za-z0-9_])")
_FIGHTS_WITH = re.compile(r"\bfights?\s+with(\s+the)?(\s+[a-z][a-z0-9_]*\s+and)*\s+\Z", re.I)
"""``fights with the `` (or ``... the running and ``): a motion library comes next."""
_FIGHTS_WITH_LIBRARY = re.compile(r"\bfights?\s+with(\s+the)?(\s+(?!the\b)[a-z][a-z0-9_]*\s+and)*"
                                  r"\s+(?!the\b|and\b)[a-z][a-z0-9_]*\s+\Z", re.I)
"""``fights with the boxing ``: "motions" (or "and" another library) comes next."""
_PREFIX = re.compile(r"\s*(?:(?:at|from)\s+(?:\+?\([^)]*\)|[^,(]+)|when\s.*?\bcheck[\s-]?points?\b(?:\s+\d+)?)"
                     r"\s*,(.*)\Z", re.I | re.S)
"""A beat's time or place before its comma (``At 0:20,``, ``At (9, 14),``, ``When HERO reaches the
last check point,``): what follows it is the beat proper."""


def subject_names_in(head: str) -> list[str]:
    return [n for n in _NAME.findall(head) if n not in C.RESERVED_NAMES]


def _only_names_before(head: str) -> bool:
    """The text is a subject so far: names, commas, ``and``, a crowd's side or pairs."""
    rest = re.sub(r"[A-Z][A-Z0-9_]*(['\u2019]s\s+(red|blue)\s+side|['\u2019]s\s+pairs)?", " N ", head)
    rest = re.sub(r"\b(the\s+(red|blue)\s+side|each\s+pair(\s+of\s+N)?)\b", " N ", rest, flags=re.I)
    tokens = re.findall(r"\w+|,", rest)
    return bool(tokens) and all(t in ("N", ",") or t.lower() == "and" for t in tokens) and tokens[-1] == "N"


# --------------------------------------------------------------------------
# Hover


def hover(doc: Document, pos: Position) -> tuple[str, Span] | None:
    """Markdown about the thing at ``pos`` and the span it covers, or None."""
    leaf = doc.leaf_at(pos)
    if leaf is None:
        return None
    node = leaf.node
    if isinstance(node, ast.Name):
        text = _hover_name(doc, node.text)
    elif isinstance(node, ast.Word):
        text = _hover_word(doc, node.text)
    elif isinstance(node, ast.ActionWords):
        text = _hover_action(doc, node, leaf.beat)
    else:
        text = None
    return (text, node.span) if text else None


def _hover_name(doc: Document, name: str) -> str | None:
    for cm in doc.story.cast:
        if cm.name.text == name:
            return _character_card(doc, name, doc.text_of(cm.span).strip())
    m = doc.member(name)
    if m is not None and m.crowd is not None:
        line = doc.text_of(m.span).strip()
        side = f", the {m.side} side, pair {m.pair + 1}" if m.side and m.pair is not None else ""
        return _character_card(doc, name, line, f"made by the crowd {m.crowd}{side}")
    for p in doc.props():
        if p.name.text == name:
            return f"**{name}**: prop\n\n```story\n{doc.text_of(p.span).strip()}\n```"
    for c in doc.crowds():
        if c.name.text == name:
            lines = [doc.text_of(c.name.span)] + [doc.text_of(x.span).strip() for x in (*c.pairs, *c.layouts)]
            count = sum(1 for mm in (doc.resolved.members if doc.resolved else ()) if mm.crowd == name)
            return f"**{name}**: crowd of {count} fighters\n\n```story\nCROWD " + "\n    ".join(lines) + "\n```"
    team = [cm.name.text for cm in doc.story.cast if cm.team is not None and cm.team.text == name]
    if team:
        return f"**{name}**: team of " + ", ".join(team)
    return None


def _character_card(doc: Document, name: str, line: str, note: str | None = None) -> str:
    m = doc.member(name)
    out = f"**{name}**: character" + (f" ({note})" if note else "") + f"\n\n```story\n{line}\n```"
    if m is not None:
        out += (f"\n\nmotions **{m.library}**, style **{m.style.name}**, intelligence {m.intelligence}, "
                f"starts at ({m.start[0]:g}, {m.start[1]:g})" + (f", enters at {m.enters:g} s" if m.enters else ""))
    return out


def _hover_word(doc: Document, word: str) -> str | None:
    style = _style(doc, word)
    if style is not None:
        return style
    if word in doc.catalog.names() or word in doc.catalog.role_words():
        lib = doc.catalog.role_words().get(word, word)
        info = doc.catalog.info(lib)
        if info is None:
            return None
        base = sorted(info.categories or {})
        return (f"**{word}**: motion library {lib}" + ("" if lib == word else " (role word)")
                + f", top speed {info.top_speed:.2f} m/s\n\nactions: " + ", ".join(base or sorted(info.tags)))
    colour = C.COLOUR_ALIASES.get(word, word)
    if colour in C.PALETTE:
        return f"**{word}**: colour {C.PALETTE[colour]} (sRGB)"
    return None


def _style(doc: Document, name: str) -> str | None:
    terms = None
    if doc.resolved is not None:
        for m in doc.resolved.members:
            if m.style.name == name:
                terms = (m.style.competitive, m.style.cooperative)
                break
    if terms is None and name in C.BUILTIN_STYLES:
        terms = C.BUILTIN_STYLES[name]
    defined = doc.defined_styles().get(name)
    if terms is None and defined is None:
        return None
    comp_fields = ["w_q", "q_d", "w_r", "r_d", "w_b_short", "w_b_long", "w_d", "w_s", "w_catch", "w_caught",
                   "w_repeat"]
    if terms is None:
        terms = _fold(doc, name)
    where = "built-in style" if name in C.BUILTIN_STYLES else f"style (line {defined.span.line})" if defined else "style"
    like = f", like {defined.like.text}" if defined is not None and defined.like is not None else ""
    out = f"**{name}**: {where}{like}\n\n| weight | value |\n|---|---|\n"
    if terms is not None:
        comp, coop = terms
        for f in comp_fields:
            out += f"| {f} ({FIELD_WORDS[f]}) | {getattr(comp, f):g} |\n"
        for f, label in (("w_q", "coop_w_q"), ("w_p", "w_p"), ("w_a", "w_a")):
            out += f"| cooperative {f} ({FIELD_WORDS[label]}) | {getattr(coop, f):g} |\n"
    return out


def _fold(doc: Document, name: str) -> tuple[CompetitiveTerms, CooperativeTerms]:
    """A defined style no character starts with, folded along its ``like`` chain as the compiler
    folds it (the resolver hands out only the styles its characters use)."""
    defs = doc.defined_styles()
    chain: list[str] = []
    other: str | None = name
    while other in defs and other not in chain:
        chain.append(other)
        like = defs[other].like
        other = like.text if like is not None else None
    comp, coop = C.BUILTIN_STYLES.get(other, C.BASE_STYLE) if other else C.BASE_STYLE
    for style in reversed(chain):
        for s in defs[style].settings:
            if s.key in _COOPERATIVE:
                coop = replace(coop, **{_COOPERATIVE[s.key]: s.value})
            else:
                comp = replace(comp, **{s.key: s.value})
    return comp, coop


_COOPERATIVE = {"coop_w_q": "w_q", "w_p": "w_p", "w_a": "w_a"}


def _hover_action(doc: Document, node: ast.ActionWords, beat: object) -> str | None:
    names = subject_names(beat) if beat is not None else []
    if isinstance(beat, ast.TableRow):
        names = []
    library = doc.library_of(names[0] if names else None)
    info = doc.catalog.info(library) if library else None
    if info is None:
        return None
    found = action_tags(node.words, info.tags, info.categories)
    whose = f"{names[0]}'s library {library}" if names else f"the library {library}"
    if isinstance(found, UnknownWord):
        return f'"{node.text}": "{found.word}" names no action of {whose}'
    return f"**{node.text}**: tags " + ", ".join(f"`{t}`" for t in found) + f" ({whose})"


# --------------------------------------------------------------------------
# Outline


@dataclass(frozen=True)
class Symbol:
    """One entry of the story's outline: a style, character, prop, crowd or scene."""

    name: str
    kind: str
    span: Span
    """The whole construct."""
    name_span: Span
    """Its name (or heading)."""


def outline(doc: Document) -> list[Symbol]:
    """The story's definitions and scenes, in the order written."""
    out = [Symbol(d.name.text, "style", d.span, d.name.span) for d in doc.story.styles]
    out += [Symbol(cm.name.text, "character", cm.span, cm.name.span) for cm in doc.story.cast]
    out += [Symbol(p.name.text, "prop", p.span, p.name.span) for p in doc.story.props]
    out += [Symbol(c.name.text, "crowd", c.span, c.name.span) for c in doc.story.crowds]
    for scene in doc.story.scenes:
        heading = Span(scene.span.line, scene.span.column, scene.span.line,
                       scene.span.column + len(doc.line(scene.span.line - 1).strip()), scene.span.file)
        out.append(Symbol(doc.line(scene.span.line - 1).strip() or scene.heading, "scene", scene.span, heading))
    return sorted(out, key=lambda s: (s.span.line, s.span.column))


# --------------------------------------------------------------------------
# Definition


def definition(doc: Document, pos: Position) -> Location | None:
    leaf = doc.leaf_at(pos)
    if leaf is None:
        return None
    node = leaf.node
    if isinstance(node, ast.Name):
        name = node.text
        for cm in doc.story.cast:
            if cm.name.text == name:
                return Location(doc.filename, cm.name.span)
        for p in doc.props():
            if p.name.text == name:
                return Location(doc.filename, p.name.span)
        for c in doc.crowds():
            if c.name.text == name:
                return Location(doc.filename, c.name.span)
        m = doc.member(name)
        if m is not None:
            return Location(doc.filename, m.span)
        return None
    if isinstance(node, ast.Word):
        d = doc.defined_styles().get(node.text)
        if d is not None:
            return Location(doc.filename, d.name.span)
        if node.text in C.BUILTIN_STYLES:
            path = Path(C.__file__)
            for i, line in enumerate(path.read_text(encoding="utf-8").splitlines()):
                if line.strip().startswith(f'"{node.text}":'):
                    return Location(str(path), None, i)
    return None


__all__ = ["complete", "hover", "definition", "outline", "Item", "Location", "Symbol", "place_of", "header_kind", "HEADINGS"]
