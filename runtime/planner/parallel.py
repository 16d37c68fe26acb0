"""Subtrees of one search evaluated in parallel worker processes.

The paper notes that "the tree expansion process can easily be broken down
into multiple parallel processes".  A ``SearchPool`` forks workers that
inherit the library views (nothing large is ever sent), and the root's
children are split between them; each worker backs up its subtrees and
returns their scores, and the root picks as before.  Splitting never
changes a result: every subtree is evaluated exactly as it would be alone.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from .batch import Batch
from .game import Game

_VIEWS: dict = {}
"""Library views by name, in the parent before forking and so in every worker."""


def _strip(game: Game) -> tuple[Game, list]:
    """The game with its players' views replaced by their names (for pickling), and the views."""
    views = [p.view for p in game.players]
    for p in game.players:
        p.view = p.view.lib.name  # type: ignore[assignment]
    return game, views


def _restore(game: Game, views: list | None = None) -> None:
    for k, p in enumerate(game.players):
        p.view = views[k] if views is not None else _VIEWS[p.view]  # type: ignore[index]


def _work(game: Game, batch: Batch, remaining: int, fine: int) -> tuple[np.ndarray, np.ndarray, tuple[int, int, int, int, int]]:
    from .search import SearchStats, evaluate

    _restore(game)
    stats = SearchStats()
    sc, so = evaluate(game, batch, remaining, stats, fine)
    return sc, so, (stats.nodes, stats.expanded, stats.before, stats.after, stats.fine)


class SearchPool:
    """Worker processes for parallel subtree evaluation (fork start method: views are inherited)."""

    def __init__(self, views: dict, workers: int) -> None:
        self.workers = workers
        _VIEWS.clear()
        _VIEWS.update(views)
        self.pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("fork"))

    @staticmethod
    def available() -> bool:
        return "fork" in mp.get_all_start_methods() and (os.cpu_count() or 1) > 1

    def evaluate(self, game: Game, batch: Batch, remaining: int, stats, fine: int) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
        """Like ``search.evaluate``, with the rows split between the workers."""
        parts = np.array_split(np.arange(batch.n), min(self.workers, batch.n))
        stripped, views = _strip(game)
        try:
            futures = [self.pool.submit(_work, stripped, batch.take(rows), remaining, fine) for rows in parts if rows.size]
            results = [f.result() for f in futures]
        finally:
            _restore(game, views)
        for _, _, (n, e, b, a, f) in results:
            stats.nodes += n
            stats.expanded += e
            stats.before += b
            stats.after += a
            stats.fine += f
        return np.concatenate([r[0] for r in results]), np.concatenate([r[1] for r in results])

    def close(self) -> None:
        self.pool.shutdown(wait=True)
        _VIEWS.clear()
