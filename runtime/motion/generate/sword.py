"""Sword fighting with a one-handed sword in the right hand: cuts, thrusts, lunges, blocks, parries.

A cut is a wind-up, a fast sweep of the blade through the line of the
opponent (horizontal at head, body or leg height; vertical, top down;
diagonal, down or rising), a follow-through that stops hard, and the return
to guard.  The fist and the blade direction are keyed in the body frame
along the sweep, the trunk turning with it.  The stance is fencing-like,
right foot forward, or square with the left foot forward after a passing
step.  Modifiers ``left``/``right`` of a cut name the side it comes from.
"""

from __future__ import annotations

import numpy as np

from . import footwork as fw
from . import guardwalk as gw
from . import reactions as rx
from .performer import Performer
from .poses import SWORD_GUARDS

Key = tuple[tuple[float, float, float], tuple[float, float, float]]
"""(fist position, blade direction) in the body frame."""

# cut paths: wind-up, through the line, follow-through stop; heights are adjusted per cut
_CUTS: dict[str, list[Key]] = {
    "horizontal_right": [((-0.38, 1.42, 0.02), (-0.9, 0.25, -0.6)), ((-0.30, 1.36, 0.30), (-1.0, 0.05, 0.45)),
                         ((-0.05, 1.32, 0.48), (-0.2, 0.0, 1.0)), ((0.22, 1.30, 0.40), (0.9, -0.05, 0.6)),
                         ((0.38, 1.25, 0.12), (0.9, -0.15, -0.35))],
    "horizontal_left": [((0.22, 1.38, 0.05), (0.8, 0.3, -0.6)), ((0.20, 1.34, 0.32), (1.0, 0.05, 0.4)),
                        ((-0.02, 1.32, 0.50), (0.2, 0.0, 1.0)), ((-0.28, 1.30, 0.38), (-0.9, -0.05, 0.6)),
                        ((-0.42, 1.25, 0.10), (-0.9, -0.15, -0.35))],
    "vertical": [((-0.12, 1.76, 0.14), (0.0, 0.55, -1.0)), ((-0.08, 1.80, 0.28), (0.0, 1.0, 0.2)),
                 ((-0.05, 1.45, 0.48), (0.0, 0.25, 1.0)), ((-0.05, 1.08, 0.48), (0.0, -0.45, 1.0)),
                 ((-0.08, 0.90, 0.36), (0.05, -0.95, 0.4))],
    "diagonal_right": [((-0.32, 1.70, 0.02), (-0.5, 0.6, -0.7)), ((-0.26, 1.66, 0.25), (-0.6, 0.75, 0.3)),
                       ((-0.08, 1.38, 0.48), (-0.35, 0.25, 1.0)), ((0.15, 1.05, 0.45), (0.6, -0.5, 0.7)),
                       ((0.32, 0.92, 0.18), (0.7, -0.7, -0.15))],
    "diagonal_left": [((0.20, 1.66, 0.06), (0.55, 0.6, -0.65)), ((0.18, 1.62, 0.28), (0.6, 0.75, 0.3)),
                      ((0.0, 1.36, 0.50), (0.35, 0.25, 1.0)), ((-0.22, 1.05, 0.45), (-0.6, -0.5, 0.7)),
                      ((-0.38, 0.92, 0.16), (-0.7, -0.7, -0.15))],
    "rising_right": [((-0.35, 0.95, 0.05), (-0.6, -0.6, -0.5)), ((-0.28, 0.98, 0.30), (-0.7, -0.5, 0.5)),
                     ((-0.06, 1.22, 0.48), (-0.3, -0.1, 1.0)), ((0.15, 1.52, 0.42), (0.5, 0.55, 0.65)),
                     ((0.28, 1.68, 0.18), (0.6, 0.75, -0.2))],
}


def _sweep(p: Performer, t0: float, keys: list[Key], times: list[float], dy: float, turn: tuple[float, float]) -> None:
    """Key the fist and blade along a cut, with the chest turning from ``turn[0]`` to ``turn[1]``."""
    g = p.pose
    # the fist starts from the guard: put the first target in place before the blend begins
    (x, y, z), d = keys[0]
    p.rest(t0, rhand_body=(x, y + dy, z), blade_body=d)
    for k, ((x, y, z), d) in enumerate(keys):
        t = times[k]
        w = 1.0
        mix = k / (len(keys) - 1)
        twist = g.spine[2] + (1 - mix) * turn[0] + mix * turn[1]
        across = float(np.clip((x + 0.1) / 0.3, 0.0, 1.0))  # a fist across the body: elbow in front
        pole = (1 - across) * np.array([-1.0, -0.4, -0.2]) + across * np.array([0.0, -0.6, 1.0])
        p.key(t, rhand_body=(x, y + dy, z), blade_body=d, rhand_w=[w], rpole=pole,
              spine=(g.spine[0] + 0.05 * np.sin(np.pi * mix), g.spine[1], twist),
              pelvis_rot=(g.pelvis_rot[0] + 0.5 * ((1 - mix) * turn[0] + mix * turn[1]), g.pelvis_rot[1], g.pelvis_rot[2]))


def slash(p: Performer, kind: str, level: str = "") -> None:
    """One cut: ``horizontal_right``, ``vertical``, ``diagonal_left``, ``rising_right``... at ``level``."""
    sp = p.tempo(0.85, 1.2)
    t0 = p.begin()
    g1 = p.take_guard()
    keys = _CUTS[kind]
    dy = {"high": 0.15, "low": -0.45, "": 0.0}[level] if kind.startswith("horizontal") else 0.0
    if level == "low":
        keys = [((x, y, z), (dx, dy_ - 0.5, dz)) for (x, y, z), (dx, dy_, dz) in keys]
    t_wind = t0 + 0.26 / sp
    t_cock = t_wind + 0.10 / sp
    t_line = t_cock + 0.10 / sp
    t_thru = t_line + 0.10 / sp
    t_stop = t_thru + 0.10 / sp
    t_end = t_stop + 0.32 / sp
    side = kind.split("_")[-1]
    s = 1.0 if side == "right" else (-1.0 if side == "left" else 0.0)
    _sweep(p, t0, keys, [t_wind, t_cock, t_line, t_thru, t_stop], dy, (-0.30 * s, 0.35 * s))
    g = p.pose
    p.key(t_line, pelvis=(g.pelvis[0], g.pelvis[1] - 0.03 - (0.1 if level == "low" else 0.0), g.pelvis[2] + 0.05))
    p.key(t_wind, lhand=np.array(g.lhand) + (0.05, 0.1, -0.05))
    p.set_pose(t_end, g1)
    p.pose = g1
    axis, _, _ = kind.partition("_")
    mods: tuple[str, ...]
    dirs: tuple[str, ...]
    targets: tuple[str, ...]
    if axis == "rising":
        mods, dirs, targets = ("diagonal", side), ("upwards", "horizontal"), ("lower_torso", "upper_torso")
    elif axis == "vertical":
        mods, dirs, targets = ("vertical",), ("downwards",), ("head", "upper_torso")
    elif axis == "diagonal":
        mods, dirs, targets = ("diagonal", side), ("downwards", "horizontal"), ("head", "upper_torso")
    else:
        mods = ("horizontal", side) + ((level,) if level else ())
        dirs = ("horizontal",)
        targets = {"high": ("head",), "low": ("legs",), "": ("upper_torso",)}[level]
    p.finish(t_end, "slash", "attack", mods, active=(t_cock + 0.03 / sp, t_thru + 0.03 / sp), part="sword",
             targets=targets, directions=dirs)


def thrust(p: Performer, level: str = "", *, lunge: bool = False) -> None:
    """Drive the point straight at the opponent; with ``lunge`` the front foot shoots forward under it."""
    sp = p.tempo(0.85, 1.15)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    y = {"high": 1.48, "low": 0.98, "": 1.25}[level] + p.rng.normal(0, 0.03)
    reach = p.rng.uniform(0.62, 0.72)
    t_draw = t0 + 0.14 / sp
    t_ext = t_draw + (0.22 if lunge else 0.14) / sp
    t_end = t_ext + (0.45 if lunge else 0.28) / sp
    p.rest(t0, rhand_body=(-0.08, 1.15, 0.30), blade_body=(0.0, 0.15, 1.0))
    p.key(t_draw, rhand_w=[0.8], rhand_body=(-0.10, 1.18, 0.20), blade_body=(0.02, 0.2, 1.0))
    tip = (0.0, y - 0.05, 2.0)
    hand = np.array([-0.06, y, reach + (0.45 if lunge else 0.0)])
    d = np.array(tip) - hand
    p.key(t_ext, rhand_w=[1.0], rhand_body=hand, blade_body=d / np.linalg.norm(d),
          spine=(g.spine[0] + 0.10, g.spine[1], g.spine[2] - 0.25), clav=(g.clav[0], g.clav[1], g.clav[2] + 0.1, g.clav[3] + 0.3),
          pelvis=(g.pelvis[0], g.pelvis[1] - 0.04 - (0.14 if lunge else 0.0), g.pelvis[2] + (0.24 if lunge else 0.06)),
          lhand=np.array(g.lhand) + (0.10, -0.05, -0.25) if lunge else g.lhand)
    if lunge:
        lead = fw.lead_side(g)
        home = p.feet[lead].copy()
        b0 = p.body
        out = p.stance_foot(lead, fw.moved_body(b0, 0.0, p.rng.uniform(0.45, 0.7)), g)
        p.swing(lead, t_draw - 0.04 / sp, t_ext, out, height=0.10, pitch=-0.2)
        back = p.rng.random() < 0.7  # recover backwards into the old stance, or forwards
        if back:
            p.swing(lead, t_ext + 0.12 / sp, t_end - 0.06 / sp, home, height=0.06)
        else:
            rear = fw.other(lead)
            b1 = fw.moved_body(b0, 0.0, float(np.dot(out[[0, 2]] - home[[0, 2]], [np.sin(b0[2]), np.cos(b0[2])])))
            p.foot_key(lead, t_ext + 0.05 / sp, out)
            p.swing(rear, t_ext + 0.12 / sp, t_end - 0.06 / sp, p.stance_foot(rear, b1, g1), height=0.06)
            p.foot_key(lead, t_end - 0.06 / sp, p.stance_foot(lead, b1, g1))
            p.body_key(t_end, b1, rest=True)
            p.body = b1
    p.set_pose(t_end, g1)
    p.pose = g1
    targets: tuple[str, ...] = {"high": ("head",), "low": ("lower_torso",), "": ("upper_torso",)}[level]
    if lunge:
        targets = ("upper_torso", "lower_torso") if not level else targets
    p.finish(t_end, "lunge" if lunge else "thrust", "attack", (level,) if level else (),
             active=(t_ext - 0.06 / sp, t_ext + 0.04 / sp), part="sword", targets=targets, directions=("front",))


_BLOCKS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float], tuple[str, ...], tuple[str, ...]]] = {
    "high": ((-0.22, 1.78, 0.25), (1.0, 0.12, 0.30), ("head", "upper_torso"), ("downwards",)),
    "low": ((-0.12, 0.98, 0.38), (0.25, -1.0, 0.35), ("lower_torso", "legs"), ("horizontal", "upwards")),
    "right": ((-0.32, 1.30, 0.32), (-0.12, 1.0, 0.25), ("head", "upper_torso"), ("horizontal",)),
    "left": ((0.14, 1.28, 0.36), (0.12, 1.0, 0.25), ("head", "upper_torso"), ("horizontal",)),
}


def block(p: Performer, where: str) -> None:
    """Put the blade across the line of a cut (``high``, ``low``, ``left``, ``right``), take the blow, return."""
    sp = p.tempo(0.9, 1.2)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    hand, blade, covers, dirs = _BLOCKS[where]
    t_up = t0 + 0.18 / sp
    t_hit = t_up + p.rng.uniform(0.05, 0.18) / sp
    t_give = t_hit + 0.08 / sp
    t_end = t_give + 0.30 / sp
    p.rest(t0, rhand_body=hand, blade_body=blade)
    p.key(t_up, rhand_w=[1.0], spine=(g.spine[0], g.spine[1], g.spine[2] + (0.15 if where == "left" else 0.0)))
    p.key(t_hit, rhand_w=[1.0], rhand_body=hand)
    give = np.array(hand) + ((0.0, -0.05, -0.04) if where == "high" else (0.0, 0.0, -0.06))
    p.key(t_give, rhand_body=give, pelvis=(g.pelvis[0], g.pelvis[1] - 0.03, g.pelvis[2] - 0.03))
    if where == "high" and p.rng.random() < 0.5:  # the free hand braces the blade
        p.rest(t0, lhand_body=(0.25, 1.80, 0.42))
        p.key(t_up, lhand_w=[1.0])
        p.key(t_give, lhand_w=[1.0], lhand_body=(0.25, 1.75, 0.38))
    p.set_pose(t_end, g1)
    p.pose = g1
    mods = (where,)
    p.finish(t_end, "block", "defence", mods, covers=covers, directions=dirs)


def parry(p: Performer, side: str, level: str) -> None:
    """A beat: the point flicks ``side``-wards (``high``: up in the line, ``low``: swept down) and straight back."""
    sp = p.tempo(0.9, 1.25)
    t0 = p.begin()
    g1 = p.take_guard()
    s = 1.0 if side == "left" else -1.0
    if level == "high":
        hand, blade = (-0.04 + s * 0.08, 1.22, 0.42), (s * 0.55, 0.6, 1.0)
        covers, dirs = ("head", "upper_torso"), ("front", "horizontal")
    else:
        hand, blade = (-0.04 + s * 0.08, 1.05, 0.40), (s * 0.45, -0.7, 1.0)
        covers, dirs = ("lower_torso", "legs"), ("front", "upwards")
    t_out = t0 + 0.12 / sp
    t_end = t_out + 0.24 / sp
    p.rest(t0, rhand_body=hand, blade_body=blade)
    p.key(t_out, rhand_w=[1.0])
    p.set_pose(t_end, g1)
    p.pose = g1
    p.finish(t_end, "parry", "defence", (side, level), covers=covers, directions=dirs)


def dodge(p: Performer, side: str) -> None:
    """Take the body out of the line: a sway back and step away (``back``), or a side step with a lean."""
    d = p.rng.uniform(0.25, 0.4)
    if side == "back":
        fw.step(p, "back", d, base="dodge", category="defence", modifiers=("back",), lean=(-0.3, 0.0, 0.0),
                fields={"covers": ("upper_torso", "lower_torso"), "directions": ("front", "horizontal")})
    else:
        s = 1.0 if side == "left" else -1.0
        fw.step(p, side, d, base="dodge", category="defence", modifiers=(side,), lean=(0.08, -s * 0.3, 0.0),
                fields={"covers": ("head", "upper_torso"), "directions": ("front",)})


# ---- the take ---------------------------------------------------------------------------

DECK: dict[str, int] = {
    "slash_horizontal": 9, "slash_vertical": 6, "slash_diagonal": 8, "thrust": 7, "lunge": 4,
    "block": 10, "parry": 7, "dodge": 7,
    "walk_forward": 3, "walk_back": 3, "walk_sideways": 2, "walk_diagonal": 2,
    "step_forward": 3, "step_back": 3, "step_left": 2, "step_right": 2, "turn": 3,
    "hit_head": 3, "hit_body": 3, "stagger": 2, "lose_balance": 2, "fall": 1,
}
"""One take (about 95 actions and 40 guard holds)."""


def perform(p: Performer, scale: float = 1.0, progress: object = None) -> None:
    """One take of sword fighting: the deck shuffled, with guard holds between."""
    rng = p.rng
    deck = [name for name, n in DECK.items() for _ in range(max(1, round(n * scale)))]
    order = [deck[i] for i in rng.permutation(len(deck))]
    fw.guard_hold(p, rng.uniform(0.6, 1.2))
    stance = _stance(p)
    prev = "guard"
    for k, name in enumerate(order):
        chance = 0.15 if p.records[-1].base == "walk" else 0.35  # walking in to act, or away
        if prev != "guard" and (rng.random() < chance or prev == "reaction"):
            _hold(p)
        _ACTIONS[name](p)
        prev = p.records[-1].category
        if name == "fall":
            rx.get_up(p)
        if callable(progress):
            progress(k + 1, len(order))
    if _stance(p) != stance:  # back to the lead foot the take began with: both ways between stances
        _step(p, "forward" if rng.random() < 0.5 else "back", switch=True)
    _hold(p)


def _stance(p: Performer) -> str:
    return p.guard.split("_")[0]


def _hold(p: Performer) -> None:
    rng = p.rng
    u = rng.random()
    dur = rng.uniform(0.25, 0.45) if u < 0.3 else (rng.uniform(0.45, 1.2) if u < 0.9 else rng.uniform(1.2, 2.4))
    to = None
    if rng.random() < 0.3:
        options = [n for n in SWORD_GUARDS if n.startswith(_stance(p)) and n != p.guard]
        to = options[int(rng.integers(len(options)))]
    fw.guard_hold(p, dur, to=to)


def _step(p: Performer, direction: str, *, switch: bool = False) -> None:
    """A step ``direction``; forward and back are sometimes (``switch``: always) a passing step that
    changes the lead foot."""
    rng = p.rng
    to = None
    if direction in ("forward", "back") and (switch or rng.random() < 0.3):
        to = "left_middle" if _stance(p) == "right" else "right_middle"
    fw.step(p, direction, rng.uniform(0.2, 0.55) if to is None else rng.uniform(0.2, 0.35), to=to)


def _switched(p: Performer) -> str:
    """The guard with the other foot in front, at the same height where there is one."""
    height = p.guard.split("_")[1]
    other = "left" if _stance(p) == "right" else "right"
    return f"{other}_{height}" if f"{other}_{height}" in SWORD_GUARDS else f"{other}_middle"


def _turn(p: Performer) -> None:
    from .boxing import _turn_home

    fw.turn(p, _turn_home(p))


def _side(p: Performer) -> str:
    return "left" if p.rng.random() < 0.5 else "right"


_ACTIONS = {
    "slash_horizontal": lambda p: slash(p, f"horizontal_{_side(p)}", ["", "high", "low"][int(p.rng.integers(3))]),
    "slash_vertical": lambda p: slash(p, "vertical"),
    "slash_diagonal": lambda p: slash(p, ["diagonal_right", "diagonal_left", "rising_right"][int(p.rng.integers(3))]),
    "thrust": lambda p: thrust(p, ["", "high", "low"][int(p.rng.integers(3))]),
    "lunge": lambda p: thrust(p, "" if p.rng.random() < 0.7 else "low", lunge=True),
    "block": lambda p: block(p, ["high", "low", "left", "right"][int(p.rng.integers(4))]),
    "parry": lambda p: parry(p, _side(p), "high" if p.rng.random() < 0.6 else "low"),
    "dodge": lambda p: dodge(p, ["back", "left", "right"][int(p.rng.integers(3))]),
    "step_forward": lambda p: _step(p, "forward"),
    "step_back": lambda p: _step(p, "back"),
    "step_left": lambda p: _step(p, "left"),
    "step_right": lambda p: _step(p, "right"),
    "walk_forward": lambda p: gw.random_walk(p, "forward", _switched(p)),
    "walk_back": lambda p: gw.random_walk(p, "back", _switched(p)),
    "walk_sideways": lambda p: gw.random_walk(p, "sideways", _switched(p)),
    "walk_diagonal": lambda p: gw.random_walk(p, "diagonal", _switched(p)),
    "turn": _turn,
    "hit_head": lambda p: rx.hit_head(p, [None, "left", "right"][int(p.rng.integers(3))]),
    "hit_body": lambda p: rx.hit_body(p, [None, "left", "right"][int(p.rng.integers(3))]),
    "stagger": rx.stagger,
    "lose_balance": lambda p: rx.lose_balance(p, _side(p)),
    "fall": rx.fall,
}


def new_performer(rng: np.random.Generator, fps: float) -> Performer:
    return Performer(fps, rng, SWORD_GUARDS["right_middle"], guards=SWORD_GUARDS, guard="right_middle", sword=True)
