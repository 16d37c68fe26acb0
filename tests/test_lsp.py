"""`stagefight lsp` as an editor uses it: a real server process, driven over stdio by JSON-RPC.

``Client`` below is the smallest editor there is: it frames messages with Content-Length headers
as the Language Server Protocol does, answers the server's requests, and waits for replies and
notifications.  The session tests start ``python -m runtime.cli lsp --stdio`` (as the VS Code
extension starts ``stagefight lsp``), open stories, and check what comes back.  The features'
finer cases run in-process on ``runtime.lsp.features`` with the compiler tests' fake catalog.
"""

from __future__ import annotations

import json
import os
import queue
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any, Callable

import pytest

from tests.conftest import ROOT, STORIES
from tests.imports import modules_loaded

pytest.importorskip("pygls", reason="the lsp extra is not installed: pip install -e '.[lsp]'")

from runtime.lsp.document import Position, analyse  # noqa: E402
from runtime.lsp.features import HEADINGS, complete, definition, header_kind, hover  # noqa: E402
from runtime.lsp.keywords import forms, phrases  # noqa: E402
from tests.catalogs import builtin_catalog  # noqa: E402

TIMEOUT = 120.0
"""Seconds to wait for an answer: the first compile may build a motion library (on a loaded
2-core machine, tens of seconds)."""


class Client:
    """A JSON-RPC client over a server process's stdin and stdout."""

    def __init__(self, args: list[str]) -> None:
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        self.proc = subprocess.Popen(args, cwd=ROOT, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, env=env)
        self.next_id = 0
        self.replies: dict[int, queue.Queue[dict[str, Any]]] = {}
        self.notes: queue.Queue[dict[str, Any]] = queue.Queue()
        self.log: list[tuple[str, dict[str, Any]]] = []
        """Every message, in order: ("->", sent) or ("<-", received)."""
        self.lock = threading.Lock()
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()
        self.stderr: list[bytes] = []
        threading.Thread(target=lambda: self.stderr.extend(self.proc.stderr), daemon=True).start()  # type: ignore[arg-type]

    def _send(self, message: dict[str, Any]) -> None:
        body = json.dumps(message).encode("utf-8")
        with self.lock:
            self.log.append(("->", message))
            assert self.proc.stdin is not None
            self.proc.stdin.write(f"Content-Length: {len(body)}\r\n\r\n".encode("ascii") + body)
            self.proc.stdin.flush()

    def _read(self) -> None:
        out = self.proc.stdout
        assert out is not None
        while True:
            length = None
            while True:
                line = out.readline()
                if not line:
                    return
                line = line.strip()
                if not line:
                    break
                name, _, value = line.decode("ascii").partition(":")
                if name.lower() == "content-length":
                    length = int(value)
            assert length is not None, "a message without Content-Length"
            message = json.loads(out.read(length))
            self.log.append(("<-", message))
            if "id" in message and "method" in message:  # the server asks: a plain editor agrees
                self._send({"jsonrpc": "2.0", "id": message["id"], "result": None})
            elif "id" in message:
                self.replies.setdefault(message["id"], queue.Queue()).put(message)
            else:
                self.notes.put(message)

    def request(self, method: str, params: Any) -> Any:
        self.next_id += 1
        n = self.next_id
        self.replies.setdefault(n, queue.Queue())
        self._send({"jsonrpc": "2.0", "id": n, "method": method, "params": params})
        reply = self.replies[n].get(timeout=TIMEOUT)
        assert "error" not in reply, reply
        return reply["result"]

    def notify(self, method: str, params: Any) -> None:
        self._send({"jsonrpc": "2.0", "method": method, "params": params})

    def wait_for(self, method: str, test: Callable[[dict[str, Any]], bool] = lambda p: True) -> dict[str, Any]:
        while True:
            note = self.notes.get(timeout=TIMEOUT)
            if note.get("method") == method and test(note["params"]):
                return note["params"]

    def close(self) -> int:
        if self.proc.returncode is not None:
            return self.proc.returncode
        try:
            self.request("shutdown", None)
            self.notify("exit", None)
            return self.proc.wait(timeout=30)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
                self.proc.wait()
            self.reader.join(timeout=10)
            for stream in (self.proc.stdin, self.proc.stdout, self.proc.stderr):
                if stream is not None:
                    try:
                        stream.close()
                    except OSError:
                        pass


SERVER = [sys.executable, "-m", "runtime.cli", "lsp", "--stdio"]


@pytest.fixture
def client(built_in_libraries: None) -> Client:
    c = Client(SERVER)
    result = c.request("initialize", {"processId": os.getpid(), "rootUri": ROOT.as_uri(),
                                      "capabilities": {}})
    caps = result["capabilities"]
    assert caps["completionProvider"] and caps["hoverProvider"] and caps["definitionProvider"]
    assert result["serverInfo"]["name"] == "stagefight"
    c.notify("initialized", {})
    yield c
    c.close()


def _open(c: Client, path: Path, text: str, version: int = 1) -> dict[str, Any]:
    uri = path.resolve().as_uri()
    c.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "story", "version": version,
                                                       "text": text}})
    return c.wait_for("textDocument/publishDiagnostics", lambda p: p["uri"] == uri)


def _at(text: str, needle: str, offset: int = 0) -> dict[str, int]:
    """The LSP position of ``needle`` (+ offset characters) in ``text``."""
    for i, line in enumerate(text.split("\n")):
        j = line.find(needle)
        if j >= 0:
            return {"line": i, "character": j + offset}
    raise AssertionError(needle)


KNOCKOUT = (STORIES / "knockout.story").read_text(encoding="utf-8")
BROKEN = KNOCKOUT.replace("BRUTE must not fall", "BRUTEE must not fall")


def test_a_session_as_an_editor_has_it(client: Client) -> None:
    path = STORIES / "knockout.story"
    uri = path.resolve().as_uri()
    published = _open(client, path, BROKEN)
    [d] = published["diagnostics"]
    assert d["message"] == 'unknown character "BRUTEE"\ndid you mean "BRUTE"?'
    assert d["severity"] == 1 and d["source"] == "stagefight" and d["code"] == "UnknownNameError"
    assert d["range"] == {"start": _at(BROKEN, "BRUTEE"), "end": _at(BROKEN, "BRUTEE", 6)}

    # the quick fix writes the suggestion
    actions = client.request("textDocument/codeAction", {
        "textDocument": {"uri": uri}, "range": d["range"], "context": {"diagnostics": [d]}})
    assert [a["title"] for a in actions] == ['Change to "BRUTE"']
    assert actions[0]["edit"]["changes"][uri] == [{"range": d["range"], "newText": "BRUTE"}]

    # completion after a character's name: the beats' verbs and the boxing library's actions
    items = client.request("textDocument/completion", {"textDocument": {"uri": uri},
                                                        "position": _at(BROKEN, "BRUTEE must", 7)})
    labels = [i["label"] for i in (items["items"] if isinstance(items, dict) else items)]
    assert "must not" in labels and "never" in labels
    hero = _at(BROKEN, "HERO and BRUTE fight.", 5)
    labels = [i["label"] for i in client.request("textDocument/completion", {
        "textDocument": {"uri": uri}, "position": hero})["items"]]
    assert {"fight", "chase", "knock down", "follow the path"} <= set(labels)

    # hover: a character's cast line, a style's weights
    h = client.request("textDocument/hover", {"textDocument": {"uri": uri}, "position": _at(BROKEN, "HERO and", 1)})
    assert "HERO: boxer, outboxer, intelligence 2, at (0, 0), facing BRUTE, blue." in h["contents"]["value"]
    assert "motions **boxing**, style **outboxer**, intelligence 2" in h["contents"]["value"]
    h = client.request("textDocument/hover", {"textDocument": {"uri": uri},
                                              "position": _at(BROKEN, "like a brawler", 8)})
    assert "| r_d (distance) | 0.6 |" in h["contents"]["value"]  # brawler keeps 0.6 m, like infighter
    assert "| w_b_short (short-range damage) | 1000 |" in h["contents"]["value"]  # from infighter

    # definition: the style's header, the character's cast line
    loc = client.request("textDocument/definition", {"textDocument": {"uri": uri},
                                                      "position": _at(BROKEN, "like a brawler", 9)})
    assert loc == {"uri": uri, "range": {"start": _at(BROKEN, "brawler, like"), "end": _at(BROKEN, "brawler, like", 7)}}
    loc = client.request("textDocument/definition", {"textDocument": {"uri": uri},
                                                      "position": _at(BROKEN, "HERO and BRUTE follow", 10)})
    assert loc["range"]["start"] == _at(BROKEN, "BRUTE: boxer")

    # the outline: styles, characters, props, scenes
    symbols = client.request("textDocument/documentSymbol", {"textDocument": {"uri": uri}})
    assert [(s["name"], s["detail"]) for s in symbols] == [
        ("brawler", "style"), ("HERO", "character"), ("BRUTE", "character"), ("CAR", "prop"),
        ("EXT. STREET - NIGHT", "scene")]
    assert symbols[1]["selectionRange"] == {"start": _at(BROKEN, "HERO: boxer"), "end": _at(BROKEN, "HERO: boxer", 4)}

    # the editor fixes the name: the error goes at once (after the debounce)
    client.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": 2},
                                             "contentChanges": [{"text": KNOCKOUT}]})
    fixed = client.wait_for("textDocument/publishDiagnostics", lambda p: p.get("version") == 2)
    assert fixed["diagnostics"] == []
    assert client.close() == 0


def test_typing_fast_publishes_the_last_version_only(client: Client) -> None:
    path = STORIES / "knockout.story"
    uri = path.resolve().as_uri()
    _open(client, path, KNOCKOUT)
    text = KNOCKOUT
    for version, ch in enumerate("HERO figth.", start=2):  # a keystroke each, faster than the debounce
        text += ch
        client.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": version},
                                                 "contentChanges": [{"text": text}]})
    last = client.wait_for("textDocument/publishDiagnostics")
    assert last["version"] == 12  # one publish, for the last version (the open's came before)
    messages = [d["message"] for d in last["diagnostics"]]
    assert any("figth" in m for m in messages), messages


def test_a_name_defined_twice_points_at_the_first(client: Client) -> None:
    text = KNOCKOUT.replace("    BRUTE: boxer, brawler", "    HERO: boxer, brawler")
    published = _open(client, STORIES / "knockout.story", text)
    d = next(d for d in published["diagnostics"] if d["code"] == "DuplicateNameError")
    assert d["message"] == '"HERO" is already the name of a character\ndefined on line 12'
    [related] = d["relatedInformation"]
    assert related["location"]["range"]["start"] == {"line": 11, "character": 4}
    assert related["message"] == "defined on line 12"


def test_columns_are_utf16_units(client: Client, tmp_path: Path) -> None:
    # a character beyond the BMP is two UTF-16 units (VS Code's columns), one code point
    text = KNOCKOUT + "HERO \U0001F94A figth.\n"
    published = _open(client, tmp_path / "emoji.story", text)
    [d] = published["diagnostics"]
    assert d["message"].startswith('expected a comma ",", an action like falls')
    assert d["range"] == {"start": {"line": 23, "character": 5}, "end": {"line": 23, "character": 7}}


def test_every_story_opens_as_check_reports_it(client: Client) -> None:
    from runtime.commands.check import _compile

    for path in sorted(STORIES.glob("*.story")):
        published = _open(client, path, path.read_text(encoding="utf-8"))
        _, errors, warnings = _compile(str(path))
        got = sorted((d["range"]["start"]["line"] + 1, d["message"].split("\n")[0]) for d in published["diagnostics"])
        want = sorted((p.span.line, p.message) for p in [*errors, *warnings])
        assert got == want, path.name


def test_without_the_extra_the_command_says_which_in_one_line(capsys: pytest.CaptureFixture[str],
                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    from runtime.cli import main

    monkeypatch.setitem(sys.modules, "pygls", None)  # find_spec answers None: as if not installed
    assert main(["lsp"]) == 2
    err = capsys.readouterr().err
    assert err == "error: stagefight lsp needs pygls, which comes with the lsp extra: pip install 'stagefight[lsp]'\n"


def test_no_other_command_imports_pygls() -> None:
    assert modules_loaded("from runtime.cli import build_parser, main; build_parser(); "
                          "main(['check', '-q', 'stories/knockout.story'])", ("pygls", "lsprotocol")) == []


# --------------------------------------------------------------------------
# The features, in-process (no server, no motion library)

CATALOG = builtin_catalog()


def _doc(text: str):  # type: ignore[no-untyped-def]
    return analyse(text, "t.story", CATALOG)


def _labels(text: str, line_text: str) -> list[str]:
    """Completion labels with ``line_text`` appended as the last line and the cursor at its end."""
    full = text.rstrip("\n") + "\n" + line_text
    doc = _doc(full)
    return [i.label for i in complete(doc, Position(full.count("\n"), len(line_text)))]


def test_completion_follows_the_place() -> None:
    head = KNOCKOUT.split("EXT. STREET")[0]
    assert {"Title:", "CAST:", "STYLE", "PROP", "EXT.", "INT."} <= set(_labels(head, ""))
    assert set(_labels(head, "Motions: ")) >= {"boxing", "sword", "running", "boxer"}
    assert set(_labels(head, "STYLE mine, like ")) >= {"infighter", "brawler", "outboxer"}
    # built-in styles first after a CAST name, then libraries, fields and colours
    cast = KNOCKOUT.split("PROP CAR")[0].rstrip() + "\n"
    labels = _labels(cast, "    ALLY: ")
    assert labels[:6] == ["boxer", "brawler", "chaser", "infighter", "outboxer", "runaway"]
    assert {"boxing", "sword", "intelligence", "facing", "team", "red"} <= set(labels)
    assert set(_labels(cast, "    ALLY: boxer, facing ")) == {"HERO", "BRUTE"}
    style = KNOCKOUT.split("CAST:")[0].rstrip() + "\n"
    assert {"keeps", "faces", "deals damage", "avoids damage", "obeys directions"} <= set(_labels(style, "    "))
    # beats
    labels = _labels(KNOCKOUT, "")
    assert {"HERO", "BRUTE", "CAR", "At", "From", "When", "CAMERA follows", "CUT TO"} <= set(labels)
    labels = _labels(KNOCKOUT, "HERO ")
    assert {"fights", "chases", "knocks down", "never", "must not", "ducks", "steps back"} <= set(labels)
    assert {"fall", "duck", "step back"} <= set(_labels(KNOCKOUT, "BRUTE must not "))
    assert set(_labels(KNOCKOUT, "At 0:30, HERO knocks down ")) >= {"BRUTE"}
    assert {"HERO", "CAMERA follows"} <= set(_labels(KNOCKOUT, "At (9, 14), "))
    assert {"falls", "must not"} <= set(_labels(KNOCKOUT, "When HERO reaches the last check point, BRUTE "))
    assert {"HERO", "BRUTE"} <= set(_labels(KNOCKOUT, "At 0:20, HERO, "))
    assert "brawler" in _labels(KNOCKOUT, "From 0:20, BRUTE fights like a ")
    assert {"boxing", "running", "sword"} <= set(_labels(KNOCKOUT, "From 0:20, BRUTE fights with the "))
    assert _labels(KNOCKOUT, "From 0:20, BRUTE fights with the boxing ")[:2] == ["motions", "and"]
    assert {"before", "after", "between"} <= set(_labels(KNOCKOUT, "BRUTE falls "))
    assert set(_labels(KNOCKOUT, "When HERO ")) == {"reach", "reaches"}
    assert "down" in _labels(KNOCKOUT, "HERO knocks BRUTE ")[:1]
    assert _labels(KNOCKOUT, "BRUTE falls. # HERO ") == []  # nothing in a comment
    assert "HERO" in _labels(cast, "    ALLY: boxer, #3366ff, facing ")  # a colour is not one


def test_hover_and_definition_in_a_story_with_errors() -> None:
    text = KNOCKOUT.replace("HERO and BRUTE fight.", "HERO and BRUTE figth.") + "BRUTE throws a right jab.\n"
    doc = _doc(text)
    assert any("figth" in p.message for p in doc.problems)
    lines = text.split("\n")
    row = len(lines) - 2
    found = hover(doc, Position(row, lines[row].index("jab")))
    assert found is not None and "tags `jab`, `right`" in found[0] and "BRUTE's library boxing" in found[0]
    found = hover(doc, Position(11, lines[11].index("outboxer")))
    assert found is not None and "| r_d (distance) | 2 |" in found[0]
    where = definition(doc, Position(11, lines[11].index("outboxer")))
    assert where is not None and where.path.endswith("constants.py") and where.line is not None
    assert '"outboxer":' in Path(where.path).read_text().splitlines()[where.line]
    where = definition(doc, Position(row, 1))
    assert where is not None and where.span is not None and where.span.line == 13  # BRUTE's cast line


def test_the_keywords_come_from_the_grammar() -> None:
    assert forms("_FIGHT") == ("fight", "fights")
    assert "must not" in forms("MODAL") and "never" in forms("MODAL")
    assert forms("NAME") == () and forms("NUMBER") == ()
    verbs = {p.text for p in phrases("clause", after=("subject",))}
    assert {"fights", "chases", "knocks down", "follows the path", "goes to", "flees from", "fights with the"} <= verbs
    assert forms("_MOTIONS") == ("motion", "motions")
    for h in HEADINGS:
        assert header_kind(h + "STREET - NIGHT") == "heading", h


def test_no_place_in_any_story_breaks_completion_hover_or_definition() -> None:
    paths = sorted(STORIES.glob("*.story")) + sorted((ROOT / "tests" / "stories").glob("*.story"))
    for path in paths:
        text = path.read_text(encoding="utf-8")
        for broken in (text, text[: len(text) // 2], text.replace(".", "", 3), text.replace(":", " ", 5)):
            doc = _doc(broken)
            for i, line in enumerate(broken.split("\n")):
                for column in {0, len(line) // 2, len(line)}:
                    p = Position(i, column)
                    complete(doc, p)
                    hover(doc, p)
                    definition(doc, p)


def test_crowds_and_props_by_name() -> None:
    text = (ROOT / "tests" / "stories" / "crowd.story").read_text(encoding="utf-8")
    text += "CAMERA follows SPIRAL_RED_03 and SPIRAL.\n"
    doc = _doc(text)
    lines = text.split("\n")
    last = len(lines) - 2
    where = definition(doc, Position(last, lines[last].index("SPIRAL.")))
    assert where is not None and where.span is not None and (where.span.line, where.span.column) == (8, 7)
    found = hover(doc, Position(last, lines[last].index("SPIRAL.")))
    assert found is not None and found[0].startswith("**SPIRAL**: crowd of 24 fighters")
    found = hover(doc, Position(last, lines[last].index("SPIRAL_RED_03")))
    assert found is not None and "made by the crowd SPIRAL, the red side, pair 3" in found[0]
    assert "style **infighter**" in found[0]
    where = definition(doc, Position(last, lines[last].index("SPIRAL_RED_03")))
    assert where is not None and where.span is not None and where.span.line in (8, 9)  # the crowd
    # a prop: hover shows its line, definition its name
    text = KNOCKOUT + "CAMERA follows CAR.\n"
    doc = _doc(text)
    row = text.count("\n") - 1
    found = hover(doc, Position(row, 16))
    assert found is not None and "PROP CAR: box 4.5 m by 1.8 m" in found[0]
    where = definition(doc, Position(row, 16))
    assert where is not None and where.span is not None and (where.span.line, where.span.column) == (15, 6)
