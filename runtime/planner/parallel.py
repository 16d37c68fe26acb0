"""Subtrees of one search evaluated in parallel worker processes.

The paper notes that "the tree expansion process can easily be broken down
into multiple parallel processes".  A ``SearchPool`` forks workers that
inherit the library views (``fanout.Workers``: nothing large is ever sent),
and the root's children are split between them; each worker backs up its
subtrees and returns their scores, and the root picks as before.  Splitting
never changes a result: every subtree is evaluated exactly as it would be
alone.
"""

from __future__ import annotations

import os

import numpy as np

from . import fanout
from .batch import Batch
from .game import Game
from .libview import LibView
from .search import SearchStats, evaluate

SHARES_PER_WORKER = 4
"""The root's children are cut into this many parts per worker (ours): the pool's queue hands the
next part to whichever worker is free, so subtrees of unequal size (an attack that lands forces a
response and grows its subtree) even out instead of leaving one worker idle at the end."""


def _work(views: dict[str, LibView], game: bytes, batch: Batch, remaining: int,
          fine: int) -> tuple[np.ndarray, np.ndarray, SearchStats]:
    """In a worker: ``search.evaluate`` of some of the root's children (the game packed without its views)."""
    stats = SearchStats()
    sc, so = evaluate(fanout.unpack(game, views), batch, remaining, stats, fine)
    return sc, so, stats


class SearchPool:
    """Worker processes for parallel subtree evaluation (a ``search.SubtreePool``); views are inherited."""

    def __init__(self, views: dict[str, LibView], workers: int) -> None:
        self.views = views
        self.workers = workers
        self.pool = fanout.Workers(workers, views)

    @staticmethod
    def available() -> bool:
        return fanout.available() and (os.cpu_count() or 1) > 1

    def evaluate(self, game: Game, b: Batch, remaining: int, stats: SearchStats,
                 fine: int) -> tuple[np.ndarray, np.ndarray]:
        """Like ``search.evaluate``, with the rows split between the workers (a few parts each, in order:
        every row is evaluated as alone, so the split changes no result)."""
        parts = np.array_split(np.arange(b.n), min(self.workers * SHARES_PER_WORKER, b.n))
        packed = fanout.pack(game, self.views)  # its players' views travel as their library names
        futures = [self.pool.submit(_work, packed, b.take(rows), remaining, fine) for rows in parts if rows.size]
        results = [f.result() for f in futures]
        for _, _, worker_stats in results:
            stats.add(worker_stats)
        return np.concatenate([r[0] for r in results]), np.concatenate([r[1] for r in results])

    def close(self) -> None:
        self.pool.close()
