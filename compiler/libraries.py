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


MIXED = "+"
"""Joins the names of a mixed library (``running+boxing``), as the motion layer names it
(``runtime.motion.libraries.COMBINED``; a test checks they agree)."""


def mixed_name(names: tuple[str, ...]) -> str:
    """The library a CAST line's ``running and boxing`` names."""
    return MIXED.join(names)


def mixed_info(infos: tuple[LibraryInfo, ...]) -> LibraryInfo:
    """What the compiler knows of a mixed library: every tag and category of each, the fastest top speed,
    per tag the shortest and longest action of any and the earliest landing of any (issue 12, item 7)."""
    categories: dict[str, str] | None = {}
    timings: dict[str, tuple[float, float, float | None]] | None = {}
    for info in infos:
        if categories is not None:
            categories = None if info.categories is None else {**info.categories, **categories}
        if timings is not None and info.timings is not None:
            for tag, (lo, hi, land) in info.timings.items():
                if tag in timings:
                    lo0, hi0, land0 = timings[tag]
                    lands = [x for x in (land0, land) if x is not None]
                    timings[tag] = (min(lo0, lo), max(hi0, hi), min(lands) if lands else None)
                else:
                    timings[tag] = (lo, hi, land)
        else:
            timings = None
    return LibraryInfo(name=mixed_name(tuple(i.name for i in infos)), tags=frozenset().union(*(i.tags for i in infos)),
                       top_speed=max(i.top_speed for i in infos), categories=categories,
                       unusable=None if any(i.unusable is None for i in infos) else infos[0].unusable,
                       timings=timings)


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

    # optional: ``mix_problem(names) -> str | None``, why the libraries cannot be mixed in one character's
    # motions (different skeletons), or None; a catalog without it lets every mix pass the compiler

