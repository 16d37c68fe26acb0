"""The language server (`stagefight lsp`): what an editor asks of a story, answered from the parser
and the compiler.  `document` analyses a text, `features` answers completion, hover and
definition, `keywords` reads the grammar; only `server` imports pygls."""
