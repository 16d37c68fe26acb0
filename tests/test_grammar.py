"""The TextMate grammar of editors/vscode on every story: each line tokenised, each construct classified.

``Tokeniser`` is a small TextMate interpreter (what vscode-textmate does, for the rules the grammar
uses: ``match`` with ``captures``, ``begin``/``end`` with ``patterns``, ``include`` of the
repository): at each place of a line the rule whose regex matches first wins, ties going to the
rule listed first and to an ``end`` before the rules inside it.  The grammar's regexes are written
in the subset that Python's ``re`` and Oniguruma read alike (they are the parser's own terminals).

The oracle for "classified" is the parser: every title page key, scene heading, header word,
NAME, time, distance, speed, angle and point that ``dsl.parser.parse_partial`` finds in a story
must carry the grammar's scope for it, at the characters the parser's span covers.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from dataclasses import fields, is_dataclass
from pathlib import Path
from typing import Any, Iterator

import pytest

from dsl import ast
from dsl.errors import Span
from dsl.parser import parse_partial
from runtime.lsp import textmate
from runtime.lsp.features import header_kind
from tests.conftest import ROOT, STORIES

GRAMMAR_FILE = ROOT / "editors" / "vscode" / "syntaxes" / "story.tmLanguage.json"
STORY_FILES = sorted(STORIES.glob("*.story")) + sorted((ROOT / "tests" / "stories").glob("*.story"))


class Tokeniser:
    """Scopes of each character of a line, by the grammar's rules."""

    def __init__(self, grammar: dict[str, Any]) -> None:
        self.grammar = grammar
        self.base = grammar["scopeName"]
        self._compiled: dict[str, re.Pattern[str]] = {}

    def regex(self, text: str) -> re.Pattern[str]:
        if text not in self._compiled:
            self._compiled[text] = re.compile(text)
        return self._compiled[text]

    def rules(self, patterns: list[dict[str, Any]]) -> Iterator[dict[str, Any]]:
        """The rules of a pattern list, includes followed, in priority order."""
        for p in patterns:
            if "include" in p:
                ref = p["include"]
                if ref == "$self":
                    yield from self.rules(self.grammar["patterns"])
                else:
                    assert ref.startswith("#"), ref
                    yield from self.rules([self.grammar["repository"][ref[1:]]])
            elif "match" in p or "begin" in p:
                yield p
            else:
                yield from self.rules(p["patterns"])

    def line(self, text: str) -> list[list[str]]:
        """One scope list per character (outermost first)."""
        scopes: list[list[str]] = [[self.base] for _ in text]
        stack: list[tuple[list[dict[str, Any]], re.Pattern[str] | None, list[str]]] = [
            (self.grammar["patterns"], None, [self.base])]
        pos = 0
        while pos <= len(text):
            patterns, end, outer = stack[-1]
            best: tuple[int, int, dict[str, Any] | None, re.Match[str]] | None = None
            if end is not None:
                m = end.search(text, pos)
                if m is not None:
                    best = (m.start(), -1, None, m)
            for order, rule in enumerate(self.rules(patterns)):
                m = self.regex(rule.get("match") or rule["begin"]).search(text, pos)
                if m is not None and (best is None or (m.start(), order) < best[:2]):
                    best = (m.start(), order, rule, m)
            if best is None:
                break
            _, _, rule, m = best
            for i in range(pos, m.start()):
                scopes[i] = list(outer)
            if rule is None:  # the end of the begin/end rule on top
                self._paint(scopes, m, outer, None, {})
                stack.pop()
            elif "match" in rule:
                self._paint(scopes, m, outer, rule.get("name"), rule.get("captures", {}))
            else:
                inner = outer + [n for n in (rule.get("name"), rule.get("contentName")) if n]
                self._paint(scopes, m, outer, rule.get("name"), rule.get("beginCaptures", {}))
                stack.append((rule.get("patterns", []), self.regex(rule["end"]), inner))
            if m.end() == pos and rule is not None and "match" in rule:
                pos += 1  # an empty match moves on, as TextMate does
            else:
                pos = m.end()
            if pos >= len(text) and len(stack) == 1:
                break
        assert len(stack) <= 2, f"a rule begun on this line never ends: {text!r}"
        return scopes

    @staticmethod
    def _paint(scopes: list[list[str]], m: re.Match[str], outer: list[str], name: str | None,
               captures: dict[str, Any]) -> None:
        for i in range(m.start(), m.end()):
            scopes[i] = outer + ([name] if name else [])
        for group, capture in captures.items():
            g = int(group)
            if m.group(g) is None or "name" not in capture:
                continue
            for i in range(m.start(g), m.end(g)):
                scopes[i] = scopes[i] + [capture["name"]]


@pytest.fixture(scope="module")
def tokeniser() -> Tokeniser:
    return Tokeniser(json.loads(GRAMMAR_FILE.read_text(encoding="utf-8")))


def test_the_committed_grammar_is_the_one_built_from_the_parser() -> None:
    assert GRAMMAR_FILE.read_text(encoding="utf-8") == textmate.render(), (
        "editors/vscode/syntaxes/story.tmLanguage.json is stale: run `python -m runtime.lsp.textmate`")


def _nodes(node: Any) -> Iterator[Any]:
    if isinstance(node, tuple):
        for item in node:
            yield from _nodes(item)
        return
    if not is_dataclass(node) or isinstance(node, Span):
        return
    yield node
    for f in fields(node):
        yield from _nodes(getattr(node, f.name))


EXPECTED = {
    ast.Name: ("variable.other.name.story", "entity.name.character.story", "entity.name.prop.story",
               "entity.name.crowd.story"),
    ast.Time: ("constant.numeric.time.story",),
    ast.Distance: ("constant.numeric.distance.story",),
    ast.Speed: ("constant.numeric.speed.story",),
    ast.Angle: ("constant.numeric.angle.story",),
    ast.Point: ("meta.point.story",),
}
"""What each value of the tree must be painted as (any one of these scopes)."""


def _has(scopes: list[str], wanted: tuple[str, ...]) -> bool:
    return any(s in wanted for s in scopes)


def _check_span(lines: list[list[list[str]]], source: list[str], span: Span, wanted: tuple[str, ...],
                what: str) -> list[str]:
    problems = []
    if span.line != span.end_line:
        return problems
    row = lines[span.line - 1]
    for col in range(span.column - 1, span.end_column - 1):
        if source[span.line - 1][col].isspace():
            continue
        if not _has(row[col], wanted):
            problems.append(f"{span.line}:{col + 1}: {what} {source[span.line - 1][span.column - 1:span.end_column - 1]!r}"
                            f" painted {row[col][1:]}, wanted one of {wanted}")
            break
    return problems


@pytest.mark.parametrize("path", STORY_FILES, ids=lambda p: p.name)
def test_every_line_of_every_story_is_tokenised_and_classified(tokeniser: Tokeniser, path) -> None:  # type: ignore[no-untyped-def]
    text = path.read_text(encoding="utf-8")
    source = text.split("\n")
    painted = [tokeniser.line(line) for line in source]
    problems: list[str] = []
    # every line: each character scoped, and something on each non-blank line classified
    for n, (line, scopes) in enumerate(zip(source, painted), start=1):
        assert len(scopes) == len(line)
        if line.strip() and not any(len(s) > 1 for s, ch in zip(scopes, line) if not ch.isspace()):
            problems.append(f"{n}: nothing classified on {line!r}")
        kind = header_kind(line)
        first = len(line) - len(line.lstrip())
        if kind == "heading":
            if "entity.name.section.scene-heading.story" not in scopes[first]:
                problems.append(f"{n}: scene heading painted {scopes[first]}")
        elif kind is not None and "keyword.other.header.story" not in scopes[first]:
            problems.append(f"{n}: {kind} header painted {scopes[first]}")
    story, errors = parse_partial(text, str(path))
    assert not errors, errors  # the stories are all valid
    for entry in story.title_page:
        problems += _check_span(painted, source, entry.key_span, ("keyword.other.title-key.story",), "title key")
    for node in _nodes(story):
        wanted = EXPECTED.get(type(node))
        if wanted is not None:
            problems += _check_span(painted, source, node.span, wanted, type(node).__name__)
    assert problems == [], "\n".join(problems)


def test_the_scopes_a_reader_sees(tokeniser: Tokeniser) -> None:
    def scope_at(line: str, needle: str) -> list[str]:
        return tokeniser.line(line)[line.index(needle)][1:]

    line = "    HERO: boxer, outboxer, intelligence 2, at (0, 0), facing BRUTE, #3366ff. # the hero"
    assert scope_at(line, "HERO") == ["entity.name.character.story"]
    assert scope_at(line, "BRUTE") == ["variable.other.name.story"]
    assert scope_at(line, "intelligence") == ["keyword.other.story"]
    assert scope_at(line, "#3366ff") == ["constant.other.color.rgb-value.story"]
    assert scope_at(line, "# the") == ["comment.line.number-sign.story"]
    assert scope_at(line, "0, 0") == ["meta.point.story", "constant.numeric.point.story"]
    assert scope_at("# 0:12 HERO", "HERO") == ["comment.line.number-sign.story"]
    line = "STYLE brawler, like infighter:"
    assert scope_at(line, "STYLE") == ["keyword.other.header.story"]
    assert scope_at(line, "brawler") == ["entity.name.type.style.story"]
    assert scope_at(line, "infighter") == ["entity.other.inherited-class.style.story"]
    line = "At 0:20, CUT TO a close-up of BRUTE from above at 4 m, 8 m/s, 30 deg."
    assert scope_at(line, "0:20") == ["constant.numeric.time.story"]
    assert scope_at(line, "CUT") == ["keyword.other.story"]
    assert scope_at(line, "close-up") == ["keyword.other.story"]
    assert scope_at(line, "4 m") == ["constant.numeric.distance.story"]
    assert scope_at(line, "8 m/s") == ["constant.numeric.speed.story"]
    assert scope_at(line, "30 deg") == ["constant.numeric.angle.story"]
    assert scope_at("Frame rate: 24 fps", "Frame") == ["meta.title-page.story", "keyword.other.title-key.story"]
    assert scope_at("Title: The Duel", "The") == ["meta.title-page.story", "string.unquoted.title-value.story"]
    assert scope_at("EXT. STREET - NIGHT # rain", "STREET") == ["entity.name.section.scene-heading.story"]
    assert scope_at("EXT. STREET - NIGHT # rain", "rain") == ["comment.line.number-sign.story"]
    line = "From 0:08, RUNNER fights with the boxing motions."
    assert scope_at(line, "with") == ["keyword.other.story"] and scope_at(line, "motions") == ["keyword.other.story"]
    assert scope_at(line, "RUNNER") == ["variable.other.name.story"]


def test_the_extension_declares_the_language_the_grammar_and_the_server() -> None:
    root = ROOT / "editors" / "vscode"
    package = json.loads((root / "package.json").read_text(encoding="utf-8"))
    [language] = package["contributes"]["languages"]
    [grammar] = package["contributes"]["grammars"]
    assert language["id"] == grammar["language"] == "story" and language["extensions"] == [".story"]
    assert (root / grammar["path"]).resolve() == GRAMMAR_FILE
    assert grammar["scopeName"] == json.loads(GRAMMAR_FILE.read_text(encoding="utf-8"))["scopeName"]
    assert (root / package["main"]).is_file() and (root / language["configuration"]).is_file()
    assert "vscode-languageclient" in package["dependencies"]
    settings = package["contributes"]["configuration"]["properties"]
    assert settings["stagefight.server.command"]["default"] == "stagefight"
    assert settings["stagefight.server.args"]["default"] == ["lsp"]
    source = (root / package["main"]).read_text(encoding="utf-8")
    assert 'require("vscode-languageclient/node")' in source and "TransportKind.stdio" in source


def test_vscode_paints_every_character_as_the_interpreter_does(tokeniser: Tokeniser) -> None:
    """The same grammar through VS Code's engine (vscode-textmate on Oniguruma), when it is there:
    ``make test`` installs it with npm (``npm install --prefix editors/vscode``)."""
    root = ROOT / "editors" / "vscode"
    node = shutil.which("node")
    if node is None or not (root / "node_modules" / "vscode-textmate").is_dir() or not (
            root / "node_modules" / "vscode-oniguruma").is_dir():
        pytest.skip("vscode-textmate is not installed: run `npm install` in editors/vscode (make test does)")
    files = [str(p) for p in STORY_FILES]
    run = subprocess.run([node, str(root / "test" / "tokenise.js"), str(GRAMMAR_FILE), *files],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    painted = json.loads(run.stdout)
    checked = 0
    for name in files:
        lines = Path(name).read_text(encoding="utf-8").split("\n")
        for n, (line, theirs) in enumerate(zip(lines, painted[name]), start=1):
            ours = tokeniser.line(line)
            assert ours == theirs, f"{name}:{n}: {line!r}"
            checked += len(line)
    assert checked > 10000
