"""Directions from afar: the leaf estimate of what it takes to keep a requirement due beyond the tree.

A requirement enters the paper's score (Eq. 10) only on the edge that meets
it, and a depth-3 tree sees 2-3 s ahead: a fall required at 0:06 cannot steer
anyone before 0:03 by that term alone.  This module adds, at every leaf of a
tree, an estimate of how ready the scene is to keep each positive requirement
on an action that someone must *make happen* (a fall caused by a blow, or an
attack the character must throw) and that the line has not already kept:

    w_a * GUIDE_SHARE * urgency * readiness

* **who must act**: the requirement's ``by`` character (a knock-down by a
  named character), else the victim's nearest opponent for a reaction (a fall
  needs a blow), else the character itself for an attack it must throw (then
  aimed at its nearest opponent);
* **readiness** (the leaf's state): 1 / (1 + (gap / GUIDE_GAP_SCALE)^2) *
  cos^2(q / 2), gap the distance between the two beyond GUIDE_REACH_SHARE of
  the actor's attack range (and, for a placed requirement, the victim's
  distance from the place beyond its radius), q the actor's heading off the
  direction to the other; 0 when the actor is down or reeling (the one who
  must act has been put out of it), when the victim of a reaction is down
  across the window's start (a knock-down too early spends the window), and
  when the gap cannot be closed at GUIDE_SPEED before the window ends;
* **urgency** (the root's clock, so the same for every leaf of one tree): 1
  once the time left before the window opens is no more than getting into
  range takes (gap at the root / GUIDE_SPEED + GUIDE_SETUP), fading in over
  GUIDE_RAMP seconds before that; so a pair 6 m apart is brought together from
  0:00 for a fall at 0:06 and a pair in reach is left to fight until ~0:03.

A timed check point due beyond the tree steers the same way (``path_lateness``): a leaf pays
w_p * GUIDE_PATH_SHARE per square metre of lateness at each timed check point ahead (seconds late at
``GUIDE_PATH_SPEED``, counted from ``GUIDE_PATH_LEAD`` before its time), walking the rest of the path from
where and when the leaf leaves the character and waiting at each point until its time: a cost-to-go, so
arriving at a point never makes a leaf look later.

A placed fall (``MARCO knocks down LUIS at (4, 2)``, ``... at the last check point``) adds the place's
share (``place_eta``): w_a * GUIDE_SHARE * urgency * GUIDE_PLACE_SHARE per second, on the leaf's clock,
before both the victim and the one who must strike could be at the place.  Readiness alone pulls by
distance, a few points at 2 m, so a long guard held far from the place cost nothing.

The terms go to S_coop, the score both sides share (Eq. 1): the victim's
cooperative score gains from the required fall as the attacker's does, so at
min nodes it lets the blow in, as Eq. 2 says, and outside those moments the
competitive score fights on unchanged.  It is a function of the leaf state and
the root's time only (a potential): it orders lines by how ready they leave the
scene and cannot be earned by waiting.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import constants as K
from .batch import Batch, pose2d, root_batch
from .game import Game, Player, Rule
from .geometry import wrap_angle
from .libview import ATTACK, REACTION


@dataclass(frozen=True)
class Aim:
    """One requirement the leaves are guided toward: ``actor`` must make ``rule`` of player ``owner`` happen."""

    owner: int
    rule_index: int
    actor: int
    """Who must act (throws the blow)."""
    target: int
    """Whom it must reach (the victim of a reaction; the nearest opponent for an attack)."""
    reaction: bool
    """The required action is a reaction of ``owner`` (forced by a blow), not one it chooses."""
    urgency: float
    weight: float
    """w_a * GUIDE_SHARE * urgency."""


def _nearest(game: Game, b: Batch, c: int, candidates: tuple[int, ...]) -> int:
    """The candidate nearest to player c on the root row of ``b`` (the first on ties; -1 if none)."""
    if not candidates:
        return -1
    x, y, _ = pose2d(b, game.players, c, b.t0[:, c])
    best, best_d = -1, np.inf
    for o in candidates:
        ox, oy, _ = pose2d(b, game.players, o, b.t0[:, o])
        d = float(np.hypot(ox - x, oy - y)[0])
        if d < best_d:
            best, best_d = o, d
    return best


def _gap(game: Game, b: Batch, actor: int, target: int, t: np.ndarray, rows: np.ndarray | slice = slice(None)) -> tuple[np.ndarray, np.ndarray]:
    """The actor's distance to the target beyond its reach, and its heading off the target, at ticks t."""
    players = game.players
    xa, ya, ha = pose2d(b, players, actor, t, rows)
    xv, yv, _ = pose2d(b, players, target, t, rows)
    r = np.hypot(xv - xa, yv - ya)
    q = wrap_angle(np.arctan2(yv - ya, xv - xa) - ha)
    reach = players[actor].view.attack_range * K.GUIDE_REACH_SHARE
    return np.maximum(r - reach, 0.0), q


def aims(game: Game) -> tuple[Aim, ...]:
    """The requirements this game's leaves are guided toward, with their urgency (computed once per game)."""
    cached = game.guide
    if cached is not None:
        return cached  # type: ignore[no-any-return]
    out: list[Aim] = []
    b = root_batch(game)
    now = game.time
    for v, pv in enumerate(game.players):
        if not pv.coop.w_a:
            continue
        view = pv.view
        for i, rule in enumerate(pv.rules):
            if rule.sign <= 0 or rule.end <= now:
                continue
            reaction = bool((rule.mask & (view.category == REACTION)).any())
            attack = bool((rule.mask & (view.category == ATTACK)).any())
            if reaction:
                actor = rule.by if rule.by >= 0 else _nearest(game, b, v, pv.opponents)
                if rule.by == -2:
                    actor = -1
                target = v
            elif attack:
                actor, target = v, _nearest(game, b, v, pv.opponents)
            else:
                continue
            if actor < 0 or target < 0:
                continue
            t_root = np.array([now])
            gap, _ = _gap(game, b, actor, target, t_root)
            need = float(gap[0]) / K.GUIDE_SPEED + K.GUIDE_SETUP
            left = max(rule.start - now, 0) / K.TICKS_PER_SECOND
            urgency = float(np.clip(1.0 - (left - need) / K.GUIDE_RAMP, 0.0, 1.0))
            if urgency <= 0.0:
                continue
            out.append(Aim(v, i, actor, target, reaction, urgency, pv.coop.w_a * K.GUIDE_SHARE * urgency))
    game.guide = tuple(out)
    return game.guide


def _window(game: Game, p: Player, c: int) -> int:
    """The last check point player c's leaf estimate counts (-1: none): every timed one due within
    ``GUIDE_PATH_HORIZON`` of the root, and at least the first timed one from where the root stands.  Fixed
    by the root, the same for every leaf of the tree, so reaching a point never brings a new one in."""
    ck = game.root[c].checkpoint
    timed = np.flatnonzero((p.path_t >= 0) & (np.arange(len(p.path_t)) >= ck))
    if not timed.size:
        return -1
    soon = timed[p.path_t[timed] <= game.time + K.GUIDE_PATH_HORIZON * K.TICKS_PER_SECOND]
    return int(max(timed[0], soon[-1] if soon.size else timed[0]))


def path_lateness(game: Game, b: Batch) -> np.ndarray:
    """The timed check points' share of the estimate, (N,): -w_p * GUIDE_PATH_SHARE * sum_j (v * late_j)^2
    over each character's timed check points j from its current one to the last of ``_window`` (not the one
    it has arrived at), late_j the seconds after ``GUIDE_PATH_LEAD`` before j's time it would arrive walking the rest of its path at v = ``GUIDE_PATH_SPEED`` from
    where and when its own last action at the leaf ends (the leaf's clock: standing still costs time),
    waiting at each timed point until its time, plus ``GUIDE_GET_UP`` when the leaf leaves it lying at the
    end of a fall.  A cost-to-go of the path ahead, so reaching a check point never makes a leaf look later
    (the one-point estimate it replaces froze circle-chase's runners short of a point: docs/planner.md)."""
    out = np.zeros(b.n)
    if not K.GUIDE_PATH_SHARE:
        return out
    R = K.CHECKPOINT_RADIUS
    v = K.GUIDE_PATH_SPEED
    for c, p in enumerate(game.players):
        if not len(p.path_xy) or not p.coop.w_p:
            continue
        last = _window(game, p, c)
        k = b.ck[:, c]
        live = k <= last
        if last < 0 or not live.any():
            continue
        t_end = b.t0[:, c] + b.dur[:, c]
        x, y, _ = pose2d(b, game.players, c, t_end)
        fall = p.view.with_tag("fall")
        lying = np.isin(b.act[:, c], fall) if fall.size else np.zeros(b.n, bool)
        clock = t_end / K.TICKS_PER_SECOND + np.where(lying, K.GUIDE_GET_UP, 0.0)
        waiting = b.arrived[:, c]
        lead = K.GUIDE_PATH_LEAD if p.role == "fights" and p.opponents else 0.0
        cost = np.zeros(b.n)
        for j in range(int(k[live].min()), last + 1):
            here = live & (k == j)
            go = here | (live & (k < j))
            d_here = np.where(waiting, 0.0, np.maximum(np.hypot(p.path_xy[j, 0] - x, p.path_xy[j, 1] - y) - R, 0.0))
            # centre to centre: the leg from the edge of the point before on a straight path, so arriving
            # there never lengthens the estimate (it shortens it where the path turns)
            leg = float(np.hypot(*(p.path_xy[j] - p.path_xy[j - 1]))) if j else 0.0
            arrive = clock + np.where(here, d_here, leg) / v
            if p.path_t[j] >= 0:
                due = p.path_t[j] / K.TICKS_PER_SECOND
                late = np.maximum(arrive - (due - lead), 0.0)
                cost += np.where(go & ~(here & waiting), late * late, 0.0)  # arrived there: kept, whatever it does
                arrive = np.maximum(arrive, due)
            clock = np.where(go, arrive, clock)
        side = p.side if game.folded else 1
        out -= side * p.coop.w_p * K.GUIDE_PATH_SHARE * v * v * cost
    return out


def _arrival(game: Game, b: Batch, c: int, at: tuple[float, float], room: float) -> np.ndarray:
    """When (seconds, the leaf's clock) player c could stand within ``room`` of ``at``: from where and when its
    own last action at the leaf ends, walking at ``GUIDE_PATH_SPEED``, plus ``GUIDE_GET_UP`` when it lies
    at the end of a fall."""
    p = game.players[c]
    t_end = b.t0[:, c] + b.dur[:, c]
    x, y, _ = pose2d(b, game.players, c, t_end)
    fall = p.view.with_tag("fall")
    lying = np.isin(b.act[:, c], fall) if fall.size else np.zeros(b.n, bool)
    d = np.maximum(np.hypot(x - at[0], y - at[1]) - room, 0.0)
    return t_end / K.TICKS_PER_SECOND + np.where(lying, K.GUIDE_GET_UP, 0.0) + d / K.GUIDE_PATH_SPEED


def place_eta(game: Game, b: Batch, aim: Aim, rule: Rule) -> np.ndarray:
    """The place's share of a placed fall's estimate, (N,): the seconds, after the root or the window's
    opening whichever is later, before both the victim stands well inside the place (``GUIDE_PLACE_MARGIN``
    inside its radius) and the one who must strike stands within reach of its centre, each walking at
    ``GUIDE_PATH_SPEED`` from where and when its own last action at the leaf ends (the leaf's clock, as
    ``path_lateness``: a long guard held far from the place costs the time it takes).  The readiness
    term pulls by distance only, and at 2 m its pull is a few points: placed-fall's MARCO held guards for
    6.7 s over the 2.2 m to the place (docs/planner.md)."""
    reach = game.players[aim.actor].view.attack_range * K.GUIDE_REACH_SHARE
    victim = _arrival(game, b, aim.target, rule.at, max(rule.radius - K.GUIDE_PLACE_MARGIN, 0.0))
    actor = _arrival(game, b, aim.actor, rule.at, reach)
    opens = max(rule.start, game.time) / K.TICKS_PER_SECOND
    return np.maximum(np.maximum(victim, actor) - opens, 0.0)


def leaf_guidance(game: Game, b: Batch) -> np.ndarray:
    """The estimate (module docstring) for every row of the leaf batch ``b``, already closed: (N,), for
    S_coop (or, ``game.folded``, for S_comp, each owner's share with its side)."""
    t_leaf = (b.t0 + b.dur).max(axis=1)
    out = path_lateness(game, b)
    found = aims(game)
    if not found:
        return out
    players = game.players
    for aim in found:
        pv = players[aim.owner]
        rule = pv.rules[aim.rule_index]
        va = players[aim.actor].view
        act_o = b.act[:, aim.owner]
        met = rule.mask[act_o] & (b.t0[:, aim.owner] >= rule.start) & (b.t0[:, aim.owner] < rule.end)
        if rule.by >= 0:
            met &= b.cause[:, aim.owner] == rule.by
        live = (t_leaf < rule.end) & ~met
        if rule.after is not None:  # reached that check point; placed: on the way to it (the place is in the gap)
            who, idx = rule.after
            ck = b.ck[:, who]
            live &= (ck > idx) | ((ck == idx) & (b.arrived[:, who] | (rule.at is not None)))
        elif not rule.after_static:
            continue
        if not live.any():
            continue
        side = pv.side if game.folded else 1  # folded (the baseline of [1]): into S_comp with the owner's side
        if aim.reaction and rule.at is not None and K.GUIDE_PLACE_SHARE:
            out -= np.where(live, side * aim.weight * K.GUIDE_PLACE_SHARE * place_eta(game, b, aim, rule), 0.0)
        gap, q = _gap(game, b, aim.actor, aim.target, t_leaf)
        if rule.at is not None:
            xv, yv, _ = pose2d(b, players, aim.owner, t_leaf)
            gap = np.maximum(gap, np.hypot(xv - rule.at[0], yv - rule.at[1]) - rule.radius)
        in_time = t_leaf + gap / K.GUIDE_SPEED * K.TICKS_PER_SECOND < rule.end
        act_a = b.act[:, aim.actor]
        out_of_it = va.downed[act_a] | (va.reeling[act_a] > 0)
        if aim.reaction:
            tv = players[aim.target].view
            act_v = b.act[:, aim.target]
            out_of_it |= tv.downed[act_v] & (b.t0[:, aim.target] + b.dur[:, aim.target] > rule.start)
        ready = 1.0 / (1.0 + (gap / K.GUIDE_GAP_SCALE) ** 2) * np.cos(q / 2) ** 2
        out += np.where(live & in_time & ~out_of_it, side * aim.weight * ready, 0.0)
    return out
