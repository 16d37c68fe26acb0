"""Blows: when an attack's striking part reaches an opponent, and what response it forces.

During its active frames an attack's striking part is tested against every
capsule of each player on the other side (unless that player is falling or
getting up: ``constants.DOWNED``), every ``HIT_STEP`` ticks: the
striking capsule at that tick and the tip's path since the previous sample
(a swept segment, so a fast glove cannot pass through a head between
samples).  The first contact decides: touching an arm, a hand or a sword is a
block (no damage); otherwise the most vulnerable part touched is hit, with
D = |V| / V0 * w_part, V the tip's speed at that tick.  A catch (the running
library's grab) counts any contact of either hand: both reach out and close.

The response a blow forces is chosen from its speed and the part hit
(``response_tag``) and, among the library's clips of that kind, the one whose
first pose is nearest the victim's pose (``nearest_clips``).  The scene
refines this with Jakobsen's method (``physics``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import constants as K
from .batch import Batch, pose2d
from .game import NEVER, Game
from .geometry import place3, segment_distance
from .libview import ATTACK, LibView


@dataclass
class Hits:
    rows: np.ndarray
    tick: np.ndarray
    attacker: np.ndarray
    victim: np.ndarray
    part: np.ndarray
    """Part index of the victim (-1 none)."""
    speed: np.ndarray
    blocked: np.ndarray
    catch: np.ndarray

    def damage(self, game: Game) -> np.ndarray:
        d = np.zeros(self.rows.size)
        for j in np.unique(self.victim):
            m = (self.victim == j) & ~self.blocked & ~self.catch & (self.part >= 0)
            w = game.players[j].view.part_weight[self.part[m]]
            d[m] = self.speed[m] / K.VELOCITY_NORMALISER * w
        return d


def is_guard(name: str) -> bool:
    return "arm" in name or "hand" in name or name == "sword"


def _strike_capsule(b: Batch, game: Game, i: int, rows: np.ndarray, t: np.ndarray, parts: np.ndarray,
                    tips: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Floor-space striking capsule ends and its tip for player i at ticks t, the striking part and tip
    taken per action from ``parts`` and ``tips`` (the view's ``strike_part``/``tip``, or a catch's other
    hand, ``strike_other``/``tip_other``)."""
    view = game.players[i].view
    act = b.act[rows, i]
    f = np.clip(t - b.t0[rows, i], 0, b.dur[rows, i])
    sp = parts[act]
    cap = view.caps[act, f, sp]  # (n, 2, 3)
    th = b.th[rows, i]
    cs, sn = np.cos(th), np.sin(th)
    px, py = b.px[rows, i], b.py[rows, i]

    def tf(p: np.ndarray) -> np.ndarray:
        if p.ndim == 3:
            return place3(p, px[:, None], py[:, None], cs[:, None], sn[:, None])
        return place3(p, px, py, cs, sn)

    return tf(cap), tf(tips[act, f]), f


def first_hits(game: Game, b: Batch, rows: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> Hits:
    """The earliest contact on each row within ticks [lo, hi] (inclusive), over all attacker/victim pairs."""
    n = rows.size
    best = Hits(rows, np.full(n, NEVER, np.int64), np.full(n, -1, np.int64), np.full(n, -1, np.int64),
                np.full(n, -1, np.int64), np.zeros(n), np.zeros(n, bool), np.zeros(n, bool))
    players = game.players
    step = K.HIT_STEP
    for i, pi in enumerate(players):
        vi = pi.view
        act = b.act[rows, i]
        sp = vi.strike_part[act]
        cand = (sp >= 0) & ~b.landed[rows, i] & (vi.category[act] == ATTACK)
        if not cand.any():
            continue
        w0 = b.t0[rows, i] + vi.active[act, 0]
        w1 = np.minimum(b.t0[rows, i] + vi.active[act, 1] - 1, b.t0[rows, i] + b.dur[rows, i])
        s0 = np.maximum(lo, w0)
        s1 = np.minimum(hi, w1)
        cand &= s0 <= s1
        for j, pj in enumerate(players):
            if not game.is_enemy(i, j):
                continue
            for slot in (0, 1):  # the striking part, and a catch's other hand
                parts, tips = (vi.strike_part, vi.tip) if slot == 0 else (vi.strike_other, vi.tip_other)
                sel = np.flatnonzero(cand & ~pj.view.downed[b.act[rows, j]] & ((vi.strike_other[act] >= 0) if slot else True))
                if sel.size == 0:
                    continue
                r = rows[sel]
                a0, a1, ws = s0[sel], s1[sel], w0[sel]
                S = int(((a1 - a0).max() + step - 1) // step) + 1
                ks = np.arange(S)
                ticks = np.minimum(a0[:, None] + ks * step, a1[:, None])
                valid = (ks == 0) | (a0[:, None] + (ks - 1) * step < a1[:, None])
                prev = np.maximum(ticks - step, ws[:, None])
                rr = np.repeat(r, S)
                tf = ticks.reshape(-1)
                cap, tip, f = _strike_capsule(b, game, i, rr, tf, parts, tips)
                _, tip_prev, fp = _strike_capsule(b, game, i, rr, prev.reshape(-1), parts, tips)
                r_s = vi.radii[parts[b.act[rr, i]]]
                # broad phase (exact): the striking capsule and the swept tip lie within half their
                # horizontal length of their midpoints; the victim lies within its body extent of its root
                vx, vy, _ = pose2d(b, players, j, tf, rr)
                vext = pj.view.body_extent[b.act[rr, j], np.clip(tf - b.t0[rr, j], 0, b.dur[rr, j])]

                def gap(p: np.ndarray, q: np.ndarray) -> np.ndarray:
                    mx, my = 0.5 * (p[:, 0] + q[:, 0]), 0.5 * (p[:, 1] + q[:, 1])
                    half = 0.5 * np.hypot(q[:, 0] - p[:, 0], q[:, 1] - p[:, 1])
                    return np.hypot(mx - vx, my - vy) - half

                reach = vext + r_s
                need = ((gap(cap[:, 0], cap[:, 1]) < reach) | (gap(tip_prev, tip) < reach)) & valid.reshape(-1)
                nz = np.flatnonzero(need)
                if nz.size == 0:
                    continue
                # test in the victim's action frame: its capsules are gathered as stored, and only the
                # striking part's few points are moved (distances do not change under a rigid motion)
                rz = rr[nz]
                fj = np.clip(tf[nz] - b.t0[rz, j], 0, b.dur[rz, j])
                thj = b.th[rz, j]
                cj, sj, pxj, pyj = np.cos(thj), np.sin(thj), b.px[rz, j], b.py[rz, j]

                def local(p: np.ndarray) -> np.ndarray:
                    """Floor-space points (m, ..., 3) in the victim's action frame."""
                    shape = (-1,) + (1,) * (p.ndim - 2)
                    c_, s_ = cj.reshape(shape), sj.reshape(shape)
                    dx = p[..., 0] - pxj.reshape(shape)
                    dy = p[..., 1] - pyj.reshape(shape)
                    return np.stack([c_ * dx + s_ * dy, -s_ * dx + c_ * dy, p[..., 2]], axis=-1)

                lc = local(cap[nz])          # (m, 2, 3)
                lt, ltp = local(tip[nz]), local(tip_prev[nz])
                reach_p = r_s[nz, None] + pj.view.radii[None, :]  # (m, P)
                # per part, a sphere around each segment bounds the exact distance from below
                mid = pj.view.cap_mid[b.act[rz, j], fj]      # (m, P, 3)
                half = pj.view.cap_half[b.act[rz, j], fj]    # (m, P)

                def close_enough(p: np.ndarray, q: np.ndarray) -> np.ndarray:
                    m = 0.5 * (p + q)
                    d = q - p
                    h = 0.5 * np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])
                    e = mid - m[:, None]
                    lim = reach_p + half + h[:, None]
                    return e[..., 0] * e[..., 0] + e[..., 1] * e[..., 1] + e[..., 2] * e[..., 2] < lim * lim

                near = close_enough(lc[:, 0], lc[:, 1]) | close_enough(ltp, lt)
                mi, pi_ = np.nonzero(near)
                contact_nz = np.zeros(near.shape, bool)
                if mi.size:
                    cap_ij = pj.view.caps[b.act[rz[mi], j], fj[mi], pi_]  # (k, 2, 3): only the parts that may touch
                    e0, e1 = cap_ij[:, 0], cap_ij[:, 1]
                    d = np.minimum(segment_distance(lc[mi, 0], lc[mi, 1], e0, e1), segment_distance(ltp[mi], lt[mi], e0, e1))
                    contact_nz[mi, pi_] = d < reach_p[mi, pi_]
                contact = np.zeros((rr.size, pj.view.radii.size), bool)
                contact[nz] = contact_nz
                contact = contact.reshape(sel.size, S, -1) & valid[:, :, None]
                anyk = contact.any(axis=2)
                has = anyk.any(axis=1)
                if not has.any():
                    continue
                k = np.argmax(anyk, axis=1)
                tick = ticks[np.arange(sel.size), k]
                first = contact[np.arange(sel.size), k]  # (n_sel, P)
                names = pj.view.lib.part_names
                guard = np.array([is_guard(nm) for nm in names])
                blocked = (first & guard[None]).any(axis=1)
                weight = np.where(first, pj.view.part_weight[None, :] + 1.0, 0.0)  # +1: any contact beats none
                part = np.argmax(weight, axis=1)
                flat = np.arange(sel.size) * S + k
                act_i = b.act[rr[flat], i]
                f_now = f[flat]
                speed = np.linalg.norm(tips[act_i, f_now] - tips[act_i, np.maximum(f_now - 1, 0)], axis=1) * K.TICKS_PER_SECOND
                catch = vi.is_catch[act_i]
                better = has & (tick < best.tick[sel])
                idx = sel[better]
                best.tick[idx] = tick[better]
                best.attacker[idx] = i
                best.victim[idx] = j
                best.part[idx] = part[better]
                best.speed[idx] = speed[better]
                best.blocked[idx] = blocked[better] & ~catch[better]
                best.catch[idx] = catch[better]
    return best


RESPONSE_CHAIN = {
    "fall": ("fall", "lose_balance", "stagger", "hit_head", "hit_body"),
    "lose_balance": ("lose_balance", "stagger", "hit_head", "hit_body"),
    "stagger": ("stagger", "lose_balance", "hit_body", "hit_head"),
    "hit_head": ("hit_head", "hit_body", "stagger"),
    "hit_body": ("hit_body", "hit_head", "stagger"),
    "stumble": ("stumble", "fall", "stagger"),
}


_STRONGER = {1: "stagger", 2: "fall"}
"""The response of each ``constants.SEVERITY``'s next level, for a blow to the body or the head."""


def response_tag(view: LibView, part: str, speed: float, catch: bool, reeling: int = 0) -> str | None:
    """What kind of response a blow forces (None: it forces none); ``reeling``: the severity of the
    reaction the victim is in (``LibView.reeling``, 0: none)."""
    if catch:
        want = "stumble"
    elif part == "head":
        want = "fall" if speed >= view.fall_speed else ("lose_balance" if speed >= view.stagger_speed else "hit_head")
    elif part in ("upper_torso", "lower_torso"):
        want = "stagger" if speed >= view.fall_speed else "hit_body"
    else:
        return None
    if reeling and not catch and K.SEVERITY[want] <= reeling:
        want = _STRONGER.get(reeling, "fall")
        if part == "head" and want == "stagger":
            want = "lose_balance"
    for tag in RESPONSE_CHAIN[want]:
        if view.with_tag(tag).size:
            return tag
    return None


def relative_poses(view: LibView, acts: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """Capsules (n, P, 2, 3) of actions' frames relative to the root's floor position and heading then."""
    caps = view.caps[acts, frames]
    r = view.root[acts, frames]
    c, s = np.cos(-r[:, 2])[:, None, None], np.sin(-r[:, 2])[:, None, None]
    du = caps[..., 0] - r[:, 0, None, None]
    dv = caps[..., 1] - r[:, 1, None, None]
    return np.stack([c * du - s * dv, s * du + c * dv, caps[..., 2]], axis=-1)


def nearest_clips(view: LibView, tag: str, poses: np.ndarray) -> np.ndarray:
    """Of the clips tagged ``tag``, the one whose first pose is nearest each pose (n, P, 2, 3), given
    root-relative in the victim's heading frame; ties go to the lower index."""
    clips = view.with_tag(tag)
    first = view.caps[clips, 0]  # (k, P, 2, 3)
    d = ((poses[:, None] - first[None]) ** 2).sum(axis=(2, 3, 4))
    return clips[np.argmin(d, axis=1)]
