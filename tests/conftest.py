"""Shared fixtures: paths to the project, its stories and the optional real data in ../shared."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
STORIES = ROOT / "stories"
SHARED_DATA = Path(os.environ.get("STAGEFIGHT_SHARED_DATA") or ROOT.parent / "shared" / "data")
"""The optional real data (../shared/data beside the project; ``$STAGEFIGHT_SHARED_DATA`` points
elsewhere, e.g. from a git worktree)."""


@pytest.fixture
def bandai_dir() -> Path:
    d = SHARED_DATA / "bandai"
    if not d.is_dir():
        pytest.skip(f"the Bandai Namco takes are not present at {d} (only in the developers' workspace)")
    return d


@pytest.fixture
def cmu_dir() -> Path:
    d = SHARED_DATA / "cmu"
    if not d.is_dir():
        pytest.skip(f"real CMU motion capture not present at {d} (only in the developers' workspace)")
    return d


@pytest.fixture(scope="session")
def built_in_libraries() -> None:
    """The built-in motion libraries compiled in the cache, before the tests that ask for them.

    On a fresh clone the first use of a library generates its sessions and compiles it (a few
    seconds each, with progress on stderr).  A test module that compares a command's exact output
    asks for this fixture (``pytestmark = pytest.mark.usefixtures("built_in_libraries")``) so that
    the build happens before the command, not inside it.  Other tests build a library on first use;
    the compiler's and the parser's need none (they use ``tests.catalogs``).
    """
    # Imported here, not at the top: a run of the parser's or the compiler's tests alone then never
    # loads the motion package.
    from runtime.commands.catalog import Catalog

    catalog = Catalog()
    for name in ("boxing", "sword", "running"):
        catalog.info(name)
