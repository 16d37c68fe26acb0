"""Small motion data shared by the motion-layer tests: short generated sessions, made once per process."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from runtime.motion import annotations, bvh
from runtime.motion.annotations import ActionAnnotation
from runtime.motion.generate import generate_session
from runtime.motion.libraries import build_library
from runtime.motion.library import MotionLibrary
from runtime.motion.skeleton import Motion

SCALE = 0.15
"""About 25 actions a take: every base tag of the library at least once."""


@lru_cache(maxsize=None)
def short_session(library: str, seed: int = 5, scale: float = SCALE) -> tuple[Motion, tuple[ActionAnnotation, ...]]:
    motion, records = generate_session(library, np.random.default_rng(seed), scale=scale)
    return motion, tuple(records)


@lru_cache(maxsize=None)
def small_library(library: str, seed: int = 5) -> MotionLibrary:
    """A library built from one short take with its ground-truth annotations."""
    motion, records = short_session(library, seed)
    return build_library(library, [motion], [list(records)])


def write_session(folder: Path, library: str, seed: int = 5, name: str | None = None) -> tuple[Path, Path]:
    """A short take written as the generator writes one: BVH + annotation file."""
    motion, records = short_session(library, seed)
    name = name or f"{library}_{seed:02d}"
    folder.mkdir(parents=True, exist_ok=True)
    b, a = folder / f"{name}.bvh", folder / f"{name}.annotations.txt"
    bvh.save(b, motion)
    annotations.write(a, records, session=b.name, fps=motion.fps)
    return b, a


def fake_session_files(monkeypatch, seeds: tuple[int, ...] = (5,)) -> list[str]:  # type: ignore[no-untyped-def]
    """Make the built-in libraries' sessions short takes (written into the cache), recording each call."""
    import runtime.motion.generate as generate

    calls: list[str] = []

    def session_files(library: str, *, cache_dir=None, seed=None, progress=None):  # type: ignore[no-untyped-def]
        calls.append(library)
        folder = Path(cache_dir) / "sessions" / f"{library}-test"
        out = []
        for s in seeds:
            b, a = folder / f"{library}_{s:02d}.bvh", folder / f"{library}_{s:02d}.annotations.txt"
            if not (b.exists() and a.exists()):
                b, a = write_session(folder, library, s)
            out.append((b, a))
        return out

    monkeypatch.setattr(generate, "session_files", session_files)
    return calls
