"""Shared fixtures: paths to the project, its stories and the optional real data in ../shared."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
STORIES = ROOT / "stories"
SHARED_DATA = ROOT.parent / "shared" / "data"


@pytest.fixture
def cmu_dir() -> Path:
    d = SHARED_DATA / "cmu"
    if not d.is_dir():
        pytest.skip(f"real CMU motion capture not present at {d} (only in the developers' workspace)")
    return d


@pytest.fixture(scope="session", autouse=True)
def built_in_libraries() -> None:
    """Build (or load from the cache) the built-in motion libraries once, before any test runs.

    On a fresh clone the first use of a library generates its sessions and compiles it (a few
    seconds each, with progress on stderr); doing it here keeps that out of the tests that
    compare a command's exact output.
    """
    from runtime.motion.libraries import load_library

    for name in ("boxing", "sword", "running"):
        load_library(name)
