"""Contact at the surface (issue 10 item 2): a landed blow's striking limb stops on the body it hits.

The planner decides when a blow lands (``contact.first_hits``) and the scene
starts the victim's response at that tick, but the attacker's clip plays on
as captured: its fist, foot or sword goes on 10-20 cm into the victim.  This
module corrects the drawn poses only, after planning (nothing the planner
decided changes): for every hit, block and catch, over the strike's remaining
ticks, the striking part's capsule is pushed out of the victim's capsules
(as they are drawn, the response included) to ``constants.CONTACT_REST_DEPTH``,
and the limb is re-posed by a two-bone IK (shoulder-elbow-wrist or
hip-knee-ankle; a sword through the hand that holds it) so that its end joint
carries the part there.  The hand or foot keeps its captured global
orientation, bone lengths are kept, and only rotations change: joints and
capsules come from them by forward kinematics, as every pose does
(docs/rendering.md, one source of poses).

The push is recomputed at every tick from the pose as captured, so it is
zero before the touch, grows while the captured strike would go on into the
body, and falls back to zero as the strike recoils: the limb rests on the
surface and eases back into its captured motion by itself.  The push goes
along the normal between the two capsules' closest points (the limb follows
through round the body); a part whose axis has passed the victim's axis
(the normal would point to the far side) is pushed back to the near side,
the one the attacker stands on.  A catch's hands are also pulled onto the
body they hold while the grab is active (the hold), up to
``constants.CATCH_MAX_PULL``, and released over ``constants.CATCH_RELEASE_TICKS``; the
hold is scaled down where it would carry the catcher's arm into the runaway
(``_hold_limbs``), and the catcher's whole body is first held back from the
runaway as drawn over the rest of the grab (``_hold_back``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from runtime.motion import rotations as R
from runtime.motion.bodyparts import part_capsules
from runtime.motion.library import MotionLibrary
from runtime.motion.skeleton import fk
from runtime.timeline import Event

from . import constants as K
from .actors import Actor, Record
from .geometry import segment_distance
from .physics import push_clear


@dataclass(frozen=True)
class Chain:
    """A limb that a two-bone IK re-poses: root (shoulder, hip), middle (elbow, knee) and end (wrist, ankle) joints."""

    root: int
    mid: int
    end: int
    segment: int = -1
    """The part between ``mid`` and ``end`` (a forearm, a shin), pushed out of the body with the striking
    part (-1: none)."""
    hand: int = -1
    """For a sword, the part of the hand that holds it, pushed out with the blade (-1: not a sword)."""

    def carried(self, part: int) -> list[int]:
        """The striking part and the parts that move with it (the hand holding a blade, the forearm or shin)."""
        return [part] + [i for i in (self.hand, self.segment) if i >= 0]


def limb_chain(lib: MotionLibrary, part: int) -> Chain | None:
    """The chain that carries ``part`` (a hand, a foot, or a sword through the hand that holds it); None if the
    skeleton has no such direct chain (the part is then left as captured)."""
    parents = lib.skeleton.parents
    names = lib.part_names
    j = lib.parts[part].joint_a
    by_joint = {p.joint_a: n for p, n in zip(lib.parts, names)}
    end = None
    if names[part] == "sword":  # the hand that holds it: the nearest ancestor that is a hand's joint
        k = parents[j]
        while k >= 0:
            if by_joint.get(k, "").endswith("_hand"):
                end = k
                break
            k = parents[k]
    elif names[part].endswith(("_hand", "_foot")):
        end = j
    if end is None:
        return None
    mid = parents[end]
    root = parents[mid] if mid >= 0 else -1
    if root < 0:
        return None
    seg = next((i for i, p in enumerate(lib.parts) if p.joint_a == mid and p.joint_b == end), -1)
    hand = next((i for i, p in enumerate(lib.parts) if p.joint_a == end), -1) if names[part] == "sword" else -1
    return Chain(root, mid, end, seg, hand)


# ---- geometry -------------------------------------------------------------------------------------------


def closest_points(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closest points of segments p0p1 and q0q1 (broadcast, (..., 3)): on the first, on the second."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.sum(d1 * d1, -1)
    e = np.sum(d2 * d2, -1)
    f = np.sum(d2 * r, -1)
    c = np.sum(d1 * r, -1)
    b = np.sum(d1 * d2, -1)
    den = a * e - b * b
    a_ = np.maximum(a, 1e-12)
    e_ = np.maximum(e, 1e-12)
    s = np.where(den > 1e-12, np.clip((b * f - c * e) / np.maximum(den, 1e-12), 0.0, 1.0), 0.0)
    t = (b * s + f) / e_
    t_lo, t_hi = t < 0.0, t > 1.0
    t = np.clip(t, 0.0, 1.0)
    s = np.where(t_lo, np.clip(-c / a_, 0.0, 1.0), np.where(t_hi, np.clip((b - c) / a_, 0.0, 1.0), s))
    s = np.where(a > 1e-12, s, 0.0)
    t = np.where(e > 1e-12, t, 0.0)
    return p0 + d1 * s[..., None], q0 + d2 * t[..., None]


def _unit(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = np.linalg.norm(v, axis=-1)
    return v / np.maximum(n, 1e-12)[..., None], n


_SMOOTH = np.array([1.0, 4.0, 6.0, 4.0, 1.0]) / 16.0
"""Weights of a tick and its neighbours two either side (binomial: a move spread over 1/15 s)."""


def _smoothed(x: np.ndarray) -> np.ndarray:
    """``x`` (m, 3) over consecutive ticks, averaged with its neighbours (``_SMOOTH``)."""
    h = _SMOOTH.size // 2
    if x.shape[0] <= h:
        return x
    pad = np.concatenate([np.repeat(x[:1], h, 0), x, np.repeat(x[-1:], h, 0)], axis=0)
    return sum(w * pad[k: k + x.shape[0]] for k, w in enumerate(_SMOOTH))


def deepest(caps: np.ndarray, radii_a: np.ndarray, body: np.ndarray, radii: np.ndarray, side: np.ndarray,
            sided: np.ndarray) -> np.ndarray:
    """Per tick (m,), the deepest of capsules ``caps`` (m, C, 2, 3) in ``body``, by ``_depths``'s rule (the
    striking part, first, kept on the near side of the capsules marked in ``sided`` (P,))."""
    reach = radii_a[None, :, None] + radii[None, None, :]
    keep = np.zeros(reach.shape[1:], bool)
    keep[0] = sided
    d, _ = _depths(caps, reach, body, side, keep[None])
    return d.reshape(d.shape[0], -1).max(axis=1)


def _depths(caps: np.ndarray, reach: np.ndarray, body: np.ndarray, side: np.ndarray,
            sided: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Depths (..., C, P) of capsules ``caps`` (..., C, 2, 3) in ``body`` (..., P, 2, 3) (``reach``: radius sums)
    and the normals (..., C, P, 3) that push them out.  In a capsule marked in ``sided`` (..., C, P) whose
    axis a part has gone past, as seen from ``side`` (..., 3), the attacker's limb root (its normal points more
    than ``CONTACT_FAR_SIDE`` away from there), the part is deeper by the axis crossed and goes back out of
    the near side.  Axes that cross have the normal towards ``side``."""
    p, q = closest_points(caps[..., :, None, 0, :], caps[..., :, None, 1, :], body[..., None, :, 0, :], body[..., None, :, 1, :])
    n, d = _unit(p - q)
    home, _ = _unit(side[..., None, None, :] - q)
    n = np.where((d < 1e-6)[..., None], home, n)
    far = sided & (np.sum(n * home, -1) < K.CONTACT_FAR_SIDE)
    return np.where(far, reach + d, reach - d), np.where(far[..., None], -n, n)


def surface_offset(caps: np.ndarray, radii_a: np.ndarray, body: np.ndarray, radii: np.ndarray, side: np.ndarray,
                   hold: np.ndarray, sided: np.ndarray | None = None) -> np.ndarray:
    """Per tick, the translation (m, 3) that brings a striking limb's capsules ``caps`` (m, C, 2, 3), radii
    ``radii_a`` (C,) (the striking part first, its first end the joint that carries it, then the limb segment
    that carries it, moved with it) to rest on the body (capsules ``body`` (m, P, 2, 3), ``radii`` (P,)) at
    ``constants.CONTACT_REST_DEPTH``: out of it where any is deeper, and the striking part onto it where
    ``hold`` (m,) in [0, 1] says it holds the body (a catch), by that share.  The m ticks are consecutive.

    Out of the body: of a few directions (back towards ``side`` (m, 3), the limb's root, as a strike stopped
    short; the push-out normals of the deepest pairs, a strike sliding round the body) the one that needs
    the shortest move, searched along each on a grid of ``CONTACT_SEARCH_STEP`` up to
    ``CONTACT_SEARCH_REACH`` and refined by bisection; going back is preferred unless another needs less
    than ``CONTACT_BACK_PREFERENCE`` of its move (the limb then keeps one way out from tick to tick).

    The striking part is kept on the near side of the body capsules marked in ``sided`` (P,) (the head and
    torso; default all): one whose captured path has gone on past such a capsule's axis is pushed back out
    of the front, not out of the back (``_depths``).  Against limbs, and for the segment that carries it,
    the nearer way out is taken (a forearm across a guarding forearm leaves it on either side)."""
    m = caps.shape[0]
    delta = np.zeros((m, 3))
    reach = radii_a[None, :, None] + radii[None, None, :]                     # (1, C, P)
    keep = np.zeros(reach.shape[1:], bool)
    keep[0] = True if sided is None else sided
    depth, n = _depths(caps, reach, body, side, keep[None])
    rest = K.CONTACT_REST_DEPTH
    worst = depth.reshape(m, -1).max(axis=1)
    need = np.flatnonzero(worst > rest + 1e-4)
    if need.size:
        cn, bn, sn = caps[need], body[need], side[need]
        back, _ = _unit(sn - cn[:, 0, 0])
        flat_d, flat_n = depth[need].reshape(need.size, -1), n[need].reshape(need.size, -1, 3)
        top = np.argsort(-flat_d, axis=1)[:, : K.CONTACT_DIRECTIONS - 1]
        dirs = np.concatenate([back[:, None], np.take_along_axis(flat_n, top[..., None], axis=1)], axis=1)  # (k, D, 3)
        steps = np.arange(1, int(round(K.CONTACT_SEARCH_REACH / K.CONTACT_SEARCH_STEP)) + 1) * K.CONTACT_SEARCH_STEP

        def worst_at(shift: np.ndarray, sub: np.ndarray | slice = slice(None)) -> np.ndarray:
            """Deepest pair (k, ...) with the limb moved by ``shift`` (k, ..., 3) (of the rows ``sub``)."""
            extra = shift.ndim - 2
            ex = (slice(None),) + (None,) * extra
            c = cn[sub][ex] + shift[..., None, None, :]
            dd, _ = _depths(c, reach, bn[sub][ex], sn[sub][ex], keep)
            return dd.reshape(dd.shape[:-2] + (-1,)).max(axis=-1)

        w, first = _first_clear(worst_at, dirs, steps, rest)                     # (k, D, S), (k, D)
        cost = np.where(first < steps.size, steps[np.minimum(first, steps.size - 1)], np.inf)
        cost[:, 0] *= K.CONTACT_BACK_PREFERENCE
        pick = np.argmin(cost, axis=1)
        rows = np.arange(need.size)
        u = dirs[rows, pick]
        fi = first[rows, pick]
        # nowhere clear within reach: the least deep step of the chosen direction
        stuck = fi >= steps.size
        fi = np.where(stuck, np.argmin(w[rows, pick], axis=1), fi)
        hi = steps[fi]
        lo = np.where(fi > 0, steps[np.maximum(fi - 1, 0)], 0.0)
        for _ in range(K.CONTACT_BISECTIONS):
            mid = 0.5 * (lo + hi)
            clear = worst_at(u * mid[:, None]) <= rest
            hi = np.where(clear | stuck, np.where(stuck, hi, mid), hi)
            lo = np.where(clear | stuck, lo, mid)
        delta[need] = u * hi[:, None]
    pulled = np.flatnonzero((worst < rest) & (hold > 0.0))
    if pulled.size:  # a hold draws the hand onto the nearest part, no further than CATCH_MAX_PULL
        d0 = depth[pulled, 0]
        kh = np.argmax(d0, axis=1)
        rows = np.arange(pulled.size)
        gap = np.maximum(d0[rows, kh] - rest, -K.CATCH_MAX_PULL) * hold[pulled]
        shift = n[pulled, 0][rows, kh] * gap[:, None]
        for _ in range(K.CONTACT_BISECTIONS):  # not into another part
            c = caps[pulled] + shift[:, None, None, :]
            dd, _ = _depths(c, reach, body[pulled], side[pulled], keep[None])
            bad = dd.reshape(pulled.size, -1).max(axis=1) > rest + 1e-4
            if not bad.any():
                break
            shift = np.where(bad[:, None], 0.5 * shift, shift)
        delta[pulled] = shift
    return delta


SEARCH_BLOCK = 4
"""Grid steps of ``surface_offset``'s search tried together per direction before the directions already
clear stop (most limbs clear within a few centimetres: measured on the crowd, ~3x fewer depth tests)."""


def _first_clear(worst_at, dirs: np.ndarray, steps: np.ndarray, rest: float) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """``surface_offset``'s grid search: per row and direction (k, D), the index of the first step of
    ``steps`` at which the limb moved along the direction is no deeper than ``rest`` (``steps.size``: none),
    and the depths (k, D, S) tried (inf where a step beyond the first clear one was not needed).  The steps
    are tried in blocks of ``SEARCH_BLOCK``, each only for the directions not yet clear: every depth is the
    one the whole grid gives (the same operations per element), and a direction's later steps matter
    only while none is clear (then all are tried: the least deep one is kept)."""
    k, D = dirs.shape[:2]
    S = steps.size
    w = np.full((k, D, S), np.inf)
    first = np.full((k, D), S)
    for lo in range(0, S, SEARCH_BLOCK):
        r, d = np.nonzero(first == S)
        if r.size == 0:
            break
        hi = min(S, lo + SEARCH_BLOCK)
        got = worst_at(dirs[r, d][:, None, :] * steps[None, lo:hi, None], r)      # (q, B)
        w[r, d, lo:hi] = got
        ok = got <= rest
        found = ok.any(axis=1)
        first[r[found], d[found]] = lo + np.argmax(ok[found], axis=1)
    return w, first


# ---- two-bone IK ----------------------------------------------------------------------------------------


def _arc(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Quaternions (m, 4) of the shortest rotation carrying directions a onto b (m, 3)."""
    ua, _ = _unit(a)
    ub, _ = _unit(b)
    axis, s = _unit(np.cross(ua, ub))
    ang = np.arctan2(s, np.clip(np.sum(ua * ub, -1), -1.0, 1.0))
    ok = s > 1e-9
    return R.from_axis_angle(np.where(ok[:, None], axis, np.array([1.0, 0.0, 0.0])), np.where(ok, ang, 0.0))


def two_bone(chain: Chain, parents: tuple[int, ...] | list[int], pos: np.ndarray, glob: np.ndarray,
             local: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Local rotations (m, J, 4) that move the chain's end joint to ``target`` (m, 3), keeping bone lengths,
    the bend's plane where it can, and the end joint's global rotation (the hand or foot keeps its captured
    orientation; everything below it moves rigidly).  ``pos``/``glob``: world FK (m, J, 3 / 4) of ``local``."""
    s, e, w = chain.root, chain.mid, chain.end
    S, E, W = pos[:, s], pos[:, e], pos[:, w]
    a = np.linalg.norm(E - S, axis=-1)
    b = np.linalg.norm(W - E, axis=-1)
    c = np.clip(np.linalg.norm(target - S, axis=-1), np.abs(a - b) + 1e-4, a + b - 1e-4)
    u, un = _unit(np.cross(S - E, W - E))
    straight = un < 1e-6 * np.maximum(a * b, 1e-12)
    if straight.any():  # a straight limb bends in the plane holding the wanted move
        alt, _ = _unit(np.cross(S - E, target - W))
        u = np.where(straight[:, None], alt, u)
    cos_now = np.sum((S - E) * (W - E), -1) / np.maximum(a * b, 1e-12)
    cos_new = (a * a + b * b - c * c) / np.maximum(2 * a * b, 1e-12)
    bend = R.from_axis_angle(u, np.arccos(np.clip(cos_new, -1, 1)) - np.arccos(np.clip(cos_now, -1, 1)))
    W1 = E + R.rotate(bend, W - E)
    swing = _arc(W1 - S, target - S)
    g_s = R.qmul(swing, glob[:, s])
    g_e = R.qmul(swing, R.qmul(bend, glob[:, e]))
    out = local.copy()
    ps = parents[s]
    out[:, s] = g_s if ps < 0 else R.qmul(R.conjugate(glob[:, ps]), g_s)
    out[:, e] = R.qmul(R.conjugate(g_s), g_e)
    out[:, w] = R.qmul(R.conjugate(g_e), glob[:, w])
    return R.normalize(out)


# ---- the strikes of a story ------------------------------------------------------------------------------


SIDED_PARTS = ("head", "upper_torso", "lower_torso")
"""Body capsules thick enough that a fist past their axis has gone through, not round (``surface_offset``)."""

GUARD_PARTS = ("left_hand", "right_hand")
"""Besides the striking part, both characters' hands are kept out of the other's body over a strike's ticks:
a guard the blow meets, the other fist in a clinch (the feet stay where the capture puts them: moving them
would slide them on the floor)."""

CONTACT_KINDS = ("hit", "blocked", "catch")
"""Events whose striking part is stopped at the surface: a blow that lands, one stopped by a guard, a grab."""


def _record_at(a: Actor, tick: int) -> tuple[Record, int] | None:
    """The record ``a`` performs at ``tick`` and the tick the next one starts."""
    recs = sorted(a.records, key=lambda r: r.start)
    for k in range(len(recs) - 1, -1, -1):
        if recs[k].start <= tick:
            return recs[k], (recs[k + 1].start if k + 1 < len(recs) else NEVER_TICK)
    return None


NEVER_TICK = 1 << 40


def world_points(lib: MotionLibrary, root: np.ndarray, rots: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World joints (n, J, 3), global rotations (n, J, 4) and capsule end points (n, P, 2, 3), by FK."""
    pos, glob = fk(lib.skeleton, root, rots)
    return pos, glob, part_capsules(lib.skeleton, lib.parts, pos, glob)


def rest_on_surfaces(actors: Sequence[Actor], poses: Mapping[str, Mapping[str, np.ndarray]],
                     events: Sequence[Event]) -> None:
    """Re-pose, in place, the striking limb of every hit, block and catch in ``events`` so that it rests on
    the victim's surface over the strike's remaining ticks (``poses``: per actor name, ``tracks.tick_poses``'s
    world ``root`` and local ``rots`` per tick, and ``visible``).  Events in time order; each sees the poses
    the earlier ones left."""
    by_name = {a.name: a for a in actors}
    for e in sorted(events, key=lambda e: (e.time, e.kind, e.who, e.other or "")):
        if e.kind not in CONTACT_KINDS or e.who not in by_name or e.other not in by_name:
            continue
        att, vic = by_name[e.who], by_name[e.other]
        pa, pv = poses[att.name], poses[vic.name]
        n = pa["rots"].shape[0]
        tc = int(round(e.time * K.TICKS_PER_SECOND))
        found = _record_at(att, tc)
        if found is None:
            continue
        rec, nxt = found
        view, lib = att.view, att.view.lib
        act = rec.action
        t_a = max(rec.start, tc - K.HIT_STEP, 0)
        t_b = min(n, pv["rots"].shape[0], nxt + K.BLEND_TICKS, tc + K.CONTACT_FOLLOW_TICKS)
        tt = np.arange(t_a, t_b)
        tt = tt[pa["visible"][tt] & pv["visible"][tt]]
        if tt.size == 0:
            continue
        parts = [int(view.strike_part[act])]
        catch = e.kind == "catch"
        if catch and int(view.strike_other[act]) >= 0:
            parts.append(int(view.strike_other[act]))
        hold = np.zeros(tt.size)
        if catch:  # the hands close on the runaway while the grab is active, then let go
            release = rec.start + int(view.active[act, 1])
            hold = np.clip(1.0 - (tt - release) / K.CATCH_RELEASE_TICKS, 0.0, 1.0)
        if catch:  # the catcher's body first: held back from the runaway as drawn (both sides of a catch)
            _hold_back(by_name, att, vic, poses, tc, rec.start, min(nxt, rec.end))
        # first the other hands, the victim's and the attacker's (a guard, a clinch), kept out of the other body
        # over the same ticks, without a hold; then the striking part, fitted to the victim as finally drawn
        free = np.zeros(tt.size)
        for who, pw, other, po in ((vic, pv, att, pa), (att, pa, vic, pv)):
            body = world_points(other.view.lib, po["root"][tt], po["rots"][tt])[2]
            for name in GUARD_PARTS:
                if name in who.view.lib.part_names:
                    part = who.view.lib.part_names.index(name)
                    if who is not att or part not in parts:
                        _rest_limb(who.view.lib, pw, tt, part, other.view.lib, body, free)
        if att is vic:  # the loop's last body is the victim's; the attacker's guard moved only the attacker
            body = world_points(vic.view.lib, pv["root"][tt], pv["rots"][tt])[2]
        if catch:
            _hold_limbs(lib, pa, tt, parts, vic.view.lib, body, hold)
        else:
            for part in parts:
                _rest_limb(lib, pa, tt, part, vic.view.lib, body, hold)


def _hold_back(by_name: Mapping[str, Actor], att: Actor, vic: Actor, poses: Mapping[str, Mapping[str, np.ndarray]], tc: int, start: int,
               end: int) -> None:
    """Carry the catcher's drawn body (its root, in ``poses``; ``by_name``: every actor) clear of the runaway's as drawn, and of every
    other body near, over the grab caught at tick ``tc`` (performed from ``start`` to ``end``), pushed back
    from the runaway (``physics.push_clear``: no part deeper than ``RESPONSE_PUSH_DEPTH``, at most
    ``RESPONSE_PUSH_MAX``, starting early enough not to jump), then eased back onto the planned path over
    ``CATCH_EASE_TICKS`` after the grab.

    Issue 10 item 2, a catch's hands rest on the body they hold: the grab was captured alone, at a run, and
    plays on after contact; the runaway's response is pushed clear in the plan, but its first
    ``RESPONSE_BLEND_TICKS`` are drawn from the simulated particles, where it stood, so the catcher's arms,
    thighs and torso ran 7-19 cm into it (chase-lanes, pincer-close, the-catch).  Drawn only, like every
    correction here: holding the catcher back in the plan itself met the same frames, but moved where the
    chase went on and cost circle-chase its check points (measured: 13 -> 4 of 18 kept; 34 -> 27 over seeds 1-4)."""
    pa, pv = poses[att.name], poses[vic.name]
    n = min(pa["rots"].shape[0], pv["rots"].shape[0])
    t0, t1 = max(start, tc - K.BLEND_TICKS, 0), min(end, n)
    tt = np.arange(t0, t1)
    tt = tt[pa["visible"][tt] & pv["visible"][tt]]
    if tt.size == 0 or tt[-1] - tt[0] + 1 != tt.size:
        return
    lib = att.view.lib

    def floor_caps(who: Actor, pw: Mapping[str, np.ndarray]) -> np.ndarray:
        c = world_points(who.view.lib, pw["root"][tt], pw["rots"][tt])[2]
        return np.stack([c[..., 0], -c[..., 2], c[..., 1]], axis=-1)

    here = pa["root"][tc if tc < n else n - 1]
    theirs = []
    for name, pw in poses.items():
        if name == att.name or not pw["visible"][tt].all():
            continue
        there = pw["root"][tc if tc < n else n - 1]
        if name != vic.name and float(np.hypot(*(there - here)[[0, 2]])) >= K.SOLID_OBSTACLE_RADIUS:
            continue
        who = by_name.get(name)
        if who is None:
            continue
        theirs.append((floor_caps(who, pw), np.array([p.radius for p in who.view.lib.parts])))
    there = pv["root"][tc if tc < n else n - 1]
    d = np.array([here[0] - there[0], -(here[2] - there[2])])
    norm = float(np.linalg.norm(d))
    if norm < 1e-9:
        return
    push = push_clear(floor_caps(att, pa), np.array([p.radius for p in lib.parts]), theirs, d / norm)
    if push is None:
        return
    tail = np.arange(tt[-1] + 1, min(tt[-1] + 1 + K.CATCH_EASE_TICKS, pa["rots"].shape[0]))
    w = 1.0 - (tail - tt[-1]) / (K.CATCH_EASE_TICKS + 1.0)
    off = np.concatenate([push, push[-1][None] * (w * w * (3.0 - 2.0 * w))[:, None]])
    ticks = np.concatenate([tt, tail])
    pa["root"][ticks, 0] += off[:, 0]
    pa["root"][ticks, 2] -= off[:, 1]


def _hold_limbs(lib: MotionLibrary, pose: Mapping[str, np.ndarray], tt: np.ndarray, parts: list[int],
                other: MotionLibrary, body: np.ndarray, hold: np.ndarray) -> None:
    """A catch's hands ``parts`` rested on ``body`` and drawn onto it by ``hold`` (``_rest_limb``), the hold
    scaled down, tick by tick, to the largest share (found by ``CATCH_HOLD_ROUNDS`` bisections) that keeps
    the arm (upper arm, forearm and hand) within ``CATCH_ARM_DEPTH`` of the body, and eased over
    ``CATCH_SHARE_EASE_TICKS`` either side of a tick where it is less.

    Issue 10 item 2: the two-bone IK carries the hand onto the runaway and bends the elbow where it must;
    a hand drawn round the runaway's arm to its torso took the forearm and upper arm 5-10 cm through that
    arm (chase-lanes, pincer-close, the-catch: every catch frame over 5 cm once the catcher is held back,
    ``_hold_back``).  Letting the hold go there entirely left the hands up to 60 cm off the body; a share
    keeps them as near as the arm allows."""
    saved = pose["rots"][tt].copy()
    arm = _arm_parts(lib, parts)
    radii_a = np.array([lib.parts[i].radius for i in arm])
    radii = np.array([p.radius for p in other.parts])

    def held(share: np.ndarray) -> np.ndarray:
        """Rest the hands with ``hold * share``; per tick the arm's deepest in the body."""
        pose["rots"][tt] = saved
        for part in parts:
            _rest_limb(lib, pose, tt, part, other, body, hold * share)
        if not arm:  # no limb carries the grab's parts (nothing to keep out of the body): the hold as it is
            return np.zeros(tt.size)
        caps = world_points(lib, pose["root"][tt], pose["rots"][tt])[2][:, arm]
        dist = segment_distance(caps[:, :, None, 0], caps[:, :, None, 1], body[:, None, :, 0], body[:, None, :, 1])
        return (radii_a[None, :, None] + radii[None, None, :] - dist).max(axis=(1, 2))

    if not arm or not (hold > 0).any():
        held(np.ones(tt.size))
        return
    ok = (held(np.ones(tt.size)) <= K.CATCH_ARM_DEPTH) | (hold <= 0.0)
    if ok.all():
        return
    lo, hi = np.where(ok, 1.0, 0.0), np.ones(tt.size)
    for _ in range(K.CATCH_HOLD_ROUNDS):
        mid = np.where(ok, 1.0, 0.5 * (lo + hi))
        good = (held(mid) <= K.CATCH_ARM_DEPTH) | ok
        lo, hi = np.where(good, mid, lo), np.where(good, hi, mid)
    k = np.arange(tt.size)
    share = np.clip((lo[None, :] + np.abs(k[:, None] - k[None, :]) / K.CATCH_SHARE_EASE_TICKS).min(axis=1), 0.0, 1.0)
    held(share)


def _arm_parts(lib: MotionLibrary, parts: list[int]) -> list[int]:
    """The parts of the limbs that carry ``parts`` (each hand, its forearm and upper arm)."""
    out: list[int] = []
    for part in parts:
        chain = limb_chain(lib, part) if part >= 0 else None
        if chain is None:
            continue
        joints = {chain.root, chain.mid, chain.end}
        out += [i for i, p in enumerate(lib.parts) if p.joint_a in joints and p.joint_b in joints and i not in out]
        if part not in out:
            out.append(part)
    return out


def _rest_limb(lib: MotionLibrary, pose: Mapping[str, np.ndarray], tt: np.ndarray, part: int,
               other: MotionLibrary, body: np.ndarray, hold: np.ndarray) -> None:
    """Re-pose, in ``pose`` (``rots`` per tick), the limb that carries ``part`` over ticks ``tt`` so that it
    rests on ``body`` (the other character's capsules at those ticks, of library ``other``) at
    ``constants.CONTACT_REST_DEPTH``, drawn onto it by ``hold``."""
    chain = limb_chain(lib, part) if part >= 0 else None
    if chain is None:
        return
    radii = np.array([p.radius for p in other.parts])
    sided = np.array([n in SIDED_PARTS for n in other.part_names])
    if chain.hand >= 0:  # a blade passes alongside a body: its far side is no sign of going through
        sided = np.zeros_like(sided)
    carried = chain.carried(part)
    radii_a = np.array([lib.parts[i].radius for i in carried])
    for rnd in range(K.CONTACT_IK_ROUNDS):  # the IK turns the forearm or shin: push the re-posed limb again
        rots = pose["rots"][tt]
        pos, glob, caps = world_points(lib, pose["root"][tt], rots)
        last = rnd == K.CONTACT_IK_ROUNDS - 1  # the last round settles the striking part itself
        use = carried[:1] if last else carried
        delta = surface_offset(caps[:, use], radii_a[: len(use)], body, radii, pos[:, chain.root], hold, sided)
        smooth = _smoothed(delta)  # no one-tick jumps: the next round takes out what this leaves in
        if last:  # ...and the last keeps the striking part within CONTACT_SETTLE_DEPTH where smoothing would not
            deep = deepest(caps[:, use] + smooth[:, None, None], radii_a[:1], body, radii, pos[:, chain.root],
                           sided) > K.CONTACT_SETTLE_DEPTH
            delta = np.where(deep[:, None], delta, smooth)
        else:
            delta = smooth
        moved = np.linalg.norm(delta, axis=-1) > 1e-5
        if not moved.any():
            break
        m = np.flatnonzero(moved)
        pose["rots"][tt[m]] = two_bone(chain, lib.skeleton.parents, pos[m], glob[m], rots[m], pos[m, chain.end] + delta[m])
