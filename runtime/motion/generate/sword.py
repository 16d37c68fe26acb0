"""Sword fighting with a one-handed sword in the right hand: cuts, thrusts, lunges, blocks, parries.

A cut is a wind-up, a fast sweep of the blade through the line of the
opponent (horizontal at head, body or leg height; vertical, top down;
diagonal, down or rising), a follow-through that stops hard, and the return
to guard.  The fist and the blade direction are keyed in the body frame
along the sweep, the trunk turning with it.  The stance is fencing-like,
right foot forward, or square with the left foot forward after a passing
step.  Modifiers ``left``/``right`` of a cut name the side it comes from.

The cut paths (``_CUTS``) and block positions (``_BLOCKS``) are tables of key
poses; each action's other knobs are a frozen dataclass (ours, tuned by eye),
in the units of ``reactions``: seconds at tempo 1, metres in the body frame,
radians; ``s`` is 1 for the left side, -1 for the right; a pair ``(lo, hi)`` is
the range of a uniform draw.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import footwork as fw
from . import guardwalk as gw
from . import reactions as rx
from .boxing import turn_home
from .performer import Performer
from .poses import SWORD_GUARDS, Vec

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


SWEEP_ACROSS = (0.1, 0.3)
"""Along a cut, the elbow comes from out at the side to in front as the fist's x goes from minus the
first to the second less the first (a fist across the body has its elbow in front)."""
SWEEP_POLE_OUT = (-1.0, -0.4, -0.2)
"""The elbow pole with the fist on the sword side, body frame ..."""
SWEEP_POLE_IN = (0.0, -0.6, 1.0)
"""... and with the fist across the body."""
SWEEP_LEAN = 0.05
"""The chest pitches forward by up to this through the middle of a cut."""
SWEEP_HIP_SHARE = 0.5
"""The pelvis turns this fraction of the chest's turn along a cut."""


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
        across = float(np.clip((x + SWEEP_ACROSS[0]) / SWEEP_ACROSS[1], 0.0, 1.0))  # a fist across the body: elbow in front
        pole = (1 - across) * np.array(SWEEP_POLE_OUT) + across * np.array(SWEEP_POLE_IN)
        p.key(t, rhand_body=(x, y + dy, z), blade_body=d, rhand_w=[w], rpole=pole,
              spine=(g.spine[0] + SWEEP_LEAN * np.sin(np.pi * mix), g.spine[1], twist),
              pelvis_rot=(g.pelvis_rot[0] + SWEEP_HIP_SHARE * ((1 - mix) * turn[0] + mix * turn[1]), g.pelvis_rot[1],
                          g.pelvis_rot[2]))


@dataclass(frozen=True)
class Slash:
    """``slash``: wind-up, cock, through the line, follow-through, stop, back to guard."""

    tempo: tuple[float, float] = (0.85, 1.2)
    level: tuple[float, float] = (0.15, -0.45)
    """A horizontal cut at ``high`` or ``low`` level moves its path up or down by this ..."""
    low_tilt: float = 0.5
    """... and a low one points the blade this much further down."""
    times: tuple[float, float, float, float, float, float] = (0.26, 0.10, 0.10, 0.10, 0.10, 0.32)
    """From the start to the wind-up, then the cock, the line, through it, the stop and the guard."""
    turn: Vec = (0.30, 0.35)
    """The chest turns from this much away (times ``-s``, ``s`` 1 for a cut from the right) to this much
    through (times ``s``)."""
    line_sink: float = 0.03
    """In the line: the hips this much down ..."""
    low_sink: float = 0.1
    """... this much more for a low cut ..."""
    line_forward: float = 0.05
    """... and this far forward."""
    free_hand: Vec = (0.05, 0.1, -0.05)
    """The free hand moves out, up and back with the wind-up, for balance."""
    active: Vec = (0.03, 0.03)
    """Dangerous from this long after the cock to this long after the line."""


SLASH = Slash()


def slash(p: Performer, kind: str, level: str = "", k: Slash = SLASH) -> None:
    """One cut: ``horizontal_right``, ``vertical``, ``diagonal_left``, ``rising_right``... at ``level``."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g1 = p.take_guard()
    keys = _CUTS[kind]
    dy = {"high": k.level[0], "low": k.level[1], "": 0.0}[level] if kind.startswith("horizontal") else 0.0
    if level == "low":
        keys = [((x, y, z), (dx, dy_ - k.low_tilt, dz)) for (x, y, z), (dx, dy_, dz) in keys]
    wind, cock, line, thru, stop, back = k.times
    t_wind = t0 + wind / sp
    t_cock = t_wind + cock / sp
    t_line = t_cock + line / sp
    t_thru = t_line + thru / sp
    t_stop = t_thru + stop / sp
    t_end = t_stop + back / sp
    side = kind.split("_")[-1]
    s = 1.0 if side == "right" else (-1.0 if side == "left" else 0.0)
    _sweep(p, t0, keys, [t_wind, t_cock, t_line, t_thru, t_stop], dy, (-k.turn[0] * s, k.turn[1] * s))
    g = p.pose
    p.key(t_line, pelvis=(g.pelvis[0], g.pelvis[1] - k.line_sink - (k.low_sink if level == "low" else 0.0),
                          g.pelvis[2] + k.line_forward))
    p.key(t_wind, lhand=np.array(g.lhand) + k.free_hand)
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
    p.finish(t_end, "slash", "attack", mods, active=(t_cock + k.active[0] / sp, t_thru + k.active[1] / sp), part="sword",
             targets=targets, directions=dirs)


@dataclass(frozen=True)
class Thrust:
    """``thrust`` and ``lunge``: the point driven straight at the opponent; pairs are (thrust, lunge)."""

    tempo: tuple[float, float] = (0.85, 1.15)
    height: tuple[float, float, float] = (1.48, 0.98, 1.25)
    """Height of the fist at extension: ``high``, ``low``, middle ..."""
    height_scatter: float = 0.03
    """... give or take this standard deviation."""
    reach: tuple[float, float] = (0.62, 0.72)
    """The fist ends this far in front ..."""
    lunge_reach: float = 0.45
    """... and this much further in a lunge."""
    draw: float = 0.14
    """From the start to the fist drawn back ..."""
    extend: Vec = (0.14, 0.22)
    """... to full extension ..."""
    recover: Vec = (0.28, 0.45)
    """... and back to guard."""
    ready: tuple[Vec, Vec] = ((-0.08, 1.15, 0.30), (0.0, 0.15, 1.0))
    """Fist and blade direction at the start, body frame ..."""
    drawn: tuple[Vec, Vec] = ((-0.10, 1.18, 0.20), (0.02, 0.2, 1.0))
    """... and drawn back ..."""
    drawn_w: float = 0.8
    """... the fist following those targets by this much."""
    point: Vec = (0.0, 0.05, 2.0)
    """The blade points at x, this far below the fist's height, z ..."""
    hand_x: float = -0.06
    """... with the fist at this x."""
    spine: Vec = (0.10, 0.25)
    """At extension: the chest pitched forward and twisted into the thrust (times -1) ..."""
    shrug: Vec = (0.1, 0.3)
    """... the sword arm's clavicle raised and pushed forward ..."""
    sink: float = 0.04
    """... the hips this much down ..."""
    lunge_sink: float = 0.14
    """... this much more in a lunge ..."""
    forward: Vec = (0.06, 0.24)
    """... and this far forward."""
    lunge_free_hand: Vec = (0.10, -0.05, -0.25)
    """In a lunge the free hand is flung out, down and back."""
    lunge: tuple[float, float] = (0.45, 0.7)
    """A lunge's front foot lands this far forward ..."""
    lunge_early: float = 0.04
    """... leaving this long before the fist is drawn back ..."""
    lunge_lift: float = 0.10
    """... clearing this height ..."""
    lunge_pitch: float = -0.2
    """... toes up by this at the top."""
    back_chance: float = 0.7
    """Chance of recovering backwards into the old stance (else forwards, the rear foot following)."""
    recover_after: float = 0.12
    """The recovering foot leaves this long after extension ..."""
    recover_early: float = 0.06
    """... and lands this long before the end ..."""
    recover_lift: float = 0.06
    """... clearing this height."""
    hold_front: float = 0.05
    """Recovering forwards, the front foot stays planted from this long after extension."""
    active: Vec = (0.06, 0.04)
    """Dangerous from this long before full extension to this long after."""


THRUST = Thrust()


def thrust(p: Performer, level: str = "", *, lunge: bool = False, k: Thrust = THRUST) -> None:
    """Drive the point straight at the opponent; with ``lunge`` the front foot shoots forward under it."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    i = 1 if lunge else 0  # (thrust, lunge) knobs
    y = {"high": k.height[0], "low": k.height[1], "": k.height[2]}[level] + p.rng.normal(0, k.height_scatter)
    reach = p.rng.uniform(*k.reach)
    t_draw = t0 + k.draw / sp
    t_ext = t_draw + k.extend[i] / sp
    t_end = t_ext + k.recover[i] / sp
    p.rest(t0, rhand_body=k.ready[0], blade_body=k.ready[1])
    p.key(t_draw, rhand_w=[k.drawn_w], rhand_body=k.drawn[0], blade_body=k.drawn[1])
    tip = (k.point[0], y - k.point[1], k.point[2])
    hand = np.array([k.hand_x, y, reach + (k.lunge_reach if lunge else 0.0)])
    d = np.array(tip) - hand
    p.key(t_ext, rhand_w=[1.0], rhand_body=hand, blade_body=d / np.linalg.norm(d),
          spine=(g.spine[0] + k.spine[0], g.spine[1], g.spine[2] - k.spine[1]),
          clav=(g.clav[0], g.clav[1], g.clav[2] + k.shrug[0], g.clav[3] + k.shrug[1]),
          pelvis=(g.pelvis[0], g.pelvis[1] - k.sink - (k.lunge_sink if lunge else 0.0), g.pelvis[2] + k.forward[i]),
          lhand=np.array(g.lhand) + k.lunge_free_hand if lunge else g.lhand)
    if lunge:
        lead = fw.lead_side(g)
        home = p.feet[lead].copy()
        b0 = p.body
        out = p.stance_foot(lead, fw.moved_body(b0, 0.0, p.rng.uniform(*k.lunge)), g)
        p.swing(lead, t_draw - k.lunge_early / sp, t_ext, out, height=k.lunge_lift, pitch=k.lunge_pitch)
        back = p.rng.random() < k.back_chance  # recover backwards into the old stance, or forwards
        if back:
            p.swing(lead, t_ext + k.recover_after / sp, t_end - k.recover_early / sp, home, height=k.recover_lift)
        else:
            rear = fw.other(lead)
            b1 = fw.moved_body(b0, 0.0, float(np.dot(out[[0, 2]] - home[[0, 2]], [np.sin(b0[2]), np.cos(b0[2])])))
            p.foot_key(lead, t_ext + k.hold_front / sp, out)
            p.swing(rear, t_ext + k.recover_after / sp, t_end - k.recover_early / sp, p.stance_foot(rear, b1, g1),
                    height=k.recover_lift)
            p.foot_key(lead, t_end - k.recover_early / sp, p.stance_foot(lead, b1, g1))
            p.body_key(t_end, b1, rest=True)
            p.body = b1
    p.set_pose(t_end, g1)
    p.pose = g1
    targets: tuple[str, ...] = {"high": ("head",), "low": ("lower_torso",), "": ("upper_torso",)}[level]
    if lunge:
        targets = ("upper_torso", "lower_torso") if not level else targets
    p.finish(t_end, "lunge" if lunge else "thrust", "attack", (level,) if level else (),
             active=(t_ext - k.active[0] / sp, t_ext + k.active[1] / sp), part="sword", targets=targets,
             directions=("front",))


_BLOCKS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float], tuple[str, ...], tuple[str, ...]]] = {
    "high": ((-0.22, 1.78, 0.25), (1.0, 0.12, 0.30), ("head", "upper_torso"), ("downwards",)),
    "low": ((-0.12, 0.98, 0.38), (0.25, -1.0, 0.35), ("lower_torso", "legs"), ("horizontal", "upwards")),
    "right": ((-0.32, 1.30, 0.32), (-0.12, 1.0, 0.25), ("head", "upper_torso"), ("horizontal",)),
    "left": ((0.14, 1.28, 0.36), (0.12, 1.0, 0.25), ("head", "upper_torso"), ("horizontal",)),
}
"""Per block: the fist and the blade direction (body frame), what it covers and from which directions."""


@dataclass(frozen=True)
class Block:
    """``block``: the blade across the line of a cut (``_BLOCKS``), the blow taken, back to guard."""

    tempo: tuple[float, float] = (0.9, 1.2)
    up: float = 0.18
    """From the start to the blade in place ..."""
    wait: tuple[float, float] = (0.05, 0.18)
    """... to the blow landing ..."""
    give: float = 0.08
    """... to the arm giving under it ..."""
    recover: float = 0.30
    """... and back to guard."""
    left_twist: float = 0.15
    """A block on the left twists the chest this much."""
    high_give: Vec = (0.0, -0.05, -0.04)
    """The fist gives this way under a blow on a high block ..."""
    give_back: Vec = (0.0, 0.0, -0.06)
    """... and this way under the others ..."""
    give_hips: Vec = (0.03, 0.03)
    """... the hips this much down and back."""
    brace_chance: float = 0.5
    """Chance that the free hand braces the blade of a high block ..."""
    brace: Vec = (0.25, 1.80, 0.42)
    """... the free hand there, body frame ..."""
    braced: Vec = (0.25, 1.75, 0.38)
    """... pushed there as the arm gives."""


BLOCK = Block()


def block(p: Performer, where: str, k: Block = BLOCK) -> None:
    """Put the blade across the line of a cut (``high``, ``low``, ``left``, ``right``), take the blow, return."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    hand, blade, covers, dirs = _BLOCKS[where]
    t_up = t0 + k.up / sp
    t_hit = t_up + p.rng.uniform(*k.wait) / sp
    t_give = t_hit + k.give / sp
    t_end = t_give + k.recover / sp
    p.rest(t0, rhand_body=hand, blade_body=blade)
    p.key(t_up, rhand_w=[1.0], spine=(g.spine[0], g.spine[1], g.spine[2] + (k.left_twist if where == "left" else 0.0)))
    p.key(t_hit, rhand_w=[1.0], rhand_body=hand)
    give = np.array(hand) + (k.high_give if where == "high" else k.give_back)
    p.key(t_give, rhand_body=give, pelvis=(g.pelvis[0], g.pelvis[1] - k.give_hips[0], g.pelvis[2] - k.give_hips[1]))
    if where == "high" and p.rng.random() < k.brace_chance:  # the free hand braces the blade
        p.rest(t0, lhand_body=k.brace)
        p.key(t_up, lhand_w=[1.0])
        p.key(t_give, lhand_w=[1.0], lhand_body=k.braced)
    p.set_pose(t_end, g1)
    p.pose = g1
    mods = (where,)
    p.finish(t_end, "block", "defence", mods, covers=covers, directions=dirs)


@dataclass(frozen=True)
class Parry:
    """``parry``: a beat, the point flicked to a side (``s`` 1 to the left) and straight back."""

    tempo: tuple[float, float] = (0.9, 1.25)
    hand_x: Vec = (-0.04, 0.08)
    """The fist at this x plus ``s`` times this ..."""
    high_hand: Vec = (1.22, 0.42)
    """... at this height and forward for a high parry ..."""
    low_hand: Vec = (1.05, 0.40)
    """... or a low one ..."""
    high_blade: Vec = (0.55, 0.6, 1.0)
    """... the blade up in the line (x times ``s``) ..."""
    low_blade: Vec = (0.45, -0.7, 1.0)
    """... or swept down (x times ``s``)."""
    out: float = 0.12
    """From the start to the beat ..."""
    recover: float = 0.24
    """... and back to guard."""


PARRY = Parry()


def parry(p: Performer, side: str, level: str, k: Parry = PARRY) -> None:
    """A beat: the point flicks ``side``-wards (``high``: up in the line, ``low``: swept down) and straight back."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g1 = p.take_guard()
    s = 1.0 if side == "left" else -1.0
    if level == "high":
        hand, blade = ((k.hand_x[0] + s * k.hand_x[1], k.high_hand[0], k.high_hand[1]),
                       (s * k.high_blade[0], k.high_blade[1], k.high_blade[2]))
        covers, dirs = ("head", "upper_torso"), ("front", "horizontal")
    else:
        hand, blade = ((k.hand_x[0] + s * k.hand_x[1], k.low_hand[0], k.low_hand[1]),
                       (s * k.low_blade[0], k.low_blade[1], k.low_blade[2]))
        covers, dirs = ("lower_torso", "legs"), ("front", "upwards")
    t_out = t0 + k.out / sp
    t_end = t_out + k.recover / sp
    p.rest(t0, rhand_body=hand, blade_body=blade)
    p.key(t_out, rhand_w=[1.0])
    p.set_pose(t_end, g1)
    p.pose = g1
    p.finish(t_end, "parry", "defence", (side, level), covers=covers, directions=dirs)


DODGE = (0.25, 0.4)
"""Range of a dodge's step, metres."""
DODGE_BACK_LEAN = (-0.3, 0.0, 0.0)
"""A dodge back sways the trunk back (``footwork.step``'s lean) ..."""
DODGE_SIDE_LEAN = (0.08, 0.3)
"""... a side dodge leans forward by the first and away by the second (times ``-s``)."""


def dodge(p: Performer, side: str) -> None:
    """Take the body out of the line: a sway back and step away (``back``), or a side step with a lean."""
    d = p.rng.uniform(*DODGE)
    if side == "back":
        fw.step(p, "back", d, base="dodge", category="defence", modifiers=("back",), lean=DODGE_BACK_LEAN,
                fields={"covers": ("upper_torso", "lower_torso"), "directions": ("front", "horizontal")})
    else:
        s = 1.0 if side == "left" else -1.0
        fw.step(p, side, d, base="dodge", category="defence", modifiers=(side,),
                lean=(DODGE_SIDE_LEAN[0], -s * DODGE_SIDE_LEAN[1], 0.0),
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

OPENING_HOLD = (0.6, 1.2)
"""Range of the guard held at the start of a take, seconds."""
HOLD_CHANCE = (0.15, 0.35)
"""Chance of a guard hold between actions: after a walk (walking in to act, or away), after anything
else.  A reaction is always followed by one."""
HOLD_SHORT = (0.25, 0.45)
"""Range of a short guard hold, seconds ..."""
HOLD_MEDIUM = (0.45, 1.2)
"""... of a medium one ..."""
HOLD_LONG = (1.2, 2.4)
"""... and of a long one."""
HOLD_SHORT_SHARE = 0.3
"""The share of short holds ..."""
HOLD_MEDIUM_UNTIL = 0.9
"""... and of short and medium together: one hold in ten is long."""
GUARD_CHANGE = 0.3
"""Chance that a guard hold moves to another guard of the same stance."""
PASSING_CHANCE = 0.3
"""Chance that a step forward or back is a passing step (the other foot ends in front) ..."""
STEP = (0.2, 0.55)
"""... range of a step's length, metres ..."""
PASSING_STEP = (0.2, 0.35)
"""... and of a passing step's."""
MIDDLE_LUNGE = 0.7
"""Chance that a lunge goes to the body (else low)."""
HIGH_PARRY = 0.6
"""Chance that a parry is high."""


def perform(p: Performer, scale: float = 1.0, progress: object = None) -> None:
    """One take of sword fighting: the deck shuffled, with guard holds between."""
    rng = p.rng
    deck = [name for name, n in DECK.items() for _ in range(max(1, round(n * scale)))]
    order = [deck[i] for i in rng.permutation(len(deck))]
    fw.guard_hold(p, rng.uniform(*OPENING_HOLD))
    stance = _stance(p)
    prev = "guard"
    for k, name in enumerate(order):
        chance = HOLD_CHANCE[0] if p.records[-1].base == "walk" else HOLD_CHANCE[1]  # walking in to act, or away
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
    dur = (rng.uniform(*HOLD_SHORT) if u < HOLD_SHORT_SHARE
           else (rng.uniform(*HOLD_MEDIUM) if u < HOLD_MEDIUM_UNTIL else rng.uniform(*HOLD_LONG)))
    to = None
    if rng.random() < GUARD_CHANGE:
        options = [n for n in SWORD_GUARDS if n.startswith(_stance(p)) and n != p.guard]
        to = options[int(rng.integers(len(options)))]
    fw.guard_hold(p, dur, to=to)


def _step(p: Performer, direction: str, *, switch: bool = False) -> None:
    """A step ``direction``; forward and back are sometimes (``switch``: always) a passing step that
    changes the lead foot."""
    rng = p.rng
    to = None
    if direction in ("forward", "back") and (switch or rng.random() < PASSING_CHANCE):
        to = "left_middle" if _stance(p) == "right" else "right_middle"
    fw.step(p, direction, rng.uniform(*STEP) if to is None else rng.uniform(*PASSING_STEP), to=to)


def _switched(p: Performer) -> str:
    """The guard with the other foot in front, at the same height where there is one."""
    height = p.guard.split("_")[1]
    other = "left" if _stance(p) == "right" else "right"
    return f"{other}_{height}" if f"{other}_{height}" in SWORD_GUARDS else f"{other}_middle"


def _turn(p: Performer) -> None:
    fw.turn(p, turn_home(p))


def _side(p: Performer) -> str:
    return "left" if p.rng.random() < 0.5 else "right"


_ACTIONS = {
    "slash_horizontal": lambda p: slash(p, f"horizontal_{_side(p)}", ["", "high", "low"][int(p.rng.integers(3))]),
    "slash_vertical": lambda p: slash(p, "vertical"),
    "slash_diagonal": lambda p: slash(p, ["diagonal_right", "diagonal_left", "rising_right"][int(p.rng.integers(3))]),
    "thrust": lambda p: thrust(p, ["", "high", "low"][int(p.rng.integers(3))]),
    "lunge": lambda p: thrust(p, "" if p.rng.random() < MIDDLE_LUNGE else "low", lunge=True),
    "block": lambda p: block(p, ["high", "low", "left", "right"][int(p.rng.integers(4))]),
    "parry": lambda p: parry(p, _side(p), "high" if p.rng.random() < HIGH_PARRY else "low"),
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
