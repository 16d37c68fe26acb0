"""The TextMate grammar of ``.story`` files (editors' syntax colouring), built from the parser's tables.

``python -m runtime.lsp.textmate`` writes ``editors/vscode/syntaxes/story.tmLanguage.json``.  The
regular expressions come from ``dsl/story.lark`` and ``dsl/parser.py``: the title page keys
(``TITLE_KEYS``), the words that open a header and a scene heading, the units of times, distances,
speeds and angles, the shape of a NAME and a colour, and every keyword (each spelling of each
keyword terminal, ``runtime.lsp.keywords.forms``).  ``tests/test_grammar.py`` checks that the
committed file is the one this module builds (so a keyword added to the grammar shows up as a
stale file, with the command to run) and tokenises every story of ``stories/`` with it.

Scopes follow TextMate's naming conventions, so that every colour theme paints them:

| what | scope |
|---|---|
| title page key (``Title:``) | ``keyword.other.title-key.story``; its value ``string.unquoted.title-value.story`` |
| header word (``STYLE``, ``CAST``, ``PROP``, ``TABLE``, ``CROWD``) | ``keyword.other.header.story`` |
| a style defined / inherited | ``entity.name.type.style.story`` / ``entity.other.inherited-class.style.story`` |
| scene heading (``EXT. STREET - NIGHT``) | ``entity.name.section.scene-heading.story`` |
| a NAME (character, prop, crowd, team) | ``variable.other.name.story``; on its CAST line ``entity.name.character.story``; after PROP / CROWD ``entity.name.prop.story`` / ``entity.name.crowd.story`` |
| time / distance / speed / angle / frame rate | ``constant.numeric.{time,distance,speed,angle,frame-rate}.story`` |
| point ``(x, y)`` | ``meta.point.story`` with ``constant.numeric.point.story`` coordinates |
| other numbers | ``constant.numeric.story`` |
| keywords | ``keyword.other.story`` |
| ``#rrggbb`` | ``constant.other.color.rgb-value.story`` |
| comments | ``comment.line.number-sign.story`` |
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

from compiler.constants import PALETTE, RESERVED_NAMES
from dsl.parser import TITLE_KEYS, grammar

from .keywords import forms

GRAMMAR_PATH = Path(__file__).resolve().parents[2] / "editors" / "vscode" / "syntaxes" / "story.tmLanguage.json"
"""Where the grammar lives in the repository (the VS Code extension reads it from there)."""


def _terminal(name: str) -> str:
    """A terminal's regex as the parser uses it (Python syntax, which Oniguruma reads the same here)."""
    return grammar().get_terminal(name).pattern.to_regexp()


def _alternation(words: list[str]) -> str:
    """Words (a space: any white space or hyphens, as in ``close-up``), longest first so that
    ``must not`` beats ``must``."""
    escaped = [r"[\s-]+".join(re.escape(part) for part in w.split()) for w in
               sorted(set(words), key=lambda w: (-len(w), w))]
    return "(?:" + "|".join(escaped) + ")"


def _keywords() -> list[str]:
    """Every spelling of every keyword terminal, except the colour words (red, blue: a side or a
    colour), which stay plain words."""
    out: set[str] = set()
    for t in grammar().terminals:
        if t.name.startswith("__"):
            continue
        for f in forms(t.name):
            if f.lower() not in PALETTE:
                out.add(f.lower())
    return sorted(out)


def build() -> dict:  # type: ignore[type-arg]
    number = _terminal("NUMBER").replace("(", "(?:")
    heading = _terminal("HEADING")
    rest_of_line = "[^\n]*"
    if rest_of_line not in heading:
        raise ValueError("HEADING no longer ends with [^\\n]*: update runtime/lsp/textmate.py")
    heading = heading.replace(rest_of_line, "[^#]*")
    name = _terminal("NAME")
    not_reserved = "(?!" + _alternation(sorted(RESERVED_NAMES)) + "(?![A-Za-z0-9_]))"
    name_re = "(?<![A-Za-z0-9_])" + not_reserved + name
    style_word = r"[a-z][a-z0-9_]*(?:-[a-z0-9_]+)*"
    title_keys = "(?i:" + _alternation(list(TITLE_KEYS)) + ")"

    def value(unit_terminals: list[str], scope: str) -> dict:  # type: ignore[type-arg]
        units = "|".join(_terminal(t) for t in unit_terminals)
        return {"match": rf"(?<![\w.]){number}\s*(?:{units})", "name": f"constant.numeric.{scope}.story"}

    header = {
        "patterns": [
            {"match": rf"^\s*({_terminal('_STYLE')})\s+({style_word})(?:\s*,?\s*({_terminal('_LIKE')})"
                      rf"\s+(?:({_terminal('_A')})\s+)?({style_word}))?\s*(:)?",
             "captures": {"1": {"name": "keyword.other.header.story"}, "2": {"name": "entity.name.type.style.story"},
                          "3": {"name": "keyword.other.story"}, "4": {"name": "keyword.other.story"},
                          "5": {"name": "entity.other.inherited-class.style.story"},
                          "6": {"name": "punctuation.separator.story"}}},
            {"match": rf"^\s*({_terminal('_CAST')}|{_terminal('_TABLE')})\s*(:)?",
             "captures": {"1": {"name": "keyword.other.header.story"}, "2": {"name": "punctuation.separator.story"}}},
            {"match": rf"^\s*({_terminal('_CROWD')})\s+({name})",
             "captures": {"1": {"name": "keyword.other.header.story"}, "2": {"name": "entity.name.crowd.story"}}},
            {"match": rf"^\s*({_terminal('_PROP')})\s+({name})",
             "captures": {"1": {"name": "keyword.other.header.story"}, "2": {"name": "entity.name.prop.story"}}},
        ],
    }
    return {
        "$schema": "https://raw.githubusercontent.com/martinring/tmlanguage/master/tmlanguage.json",
        "name": "Story",
        "scopeName": "source.story",
        "fileTypes": ["story"],
        "comment": "Generated by `python -m runtime.lsp.textmate` from dsl/story.lark and dsl/parser.py; "
                   "do not edit by hand.",
        "patterns": [
            {"include": "#comment-line"}, {"include": "#heading"}, {"include": "#title"},
            {"include": "#header"}, {"include": "#cast-line"}, {"include": "#inline"},
        ],
        "repository": {
            "comment-line": {"match": r"^\s*(#.*)$", "captures": {"1": {"name": "comment.line.number-sign.story"}}},
            "heading": {"match": rf"^\s*({heading})",
                        "captures": {"1": {"name": "entity.name.section.scene-heading.story"}}},
            "title": {
                "begin": rf"^({title_keys})\s*(:)",
                "beginCaptures": {"1": {"name": "keyword.other.title-key.story"},
                                  "2": {"name": "punctuation.separator.key-value.story"}},
                "end": "$",
                "name": "meta.title-page.story",
                "patterns": [
                    {"include": "#comment"}, {"include": "#values"},
                    {"match": r"[^#\s][^#]*", "name": "string.unquoted.title-value.story"},
                ],
            },
            "header": header,
            "cast-line": {"match": rf"^\s+({name})\s*(?=:)",
                          "captures": {"1": {"name": "entity.name.character.story"}}},
            "inline": {"patterns": [
                {"include": "#colour"}, {"include": "#comment"}, {"include": "#values"},
                {"include": "#name"}, {"include": "#keyword"},
            ]},
            "comment": {"match": "#.*$", "name": "comment.line.number-sign.story"},
            "colour": {"match": _terminal("HEXCOLOUR"), "name": "constant.other.color.rgb-value.story"},
            "values": {"patterns": [
                {"match": rf"(\+)?(\()\s*({number})\s*(,)\s*({number})\s*(\))", "name": "meta.point.story",
                 "captures": {"1": {"name": "keyword.operator.relative.story"},
                              "3": {"name": "constant.numeric.point.story"},
                              "5": {"name": "constant.numeric.point.story"}}},
                {"match": rf"(?<![\w.:]){_terminal('CLOCK')}", "name": "constant.numeric.time.story"},
                value(["_METRES_PER_SECOND"], "speed"),
                value(["_SECONDS", "_MINUTES"], "time"),
                value(["_CENTIMETRES", "_METRES"], "distance"),
                value(["_DEGREES"], "angle"),
                value(["_FPS"], "frame-rate"),
                {"match": rf"(?<![\w.]){_terminal('ORDINAL')}", "name": "keyword.other.ordinal.story"},
                {"match": rf"(?<![\w.]){number}(?![\w.])", "name": "constant.numeric.story"},
            ]},
            "name": {"match": name_re, "name": "variable.other.name.story"},
            "keyword": {"match": r"(?i)(?<![\w'’-])" + _alternation(_keywords()) + r"(?![\w-])",
                        "name": "keyword.other.story"},
        },
    }


def render() -> str:
    """The grammar as the committed file holds it (sorted keys would scramble the pattern order:
    the order is TextMate's priority, so it is kept as built)."""
    return json.dumps(build(), indent=2, ensure_ascii=False) + "\n"


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    target = Path(args[0]) if args else GRAMMAR_PATH
    if not target.parent.parent.is_dir():  # an installed copy, not a clone: say where to write
        print(f"{target.parent.parent} does not exist: give the grammar's path "
              "(python -m runtime.lsp.textmate PATH)", file=sys.stderr)
        return 2
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(render(), encoding="utf-8")
    print(f"wrote {target}", file=sys.stderr)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
