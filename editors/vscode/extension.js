// The VS Code side of stagefight: starts `stagefight lsp` for .story files and talks to it over
// stdio (vscode-languageclient).  Plain JavaScript, nothing to compile.  The colours come from
// syntaxes/story.tmLanguage.json; everything else (errors as you type, completion, hover, go to
// definition, quick fixes) from the server.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration("stagefight.server");
  const command = config.get("command", "stagefight");
  const args = config.get("args", ["lsp"]);
  // TransportKind.stdio adds --stdio to the arguments; `stagefight lsp` accepts it.
  const serverOptions = { command, args, transport: TransportKind.stdio };
  const clientOptions = {
    documentSelector: [{ scheme: "file", language: "story" }, { scheme: "untitled", language: "story" }],
    outputChannelName: "stagefight",
  };
  client = new LanguageClient("stagefight", "stagefight stories", serverOptions, clientOptions);
  client.start().catch((error) => {
    vscode.window.showErrorMessage(
      `stagefight: could not start "${command} ${args.join(" ")}" (${error.message || error}). ` +
      "Install it with pip install 'stagefight[lsp]', or set stagefight.server.command to its path.");
  });
  context.subscriptions.push({ dispose: () => client && client.stop() });
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
