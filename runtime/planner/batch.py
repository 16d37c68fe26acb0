"""A level of the game tree as arrays: one row per node, one column per player.

Rows are game states at the moment some player must choose.  Everything is
numpy so that all the children of a level are created, simulated, scored and
pruned in a few batched steps.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from . import constants as K
from .game import Game, Player
from .geometry import place, place3, wrap_angle
from .libview import frame_part_rows, frame_rows


@dataclass(eq=False)
class Batch:
    act: np.ndarray      # (N, C) int64 current action
    t0: np.ndarray       # (N, C) int64 tick the action started
    dur: np.ndarray      # (N, C) int64 ticks it lasts (0 for a placeholder)
    px: np.ndarray       # (N, C) float64 placement of the action frame
    py: np.ndarray
    th: np.ndarray
    open: np.ndarray     # (N, C) bool: the action is an edge of this tree (not begun before the root)
    forced: np.ndarray   # (N, C) bool
    cause: np.ndarray    # (N, C) int64 the player whose blow forced it, -1
    landed: np.ndarray   # (N, C) bool: the attack has already landed or been blocked
    dealt: np.ndarray    # (N, C) float64 damage dealt during the current edge (D+)
    taken: np.ndarray    # (N, C) damage received during the current edge (D-)
    caught: np.ndarray   # (N, C) catches made during the edge
    escaped: np.ndarray  # (N, C) times caught during the edge
    pre_comp: np.ndarray  # (N, C) F_comp terms fixed when the edge started (combination, repetition)
    pre_coop: np.ndarray  # (N, C) F_coop terms fixed when the edge started (requirements)
    ck: np.ndarray       # (N, C) int64 current check point
    arrived: np.ndarray  # (N, C) bool at the current check point, waiting
    req_done: np.ndarray  # (N, C) bool its required action has been performed
    hist: np.ndarray     # (N, C, H) int64 recent actions, most recent last, -1 empty
    s_comp: np.ndarray   # (N,) float64
    s_coop: np.ndarray   # (N,)

    @property
    def n(self) -> int:
        return self.act.shape[0]

    def take(self, rows: np.ndarray) -> "Batch":
        """The rows ``rows`` (indices) as a new batch (``np.take``: the same values as ``[rows]``,
        measured 4x faster on (N, C) tables)."""
        return Batch(**{name: np.take(getattr(self, name), rows, axis=0) for name in _FIELDS})

    def ends(self) -> np.ndarray:
        return self.t0 + self.dur


_FIELDS = tuple(f.name for f in fields(Batch))


def root_batch(game: Game) -> Batch:
    C = game.size
    H = K.RECENT_ACTIONS

    def col(fn, dtype):  # type: ignore[no-untyped-def]
        return np.array([[fn(s) for s in game.root]], dtype=dtype)

    hist = np.full((1, C, H), -1, np.int64)
    for c, s in enumerate(game.root):
        h = list(s.history)[-H:]
        if h:
            hist[0, c, H - len(h):] = h
    dur = np.array([[0 if s.zero_length else int(p.view.dur[s.action]) for s, p in zip(game.root, game.players)]], np.int64)
    return Batch(
        act=col(lambda s: s.action, np.int64), t0=col(lambda s: s.start, np.int64), dur=dur,
        px=col(lambda s: s.x, np.float64), py=col(lambda s: s.y, np.float64), th=col(lambda s: s.heading, np.float64),
        open=np.zeros((1, C), bool), forced=col(lambda s: s.forced, bool), cause=col(lambda s: s.cause, np.int64),
        landed=col(lambda s: s.landed, bool),
        dealt=np.zeros((1, C)), taken=np.zeros((1, C)), caught=np.zeros((1, C)), escaped=np.zeros((1, C)),
        pre_comp=np.zeros((1, C)), pre_coop=np.zeros((1, C)),
        ck=col(lambda s: s.checkpoint, np.int64), arrived=col(lambda s: s.arrived, bool),
        req_done=col(lambda s: s.req_done, bool), hist=hist,
        s_comp=np.zeros(1), s_coop=np.zeros(1),
    )


# ---- where players are -------------------------------------------------


def frame_of(b: Batch, c: int, t: np.ndarray, rows: np.ndarray | slice = slice(None)) -> np.ndarray:
    """Frame index of player c's current action at ticks t (clamped to the action)."""
    return np.minimum(np.maximum(t - b.t0[rows, c], 0), b.dur[rows, c])  # np.clip's result, without its overhead


def pose2d(b: Batch, players: list[Player], c: int, t: np.ndarray, rows: np.ndarray | slice = slice(None)):  # type: ignore[no-untyped-def]
    """Floor x, y and heading of player c at ticks t (held at the action's end after it)."""
    f = frame_of(b, c, t, rows)
    r = frame_rows(players[c].view.root, b.act[rows, c], f)
    th = b.th[rows, c]
    cs, sn = np.cos(th), np.sin(th)
    x, y = place(r[..., 0], r[..., 1], b.px[rows, c], b.py[rows, c], cs, sn)
    return x, y, wrap_angle(th + r[..., 2])


def capsules_at(b: Batch, players: list[Player], c: int, t: np.ndarray, parts: np.ndarray | None = None,
                rows: np.ndarray | slice = slice(None)) -> np.ndarray:
    """Floor-space capsules (n, P, 2, 3) of player c at ticks t (one tick per row)."""
    view = players[c].view
    f = frame_of(b, c, t, rows)
    if parts is None:
        caps = frame_rows(view.caps, b.act[rows, c], f)
    else:
        caps = frame_part_rows(view.caps, b.act[rows, c][:, None], f[:, None], parts[None, :])
    th = b.th[rows, c]
    cs = np.cos(th)[:, None, None]
    sn = np.sin(th)[:, None, None]
    px = b.px[rows, c][:, None, None]
    py = b.py[rows, c][:, None, None]
    return place3(caps, px, py, cs, sn)
