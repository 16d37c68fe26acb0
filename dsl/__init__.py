"""dsl: the ``.story`` language, parsed from text into a typed AST."""
