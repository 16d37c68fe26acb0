"""Shadow boxing: punches, a kick, defences, and the take's programme.

Each attack starts and ends in the guard held, with the reversal at full
extension sharp (the fist decelerates hard and comes straight back) and the
body behind it: the chest turns into a rear-hand punch, the rear heel lifts
and pivots, the knees bend for body shots and uppercuts.  The fist flies
along a straight line (jab, straight, body shot) or an arc (hook, uppercut) to
a point at the opponent's head or body height about an arm's length in
front.  Orthodox stance leads with the left, southpaw with the right; the
lead hand jabs, the rear hand throws straights.
"""

from __future__ import annotations

import numpy as np

from . import footwork as fw
from . import guardwalk as gw
from . import reactions as rx
from .performer import Performer
from .poses import BOXING_GUARDS, Pose, shoulder_in_body
from .skeleton import ARM

HEAD = (0.0, 1.50, 0.95)
"""Where the opponent's chin is, in the body frame (an aim point)."""
BODY = (0.0, 1.10, 0.85)


def _sign(side: str) -> float:
    return 1.0 if side == "l" else -1.0


def _target(pose: Pose, side: str, aim: tuple[float, float, float], reach: float) -> np.ndarray:
    sh = shoulder_in_body(pose, side)
    d = np.asarray(aim) - sh
    return sh + d / np.linalg.norm(d) * reach * ARM


def _finish_attack(p: Performer, t_end: float, base: str, side: str, g1: Pose, active: tuple[float, float],
                   targets: tuple[str, ...], directions: tuple[str, ...], mods: tuple[str, ...] = ()) -> None:
    p.set_pose(t_end, g1)
    p.pose = g1
    part = "left_hand" if side == "l" else "right_hand"
    name = "left" if side == "l" else "right"
    p.finish(t_end, base, "attack", (name, "punch") + mods, active=active, part=part,
             targets=targets, directions=directions)


def straight_punch(p: Performer, side: str, base: str, *, body: bool = False, step: bool = False) -> None:
    """Jab (lead hand) or straight (rear hand), to the head or, with ``body``, to the body."""
    sp = p.tempo()
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    lead = fw.lead_side(g) == side
    rot = 0.18 if lead else 0.55  # how far the chest turns into the punch
    drop = (0.07 + 0.05 * p.rng.random()) if body else 0.0
    ext = g.with_(
        pelvis=(g.pelvis[0], g.pelvis[1] - drop - (0.0 if lead else 0.02), g.pelvis[2] + (0.02 if lead else 0.06)),
        pelvis_rot=(g.pelvis_rot[0] - s * rot * 0.6, g.pelvis_rot[1] + 0.03, g.pelvis_rot[2]),
        spine=(g.spine[0] + (0.12 if body else 0.03), g.spine[1] - s * (0.10 if body else 0.04), g.spine[2] - s * rot * 0.4),
        clav=_clav(g.clav, side, 0.18, 0.30),
    )
    aim = np.array(BODY if body else HEAD) + (p.rng.normal(0, 0.04), p.rng.normal(0, 0.04), 0.0)
    reach = p.rng.uniform(0.90, 0.985)
    target = _target(ext, side, tuple(aim), reach)
    t_ext = t0 + (0.12 if lead else 0.16) / sp
    t_end = t_ext + (0.17 if lead else 0.22) / sp
    hand = f"{side}hand"
    if step:  # the front foot steps in with the punch, the rear one follows after
        b1 = fw.moved_body(p.body, 0.0, p.rng.uniform(0.18, 0.32))
        lf = fw.lead_side(g)
        p.swing(lf, t0 + 0.01, t_ext + 0.03 / sp, p.stance_foot(lf, b1, g1), height=0.04)
        p.body_key(t_ext + 0.05 / sp, 0.6 * b1 + 0.4 * p.body)
        rf = fw.other(lf)
        p.swing(rf, t_ext + 0.08 / sp, t_end + 0.10 / sp, p.stance_foot(rf, b1, g1), height=0.04)
        t_end += 0.14 / sp
        p.body_key(t_end, b1, rest=True)
        p.body = b1
        target = target + np.array([0.0, 0.0, 0.15])
    p.rest(t0, **{f"{hand}_body": target})
    keys = {f"{hand}_w": [1.0], "pelvis": ext.pelvis, "pelvis_rot": ext.pelvis_rot, "spine": ext.spine,
            "clav": ext.clav, f"{side}wrist": [1.3], f"{side}pole": _pole_out(side, 0.6)}
    p.key(t_ext, **keys)
    if not lead:  # the rear heel lifts and the foot turns in behind the punch
        _pivot_foot(p, side, t0, t_end, -s * 0.35, 0.75)
    active = (t_ext - 0.35 * (t_ext - t0), t_ext + 0.2 * (t_end - t_ext))
    mods = ("step", "forward") if step else ()
    _finish_attack(p, t_end, base, side, g1, active, ("upper_torso",) if body else ("head",), ("front",), mods)


def _clav(clav: tuple[float, ...], side: str, elev: float, prot: float) -> tuple[float, ...]:
    c = list(clav)
    k = 0 if side == "l" else 2
    c[k] += elev
    c[k + 1] += prot
    return tuple(c)


def _pole_out(side: str, up: float) -> tuple[float, float, float]:
    """An elbow pole (chest frame) pointing out to the side and down by ``1 - up``."""
    return (_sign(side) * 1.0, -(1.0 - up) - 0.2, -0.2)


def hook(p: Performer, side: str, *, body: bool = False) -> None:
    """A hook: the elbow comes up level with the fist and the fist sweeps round to the centre line."""
    sp = p.tempo(0.85, 1.15)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    drop = 0.08 if body else 0.02
    h = (1.12 if body else 1.47) + p.rng.normal(0, 0.03)
    wind = g.with_(spine=(g.spine[0], g.spine[1], g.spine[2] + s * 0.10),
                   pelvis=(g.pelvis[0], g.pelvis[1] - drop * 0.5, g.pelvis[2]))
    ext = g.with_(
        pelvis=(g.pelvis[0] - s * 0.02, g.pelvis[1] - drop, g.pelvis[2] + 0.02),
        pelvis_rot=(g.pelvis_rot[0] - s * 0.35, g.pelvis_rot[1] + 0.04, g.pelvis_rot[2]),
        spine=(g.spine[0] + (0.12 if body else 0.04), g.spine[1] + s * (0.12 if body else 0.05), g.spine[2] - s * 0.45),
        clav=_clav(g.clav, side, 0.25, 0.2),
    )
    r = p.rng.uniform(0.38, 0.48)  # a hook lands with the elbow bent, the fist this far in front
    start = np.array([s * 0.45, h - 0.03, 0.18])
    mid = np.array([s * 0.36, h, 0.36])
    end = np.array([-s * 0.08, h - 0.02, r])
    t_load = t0 + 0.08 / sp
    t_mid = t_load + 0.10 / sp
    t_ext = t_mid + 0.07 / sp
    t_end = t_ext + 0.26 / sp
    hand = f"{side}hand"
    p.rest(t0, **{f"{hand}_body": start})
    p.key(t_load, spine=wind.spine, pelvis=wind.pelvis, **{f"{hand}_w": [0.55], f"{side}pole": _pole_out(side, 0.9)})
    p.key(t_mid, **{f"{hand}_body": mid, f"{hand}_w": [1.0]}, pelvis_rot=(0.5 * (g.pelvis_rot[0] + ext.pelvis_rot[0]),) + tuple(g.pelvis_rot[1:]))
    p.key(t_ext, **{f"{hand}_body": end, f"{hand}_w": [1.0], f"{side}pole": _pole_out(side, 1.0)},
          pelvis=ext.pelvis, pelvis_rot=ext.pelvis_rot, spine=ext.spine, clav=ext.clav)
    p.key(t_ext + 0.08 / sp, **{f"{hand}_body": end + (s * 0.05, 0.0, -0.1)})
    _pivot_lead(p, g, side, t0, t_end, s)
    _finish_attack(p, t_end, "body_shot" if body else "hook", side, g1, (t_mid - 0.02 / sp, t_ext + 0.03 / sp),
                   ("lower_torso",) if body else ("head",), ("horizontal",))


def _pivot_foot(p: Performer, side: str, t0: float, t_end: float, turn: float, heel: float) -> None:
    """Turn a planted foot in on its ball and back, heel raised (the ball does not move)."""
    f = p.feet[side].copy()
    p.foot_key(side, t0 + 0.02, f)
    p.foot_key(side, 0.45 * t0 + 0.55 * t_end, np.r_[f[:3], f[3] + turn, max(f[4], heel)], rest=False)
    p.foot_key(side, t_end - 0.03, f)


def _pivot_lead(p: Performer, g: Pose, side: str, t0: float, t_end: float, s: float) -> None:
    """The foot under a hooking or uppercutting hand turns in on its ball."""
    _pivot_foot(p, side, t0, t_end, -s * 0.4, 0.35)


def uppercut(p: Performer, side: str) -> None:
    """Dip and turn to the punching side, then drive the fist up to the chin with the legs."""
    sp = p.tempo(0.85, 1.15)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    dip = g.with_(
        pelvis=(g.pelvis[0] + s * 0.04, g.pelvis[1] - 0.09, g.pelvis[2]),
        spine=(g.spine[0] + 0.12, g.spine[1] - s * 0.12, g.spine[2] + s * 0.12),
    )
    ext = g.with_(
        pelvis=(g.pelvis[0] - s * 0.01, g.pelvis[1] + 0.005, g.pelvis[2] + 0.03),
        pelvis_rot=(g.pelvis_rot[0] - s * 0.3, g.pelvis_rot[1], g.pelvis_rot[2]),
        spine=(g.spine[0] - 0.02, g.spine[1] + s * 0.05, g.spine[2] - s * 0.35), clav=_clav(g.clav, side, 0.2, 0.1),
    )
    low = np.array([s * 0.14, 1.00, 0.30])
    high = np.array([s * 0.02 - s * 0.04, 1.48 + p.rng.normal(0, 0.03), p.rng.uniform(0.40, 0.5)])
    t_dip = t0 + 0.16 / sp
    t_ext = t_dip + 0.14 / sp
    t_end = t_ext + 0.25 / sp
    hand = f"{side}hand"
    p.rest(t0, **{f"{hand}_body": low})
    p.key(t_dip, pelvis=dip.pelvis, spine=dip.spine, **{f"{hand}_w": [1.0], f"{side}pole": (s * 0.2, -1.0, -0.4)})
    p.key(t_ext, pelvis=ext.pelvis, pelvis_rot=ext.pelvis_rot, spine=ext.spine, clav=ext.clav,
          **{f"{hand}_body": high, f"{hand}_w": [1.0], f"{side}pole": (s * 0.3, -1.0, 0.3), f"{side}wrist": [-0.4]})
    _pivot_lead(p, g, side, t0, t_end, s)
    _finish_attack(p, t_end, "uppercut", side, g1, (t_dip + 0.3 * (t_ext - t_dip), t_ext + 0.02 / sp), ("head",), ("upwards",))


def kick(p: Performer, side: str, kind: str) -> None:
    """A front kick (``front``: knee up, foot driven forward to the body) or a low round kick (``low``)."""
    sp = p.tempo(0.85, 1.1)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    sup = fw.other(side)
    fx, fz = (g.lfoot if sup == "l" else g.rfoot)[:2]
    body = p.body.copy()
    home = p.feet[side].copy()
    from .performer import body_to_world

    def foot(x: float, y: float, z: float, yaw: float, pitch: float) -> np.ndarray:
        w = body_to_world(body, (x, y, z))
        return np.array([w[0], w[1], w[2], body[2] + yaw, pitch])

    t_shift = t0 + 0.22 / sp
    t_lift = t_shift + 0.02 / sp
    targets: tuple[str, ...]
    directions: tuple[str, ...]
    mods: tuple[str, ...]
    px, py, pz = g.pelvis
    p.key(t_shift, pelvis=(px + 0.75 * (fx - px), py - 0.02, pz + 0.6 * (fz - pz)))
    if kind == "front":
        t_ch = t_lift + 0.17 / sp
        t_ext = t_ch + 0.13 / sp
        t_re = t_ext + 0.15 / sp
        t_land = t_re + 0.16 / sp
        hip_x = s * 0.09
        p.foot_key(side, t_lift, home)
        p.foot_key(side, t_ch, foot(hip_x, 0.50, 0.28, 0.0, 0.9), rest=False)
        p.foot_key(side, t_ext, foot(hip_x * 0.3, p.rng.uniform(0.88, 1.0), 0.80, 0.0, 0.35), rest=False)
        p.foot_key(side, t_re, foot(hip_x, 0.48, 0.25, 0.0, 0.9), rest=False)
        p.foot_key(side, t_land, home)
        lean = g.with_(pelvis_rot=(g.pelvis_rot[0] * 0.4, -0.18, g.pelvis_rot[2]),
                       pelvis=(px + 0.7 * (fx - px), py + 0.02, pz + 0.4 * (fz - pz) - 0.05), spine=(0.02, 0.0, g.spine[2] * 0.5))
        targets, directions, mods = ("upper_torso", "lower_torso"), ("upwards",), ()
    else:
        t_ch = t_lift + 0.16 / sp
        t_ext = t_ch + 0.12 / sp
        t_re = t_ext + 0.15 / sp
        t_land = t_re + 0.16 / sp
        p.foot_key(side, t_lift, home)
        p.foot_key(side, t_ch, foot(s * 0.35, 0.40, 0.05, -s * 0.6, 0.8), rest=False)
        p.foot_key(side, t_ext, foot(-s * 0.05, 0.45 + p.rng.uniform(0, 0.1), 0.72, -s * 1.4, 0.9), rest=False)
        p.foot_key(side, t_re, foot(s * 0.25, 0.35, 0.10, -s * 0.6, 0.8), rest=False)
        p.foot_key(side, t_land, home)
        sf = p.feet[sup].copy()
        p.foot_key(sup, t_lift, sf)
        p.foot_key(sup, t_ext, np.r_[sf[:3], sf[3] - s * 0.6, 0.2], rest=False)
        p.foot_key(sup, t_land + 0.05, sf)
        lean = g.with_(pelvis_rot=(g.pelvis_rot[0] - s * 0.8, -0.10, s * 0.3),
                       pelvis=(px + 0.7 * (fx - px), py, pz + 0.5 * (fz - pz)), spine=(0.0, -s * 0.2, g.spine[2] - s * 0.2))
        targets, directions, mods = ("legs",), ("horizontal",), ("low",)
    p.key(t_ext, pelvis=lean.pelvis, pelvis_rot=lean.pelvis_rot, spine=lean.spine)
    t_end = t_land + 0.18 / sp
    p.set_pose(t_end, g1)
    p.pose = g1
    part = "left_foot" if side == "l" else "right_foot"
    p.finish(t_end, "kick", "attack", ("left" if side == "l" else "right",) + mods,
             active=(t_ext - 0.05 / sp, t_ext + 0.04 / sp), part=part, targets=targets, directions=directions)


def _defence(p: Performer, t_end: float, base: str, g1: Pose, mods: tuple[str, ...],
             covers: tuple[str, ...], directions: tuple[str, ...]) -> None:
    p.set_pose(t_end, g1)
    p.pose = g1
    p.finish(t_end, base, "defence", mods, covers=covers, directions=directions)


def duck(p: Performer) -> None:
    """Bend the knees and the waist to take the head under a punch; sometimes weave across."""
    sp = p.tempo(0.85, 1.2)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    depth = p.rng.uniform(0.16, 0.27)
    weave = p.rng.random() < 0.4
    side = p.rng.choice([-1.0, 1.0])
    t_down = t0 + (0.22 + 0.4 * depth) / sp
    t_end = t_down + (0.30 + 0.4 * depth) / sp
    down = {"pelvis": (g.pelvis[0] + (side * 0.06 if weave else 0.0), g.pelvis[1] - depth, g.pelvis[2] - 0.02),
            "spine": (g.spine[0] + 0.25 + depth, g.spine[1] + (side * 0.15 if weave else 0.0), g.spine[2]),
            "head": (g.head[0] - 0.25, g.head[1], g.head[2], 0.8)}
    if weave:
        t_a = t0 + 0.55 * (t_down - t0)
        p.key(t_a, pelvis=(g.pelvis[0] - side * 0.04, g.pelvis[1] - 0.6 * depth, g.pelvis[2]))
    p.key(t_down, **down)
    _defence(p, t_end, "duck", g1, (), ("head", "upper_torso"), ("front", "horizontal"))


def sway_back(p: Performer) -> None:
    """Lean back from the hips, weight on the rear foot, head out of reach."""
    sp = p.tempo(0.85, 1.2)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    amount = p.rng.uniform(0.7, 1.0)
    t_back = t0 + 0.20 / sp
    t_end = t_back + 0.30 / sp
    rear = fw.other(fw.lead_side(g))
    fx, fz = (g.rfoot if rear == "r" else g.lfoot)[:2]
    p.key(t_back, pelvis=(g.pelvis[0] + 0.25 * fx, g.pelvis[1] - 0.03, g.pelvis[2] + 0.35 * fz),
          pelvis_rot=(g.pelvis_rot[0], g.pelvis_rot[1] - 0.12 * amount, g.pelvis_rot[2]),
          spine=(g.spine[0] - 0.35 * amount, g.spine[1], g.spine[2]), head=(g.head[0] + 0.15, g.head[1], g.head[2], 0.7))
    _defence(p, t_end, "sway_back", g1, (), ("head",), ("front", "horizontal"))


def slip(p: Performer, side: str) -> None:
    """Slip the head to one side of a straight punch: lean, turn and bend the knees a little."""
    sp = p.tempo(0.9, 1.25)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = 1.0 if side == "left" else -1.0
    t_out = t0 + 0.17 / sp
    t_end = t_out + 0.24 / sp
    p.key(t_out, pelvis=(g.pelvis[0] + s * 0.05, g.pelvis[1] - 0.05, g.pelvis[2]),
          spine=(g.spine[0] + 0.10, g.spine[1] - s * 0.30, g.spine[2] + s * 0.15),
          head=(g.head[0], g.head[1], g.head[2] - s * 0.1, 0.9))
    _defence(p, t_end, "slip", g1, (side,), ("head",), ("front",))


def block(p: Performer, level: str) -> None:
    """Cover up: gloves to the forehead (``high``) or elbows down over the body (``low``), absorb, recover."""
    sp = p.tempo(0.9, 1.2)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    from .poses import posed

    covers: tuple[str, ...]
    dirs: tuple[str, ...]
    if level == "high":
        cover = posed(g.with_(head=(g.head[0] + 0.2, g.head[1], g.head[2], 1.0), pelvis=(g.pelvis[0], g.pelvis[1] - 0.03, g.pelvis[2])),
                      lfist=(0.07, 1.56, 0.16), rfist=(-0.07, 1.56, 0.16), lpole=(0.15, -1.0, 0.5), rpole=(-0.15, -1.0, 0.5))
        covers, dirs = ("head",), ("front", "horizontal")
    else:
        cover = posed(g.with_(spine=(g.spine[0] + 0.18, g.spine[1], g.spine[2] * 0.6), pelvis=(g.pelvis[0], g.pelvis[1] - 0.05, g.pelvis[2])),
                      lfist=(0.08, 1.33, 0.16), rfist=(-0.08, 1.33, 0.16), lpole=(0.2, -1.0, 0.1), rpole=(-0.2, -1.0, 0.1))
        covers, dirs = ("upper_torso", "lower_torso"), ("front", "horizontal", "upwards")
    t_up = t0 + 0.13 / sp
    t_hit = t_up + p.rng.uniform(0.06, 0.2) / sp
    t_rec = t_hit + 0.10 / sp
    t_end = t_rec + 0.28 / sp
    p.set_pose(t_up, cover, rest=False)
    p.key(t_hit, pelvis=cover.pelvis)
    p.key(t_rec, pelvis=(cover.pelvis[0], cover.pelvis[1] - 0.01, cover.pelvis[2] - 0.04), spine=np.array(cover.spine) - (0.06, 0, 0))
    _defence(p, t_end, "block", g1, (level,), covers, dirs)


def parry(p: Performer, side: str, level: str) -> None:
    """Slap an incoming punch aside with one glove: a short, quick push across and back."""
    sp = p.tempo(0.9, 1.25)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = _sign(side)
    y = 1.45 if level == "high" else 1.18
    t_out = t0 + 0.11 / sp
    t_end = t_out + 0.20 / sp
    hand = f"{side}hand"
    p.rest(t0, **{f"{hand}_body": (-s * 0.06, y, 0.42)})
    p.key(t_out, **{f"{hand}_w": [0.9], f"{side}wrist": [-0.6]},
          spine=(g.spine[0], g.spine[1], g.spine[2] - s * 0.12))
    mods = ("left" if side == "l" else "right", level)
    covers = ("head",) if level == "high" else ("upper_torso",)
    _defence(p, t_end, "parry", g1, mods, covers, ("front",))


def jump_back(p: Performer) -> None:
    t_end = fw.hop_back(p, p.rng.uniform(0.3, 0.5))
    p.finish(t_end, "jump_back", "defence", (), covers=("upper_torso", "lower_torso"), directions=("horizontal", "upwards"))


# ---- the take ---------------------------------------------------------------------------

DECK: dict[str, int] = {
    "jab": 8, "step_jab": 3, "straight": 8, "hook": 7, "uppercut": 5, "body_shot": 5, "kick": 3,
    "duck": 5, "sway_back": 4, "slip": 5, "block": 5, "parry": 4, "jump_back": 3,
    "walk_forward": 3, "walk_back": 3, "walk_sideways": 2, "walk_diagonal": 2,
    "step_forward": 3, "step_back": 3, "step_left": 2, "step_right": 2, "turn": 3, "circle": 3,
    "hit_head": 3, "hit_body": 3, "stagger": 2, "lose_balance": 2, "fall": 1,
}
"""How many of each the actor performs in one take (about 105 actions and 40 guard holds)."""


def perform(p: Performer, scale: float = 1.0, progress: object = None) -> None:
    """One take of shadow boxing: the deck shuffled, with guard holds, combinations and footwork."""
    rng = p.rng
    deck = [name for name, n in DECK.items() for _ in range(max(1, round(n * scale)))]
    order = [deck[i] for i in rng.permutation(len(deck))]
    fw.guard_hold(p, rng.uniform(0.6, 1.2))
    stance = p.guard.split("_")[0]
    prev = "guard"
    for k, name in enumerate(order):
        attack = name in ("jab", "step_jab", "straight", "hook", "uppercut", "body_shot")
        walked = p.records[-1].base == "walk"  # a fighter walks in to act, or away, seldom to stand
        chance = 0.2 if attack and prev == "attack" else (0.15 if walked else 0.35)
        if prev != "guard" and (rng.random() < chance or prev == "reaction"):
            _hold(p)
        _ACTIONS[name](p)
        prev = p.records[-1].category
        if name == "fall":
            rx.get_up(p)
        if callable(progress):
            progress(k + 1, len(order))
    if p.guard.split("_")[0] != stance:  # back to the stance the take began in: both ways between stances
        _step(p, "forward" if rng.random() < 0.5 else "back", switch=True)
    _hold(p)


def _hold(p: Performer, short: bool = False) -> None:
    rng = p.rng
    u = rng.random()
    dur = rng.uniform(0.25, 0.45) if (short or u < 0.3) else (rng.uniform(0.45, 1.2) if u < 0.9 else rng.uniform(1.2, 2.4))
    to = None
    if rng.random() < 0.2:
        stance = p.guard.split("_")[0]
        to = f"{stance}_{'low' if p.guard.endswith('high') else 'high'}"
    fw.guard_hold(p, dur, to=to)


def _lead(p: Performer) -> str:
    return fw.lead_side(p.pose)


def _step(p: Performer, direction: str, *, switch: bool = False) -> None:
    """A step ``direction``; forward and back are sometimes (``switch``: always) a switch step
    (orthodox <-> southpaw)."""
    rng = p.rng
    to = None
    if direction in ("forward", "back") and (switch or rng.random() < 0.3):
        to = _switched(p)
    dist = rng.uniform(0.2, 0.55) if to is None else rng.uniform(0.15, 0.3)
    fw.step(p, direction, dist, to=to)


def _switched(p: Performer) -> str:
    """The guard at the same height with the other foot in front."""
    stance, level = p.guard.split("_")
    return f"{'southpaw' if stance == 'orthodox' else 'orthodox'}_{level}"


def _turn_home(p: Performer) -> float:
    """A turn angle, towards the middle of the floor when far from it."""
    rng = p.rng
    ang = rng.uniform(0.4, 1.3) * rng.choice([-1.0, 1.0])
    pos = p.body[:2]
    if np.hypot(*pos) > 1.5:
        want = np.arctan2(-pos[0], -pos[1])
        diff = (want - p.body[2] + np.pi) % (2 * np.pi) - np.pi
        ang = float(np.clip(diff, -1.4, 1.4))
        if abs(ang) < 0.3:
            ang = 0.3 * np.sign(ang or 1.0)
    return ang


_ACTIONS = {
    "jab": lambda p: straight_punch(p, _lead(p), "jab"),
    "step_jab": lambda p: straight_punch(p, _lead(p), "jab", step=True),
    "straight": lambda p: straight_punch(p, fw.other(_lead(p)), "straight"),
    "hook": lambda p: hook(p, _lead(p) if p.rng.random() < 0.65 else fw.other(_lead(p))),
    "uppercut": lambda p: uppercut(p, "l" if p.rng.random() < 0.5 else "r"),
    "body_shot": lambda p: (straight_punch(p, "l" if p.rng.random() < 0.5 else "r", "body_shot", body=True)
                            if p.rng.random() < 0.5 else hook(p, "l" if p.rng.random() < 0.5 else "r", body=True)),
    "kick": lambda p: kick(p, fw.other(_lead(p)), "front" if p.rng.random() < 0.6 else "low"),
    "duck": duck,
    "sway_back": sway_back,
    "slip": lambda p: slip(p, "left" if p.rng.random() < 0.5 else "right"),
    "block": lambda p: block(p, "high" if p.rng.random() < 0.55 else "low"),
    "parry": lambda p: parry(p, "l" if p.rng.random() < 0.5 else "r", "high" if p.rng.random() < 0.65 else "low"),
    "jump_back": jump_back,
    "step_forward": lambda p: _step(p, "forward"),
    "step_back": lambda p: _step(p, "back"),
    "step_left": lambda p: _step(p, "left"),
    "step_right": lambda p: _step(p, "right"),
    "walk_forward": lambda p: gw.random_walk(p, "forward", _switched(p)),
    "walk_back": lambda p: gw.random_walk(p, "back", _switched(p)),
    "walk_sideways": lambda p: gw.random_walk(p, "sideways", _switched(p)),
    "walk_diagonal": lambda p: gw.random_walk(p, "diagonal", _switched(p)),
    "turn": lambda p: fw.turn(p, _turn_home(p)),
    "circle": lambda p: fw.circle(p, "left" if p.rng.random() < 0.5 else "right", int(p.rng.integers(2, 4))),
    "hit_head": lambda p: rx.hit_head(p, [None, "left", "right"][int(p.rng.integers(3))]),
    "hit_body": lambda p: rx.hit_body(p, [None, "left", "right"][int(p.rng.integers(3))]),
    "stagger": rx.stagger,
    "lose_balance": lambda p: rx.lose_balance(p, "left" if p.rng.random() < 0.5 else "right"),
    "fall": rx.fall,
}


def new_performer(rng: np.random.Generator, fps: float) -> Performer:
    name = "orthodox_high" if rng.random() < 0.7 else "southpaw_high"
    return Performer(fps, rng, BOXING_GUARDS[name], guards=BOXING_GUARDS, guard=name)
