"""Action words -> the motion library's tags: ``falls`` -> fall, ``gets up`` -> get_up, ``right jab`` -> jab + right.

A story names actions the way an animator says them: a verb in the third
person (``BRUTE falls``, ``HERO parries``), a noun (``duck against right
jab``), with modifiers (``throws a right jab``).  Each word is lemmatised by a
few English rules and kept only if the lemma is a tag of the character's
library, so the rules never have to be right about English in general: they
only have to reach a tag.  Two neighbouring words may form one tag
(``steps back`` -> step_back, ``body shot`` -> body_shot).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

FILLERS = frozenset({"a", "an", "the", "with", "his", "her", "its", "their", "one", "some", "to"})
"""Words that never name a tag (``throws a jab with the right``)."""

LIGHT_VERBS = frozenset({
    "throw", "throws", "do", "does", "perform", "performs", "land", "lands", "make", "makes",
    "use", "uses", "give", "gives", "try", "tries", "attempt", "attempts",
})
"""Verbs that only introduce the action when it follows (``throws a right jab``)."""

PARTICLES = frozenset({"down", "over", "again", "away", "around", "hard"})
"""Words that may follow an action without naming a tag (``falls down``)."""

IRREGULAR = {
    "fell": "fall", "fallen": "fall", "got": "get", "gotten": "get", "ran": "run", "caught": "catch",
    "threw": "throw", "stood": "stand", "lost": "lose", "struck": "hit", "ducked": "duck",
}


def lemmas(word: str) -> list[str]:
    """Candidate base forms of ``word``, most literal first."""
    w = word.lower().replace("-", "_")
    out = [w]
    if w in IRREGULAR:
        out.append(IRREGULAR[w])
    if w.endswith("ies") and len(w) > 4:
        out.append(w[:-3] + "y")
    if w.endswith("es") and len(w) > 3:
        out.append(w[:-2])
    if w.endswith("s") and len(w) > 2:
        out.append(w[:-1])
    if w.endswith("ing") and len(w) > 5:
        stem = w[:-3]
        out += [stem, stem + "e"]
        if len(stem) > 2 and stem[-1] == stem[-2]:
            out.append(stem[:-1])
    if w.endswith("ed") and len(w) > 4:
        stem = w[:-2]
        out += [stem, w[:-1]]
        if stem.endswith("i"):
            out.append(stem[:-1] + "y")
        if len(stem) > 2 and stem[-1] == stem[-2]:
            out.append(stem[:-1])
    seen: list[str] = []
    for c in out:
        if c not in seen:
            seen.append(c)
    return seen


def third_person(verb: str) -> str:
    """``jab`` -> jabs, ``punch`` -> punches, ``parry`` -> parries, ``get_up`` -> gets up."""
    head, _, rest = verb.partition("_")
    if head.endswith(("ch", "sh", "ss", "x")):
        head += "es"
    elif head.endswith("y") and len(head) > 1 and head[-2] not in "aeiou":
        head = head[:-1] + "ies"
    else:
        head += "s"
    return f"{head} {rest.replace('_', ' ')}" if rest else head


def spoken_forms(tags: Iterable[str]) -> dict[str, str]:
    """Every way the story may write a tag (``get up``, ``gets up``, ``get_up``) -> the tag."""
    forms: dict[str, str] = {}
    for tag in sorted(tags):
        forms.setdefault(tag, tag)
        forms.setdefault(tag.replace("_", " "), tag)
        forms.setdefault(third_person(tag), tag)
    return forms


@dataclass(frozen=True)
class UnknownWord:
    """The word at ``index`` of the phrase names no tag; ``suggestion`` is the nearest spoken form."""

    index: int
    word: str


def action_tags(
    words: Sequence[str], tags: frozenset[str], categories: dict[str, str] | None = None,
) -> tuple[str, ...] | UnknownWord:
    """The tags ``words`` name (base actions first, then the rest, each group sorted).

    Returns ``UnknownWord`` for the first word that names no tag of ``tags``.
    """
    found: list[str] = []
    i, n = 0, len(words)
    if n > 1 and words[0].lower() in LIGHT_VERBS:
        i = 1
    while i < n:
        w = words[i].lower()
        if i + 1 < n:
            joined = _joined(w, words[i + 1].lower(), tags)
            if joined:
                found.append(joined)
                i += 2
                continue
        tag = next((c for c in lemmas(w) if c in tags), None)
        if tag is not None:
            found.append(tag)
        elif w in FILLERS or (w in PARTICLES and found):
            pass
        else:
            return UnknownWord(i, words[i])
        i += 1
    if not found:
        return UnknownWord(max(0, n - 1), words[-1] if words else "")
    unique = sorted(set(found))
    base = set(categories or ())
    return tuple([t for t in unique if t in base] + [t for t in unique if t not in base])


def _joined(first: str, second: str, tags: frozenset[str]) -> str | None:
    for a in lemmas(first):
        for b in lemmas(second):
            if f"{a}_{b}" in tags:
                return f"{a}_{b}"
    return None
