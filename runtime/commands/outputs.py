"""Checking where a command will write, before it does any work.

Every command that writes files calls one of these before it plans or renders:

* ``check_output_file(path, inputs)`` for a single file (``compile -o OUT.json``);
* ``check_output_dir(folder, names, inputs)`` for a folder and every file name the run will
  write in it (``plan``, ``render``, ``watch``, ``motions export``).

Each refuses, with a ``RuntimeFailure`` naming the path (exit 2), an output that is one of the
inputs (never overwrite a story), an existing file where a folder is wanted, a folder below a
file, a folder that cannot be written, and a file name too long for the file system (counting
the temporary name ``runtime.files.atomic_write_bytes`` writes first).  Nothing is created here.

``locked(folder)`` then holds the folder for the run: a lock file ``.stagefight.lock`` in it,
held with ``flock`` (released by the kernel when the process ends, however it ends, so a killed
run never leaves a stale lock).  A second run into a folder held by another refuses at once
(exit 2), naming the other run's process and command; it never waits.
"""

from __future__ import annotations

import fcntl
import os
import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from runtime.errors import RuntimeFailure

TEMP_NAME_EXTRA = len(".") + len(".") + 8 + len(".tmp")
"""Characters ``atomic_write_bytes`` adds to a name for its temporary file (``.NAME.XXXXXXXX.tmp``)."""
DEFAULT_NAME_MAX = 255
"""The longest file name in bytes where the file system does not say (ext4, btrfs, xfs, APFS, NTFS)."""
DEFAULT_PATH_MAX = 4096
LOCK_NAME = ".stagefight.lock"
"""The lock file a run holds in its output folder while it writes there (removed at the end)."""


def _same(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return a.resolve() == b.resolve()


def _existing_ancestor(path: Path) -> Path:
    """The nearest existing path at or above ``path`` (absolute)."""
    p = Path(os.path.abspath(path))
    while not p.exists() and not p.is_symlink():
        if p.parent == p:
            break
        p = p.parent
    return p


def _limit(folder: Path, name: str, default: int) -> int:
    try:
        return int(os.pathconf(folder, name))
    except (OSError, ValueError, AttributeError):
        return default


def _check_folder(folder: Path, what: str) -> Path:
    """Refuse a folder that cannot be made or written; returns the nearest existing ancestor."""
    if folder.exists() and not folder.is_dir():
        raise RuntimeFailure(f"{folder}: is a file, not a folder; cannot write the {what} there",
                             hint="name a folder with -o (it is made if missing)")
    base = _existing_ancestor(folder)
    if not base.is_dir():
        raise RuntimeFailure(f"{folder}: {base} is a file, so no folder can be made below it",
                             hint="name a folder with -o that is not inside a file")
    if not os.access(base, os.W_OK | os.X_OK):
        raise RuntimeFailure(f"{folder}: {'the folder' if base == Path(os.path.abspath(folder)) else base} "
                             f"is not writable; cannot write the {what}",
                             hint="choose another folder with -o")
    return base


def _check_name(folder: Path, base: Path, name: str) -> None:
    name_max = _limit(base, "PC_NAME_MAX", DEFAULT_NAME_MAX)
    length = len(os.fsencode(name)) + TEMP_NAME_EXTRA
    if length > name_max:
        raise RuntimeFailure(f"{folder / name}: the file name is too long for this file system "
                             f"({len(os.fsencode(name))} bytes; at most {name_max - TEMP_NAME_EXTRA} here)",
                             hint="a character's name becomes its BVH file's name: shorten the name")
    path_max = _limit(base, "PC_PATH_MAX", DEFAULT_PATH_MAX)
    full = len(os.fsencode(os.path.abspath(folder / name))) + TEMP_NAME_EXTRA
    if full > path_max:
        raise RuntimeFailure(f"{folder / name}: the path is too long for this file system "
                             f"({full} bytes; at most {path_max})", hint="choose a shorter output folder")


def _inputs(inputs: Iterable[str | os.PathLike[str] | None]) -> list[Path]:
    return [Path(p) for p in inputs if p is not None]


def check_output_file(path: str | os.PathLike[str], inputs: Iterable[str | os.PathLike[str] | None] = (),
                      *, what: str = "output") -> Path:
    """Refuse to write ``path`` if it is an input, a folder, or cannot be written; returns it as a Path."""
    out = Path(path)
    for source in _inputs(inputs):
        if _same(out, source):
            raise RuntimeFailure(f"{out}: is the input file; writing the {what} there would overwrite it",
                                 hint="name another file with -o")
    if out.is_dir():
        raise RuntimeFailure(f"{out}: is a folder; cannot write the {what} there", hint="name a file with -o")
    folder = out.parent if str(out.parent) else Path(".")
    base = _check_folder(folder, what)
    if out.exists() and not os.access(out, os.W_OK):
        raise RuntimeFailure(f"{out}: is not writable; cannot write the {what}")
    _check_name(folder, base, out.name)
    return out


def check_output_dir(folder: str | os.PathLike[str], names: Iterable[str],
                     inputs: Iterable[str | os.PathLike[str] | None] = (), *, what: str = "outputs") -> Path:
    """Refuse ``folder`` (and the ``names`` to be written in it) before any work; returns it as a Path."""
    out = Path(folder)
    base = _check_folder(out, what)
    sources = _inputs(inputs)
    for name in dict.fromkeys(names):
        target = out / name
        for source in sources:
            if _same(target, source):
                raise RuntimeFailure(f"{target}: is an input of this run; writing the {what} into {out} "
                                     "would overwrite it", hint="choose another folder with -o")
        if target.is_dir():
            raise RuntimeFailure(f"{target}: is a folder; the run writes a file of that name",
                                 hint="choose another folder with -o")
        if target.exists() and not os.access(target, os.W_OK):
            raise RuntimeFailure(f"{target}: is not writable; cannot write the {what}")
        _check_name(out, base, name)
    return out


def plan_names(characters: Iterable[str], *, takes: bool = False) -> list[str]:
    """Every file name ``stagefight plan`` writes for a cast of these character names (``takes.json`` with --takes)."""
    from runtime.render.export import safe_name

    return ["timeline.json", "timeline.npz", "story.json", "timings.json", *(["takes.json"] if takes else []), LOCK_NAME,
            *(f"{safe_name(name)}.bvh" for name in characters)]


def render_names(characters: Iterable[str], source: str | None, *, glb: bool = True, takes: bool = False) -> list[str]:
    """Every file name ``stagefight render`` writes for this cast, planned from the story file ``source``."""
    from runtime.render.export import safe_name

    stem = safe_name(Path(source).stem) if source else "scene"
    names = [*plan_names(characters, takes=takes), f"{stem}.mp4", f".{stem}.XXXXXXXX.partial.mp4", "poster.png", "contact-sheet.png",
             "paths.png", "actions.png", "report.html"]
    if glb:
        names.append("scene.glb")
    return names


def _holder(lock: Path) -> str:
    """Who holds ``lock``, from what it wrote there: "process 123 (stagefight render x.story)"."""
    try:
        words = lock.read_text(encoding="utf-8", errors="replace").strip().split("\n", 1)
    except OSError:
        return "another process"
    if not words or not words[0].isdigit():
        return "another process"
    command = f" ({words[1].strip()})" if len(words) > 1 and words[1].strip() else ""
    return f"process {words[0]}{command}"


@contextmanager
def locked(folder: str | os.PathLike[str]) -> Iterator[Path]:
    """Hold ``folder`` for this run (made if missing); refuse with exit 2 when another run holds it.

    The lock is ``flock`` on ``folder/.stagefight.lock``: the kernel drops it when this process ends,
    so a lock file left by a killed run is taken over.  At the end the file is removed, and so is the
    folder if this run made it and left nothing in it (a run refused later, e.g. by a story error)."""
    out = Path(folder)
    made = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    lock = out / LOCK_NAME
    while True:
        fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise RuntimeFailure(f"{out}: {_holder(lock)} is writing into this folder now",
                                 hint="wait for it to finish, or choose another folder with -o") from None
        try:  # the holder before us may have removed the file after we opened it: lock the one on disk
            same = os.path.samestat(os.fstat(fd), os.stat(lock))
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n{' '.join(['stagefight', *sys.argv[1:]])[:500]}\n".encode("utf-8", "replace"))
        yield out
    finally:
        try:
            lock.unlink()  # while still holding it, so no one locks a file that is going away unseen
        except FileNotFoundError:
            pass
        os.close(fd)
        if made:
            try:
                out.rmdir()
            except OSError:  # not empty: the run wrote something
                pass
