"""Library catalogs for the compiler's tests: in memory, nothing built, read or cached.

The compiler asks a ``compiler.libraries.LibraryCatalog`` for a library's tags and
top speed.  The command line passes the motion store's (``runtime.commands.catalog``),
which may build a library on first use; these fakes answer at once, so that the
compiler's and the parser's tests need no motion library at all.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from compiler.libraries import DEFAULT_RUN_SPEED, DEFAULT_WALK_SPEED, LibraryInfo
from runtime.motion import vocabulary


class FakeCatalog:
    """A ``LibraryCatalog`` over the given libraries and role words."""

    def __init__(self, infos: Iterable[LibraryInfo], role_words: Mapping[str, str] | None = None) -> None:
        self._infos = {i.name: i for i in infos}
        self._roles = dict(role_words or {})

    def names(self) -> list[str]:
        return sorted(self._infos)

    def role_words(self) -> dict[str, str]:
        return dict(self._roles)

    def info(self, name: str) -> LibraryInfo | None:
        return self._infos.get(name)


def builtin_info(name: str) -> LibraryInfo:
    """A built-in library as the store's catalog describes it (its vocabulary's tags), at the
    documented default speed (3 m/s walking, 6 m/s running) instead of the measured one."""
    base = vocabulary.BUILTIN[name]
    speed = DEFAULT_RUN_SPEED if name == "running" else DEFAULT_WALK_SPEED
    return LibraryInfo(name=name, tags=vocabulary.library_tags(base), top_speed=speed, categories=dict(base))


def builtin_catalog() -> FakeCatalog:
    """The built-in libraries (boxing, sword, running) and their role words, at default speeds."""
    return FakeCatalog([builtin_info(name) for name in vocabulary.BUILTIN], vocabulary.ROLE_WORDS)
