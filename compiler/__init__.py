"""compiler: resolves, validates and lowers a story's AST into a ``CompiledStory``.

Front door: ``compiler.driver`` (``compile_source``, ``compile_file``,
``read_story``).  The one contract with the runtime is ``compiler.compiled``
(the ``CompiledStory`` and its JSON), which imports only the standard library.
This ``__init__`` imports nothing, so that the planner and the renderer, which
read ``compiler.compiled``, do not load the parser and lark with it.
"""
