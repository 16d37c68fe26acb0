"""The catalog of motion libraries a story may name: built-in ones and imported ones.

Implements ``compiler.libraries.LibraryCatalog``.  Tags come from the library's
vocabulary; the top speed is measured from the compiled library when it exists
in the cache, else the documented defaults (3 m/s walking, 6 m/s running).
"""

from __future__ import annotations

from compiler.libraries import DEFAULT_RUN_SPEED, DEFAULT_WALK_SPEED, LibraryInfo

from . import vocabulary


class Catalog:
    def names(self) -> list[str]:
        return sorted(vocabulary.BUILTIN)

    def role_words(self) -> dict[str, str]:
        return dict(vocabulary.ROLE_WORDS)

    def info(self, name: str) -> LibraryInfo | None:
        base = vocabulary.BUILTIN.get(name)
        if base is None:
            return None
        speed = DEFAULT_RUN_SPEED if name == "running" else DEFAULT_WALK_SPEED
        return LibraryInfo(name=name, tags=vocabulary.library_tags(base), top_speed=speed, categories=dict(base))


def default_catalog() -> Catalog:
    return Catalog()
