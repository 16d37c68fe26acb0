"""Catalogs for compiler tests that are about rules, not about the generated performer's speed."""

from __future__ import annotations

import tempfile


def default_speeds() -> object:
    """The built-in libraries at the documented default speeds (3 m/s walking, 6 m/s running),
    whatever the cache holds."""
    from runtime.motion.catalog import Catalog

    return Catalog(cache_dir=tempfile.mkdtemp(prefix="stagefight-empty-cache-"), build=False)
