"""The language server over stdio (pygls): the one module of stagefight that imports pygls.

An editor opens a story and the server answers as ``stagefight check`` would, as the animator
types: the compiler's errors and warnings as diagnostics (each with its range, its hint and, for a
``did you mean "X"?``, a quick fix that writes X), completion, hover and go to definition
(``runtime.lsp.features``).  Text is synchronised whole (a story is a few kilobytes); diagnostics
are published 0.3 s after the last change (``DEBOUNCE``), each analysis and each answer runs on
one worker thread (the motion catalog is not shared between threads) and a result for a version the editor has
already replaced is dropped.  Positions are converted to the units the client negotiated (UTF-16
unless it asks for another).

``serve(catalog)`` blocks until the editor sends ``exit``; nothing is printed on stdout but the
protocol (anything else that would print there is sent to stderr, which editors show as the
server's log).
"""

from __future__ import annotations

import asyncio
import re
import sys
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from lsprotocol import types as lsp
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path
from pygls.workspace.position_codec import PositionCodec

from compiler.libraries import LibraryCatalog
from runtime import __version__

from .document import Document, Position, Problem, TextRange, analyse
from .features import Item, complete, definition, hover, outline

DEBOUNCE = 0.3
"""Seconds of quiet after a change before the story is compiled again (ours: below what a typist
notices, above the gap between two keystrokes)."""

TRIGGERS = [" ", ",", ":", "("]
"""Characters after which the editor asks for completion without being told to."""

_KINDS = {
    "keyword": lsp.CompletionItemKind.Keyword, "character": lsp.CompletionItemKind.Variable,
    "prop": lsp.CompletionItemKind.Struct, "crowd": lsp.CompletionItemKind.Module,
    "style": lsp.CompletionItemKind.Class, "library": lsp.CompletionItemKind.Module,
    "action": lsp.CompletionItemKind.Function, "colour": lsp.CompletionItemKind.Color,
    "team": lsp.CompletionItemKind.EnumMember, "title key": lsp.CompletionItemKind.Property,
}


_SYMBOLS = {
    "style": lsp.SymbolKind.Class, "character": lsp.SymbolKind.Variable, "prop": lsp.SymbolKind.Struct,
    "crowd": lsp.SymbolKind.Module, "scene": lsp.SymbolKind.Namespace,
}


class StoryServer(LanguageServer):
    """A LanguageServer that keeps the latest analysis of each open story."""

    def __init__(self, catalog: LibraryCatalog) -> None:
        super().__init__("stagefight", __version__, text_document_sync_kind=lsp.TextDocumentSyncKind.Full)
        self.catalog = catalog
        self.analyses: dict[str, tuple[int | None, Document]] = {}
        self.worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="stagefight-analysis")

    async def analysis(self, uri: str) -> Document:
        """The analysis of the document's current text (made now when the cached one is older)."""
        doc = self.workspace.get_text_document(uri)
        cached = self.analyses.get(uri)
        if cached is not None and cached[0] == doc.version and cached[1].text == doc.source:
            return cached[1]
        text, version = doc.source, doc.version
        path = to_fs_path(uri) or uri
        loop = asyncio.get_running_loop()
        result = await loop.run_in_executor(self.worker, analyse, text, path, self.catalog)
        if self.workspace.get_text_document(uri).version == version:
            self.analyses[uri] = (version, result)
        return result

    async def run(self, work, *args):  # type: ignore[no-untyped-def]
        """``work(*args)`` on the analysis thread: a completion or hover may ask the catalog about
        a library no analysis has asked yet, which may build it (seconds), and the catalog is used
        from that one thread only."""
        return await asyncio.get_running_loop().run_in_executor(self.worker, work, *args)

    async def publish(self, uri: str) -> None:
        version = self.workspace.get_text_document(uri).version
        result = await self.analysis(uri)
        if self.workspace.get_text_document(uri).version != version:
            return  # the editor has a newer text; its own publish follows
        codec = self.workspace.position_codec
        lines = _lines(result.text)
        diagnostics = [_diagnostic(p, codec, lines, uri) for p in result.problems]
        self.text_document_publish_diagnostics(
            lsp.PublishDiagnosticsParams(uri=uri, diagnostics=diagnostics, version=version))


def _lines(text: str) -> list[str]:
    """The lines as LSP counts them (LF, CRLF and CR end a line)."""
    return re.split(r"\r\n|\r|\n", text)


def _to_client(codec: PositionCodec, lines: Sequence[str], pos: Position) -> lsp.Position:
    line = lines[pos.line] if pos.line < len(lines) else ""
    return lsp.Position(line=pos.line, character=codec.client_num_units(line[:pos.character]))


def _range(codec: PositionCodec, lines: Sequence[str], r: TextRange) -> lsp.Range:
    return lsp.Range(start=_to_client(codec, lines, r.start), end=_to_client(codec, lines, r.end))


def _from_client(codec: PositionCodec, lines: Sequence[str], pos: lsp.Position) -> Position:
    server = codec.position_from_client_units(lines, lsp.Position(pos.line, pos.character))
    return Position(server.line, server.character)


def _diagnostic(p: Problem, codec: PositionCodec, lines: Sequence[str], uri: str) -> lsp.Diagnostic:
    severity = lsp.DiagnosticSeverity.Error if p.severity == "error" else lsp.DiagnosticSeverity.Warning
    related = None
    if p.related_line is not None and p.related_line < len(lines):
        line = lines[p.related_line]
        start = len(line) - len(line.lstrip())
        where = TextRange(Position(p.related_line, start), Position(p.related_line, len(line)))
        related = [lsp.DiagnosticRelatedInformation(
            location=lsp.Location(uri=uri, range=_range(codec, lines, where)), message=p.hint or "")]
    return lsp.Diagnostic(
        range=_range(codec, lines, p.range), message=p.message, severity=severity, source="stagefight",
        code=p.kind, data={"suggestion": p.suggestion} if p.suggestion else None, related_information=related,
    )


def _span_range(doc: Document, codec: PositionCodec, span) -> lsp.Range:  # type: ignore[no-untyped-def]
    return _range(codec, _lines(doc.text), doc.range_of(span))


def build(catalog: LibraryCatalog) -> StoryServer:
    server = StoryServer(catalog)

    @server.feature(lsp.TEXT_DOCUMENT_DID_OPEN)
    async def did_open(ls: StoryServer, params: lsp.DidOpenTextDocumentParams) -> None:
        await ls.publish(params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_DID_CHANGE)
    async def did_change(ls: StoryServer, params: lsp.DidChangeTextDocumentParams) -> None:
        uri, version = params.text_document.uri, params.text_document.version
        await asyncio.sleep(DEBOUNCE)
        if ls.workspace.get_text_document(uri).version == version:
            await ls.publish(uri)

    @server.feature(lsp.TEXT_DOCUMENT_DID_SAVE)
    async def did_save(ls: StoryServer, params: lsp.DidSaveTextDocumentParams) -> None:
        await ls.publish(params.text_document.uri)

    @server.feature(lsp.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: StoryServer, params: lsp.DidCloseTextDocumentParams) -> None:
        ls.analyses.pop(params.text_document.uri, None)
        ls.text_document_publish_diagnostics(lsp.PublishDiagnosticsParams(uri=params.text_document.uri,
                                                                          diagnostics=[]))

    @server.feature(lsp.TEXT_DOCUMENT_COMPLETION, lsp.CompletionOptions(trigger_characters=TRIGGERS))
    async def completion(ls: StoryServer, params: lsp.CompletionParams) -> lsp.CompletionList:
        doc = await ls.analysis(params.text_document.uri)
        pos = _from_client(ls.workspace.position_codec, _lines(doc.text), params.position)
        items = [_completion_item(i, n) for n, i in enumerate(await ls.run(complete, doc, pos))]
        return lsp.CompletionList(is_incomplete=False, items=items)

    @server.feature(lsp.TEXT_DOCUMENT_HOVER)
    async def on_hover(ls: StoryServer, params: lsp.HoverParams) -> lsp.Hover | None:
        doc = await ls.analysis(params.text_document.uri)
        codec = ls.workspace.position_codec
        found = await ls.run(hover, doc, _from_client(codec, _lines(doc.text), params.position))
        if found is None:
            return None
        text, span = found
        return lsp.Hover(contents=lsp.MarkupContent(kind=lsp.MarkupKind.Markdown, value=text),
                         range=_span_range(doc, codec, span))

    @server.feature(lsp.TEXT_DOCUMENT_DEFINITION)
    async def on_definition(ls: StoryServer, params: lsp.DefinitionParams) -> lsp.Location | None:
        doc = await ls.analysis(params.text_document.uri)
        codec = ls.workspace.position_codec
        found = await ls.run(definition, doc, _from_client(codec, _lines(doc.text), params.position))
        if found is None:
            return None
        if found.span is not None:
            return lsp.Location(uri=params.text_document.uri, range=_span_range(doc, codec, found.span))
        line = found.line or 0
        start = lsp.Position(line=line, character=0)
        return lsp.Location(uri=from_fs_path(str(Path(found.path).resolve())) or found.path,
                            range=lsp.Range(start=start, end=start))

    @server.feature(lsp.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    async def document_symbol(ls: StoryServer, params: lsp.DocumentSymbolParams) -> list[lsp.DocumentSymbol]:
        doc = await ls.analysis(params.text_document.uri)
        codec = ls.workspace.position_codec
        return [lsp.DocumentSymbol(name=s.name, kind=_SYMBOLS[s.kind], range=_span_range(doc, codec, s.span),
                                   selection_range=_span_range(doc, codec, s.name_span), detail=s.kind)
                for s in await ls.run(outline, doc)]

    @server.feature(lsp.TEXT_DOCUMENT_CODE_ACTION,
                    lsp.CodeActionOptions(code_action_kinds=[lsp.CodeActionKind.QuickFix]))
    async def code_action(ls: StoryServer, params: lsp.CodeActionParams) -> list[lsp.CodeAction]:
        doc = await ls.analysis(params.text_document.uri)
        return [a for d in params.context.diagnostics
                if (a := _quick_fix(doc, params.text_document.uri, d, ls.workspace.position_codec)) is not None]

    return server


def _completion_item(item: Item, order: int) -> lsp.CompletionItem:
    return lsp.CompletionItem(
        label=item.label, kind=_KINDS.get(item.kind, lsp.CompletionItemKind.Text), detail=item.detail,
        insert_text=item.insert, sort_text=f"{order:04d}",
    )


def _quick_fix(doc: Document, uri: str, d: lsp.Diagnostic, codec: PositionCodec) -> lsp.CodeAction | None:
    """``did you mean "X"?`` as an edit, when the words marked are the words X replaces (one for
    one: ``figth`` -> ``fight``, not ``CUTT`` -> ``CUT TO``, which would double the TO)."""
    suggestion = d.data.get("suggestion") if isinstance(d.data, dict) else None
    if not suggestion:
        return None
    lines = _lines(doc.text)
    if d.range.start.line != d.range.end.line or d.range.start.line >= len(lines):
        return None
    start, end = _from_client(codec, lines, d.range.start), _from_client(codec, lines, d.range.end)
    marked = lines[start.line][start.character:end.character]
    if len(marked.split()) != len(suggestion.split()):
        return None
    return lsp.CodeAction(
        title=f'Change to "{suggestion}"', kind=lsp.CodeActionKind.QuickFix, diagnostics=[d], is_preferred=True,
        edit=lsp.WorkspaceEdit(changes={uri: [lsp.TextEdit(range=d.range, new_text=suggestion)]}),
    )


def serve(catalog: LibraryCatalog) -> int:
    """Answer an editor on stdin/stdout until it exits."""
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # a stray print must not corrupt the protocol
    build(catalog).start_io(stdin, stdout)
    return 0


__all__ = ["serve", "build", "StoryServer", "DEBOUNCE"]
