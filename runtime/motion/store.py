"""Compiled motion libraries on disk: versioned npz + json in the cache, keyed by a hash of their inputs.

Layout under the cache directory (``$STAGEFIGHT_CACHE``, else ``.cache/`` in
the project; never committed)::

    sessions/<library>-v<N>-seed<S>/   the generator's BVH + annotation files (built-in libraries)
    imports/<name>/                     copies of an imported library's files and its manifest.json
    libraries/<name>.npz, <name>.json   the compiled library

The json holds the metadata (skeleton, body parts, actions, combination
table, measured top speed...), a ``key`` and the npz's SHA-256; the npz the
pooled per-frame arrays.  The key is a SHA-256 over the store's format
version, the code version (the source bytes of the motion modules that shape
a library), the library's name and options, and the bytes of every input
file (BVH, annotations, body-part overrides).  ``read_library`` returns
``None`` for a file that is missing, of another format version, built from
other inputs, or corrupt (bad json, npz not matching its checksum, arrays of
the wrong shape); ``load_library`` then rebuilds it.  Files are written
atomically, the npz first and the json last, so a half-written library is
never trusted.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import re
import shutil
import sys
import time
import zipfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from dsl.errors import did_you_mean
from runtime.errors import LibraryError, MotionFileError
from runtime.files import atomic_write_bytes, atomic_write_text, npz_bytes

from . import annotations as ann_io
from . import bvh
from .library import ActionInfo, AttackInfo, BodyPart, DefenceInfo, MotionLibrary
from .skeleton import Skeleton
from .vocabulary import BUILTIN

__all__ = ["FORMAT", "STORE_VERSION", "Inputs", "cache_root", "code_version", "import_library", "imported_names",
           "library_names", "load_library", "read_library", "save_library", "summary"]

FORMAT = "stagefight.library"
STORE_VERSION = 1
"""Bump when the stored layout changes; older files are rebuilt."""
NAME = re.compile(r"^[a-z][a-z0-9_]{0,39}$")
_CODE_MODULES = ("analyzer", "annotate", "annotations", "bodyparts", "build", "bvh", "classify", "combination",
                 "features", "graph", "library", "rotations", "skeleton", "store", "vocabulary")

Progress = Callable[[str], None]


def cache_root(override: str | os.PathLike[str] | None = None) -> Path:
    """``override``, else ``$STAGEFIGHT_CACHE``, else ``.cache/`` in the project root."""
    if override is not None:
        return Path(override)
    env = os.environ.get("STAGEFIGHT_CACHE")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2] / ".cache"


def stderr_progress(message: str) -> None:
    """One progress line on stderr, rewritten in place on a terminal (plain lines in a log)."""
    if sys.stderr.isatty():
        sys.stderr.write(f"\r{message}\033[K")
    else:
        sys.stderr.write(message.rstrip() + "\n")
    sys.stderr.flush()


@lru_cache(maxsize=1)
def code_version() -> str:
    """SHA-256 of the source of the modules that shape a compiled library."""
    h = hashlib.sha256()
    here = Path(__file__).resolve().parent
    for mod in _CODE_MODULES:
        p = here / f"{mod}.py"
        h.update(mod.encode())
        h.update(p.read_bytes() if p.exists() else b"")
    return h.hexdigest()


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
        files = [[p.name, _sha(p)] for p in self.bvh]
        anns = [[p.name, _sha(p)] if p is not None else None for p in self.annotations]
        ov = [self.overrides.name, _sha(self.overrides)] if self.overrides is not None else None
        blob = json.dumps([FORMAT, STORE_VERSION, code_version(), self.name, self.vocabulary, self.scale,
                           files, anns, ov], sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()


# --------------------------------------------------------------------------- writing and reading


def _r(x: float) -> float:
    """Floats are stored exactly (json writes the shortest repr that reads back the same), so a library
    read from the cache equals the one just built."""
    return float(x)


def _action_json(a: ActionInfo) -> dict:
    d: dict = {"index": a.index, "name": a.name, "tags": list(a.tags), "category": a.category,
               "start_node": a.start_node, "end_node": a.end_node, "frames": a.frames,
               "displacement": [_r(a.displacement[0]), _r(a.displacement[1])], "turn": _r(a.turn), "source": a.source}
    if a.attack is not None:
        t = a.attack
        d["attack"] = {"striking_part": t.striking_part, "targets": list(t.targets), "directions": list(t.directions),
                       "active": list(t.active), "impact_speed": _r(t.impact_speed), "reach": _r(t.reach)}
    if a.defence is not None:
        d["defence"] = {"positions": list(a.defence.positions), "directions": list(a.defence.directions)}
    return d


def _action_from(d: dict) -> ActionInfo:
    att = d.get("attack")
    dfc = d.get("defence")
    return ActionInfo(
        index=int(d["index"]), name=str(d["name"]), tags=tuple(d["tags"]), category=str(d["category"]),
        start_node=int(d["start_node"]), end_node=int(d["end_node"]), frames=int(d["frames"]),
        displacement=(float(d["displacement"][0]), float(d["displacement"][1])), turn=float(d["turn"]),
        source=str(d.get("source", "")),
        attack=None if att is None else AttackInfo(att["striking_part"], tuple(att["targets"]), tuple(att["directions"]),
                                                  (int(att["active"][0]), int(att["active"][1])),
                                                  float(att["impact_speed"]), float(att["reach"])),
        defence=None if dfc is None else DefenceInfo(tuple(dfc["positions"]), tuple(dfc["directions"])),
    )


def summary(lib: MotionLibrary) -> dict:
    """What the compiler's catalog needs without reading the arrays: tags, categories, speed, counts."""
    tags = sorted({t for a in lib.actions for t in a.tags})
    cats = {a.base: a.category for a in lib.actions}
    return {"tags": tags, "categories": dict(sorted(cats.items())), "top_speed": _r(lib.top_speed),
            "actions": len(lib.actions), "vocabulary": lib.meta.get("vocabulary")}


def save_library(lib: MotionLibrary, path: str | os.PathLike[str], *, key: str = "") -> tuple[Path, Path]:
    """Write ``<path>.npz`` and ``<path>.json`` (``path`` without suffix) atomically, json last."""
    base = Path(path)
    arrays = {"offsets": lib.offsets.astype(np.int64), "root": lib.root, "capsules": lib.capsules,
              "joints": lib.joints, "rotations": lib.rotations, "root_height": lib.root_height}
    data = npz_bytes(arrays)
    npz, js = base.with_suffix(".npz"), base.with_suffix(".json")
    atomic_write_bytes(npz, data)
    sk = lib.skeleton
    doc = {
        "format": FORMAT, "version": STORE_VERSION, "key": key, "name": lib.name, "fps": lib.fps,
        "npz_sha256": hashlib.sha256(data).hexdigest(),
        "skeleton": {"names": list(sk.names), "parents": list(sk.parents),
                     "offsets": [[_r(v) for v in row] for row in np.asarray(sk.offsets)],
                     "rotation_orders": list(sk.rotation_orders),
                     "end_sites": [[j, [_r(v) for v in off]] for j, off in sk.end_sites],
                     "root_position_order": sk.root_position_order},
        "parts": [{"name": p.name, "joint_a": p.joint_a, "joint_b": p.joint_b, "radius": _r(p.radius),
                   "tip": None if p.tip is None else [_r(v) for v in p.tip]} for p in lib.parts],
        "actions": [_action_json(a) for a in lib.actions],
        "table": [[d, a, _r(s)] for (d, a), s in sorted(lib.table.items())],
        "top_speed": _r(lib.top_speed), "attack_range": _r(lib.attack_range), "defence_range": _r(lib.defence_range),
        "summary": summary(lib), "meta": lib.meta,
    }
    atomic_write_text(js, json.dumps(doc, sort_keys=True, indent=1, default=_jsonable) + "\n")
    return npz, js


def _jsonable(x: object) -> object:
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.floating,)):
        return float(x)
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, tuple):
        return list(x)
    raise TypeError(f"cannot store {type(x).__name__} in a library's json")


def read_summary(path: str | os.PathLike[str], *, key: str | None = None) -> dict | None:
    """The json's summary if the file is of this version (and ``key``), else None; the npz is not read."""
    try:
        doc = json.loads(Path(path).with_suffix(".json").read_text(encoding="utf-8"))
        if doc.get("format") != FORMAT or doc.get("version") != STORE_VERSION:
            return None
        if key is not None and doc.get("key") != key:
            return None
        return dict(doc["summary"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def read_library(path: str | os.PathLike[str], *, key: str | None = None) -> MotionLibrary | None:
    """The library at ``path`` (without suffix), or None when missing, stale (other ``key``) or corrupt."""
    from .graph import to_networkx

    base = Path(path)
    try:
        doc = json.loads(base.with_suffix(".json").read_text(encoding="utf-8"))
        if doc.get("format") != FORMAT or doc.get("version") != STORE_VERSION:
            return None
        if key is not None and doc.get("key") != key:
            return None
        data = base.with_suffix(".npz").read_bytes()
        if hashlib.sha256(data).hexdigest() != doc["npz_sha256"]:
            return None
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            arrays = {k: z[k] for k in ("offsets", "root", "capsules", "joints", "rotations", "root_height")}
        s = doc["skeleton"]
        sk = Skeleton(tuple(s["names"]), tuple(int(p) for p in s["parents"]), np.array(s["offsets"], float),
                      tuple(s["rotation_orders"]), tuple((int(j), tuple(off)) for j, off in s["end_sites"]),
                      s["root_position_order"])
        parts = tuple(BodyPart(p["name"], int(p["joint_a"]), int(p["joint_b"]), float(p["radius"]),
                               None if p["tip"] is None else tuple(p["tip"])) for p in doc["parts"])
        actions = tuple(_action_from(d) for d in doc["actions"])
        off = arrays["offsets"]
        rows = int(off[-1])
        J, P = sk.joint_count, len(parts)
        if (len(off) != len(actions) + 1 or arrays["root"].shape != (rows, 3)
                or arrays["capsules"].shape != (rows, P, 2, 3) or arrays["joints"].shape != (rows, J, 3)
                or arrays["rotations"].shape != (rows, J, 4) or arrays["root_height"].shape != (rows,)
                or any(int(off[a.index + 1] - off[a.index]) != a.frames for a in actions)):
            return None
        lib = MotionLibrary(doc["name"], float(doc["fps"]), sk, parts, actions, off, arrays["root"],
                            arrays["capsules"], arrays["joints"], arrays["rotations"], arrays["root_height"],
                            table={(int(d), int(a)): float(v) for d, a, v in doc["table"]},
                            top_speed=float(doc["top_speed"]), attack_range=float(doc["attack_range"]),
                            defence_range=float(doc["defence_range"]), meta=dict(doc.get("meta", {})))
        lib.graph = to_networkx(lib)
        return lib
    except (OSError, ValueError, KeyError, TypeError, IndexError, EOFError, zipfile.BadZipFile):
        return None


# --------------------------------------------------------------------------- the front door


def imported_names(cache_dir: str | os.PathLike[str] | None = None) -> list[str]:
    """Names of the libraries imported into the cache."""
    root = cache_root(cache_dir) / "imports"
    if not root.is_dir():
        return []
    return sorted(p.name for p in root.iterdir() if (p / "manifest.json").is_file() and NAME.match(p.name))


def library_names(cache_dir: str | os.PathLike[str] | None = None) -> list[str]:
    return sorted(set(BUILTIN) | set(imported_names(cache_dir)))


def _unknown(name: str, cache_dir: str | os.PathLike[str] | None) -> LibraryError:
    names = library_names(cache_dir)
    hint = did_you_mean(name, names)
    imp = imported_names(cache_dir)
    known = ", ".join(sorted(BUILTIN)) + (f"; imported: {', '.join(imp)}" if imp else "")
    return LibraryError(f"no motion library named {name!r} (built in: {known})",
                        hint=hint or "import one with: stagefight motions import FILES... --as NAME")


def inputs_for(name: str, *, cache_dir: str | os.PathLike[str] | None = None, progress: Progress | None = None) -> Inputs:
    """What library ``name`` is built from (for a built-in one, its generated session, made if missing)."""
    if name in BUILTIN:
        from .generate import session_files

        files = session_files(name, cache_dir=cache_root(cache_dir), progress=progress)
        return Inputs(name, tuple(Path(b) for b, _ in files), tuple(Path(a) for _, a in files), name)
    folder = cache_root(cache_dir) / "imports" / name
    try:
        man = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise _unknown(name, cache_dir) from None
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


def load_library(name: str, *, cache_dir: str | os.PathLike[str] | None = None,
                 progress: Progress | None = None) -> MotionLibrary:
    """The compiled library ``name`` (built-in or imported), from the cache or built now (see module doc)."""
    say = progress or stderr_progress
    spec = inputs_for(name, cache_dir=cache_dir, progress=say)
    try:
        key = spec.key()
    except OSError as exc:
        raise LibraryError(f"library {name!r}: an input file is missing ({exc}); import it again") from None
    path = cache_root(cache_dir) / "libraries" / name
    lib = read_library(path, key=key)
    if lib is not None:
        return lib
    lib = build_from(spec, progress=say)
    save_library(lib, path, key=key)
    return lib


def cached_summary(name: str, *, cache_dir: str | os.PathLike[str] | None = None) -> dict | None:
    """The summary of library ``name`` if a compiled, up-to-date copy is cached; nothing is built
    (a built-in library's session files are checked, which takes milliseconds)."""
    path = cache_root(cache_dir) / "libraries" / name
    if not path.with_suffix(".json").is_file():
        return None
    try:
        inputs = inputs_for(name, cache_dir=cache_dir)
        return read_summary(path, key=inputs.key())
    except (LibraryError, OSError):
        return None


def _read_annotations(path: Path, motion_fps: float, file_fps: float, frames: int,
                      vocabulary: str | None) -> list[ann_io.ActionAnnotation]:
    """An annotation file's actions in the library's frames (60 fps): the file's frames are at its declared
    rate, else at its BVH file's own rate."""
    got = ann_io.read(path, vocabulary=BUILTIN.get(vocabulary) if vocabulary else None)
    rate = got.fps or file_fps
    if abs(rate - motion_fps) < 1e-9:
        acts = list(got.actions)
    else:
        k = motion_fps / rate

        def f(x: int) -> int:
            return int(round(x * k))

        acts = []
        for a in got.actions:
            act = None if a.active is None else (f(a.active[0]), max(f(a.active[1]), f(a.active[0]) + 1))
            acts.append(ann_io.ActionAnnotation(f(a.start), max(f(a.end), f(a.start) + 1), a.base, a.category,
                                                a.modifiers, a.part, a.targets, a.covers, a.directions, act,
                                                a.speed, a.impact))
    if acts and acts[-1].end > frames + 1:
        raise MotionFileError(f"the annotations reach frame {acts[-1].end} (at {motion_fps:g} fps) but the session "
                              f"has {frames} frames", path=str(path))
    return acts


def build_from(spec: Inputs, *, progress: Progress | None = None) -> MotionLibrary:
    """Read an ``Inputs``' files and compile them (no cache)."""
    from .bodyparts import map_body_parts
    from .build import FPS, build_library

    say = progress or (lambda _m: None)
    started = time.perf_counter()
    motions = []
    anns: list[list[ann_io.ActionAnnotation] | None] = []
    for k, (b, a) in enumerate(zip(spec.bvh, spec.annotations)):
        say(f"building {spec.name}: reading {b.name} ({k + 1}/{len(spec.bvh)})")
        m = bvh.load(b, scale=spec.scale, fps=FPS)
        motions.append(m)
        anns.append(None if a is None else _read_annotations(a, FPS, float(m.meta.get("file_fps", FPS)),
                                                            m.frame_count, spec.vocabulary))
    parts = map_body_parts(motions[0].skeleton, spec.overrides) if spec.overrides else None
    lib = build_library(spec.name, motions, anns, parts=parts, progress=say, vocabulary=spec.vocabulary,
                        sources=[b.name for b in spec.bvh])
    lib.meta["build_seconds"] = round(time.perf_counter() - started, 3)
    say(f"built {spec.name}: {len(lib.actions)} actions, {lib.graph.number_of_nodes()} graph nodes "
        f"in {lib.meta['build_seconds']:.1f} s\n")
    return lib


def import_library(name: str, files: Sequence[str | os.PathLike[str]], *,
                   annotations: Sequence[str | os.PathLike[str]] = (), scale: float | None = None,
                   vocabulary: str | None = None, overrides: str | os.PathLike[str] | None = None,
                   cache_dir: str | os.PathLike[str] | None = None, progress: Progress | None = None) -> MotionLibrary:
    """Import BVH files as library ``name``: check them, copy them into the cache, build and store the library.

    Each annotation file amends the session it names on its ``# session`` line
    (by file name), else the BVH file in the same position.  Nothing is
    written unless every file reads.
    """
    from .build import FPS

    if not NAME.match(name):
        raise LibraryError(f"{name!r} is not a library name: lowercase letters, digits and _, starting with a letter")
    if name in BUILTIN:
        raise LibraryError(f"{name!r} is a built-in library; import under another name")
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
        _read_annotations(a, FPS, float(motions[idx].meta.get("file_fps", FPS)), motions[idx].frame_count, vocabulary)
        pairs[idx] = a
    folder = cache_root(cache_dir) / "imports" / name
    tmp = folder.with_name(f".{name}.tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    man = {"format": "stagefight.import", "version": 1, "name": name, "vocabulary": vocabulary, "scale": scale,
           "bvh": [p.name for p in paths], "annotations": [], "overrides": None,
           "originals": [str(p.resolve()) for p in paths]}
    for p in paths:
        shutil.copyfile(p, tmp / p.name)
    for p, a in zip(paths, pairs):
        if a is None:
            man["annotations"].append(None)
        else:
            dest = f"{p.stem}.annotations.txt"
            shutil.copyfile(a, tmp / dest)
            man["annotations"].append(dest)
    if overrides is not None:
        shutil.copyfile(overrides, tmp / "bodyparts.txt")
        man["overrides"] = "bodyparts.txt"
    atomic_write_text(tmp / "manifest.json", json.dumps(man, indent=1, sort_keys=True) + "\n")
    spec = Inputs(name, tuple(tmp / f for f in man["bvh"]),
                  tuple(None if a is None else tmp / a for a in man["annotations"]), vocabulary, scale,
                  None if overrides is None else tmp / "bodyparts.txt")
    try:
        lib = build_from(spec, progress=progress or stderr_progress)
        key = spec.key()
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    shutil.rmtree(folder, ignore_errors=True)
    os.replace(tmp, folder)
    save_library(lib, cache_root(cache_dir) / "libraries" / name, key=key)
    return lib
