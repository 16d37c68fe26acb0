"""The paper's pruning rules, in order of importance, with their fallback (NOTES.md, Pruning).

1. Solid bodies (issue 10 item 1): no capsule of the mover, any part, may sink
   deeper than ``TOUCH_DEPTH`` into any capsule of another player of the game
   (opponent or ally) or of an obstacle (``SolidGame.obstacles``: characters of
   the scene outside the game, within reach) during the action, nor may its root
   enter a standing prop; between opponents only, facing one who can be struck
   (not falling or getting up), an attack's striking limb is exempt from its
   first active frame on (a blow, block or grab, which contact resolves).  If every action goes deeper, keep the least deep (within
   ``TOUCH_SLACK``).  A catch is judged only until it
   lands (ours: a grab ends in contact, and the runaway then stumbles).
   Props (``prop_blocks``): no capsule of the mover, any part, may be deeper
   than ``PROP_CONTACT_DEPTH`` inside a standing prop's box during the action;
   fallback: free at the last frame, then dropped.
2. Facing: at the action's last frame the nearest opponent must be within
   ``FACING_LIMIT_DEG`` of the heading (not asked of a runaway); and an attack
   must be aimed at it: the opponent nearest at its first active frame, seen
   from the attacker's start, within ``AIM_MARGIN_DEG`` of the arc its blow
   sweeps (``LibView.aim``).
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

import dataclasses
import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from . import constants as K
from . import kernels
from .batch import Batch, capsules_at, frame_of, pose2d
from .contact import first_hits
from .game import NEVER, Game
from .geometry import candidate_pairs, place, segment_distance, wrap_angle
from .libview import ATTACK, DEFENCE, LibView, frame_part_rows, frame_rows


@dataclass(frozen=True, eq=False)
class Obstacle:
    """A character of the scene who is not a player of the game but within reach: its committed
    action plays on (held at its last frame after its end), and no player may move into it."""

    view: LibView
    action: int
    start: int
    duration: int
    x: float
    y: float
    heading: float
    offset: np.ndarray | None = None
    """(n, 2) its ``Record.offset`` (a body thrown by a moving prop), or None."""

    def _at(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Frame of its action and the action frame's floor position (a throw's offset added) at ticks t."""
        f = np.clip(t - self.start, 0, self.duration)
        px = np.full(t.shape, self.x)
        py = np.full(t.shape, self.y)
        if self.offset is not None:
            o = self.offset[np.clip(t - self.start, 0, len(self.offset) - 1)]
            px, py = px + o[:, 0], py + o[:, 1]
        return f, px, py

    def xy_ext(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Floor x, y and body extent at ticks t."""
        f, px, py = self._at(t)
        r = self.view.root[self.action, f]
        x, y = place(r[:, 0], r[:, 1], px, py, math.cos(self.heading), math.sin(self.heading))
        return x, y, self.view.body_extent[self.action, f]

    def body(self, t: np.ndarray) -> Body:
        """The obstacle at ticks t (nothing exempt: it is nobody's opponent in this game)."""
        f, px, py = self._at(t)
        m = t.shape[0]
        return Body(self.view, np.full(m, self.action), f, np.full(m, math.cos(self.heading)),
                    np.full(m, math.sin(self.heading)), px, py, None)


@dataclass(eq=False)
class SolidGame(Game):
    """A ``Game`` with the scene's other characters within reach as obstacles (issue 10 item 1)."""

    obstacles: tuple[Obstacle, ...] = ()


def obstacles_of(game: Game) -> tuple[Obstacle, ...]:
    """The game's obstacles (none for a plain ``Game``)."""
    return game.obstacles if isinstance(game, SolidGame) else ()


def rule_masks(game: Game, b: Batch, c: int, T: np.ndarray, parent: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Each rule's verdict for the mover ``c`` starting its action at ticks ``T`` on every row of ``b``
    (``penetration_depth``: the solid rule's measure, metres, 0 when it passes)."""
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
        ta = T + view.active[act, 0]
        best_a = np.full(n, np.inf)
        aim_off = np.zeros(n)
        px, py, th = b.px[:, c], b.py[:, c], b.th[:, c]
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
            oxa, oya, _ = pose2d(b, players, o, ta)
            da = np.sqrt((oxa - px) ** 2 + (oya - py) ** 2)
            bear = wrap_angle(np.arctan2(oya - py, oxa - px) - th)
            off = np.maximum(np.maximum(view.aim[act, 0] - bear, bear - view.aim[act, 1]), 0.0)
            nearer = da < best_a
            best_a = np.where(nearer, da, best_a)
            aim_off = np.where(nearer, off, aim_off)
        out["range"] = ~((cat == ATTACK) & (r_min > view.action_range[act])) & ~((cat == DEFENCE) & (r_min > view.defence_range))
        out["logic"] = ~((cat == DEFENCE) & ~attacking)
        if p.role == "flees":  # a runaway does not turn on its chaser
            out["logic"] = out["logic"] & (cat != ATTACK)
        else:
            aimed = (cat != ATTACK) | (aim_off <= math.radians(K.AIM_MARGIN_DEG))
            out["facing"] = (ang <= math.radians(K.FACING_LIMIT_DEG)) & aimed
    deepest, _ = penetration(game, b, c, T, te, parent)
    out["penetration_depth"] = deepest
    out["props"], out["props_last"] = prop_blocks(game, b, c, T, te)
    return out


def prune(game: Game, b: Batch, c: int, T: np.ndarray, parent: np.ndarray) -> np.ndarray:
    """Which rows (candidate actions) survive, chosen per parent node lexicographically."""
    m = rule_masks(game, b, c, T, parent)
    keep = np.ones(b.n, bool)
    keep = _least(keep, m["penetration_depth"], parent)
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


def _least(keep: np.ndarray, depth: np.ndarray, parent: np.ndarray) -> np.ndarray:
    """The solid rule per parent: the rows that pass (depth 0) if any do, else the least deep and those
    within ``TOUCH_SLACK`` of it (bodies already tangled separate by the actions that untangle most)."""
    if parent.size == 0:
        return keep
    size = int(parent.max()) + 1
    least = np.full(size, np.inf)
    np.minimum.at(least, parent[keep], depth[keep])
    lim = np.where(least > 0, least + K.TOUCH_SLACK, 0.0)
    return keep & (depth <= lim[parent])


def penetration(game: Game, b: Batch, c: int, T: np.ndarray, te: np.ndarray,
                parent: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(the deepest interpenetration during the action, the same at its last frame), metres, for the
    mover on every row (0 where nothing goes deeper than ``TOUCH_DEPTH``; ``PROP_ROOT_DEPTH`` where its
    root enters a standing prop's footprint).

    Every part of the mover against every part of every other player of the game and of every obstacle
    (``SolidGame.obstacles``), except, between opponents, a striking limb while its attack strikes
    (``striking``).
    Samples every ``PENETRATION_STEP`` ticks after the start and the last frame.  Siblings share their
    parent's opponents, so the others' sample poses are computed once per parent.
    """
    n = b.n
    deep = np.zeros(n)
    deep_e = np.zeros(n)
    players = game.players
    others = [o for o in range(game.size) if o != c]
    obstacles = obstacles_of(game)
    if n == 0 or (not others and not obstacles and not game.standing_props):
        return deep, deep_e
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
    ext_g = pv.solid_extent[act[rows_g], k_g]
    ext_e = pv.body_extent[act, dur]
    tick_g = T[rows_g] + (k_g + 1) * step
    dg = np.zeros(rows_g.size)
    de = np.zeros(n)
    S = int(counts.max()) if n else 0
    ks = (np.arange(S) + 1) * step
    gi = group[rows_g]
    for o in others:
        # the other at the grid ticks, once per parent (siblings share the others' actions)
        og = _xy_ext(b, players, o, T[starts][:, None] + ks[None, :], starts)
        ogx, ogy, oge = og[0][gi, k_g], og[1][gi, k_g], og[2][gi, k_g]
        oex, oey, oee = _xy_ext(b, players, o, te, np.arange(n))
        enemy = game.is_enemy(c, o)
        near_g = _near(mgx, mgy, ext_g, ogx, ogy, oge)
        near_e = _near(mex, mey, ext_e, oex, oey, oee)
        if near_g.size:
            r, t = rows_g[near_g], tick_g[near_g]
            dg[near_g] = np.maximum(dg[near_g], _deepest(*_pair(game, b, c, o, r, t, enemy)))
        if near_e.size:
            de[near_e] = np.maximum(de[near_e], _deepest(*_pair(game, b, c, o, near_e, te[near_e], enemy)))
    for ob in obstacles:
        for rows, t, mx, my, ext, out in ((rows_g, tick_g, mgx, mgy, ext_g, dg), (np.arange(n), te, mex, mey, ext_e, de)):
            ox, oy, oe = ob.xy_ext(t)
            near = _near(mx, my, ext, ox, oy, oe)
            if near.size:
                out[near] = np.maximum(out[near], _deepest(_player(game, b, c, rows[near], t[near], False),
                                                           ob.body(t[near])))
    for cx, cy, hl, hw, hd in game.standing_props:
        ca, sa = math.cos(hd), math.sin(hd)

        def in_box(x: np.ndarray, y: np.ndarray) -> np.ndarray:
            du = (x - cx) * ca + (y - cy) * sa
            dv = -(x - cx) * sa + (y - cy) * ca
            return (np.abs(du) < hl + 0.25) & (np.abs(dv) < hw + 0.25)

        dg = np.where(in_box(mgx, mgy), K.PROP_ROOT_DEPTH, dg)
        de = np.where(in_box(mex, mey), K.PROP_ROOT_DEPTH, de)
    deep_any = np.zeros(n)
    np.maximum.at(deep_any, rows_g, dg)
    # a catch that lands first: a grab ends in body contact, and after it the runaway stumbles (its
    # planned poses no longer hold), so only overlap before the hands close on it counts
    suspect = np.flatnonzero((np.maximum(deep_any, de) > 0) & pv.is_catch[act] & (pv.strike_part[act] >= 0))
    if suspect.size:
        land = np.full(n, NEVER, np.int64)
        land[suspect] = _landing(game, b, c, suspect, T[suspect], te[suspect])
        dg = np.where(tick_g < land[rows_g], dg, 0.0)
        de = np.where(te < land, de, 0.0)
        deep_any = np.zeros(n)
        np.maximum.at(deep_any, rows_g, dg)
    return np.maximum(deep_any, de), de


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
    """Floor x, y and body extent (every part) of player o at ticks t (rows broadcast against t)."""
    ov = players[o].view
    shape = np.shape(t)
    r2 = rows.reshape(rows.shape + (1,) * (len(shape) - 1))
    f = np.clip(t - b.t0[r2, o], 0, b.dur[r2, o])
    act = b.act[r2, o]
    r = ov.root[act, f]
    th = b.th[r2, o]
    cs, sn = np.cos(th), np.sin(th)
    x, y = place(r[..., 0], r[..., 1], b.px[r2, o], b.py[r2, o], cs, sn)
    return x, y, ov.body_extent[act, f]


def _near(ax: np.ndarray, ay: np.ndarray, aext: np.ndarray, bx: np.ndarray, by: np.ndarray,
          bext: np.ndarray) -> np.ndarray:
    """Rows where two bodies' floor circles (root, reach) overlap by more than ``TOUCH_DEPTH``."""
    reach = aext + bext - K.TOUCH_DEPTH
    dx, dy = bx - ax, by - ay
    return np.flatnonzero((reach > 0) & (dx * dx + dy * dy < reach * reach))


@dataclass(frozen=True, eq=False)
class Body:
    """One body at one tick per row, as the solid rule sees it: its action, frame and placement, and
    the parts exempt from the rule there (a striking limb facing an opponent)."""

    view: LibView
    act: np.ndarray
    frame: np.ndarray
    cs: np.ndarray
    sn: np.ndarray
    px: np.ndarray
    py: np.ndarray
    exempt: np.ndarray | None
    """(m, P) parts not tested, or None."""

    def spheres(self) -> tuple[np.ndarray, np.ndarray]:
        """(m, P, 3) each capsule's bounding-sphere centre (its midpoint) and (m, P) radius
        (half-length plus radius): nothing of the capsule lies outside it."""
        v = self.view
        mid = frame_rows(v.cap_mid, self.act, self.frame)
        cs, sn = self.cs[:, None], self.sn[:, None]
        x = self.px[:, None] + cs * mid[..., 0] - sn * mid[..., 1]
        y = self.py[:, None] + sn * mid[..., 0] + cs * mid[..., 1]
        return np.stack([x, y, mid[..., 2]], axis=-1), frame_rows(v.cap_half, self.act, self.frame) + v.radii[None, :]

    def segments(self, i: np.ndarray, p: np.ndarray) -> np.ndarray:
        """(k, 2, 3) floor-space capsule ``p`` of rows ``i``."""
        seg = frame_part_rows(self.view.caps, self.act[i], self.frame[i], p)
        cs, sn = self.cs[i, None], self.sn[i, None]
        x = self.px[i, None] + cs * seg[..., 0] - sn * seg[..., 1]
        y = self.py[i, None] + sn * seg[..., 0] + cs * seg[..., 1]
        return np.stack([x, y, seg[..., 2]], axis=-1)


def _pair(game: Game, b: Batch, c: int, o: int, rows: np.ndarray, t: np.ndarray, enemy: bool) -> tuple[Body, Body]:
    """The mover ``c`` and the other player ``o`` at ticks t on rows, as the solid rule sees them: facing
    an opponent, each one's striking parts are exempt unless the other is down (falling or getting up,
    ``LibView.downed``): no blow lands on a downed body (``contact.first_hits``), so a fist or a blade
    there is not contact but a body passed through (bystander: a jab 19 cm into a rival getting up)."""
    if not enemy:
        return _player(game, b, c, rows, t, False), _player(game, b, o, rows, t, False)
    up_c = ~game.players[c].view.downed[b.act[rows, c]]
    up_o = ~game.players[o].view.downed[b.act[rows, o]]
    return _player(game, b, c, rows, t, up_o), _player(game, b, o, rows, t, up_c)


def _player(game: Game, b: Batch, x: int, rows: np.ndarray, t: np.ndarray, enemy: bool | np.ndarray) -> Body:
    """Player x of the batch at ticks t on rows; facing an opponent who can be struck (``enemy``, per row
    or for all), the parts that strike are exempt: the striking part (both hands of a grab) and the limb behind it, from the attack's first
    active frame to its end (the blow's way back out of what it hit is contact's business)."""
    v = game.players[x].view
    act = b.act[rows, x]
    f = np.clip(t - b.t0[rows, x], 0, b.dur[rows, x])
    th = b.th[rows, x]
    exempt = striking(v, act, t - b.t0[rows, x], enemy) if np.any(enemy) else None
    return Body(v, act, f, np.cos(th), np.sin(th), b.px[rows, x], b.py[rows, x], exempt)


def striking(v: LibView, act: np.ndarray, since: np.ndarray, up: bool | np.ndarray) -> np.ndarray | None:
    """(m, P) the parts of actions ``act``, ``since`` ticks after their start, that the solid rule
    exempts facing an opponent who can be struck (``up``): an attack's striking limb from its first
    active frame on; None when there is none.  (Exempting the limb behind the striking part only during
    the active frames was tried: tight-ring 23 -> 20 frames over 5 cm, but a close fighter's every
    blow was pruned by its forearm after them, and bystander's HERO threw none, 2 -> 0 directions.)
    The upper arm or thigh of a blow (not of a grab, whose arms close round the body) is never
    exempt: the blow's contact, a block or a hit, is the
    striking part's (``contact.first_hits``), and after it the drawn fist or foot and the forearm or shin
    that carries it rest on the surface (``reach``), but nothing moves an upper arm out of a body
    (tight-ring: a jab's upper arm 10 cm through the guarding upper arm, two blocks recorded)."""
    on = (v.category[act] == ATTACK) & (since >= v.active[act, 0]) & up
    if not on.any():
        return None
    if "_strike_exempt" not in v.__dict__:  # built once per view: a blow's limb without its upper part
        upper = np.array([n.endswith(("_upper_arm", "_thigh")) for n in v.lib.part_names])
        v.__dict__["_strike_exempt"] = v.strike_limb & ~(upper[None, :] & ~v.is_catch[:, None])
    return v.__dict__["_strike_exempt"][act] & on[:, None]


def begun_depth(a: Obstacle, b: Obstacle, ticks: np.ndarray, enemy: bool) -> np.ndarray:
    """(m,) how deep two actions, each begun where its body stands, pass into each other at ``ticks``
    beyond ``TOUCH_DEPTH`` (the solid rule's measure): between opponents (``enemy``) with the striking
    parts exempt as in the search (``_pair``), for the scene's same-tick check (``Simulation.collide``)."""
    ba, bb = a.body(ticks), b.body(ticks)
    if enemy:
        fa, fb = ticks - a.start, ticks - b.start
        ba = dataclasses.replace(ba, exempt=striking(a.view, ba.act, fa, ~b.view.downed[bb.act]))
        bb = dataclasses.replace(bb, exempt=striking(b.view, bb.act, fb, ~a.view.downed[ba.act]))
    return _deepest(ba, bb)


def solid_depth(a: Body, o: Body) -> np.ndarray:
    """(m,) how deep two bodies pass into each other per row beyond ``TOUCH_DEPTH`` (0: they do not):
    the solid rule's exact measure, for the scene (``Simulation.collide``)."""
    return _deepest(a, o)


def _deepest(a: Body, o: Body) -> np.ndarray:
    """(m,) the deepest interpenetration of any capsule of ``a`` with any of ``o`` per row, metres;
    0 where none is deeper than ``TOUCH_DEPTH``.

    Broad phase: each capsule's bounding sphere against the other body's floor circle (its root and
    reach), then the surviving pairs' spheres against each other; the exact segment distance only on
    pairs whose spheres overlap by more than ``TOUCH_DEPTH``.  With numba (``kernels``) the same loops
    run compiled, to the same values."""
    if kernels.available():
        return kernels.deepest(a, o, K.TOUCH_DEPTH)
    ma, sa = a.spheres()
    mo, so = o.spheres()
    m = ma.shape[0]
    out = np.zeros(m)
    # each part against the other body's bounding circle on the floor (the root is the circle's centre,
    # the capsules' reach its radius): a part beyond it touches nothing of that body
    ra = frame_rows(a.view.root, a.act, a.frame)
    ro = frame_rows(o.view.root, o.act, o.frame)
    ax = a.px + a.cs * ra[:, 0] - a.sn * ra[:, 1]
    ay = a.py + a.sn * ra[:, 0] + a.cs * ra[:, 1]
    ox = o.px + o.cs * ro[:, 0] - o.sn * ro[:, 1]
    oy = o.py + o.sn * ro[:, 0] + o.cs * ro[:, 1]
    ea = frame_rows(a.view.body_extent, a.act, a.frame)
    eo = frame_rows(o.view.body_extent, o.act, o.frame)
    lim_a = sa + (eo - K.TOUCH_DEPTH)[:, None]
    lim_o = so + (ea - K.TOUCH_DEPTH)[:, None]
    ua = (ma[..., 0] - ox[:, None]) ** 2 + (ma[..., 1] - oy[:, None]) ** 2 < lim_a * lim_a
    uo = (mo[..., 0] - ax[:, None]) ** 2 + (mo[..., 1] - ay[:, None]) ** 2 < lim_o * lim_o
    if a.exempt is not None:
        ua &= ~a.exempt
    if o.exempt is not None:
        uo &= ~o.exempt
    ip, iq = candidate_pairs(ua, uo)  # flat indices into (m, P) and (m, Q)
    if ip.size == 0:
        return out
    e = np.take(ma.reshape(-1, 3), ip, axis=0) - np.take(mo.reshape(-1, 3), iq, axis=0)
    lim = np.take(sa.reshape(-1), ip) + np.take(so.reshape(-1), iq) - K.TOUCH_DEPTH
    keep = np.flatnonzero((lim > 0) & (np.einsum("ij,ij->i", e, e) < lim * lim))
    if keep.size == 0:
        return out
    i, p = np.divmod(ip[keep], sa.shape[1])
    q = iq[keep] - i * so.shape[1]
    sa_, so_ = a.segments(i, p), o.segments(i, q)
    d = segment_distance(sa_[:, 0], sa_[:, 1], so_[:, 0], so_[:, 1])
    depth = a.view.radii[p] + o.view.radii[q] - d
    hit = depth > K.TOUCH_DEPTH
    np.maximum.at(out, i[hit], depth[hit])
    return out
