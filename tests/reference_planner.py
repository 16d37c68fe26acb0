"""The reference planner: the paper's game tree written plainly, one node at a time.

Recursive, scalar, no batching: every rule of ``docs/planner.md`` spelled out
so that the fast planner (``runtime.planner.search``) can be checked against
it action for action and score for score on small scenes.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from runtime.planner import constants as K
from runtime.planner.contact import RESPONSE_CHAIN, is_guard
from runtime.planner.game import NEVER, Game
from runtime.planner.libview import ATTACK, DEFENCE
from runtime.motion.vocabulary import SHORT_RANGE_ATTACKS


def wrap(a: float) -> float:
    return math.pi - ((math.pi - a) % (2.0 * math.pi))


def seg_dist(p1, q1, p2, q2) -> float:  # type: ignore[no-untyped-def]
    """Closest distance between two 3D segments (Ericson, Real-Time Collision Detection 5.1.9)."""
    d1 = [q1[i] - p1[i] for i in range(3)]
    d2 = [q2[i] - p2[i] for i in range(3)]
    r = [p1[i] - p2[i] for i in range(3)]

    def dot(u, v):  # type: ignore[no-untyped-def]
        return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]

    a, e, f = dot(d1, d1), dot(d2, d2), dot(d2, r)
    eps = 1e-12
    if a <= eps and e <= eps:
        s = t = 0.0
    elif a <= eps:
        s, t = 0.0, min(max(f / e, 0.0), 1.0)
    else:
        c = dot(d1, r)
        if e <= eps:
            t, s = 0.0, min(max(-c / a, 0.0), 1.0)
        else:
            b = dot(d1, d2)
            denom = a * e - b * b
            s = min(max((b * f - c * e) / denom, 0.0), 1.0) if denom > eps else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t, s = 0.0, min(max(-c / a, 0.0), 1.0)
            elif t > 1.0:
                t, s = 1.0, min(max((b - c) / a, 0.0), 1.0)
    c1 = [p1[i] + d1[i] * s for i in range(3)]
    c2 = [p2[i] + d2[i] * t for i in range(3)]
    w = [c1[i] - c2[i] for i in range(3)]
    return math.sqrt(dot(w, w))


@dataclass
class P:
    act: int
    t0: int
    dur: int
    px: float
    py: float
    th: float
    open: bool = False
    forced: bool = False
    cause: int = -1
    landed: bool = False
    dealt: float = 0.0
    taken: float = 0.0
    caught: float = 0.0
    escaped: float = 0.0
    pre_comp: float = 0.0
    pre_coop: float = 0.0
    ck: int = 0
    arrived: bool = False
    req_done: bool = False
    hist: list[int] = field(default_factory=list)


@dataclass
class Node:
    ps: list[P]
    s_comp: float = 0.0
    s_coop: float = 0.0


class Reference:
    def __init__(self, game: Game) -> None:
        self.g = game
        self.pl = game.players
        self.nodes = 0
        self.before = 0
        self.after = 0

    # ---- poses -----------------------------------------------------------
    def frame(self, s: P, t: int) -> int:
        return min(max(t - s.t0, 0), s.dur)

    def pose(self, c: int, s: P, t: int) -> tuple[float, float, float]:
        u, v, phi = (float(x) for x in self.pl[c].view.root[s.act, self.frame(s, t)])
        cs, sn = math.cos(s.th), math.sin(s.th)
        return s.px + cs * u - sn * v, s.py + sn * u + cs * v, wrap(s.th + phi)

    def point(self, s: P, p) -> tuple[float, float, float]:  # type: ignore[no-untyped-def]
        cs, sn = math.cos(s.th), math.sin(s.th)
        return (s.px + cs * float(p[0]) - sn * float(p[1]), s.py + sn * float(p[0]) + cs * float(p[1]), float(p[2]))

    def caps(self, c: int, s: P, t: int, parts=None):  # type: ignore[no-untyped-def]
        view = self.pl[c].view
        f = self.frame(s, t)
        idx = range(len(view.radii)) if parts is None else parts
        return [(int(k), self.point(s, view.caps[s.act, f, k, 0]), self.point(s, view.caps[s.act, f, k, 1])) for k in idx]

    # ---- edges -----------------------------------------------------------
    def close(self, n: Node, c: int, t: int) -> None:
        s = n.ps[c]
        if not s.open:
            return
        p = self.pl[c]
        x, y, h = self.pose(c, s, t)
        f_comp = 0.0
        for o in p.opponents:
            ox, oy, _ = self.pose(o, n.ps[o], t)
            dx, dy = ox - x, oy - y
            r = math.sqrt(dx * dx + dy * dy)
            q = wrap(math.atan2(dy, dx) - h)
            gap = r - p.comp.r_d
            if p.role == "flees":
                gap = min(gap, 0.0)
            f_comp = f_comp - (p.comp.w_q * (q - math.radians(p.comp.q_d)) ** 2 + p.comp.w_r * gap ** 2)
        w_b = p.comp.w_b_short if p.view.base[s.act] in SHORT_RANGE_ATTACKS else p.comp.w_b_long
        f_comp = f_comp + (w_b * s.dealt - p.comp.w_d * s.taken)
        f_comp = f_comp + (p.comp.w_catch * s.caught - p.comp.w_caught * s.escaped)
        f_comp = f_comp + s.pre_comp
        f_coop = s.pre_coop
        if s.ck < len(p.path_xy):
            tx, ty = (float(v) for v in p.path_xy[s.ck])
            ex, ey = tx - x, ty - y
            d2 = ex * ex + ey * ey
            f_coop = f_coop - p.coop.w_p * d2
            if p.coop.w_q:
                gq = wrap(h - math.atan2(ey, ex))
                f_coop = f_coop - p.coop.w_q * gq * gq
            arrived = s.arrived or d2 <= K.CHECKPOINT_RADIUS ** 2
            due = int(p.path_t[s.ck])
            grace = int(K.REQUIRED_GRACE * K.TICKS_PER_SECOND)
            ok = (due < 0 or t >= due) and (not p.path_needs[s.ck] or s.req_done or t >= max(due, 0) + grace)
            if arrived and ok:
                s.ck += 1
                s.arrived = False
                s.req_done = False
            else:
                s.arrived = arrived
        if self.g.folded:
            n.s_comp = n.s_comp + p.side * (f_comp + f_coop)
        else:
            n.s_comp = n.s_comp + p.side * f_comp
            n.s_coop = n.s_coop + f_coop
        s.open = False
        s.dealt = s.taken = s.caught = s.escaped = s.pre_comp = s.pre_coop = 0.0

    def start(self, n: Node, c: int, a: int, t: int, forced: bool = False, cause: int = -1) -> None:
        s = n.ps[c]
        p = self.pl[c]
        view = p.view
        x, y, h = self.pose(c, s, t)
        s.act, s.t0, s.dur, s.px, s.py, s.th = a, t, int(view.dur[a]), x, y, h
        s.open, s.forced, s.cause, s.landed = True, forced, cause, False
        pre = 0.0
        if p.comp.w_s:
            for o in p.opponents:
                oa = n.ps[o].act
                if view.category[a] == DEFENCE and self.pl[o].view.category[oa] == ATTACK and self.pl[o].view is view:
                    pre = pre + p.comp.w_s * float(view.table[a, oa])
                else:
                    pre = pre + 0.0
        if p.comp.w_repeat:
            key = view.repeat_key
            pre = pre - p.comp.w_repeat * sum(1 for k in s.hist[-K.RECENT_ACTIONS:] if key[k] == key[a])
        s.hist = (s.hist + [a])[-K.RECENT_ACTIONS:]
        s.pre_comp = pre
        coop = 0.0
        if p.rules and p.coop.w_a:
            for rule in p.rules:
                ok = bool(rule.mask[a]) and rule.start <= t < rule.end
                if rule.at is not None:
                    ok = ok and (x - rule.at[0]) ** 2 + (y - rule.at[1]) ** 2 <= rule.radius ** 2
                if rule.by != -1:
                    ok = ok and rule.by >= 0 and forced and cause == rule.by
                if rule.cause_mask is not None and rule.by >= 0:
                    ok = ok and bool(rule.cause_mask[n.ps[rule.by].act])
                if rule.after is not None:
                    w_ = n.ps[rule.after[0]]
                    ok = ok and (w_.ck > rule.after[1] or (w_.ck == rule.after[1] and w_.arrived))
                elif not rule.after_static:
                    ok = False
                w = p.coop.w_a
                if rule.sign > 0:  # kept later in the tree, worth less; a broken must-not costs it all
                    secs = (t - self.g.time) / K.TICKS_PER_SECOND
                    w = p.coop.w_a * max(1.0 - K.REQUIREMENT_DISCOUNT * secs, K.REQUIREMENT_DISCOUNT_FLOOR)
                coop = coop + (rule.sign * w if ok else 0.0)
        if len(p.path_needs) and s.arrived:
            k = min(s.ck, len(p.path_needs) - 1)
            if p.path_needs[k]:
                for rule in p.rules:
                    if rule.sign > 0 and rule.at is not None and rule.mask[a]:
                        if math.hypot(p.path_xy[k, 0] - rule.at[0], p.path_xy[k, 1] - rule.at[1]) < 1e-6:
                            s.req_done = True
        s.pre_coop = coop

    # ---- blows -----------------------------------------------------------
    def first_hit(self, n: Node, lo: int, hi: int):  # type: ignore[no-untyped-def]
        best = None
        step = K.HIT_STEP
        for i, pi in enumerate(self.pl):
            s = n.ps[i]
            vi = pi.view
            sp = int(vi.strike_part[s.act])
            if sp < 0 or s.landed or vi.category[s.act] != ATTACK:
                continue
            w0 = s.t0 + int(vi.active[s.act, 0])
            w1 = min(s.t0 + int(vi.active[s.act, 1]) - 1, s.t0 + s.dur)
            a0, a1 = max(lo, w0), min(hi, w1)
            if a0 > a1:
                continue
            for j, pj in enumerate(self.pl):
                if not self.g.is_enemy(i, j) or pj.view.base[n.ps[j].act] in K.DOWNED:
                    continue
                ticks = []
                k = 0
                while True:
                    t = min(a0 + k * step, a1)
                    ticks.append(t)
                    if a0 + k * step >= a1:
                        break
                    k += 1
                for t in ticks:
                    if best is not None and t >= best[0]:
                        break
                    f = self.frame(s, t)
                    fp = self.frame(s, max(t - step, w0))
                    c0 = self.point(s, vi.caps[s.act, f, sp, 0])
                    c1 = self.point(s, vi.caps[s.act, f, sp, 1])
                    tip = self.point(s, vi.tip[s.act, f])
                    tipp = self.point(s, vi.tip[s.act, fp])
                    contacts = []
                    for k2, e0, e1 in self.caps(j, n.ps[j], t):
                        d = min(seg_dist(c0, c1, e0, e1), seg_dist(tipp, tip, e0, e1))
                        if d < float(vi.radii[sp]) + float(pj.view.radii[k2]):
                            contacts.append(k2)
                    if contacts:
                        names = pj.view.lib.part_names
                        catch = bool(vi.is_catch[s.act])
                        blocked = any(is_guard(names[k2]) for k2 in contacts) and not catch
                        part = max(contacts, key=lambda k2: (float(pj.view.part_weight[k2]), -k2))
                        v = np.linalg.norm(vi.tip[s.act, f] - vi.tip[s.act, max(f - 1, 0)]) * K.TICKS_PER_SECOND
                        best = (t, i, j, part, float(v), blocked, catch)
                        break
        return best

    def response(self, j: int, part: int, speed: float, catch: bool, reeling: int = 0) -> str | None:
        view = self.pl[j].view
        name = view.lib.part_names[part]
        if catch:
            want = "stumble"
        elif name == "head":
            want = "fall" if speed >= view.fall_speed else ("lose_balance" if speed >= view.stagger_speed else "hit_head")
        elif name in ("upper_torso", "lower_torso"):
            want = "stagger" if speed >= view.fall_speed else "hit_body"
        else:
            return None
        if reeling and not catch:
            if K.SEVERITY[want] <= reeling:
                want = "stagger" if reeling == 1 else "fall"
                if name == "head" and want == "stagger":
                    want = "lose_balance"
        for tag in RESPONSE_CHAIN[want]:
            if any(tag in tg for tg in view.tags):
                return tag
        return None

    def clip(self, j: int, tag: str, s: P, t: int) -> int:
        view = self.pl[j].view
        f = self.frame(s, t)
        u, v, phi = (float(x) for x in view.root[s.act, f])
        cs, sn = math.cos(-phi), math.sin(-phi)
        cur = view.caps[s.act, f]
        best, best_d = -1, math.inf
        for a in range(view.count):
            if tag not in view.tags[a]:
                continue
            d = 0.0
            first = view.caps[a, 0]
            for k in range(cur.shape[0]):
                for e in range(2):
                    du, dv = float(cur[k, e, 0]) - u, float(cur[k, e, 1]) - v
                    rel = (cs * du - sn * dv, sn * du + cs * dv, float(cur[k, e, 2]))
                    d += sum((float(first[k, e, i]) - rel[i]) ** 2 for i in range(3))
            if d < best_d:
                best, best_d = a, d
        return best

    def hit(self, n: Node, h, respond: bool) -> None:  # type: ignore[no-untyped-def]
        t, i, j, part, speed, blocked, catch = h
        w = float(self.pl[j].view.part_weight[part])
        dmg = 0.0 if (blocked or catch) else speed / K.VELOCITY_NORMALISER * w
        si, sj = n.ps[i], n.ps[j]
        si.landed = True
        si.dealt += dmg
        si.caught += float(catch)
        sj.taken += dmg
        sj.escaped += float(catch)
        reeling = int(self.pl[j].view.reeling[sj.act])
        tag = None if blocked else self.response(j, part, speed, catch, reeling)
        if tag is None:
            return
        self.close(n, j, t)
        sj.landed = True
        if not respond:
            sj.dur = min(t - sj.t0, sj.dur)
            return
        self.start(n, j, self.clip(j, tag, sj, t), t, forced=True, cause=i)

    def advance(self, n: Node, lo: int) -> None:
        while True:
            hi = min(s.t0 + s.dur for s in n.ps)
            h = self.first_hit(n, lo, hi)
            if h is None:
                return
            self.hit(n, h, respond=True)
            lo = h[0]

    def closure(self, n: Node) -> tuple[float, float]:
        n = copy.deepcopy(n)
        lo = min(s.t0 + s.dur for s in n.ps) + 1
        while True:
            ends = [s.t0 + s.dur if s.open else NEVER for s in n.ps]
            hi = min(ends)
            if hi >= NEVER:
                g = self.guidance(n)
                if self.g.folded:
                    return n.s_comp + g, n.s_coop
                return n.s_comp, n.s_coop + g
            h = self.first_hit(n, lo, hi)
            if h is not None:
                self.hit(n, h, respond=False)
                lo = h[0]
                continue
            for c, s in enumerate(n.ps):
                if s.open and ends[c] == hi:
                    self.close(n, c, hi)
            lo = hi + 1

    # ---- the leaf estimate of requirements beyond the tree (runtime.planner.guidance) -------------
    def root_state(self, c: int) -> P:
        st = self.g.root[c]
        view = self.pl[c].view
        return P(st.action, st.start, 0 if st.zero_length else int(view.dur[st.action]), st.x, st.y, st.heading)

    def behind(self, actor: int, sa: P, target: int, st: P, t: int) -> tuple[float, float]:
        """How far the actor stands beyond its reach of the target at tick t, and its heading off it."""
        xa, ya, ha = self.pose(actor, sa, t)
        xv, yv, _ = self.pose(target, st, t)
        r = math.hypot(xv - xa, yv - ya)
        q = wrap(math.atan2(yv - ya, xv - xa) - ha)
        return max(r - self.pl[actor].view.attack_range * K.GUIDE_REACH_SHARE, 0.0), q

    def window(self, c: int) -> int:
        """The last check point player c's estimate counts: every timed one due within GUIDE_PATH_HORIZON of
        the root, at least the first timed one from the root's current point (-1: none)."""
        p = self.pl[c]
        timed = [j for j in range(self.g.root[c].checkpoint, len(p.path_t)) if p.path_t[j] >= 0]
        if not timed:
            return -1
        soon = [j for j in timed if p.path_t[j] <= self.g.time + K.GUIDE_PATH_HORIZON * K.TICKS_PER_SECOND]
        return max(timed[0], soon[-1] if soon else timed[0])

    def lateness(self, n: Node) -> float:
        """Timed check points at a leaf: -w_p * GUIDE_PATH_SHARE * sum_j (GUIDE_PATH_SPEED * seconds late_j)^2
        over the timed check points from the current one to the window's last, walking the path at
        GUIDE_PATH_SPEED from the pose and the tick its last action ends, waiting at each until its time."""
        total = 0.0
        v = K.GUIDE_PATH_SPEED
        for c, p in enumerate(self.pl):
            s = n.ps[c]
            if not len(p.path_xy) or not p.coop.w_p:
                continue
            last = self.window(c)
            if last < 0 or s.ck > last:
                continue
            t_end = s.t0 + s.dur
            x, y, _ = self.pose(c, s, t_end)
            clock = t_end / K.TICKS_PER_SECOND + (K.GUIDE_GET_UP if "fall" in p.view.tags[s.act] else 0.0)
            cost = 0.0
            lead = K.GUIDE_PATH_LEAD if p.role == "fights" and p.opponents else 0.0
            for j in range(s.ck, last + 1):
                if j == s.ck:
                    d = 0.0 if s.arrived else max(math.hypot(float(p.path_xy[j, 0]) - x, float(p.path_xy[j, 1]) - y)
                                                  - K.CHECKPOINT_RADIUS, 0.0)
                else:
                    d = math.hypot(float(p.path_xy[j, 0] - p.path_xy[j - 1, 0]), float(p.path_xy[j, 1] - p.path_xy[j - 1, 1]))
                clock += d / v
                if p.path_t[j] >= 0:
                    due = int(p.path_t[j]) / K.TICKS_PER_SECOND
                    if not (j == s.ck and s.arrived):  # arrived there: kept, whatever it does
                        cost += max(clock - (due - lead), 0.0) ** 2
                    clock = max(clock, due)
            pen = p.coop.w_p * K.GUIDE_PATH_SHARE * v * v * cost
            total -= p.side * pen if self.g.folded else pen
        return total

    def arrival(self, c: int, s: P, at: tuple[float, float], room: float) -> float:
        """Seconds on the leaf's clock before player c could stand within ``room`` of ``at``, walking at
        GUIDE_PATH_SPEED from where and when its last action ends (plus GUIDE_GET_UP lying after a fall)."""
        t_end = s.t0 + s.dur
        x, y, _ = self.pose(c, s, t_end)
        lying = K.GUIDE_GET_UP if "fall" in self.pl[c].view.tags[s.act] else 0.0
        return t_end / K.TICKS_PER_SECOND + lying + max(math.hypot(x - at[0], y - at[1]) - room, 0.0) / K.GUIDE_PATH_SPEED

    def guidance(self, n: Node) -> float:
        """At a closed leaf: w_a * GUIDE_SHARE * urgency * readiness over the positive requirements on a
        reaction or an attack, not kept on the line and still open (docs/planner.md)."""
        now = self.g.time
        t_leaf = max(s.t0 + s.dur for s in n.ps)
        total = self.lateness(n)
        for v, pv in enumerate(self.pl):
            if not pv.coop.w_a:
                continue
            view = pv.view
            for rule in pv.rules:
                if rule.sign <= 0 or rule.end <= now:
                    continue
                reacts = any(rule.mask[a] and view.lib.actions[a].category == "reaction" for a in range(view.count))
                attacks = any(rule.mask[a] and view.category[a] == ATTACK for a in range(view.count))
                def closest(c: int) -> int:  # the opponent nearest at the root (the first on ties)
                    x, y, _ = self.pose(c, self.root_state(c), self.g.root[c].start)
                    best, bd = -1, math.inf
                    for o in pv.opponents:
                        ox, oy, _ = self.pose(o, self.root_state(o), self.g.root[o].start)
                        if math.hypot(ox - x, oy - y) < bd:
                            best, bd = o, math.hypot(ox - x, oy - y)
                    return best
                if reacts:
                    actor = -1 if rule.by == -2 else (rule.by if rule.by >= 0 else closest(v))
                    target = v
                elif attacks:
                    actor, target = v, closest(v)
                else:
                    continue
                if actor < 0 or target < 0:
                    continue
                g0, _ = self.behind(actor, self.root_state(actor), target, self.root_state(target), now)
                left = max(rule.start - now, 0) / K.TICKS_PER_SECOND
                urgency = min(max(1.0 - (left - (g0 / K.GUIDE_SPEED + K.GUIDE_SETUP)) / K.GUIDE_RAMP, 0.0), 1.0)
                if urgency <= 0.0:
                    continue
                so = n.ps[v]
                kept = bool(rule.mask[so.act]) and rule.start <= so.t0 < rule.end and (rule.by < 0 or so.cause == rule.by)
                if kept or t_leaf >= rule.end:
                    continue
                if rule.after is not None:
                    w_ = n.ps[rule.after[0]]
                    if w_.ck < rule.after[1] or (w_.ck == rule.after[1] and not w_.arrived and rule.at is None):
                        continue
                elif not rule.after_static:
                    continue
                sa, st = n.ps[actor], n.ps[target]
                share = pv.coop.w_a * K.GUIDE_SHARE * urgency
                if reacts and rule.at is not None and K.GUIDE_PLACE_SHARE:
                    eta = max(max(self.arrival(target, st, rule.at, max(rule.radius - K.GUIDE_PLACE_MARGIN, 0.0)),
                                  self.arrival(actor, sa, rule.at, self.pl[actor].view.attack_range * K.GUIDE_REACH_SHARE))
                              - max(rule.start, now) / K.TICKS_PER_SECOND, 0.0)
                    total -= (pv.side if self.g.folded else 1) * share * K.GUIDE_PLACE_SHARE * eta
                gap, q = self.behind(actor, sa, target, st, t_leaf)
                if rule.at is not None:
                    xv, yv, _ = self.pose(v, so, t_leaf)
                    gap = max(gap, math.hypot(xv - rule.at[0], yv - rule.at[1]) - rule.radius)
                if t_leaf + gap / K.GUIDE_SPEED * K.TICKS_PER_SECOND >= rule.end:
                    continue  # cannot be reached in time
                va = self.pl[actor].view
                if va.base[sa.act] in K.DOWNED or va.reeling[sa.act] > 0:
                    continue  # the one who must act is out of it
                if reacts and self.pl[target].view.base[st.act] in K.DOWNED and st.t0 + st.dur > rule.start:
                    continue  # down across the window's start: the knock-down came too early
                ready = 1.0 / (1.0 + (gap / K.GUIDE_GAP_SCALE) ** 2) * math.cos(q / 2) ** 2
                share = pv.coop.w_a * K.GUIDE_SHARE * urgency * ready
                total += pv.side * share if self.g.folded else share
        return total

    # ---- pruning ---------------------------------------------------------
    def verdicts(self, n: Node, c: int, T: int) -> dict[str, bool]:
        p = self.pl[c]
        s = n.ps[c]
        view = p.view
        cat = view.category[s.act]
        te = T + s.dur
        out = {"range": True, "logic": True, "facing": True}
        if p.opponents:
            x, y, _ = self.pose(c, s, T)
            xe, ye, he = self.pose(c, s, te)
            r_min, attacking, best_e, ang = math.inf, False, math.inf, 0.0
            ta = T + int(view.active[s.act, 0])
            best_a, aim_off = math.inf, 0.0
            for o in p.opponents:
                so = n.ps[o]
                ox, oy, _ = self.pose(o, so, T)
                r_min = min(r_min, math.sqrt((ox - x) ** 2 + (oy - y) ** 2))
                ov = self.pl[o].view
                attacking = attacking or (ov.category[so.act] == ATTACK and T < so.t0 + int(ov.active[so.act, 1]))
                oxe, oye, _ = self.pose(o, so, te)
                de = math.sqrt((oxe - xe) ** 2 + (oye - ye) ** 2)
                if de < best_e:
                    best_e, ang = de, abs(wrap(math.atan2(oye - ye, oxe - xe) - he))
                oxa, oya, _ = self.pose(o, so, ta)
                da = math.sqrt((oxa - s.px) ** 2 + (oya - s.py) ** 2)
                if da < best_a:
                    bear = wrap(math.atan2(oya - s.py, oxa - s.px) - s.th)
                    best_a, aim_off = da, max(float(view.aim[s.act, 0]) - bear, bear - float(view.aim[s.act, 1]), 0.0)
            reach = view.attack_range
            info = view.lib.actions[s.act]
            if info.attack is not None:
                reach = max(reach, info.attack.reach)
            out["range"] = not (cat == ATTACK and r_min > reach) and not (cat == DEFENCE and r_min > view.defence_range)
            out["logic"] = not (cat == DEFENCE and not attacking)
            if p.role == "flees":
                out["logic"] = out["logic"] and cat != ATTACK
            else:
                aimed = cat != ATTACK or aim_off <= math.radians(K.AIM_MARGIN_DEG)
                out["facing"] = ang <= math.radians(K.FACING_LIMIT_DEG) and aimed
        depths = []
        walled = []
        step = K.PENETRATION_STEP
        k = 1
        while True:
            t = min(T + k * step, te)
            depths.append(self.penetration_depth(n, c, t))
            walled.append(self.in_prop(n, c, t))
            if T + k * step >= te:
                break
            k += 1
        out["penetration_depth"] = max(depths)
        out["props"] = not any(walled)
        out["props_last"] = not walled[-1]
        return out

    def in_prop(self, n: Node, c: int, t: int) -> bool:
        """Any capsule of c (its ends and its middle, grown by its radius) deeper than PROP_CONTACT_DEPTH
        inside a standing prop's box (on the floor, its height or unbounded)."""
        radii = self.pl[c].view.radii
        heights = self.g.prop_heights or [math.inf] * len(self.g.standing_props)
        for (cx, cy, hl, hw, hd), height in zip(self.g.standing_props, heights):
            for k, a0, a1 in self.caps(c, n.ps[c], t):
                r = float(radii[k])
                for q in (a0, a1, [(a0[i] + a1[i]) / 2 for i in range(3)]):
                    du = (q[0] - cx) * math.cos(hd) + (q[1] - cy) * math.sin(hd)
                    dv = -(q[0] - cx) * math.sin(hd) + (q[1] - cy) * math.cos(hd)
                    inside = min(hl + r - abs(du), hw + r - abs(dv), height + r - q[2])
                    if inside > K.PROP_CONTACT_DEPTH:
                        return True
        return False

    def striking_parts(self, i: int, s: P, t: int) -> set[int]:
        """Parts of player i exempt at tick t when facing an opponent: an attack's striking part (and a
        grab's other hand), with the forearm or shin behind a hand or a foot, once its active frames began
        (a blow's upper arm and thigh stay solid, a grab's do not: ``pruning.striking``)."""
        v = self.pl[i].view
        if v.category[s.act] != ATTACK or t - s.t0 < int(v.active[s.act, 0]):
            return set()
        names = list(v.lib.part_names)
        out: set[int] = set()
        for k in (int(v.strike_part[s.act]), int(v.strike_other[s.act])):
            if k < 0:
                continue
            out.add(k)
            upper = bool(v.is_catch[s.act])  # a blow's upper arm or thigh stays solid, a grab's does not
            for tip, chain in (("_hand", ("_upper_arm", "_lower_arm") if upper else ("_lower_arm",)),
                               ("_foot", ("_thigh", "_shin") if upper else ("_shin",))):
                side = names[k][: -len(tip)]
                if names[k].endswith(tip) and side in ("left", "right"):
                    out.update(names.index(side + x) for x in chain if side + x in names)
        return out

    def obstacle_caps(self, ob, t: int):  # type: ignore[no-untyped-def]
        """An obstacle's capsules at tick t: its committed action placed, held at its end, offset."""
        f = min(max(t - ob.start, 0), ob.duration)
        dx = dy = 0.0
        if ob.offset is not None:
            o = ob.offset[min(max(t - ob.start, 0), len(ob.offset) - 1)]
            dx, dy = float(o[0]), float(o[1])
        c, s = math.cos(ob.heading), math.sin(ob.heading)
        out = []
        for k in range(len(ob.view.radii)):
            ends = []
            for e in (0, 1):
                u, v, z = (float(q) for q in ob.view.caps[ob.action, f, k, e])
                ends.append([ob.x + dx + c * u - s * v, ob.y + dy + s * u + c * v, z])
            out.append((k, ends[0], ends[1]))
        return out

    def penetration_depth(self, n: Node, c: int, t: int) -> float:
        """The deepest overlap (metres) of any of c's capsules with any capsule of any other player or
        obstacle at tick t, counted only deeper than TOUCH_DEPTH (else 0); between opponents the parts
        that strike are skipped on both sides.  A root in a standing prop counts PROP_ROOT_DEPTH."""
        pv = self.pl[c].view
        mine = self.caps(c, n.ps[c], t)
        others = []
        for o in range(len(self.pl)):
            if o == c:
                continue
            skip_mine: set[int] = set()
            skip_theirs: set[int] = set()
            if self.g.is_enemy(c, o):  # no blow lands on a downed body: nothing strikes into one
                if not self.pl[o].view.downed[n.ps[o].act]:
                    skip_mine = self.striking_parts(c, n.ps[c], t)
                if not pv.downed[n.ps[c].act]:
                    skip_theirs = self.striking_parts(o, n.ps[o], t)
            others.append((self.pl[o].view.radii, self.caps(o, n.ps[o], t), skip_mine, skip_theirs))
        for ob in getattr(self.g, "obstacles", ()):
            others.append((ob.view.radii, self.obstacle_caps(ob, t), set(), set()))
        deepest = 0.0
        for radii, theirs, skip_mine, skip_theirs in others:
            for ka, a0, a1 in mine:
                if ka in skip_mine:
                    continue
                for kb, b0, b1 in theirs:
                    if kb in skip_theirs:
                        continue
                    d = float(pv.radii[ka]) + float(radii[kb]) - seg_dist(a0, a1, b0, b1)
                    if d > K.TOUCH_DEPTH:
                        deepest = max(deepest, d)
        x, y, _ = self.pose(c, n.ps[c], t)
        for cx, cy, hl, hw, hd in self.g.standing_props:
            du = (x - cx) * math.cos(hd) + (y - cy) * math.sin(hd)
            dv = -(x - cx) * math.sin(hd) + (y - cy) * math.cos(hd)
            if abs(du) < hl + 0.25 and abs(dv) < hw + 0.25:
                deepest = K.PROP_ROOT_DEPTH
        return deepest

    # ---- the tree --------------------------------------------------------
    def value(self, n: Node, remaining: int, fine: int = 1 << 30) -> tuple[float, float, int, list]:
        if remaining == 0:
            sc, so = self.closure(n)
            return sc, so, -1, []
        ends = [s.t0 + s.dur for s in n.ps]
        T = min(ends)
        c = ends.index(T)
        n = copy.deepcopy(n)
        self.close(n, c, T)
        view = self.pl[c].view
        s = n.ps[c]
        node = int(view.start_node[s.act]) if s.dur == 0 else int(view.end_node[s.act])
        if fine >= 1:
            cands = [a for a in range(view.count) if view.start_node[a] == node and view.choosable[a]
                     and view.variant_of[a] == a]
        else:  # beyond the first plies: one clip per kind (same tags and nodes), the median-length one
            from runtime.planner.libview import KIND_REACH

            kinds: dict = {}
            for a in range(view.count):
                if view.start_node[a] == node and view.choosable[a]:
                    info = view.lib.actions[a]
                    reach = None if info.attack is None else int(round(info.attack.reach / KIND_REACH))
                    kinds.setdefault((int(view.end_node[a]), view.tags[a], reach), []).append(a)
            cands = []
            for members in kinds.values():
                med = float(np.median([view.dur[m] + 1 for m in members]))
                cands.append(min(members, key=lambda m: (abs(float(view.dur[m] + 1) - med), m)))
            cands.sort()
        children = []
        for a in cands:
            ch = copy.deepcopy(n)
            self.start(ch, c, a, T)
            children.append((a, ch, self.verdicts(ch, c, T)))
        keep = list(range(len(children)))
        # the solid rule: those that pass, else the least deep and those within TOUCH_SLACK of it
        if children:
            least = min(children[k][2]["penetration_depth"] for k in keep)
            keep = [k for k in keep if children[k][2]["penetration_depth"] <= (least + K.TOUCH_SLACK if least > 0 else 0.0)]
        for rule, fb in (("props", "props_last"), ("facing", None), ("range", None), ("logic", None)):
            passed = [k for k in keep if children[k][2][rule]]
            if passed:
                keep = passed
            elif fb is not None:
                passed = [k for k in keep if children[k][2][fb]]
                if passed:
                    keep = passed
        self.before += len(children)
        self.after += len(keep)
        if not children:
            sc, so = self.closure(n)
            return sc, so, -1, []
        best = None
        scored = []
        for k in keep:
            a, ch, _ = children[k]
            self.nodes += 1
            self.advance(ch, T + 1)
            sc, so, _, _ = self.value(ch, remaining - 1, fine - 1)
            scored.append((a, sc, so))
            key = sc + so if self.pl[c].side > 0 else so - sc
            if best is None or key > best[0]:
                best = (key, sc, so, a)
        assert best is not None
        return best[1], best[2], best[3], scored


def reference_search(game: Game, depth: int, *, exact: bool = False) -> tuple[int, float, float, list, Reference]:
    ref = Reference(game)
    ps = []
    for c, st in enumerate(game.root):
        view = game.players[c].view
        ps.append(P(st.action, st.start, 0 if st.zero_length else int(view.dur[st.action]), st.x, st.y, st.heading,
                    forced=st.forced, cause=st.cause, landed=st.landed, ck=st.checkpoint, arrived=st.arrived,
                    req_done=st.req_done, hist=list(st.history)[-K.RECENT_ACTIONS:]))
    sc, so, a, scored = ref.value(Node(ps), depth, depth if exact else K.FINE_PLIES)
    return a, sc, so, scored, ref
