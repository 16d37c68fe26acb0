"""compiler: resolves, validates and lowers a story's AST into a ``CompiledStory``."""
