"""The game tree: expand level by level, score the leaves, back up by the paper's rule.

A node is the moment some player must choose (whoever's action ends first;
ties go to the lower player index, the planner first).  Its children are
that player's actions from its graph node, pruned by the paper's rules in
order of importance with their fallback.  Between a node and the next, every
blow is simulated: a hit cuts the victim's edge and forces a response edge
(not a choice, not a level of depth).  After ``depth`` decisions the leaf
closes every open edge at its end, still simulating blows, with players
whose actions ended held still.

Back-up (Eq. 2, 3): a max node (the planner's side moves) takes the child
maximising S_comp + S_coop, a min node the child minimising S_comp - S_coop,
and copies both scores; ties go to the first child in action order.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Protocol

import numpy as np

from . import constants as K
from .batch import Batch, pose2d, root_batch
from .contact import Hits, first_hits, nearest_clips, relative_poses, response_tag
from .evaluate import close_edge, start_edge
from .game import NEVER, Game
from .guidance import leaf_guidance
from .pruning import prune


@dataclass(frozen=True)
class SearchLimits:
    """How each decision's tree is searched, from the command line down to ``search``
    (python-chess's ``chess.engine.Limit``)."""

    depth: int | None = None
    """Decisions a tree looks ahead (>= 1); None: each character's intelligence in its current phase
    (``search`` itself needs a number: the scene fills it in per decision)."""
    exact: bool = False
    """Every variant at every ply instead of one clip per kind beyond ``constants.FINE_PLIES``."""
    folded: bool = False
    """Back up the baseline objective of [1] (cooperative terms folded into min-max,
    ``Game.folded``) instead of the paper's two scores: for comparisons."""


@dataclass
class SearchStats:
    nodes: int = 0
    """Nodes created (children of every expanded node, the root included)."""
    expanded: int = 0
    """Nodes whose children were generated."""
    before: int = 0
    """Actions available summed over nodes expanded with every variant, before pruning."""
    after: int = 0
    """... after pruning."""
    fine: int = 0
    """Nodes expanded with every variant (the ones ``before``/``after`` count)."""

    def add(self, other: SearchStats) -> None:
        """Count ``other``'s nodes too (a worker's subtrees, or another decision)."""
        for f in fields(SearchStats):
            setattr(self, f.name, getattr(self, f.name) + getattr(other, f.name))


@dataclass
class SearchResult:
    action: int
    s_comp: float
    s_coop: float
    stats: SearchStats
    root_children: list[tuple[int, float, float]] = field(default_factory=list)
    """(action, S_comp, S_coop) of every root child after pruning, in order."""


ROW_CHUNK = 1024
"""Nodes expanded together: enough to keep numpy busy, few enough to bound memory at any depth."""


PARALLEL_DEPTH = 3
"""Subtrees go to a worker pool only from this depth on: shallower searches are too quick to share."""


class SubtreePool(Protocol):
    """Evaluates the root's subtrees elsewhere (``parallel.SearchPool``), exactly as ``evaluate`` would."""

    def evaluate(self, game: Game, b: Batch, remaining: int, stats: SearchStats,
                 fine: int) -> tuple[np.ndarray, np.ndarray]: ...


def search(game: Game, limits: SearchLimits, pool: SubtreePool | None = None) -> SearchResult:
    """Choose the root mover's action by a tree ``limits.depth`` decisions deep (depth >= 1).

    With a pool the root's subtrees are evaluated by its workers; the result is the same either way."""
    depth = limits.depth
    if depth is None or depth < 1:
        raise ValueError(f"a search needs a depth of at least 1, not {depth}")
    stats = SearchStats(nodes=1)
    root = root_batch(game)
    fine = depth if limits.exact else K.FINE_PLIES
    child, parent, action, mover = expand(game, root, stats, coarse=fine < 1)
    if child.n == 0:
        raise RuntimeError("the root has no actions to choose from")
    if pool is not None and depth >= PARALLEL_DEPTH and child.n > 1:
        sc, so = pool.evaluate(game, child, depth - 1, stats, fine - 1)
    else:
        sc, so = evaluate(game, child, depth - 1, stats, fine - 1)
    idx, _ = backup(game, mover, parent, sc, so)
    best = int(idx[0])
    root_children = [(int(a), float(c), float(o)) for a, c, o in zip(action, sc, so)]
    return SearchResult(int(action[best]), float(sc[best]), float(so[best]), stats, root_children)


def evaluate(game: Game, b: Batch, remaining: int, stats: SearchStats, fine: int = 1 << 30) -> tuple[np.ndarray, np.ndarray]:
    """Backed-up (S_comp, S_coop) of every row of ``b`` with ``remaining`` decisions still to expand;
    the next ``fine`` of them consider every variant, the rest one clip per kind of action."""
    if remaining == 0 or b.n == 0:
        return closure(game, b)
    if b.n > ROW_CHUNK:
        parts = [evaluate(game, b.take(np.arange(lo, min(b.n, lo + ROW_CHUNK))), remaining, stats, fine)
                 for lo in range(0, b.n, ROW_CHUNK)]
        return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
    child, parent, _, mover = expand(game, b, stats, coarse=fine < 1)
    sc = np.empty(b.n)
    so = np.empty(b.n)
    has = np.zeros(b.n, bool)
    has[parent] = True
    leaf = np.flatnonzero(~has)
    if leaf.size:  # a node without actions is scored where it stands
        sc[leaf], so[leaf] = closure(game, b.take(leaf))
    if child.n:
        csc, cso = evaluate(game, child, remaining - 1, stats, fine - 1)
        idx, par = backup(game, mover, parent, csc, cso)
        sc[par] = csc[idx]
        so[par] = cso[idx]
    return sc, so


def backup(game: Game, mover: np.ndarray, parent: np.ndarray, sc: np.ndarray, so: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Best child index for every parent that has children (children are grouped by parent)."""
    sides = np.array([p.side for p in game.players])
    psides = sides[mover[parent]]
    key = np.where(psides > 0, sc + so, so - sc)
    starts = np.flatnonzero(np.r_[True, parent[1:] != parent[:-1]])
    gmax = np.maximum.reduceat(key, starts)
    group = np.cumsum(np.r_[True, parent[1:] != parent[:-1]]) - 1
    big = parent.size
    cand = np.where(key == gmax[group], np.arange(parent.size), big)
    idx = np.minimum.reduceat(cand, starts)
    return idx, parent[starts]


def expand(game: Game, b: Batch, stats: SearchStats, *, coarse: bool = False) -> tuple[Batch, np.ndarray, np.ndarray, np.ndarray]:
    """Children of every row of ``b``: (children, parent row, action, mover of each row of b).
    ``coarse``: one clip per kind of action instead of every variant."""
    players = game.players
    n = b.n
    ends = b.t0 + b.dur
    mover = np.argmin(ends, axis=1)
    T = ends[np.arange(n), mover]
    parts: list[tuple[np.ndarray, np.ndarray, Batch]] = []
    for c in range(game.size):
        rows = np.flatnonzero(mover == c)
        if rows.size == 0:
            continue
        close_edge(game, b, rows, c, T[rows])
        view = players[c].view
        act = b.act[rows, c]
        node = np.where(b.dur[rows, c] == 0, view.start_node[act], view.end_node[act])
        ptr, idx = (view.kind_ptr, view.kind_idx) if coarse else (view.node_ptr, view.node_idx)
        lo = ptr[node]
        cnt = ptr[node + 1] - lo
        parent = np.repeat(rows, cnt)
        first = np.repeat(lo - np.cumsum(np.r_[0, cnt[:-1]]), cnt)
        acts = idx[first + np.arange(parent.size)]
        # prune on the poses alone, then build full children only for the actions kept
        keep = prune(game, candidates(game, b, parent, c, acts, T[parent]), c, T[parent], parent)
        stats.expanded += rows.size
        if not coarse:
            stats.fine += rows.size
            stats.before += int(parent.size)
            stats.after += int(keep.sum())
        parts.append((parent[keep], acts[keep]))
    if not parts:
        return b.take(np.zeros(0, np.int64)), np.zeros(0, np.int64), np.zeros(0, np.int64), mover
    parent = np.concatenate([p[0] for p in parts])
    acts = np.concatenate([p[1] for p in parts])
    if len(parts) > 1:
        order = np.argsort(parent, kind="stable")
        parent, acts = parent[order], acts[order]
    child = b.take(parent)
    movers = mover[parent]
    for c in range(game.size):
        rows = np.flatnonzero(movers == c)
        if rows.size:
            start_edge(game, child, rows, c, acts[rows], T[parent[rows]])
    stats.nodes += child.n
    advance(game, child, T[parent] + 1)
    return child, parent, acts, mover


@dataclass
class Candidates:
    """What pruning reads of candidate children: every player's action and placement."""

    act: np.ndarray
    t0: np.ndarray
    dur: np.ndarray
    px: np.ndarray
    py: np.ndarray
    th: np.ndarray

    @property
    def n(self) -> int:
        return self.act.shape[0]


def candidates(game: Game, b: Batch, parent: np.ndarray, c: int, acts: np.ndarray, T: np.ndarray) -> Candidates:
    """The poses of ``b``'s rows ``parent`` with player c beginning ``acts`` at ticks T (as ``start_edge`` places them)."""
    x, y, h = pose2d(b, game.players, c, T, parent)
    k = Candidates(b.act[parent], b.t0[parent], b.dur[parent], b.px[parent], b.py[parent], b.th[parent])
    k.act[:, c] = acts
    k.t0[:, c] = T
    k.dur[:, c] = game.players[c].view.dur[acts]
    k.px[:, c], k.py[:, c], k.th[:, c] = x, y, h
    return k


def advance(game: Game, b: Batch, lo: np.ndarray) -> None:
    """Simulate blows from tick ``lo`` until the next decision of each row (in place)."""
    lo = lo.copy()
    active = np.arange(b.n)
    while active.size:
        hi = (b.t0[active] + b.dur[active]).min(axis=1)
        hits = first_hits(game, b, active, lo[active], hi)
        got = hits.tick <= hi
        if not got.any():
            return
        sub = _subset(hits, got)
        apply_hits(game, b, sub, respond=True)
        lo[sub.rows] = sub.tick
        active = sub.rows


def closure(game: Game, b: Batch) -> tuple[np.ndarray, np.ndarray]:
    """Leaf scores: run every open edge to its end (blows included, no new choices) and score it."""
    b = b.take(np.arange(b.n))
    n = b.n
    lo = (b.t0 + b.dur).min(axis=1) + 1
    while True:
        e = np.where(b.open, b.t0 + b.dur, NEVER)
        hi = e.min(axis=1)
        active = np.flatnonzero(hi < NEVER)
        if active.size == 0:
            break
        hits = first_hits(game, b, active, lo[active], hi[active])
        got = hits.tick <= hi[active]
        if got.any():
            sub = _subset(hits, got)
            apply_hits(game, b, sub, respond=False)
            lo[sub.rows] = sub.tick
        rest = active[~got]
        if rest.size:
            for c in range(game.size):
                m = rest[b.open[rest, c] & (e[rest, c] == hi[rest])]
                if m.size:
                    close_edge(game, b, m, c, hi[m])
            lo[rest] = hi[rest] + 1
    del n
    guide = leaf_guidance(game, b)
    if game.folded:  # the baseline of [1]: cooperative terms ride in S_comp with the owner's side
        b.s_comp = b.s_comp + guide
    else:
        b.s_coop = b.s_coop + guide
    return b.s_comp, b.s_coop


def _subset(h: Hits, m: np.ndarray) -> Hits:
    return Hits(h.rows[m], h.tick[m], h.attacker[m], h.victim[m], h.part[m], h.speed[m], h.blocked[m], h.catch[m])


def apply_hits(game: Game, b: Batch, h: Hits, *, respond: bool) -> None:
    """Book the blows' damage; cut the victims and (in the tree) force their responses."""
    players = game.players
    dmg = h.damage(game)
    b.landed[h.rows, h.attacker] = True
    b.dealt[h.rows, h.attacker] += dmg
    b.caught[h.rows, h.attacker] += h.catch
    b.taken[h.rows, h.victim] += dmg
    b.escaped[h.rows, h.victim] += h.catch
    for j in np.unique(h.victim):
        view = players[j].view
        names = view.lib.part_names
        m = np.flatnonzero(h.victim == j)
        reeling = view.reeling[b.act[h.rows[m], j]]
        tags = [None if h.blocked[k] or h.part[k] < 0
                else response_tag(view, names[h.part[k]], h.speed[k], bool(h.catch[k]), int(r))
                for k, r in zip(m, reeling)]
        cut = np.array([t is not None for t in tags], bool)
        if not cut.any():
            continue
        mk = m[cut]
        rows = h.rows[mk]
        ticks = h.tick[mk]
        close_edge(game, b, rows, j, ticks)
        b.landed[rows, j] = True  # a cut attack cannot land any more
        if not respond:
            b.dur[rows, j] = np.minimum(ticks - b.t0[rows, j], b.dur[rows, j])
            continue
        clips = np.empty(rows.size, np.int64)
        chosen = [tags[i] for i in np.flatnonzero(cut)]
        frames = np.clip(ticks - b.t0[rows, j], 0, b.dur[rows, j])
        for tag in sorted(set(chosen)):  # type: ignore[type-var]
            m_t = np.array([t == tag for t in chosen])
            clips[m_t] = nearest_clips(view, tag, relative_poses(view, b.act[rows[m_t], j], frames[m_t]))
        for i in np.unique(h.attacker[mk]):
            s = h.attacker[mk] == i
            start_edge(game, b, rows[s], j, clips[s], ticks[s], forced=True, cause=int(i))
