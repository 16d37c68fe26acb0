"""The cache of compiled motion libraries: its layout, what a library is made from, keys and lookups.

Layout under ``cachedir.cache_root()`` (never committed)::

    sessions/<library>-seed<S>/         the generator's BVH + annotation files (built-in libraries)
    imports/<name>/                     copies of an imported library's files and its manifest.json
    libraries/<name>.npz, <name>.json   the compiled library (file format: ``runtime.motion.store``)

A compiled library is fresh while its stored ``key`` equals the key of its
``Inputs``: a SHA-256 over the store's format version, the code
(``cachedir.source_hash``: every source file of the motion package), the
library's name and options, and the bytes of every input file (BVH,
annotations, body-part overrides).  Anything else (other inputs, other code,
a corrupt file) is a miss and the front door (``runtime.motion.libraries``)
rebuilds it.  This module never builds.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from dsl.errors import did_you_mean
from runtime.errors import LibraryError
from runtime.files import atomic_write_text

from .cachedir import cache_root, source_hash
from .library import MotionLibrary
from .store import FORMAT, STORE_VERSION, read_library, read_summary, save_library
from .vocabulary import BUILTIN

__all__ = ["IMPORT_FORMAT", "NAME", "Inputs", "cached_library", "commit_import", "discard_import", "imported_inputs",
           "imported_names", "is_stored", "library_names", "library_path", "stage_import", "store_library",
           "stored_summary", "unknown_library"]

NAME = re.compile(r"^[a-z][a-z0-9_]{0,39}$")
"""An imported library's name: lowercase letters, digits and ``_``, starting with a letter."""
IMPORT_FORMAT = "stagefight.import"
IMPORT_VERSION = 1
"""The layout of an import's manifest.json."""
OVERRIDES_FILE = "bodyparts.txt"
"""An import's copy of its body-part override file."""


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@dataclass(frozen=True)
class Inputs:
    """Everything a compiled library is made from."""

    name: str
    bvh: tuple[Path, ...]
    annotations: tuple[Path | None, ...]
    """One per BVH file (or None: the analyzer cuts that session)."""
    vocabulary: str | None = None
    scale: float | None = None
    overrides: Path | None = None
    """A body-part override file."""

    def key(self) -> str:
        """The key a compiled library of these inputs is stored under (module docstring); reads every file."""
        files = [[p.name, _sha(p)] for p in self.bvh]
        anns = [[p.name, _sha(p)] if p is not None else None for p in self.annotations]
        ov = [self.overrides.name, _sha(self.overrides)] if self.overrides is not None else None
        blob = json.dumps([FORMAT, STORE_VERSION, source_hash(), self.name, self.vocabulary, self.scale,
                           files, anns, ov], sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()


# --------------------------------------------------------------------------- names


def library_path(name: str, cache_dir: str | os.PathLike[str] | None = None) -> Path:
    """Where library ``name`` is stored (without suffix)."""
    return cache_root(cache_dir) / "libraries" / name


def _import_dir(name: str, cache_dir: str | os.PathLike[str] | None) -> Path:
    return cache_root(cache_dir) / "imports" / name


def imported_names(cache_dir: str | os.PathLike[str] | None = None) -> list[str]:
    """Names of the libraries imported into the cache."""
    root = cache_root(cache_dir) / "imports"
    if not root.is_dir():
        return []
    return sorted(p.name for p in root.iterdir() if (p / "manifest.json").is_file() and NAME.match(p.name))


def library_names(cache_dir: str | os.PathLike[str] | None = None) -> list[str]:
    """The built-in libraries and those imported into the cache."""
    return sorted(set(BUILTIN) | set(imported_names(cache_dir)))


def unknown_library(name: str, cache_dir: str | os.PathLike[str] | None) -> LibraryError:
    """The error for a library name that is neither built in nor imported, with a did-you-mean hint."""
    names = library_names(cache_dir)
    hint = did_you_mean(name, names)
    imp = imported_names(cache_dir)
    known = ", ".join(sorted(BUILTIN)) + (f"; imported: {', '.join(imp)}" if imp else "")
    return LibraryError(f"no motion library named {name!r} (built in: {known})",
                        hint=hint or "import one with: stagefight motions import FILES... --as NAME")


# --------------------------------------------------------------------------- imports


def imported_inputs(name: str, cache_dir: str | os.PathLike[str] | None = None) -> Inputs:
    """What imported library ``name`` is made from, as its manifest says; ``unknown_library`` if there is none."""
    folder = _import_dir(name, cache_dir)
    try:
        man = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise unknown_library(name, cache_dir) from None
    except (OSError, ValueError) as exc:
        raise LibraryError(f"imported library {name!r}: its manifest cannot be read ({exc}); import it again",
                           hint=f"stagefight motions import FILES... --as {name}") from None
    try:
        return Inputs(name, tuple(folder / f for f in man["bvh"]),
                      tuple(None if a is None else folder / a for a in man["annotations"]),
                      man.get("vocabulary"), man.get("scale"),
                      None if man.get("overrides") is None else folder / man["overrides"])
    except (KeyError, TypeError) as exc:
        raise LibraryError(f"imported library {name!r}: its manifest is malformed ({exc}); import it again") from None


def _staging_dir(name: str, cache_dir: str | os.PathLike[str] | None) -> Path:
    folder = _import_dir(name, cache_dir)
    return folder.with_name(f".{name}.tmp")


def stage_import(name: str, files: Sequence[Path], annotations: Sequence[Path | None], *, vocabulary: str | None,
                 scale: float | None, overrides: str | os.PathLike[str] | None,
                 cache_dir: str | os.PathLike[str] | None = None) -> Inputs:
    """Copy an import's files (``annotations``: one per BVH file, or None) and its manifest into a staging
    folder beside ``imports/<name>/``; the ``Inputs`` returned point there.  ``commit_import`` puts the
    folder in place, ``discard_import`` removes it."""
    tmp = _staging_dir(name, cache_dir)
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    man = {"format": IMPORT_FORMAT, "version": IMPORT_VERSION, "name": name, "vocabulary": vocabulary,
           "scale": scale, "bvh": [p.name for p in files], "annotations": [], "overrides": None,
           "originals": [str(p.resolve()) for p in files]}
    for p in files:
        shutil.copyfile(p, tmp / p.name)
    for p, a in zip(files, annotations):
        if a is None:
            man["annotations"].append(None)
        else:
            dest = f"{p.stem}.annotations.txt"
            shutil.copyfile(a, tmp / dest)
            man["annotations"].append(dest)
    if overrides is not None:
        shutil.copyfile(overrides, tmp / OVERRIDES_FILE)
        man["overrides"] = OVERRIDES_FILE
    atomic_write_text(tmp / "manifest.json", json.dumps(man, indent=1, sort_keys=True) + "\n")
    return Inputs(name, tuple(tmp / f for f in man["bvh"]),
                  tuple(None if a is None else tmp / a for a in man["annotations"]), vocabulary, scale,
                  None if overrides is None else tmp / OVERRIDES_FILE)


def commit_import(name: str, cache_dir: str | os.PathLike[str] | None = None) -> None:
    """Replace ``imports/<name>/`` with the staged folder."""
    folder = _import_dir(name, cache_dir)
    shutil.rmtree(folder, ignore_errors=True)
    os.replace(_staging_dir(name, cache_dir), folder)


def discard_import(name: str, cache_dir: str | os.PathLike[str] | None = None) -> None:
    """Remove the staged folder of a failed import."""
    shutil.rmtree(_staging_dir(name, cache_dir), ignore_errors=True)


# --------------------------------------------------------------------------- lookups


def cached_library(name: str, key: str, cache_dir: str | os.PathLike[str] | None = None) -> MotionLibrary | None:
    """Library ``name`` from the cache if it is stored under ``key`` and intact, else None."""
    return read_library(library_path(name, cache_dir), key=key)


def is_stored(name: str, cache_dir: str | os.PathLike[str] | None = None) -> bool:
    """Whether a compiled library ``name`` is in the cache at all (fresh or not)."""
    return library_path(name, cache_dir).with_suffix(".json").is_file()


def stored_summary(name: str, key: str, cache_dir: str | os.PathLike[str] | None = None) -> dict | None:
    """The stored summary of library ``name`` if it is stored under ``key``, else None (the npz is not read)."""
    return read_summary(library_path(name, cache_dir), key=key)


def store_library(lib: MotionLibrary, key: str, cache_dir: str | os.PathLike[str] | None = None) -> None:
    """Store a compiled library in the cache under ``key``."""
    save_library(lib, library_path(lib.name, cache_dir), key=key)
