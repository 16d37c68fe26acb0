"""The catalog of motion libraries a story may name: built-in ones and imported ones.

Implements the compiler's ``compiler.libraries.LibraryCatalog`` protocol over
the motion store.  It lives in the application layer because it joins two
stages that must not know each other: the compiler asks only the protocol,
the motion package knows nothing of the compiler.  A built-in library's tags
are its vocabulary's (``runtime.motion.vocabulary``); an imported library's
are the tags its actions carry.  The top speed is always the one *measured*
on the compiled library (``MotionLibrary.top_speed``), so that a story gets
the same reachability warnings whatever the state of the cache:

* when an up-to-date compiled library is cached, ``info`` reads only its
  json summary (no arrays; milliseconds);
* otherwise it builds the library now, as ``stagefight motions build`` would
  (a built-in one is generated and compiled in a few seconds, with progress
  on stderr), and caches it for the next call.

``Catalog(build=False)`` never builds: it answers from the cache and falls
back to the documented defaults of ``compiler.libraries`` (3 m/s walking,
6 m/s running) for a library that is not compiled yet.  A library measured
to have no locomotion (speed 0) also gets the walking default.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterable

from compiler.libraries import DEFAULT_RUN_SPEED, DEFAULT_WALK_SPEED, MIXED, LibraryInfo, mixed_info
from runtime.motion import vocabulary
from runtime.errors import LibraryError
from runtime.motion.cache import library_path
from runtime.motion.libraries import cached_summary, check_combination, library_names, load_library, summary

__all__ = ["Catalog", "default_catalog"]


class Catalog:
    """The built-in and imported libraries of a cache (``cache_dir``; None: ``$STAGEFIGHT_CACHE``)."""

    def __init__(self, *, cache_dir: str | os.PathLike[str] | None = None, build: bool = True,
                 progress: Callable[[str], None] | None = None) -> None:
        self.cache_dir = cache_dir
        self.build = build
        self.progress = progress
        self._infos: dict[str, LibraryInfo | None] = {}

    def names(self) -> list[str]:
        return library_names(self.cache_dir)

    def role_words(self) -> dict[str, str]:
        return dict(vocabulary.ROLE_WORDS)

    def info(self, name: str) -> LibraryInfo | None:
        if name not in self._infos:
            self._infos[name] = self._info(name)
        return self._infos[name]

    def _info(self, name: str) -> LibraryInfo | None:
        if MIXED in name:  # a mixed library (a CAST line's "running and boxing"): what its libraries know
            infos = tuple(self.info(n) for n in name.split(MIXED))
            return None if any(i is None for i in infos) else mixed_info(infos)  # type: ignore[arg-type]
        if name not in self.names():
            return None
        summ = cached_summary(name, cache_dir=self.cache_dir)
        timings = None
        if summ is not None:
            timings = self._stored_timings(name)
        elif self.build:
            lib = load_library(name, cache_dir=self.cache_dir, progress=self.progress)
            summ = summary(lib)
            timings = timings_of(((a.tags, a.frames, None if a.attack is None else a.attack.active[0])
                                  for a in lib.actions), float(lib.fps))
        default = DEFAULT_RUN_SPEED if name == "running" else DEFAULT_WALK_SPEED
        speed = float(summ["top_speed"]) if summ and summ.get("top_speed") else default
        base = vocabulary.BUILTIN.get(name)
        if base is not None:
            return LibraryInfo(name=name, tags=vocabulary.library_tags(base), top_speed=speed, categories=dict(base),
                               timings=timings)
        if summ is None:
            return LibraryInfo(name=name, tags=frozenset(vocabulary.CATEGORIES), top_speed=speed)
        return LibraryInfo(name=name, tags=frozenset(summ["tags"]) | frozenset(vocabulary.CATEGORIES),
                           top_speed=speed, categories=dict(summ["categories"]), unusable=unusable(summ),
                           timings=timings)

    def mix_problem(self, names: tuple[str, ...]) -> str | None:
        """Why ``names`` cannot be mixed in one character's motions (a CAST line's ``running and boxing``),
        or None (issue 12 item 7; ``runtime.motion.libraries.check_combination``)."""
        try:
            check_combination(names, cache_dir=self.cache_dir, progress=self.progress)
        except LibraryError as exc:
            return exc.message
        return None

    def _stored_timings(self, name: str) -> dict[str, tuple[float, float, float | None]] | None:
        """The timings of a library cached up to date, from its json (its actions' frame counts and
        first active frames; the arrays are not read)."""
        try:
            doc = json.loads(library_path(name, self.cache_dir).with_suffix(".json").read_text())
            fps = float(doc["fps"])
            return timings_of(((tuple(a["tags"]), int(a["frames"]),
                                None if a.get("attack") is None else int(a["attack"]["active"][0]))
                               for a in doc["actions"]), fps)
        except (OSError, ValueError, KeyError, TypeError):
            return None


def unusable(summ: dict) -> str | None:
    """Why a compiled library (its ``summary``) gives a character nothing to choose, or None.

    The planner chooses every action but the forced reactions (``vocabulary.FORCED_ONLY``: they only
    follow a hit); a library whose actions are all forced reactions (a real take cut into nothing but
    falls) leaves it no move at all.
    """
    cats = dict(summ.get("categories") or {})
    if not cats:
        return "it has no actions"
    free = sorted(b for b in cats if b not in vocabulary.FORCED_ONLY)
    if free:
        return None
    forced = ", ".join(sorted(cats))
    return (f"all of its {summ.get('actions', len(cats))} actions are reactions that only follow a hit "
            f"({forced}); it has no attack, defence or locomotion a character can choose")


def timings_of(actions: Iterable[tuple[tuple[str, ...], int, int | None]],
               fps: float) -> dict[str, tuple[float, float, float | None]]:
    """Tag -> (shortest, longest, earliest landing) seconds over actions given as (tags, frames, first
    active frame or None): what a library offers in time, for the compiler's timing warnings."""
    out: dict[str, list[float | None]] = {}
    for tags, frames, active in actions:
        d = frames / fps
        hit = None if active is None else active / fps
        for t in tags:
            cur = out.get(t)
            if cur is None:
                out[t] = [d, d, hit]
                continue
            cur[0] = min(cur[0], d)  # type: ignore[type-var]
            cur[1] = max(cur[1], d)  # type: ignore[type-var]
            if hit is not None:
                cur[2] = hit if cur[2] is None else min(cur[2], hit)
    return {t: (round(float(v[0]), 3), round(float(v[1]), 3), None if v[2] is None else round(float(v[2]), 3))  # type: ignore[arg-type]
            for t, v in sorted(out.items())}


def default_catalog() -> Catalog:
    return Catalog()
