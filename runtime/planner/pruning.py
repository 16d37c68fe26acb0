"""The paper's pruning rules, in order of importance, with their fallback (NOTES.md, Pruning).

1. Body penetration: no core capsule (head, torso) of the mover may sink deeper
   than ``PENETRATION_DEPTH`` into another player's during the action (nor may
   its root enter a standing prop); if every action does, keep those that are
   penetration-free at their last frame.
2. Facing: at the action's last frame the nearest opponent must be within
   ``FACING_LIMIT_DEG`` of the heading (not asked of a runaway).
3. Out of range: no attack when the nearest opponent is farther than the
   library's attack range (1 m for fists), no defence farther than 3 m.
4. Illogical combinations: defend only while an opponent attacks.

If no action satisfies a rule, that rule is dropped for the node, and the
next is tried on what is left: the kept actions satisfy the most important
rules that can be satisfied.
"""

from __future__ import annotations

import math

import numpy as np

from . import constants as K
from .batch import Batch, capsules_at, pose2d
from .game import Game
from .geometry import segment_distance, wrap_angle
from .libview import ATTACK, DEFENCE

CHUNK = 4096


def rule_masks(game: Game, b: Batch, c: int, T: np.ndarray) -> dict[str, np.ndarray]:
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
        out["range"] = ~((cat == ATTACK) & (r_min > view.attack_range)) & ~((cat == DEFENCE) & (r_min > view.defence_range))
        out["logic"] = ~((cat == DEFENCE) & ~attacking)
        if p.role != "flees":
            out["facing"] = ang <= math.radians(K.FACING_LIMIT_DEG)
    full, last = penetration(game, b, c, T, te)
    out["penetration"] = full
    out["penetration_last"] = last
    return out


def prune(game: Game, b: Batch, c: int, T: np.ndarray, parent: np.ndarray) -> np.ndarray:
    """Which rows (candidate actions) survive, chosen per parent node lexicographically."""
    m = rule_masks(game, b, c, T)
    keep = np.ones(b.n, bool)
    keep = _apply(keep, m["penetration"], parent, fallback=m["penetration_last"])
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


def penetration(game: Game, b: Batch, c: int, T: np.ndarray, te: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(free during the whole action, free at its last frame) for the mover on every row."""
    n = b.n
    full = np.ones(n, bool)
    last = np.ones(n, bool)
    players = game.players
    others = [o for o in range(game.size) if o != c]
    if not others and not game.standing_props:
        return full, last
    step = K.PENETRATION_STEP
    S = int((b.dur[:, c].max() + step - 1) // step) if n else 0
    S = max(S, 1)
    ks = np.arange(1, S + 1)
    pv = players[c].view
    for lo in range(0, n, CHUNK):
        rows = np.arange(lo, min(n, lo + CHUNK))
        ticks = np.minimum(T[rows, None] + ks[None] * step, te[rows, None])  # (m, S); the last sample is te
        m, s = ticks.shape
        rr = np.repeat(rows, s)
        tf = ticks.reshape(-1)
        bad = np.zeros(m * s, bool)
        x, y, _ = pose2d(b, players, c, tf, rr)
        ext_c = pv.core_extent[b.act[rr, c], np.clip(tf - b.t0[rr, c], 0, b.dur[rr, c])]
        for o in others:
            ov = players[o].view
            ox, oy, _ = pose2d(b, players, o, tf, rr)
            ext_o = ov.core_extent[b.act[rr, o], np.clip(tf - b.t0[rr, o], 0, b.dur[rr, o])]
            # broad phase: roots farther apart than both bodies' reach cannot overlap (exact, not a guess)
            near = np.flatnonzero(np.hypot(ox - x, oy - y) < ext_c + ext_o - K.PENETRATION_DEPTH)
            if near.size == 0:
                continue
            mine = capsules_at(b, players, c, tf[near], pv.core, rows=rr[near])
            theirs = capsules_at(b, players, o, tf[near], ov.core, rows=rr[near])
            d = segment_distance(mine[:, :, None, 0], mine[:, :, None, 1], theirs[:, None, :, 0], theirs[:, None, :, 1])
            depth = pv.radii[pv.core][None, :, None] + ov.radii[ov.core][None, None, :] - d
            bad[near] |= (depth > K.PENETRATION_DEPTH).any(axis=(1, 2))
        bad = bad.reshape(m, s)
        for cx, cy, hl, hw, hd in game.standing_props:
            ca, sa = math.cos(hd), math.sin(hd)
            du = (x - cx) * ca + (y - cy) * sa
            dv = -(x - cx) * sa + (y - cy) * ca
            margin = 0.25
            bad |= ((np.abs(du) < hl + margin) & (np.abs(dv) < hw + margin)).reshape(m, s)
        full[rows] = ~bad.any(axis=1)
        last[rows] = ~bad[:, -1]
    return full, last
