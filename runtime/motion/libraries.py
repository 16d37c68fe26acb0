"""The front door of the motion package: load, build, save, read and import compiled motion libraries.

Everything outside ``runtime.motion`` that wants a library comes here::

    load_library(name, *, cache_dir=None, progress=None) -> MotionLibrary
    import_library(name, files, *, annotations=(), scale=None, vocabulary=None, overrides=None, ...) -> MotionLibrary
    build_library(name, motions, annotations, ...) -> MotionLibrary      (in memory, no files)
    save_library(lib, path, *, key="") / read_library(path, *, key=None)  (one library's files)
    library_names(cache_dir=None), imported_names(cache_dir=None), cached_summary(name), summary(lib)

``load_library`` gives library ``name`` (``boxing``, ``sword``, ``running``
or an imported one) from the cache when it is fresh (``runtime.motion.cache``:
same code, same input files), else builds it now from its sessions (a
built-in library's are generated on first use, ``runtime.motion.generate``)
and stores it, with progress on stderr by default.  The layers below it:
``library`` (the data model), ``build`` (the compile), ``store`` (the file
format), ``cache`` (where files live and when they are stale).
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from dsl.errors import did_you_mean
from runtime.errors import LibraryError
from runtime.progress import LineProgress, status_line

from . import annotations as ann_io
from . import bvh, cache, generate
from .bodyparts import map_body_parts
from .borrow import BORROW_FOR, BORROW_FROM, borrowed_sessions
from .build import BONE_SLACK, BONE_TOLERANCE, FPS, build_library, merge_takes, missing_kinds
from .cache import Inputs, imported_names, library_names
from .cachedir import cache_root
from .library import BodyPart, MotionLibrary
from .signals import facing_calibration
from .skeleton import Motion
from .store import read_library, save_library, summary
from .vocabulary import BUILTIN, ROLE_WORDS

__all__ = ["COMBINED", "Inputs", "Progress", "borrow_reactions", "build_from", "check_combination", "combined_name",
           "combined_names", "build_library", "cached_summary", "check_import_name", "import_library", "imported_names",
           "load_libraries",
           "inputs_for", "library_names", "load_library", "read_library", "save_library",
           "summary"]

Progress = LineProgress


COMBINED = "+"
"""Joins the names of a mixed library: ``running+boxing`` is the running and the boxing motions in one
library (a story's ``CAST`` line ``RUNNER: running and boxing, ...``)."""


def combined_names(name: str) -> list[str] | None:
    """The libraries a mixed library's name joins (``running+boxing`` -> running, boxing), else None."""
    return name.split(COMBINED) if COMBINED in name else None


def combined_name(names: Sequence[str]) -> str:
    """The name of the mixed library of ``names``, in their order."""
    return COMBINED.join(names)


def check_combination(names: Sequence[str], *, cache_dir: str | os.PathLike[str] | None = None,
                      progress: Progress | None = None) -> None:
    """Refuse a mixed library of ``names`` (each built-in or imported) unless they are distinct and their
    motions are of one skeleton (same joints, bones within ``build.BONE_TOLERANCE``: the takes merge).

    Loads (or builds) each library; raises ``LibraryError`` saying which two differ and how."""
    if len(names) < 2 or len(set(names)) != len(names):
        raise LibraryError(f"a mixed library names two or more different libraries, not {' and '.join(names)}")
    libs = [load_library(n, cache_dir=cache_dir, progress=progress) for n in names]
    first = libs[0]
    for lib in libs[1:]:
        sk, ok = lib.skeleton, first.skeleton
        if sk.names != ok.names or sk.parents != ok.parents:
            raise LibraryError(f"the {first.name} and {lib.name} motions are of different skeletons "
                               f"({ok.joint_count} and {sk.joint_count} joints): a character's motions play on one body",
                               hint="mix libraries of one performer's skeleton (the built-in boxing and running are)")
        a, b = np.asarray(ok.offsets)[1:], np.asarray(sk.offsets)[1:]
        la = np.linalg.norm(a, axis=1)
        if np.any(np.linalg.norm(a - b, axis=1) > BONE_TOLERANCE * la + BONE_SLACK):
            raise LibraryError(f"the {first.name} and {lib.name} motions are of different skeletons (their bones "
                               f"differ by more than {BONE_TOLERANCE:.0%}): a character's motions play on one body",
                               hint="mix libraries of one performer's skeleton (the built-in boxing and running are)")


def _combined_inputs(name: str, names: Sequence[str], cache_dir: str | os.PathLike[str] | None,
                     progress: Progress | None) -> Inputs:
    specs = [inputs_for(n, cache_dir=cache_dir, progress=progress) for n in names]
    if any(combined_names(n) for n in names):
        raise LibraryError(f"library {name!r}: a mixed library mixes libraries, not mixed ones")
    if len({(sp.scale, sp.overrides) for sp in specs}) > 1:
        raise LibraryError(f"library {name!r}: {' and '.join(names)} were imported with different --scale or "
                           "body-part overrides; import them alike to mix them")
    # the annotations' tags are each library's own: not checked against one vocabulary
    return Inputs(name, tuple(b for sp in specs for b in sp.bvh), tuple(a for sp in specs for a in sp.annotations),
                  None, specs[0].scale, specs[0].overrides)


def inputs_for(name: str, *, cache_dir: str | os.PathLike[str] | None = None, progress: Progress | None = None) -> Inputs:
    """What library ``name`` is built from (for a built-in one, its generated session, made if missing; for a
    mixed one, ``running+boxing``, the sessions of each library it names, in order)."""
    parts = combined_names(name)
    if parts is not None:
        return _combined_inputs(name, parts, cache_dir, progress)
    if name in BUILTIN:
        # looked up on the module at call time, so tests can swap in short sessions
        files = generate.session_files(name, cache_dir=cache_root(cache_dir), progress=progress)
        return Inputs(name, tuple(Path(b) for b, _ in files), tuple(Path(a) for _, a in files), name)
    return cache.imported_inputs(name, cache_dir)


def load_libraries(names: Iterable[str], *, cache_dir: str | os.PathLike[str] | None = None,
                   progress: Progress | None = None) -> dict[str, MotionLibrary]:
    """Every library named (a cast's ``c.library`` for each character), by name in sorted order."""
    return {name: load_library(name, cache_dir=cache_dir, progress=progress) for name in sorted(set(names))}


def load_library(name: str, *, cache_dir: str | os.PathLike[str] | None = None,
                 progress: Progress | None = None) -> MotionLibrary:
    """The compiled library ``name`` (built-in or imported), from the cache or built now (module docstring)."""
    say = progress or status_line
    spec = inputs_for(name, cache_dir=cache_dir, progress=say)
    try:
        key = spec.key()
    except OSError as exc:
        raise LibraryError(f"library {name!r}: an input file is missing ({exc}); import it again") from None
    lib = cache.cached_library(name, key, cache_dir)
    if lib is not None:
        return lib
    lib = build_from(spec, progress=say, cache_dir=cache_dir)
    cache.store_library(lib, key, cache_dir)
    return lib


def cached_summary(name: str, *, cache_dir: str | os.PathLike[str] | None = None) -> dict | None:
    """The summary of library ``name`` if a compiled, up-to-date copy is cached; nothing is built
    (a built-in library's session files are checked, which takes milliseconds)."""
    if not cache.is_stored(name, cache_dir):
        return None
    try:
        return cache.stored_summary(name, inputs_for(name, cache_dir=cache_dir).key(), cache_dir)
    except (LibraryError, OSError):
        return None


def build_from(spec: Inputs, *, progress: Progress | None = None,
               cache_dir: str | os.PathLike[str] | None = None) -> MotionLibrary:
    """Read an ``Inputs``' files and compile them (no cache; ``cache_dir`` is where the built-in
    session to borrow reactions from lives, ``borrow_reactions``)."""
    say = progress or (lambda _m: None)
    started = time.perf_counter()
    motions = []
    anns: list[list[ann_io.ActionAnnotation] | None] = []
    for k, (b, a) in enumerate(zip(spec.bvh, spec.annotations)):
        say(f"building {spec.name}: reading {b.name} ({k + 1}/{len(spec.bvh)})")
        m = bvh.load(b, scale=spec.scale, fps=FPS)
        motions.append(m)
        anns.append(None if a is None else ann_io.read_resampled(a, FPS, float(m.meta.get("file_fps", FPS)),
                                                                m.frame_count, spec.vocabulary))
    parts = map_body_parts(motions[0].skeleton, spec.overrides) if spec.overrides else None
    owner = None
    mixed = combined_names(spec.name)
    if mixed is not None:  # which library each session comes from, for the graph to link them
        owner = [k for k, n in enumerate(mixed) for _ in inputs_for(n, cache_dir=cache_dir).bvh]
    lib = build_library(spec.name, motions, anns, parts=parts, progress=say, vocabulary=spec.vocabulary,
                        sources=[b.name for b in spec.bvh], session_library=owner)
    voc = lib.meta.get("vocabulary")
    if spec.name not in BUILTIN and voc in BORROW_FOR and "no reaction" in missing_kinds(lib):
        source = BORROW_FROM[voc]
        borrowed = borrow_reactions(spec.name, motions, parts or lib.parts, cache_dir=cache_dir, progress=say,
                                    source=source)
        if borrowed:
            say(f"building {spec.name}: no reaction of its own: borrowing {len(borrowed)} stretch(es) of "
                f"{source}'s reactions, retargeted to its skeleton")
            # the vocabulary the first build settled on: a borrowed session's name must not sway the guess
            lib = build_library(spec.name, motions, anns, parts=parts, progress=say, vocabulary=voc,
                                sources=[b.name for b in spec.bvh], borrowed=borrowed, borrowed_from=source,
                                session_library=owner)
    if combined_names(spec.name) is not None:
        lib.meta["combined"] = combined_names(spec.name)
    lib.meta["build_seconds"] = round(time.perf_counter() - started, 3)
    say(f"built {spec.name}: {len(lib.actions)} actions, {lib.graph.number_of_nodes()} graph nodes "
        f"in {lib.meta['build_seconds']:.1f} s\n")
    return lib


def borrow_reactions(name: str, motions: Sequence[Motion], parts: Sequence[BodyPart], *,
                     cache_dir: str | os.PathLike[str] | None = None,
                     progress: Progress | None = None,
                     source: str = "boxing") -> list[tuple[Motion, list[ann_io.ActionAnnotation]]]:
    """The built-in library ``source``'s reactions (``borrow.BORROW_FROM`` of the vocabulary) retargeted
    to the skeleton of ``motions`` (``runtime.motion.borrow``), read from its generated session (made if
    missing)."""
    files = generate.session_files(source, cache_dir=cache_root(cache_dir), progress=progress)
    sources = []
    for b, a in files:
        m = bvh.load(b, fps=FPS)
        sources.append((m, list(ann_io.read_resampled(a, FPS, float(m.meta.get("file_fps", FPS)), m.frame_count,
                                                      source))))
    source_parts = map_body_parts(sources[0][0].skeleton)
    takes = merge_takes(name, motions)
    return borrowed_sessions(sources, source_parts, takes[0], parts,
                             source_face=facing_calibration([m for m, _ in sources], source_parts),
                             target_face=facing_calibration(takes, tuple(parts)))


def check_import_name(name: str, reserved: Iterable[str] = ()) -> None:
    """Refuse a name an import may not take: not a library name, a built-in library, a role word
    (``boxer``, ``swordsman``, ``runner``: a story's CAST line would then mean the import), or one of
    ``reserved`` (the command line adds the story language's built-in style names)."""
    if not cache.NAME.match(name):
        raise LibraryError(f"{name!r} is not a library name: lowercase letters, digits and _, starting with a letter")
    if name in BUILTIN:
        raise LibraryError(f"{name!r} is a built-in library; import under another name")
    if name in ROLE_WORDS:
        raise LibraryError(f"{name!r} is the role word of the built-in library {ROLE_WORDS[name]!r}: every story's "
                           f"{name!r} would mean the import; import under another name",
                           hint=f"for example: --as my_{name}")
    if name in set(reserved):
        raise LibraryError(f"{name!r} is a built-in name of the story language (a fighting style); "
                           "import under another name", hint=f"for example: --as my_{name}")


def import_library(name: str, files: Sequence[str | os.PathLike[str]], *,
                   annotations: Sequence[str | os.PathLike[str]] = (), scale: float | None = None,
                   vocabulary: str | None = None, overrides: str | os.PathLike[str] | None = None,
                   cache_dir: str | os.PathLike[str] | None = None, progress: Progress | None = None) -> MotionLibrary:
    """Import BVH files as library ``name``: check them, copy them into the cache, build and store the library.

    Each annotation file amends the session it names on its ``# session`` line
    (by file name), else the BVH file in the same position.  Nothing is
    written unless every file reads.
    """
    check_import_name(name)
    if not files:
        raise LibraryError("no BVH files to import")
    if vocabulary is not None and vocabulary not in BUILTIN:
        raise LibraryError(f"unknown vocabulary {vocabulary!r}", hint=did_you_mean(vocabulary, BUILTIN))
    paths = [Path(f) for f in files]
    if len({p.name for p in paths}) != len(paths):
        raise LibraryError("two of the files have the same name; rename one")
    motions = [bvh.load(p, scale=scale, fps=FPS) for p in paths]  # raises MotionFileError, naming the file and line
    pairs: list[Path | None] = [None] * len(paths)
    for k, a in enumerate(Path(x) for x in annotations):
        session = ann_io.read(a).session
        if session is not None and Path(session).name in [p.name for p in paths]:
            idx = [p.name for p in paths].index(Path(session).name)
        elif k < len(paths):
            idx = k
        else:
            raise LibraryError(f"{a}: which BVH file does it annotate? Its '# session' line names none of the files")
        if pairs[idx] is not None:
            raise LibraryError(f"{a}: {paths[idx].name} already has an annotation file ({pairs[idx]})")
        ann_io.read_resampled(a, FPS, float(motions[idx].meta.get("file_fps", FPS)), motions[idx].frame_count,
                              vocabulary)
        pairs[idx] = a
    spec = cache.stage_import(name, paths, pairs, vocabulary=vocabulary, scale=scale, overrides=overrides,
                              cache_dir=cache_dir)
    try:
        lib = build_from(spec, progress=progress or status_line, cache_dir=cache_dir)
        key = spec.key()
    except BaseException:
        cache.discard_import(name, cache_dir)
        raise
    cache.commit_import(name, cache_dir)
    cache.store_library(lib, key, cache_dir)
    return lib
