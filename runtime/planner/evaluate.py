"""Scoring edges: F_comp and F_coop of an action when it ends, and the terms fixed when it starts.

For an edge e of player c (an action it performs inside the tree, chosen or
forced), closing at tick t (its end, or the moment a blow cut it):

    F_comp(e) = - sum_o [ w_q (q - q_d)^2 + w_r (r - r_d)^2 ]            movement (Eq. 4)
                + w_b D+ - w_d D-  + w_catch n_catch - w_caught n_caught   scoring (Eq. 5, 6)
                + w_s S(action, opponent's action at the start)            combination (Eq. 7)
                - w_repeat * (uses of the same action among the last few)  recent-action penalty
    F_coop(e) = - w_p |p - p_d|^2 (- w_q (g - g_d)^2)                      movement (Eq. 9)
                + sum of +-w_a over the requirements it meets or breaks   requirement (Eq. 10)

(a requirement met t seconds after the tree's root earns w_a (1 - REQUIREMENT_DISCOUNT t), at least
REQUIREMENT_DISCOUNT_FLOOR w_a; one broken costs the full w_a; and every leaf adds the estimate of
``guidance`` for requirements due beyond the tree)

q and r are the relative orientation and distance to each opponent o at t (a
runaway's distance term is one-sided, -w_r min(r - r_d, 0)^2: the paper gives
"high scores to actions that increase the distance" for a character who
escapes; a two-sided term would pay its chaser, in the zero-sum S_comp, for
letting it get far away); p_d
is the check point that was current when the edge started (so reaching it
costs nothing), advanced on arrival once its time has passed (waiting there
is free; ``guidance.path_lateness`` pulls on toward the next one only as much
as its time asks).  The edge adds
``side_c * F_comp`` to S_comp and ``F_coop`` to S_coop (Eq. 1).
"""

from __future__ import annotations

import numpy as np

from . import constants as K
from .batch import Batch, pose2d
from .game import Game
from .geometry import wrap_angle
from .libview import ATTACK, DEFENCE

def close_edge(game: Game, b: Batch, rows: np.ndarray, c: int, t: np.ndarray) -> None:
    """Score player c's open edge on ``rows`` at ticks ``t`` (one per row) and fold it into S, in place."""
    t = np.broadcast_to(np.asarray(t), rows.shape)
    keep = b.open[rows, c]
    rows = rows[keep]
    t = t[keep]
    if rows.size == 0:
        return
    players = game.players
    p = players[c]
    x, y, h = pose2d(b, players, c, t, rows)
    comp, coop = p.comp, p.coop
    f_comp = np.zeros(rows.size)
    for o in p.opponents:
        ox, oy, _ = pose2d(b, players, o, t, rows)
        dx = ox - x
        dy = oy - y
        r = np.sqrt(dx * dx + dy * dy)
        q = wrap_angle(np.arctan2(dy, dx) - h)
        gap = r - comp.r_d
        if p.role == "flees":  # a runaway is content anywhere beyond r_d (see the module's docstring)
            gap = np.minimum(gap, 0.0)
        f_comp = f_comp - (comp.w_q * (q - p.q_d) ** 2 + comp.w_r * gap ** 2)
    act = b.act[rows, c]
    w_b = np.where(p.view.short_range[act], comp.w_b_short, comp.w_b_long)
    f_comp = f_comp + (w_b * b.dealt[rows, c] - comp.w_d * b.taken[rows, c])
    f_comp = f_comp + (comp.w_catch * b.caught[rows, c] - comp.w_caught * b.escaped[rows, c])
    f_comp = f_comp + b.pre_comp[rows, c]

    f_coop = b.pre_coop[rows, c].copy()
    k = b.ck[rows, c]
    K_ = len(p.path_xy)
    if K_:
        has = k < K_
        kk = np.minimum(k, K_ - 1)
        tx = p.path_xy[kk, 0]
        ty = p.path_xy[kk, 1]
        ex = tx - x
        ey = ty - y
        d2 = ex * ex + ey * ey
        f_coop = f_coop - np.where(has, coop.w_p * d2, 0.0)
        if coop.w_q:
            g = wrap_angle(h - np.arctan2(ey, ex))
            f_coop = f_coop - np.where(has, coop.w_q * g * g, 0.0)
        # arrival and advancing
        arrived = b.arrived[rows, c] | (has & (d2 <= K.CHECKPOINT_RADIUS ** 2))
        due = p.path_t[kk]
        time_ok = (due < 0) | (t >= due)
        needs = p.path_needs[kk]
        grace = int(K.REQUIRED_GRACE * K.TICKS_PER_SECOND)
        req_ok = ~needs | b.req_done[rows, c] | (t >= np.maximum(due, 0) + grace)
        advance = has & arrived & time_ok & req_ok
        b.ck[rows, c] = np.where(advance, k + 1, k)
        b.arrived[rows, c] = arrived & ~advance
        b.req_done[rows, c] = b.req_done[rows, c] & ~advance

    if game.folded:
        b.s_comp[rows] = b.s_comp[rows] + p.side * (f_comp + f_coop)
    else:
        b.s_comp[rows] = b.s_comp[rows] + p.side * f_comp
        b.s_coop[rows] = b.s_coop[rows] + f_coop
    b.open[rows, c] = False
    b.dealt[rows, c] = 0.0
    b.taken[rows, c] = 0.0
    b.caught[rows, c] = 0.0
    b.escaped[rows, c] = 0.0
    b.pre_comp[rows, c] = 0.0
    b.pre_coop[rows, c] = 0.0


def start_edge(game: Game, b: Batch, rows: np.ndarray, c: int, actions: np.ndarray, t: np.ndarray,
               *, forced: bool = False, cause: np.ndarray | int = -1) -> None:
    """Player c begins ``actions`` at ticks ``t`` on ``rows``: a new open edge placed at its pose at t."""
    if rows.size == 0:
        return
    players = game.players
    p = players[c]
    view = p.view
    x, y, h = pose2d(b, players, c, t, rows)
    b.act[rows, c] = actions
    b.t0[rows, c] = t
    b.dur[rows, c] = view.dur[actions]
    b.px[rows, c] = x
    b.py[rows, c] = y
    b.th[rows, c] = h
    b.open[rows, c] = True
    b.forced[rows, c] = forced
    b.cause[rows, c] = cause
    b.landed[rows, c] = False
    comp, coop = p.comp, p.coop
    # action combination: my defence against an opponent's attack at this moment
    pre_comp = np.zeros(rows.size)
    if comp.w_s:
        is_def = view.category[actions] == DEFENCE
        for o in p.opponents:
            oact = b.act[rows, o]
            attacking = players[o].view.category[oact] == ATTACK
            if players[o].view is view:
                s = view.table[actions, oact]
            else:  # different libraries share no table
                s = np.zeros(rows.size)
            pre_comp = pre_comp + np.where(is_def & attacking, comp.w_s * s, 0.0)
    # the recent-action penalty
    hist = b.hist[rows, c]
    if comp.w_repeat:
        keys = view.repeat_key
        uses = ((hist >= 0) & (keys[np.maximum(hist, 0)] == keys[actions][:, None])).sum(axis=1)
        pre_comp = pre_comp - comp.w_repeat * uses
    b.hist[rows, c] = np.concatenate([hist[:, 1:], actions[:, None]], axis=1)
    b.pre_comp[rows, c] = pre_comp
    # action requirements (Eq. 10)
    pre_coop = np.zeros(rows.size)
    if p.rules and coop.w_a:
        tt = np.broadcast_to(t, rows.shape)
        causes = np.broadcast_to(np.asarray(cause), rows.shape)
        for rule in p.rules:
            ok = rule.mask[actions] & (tt >= rule.start) & (tt < rule.end)
            if rule.at is not None:
                dx = x - rule.at[0]
                dy = y - rule.at[1]
                ok &= dx * dx + dy * dy <= rule.radius * rule.radius
            if rule.by != -1:
                ok &= forced & (causes == rule.by) if rule.by >= 0 else np.zeros_like(ok)
            if rule.cause_mask is not None and rule.by >= 0:
                ok &= rule.cause_mask[b.act[rows, rule.by]]
            if rule.after is not None:  # once ``who`` has reached the check point (arrived, or passed it)
                who, idx = rule.after
                ck = b.ck[rows, who]
                ok &= (ck > idx) | ((ck == idx) & b.arrived[rows, who])
            elif not rule.after_static:
                ok &= False
            w = coop.w_a
            if rule.sign > 0:  # kept later in the tree, worth less (REQUIREMENT_DISCOUNT: no putting it off)
                late = (tt - game.time) / K.TICKS_PER_SECOND
                w = coop.w_a * np.maximum(1.0 - K.REQUIREMENT_DISCOUNT * late, K.REQUIREMENT_DISCOUNT_FLOOR)
            pre_coop = pre_coop + np.where(ok, rule.sign * w, 0.0)
    # required actions at the check point being waited at
    if len(p.path_needs):
        k = np.minimum(b.ck[rows, c], len(p.path_needs) - 1)
        waiting = b.arrived[rows, c] & p.path_needs[k]
        if waiting.any():
            done = np.zeros(rows.size, bool)
            for rule in p.rules:
                if rule.sign > 0 and rule.at is not None:
                    near = np.hypot(p.path_xy[k, 0] - rule.at[0], p.path_xy[k, 1] - rule.at[1]) < 1e-6
                    done |= near & rule.mask[actions]
            b.req_done[rows, c] |= waiting & done
    b.pre_coop[rows, c] = pre_coop
