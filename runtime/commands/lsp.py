"""`stagefight lsp`: the language server for editors, over stdin and stdout.

An editor starts it (the VS Code extension in ``editors/vscode/`` does) and talks the Language
Server Protocol to it: diagnostics as the story is typed, completion, hover, go to definition
(``runtime.lsp``; ``docs/editors.md``).  pygls comes with the ``lsp`` extra
(``pip install 'stagefight[lsp]'``); without it the command says so in one line and exits 2.
Nothing of pygls is imported until the command runs.
"""

from __future__ import annotations

import argparse
import importlib.util

from runtime.errors import RuntimeFailure

EXTRA_MISSING = ("stagefight lsp needs pygls, which comes with the lsp extra: "
                 "pip install 'stagefight[lsp]'")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "lsp", help="the language server for editors (over stdio)",
        description="Run the language server: an editor starts it and talks the Language Server "
                    "Protocol on stdin and stdout (diagnostics, completion, hover, definition). "
                    "Needs the lsp extra: pip install 'stagefight[lsp]'.",
    )
    # vscode-languageclient adds --stdio when it starts a server over stdio; it is the only transport
    p.add_argument("--stdio", action="store_true", help="talk over stdin and stdout (the default and only way)")
    p.set_defaults(run=run_lsp)


def run_lsp(args: argparse.Namespace) -> int:
    if importlib.util.find_spec("pygls") is None or importlib.util.find_spec("lsprotocol") is None:
        raise RuntimeFailure(EXTRA_MISSING)
    from runtime.lsp.server import serve  # pygls: only when the command runs

    from .catalog import default_catalog

    return serve(default_catalog())
