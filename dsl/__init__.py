"""dsl: the ``.story`` language, parsed from text into a typed AST.

Front door: ``dsl.parse(text, filename)`` -> ``dsl.ast.Story``; it raises
``dsl.errors.StoryErrors`` holding every broken line of the file, in source
order.  The grammar is ``dsl/story.lark``.
"""

from .parser import parse, parse_partial

__all__ = ["parse", "parse_partial"]
