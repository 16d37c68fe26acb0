"""The paper's pruning rules, in order of importance, with their fallback (NOTES.md, Pruning).

1. Body penetration: no core capsule (head, torso) of the mover may sink deeper
   than ``PENETRATION_DEPTH`` into another player's during the action (nor may
   its root enter a standing prop); if every action does, keep those that are
   penetration-free at their last frame.  A catch is judged only until it
   lands (ours: a grab ends in contact, and the runaway then stumbles).
   Props (``prop_blocks``): no capsule of the mover, any part, may be deeper
   than ``PROP_CONTACT_DEPTH`` inside a standing prop's box during the action;
   the same fallback (free at the last frame, then dropped).
2. Facing: at the action's last frame the nearest opponent must be within
   ``FACING_LIMIT_DEG`` of the heading (not asked of a runaway).
3. Out of range: no attack when the nearest opponent is farther than the
   library's attack range (1 m for fists) or, if it reaches farther, the attack's own reach (a
   catch made at a run), no defence farther than 3 m.
4. Illogical combinations: defend only while an opponent attacks; a runaway
   never attacks (it scores nothing by it, and a runaway grabbing its chaser
   is not a chase).

If no action satisfies a rule, that rule is dropped for the node, and the
next is tried on what is left: the kept actions satisfy the most important
rules that can be satisfied.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from . import constants as K
from .batch import Batch, capsules_at, frame_of, pose2d
from .contact import first_hits
from .game import NEVER, Game
from .geometry import place, segment_distance, wrap_angle
from .libview import ATTACK, DEFENCE



def rule_masks(game: Game, b: Batch, c: int, T: np.ndarray, parent: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Each rule's verdict for the mover ``c`` starting its action at ticks ``T`` on every row of ``b``."""
    players = game.players
    p = players[c]
    view = p.view
    n = b.n
    act = b.act[:, c]
    cat = view.category[act]
    te = T + b.dur[:, c]
    ok = np.ones(n, bool)
    out = {"range": ok, "logic": ok, "facing": ok}
    if p.opponents:
        x, y, _ = pose2d(b, players, c, T)
        xe, ye, he = pose2d(b, players, c, te)
        r_min = np.full(n, np.inf)
        attacking = np.zeros(n, bool)
        best_e = np.full(n, np.inf)
        ang = np.zeros(n)
        for o in p.opponents:
            ox, oy, _ = pose2d(b, players, o, T)
            r = np.sqrt((ox - x) ** 2 + (oy - y) ** 2)
            r_min = np.minimum(r_min, r)
            ov = players[o].view
            oact = b.act[:, o]
            attacking |= (ov.category[oact] == ATTACK) & (T < b.t0[:, o] + ov.active[oact, 1])
            oxe, oye, _ = pose2d(b, players, o, te)
            de = np.sqrt((oxe - xe) ** 2 + (oye - ye) ** 2)
            a = np.abs(wrap_angle(np.arctan2(oye - ye, oxe - xe) - he))
            nearer = de < best_e
            best_e = np.where(nearer, de, best_e)
            ang = np.where(nearer, a, ang)
        out["range"] = ~((cat == ATTACK) & (r_min > view.action_range[act])) & ~((cat == DEFENCE) & (r_min > view.defence_range))
        out["logic"] = ~((cat == DEFENCE) & ~attacking)
        if p.role == "flees":  # a runaway does not turn on its chaser
            out["logic"] = out["logic"] & (cat != ATTACK)
        else:
            out["facing"] = ang <= math.radians(K.FACING_LIMIT_DEG)
    full, last = penetration(game, b, c, T, te, parent)
    out["penetration"] = full
    out["penetration_last"] = last
    out["props"], out["props_last"] = prop_blocks(game, b, c, T, te)
    return out


def prune(game: Game, b: Batch, c: int, T: np.ndarray, parent: np.ndarray) -> np.ndarray:
    """Which rows (candidate actions) survive, chosen per parent node lexicographically."""
    m = rule_masks(game, b, c, T, parent)
    keep = np.ones(b.n, bool)
    keep = _apply(keep, m["penetration"], parent, fallback=m["penetration_last"])
    keep = _apply(keep, m["props"], parent, fallback=m["props_last"])
    for name in ("facing", "range", "logic"):
        keep = _apply(keep, m[name], parent)
    return keep


def _apply(keep: np.ndarray, rule: np.ndarray, parent: np.ndarray, fallback: np.ndarray | None = None) -> np.ndarray:
    if parent.size == 0:
        return keep
    size = int(parent.max()) + 1
    cand = keep & rule
    has = np.bincount(parent, weights=cand, minlength=size) > 0
    if fallback is not None:
        cand2 = keep & fallback
        has2 = np.bincount(parent, weights=cand2, minlength=size) > 0
        return np.where(has[parent], cand, np.where(has2[parent], cand2, keep))
    return np.where(has[parent], cand, keep)


def penetration(game: Game, b: Batch, c: int, T: np.ndarray, te: np.ndarray,
                parent: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(free during the whole action, free at its last frame) for the mover on every row.

    Samples every ``PENETRATION_STEP`` ticks after the start and the last frame.  Siblings share
    their parent's opponents, so the opponents' sample poses are computed once per parent.
    """
    n = b.n
    full = np.ones(n, bool)
    last = np.ones(n, bool)
    players = game.players
    others = [o for o in range(game.size) if o != c]
    if n == 0 or (not others and not game.standing_props):
        return full, last
    if parent is None:
        parent = np.arange(n)
    step = K.PENETRATION_STEP
    pv = players[c].view
    act = b.act[:, c]
    dur = b.dur[:, c]
    # grid samples strictly inside each action, flattened: row r has (dur_r - 1) // step of them
    counts = np.maximum((dur - 1) // step, 0)
    rows_g = np.repeat(np.arange(n), counts)
    k_g = np.arange(rows_g.size) - np.repeat(np.cumsum(counts) - counts, counts)
    starts = np.flatnonzero(np.r_[True, parent[1:] != parent[:-1]])
    group = np.cumsum(np.r_[True, parent[1:] != parent[:-1]]) - 1
    cs, sn = np.cos(b.th[:, c]), np.sin(b.th[:, c])
    px, py = b.px[:, c], b.py[:, c]
    g = pv.pen_root[act[rows_g], k_g]                            # (m, 2), precomputed per action
    cg, sg = cs[rows_g], sn[rows_g]
    mgx, mgy = place(g[:, 0], g[:, 1], px[rows_g], py[rows_g], cg, sg)
    re = pv.root[act, dur]
    mex, mey = place(re[:, 0], re[:, 1], px, py, cs, sn)
    ext_g = pv.pen_extent[act[rows_g], k_g]
    ext_e = pv.core_extent[act, dur]
    tick_g = T[rows_g] + (k_g + 1) * step
    bad_g = np.zeros(rows_g.size, bool)
    bad_e = np.zeros(n, bool)
    S = int(counts.max()) if n else 0
    ks = (np.arange(S) + 1) * step
    for o in others:
        # the opponent at the grid ticks, once per parent (siblings share their opponents)
        og = _xy_ext(b, players, o, T[starts][:, None] + ks[None, :], starts)
        gi = group[rows_g]
        ogx, ogy, oge = og[0][gi, k_g], og[1][gi, k_g], og[2][gi, k_g]
        oex, oey, oee = _xy_ext(b, players, o, te, np.arange(n))
        reach_g = ext_g + oge - K.PENETRATION_DEPTH
        reach_e = ext_e + oee - K.PENETRATION_DEPTH
        dxg, dyg = ogx - mgx, ogy - mgy
        dxe, dye = oex - mex, oey - mey
        near_g = np.flatnonzero((reach_g > 0) & (dxg * dxg + dyg * dyg < reach_g * reach_g))
        near_e = np.flatnonzero((reach_e > 0) & (dxe * dxe + dye * dye < reach_e * reach_e))
        if near_g.size:
            bad_g[near_g] |= _overlap(b, players, c, o, rows_g[near_g], tick_g[near_g])
        if near_e.size:
            bad_e[near_e] |= _overlap(b, players, c, o, near_e, te[near_e])
    for cx, cy, hl, hw, hd in game.standing_props:
        ca, sa = math.cos(hd), math.sin(hd)

        def in_box(x: np.ndarray, y: np.ndarray) -> np.ndarray:
            du = (x - cx) * ca + (y - cy) * sa
            dv = -(x - cx) * sa + (y - cy) * ca
            return (np.abs(du) < hl + 0.25) & (np.abs(dv) < hw + 0.25)

        bad_g |= in_box(mgx, mgy)
        bad_e |= in_box(mex, mey)
    bad_any = np.zeros(n, bool)
    np.logical_or.at(bad_any, rows_g, bad_g)
    # a catch that lands first: a grab ends in body contact, and after it the runaway stumbles (its
    # planned poses no longer hold), so only overlap before the hands close on it counts
    suspect = np.flatnonzero((bad_any | bad_e) & pv.is_catch[act] & (pv.strike_part[act] >= 0))
    if suspect.size:
        land = np.full(n, NEVER, np.int64)
        land[suspect] = _landing(game, b, c, suspect, T[suspect], te[suspect])
        bad_g &= tick_g < land[rows_g]
        bad_e &= te < land
        bad_any = np.zeros(n, bool)
        np.logical_or.at(bad_any, rows_g, bad_g)
    full = ~(bad_any | bad_e)
    last = ~bad_e
    return full, last


def prop_blocks(game: Game, b: Batch, c: int, T: np.ndarray, te: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(clear of every standing prop during the whole action, clear at its last frame) for the mover.

    Samples as ``penetration`` does (every ``PENETRATION_STEP`` ticks strictly inside the action, and
    its last frame); at each, every capsule of the mover (its two ends and its middle, each grown by
    the part's radius) against each prop's box standing on the floor: deeper than
    ``PROP_CONTACT_DEPTH`` blocks.  A sample whose root is farther from the box's footprint than the
    body reaches (``body_extent``) is clear without the exact test.
    """
    n = b.n
    full = np.ones(n, bool)
    last = np.ones(n, bool)
    if n == 0 or not game.standing_props:
        return full, last
    players = game.players
    pv = players[c].view
    step = K.PENETRATION_STEP
    dur = b.dur[:, c]
    counts = np.maximum((dur - 1) // step, 0)
    rows_g = np.repeat(np.arange(n), counts)
    k_g = np.arange(rows_g.size) - np.repeat(np.cumsum(counts) - counts, counts)
    rows = np.concatenate([rows_g, np.arange(n)])
    tk = np.concatenate([T[rows_g] + (k_g + 1) * step, te])
    f = frame_of(b, c, tk, rows)
    act = b.act[rows, c]
    r = pv.root[act, f]
    x, y = place(r[:, 0], r[:, 1], b.px[rows, c], b.py[rows, c], np.cos(b.th[rows, c]), np.sin(b.th[rows, c]))
    reach = pv.body_extent[act, f]
    bad = np.zeros(rows.size, bool)
    radii = np.concatenate([pv.radii, pv.radii, pv.radii])
    for cx, cy, hl, hw, hd, height in _boxes(game):
        ca, sa = math.cos(hd), math.sin(hd)
        du = (x - cx) * ca + (y - cy) * sa
        dv = -(x - cx) * sa + (y - cy) * ca
        ex, ey = np.maximum(np.abs(du) - hl, 0.0), np.maximum(np.abs(dv) - hw, 0.0)
        near = np.flatnonzero(ex * ex + ey * ey < reach * reach)
        if near.size == 0:
            continue
        caps = capsules_at(b, players, c, tk[near], rows=rows[near])
        pts = np.concatenate([caps[:, :, 0], caps[:, :, 1], 0.5 * (caps[:, :, 0] + caps[:, :, 1])], axis=1)
        pu = (pts[..., 0] - cx) * ca + (pts[..., 1] - cy) * sa
        pw = -(pts[..., 0] - cx) * sa + (pts[..., 1] - cy) * ca
        depth = np.minimum(np.minimum(hl + radii - np.abs(pu), hw + radii - np.abs(pw)), height + radii - pts[..., 2])
        bad[near] |= (depth > K.PROP_CONTACT_DEPTH).any(axis=1)
    bad_any = np.zeros(n, bool)
    np.logical_or.at(bad_any, rows, bad)
    return ~bad_any, ~bad[rows_g.size:]


def _boxes(game: Game) -> list[tuple[float, float, float, float, float, float]]:
    """The standing props as (centre x, y, half length, half width, heading, height); without
    ``Game.prop_heights`` a prop is as tall as any body reaches."""
    heights = game.prop_heights or (math.inf,) * len(game.standing_props)
    return [(*p, h) for p, h in zip(game.standing_props, heights)]


def _landing(game: Game, b: Batch, c: int, rows: np.ndarray, T: np.ndarray, te: np.ndarray) -> np.ndarray:
    """The tick the mover's attack on ``rows`` first lands on an opponent and forces a response
    (a catch, or a blow on the head or torso that is not blocked), if the others carried on as
    planned; NEVER when it does not."""
    players = game.players
    landed = np.ones((rows.size, game.size), bool)
    landed[:, c] = False  # only the mover's new attack strikes
    shim = SimpleNamespace(act=b.act[rows], t0=b.t0[rows], dur=b.dur[rows], px=b.px[rows], py=b.py[rows],
                           th=b.th[rows], landed=landed)
    h = first_hits(game, shim, np.arange(rows.size), T + 1, te)  # type: ignore[arg-type]
    ok = h.tick < NEVER
    w = np.zeros(rows.size)
    for j in np.unique(h.victim[ok]):
        m = ok & (h.victim == j)
        w[m] = players[j].view.part_weight[h.part[m]]
    forces = ok & (h.catch | (~h.blocked & (w > 0)))
    return np.where(forces, h.tick, NEVER)


def _xy_ext(b: Batch, players: list, o: int, t: np.ndarray, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # type: ignore[type-arg]
    """Floor x, y and core extent of player o at ticks t (rows broadcast against t)."""
    ov = players[o].view
    shape = np.shape(t)
    r2 = rows.reshape(rows.shape + (1,) * (len(shape) - 1))
    f = np.clip(t - b.t0[r2, o], 0, b.dur[r2, o])
    act = b.act[r2, o]
    r = ov.root[act, f]
    th = b.th[r2, o]
    cs, sn = np.cos(th), np.sin(th)
    x, y = place(r[..., 0], r[..., 1], b.px[r2, o], b.py[r2, o], cs, sn)
    return x, y, ov.core_extent[act, f]


def _overlap(b: Batch, players: list, c: int, o: int, rows: np.ndarray, t: np.ndarray) -> np.ndarray:  # type: ignore[type-arg]
    """Exact core-capsule interpenetration of players c and o at ticks t on rows."""
    pv, ov = players[c].view, players[o].view
    mine = capsules_at(b, players, c, t, pv.core, rows=rows)
    theirs = capsules_at(b, players, o, t, ov.core, rows=rows)
    d = segment_distance(mine[:, :, None, 0], mine[:, :, None, 1], theirs[:, None, :, 0], theirs[:, None, :, 1])
    depth = pv.radii[pv.core][None, :, None] + ov.radii[ov.core][None, None, :] - d
    return (depth > K.PENETRATION_DEPTH).any(axis=(1, 2))
