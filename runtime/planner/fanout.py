"""Fan-out to worker processes that inherit this one's memory (the fork start method).

Three kinds of work are split between processes: the planner's independent
components (``plan.plan_story``), the subtrees of one search
(``parallel.SearchPool``) and the experiments' runs
(``experiments.common.parallel_map``).  Each reads large inputs that would be
slow to pickle (motion libraries, their ``LibView``s).  ``Workers(count,
inherited)`` records ``inherited`` in a module table before its workers fork,
so every worker has it without pickling; a task submitted to it is called as
``task(inherited, *args)`` in a worker, and only the arguments and the result
are pickled.  ``fan_out`` maps a function over items that way.

An argument or a result may still refer to inherited objects (a ``Game``
holds its players' views): ``pack(obj, shared)`` pickles it with the objects of
``shared`` written as their keys (pickle's persistent ids) and
``unpack(data, shared)`` puts the receiving process's own objects back, so
nothing large travels and nothing is edited to make it picklable.

Where fork is missing (``available()`` is False) callers do the work in this
process; every use gives the same results either way.

The one seam for other executors: inside ``with remote(executor):`` (``runtime.distributed``'s Dask
cluster, for ``--scheduler``), ``fan_out`` hands its items to ``executor.map`` instead of forking,
``worker_count`` reports the executor's threads and ``available`` is True, so the callers (the
planner's components, takes, the experiments' runs) decide and merge exactly as they do with local
workers; ``Workers`` pools (one search's subtrees, always local) stay within this machine's cores.
The executor is held in a context variable: a thread the executor runs work in sees none.

No worker outlives its run.  A worker ignores SIGINT (the parent, which gets it too, ends it),
takes SIGTERM's default (it dies), and dies with its parent: on Linux by ``PR_SET_PDEATHSIG``,
elsewhere (and as a second guard) a thread polls ``os.getppid()``.  In the parent,
``terminate_all()`` (called by the command line's SIGTERM handler) ends every live pool's workers
at once, and a pool closed while an exception is on its way out (Ctrl-C, SIGTERM) terminates its
workers instead of waiting for their tasks.
"""

from __future__ import annotations

import io
import itertools
import multiprocessing as mp
import os
import pickle
import sys
import weakref
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, Protocol, TypeVar

from runtime.workers import die_with_parent

from . import kernels

T = TypeVar("T")
R = TypeVar("R")

_INHERITED: dict[int, Any] = {}
"""What each live ``Workers`` hands its workers, by token: set before they fork, so theirs too."""
_TOKENS = itertools.count()
_LIVE: weakref.WeakSet[Workers] = weakref.WeakSet()
"""Every pool not yet closed, for ``terminate_all``."""


class Executor(Protocol):
    """Where ``fan_out`` sends its items inside ``remote`` (``runtime.distributed.Cluster``)."""

    threads: int
    """How many items it works on at once."""

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any],
            on_done: Callable[[int, Any], None] | None) -> list[Any]:
        """``[fn(x) for x in items]``, results in order, ``on_done(k, result)`` as each finishes."""
        ...


_REMOTE: ContextVar[Executor | None] = ContextVar("stagefight_fanout_remote", default=None)


@contextmanager
def remote(executor: Executor) -> Iterator[Executor]:
    """``fan_out`` sends its items to ``executor`` until the block ends (module docstring)."""
    token = _REMOTE.set(executor)
    try:
        yield executor
    finally:
        _REMOTE.reset(token)


@contextmanager
def local() -> Iterator[None]:
    """Local workers again inside the block (a remote executor's own work fans out where it runs)."""
    token = _REMOTE.set(None)
    try:
        yield
    finally:
        _REMOTE.reset(token)


def available() -> bool:
    """Whether worker processes can inherit this one's memory (the fork start method exists here), or
    an executor is installed by ``remote``."""
    return _REMOTE.get() is not None or "fork" in mp.get_all_start_methods()


def worker_count(jobs: int | None) -> int:
    """``jobs`` processes, or one per core when ``jobs`` is None or not positive; inside ``remote``, the
    executor's threads (at least two, so that independent work goes there however small it is)."""
    executor = _REMOTE.get()
    if executor is not None:
        return max(executor.threads, 2)
    return jobs if jobs and jobs > 0 else (os.cpu_count() or 1)


class Workers:
    """``count`` forked worker processes that inherit ``inherited``; use as a context manager or ``close()``."""

    def __init__(self, count: int, inherited: Any) -> None:
        if _REMOTE.get() is not None:  # worker_count is the cluster's: forks here are bounded by our cores
            count = max(1, min(count, os.cpu_count() or 1))
        if count > 1:  # the workers inherit the compiled penetration kernel instead of each loading it
            kernels.warm()
        self._token = next(_TOKENS)
        _INHERITED[self._token] = inherited  # before the first submit: the workers fork then
        self._pool = ProcessPoolExecutor(max_workers=count, mp_context=mp.get_context("fork"),
                                         initializer=die_with_parent, initargs=(os.getpid(),))
        self._terminated = False
        _LIVE.add(self)

    def submit(self, task: Callable[..., R], *args: Any) -> Future[R]:
        """Run ``task(inherited, *args)`` in a worker; ``task`` must be a module-level function."""
        return self._pool.submit(_call, self._token, task, *args)

    def terminate(self) -> None:
        """End the workers now (their tasks are lost); ``close`` then returns at once."""
        self._terminated = True
        processes = list((getattr(self._pool, "_processes", None) or {}).values())
        for p in processes:
            try:
                p.terminate()
            except (OSError, ValueError):
                pass
        for p in processes:
            try:
                p.join(timeout=1.0)
            except (OSError, ValueError, AssertionError):
                pass

    def close(self) -> None:
        """Wait for the tasks and end the workers; while an exception propagates (Ctrl-C, SIGTERM) end them now."""
        if sys.exc_info()[0] is not None and not self._terminated:
            self.terminate()
        if self._terminated:
            self._pool.shutdown(wait=False, cancel_futures=True)
        else:
            self._pool.shutdown(wait=True)
        _LIVE.discard(self)
        _INHERITED.pop(self._token, None)

    def __enter__(self) -> Workers:
        return self

    def __exit__(self, kind: object, *exc: object) -> None:
        if kind is not None:
            self.terminate()
        self.close()


def terminate_all() -> None:
    """End the workers of every live pool (the command line calls this on SIGTERM, before it exits)."""
    for pool in list(_LIVE):
        pool.terminate()


def _call(token: int, task: Callable[..., R], *args: Any) -> R:
    return task(_INHERITED[token], *args)


def fan_out(fn: Callable[[T], R], items: Sequence[T], *, workers: int,
            on_done: Callable[[int, R], None] | None = None) -> list[R]:
    """``[fn(x) for x in items]`` in up to ``workers`` forked processes, results in order.

    ``fn`` and ``items`` reach the workers by fork, so ``fn`` may be a closure and either may hold
    motion libraries; only results are pickled.  ``on_done(k, result)`` is called in this process as
    each item finishes (in order of completion).  With one worker, one item or no fork, the items are
    done here, in order.  Inside ``remote``, the executor does them (``workers`` is its business)."""
    executor = _REMOTE.get()
    if executor is not None and items:
        return executor.map(fn, items, on_done)
    count = min(workers, len(items))
    results: list[Any] = [None] * len(items)
    if count <= 1 or not available():
        for k, item in enumerate(items):
            results[k] = fn(item)
            if on_done:
                on_done(k, results[k])
        return results
    with Workers(count, (fn, items)) as pool:
        futures = {pool.submit(_item, k): k for k in range(len(items))}
        for f in as_completed(futures):
            k = futures[f]
            results[k] = f.result()
            if on_done:
                on_done(k, results[k])
    return results


def _item(inherited: tuple[Callable[[Any], Any], Sequence[Any]], k: int) -> Any:
    fn, items = inherited
    return fn(items[k])


class _Pickler(pickle.Pickler):
    def __init__(self, file: io.BytesIO, keys: dict[int, str]) -> None:
        super().__init__(file, protocol=pickle.HIGHEST_PROTOCOL)
        self._keys = keys

    def persistent_id(self, obj: Any) -> str | None:
        return self._keys.get(id(obj))


class _Unpickler(pickle.Unpickler):
    def __init__(self, file: io.BytesIO, shared: Mapping[str, Any]) -> None:
        super().__init__(file)
        self._shared = shared

    def persistent_load(self, pid: Any) -> Any:
        return self._shared[pid]


def pack(obj: Any, shared: Mapping[str, Any]) -> bytes:
    """``obj`` pickled with every object of ``shared`` it refers to written as its key."""
    buf = io.BytesIO()
    _Pickler(buf, {id(v): k for k, v in shared.items()}).dump(obj)
    return buf.getvalue()


def unpack(data: bytes, shared: Mapping[str, Any]) -> Any:
    """The object ``pack`` pickled, referring to this process's objects of ``shared``."""
    return _Unpickler(io.BytesIO(data), shared).load()
