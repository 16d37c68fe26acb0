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
