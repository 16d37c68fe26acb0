"""dsl: the ``.story`` language, parsed from text into a typed AST.

Front door: ``dsl.parser.parse(text, filename)`` -> ``dsl.ast.Story``; it
raises ``dsl.errors.StoryErrors`` holding every broken line of the file, in
source order.  The grammar is ``dsl/story.lark``.

``dsl.errors`` is the bottom of the whole project: the error hierarchy every
stage raises (with its ``Span``) and ``did_you_mean``, importing only the
standard library.  This ``__init__`` therefore imports nothing: re-exporting
the parser here would load lark into every module that only raises an error
(the BVH reader, the motion store, the renderer).
"""
