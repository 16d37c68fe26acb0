"""Where the motion layer caches what it makes, and the version of the code that made it.

Generated sessions and compiled libraries are cached under ``cache_root()``
(``$STAGEFIGHT_CACHE``, else ``.cache/`` in the project; never committed).
Everything cached there is keyed by ``source_hash()``: a SHA-256 over the
source of every module of this package (``generate/`` included), so any
change to the code that makes a session or a library remakes it, with no
list of modules or version number to keep up to date by hand.  The cost is
an occasional needless rebuild (a comment edited), a few seconds.

Imports nothing of the project, so the generator and the library cache can
both stand on it.
"""

from __future__ import annotations

import hashlib
import os
from functools import lru_cache
from pathlib import Path

__all__ = ["PACKAGE", "cache_root", "source_hash"]

PACKAGE = Path(__file__).resolve().parent
"""The folder of ``runtime.motion``, whose sources ``source_hash`` reads."""
PROJECT = PACKAGE.parents[1]
"""The project root (``.cache/`` lives there by default)."""


def cache_root(override: str | os.PathLike[str] | None = None) -> Path:
    """``override``, else ``$STAGEFIGHT_CACHE``, else ``.cache/`` in the project root."""
    if override is not None:
        return Path(override)
    env = os.environ.get("STAGEFIGHT_CACHE")
    if env:
        return Path(env)
    return PROJECT / ".cache"


@lru_cache(maxsize=1)
def source_hash() -> str:
    """SHA-256 of every ``.py`` file under ``runtime/motion``, in sorted order of their paths.

    Each file contributes its path relative to the package and its length
    before its bytes, so that moving code from one file to another changes
    the hash too.  Read once per process.
    """
    h = hashlib.sha256()
    for path in sorted(PACKAGE.rglob("*.py"), key=lambda p: p.relative_to(PACKAGE).as_posix()):
        data = path.read_bytes()
        h.update(f"{path.relative_to(PACKAGE).as_posix()}\0{len(data)}\0".encode())
        h.update(data)
    return h.hexdigest()
