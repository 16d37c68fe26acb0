"""The language's keywords and phrases, read from the grammar (``dsl/story.lark``), for completion.

Nothing here is a hand copy of the language: the words a keyword may be written as come from its
terminal's regular expression (``/fights?(?![\\w-])/i`` -> fight, fights), and the phrases that
open a line or follow a subject come from the grammar's rules (``subject _KNOCK _DOWN subject`` ->
"knocks down", followed by a subject).  A beat added to ``story.lark`` is offered without a change
here.  ``PREFERRED`` only picks, for a few keywords inside a phrase, the spelling that reads best
(``a`` rather than ``an``); a keyword it does not know is written in its shortest form.
"""

from __future__ import annotations

import itertools
import re
import re._parser as sre  # the standard library's regex parser: the grammar's terminals as trees
from dataclasses import dataclass
from functools import lru_cache

from dsl.parser import grammar

MAX_FORMS = 64
"""Spellings generated per terminal at most (the camera's SHOT has a few dozen)."""

PREFERRED = {
    "_A": "a", "_PATHS": "paths", "_DEFENCES": "defences", "_CHECKPOINT": "check point",
    "_OPPONENT": "opponent", "_THE_OR_ITS": "the", "_BEFORE": "before", "_METRES": "m",
    "_SECONDS": "s", "_DEGREES": "deg", "_DIRECTIONS": "directions",
}
"""Ours: the spelling of a keyword inside a phrase, where the shortest one reads badly."""

SCREENPLAY_CAPITALS = frozenset({"_CAMERA", "_CUT"})
"""Keywords a screenplay writes in capitals (``CAMERA follows``, ``CUT TO``), and the word after
``CUT``."""

_LINE_ENDS = frozenset({"DOT", "COMMA", "COLON"})


# --------------------------------------------------------------------------
# Terminals -> the words they match


def _alternatives(items: list) -> list[str]:  # type: ignore[type-arg]
    """Strings a parsed regex matches, taking every optional part both absent and present once."""
    choices: list[list[str]] = []
    for op, arg in items:
        name = str(op)
        if name == "LITERAL":
            choices.append([chr(arg)])
        elif name == "IN":
            first = arg[0]
            if str(first[0]) == "NEGATE":
                return []
            if str(first[0]) == "CATEGORY":
                choices.append([" "] if str(first[1]) == "CATEGORY_SPACE" else [])
            elif str(first[0]) == "LITERAL":
                choices.append([chr(first[1])])
            elif str(first[0]) == "RANGE":
                return []
            if not choices[-1]:
                return []
        elif name in ("MAX_REPEAT", "MIN_REPEAT"):
            low, high, sub = arg
            inner = _alternatives(list(sub))
            if high is sre.MAXREPEAT or high > 1:
                # only white space may repeat (``runs\s+away``); anything else is a name or number
                if inner != [" "]:
                    return []
            choices.append(([""] if low == 0 else []) + inner)
        elif name == "SUBPATTERN":
            choices.append(_alternatives(list(arg[-1])))
        elif name == "BRANCH":
            choices.append([s for alt in arg[1] for s in _alternatives(list(alt))])
        elif name in ("ASSERT_NOT", "ASSERT", "AT"):
            continue
        elif name == "CATEGORY":
            choices.append([" "] if str(arg) == "CATEGORY_SPACE" else [])
        else:
            return []
        if not choices[-1]:
            return []
    out: list[str] = []
    for combo in itertools.islice(itertools.product(*choices), MAX_FORMS * 4):
        out.append("".join(combo))
    return out


@lru_cache(maxsize=None)
def forms(terminal: str) -> tuple[str, ...]:
    """Ways to write a keyword terminal (``_FIGHT`` -> fight, fights), or () when it names a value
    (NAME, NUMBER, a time): a terminal whose regex repeats anything but white space."""
    try:
        pattern = grammar().get_terminal(terminal).pattern
    except KeyError:
        return ()
    if pattern.type == "str":
        return (pattern.value,) if re.fullmatch(r"[A-Za-z]+", pattern.value) else ()
    try:
        parsed = sre.parse(pattern.to_regexp())
    except re.error:
        return ()
    seen: dict[str, None] = {}
    for text in _alternatives(list(parsed)):
        text = " ".join(text.split())
        if text and re.fullmatch(r"[A-Za-z][A-Za-z '\u2019./-]*", text):
            seen.setdefault(text, None)
    return tuple(list(seen)[:MAX_FORMS])


def word_of(terminal: str) -> str | None:
    """The one spelling of a keyword used inside a phrase."""
    if terminal in PREFERRED:
        return PREFERRED[terminal]
    found = forms(terminal)
    return min(found, key=lambda f: (len(f), f)) if found else None


def is_keyword(terminal: str) -> bool:
    return terminal.startswith("_") and not terminal.startswith("__") and bool(forms(terminal))


# --------------------------------------------------------------------------
# Rules -> phrases


@dataclass(frozen=True)
class Phrase:
    """Keywords as written in a rule, and what the rule expects after them."""

    words: tuple[str, ...]
    """One spelling per keyword (the first keyword: each of its spellings, one phrase each)."""
    next: str | None
    """The symbol after the keywords (``subject``, ``WORD``, ``time``, ...), None at the end."""
    rule: str
    """The rule's name in the tree (its alias: ``knock_down``, ``fights_like``)."""

    @property
    def text(self) -> str:
        return " ".join(self.words)


def _expansions(rule: str) -> list[tuple[list[str], str]]:
    """(symbols, alias) of every expansion of ``rule``, rules starting with "_" inlined."""
    out = []
    for r in grammar().rules:
        if r.origin.name == rule:
            out.append(([s.name for s in r.expansion], r.alias or rule))
    return out


def _spell(symbols: list[str], start: int) -> tuple[list[tuple[str, ...]], int]:
    """Spellings of the keywords from ``start``, and the index of the first symbol after them."""
    words: list[tuple[str, ...]] = []
    verb_seen = False
    i = start
    while i < len(symbols):
        s = symbols[i]
        if s.startswith("_") and not s.startswith("__") and s.lower() == s:  # an inlined rule (_camera)
            inner = [exp for exp, _ in _expansions(s)]
            if not inner or not all(is_keyword(t) for t in inner[0]):
                break
            spelt = [" ".join(word_of(t) or "" for t in exp) for exp in inner]
            words.append(tuple(dict.fromkeys(_capitals(exp, w) for exp, w in zip(inner, spelt))))
        elif is_keyword(s):
            # the first keyword (the verb: fight, fights) in each spelling; the rest in one
            if verb_seen:
                spellings = (word_of(s),)
            elif words:  # after the camera (one subject): the verb in the third person only
                spellings = (max(forms(s), key=len),)
            else:
                spellings = forms(s)
            verb_seen = True
            if i > 0 and symbols[i - 1] == "_CUT":
                spellings = tuple(w.upper() for w in spellings if w)  # CUT TO
            words.append(tuple(_capitals([s], w) for w in spellings if w))
        elif not s.startswith("_") and s.isupper() and s not in _LINE_ENDS and 0 < len(forms(s)) <= 2:
            # a value keyword of two spellings at most (SIDE: red, blue; CURVE: spiral, circle)
            words.append(tuple(forms(s)))
        else:
            break
        i += 1
    return words, i


def _capitals(terminals: list[str], text: str) -> str:
    if terminals and terminals[0] in SCREENPLAY_CAPITALS:
        return text.upper() if terminals[0] == "_CUT" else text.replace("camera", "CAMERA")
    return text


@lru_cache(maxsize=None)
def _phrases(rule: str, after: tuple[str, ...]) -> tuple[Phrase, ...]:
    return tuple(_find_phrases(rule, after))


def phrases(rule: str, *, after: tuple[str, ...] = ()) -> list[Phrase]:
    """Every keyword phrase that opens an expansion of ``rule`` (after a first symbol in ``after``,
    when one is given: the verbs after ``subject``)."""
    return list(_phrases(rule, after))


def _find_phrases(rule: str, after: tuple[str, ...]) -> list[Phrase]:
    out: dict[tuple[tuple[str, ...], str | None, str], None] = {}
    for symbols, alias in _expansions(rule):
        starts = []
        if after:
            if symbols and symbols[0] in after:
                starts = [1]
        else:
            starts = [0]
        for start in starts:
            words, end = _spell(symbols, start)
            if not words:
                continue
            nxt = symbols[end] if end < len(symbols) else None
            for combo in itertools.islice(itertools.product(*words), MAX_FORMS):
                out.setdefault((tuple(combo), nxt, alias), None)
    return [Phrase(w, n, r) for (w, n, r) in out]


def inner_phrases(rule: str) -> list[Phrase]:
    """Keyword runs anywhere inside ``rule``'s expansions (``_KNOCK _DOWN`` before ``subject``)."""
    return list(_inner_phrases(rule))


@lru_cache(maxsize=None)
def _inner_phrases(rule: str) -> tuple[Phrase, ...]:
    out: dict[tuple[tuple[str, ...], str | None, str], None] = {}
    for symbols, alias in _expansions(rule):
        i = 0
        while i < len(symbols):
            words, end = _spell(symbols, i)
            if words:
                nxt = symbols[end] if end < len(symbols) else None
                for combo in itertools.islice(itertools.product(*words), MAX_FORMS):
                    out.setdefault((tuple(combo), nxt, alias), None)
                i = end
            else:
                i += 1
    return tuple(Phrase(w, n, r) for (w, n, r) in out)


@lru_cache(maxsize=None)
def around_subject(rule: str) -> tuple[tuple[tuple[str, ...], Phrase], ...]:
    """(the keywords before a subject, the phrase after it) for each subject inside an expansion
    of ``rule`` with keywords on both sides: ``when`` HERO ``reaches the``, ``knocks`` BRUTE
    ``down``, ``hits`` BRUTE ``with a``."""
    out: dict[tuple[tuple[str, ...], tuple[str, ...], str | None, str], None] = {}
    for symbols, alias in _expansions(rule):
        for i, s in enumerate(symbols):
            if s != "subject":
                continue
            j = i
            while j > 0 and is_keyword(symbols[j - 1]):
                j -= 1
            if j == i:
                continue
            before, _ = _spell(symbols, j)
            after, end = _spell(symbols, i + 1)
            if not after:
                continue
            nxt = symbols[end] if end < len(symbols) else None
            for b in itertools.islice(itertools.product(*before), MAX_FORMS):
                for a in itertools.islice(itertools.product(*after), MAX_FORMS):
                    out.setdefault((tuple(b), tuple(a), nxt, alias), None)
    return tuple((b, Phrase(a, n, r)) for (b, a, n, r) in out)


def capitalised(text: str) -> str:
    """A phrase as it opens a line (``at`` -> ``At``; ``CAMERA follows`` stays)."""
    return text[:1].upper() + text[1:]


__all__ = ["forms", "word_of", "phrases", "inner_phrases", "around_subject", "Phrase", "capitalised",
           "is_keyword"]
