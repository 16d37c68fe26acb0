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
That is the search's rule.  The scene, playing the chosen clips out between
decisions, tests a blow's striking part over the whole clip (``performed``):
a touch before the active frames is the blow arriving early, one after them
the strike coming back, which counts as a block, so that every touch of a
fist, foot or blade is recorded and stopped at the surface (``reach``).

The response a blow forces is chosen from its speed and the part hit
(``response_tag``) and, among the library's clips of that kind, the one whose
first pose is nearest the victim's pose (``nearest_clips``).  The scene
refines this with Jakobsen's method (``physics``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import constants as K
from .batch import Batch
from .game import NEVER, Game
from .geometry import place, place3, segment_distance
from .libview import ATTACK, LibView, frame_part_rows, frame_rows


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


def _placed(p: np.ndarray, px: np.ndarray, py: np.ndarray, cs: np.ndarray, sn: np.ndarray) -> np.ndarray:
    """Floor-space points (n, ..., 3) from action-frame points, one placement per row (``place3``)."""
    shape = (-1,) + (1,) * (p.ndim - 2)
    return place3(p, px.reshape(shape), py.reshape(shape), cs.reshape(shape), sn.reshape(shape))


def first_hits(game: Game, b: Batch, rows: np.ndarray, lo: np.ndarray, hi: np.ndarray, *,
               performed: bool = False) -> Hits:
    """The earliest contact on each row within ticks [lo, hi] (inclusive), over all attacker/victim pairs.

    ``performed``: the scene's contact pass over the clips as they play (``Simulation.step_contacts``,
    issue 10 item 2): a blow's striking part (not a catch's hands) meets what it touches over the whole
    clip, not only over its active frames.  The captured active frames are where the blow was meant to
    land, but against a body nearer than the capture's the fist arrives earlier (tight-ring: a hook 11
    cm into a torso at frames 4-9 of its 10-17 active, a jab through a guarding forearm at frame 5 of
    7-14), and a touch nobody records is neither stopped at the surface (``reach``) nor a block.  A
    touch before the active frames is the blow arriving early (a hit or a block as in them); one after
    them is the strike on its way back and counts as a block (no damage, no response: it stops there).
    The search keeps the active frames (its samples are coarser, and it scores the blow as captured)."""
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
        whole = performed & ~vi.is_catch[act]  # the performed clip's contact: over the whole of it
        # the whole clip from its first frame on the active frames' grid (the samples the search takes, and more)
        w0 = b.t0[rows, i] + np.where(whole, vi.active[act, 0] % step, vi.active[act, 0])
        late = b.t0[rows, i] + vi.active[act, 1]  # from here on a touch is the strike coming back
        w1 = np.minimum(np.where(whole, b.t0[rows, i] + b.dur[rows, i], late - 1), b.t0[rows, i] + b.dur[rows, i])
        s0 = np.maximum(lo, w0)
        s1 = np.minimum(hi, w1)
        cand &= s0 <= s1
        for j, pj in enumerate(players):
            if not game.is_enemy(i, j):
                continue
            vj = pj.view
            for slot in (0, 1):  # the striking part, and a catch's other hand
                parts, tips = (vi.strike_part, vi.tip) if slot == 0 else (vi.strike_other, vi.tip_other)
                sel = np.flatnonzero(cand & ~vj.downed[b.act[rows, j]] & ((vi.strike_other[act] >= 0) if slot else True))
                if sel.size == 0:
                    continue
                r = rows[sel]
                a0, a1, ws = s0[sel], s1[sel], w0[sel]
                S = int(((a1 - a0).max() + step - 1) // step) + 1
                ks = np.arange(S)
                ticks = np.minimum(a0[:, None] + ks * step, a1[:, None])
                valid = (ks == 0) | (a0[:, None] + (ks - 1) * step < a1[:, None])
                prev = np.maximum(ticks - step, ws[:, None])
                tf = ticks.reshape(-1)
                # what is the same at every sample of a row is computed once per row and repeated
                ai, ti0, tid, thi = b.act[r, i], b.t0[r, i], b.dur[r, i], b.th[r, i]
                aj, tj0, tjd, thj = b.act[r, j], b.t0[r, j], b.dur[r, j], b.th[r, j]
                ci, si, cj, sj = np.cos(thi), np.sin(thi), np.cos(thj), np.sin(thj)

                def rep(x: np.ndarray) -> np.ndarray:
                    return np.repeat(x, S)

                ai_r, spi_r = rep(ai), rep(parts[ai])
                f = np.minimum(np.maximum(tf - rep(ti0), 0), rep(tid))
                fp = np.minimum(np.maximum(prev.reshape(-1) - rep(ti0), 0), rep(tid))
                ci_r, si_r, pxi_r, pyi_r = rep(ci), rep(si), rep(b.px[r, i]), rep(b.py[r, i])
                # the striking capsule at each sample and its tip then (the tip is the capsule's far end)
                cap = _placed(frame_part_rows(vi.caps, ai_r, f, spi_r), pxi_r, pyi_r, ci_r, si_r)  # (m, 2, 3)
                tip = cap[:, 1]
                tip_prev = _placed(frame_rows(tips, ai_r, fp), pxi_r, pyi_r, ci_r, si_r)
                r_s = np.take(vi.radii, spi_r)
                # broad phase (exact): the striking capsule and the swept tip lie within half their
                # horizontal length of their midpoints; the victim lies within its body extent of its root
                aj_r = rep(aj)
                fj_all = np.minimum(np.maximum(tf - rep(tj0), 0), rep(tjd))
                cj_r, sj_r, pxj_r, pyj_r = rep(cj), rep(sj), rep(b.px[r, j]), rep(b.py[r, j])
                root_j = frame_rows(vj.root, aj_r, fj_all)
                vx, vy = place(root_j[:, 0], root_j[:, 1], pxj_r, pyj_r, cj_r, sj_r)
                vext = frame_rows(vj.body_extent, aj_r, fj_all)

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
                fj = fj_all[nz]
                az = aj_r[nz]
                cz, sz, pxz, pyz = cj_r[nz], sj_r[nz], pxj_r[nz], pyj_r[nz]

                def local(p: np.ndarray) -> np.ndarray:
                    """Floor-space points (m, ..., 3) in the victim's action frame."""
                    shape = (-1,) + (1,) * (p.ndim - 2)
                    c_, s_ = cz.reshape(shape), sz.reshape(shape)
                    dx = p[..., 0] - pxz.reshape(shape)
                    dy = p[..., 1] - pyz.reshape(shape)
                    return np.stack([c_ * dx + s_ * dy, -s_ * dx + c_ * dy, p[..., 2]], axis=-1)

                lc = local(cap[nz])          # (m, 2, 3)
                lt, ltp = local(tip[nz]), local(tip_prev[nz])
                reach_p = r_s[nz, None] + vj.radii[None, :]  # (m, P)
                # per part, a sphere around each segment bounds the exact distance from below
                mid = frame_rows(vj.cap_mid, az, fj)      # (m, P, 3)
                half = frame_rows(vj.cap_half, az, fj)    # (m, P)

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
                    cap_ij = frame_part_rows(vj.caps, az[mi], fj[mi], pi_)  # (k, 2, 3): only the parts that may touch
                    e0, e1 = cap_ij[:, 0], cap_ij[:, 1]
                    d = np.minimum(segment_distance(lc[mi, 0], lc[mi, 1], e0, e1), segment_distance(ltp[mi], lt[mi], e0, e1))
                    contact_nz[mi, pi_] = d < reach_p[mi, pi_]
                contact = np.zeros((tf.size, vj.radii.size), bool)
                contact[nz] = contact_nz
                contact = contact.reshape(sel.size, S, -1) & valid[:, :, None]
                anyk = contact.any(axis=2)
                has = anyk.any(axis=1)
                if not has.any():
                    continue
                k = np.argmax(anyk, axis=1)
                tick = ticks[np.arange(sel.size), k]
                first = contact[np.arange(sel.size), k]  # (n_sel, P)
                blocked = (first & _guard_parts(vj)[None]).any(axis=1)
                weight = np.where(first, vj.part_weight[None, :] + 1.0, 0.0)  # +1: any contact beats none
                part = np.argmax(weight, axis=1)
                flat = np.arange(sel.size) * S + k
                f_now = f[flat]
                speed = np.linalg.norm(tips[ai, f_now] - tips[ai, np.maximum(f_now - 1, 0)], axis=1) * K.TICKS_PER_SECOND
                catch = vi.is_catch[ai]
                better = has & (tick < best.tick[sel])
                idx = sel[better]
                best.tick[idx] = tick[better]
                best.attacker[idx] = i
                best.victim[idx] = j
                best.part[idx] = part[better]
                best.speed[idx] = speed[better]
                back = tick >= late[sel]  # the strike on its way back (only where ``performed``)
                best.blocked[idx] = (blocked[better] | back[better]) & ~catch[better]
                best.catch[idx] = catch[better]
    return best


def _guard_parts(view: LibView) -> np.ndarray:
    """(P,) the parts whose touch is a block (``is_guard``), built once per view."""
    if "_guard_parts" not in view.__dict__:
        view.__dict__["_guard_parts"] = np.array([is_guard(nm) for nm in view.lib.part_names])
    return view.__dict__["_guard_parts"]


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
