"""What the compiler needs to know of a motion library: its tags and its top speed.

The compiler never builds or reads motion data; it asks a ``LibraryCatalog``
(the command line implements one over the motion store,
``runtime.commands.catalog``).  Tests pass small fakes (``tests.catalogs``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

DEFAULT_WALK_SPEED = 3.0
"""m/s, used when a library does not know its speed yet (issue 2's documented default)."""
DEFAULT_RUN_SPEED = 6.0


@dataclass(frozen=True)
class LibraryInfo:
    name: str
    tags: frozenset[str]
    """Every tag an action of the library may carry."""
    top_speed: float
    """Metres per second the fastest locomotion of the library reaches."""
    categories: dict[str, str] | None = None
    """Base tag -> category (attack, defence, transition, reaction), when known."""
    unusable: str | None = None
    """Why no character can fight with it (nothing it may choose), when that is so; a story naming it
    is then an error at the name."""
    timings: dict[str, tuple[float, float, float | None]] | None = None
    """Tag -> (shortest, longest) seconds of the library's actions carrying it, and for attacks the
    earliest a blow of them can land (its first active frame); None when the library is not compiled
    yet (then the compiler's checks that need them are skipped)."""


class LibraryCatalog(Protocol):
    def names(self) -> list[str]:
        """Names of every library a story may use."""
        ...

    def role_words(self) -> dict[str, str]:
        """Role word -> library name (``boxer`` -> ``boxing``)."""
        ...

    def info(self, name: str) -> LibraryInfo | None:
        """The library of that name, or None when there is none."""
        ...
