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

A timed check point due beyond the tree steers the same way (``path_lateness``): a leaf that leaves a
character farther from its current timed check point than it can walk by the point's time
(``GUIDE_PATH_SPEED``), or that leaves it short of one whose time has passed, pays w_p * GUIDE_PATH_SHARE
per square metre of lateness (seconds late at that speed); one waiting early at a timed check point pays
the same for the next timed one, as if it left at this one's time.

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
from .game import Game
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


def path_lateness(game: Game, b: Batch, t_leaf: np.ndarray) -> np.ndarray:
    """The timed check points' share of the estimate, (N,): for every player heading for a timed check
    point it has not reached, -w_p * GUIDE_PATH_SHARE * (GUIDE_PATH_SPEED * late)^2, late the seconds
    after the point's time it would arrive walking at GUIDE_PATH_SPEED from where the leaf leaves it,
    on the root's clock, plus ``GUIDE_GET_UP`` when the leaf leaves it lying at the end of a fall (0 if in
    time): the same clock for every leaf, so that a line ending sooner does
    not look less late (a potential of the leaf's position, ordered by how late the root already is)."""
    out = np.zeros(b.n)
    if not K.GUIDE_PATH_SHARE:  # switched off (constants.GUIDE_PATH_SHARE says why)
        return out
    for c, p in enumerate(game.players):
        K_ = len(p.path_xy)
        if not K_ or not p.coop.w_p:
            continue
        k = b.ck[:, c]
        kk = np.minimum(k, K_ - 1)
        due = p.path_t[kk]
        on = (k < K_) & (due >= 0) & ~b.arrived[:, c]
        nxt = np.minimum(k + 1, K_ - 1)
        wait = (k + 1 < K_) & b.arrived[:, c] & ~p.path_needs[kk] & (due >= 0) & (p.path_t[nxt] >= 0)
        if not (on.any() or wait.any()):
            continue
        x, y, _ = pose2d(b, game.players, c, t_leaf)
        d = np.hypot(p.path_xy[kk, 0] - x, p.path_xy[kk, 1] - y) - K.CHECKPOINT_RADIUS
        # judged on the root's clock, as if the walk began now: a line that ends sooner must not look less late
        lying = p.view.with_tag("fall").size and np.isin(b.act[:, c], p.view.with_tag("fall"))
        late = np.maximum((game.time - due) / K.TICKS_PER_SECOND + d / K.GUIDE_PATH_SPEED
                          + np.where(lying, K.GUIDE_GET_UP, 0.0), 0.0)
        short = K.GUIDE_PATH_SPEED * late
        side = p.side if game.folded else 1
        out -= np.where(on & (d > 0), side * p.coop.w_p * K.GUIDE_PATH_SHARE * short * short, 0.0)
        # arrived early at a timed check point that asks for no action, a character waits there for free
        # (evaluate.close_edge), but the next timed one must still be reachable by its time when it leaves
        # this one at this one's time: a leaf pays for the lateness that leg would have, and nothing when it
        # is in time (issue 11: aiming at the next point all the while walked fighters off their fight in
        # knockout.story, and two on one path apart)
        dn = np.hypot(p.path_xy[nxt, 0] - x, p.path_xy[nxt, 1] - y) - K.CHECKPOINT_RADIUS
        leave = np.maximum(due, game.time)
        late_n = np.maximum((leave - p.path_t[nxt]) / K.TICKS_PER_SECOND + dn / K.GUIDE_PATH_SPEED
                            + np.where(lying, K.GUIDE_GET_UP, 0.0), 0.0)
        short_n = K.GUIDE_PATH_SPEED * late_n
        out -= np.where(wait & (dn > 0), side * p.coop.w_p * K.GUIDE_PATH_SHARE * short_n * short_n, 0.0)
    return out


def leaf_guidance(game: Game, b: Batch) -> np.ndarray:
    """The estimate (module docstring) for every row of the leaf batch ``b``, already closed: (N,), for
    S_coop (or, ``game.folded``, for S_comp, each owner's share with its side)."""
    t_leaf = (b.t0 + b.dur).max(axis=1)
    out = path_lateness(game, b, t_leaf)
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
        if rule.after is not None:
            who, idx = rule.after
            live &= b.ck[:, who] > idx
        elif not rule.after_static:
            continue
        if not live.any():
            continue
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
        side = pv.side if game.folded else 1  # folded (the baseline of [1]): into S_comp with the owner's side
        out += np.where(live & in_time & ~out_of_it, side * aim.weight * ready, 0.0)
    return out
