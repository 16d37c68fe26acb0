// Tokenises story files with VS Code's own TextMate engine (vscode-textmate on Oniguruma) and
// prints, per file, per line, the scopes of each character as JSON.  tests/test_grammar.py runs
// it, when `npm install` has been run here, to check that the Python interpreter of the test paints
// every character as VS Code does.
//
//     node test/tokenise.js syntaxes/story.tmLanguage.json FILE.story...
"use strict";

const fs = require("fs");
const path = require("path");
const vsctm = require("vscode-textmate");
const oniguruma = require("vscode-oniguruma");

const wasm = fs.readFileSync(require.resolve("vscode-oniguruma/release/onig.wasm")).buffer;
const onigLib = oniguruma.loadWASM(wasm).then(() => ({
  createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
  createOnigString: (text) => new oniguruma.OnigString(text),
}));
const [grammarPath, ...files] = process.argv.slice(2);
const registry = new vsctm.Registry({
  onigLib,
  loadGrammar: async () => vsctm.parseRawGrammar(fs.readFileSync(grammarPath, "utf8"), path.resolve(grammarPath)),
});

registry.loadGrammar("source.story").then((grammar) => {
  const out = {};
  for (const file of files) {
    let stack = vsctm.INITIAL;
    out[file] = fs.readFileSync(file, "utf8").split("\n").map((line) => {
      const result = grammar.tokenizeLine(line, stack);
      stack = result.ruleStack;
      const chars = [];
      for (const token of result.tokens) {
        for (let i = token.startIndex; i < Math.min(token.endIndex, line.length); i++) chars.push(token.scopes);
      }
      return chars;
    });
  }
  process.stdout.write(JSON.stringify(out));
});
