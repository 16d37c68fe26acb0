"""Sessions: whole takes performed, rigged, labelled, and cached as BVH + annotation files.

``generate_session`` performs one take of a library in memory.
``session_files`` makes the library's full session (several takes) on first
use, in ``<cache>/sessions/<library>-seed<seed>/``, and reuses it while its
manifest still matches the code (``cachedir.source_hash``: the source of the
whole motion package, so any change to the generator remakes the session),
the seed and the files' checksums; anything else is regenerated in place
(written atomically, the manifest last, so a half-written session is never
trusted).
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from runtime.errors import LibraryError
from runtime.files import atomic_write_text
from runtime.progress import LineProgress, status_line

from .. import bvh
from ..annotations import ActionAnnotation
from ..annotations import write as write_annotations
from ..cachedir import cache_root, source_hash
from ..skeleton import Motion, end_site_positions, forward_kinematics
from . import boxing, running, sword
from .performer import Performer
from .skeleton import build_skeleton

FPS = 60.0
MANIFEST = "manifest.json"
MANIFEST_FORMAT = "stagefight.sessions"
MANIFEST_VERSION = 1
"""The layout of a session's manifest; bump when it changes.  Which code made the files is not a version
to bump by hand: the manifest's ``code`` field holds the package's ``source_hash``."""

Progress = LineProgress


@dataclass(frozen=True)
class LibrarySpec:
    name: str
    takes: int
    """BVH files of the full session."""
    seed: int
    """Default seed of the full session."""
    sword: bool
    new_performer: Callable[[np.random.Generator, float], Performer]
    perform: Callable[..., None]


LIBRARIES: dict[str, LibrarySpec] = {
    "boxing": LibrarySpec("boxing", 3, 2009_1, False, boxing.new_performer, boxing.perform),
    "sword": LibrarySpec("sword", 3, 2009_2, True, sword.new_performer, sword.perform),
    "running": LibrarySpec("running", 2, 2009_3, False, running.new_performer, running.perform),
}

_LOCOMOTION = frozenset({"walk", "run", "sprint", "turn", "stop", "stand", "side_step", "dodge", "catch", "stumble",
                         "step_forward", "step_back", "step_left", "step_right"})
_PART_POINT = {"left_hand": ("end", "LeftHand"), "right_hand": ("end", "RightHand"),
               "left_foot": ("end", "LeftToeBase"), "right_foot": ("end", "RightToeBase"), "sword": ("end", "Sword")}


def _spec(library: str) -> LibrarySpec:
    try:
        return LIBRARIES[library]
    except KeyError:
        raise LibraryError(f"no built-in motion library '{library}' (built in: {', '.join(LIBRARIES)})") from None


def generate_session(library: str, rng: np.random.Generator, *, scale: float = 1.0, name: str = "",
                     progress: Callable[[int, int], None] | None = None) -> tuple[Motion, list[ActionAnnotation]]:
    """Perform one take of ``library`` and return its motion and ground-truth actions.

    ``scale`` sizes the take: 1.0 is a full take (about 100 actions); tests use
    about 0.1-0.2, which still performs every base tag at least once.
    """
    spec = _spec(library)
    p = spec.new_performer(rng, FPS)
    spec.perform(p, scale, progress)
    out = p.render(build_skeleton(sword=spec.sword), name or library)
    motion = out.motion
    motion.meta["contacts"] = out.contacts
    records = _measure(motion, p.records, library)
    return motion, records


def _measure(motion: Motion, records: list[ActionAnnotation], library: str) -> list[ActionAnnotation]:
    """Add what is measured from the motion: impact speeds of attacks, mean speeds of locomotion."""
    pos, glob = forward_kinematics(motion)
    ends = end_site_positions(motion.skeleton, pos, glob)
    end_of = {motion.skeleton.names[j]: k for k, (j, _) in enumerate(motion.skeleton.end_sites)}
    out = []
    for r in records:
        if r.category == "attack" and r.part in _PART_POINT and r.active is not None:
            pt = ends[:, end_of[_PART_POINT[r.part][1]]]
            a0, a1 = r.active
            lo, hi = max(a0 - 1, 0), min(a1 + 1, motion.frame_count)
            v = np.linalg.norm(np.diff(pt[lo:hi], axis=0), axis=1) * motion.fps
            r = replace(r, impact=round(float(v.max()), 2) if v.size else 0.0)
        if library == "running" and r.base in _LOCOMOTION:
            root = motion.root_positions[r.start:min(r.end + 1, motion.frame_count), [0, 2]]
            dist = float(np.linalg.norm(np.diff(root, axis=0), axis=1).sum())
            r = replace(r, speed=round(dist / (r.frames / motion.fps), 2))
        out.append(r)
    return out


def session_dir(library: str, seed: int, cache_dir: str | os.PathLike[str] | None = None) -> Path:
    """The folder of a library's session (``cache_dir`` defaults to ``cachedir.cache_root()``)."""
    return cache_root(cache_dir) / "sessions" / f"{library}-seed{seed}"


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _valid(folder: Path, library: str, seed: int, takes: int) -> list[tuple[Path, Path]] | None:
    try:
        man = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
        if (man.get("format") != MANIFEST_FORMAT or man.get("version") != MANIFEST_VERSION
                or man.get("code") != source_hash() or man.get("library") != library or man.get("seed") != seed or len(man["takes"]) != takes):
            return None
        files = []
        for t in man["takes"]:
            b, a = folder / t["bvh"], folder / t["annotations"]
            if _sha(b) != t["bvh_sha256"] or _sha(a) != t["annotations_sha256"]:
                return None
            files.append((b, a))
        return files
    except (OSError, ValueError, KeyError, TypeError):
        return None


def session_files(library: str, *, cache_dir: str | os.PathLike[str] | None = None, seed: int | None = None,
                  progress: Progress | None = None) -> list[tuple[Path, Path]]:
    """The library's full session as (BVH, annotation) file pairs, one per take; made when missing or stale.

    ``progress`` receives one-line messages while generating (default: a line on stderr).
    """
    spec = _spec(library)
    seed = spec.seed if seed is None else int(seed)
    folder = session_dir(library, seed, cache_dir)
    files = _valid(folder, library, seed, spec.takes)
    if files is not None:
        return files
    say = progress or status_line
    folder.mkdir(parents=True, exist_ok=True)
    (folder / MANIFEST).unlink(missing_ok=True)
    takes: list[dict[str, Any]] = []
    files = []
    started = time.perf_counter()
    for k in range(spec.takes):
        name = f"{library}_{k + 1:02d}"
        say(f"generating the {library} session (first use): take {k + 1} of {spec.takes}...")
        motion, records = generate_session(library, np.random.default_rng([seed, k]), name=name)
        b, a = folder / f"{name}.bvh", folder / f"{name}.annotations.txt"
        bvh.save(b, motion)
        write_annotations(a, records, session=b.name, fps=motion.fps)
        takes.append({"bvh": b.name, "annotations": a.name, "frames": motion.frame_count, "actions": len(records),
                      "bvh_sha256": _sha(b), "annotations_sha256": _sha(a)})
        files.append((b, a))
    manifest = {"format": MANIFEST_FORMAT, "version": MANIFEST_VERSION, "code": source_hash(), "library": library,
                "seed": seed, "fps": FPS, "takes": takes}
    atomic_write_text(folder / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True) + "\n")
    say(f"generated the {library} session: {spec.takes} takes, {sum(t['actions'] for t in takes)} actions "
        f"in {time.perf_counter() - started:.1f} s\n")
    return files
