"""``--scheduler ADDRESS``: the planner's independent work sent to a Dask cluster (docs/scale.md).

``connected(address)`` connects to a ``dask.distributed`` scheduler (within ``CONNECT_SECONDS``,
before any work), checks that every worker runs the same stagefight (``identity``: the version
and a hash of the code), and, while the ``with`` block lasts, hands ``planner.fanout`` a ``Cluster``:
every ``fanout.fan_out`` then goes to the cluster instead of forked processes.  That one seam covers
the three kinds of independent work: a crowd's components (``planner.plan``), takes
(``planner.takes``) and experiment runs (``experiments.common.parallel_map``).

What goes over the wire: ``fan_out``'s function and items pickled once (cloudpickle: the planner's
closures travel as code), with every motion library written as a reference, its name and cache key,
and every ``LibView`` as its library's reference plus the few entries the story's TABLE records
changed (the view itself is ~80 MB; a reference is a few hundred bytes).  A worker loads the library
from its own cache (built there on first use: building is deterministic), refuses one whose cache
key differs from ours, rebuilds the view and checks its table's SHA-256.  Results come back pickled
the same way.  So a plan on the cluster gives the same bytes as one here.

Dask is imported only here, and this module only when ``--scheduler`` is given; a missing
``dask`` extra is a one-line error naming it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from runtime import __version__
from runtime.errors import RuntimeFailure
from runtime.motion.library import MotionLibrary
from runtime.planner import fanout
from runtime.planner.libview import LibView, build_view

CONNECT_SECONDS = 10.0
"""How long to try to reach the scheduler before giving up (ours: a scheduler answers in milliseconds
on a network; ten seconds covers a loaded one, and the error still comes before any work)."""
CODE_SUFFIXES = (".py", ".lark", ".json", ".j2", ".html", ".txt")
"""The files of the packages that make a plan what it is (code, grammar, package data): ``identity``
hashes them, so a worker with other code is refused rather than trusted to give the same bytes."""
PACKAGES = ("dsl", "compiler", "runtime")
EXTRA_HINT = "install the dask extra: pip install 'stagefight[dask]'"


class WorkerMismatch(Exception):
    """Raised in a worker whose stagefight or motion library differs from the client's (picklable: one
    message argument)."""


# ---- who we are ----------------------------------------------------------------------------------

_FINGERPRINT: list[str] = []


def fingerprint() -> str:
    """SHA-256 of stagefight's code (every ``CODE_SUFFIXES`` file of ``PACKAGES``, by relative path)."""
    if not _FINGERPRINT:
        root = Path(__file__).resolve().parents[1]
        h = hashlib.sha256()
        for package in PACKAGES:
            for path in sorted((root / package).rglob("*")):
                if path.suffix in CODE_SUFFIXES and "__pycache__" not in path.parts and path.is_file():
                    h.update(path.relative_to(root).as_posix().encode() + b"\0")
                    h.update(path.read_bytes() + b"\0")
        _FINGERPRINT.append(h.hexdigest())
    return _FINGERPRINT[0]


def identity() -> tuple[str, str]:
    """(version, code hash) of the stagefight in this process: run on every worker when connecting."""
    return __version__, fingerprint()


# ---- connecting ----------------------------------------------------------------------------------

@contextmanager
def connected(address: str, *, timeout: float | None = None) -> Iterator[Cluster]:
    """Connect to the scheduler at ``address``, check its workers, and send ``fan_out`` there until the
    block ends.  Every problem is a ``RuntimeFailure`` (exit 2) raised before any work."""
    try:
        import distributed
    except ImportError:
        raise RuntimeFailure("--scheduler needs dask.distributed, which is not installed", hint=EXTRA_HINT) from None
    seconds = CONNECT_SECONDS if timeout is None else timeout
    try:
        client = distributed.Client(address, timeout=f"{seconds}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as e:
        raise RuntimeFailure(f"cannot reach the Dask scheduler at {address} within {seconds:g} s ({_first_line(e)})",
                             hint="start one with `dask scheduler` and workers with `dask worker ADDRESS` "
                                  "(docs/scale.md)") from None
    try:
        cluster = Cluster(client, address, _check_workers(client, address))
        with fanout.remote(cluster):
            yield cluster
    finally:
        client.close()


def _check_workers(client: Any, address: str) -> int:
    """The cluster's worker threads, once every worker is known to run our stagefight."""
    threads = client.nthreads()
    if not threads:
        raise RuntimeFailure(f"the Dask scheduler at {address} has no workers",
                             hint=f"start one on each machine: dask worker {address}")
    mine = identity()
    try:
        theirs = client.run(identity)
    except Exception as e:  # a worker without stagefight cannot even unpickle the question
        raise RuntimeFailure(f"a Dask worker of {address} cannot run stagefight ({_first_line(e)})",
                             hint=f"install stagefight {__version__} (this same code) on every worker") from None
    for worker, (version, code) in sorted(theirs.items()):
        if (version, code) != mine:
            what = f"stagefight {version}" if version != mine[0] else "the same version with other code"
            raise RuntimeFailure(f"the Dask worker {worker} runs {what} (here: stagefight {mine[0]}, code "
                                 f"{mine[1][:12]}, there {code[:12]})",
                                 hint="install the same stagefight on every worker: a plan must give the same bytes")
    return sum(threads.values())


def _first_line(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return text[0] if text else type(e).__name__


# ---- the cluster as fan_out's executor -------------------------------------------------------------

@dataclasses.dataclass
class Cluster:
    """A connected client: ``fanout.fan_out``'s executor while ``connected`` lasts."""

    client: Any
    address: str
    threads: int
    """Worker threads of the cluster when we connected (``fanout.worker_count`` reports it)."""

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any],
            on_done: Callable[[int, Any], None] | None) -> list[Any]:
        """``[fn(x) for x in items]`` on the cluster, results in order; ``on_done`` as each finishes."""
        import distributed

        refs = _Refs()
        blob = refs.pack((fn, list(items)))
        code = fingerprint()
        futures: dict[Any, int] = {}
        try:
            shipped = self.client.scatter(blob, broadcast=True, hash=False)  # on every worker: tasks go where their data is
            for k in range(len(items)):
                futures[self.client.submit(run_item, shipped, k, code, pure=False)] = k
            results: list[Any] = [None] * len(items)
            for f in distributed.as_completed(futures, loop=self.client.loop):
                k = futures[f]
                results[k] = refs.unpack(f.result())
                if on_done:
                    on_done(k, results[k])
            return results
        except WorkerMismatch as e:
            raise RuntimeFailure(str(e), hint="install the same stagefight and motion libraries on every worker") from None
        except distributed.KilledWorker as e:
            raise RuntimeFailure(f"a Dask worker of {self.address} died while working ({_first_line(e)}); "
                                 "nothing was written", hint="see the worker's log (out of memory?)") from None
        except (OSError, TimeoutError, distributed.comm.CommClosedError) as e:
            raise RuntimeFailure(f"lost the Dask scheduler at {self.address} ({_first_line(e)}); nothing was written") from None
        finally:
            self.client.cancel([f for f in futures if not f.done()])


def run_item(blob: bytes, k: int, code: str) -> bytes:
    """In a worker: item ``k`` of a packed ``(fn, items)``, its result packed back."""
    if fingerprint() != code:
        raise WorkerMismatch(f"a Dask worker runs other stagefight code (code {fingerprint()[:12]}, the client's "
                             f"{code[:12]})")
    fn, items = _unpacked(blob)
    with fanout.local():  # nested fan-outs of this item stay in this worker (as with forked workers)
        result = fn(items[k])
    return _Refs().pack(result)


_BLOBS: dict[str, Any] = {}
_LOCK = threading.RLock()  # unpacking work loads libraries and views under it
_LIBRARIES: dict[tuple[str, str], MotionLibrary] = {}
_VIEWS: dict[tuple[Any, ...], LibView] = {}
BLOBS_KEPT = 4
"""Unpacked work kept per worker process (ours: one plan's fan-out, with room for an experiment's
runs in flight beside it; each holds a story and references, the libraries are shared)."""


def _unpacked(blob: bytes) -> Any:
    key = hashlib.sha256(blob).hexdigest()
    with _LOCK:
        if key not in _BLOBS:
            while len(_BLOBS) >= BLOBS_KEPT:
                _BLOBS.pop(next(iter(_BLOBS)))
            _BLOBS[key] = _Refs().unpack(blob)
        return _BLOBS[key]


# ---- references instead of libraries ------------------------------------------------------------

class _Refs:
    """Pickles with libraries and views as references (pickle's persistent ids), and resolves them:
    to the objects it sent, else (in a worker) by loading from this machine's cache."""

    def __init__(self) -> None:
        self.sent: dict[tuple[Any, ...], Any] = {}
        self._ids: dict[int, tuple[Any, ...]] = {}

    def pack(self, obj: Any) -> bytes:
        import cloudpickle

        refs = self

        class Pickler(cloudpickle.Pickler):
            def persistent_id(self, o: Any) -> Any:
                if isinstance(o, (MotionLibrary, LibView)):
                    return refs.ref(o)
                return None

        buf = io.BytesIO()
        Pickler(buf, protocol=5).dump(obj)
        return buf.getvalue()

    def unpack(self, data: bytes) -> Any:
        import pickle

        refs = self

        class Unpickler(pickle.Unpickler):
            def persistent_load(self, pid: Any) -> Any:
                return refs.resolve(pid)

        return Unpickler(io.BytesIO(data)).load()

    def ref(self, obj: MotionLibrary | LibView) -> tuple[Any, ...]:
        if id(obj) not in self._ids:
            ref = library_ref(obj) if isinstance(obj, MotionLibrary) else view_ref(obj)
            self._ids[id(obj)] = ref
            self.sent[ref] = obj
        return self._ids[id(obj)]

    def resolve(self, ref: tuple[Any, ...]) -> Any:
        if ref in self.sent:
            return self.sent[ref]
        return load_view(ref) if ref[0] == "view" else load_library_ref(ref)


_KEYS: dict[int, tuple[MotionLibrary, str]] = {}


def library_ref(lib: MotionLibrary) -> tuple[str, str, str]:
    """("library", name, cache key): what a worker needs to load the same library from its cache."""
    from runtime.motion.libraries import inputs_for

    known = _KEYS.get(id(lib))
    if known is None or known[0] is not lib:
        known = (lib, inputs_for(lib.name).key())
        _KEYS[id(lib)] = known
    return "library", lib.name, known[1]


def load_library_ref(ref: tuple[Any, ...]) -> MotionLibrary:
    """In a worker: the library of a reference, from this machine's cache (built here if missing)."""
    from runtime.motion.libraries import inputs_for, load_library

    _, name, key = ref
    with _LOCK:
        if (name, key) not in _LIBRARIES:
            mine = inputs_for(name).key()
            if mine != key:
                raise WorkerMismatch(f"a Dask worker's motion library {name!r} is not the client's (cache key "
                                     f"{mine[:12]}, the client's {key[:12]}): import the same files there")
            _LIBRARIES[(name, key)] = load_library(name)
        return _LIBRARIES[(name, key)]


def base_table(lib: MotionLibrary) -> np.ndarray:
    """A view's suitability table before the story's TABLE records (``libview.build_view``'s first step)."""
    table = np.zeros((len(lib.actions), len(lib.actions)))
    for (d, a), s in lib.table.items():
        table[d, a] = s
    return table


def view_ref(view: LibView) -> tuple[Any, ...]:
    """("view", library reference, changed rows, columns, values, table SHA-256): a view is its library's
    plus the story's TABLE records, which change only its table."""
    rows, cols = np.nonzero(view.table != base_table(view.lib))
    values = view.table[rows, cols]
    return ("view", library_ref(view.lib), rows.astype(np.int64).tobytes(), cols.astype(np.int64).tobytes(),
            values.astype(np.float64).tobytes(), hashlib.sha256(view.table.tobytes()).hexdigest())


def load_view(ref: tuple[Any, ...]) -> LibView:
    """In a worker: the view of a reference, rebuilt from the library and checked against the table's hash."""
    _, lib_ref, rows, cols, values, sha = ref
    lib = load_library_ref(lib_ref)
    with _LOCK:
        if ref not in _VIEWS:
            base = _VIEWS.get(("base",) + tuple(lib_ref))
            if base is None:
                base = _VIEWS[("base",) + tuple(lib_ref)] = build_view(lib)
            table = base.table.copy()
            table[np.frombuffer(rows, np.int64), np.frombuffer(cols, np.int64)] = np.frombuffer(values, np.float64)
            if hashlib.sha256(table.tobytes()).hexdigest() != sha:
                raise WorkerMismatch(f"a Dask worker rebuilt library {lib.name!r}'s view with another table")
            _VIEWS[ref] = dataclasses.replace(base, table=table)
        return _VIEWS[ref]


__all__ = ["CONNECT_SECONDS", "Cluster", "WorkerMismatch", "connected", "fingerprint", "identity", "run_item"]
