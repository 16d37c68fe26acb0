"""The classifier: each segment of a session labelled with a base tag, its category and modifiers.

NOTES.md: segments are classified "by the trajectories of the joints with
large acceleration".  ``features.measure`` reduces those trajectories (fists,
feet, blade tip, head, root) to numbers in the segment's action frame; the
rules below read them in a fixed order, first match wins, the way a person
would: is the body going down or getting up?  Does a foot fly up (a kick)?
Do both feet leave the floor (a jump)?  Does a fist shoot out fast and far
(a punch, then which: low = body shot, sweeping across = hook, rising =
uppercut, lead hand = jab, rear hand = straight)?  Does the head snap back
(hit), drop (duck), lean back (sway back) or aside (slip)?  Does the body
travel (a step, which way) or turn?  Is it moving at all (block, parry) or
holding guard?  Before all that (after a kick or a jump): do several steps carry
the body a good way, facing the front, guard kept (a walk, and which way)?

Sword: the blade's point (or, on a skeleton without a sword joint, the
sword hand standing in for it) sweeping a long path fast is a slash
(vertical, horizontal or diagonal by how it travels), driving forward with
the arm stretched a thrust, with the front foot shooting out a lunge; moving
away and back a block or, quicker, a parry; a step leaning away a dodge;
several steps in guard a walk, as in boxing.
Running: a gait cycle is walk, run or sprint by its speed at the end (the
speed it ran into), a turn when the heading changes, a dodge when it cuts
sideways leaning, a catch when both fists reach out in front, a stumble when
the trunk pitches forward and slows; from standing: turn, catch (both fists
out in front), side step (aside, leaning out and back), a step (which way the
root went), stand; a stop ends still (or, with both fists out, is a catch
from a walk).

Every threshold is a named constant in ``RULES`` (lengths in metres and
speeds in m/s for a body of size 1; heights of fists relative to the
standing shoulder height).  Relative to the performer: the features are
divided by the body's size, so the rules hold for a child as for an adult;
and a capture made at fewer than 60 frames a second sees a blow's peak
speed blurred, so the limb speeds are scaled by ``capture_factor`` of its
frame rate (``rules_for``; exactly ``RULES`` at 60 fps and above).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from .annotations import ActionAnnotation
from .features import Hand, SegmentFeatures, measure
from .signals import Signals
from .vocabulary import BUILTIN

__all__ = ["RULES", "Rules", "capture_factor", "capture_rate", "classify", "classify_segment", "rules_for"]


@dataclass(frozen=True)
class Rules:
    """The classifier's thresholds."""

    down: float = 0.5
    """Lying or sitting: root height below this fraction of standing."""
    up: float = 0.75
    """Standing again: root height above this fraction."""
    kick_lift: float = 0.25
    """A kick lifts a foot this high, metres."""
    kick_flight: int | None = None
    """Captured takes only (``rules_for``): a kick keeps a foot on the floor, fewer frames of flight than
    this (a dash's running strides lift a heel as high as a kick; the generated performers never run in
    a fighting library, and keep the rule as it was: None, no limit)."""
    run_is_walk: bool = False
    """Captured takes only (``rules_for``): running strides (with flight) are a walk in the fighting
    vocabularies, which have no run (a performer's dash; the generated fighters never run)."""
    kick_speed: float = 4.0
    """... with the foot's tip this fast, m/s."""
    flight: int = 4
    """A jump: this many frames with neither foot down."""
    jump_back: float = 0.10
    """... travelling this far backwards."""
    stagger: float = 0.45
    """A stagger travels this far backwards in three steps or more."""
    lose_balance_side: float = 0.12
    """A loss of balance travels this far sideways ..."""
    lose_balance_roll: float = 0.22
    """... with the trunk leaning this far sideways (rad)."""
    circle_lifts: int = 4
    """Circling: this many foot lifts or more (two steps round the opponent)."""
    turn: float = 0.30
    """A turn changes the heading by this much, rad."""
    punch_extension: float = 0.75
    """A punch stretches the arm to this fraction of its length ..."""
    punch_speed: float = 4.5
    """... with the fist this fast, m/s ..."""
    punch_reach: float = 0.25
    """... and this far forward, metres."""
    body_height: float = 0.93
    """A punch lower than this (fist height / standing shoulder height) is a body shot."""
    hook_across: float = 0.17
    """A hook sweeps the fist across the body this far, metres ..."""
    hook_extension: float = 0.45
    """... with the arm bent, stretched to at least this fraction of its length ..."""
    hook_speed: float = 6.0
    """... the fist this fast, m/s."""
    uppercut_lift: float = 0.22
    """An uppercut drives the fist up this far ..."""
    uppercut_up_speed: float = 1.8
    """... this fast upwards, m/s ..."""
    uppercut_dip: float = 0.05
    """... with the head dipping this far (the legs drive it)."""
    min_attack_time: float = 0.45
    """Seconds: uppercuts, blocks, ducks last at least this long (a parry is quicker)."""
    snap: float = 9.0
    """A hit snaps the head against the chest at this acceleration, m/s^2, in its first 0.25 s."""
    hit_back: float = 0.05
    """... throwing the head back this far (a hit to the head), metres."""
    fold_drop: float = 0.12
    """A hit to the body folds the trunk: the head drops this far ..."""
    fold_pitch: float = 0.15
    """... and the trunk bends forward this far, rad."""
    duck_drop: float = 0.17
    """A duck takes the head down this far, metres ..."""
    duck_pitch: float = 0.15
    """... bending forward this far, rad."""
    sway_back: float = 0.09
    """A sway back takes the head back this far, metres ..."""
    sway_pitch: float = 0.15
    """... bending the trunk back this far, rad."""
    slip_side: float = 0.10
    """A slip takes the head aside this far, metres."""
    step: float = 0.12
    """A step travels this far, metres."""
    step_foot: float | None = None
    """Captured takes only (``rules_for``): a step also sets a foot down this far from where it was, metres,
    however little the root follows it (a boxer's step to the side with the back foot dragging after it).
    The generated fighters keep the root's rule (None)."""
    walk: float = 0.40
    """A walk in guard travels this far, metres ..."""
    walk_lifts: int = 3
    """... lifting the feet this many times or more (several steps) ..."""
    cycle_lifts: int | None = None
    """Captured takes only (``rules_for``): a walk on the move at both ends (the root at least ``moving``
    fast over its first and last 15 %: a gait cycle cut out of a longer walk, ``analyzer._gait_cycles``)
    needs only this many foot lifts; one cycle is two steps.  The generated fighters keep ``walk_lifts``
    (None)."""
    walk_turn: float = 0.5
    """... facing the same way (turning less than this, rad) ..."""
    walk_curve: float = 0.3
    """... in boxing, where circling curves round an opponent 1.2 m ahead (about 0.8 rad a metre),
    curving less than this (rad per metre) ..."""
    walk_snap: float = 9.0
    """... the head never snapped this hard (m/s^2; a stagger is pushed) ..."""
    walk_roll: float = 0.22
    """... and the trunk leaning aside less than this (rad; a loss of balance leans more)."""
    active: float = 0.8
    """Something happens: the mean joint speed peaks above this, m/s."""
    parry_speed: float = 2.0
    """A parry, quicker than ``min_attack_time``: one fist this fast ..."""
    parry_across: float = 0.09
    """... pushing across this far, metres ..."""
    parry_reach: float = 0.30
    """... reaching forward less than this ..."""
    parry_other: float = 1.2
    """... while the other fist stays (slower than this, m/s)."""
    high: float = 1.06
    """A block or parry above this fist height (over shoulder height) is high."""
    lunge_foot: float = 0.42
    """A lunge shoots the front foot this far forward, metres ..."""
    lunge_extension: float = 0.92
    """... the arm and blade stretched to this fraction of their length (a long step in guard, the point
    carried forward, is not a lunge) ..."""
    thrust_reach: float = 0.22
    """... and a thrust (or lunge) drives the blade's point this far forward ..."""
    thrust_extension: float = 0.87
    """... the arm and blade stretched to this fraction of their length."""
    slash_path: float = 5.0
    """A cut sweeps the blade's point along a path this long, metres ..."""
    slash_speed: float = 12.0
    """... this fast, m/s."""
    beat_time: float = 0.52
    """Seconds: a sword parry (a beat) is quicker than this, a block slower."""
    blade_excursion: float = 0.3
    """A block or parry moves the point this far away and back (ending within half of it)."""
    dodge_lean: float = 0.10
    """A dodge is a step with the trunk leaning this far (rad) away from the blow."""
    lean_and_back: bool = False
    """Captured takes only (``rules_for``): a dodge's lean is a lean out and back again (``trunk_sway``,
    ``trunk_back_sway``), not a trunk that ends otherwise than it started (a swordsman straightening up from
    his cut as he steps back).  The generated swordsmen start every action upright and keep the rule (False)."""
    thrust_speed: float | None = None
    """Captured takes only (``rules_for``): a thrust drives the point this fast, m/s (a guard's hands creeping
    forward 10 cm are no thrust).  The generated swordsmen keep the rule without it (None)."""
    hand_for_blade: float = 0.37
    """Without a sword joint the sword hand stands for the blade's point: its distances are about this
    fraction of the point's (a 0.55 m arm and a 0.95 m blade turning about the shoulder) ..."""
    hand_speed_for_blade: float = 0.25
    """... and its speeds this fraction (the wrist turns the blade too)."""
    moving: float = 0.4
    """Running vocabulary: the body is on the move when the root's floor speed at either end of the
    segment is at least this, m/s ..."""
    still_speed: float = 0.45
    """... and has stopped when it ends slower than this."""
    turn_in_place: float = 0.45
    """A turn from standing changes the heading this much, rad."""
    side_step_sway: float = 0.06
    """A side step (a defence) leans the trunk out of the way and back this far (rad); a step aside
    to square up stays upright."""
    grab_reach: float = 0.45
    """A catch holds both fists this far in front of the chest, metres."""
    stumble_pitch: float = 0.11
    """A stumble pitches the trunk forward this far (rad) and slows down."""
    running_turn: float = 0.42
    """A turn on the run changes the heading this much over one gait cycle, rad."""
    dodge_side: float = 0.33
    """A dodge on the run cuts this far sideways ..."""
    dodge_roll: float = 0.18
    """... leaning this far (rad) ..."""
    dodge_turn: float = 0.12
    """... and carries on the same way, turning less than this (rad); drifting off while turning is no dodge."""
    run: float = 2.3
    """A gait cycle that ends faster than this is running (m/s) ..."""
    sprint: float = 4.6
    """... and faster than this sprinting; slower is walking."""


RULES = Rules()

CAPTURED_TURN = 0.5
"""Radians: a captured take's least turn (``rules_for``; the generated fighters' is ``Rules.turn``).  Ours,
measured on the Bandai Namco jabs: a real boxer's stance pivots 0.31-0.37 rad into a stepping jab and back
out of it with the step back, and that is a jab and a step, not a turn."""

CAPTURED_CYCLE_LIFTS = 2
"""Foot lifts of a captured gait cycle (``Rules.cycle_lifts``): one cycle, left touchdown to left
touchdown, lifts each foot once (ours: the Bandai Namco walk to the right's middle cycle counted two and
read as a step)."""

CAPTURED_STEP_FOOT = 0.15
"""Metres (body size 1): a captured step sets a foot down this far from where it was (``Rules.step_foot``).
Ours, measured on the Bandai Namco takes: a guard's feet shift 6 cm at most between the steps, the steps set a
foot down 21-39 cm away (a step to the right after a kick: the right foot 21 cm, the root 11 cm)."""

CAPTURED_THRUST_SPEED = 4.0
"""m/s, the blade's point (``Rules.thrust_speed``; the sword hand standing in for it, ``hand_speed_for_blade``
of it: 1 m/s).  Ours: the Bandai Namco swordsman's hands creep 10 cm forward in his guard at 0.44 m/s and
read as a thrust; CMU 02_09's thrusts drive the hand at 2.4-3.5 m/s."""

LIMB_SPEEDS = ("kick_speed", "punch_speed", "hook_speed", "uppercut_up_speed", "parry_speed", "slash_speed")
"""The rules' least peak speeds of a fist, a foot or the blade: measured on a capture's frames, a peak
reads lower at a lower frame rate (``capture_factor``).  Upper bounds (``parry_other``) stay: a blurred
peak only passes them more easily."""
LIMB_ACCELERATIONS = ("snap",)
"""The rules' least peak accelerations (of the head): they read lower still (the factor squared);
``walk_snap`` is an upper bound and stays."""
STRIKE_SIGMA = 0.03
"""Seconds: the fast phase of a blow, a Gaussian pulse of the limb's speed with this standard deviation
(ours: the Bandai Namco punches and the generated boxers' peak over about 0.07 s at half speed)."""
RULES_FPS = 60.0
"""The frame rate the rules were tuned at (the generated sessions; CMU's 120 fps is analysed at 60)."""


def capture_factor(fps: float) -> float:
    """How much of a blow's peak speed a capture at ``fps`` keeps, relative to one at ``RULES_FPS``.

    A central difference over the frames either side averages the speed over two frame times; for a
    Gaussian pulse of standard deviation ``s`` that keeps ``sqrt(2 pi) s / (2 dt) erf(dt / (s sqrt 2))``
    of the peak (``dt = 1 / fps``).  Resampling a 30 fps capture to 60 fps interpolates between its
    frames and restores nothing.  1 at ``RULES_FPS`` and above (so the built-in libraries keep their
    rules exactly); 0.87 at 30 fps, 0.72 at 20 fps.
    """
    if not (fps > 0) or fps >= RULES_FPS:
        return 1.0

    def kept(f: float) -> float:
        dt = 1.0 / f
        return math.sqrt(2 * math.pi) * STRIKE_SIGMA / (2 * dt) * math.erf(dt / (STRIKE_SIGMA * math.sqrt(2)))

    return kept(fps) / kept(RULES_FPS)


def rules_for(capture_fps: float | None, rules: Rules = RULES) -> Rules:
    """``rules`` with the limb speeds (and head accelerations) scaled for a capture made at
    ``capture_fps`` (``capture_factor``: 1 at 60 fps and above) and the captured takes' own limits
    (``kick_flight``); ``rules`` itself when the rate is unknown (the generated sessions)."""
    if not capture_fps:
        return rules
    k = capture_factor(capture_fps)
    scaled: dict[str, float | int | bool | None] = {f: getattr(rules, f) * k for f in LIMB_SPEEDS}
    scaled.update({f: getattr(rules, f) * k * k for f in LIMB_ACCELERATIONS})
    scaled["kick_flight"] = rules.flight
    scaled["run_is_walk"] = True
    scaled["turn"] = max(rules.turn, CAPTURED_TURN)
    scaled["cycle_lifts"] = CAPTURED_CYCLE_LIFTS
    scaled["step_foot"] = CAPTURED_STEP_FOOT
    scaled["lean_and_back"] = True
    scaled["thrust_speed"] = CAPTURED_THRUST_SPEED * k
    return replace(rules, **scaled)


def classify(sig: Signals, segments: Sequence[tuple[int, int]], vocabulary: str = "boxing",
             *, rules: Rules = RULES) -> list[ActionAnnotation]:
    """Label every segment; ``vocabulary`` is ``boxing``, ``sword`` or ``running``."""
    if vocabulary not in BUILTIN:
        raise ValueError(f"unknown vocabulary {vocabulary!r}")
    if rules is RULES:
        rules = rules_for(capture_rate(sig))
    out = []
    for s, e in segments:
        base, mods = classify_segment(measure(sig, s, e), vocabulary, rules=rules)
        out.append(ActionAnnotation(s, e, base, BUILTIN[vocabulary][base], tuple(mods)))
    return out


def capture_rate(sig: Signals) -> float | None:
    """The frame rate the session was captured at (its file's, before any resampling); None for a generated
    session, even read back from its BVH file (``meta["generated"]``, ``motions build --score``): the
    built-in libraries keep the rules they were tuned with, none of the captured takes' rules."""
    meta = sig.motion.meta
    if meta.get("generated"):
        return None
    got = meta.get("resampled_from", meta.get("file_fps"))
    return float(got) if got else None


def classify_segment(f: SegmentFeatures, vocabulary: str = "boxing", *, rules: Rules = RULES) -> tuple[str, list[str]]:
    """(base tag, modifiers) of one segment's features."""
    return _CLASSIFIERS[vocabulary](f, rules)


# --------------------------------------------------------------------------- shared pieces


def _side(x: float) -> str:
    return "left" if x > 0 else "right"


def _common_start(f: SegmentFeatures, r: Rules) -> tuple[str, list[str]] | None:
    """Getting up and falling: the same in every library."""
    if f.height_start < r.down and f.height_end > r.up:
        return "get_up", []
    if f.height_end < r.down or (f.height_min < r.down and f.height_end < r.up):
        return "fall", []
    return None


def _step(f: SegmentFeatures, r: Rules, names: dict[str, str]) -> tuple[str, list[str]] | None:
    """A step: which way the root travelled (``names`` maps forward/back/left/right to tags)."""
    du, dv = f.displacement
    far = (du * du + dv * dv) ** 0.5 >= r.step or (r.step_foot is not None and f.foot_travel >= r.step_foot)
    if not far or f.lifts < 1:
        return None
    if abs(du) >= abs(dv):
        way = "forward" if du > 0 else "back"
    else:
        way = "left" if dv > 0 else "right"
    return names[way], ["step", way]


_WAYS = ("forward", "forward_left", "left", "back_left", "back", "back_right", "right", "forward_right")
"""The eight ways a walk goes, counter-clockwise from forward in 45 degree sectors."""


def _walk(f: SegmentFeatures, r: Rules, *, circling: bool) -> tuple[str, list[str]] | None:
    """Several steps that carry the body a good way, facing the front, guard kept: ``walk`` and its way.

    With ``circling`` (a vocabulary that has it) the path must also be nearly straight."""
    du, dv = f.displacement
    dist = math.hypot(du, dv)
    lifts = r.walk_lifts
    if r.cycle_lifts is not None and f.speed_start >= r.moving and f.speed_end >= r.moving:
        lifts = min(lifts, r.cycle_lifts)  # a gait cycle of a longer walk
    if (dist < r.walk or f.lifts < lifts or abs(f.turn) >= r.walk_turn
            or (circling and abs(f.turn) >= r.walk_curve * dist)
            or f.head_snap >= r.walk_snap or f.trunk_roll >= r.walk_roll
            or (f.flight >= r.flight and not r.run_is_walk)):
        return None
    sector = round(math.atan2(dv, du) / (math.pi / 4)) % 8
    return "walk", _WAYS[sector].split("_")


def _punch_hand(f: SegmentFeatures, r: Rules) -> Hand | None:
    cands = [h for h in f.hands if h.extension >= r.punch_extension and h.speed >= r.punch_speed
             and h.reach >= r.punch_reach]
    return max(cands, key=lambda h: h.extension * h.speed) if cands else None


# --------------------------------------------------------------------------- boxing


def _boxing(f: SegmentFeatures, r: Rules) -> tuple[str, list[str]]:
    got = _common_start(f, r)
    if got:
        return got
    du, dv = f.displacement
    lifted = max(range(2), key=lambda k: f.foot_lift[k])
    if (f.foot_lift[lifted] >= r.kick_lift and f.feet[lifted].speed >= r.kick_speed
            and (r.kick_flight is None or f.flight < r.kick_flight)):
        side = ("left", "right")[lifted]
        low = f.feet[lifted].height < 0.5
        return "kick", [side] + (["low"] if low else [])
    if f.flight >= r.flight and du < -r.jump_back:
        return "jump_back", []
    got = _walk(f, r, circling=True)
    if got:
        return got
    if du <= -r.stagger and f.lifts >= 3:
        return "stagger", []
    if f.lifts >= 3 and abs(dv) >= r.lose_balance_side and f.trunk_roll >= r.lose_balance_roll:
        return "lose_balance", [_side(dv)]
    if f.lifts >= r.circle_lifts:
        return "circle", [_side(dv)]
    fast = max(f.hands, key=lambda h: h.speed)
    slow = f.hands[1] if fast is f.hands[0] else f.hands[0]
    if (f.duration < r.min_attack_time and fast.speed >= r.parry_speed and fast.across >= r.parry_across
            and fast.reach < r.parry_reach and slow.speed < r.parry_other and f.lifts == 0):
        return "parry", [fast.side, "high" if fast.height >= r.high - 0.06 else "low"]
    hand = _punch_hand(f, r)
    if hand is not None:
        mods = [hand.side, "punch"]
        if hand.height < r.body_height:
            return "body_shot", mods + (["hook"] if hand.across >= r.hook_across else [])
        if hand.across >= r.hook_across:
            return "hook", mods
        if du >= r.step and f.lifts >= 1:
            mods += ["step", "forward"]
        return ("jab" if hand.side == f.lead else "straight"), mods
    hooker = max(f.hands, key=lambda h: h.speed)
    if (hooker.speed >= r.hook_speed and hooker.across >= r.hook_across
            and hooker.extension >= r.hook_extension and f.duration >= r.min_attack_time - 0.05):
        mods = [hooker.side, "punch"]
        if hooker.height < r.body_height:
            return "body_shot", mods + ["hook"]
        return "hook", mods
    if abs(f.turn) >= r.turn and f.lifts <= 2:
        return "turn", [_side(f.turn)]
    riser = max(f.hands, key=lambda h: h.lift * h.up_speed)
    other = f.hands[1] if riser is f.hands[0] else f.hands[0]
    if (riser.lift >= r.uppercut_lift and riser.up_speed >= r.uppercut_up_speed and f.head_drop >= r.uppercut_dip
            and f.duration >= r.min_attack_time and other.lift < r.uppercut_lift):
        return "uppercut", [riser.side, "punch"]
    if f.head_snap >= r.snap and f.head_back >= r.hit_back and f.head_side < r.slip_side + 0.02:
        return "hit_head", []
    if f.head_snap >= r.snap * 0.66 and f.head_drop >= r.fold_drop and f.trunk_pitch >= r.fold_pitch:
        return "hit_body", []
    if f.head_drop >= r.duck_drop and f.trunk_pitch >= r.duck_pitch:
        return "duck", []
    if f.head_back >= r.sway_back and f.trunk_back >= r.sway_pitch:
        return "sway_back", []
    got = _step(f, r, {"forward": "step_forward", "back": "step_back", "left": "step_left", "right": "step_right"})
    if got:
        return got
    if f.head_side >= r.slip_side:
        return "slip", [_side(f.head_side_signed)]
    if f.still >= r.active:
        return "block", ["high" if f.hands_high >= r.high else "low"]
    return "guard", []


# --------------------------------------------------------------------------- sword and running


def _sword(f: SegmentFeatures, r: Rules) -> tuple[str, list[str]]:
    got = _common_start(f, r)
    if got:
        return got
    du, dv = f.displacement
    # without a sword joint (a real capture of a swordsman holding nothing) the sword hand stands in for the
    # blade's point, which travels about half as far
    tip = f.blade or max(f.hands, key=lambda h: h.path)
    k = 1.0 if f.blade is not None else r.hand_for_blade
    ks = 1.0 if f.blade is not None else r.hand_speed_for_blade
    got = _walk(f, r, circling=False)
    if got:
        return got
    front_foot = max(f.feet, key=lambda h: h.reach)
    if (front_foot.reach >= r.lunge_foot and tip.reach >= r.thrust_reach * k and f.flight < r.flight
            and (tip.extension >= r.lunge_extension or f.blade is None)):
        return "lunge", []
    if du <= -r.stagger and f.lifts >= 3:
        return "stagger", []
    if f.lifts >= 3 and f.trunk_roll >= r.lose_balance_roll + 0.05:
        return "lose_balance", [_side(dv)]
    if f.head_snap >= r.snap and f.head_back >= r.hit_back:
        return "hit_head", []
    if f.head_snap >= r.snap * 0.66 and f.head_drop >= r.fold_drop and f.trunk_pitch >= r.fold_pitch:
        return "hit_body", []
    if tip.path >= r.slash_path * k and tip.speed >= r.slash_speed * ks:
        rise_fall = max(tip.fall, tip.lift, tip.drop)
        kind = ("vertical" if abs(tip.sweep) < 0.5 * rise_fall else
                "horizontal" if rise_fall < 0.5 * max(abs(tip.sweep), tip.across) else "diagonal")
        return "slash", [kind]
    if abs(f.turn) >= r.turn and f.lifts <= 2:
        return "turn", [_side(f.turn)]
    got = _step(f, r, {"forward": "step_forward", "back": "step_back", "left": "step_left", "right": "step_right"})
    if got:
        if r.lean_and_back:
            leaning = f.trunk_sway >= r.dodge_lean or f.trunk_back_sway >= r.dodge_lean
        else:
            leaning = f.trunk_roll >= r.dodge_lean or f.trunk_back >= r.dodge_lean
        return ("dodge", [got[1][1]]) if leaning and got[1][1] != "forward" else got
    if (tip.reach >= r.thrust_reach * k and tip.extension >= r.thrust_extension
            and (r.thrust_speed is None or tip.speed >= r.thrust_speed * ks)):
        return "thrust", []
    if tip.excursion >= r.blade_excursion * k and tip.away <= 0.5 * tip.excursion:
        return ("parry" if f.duration < r.beat_time else "block"), []
    return "guard", []


def _running(f: SegmentFeatures, r: Rules) -> tuple[str, list[str]]:
    got = _common_start(f, r)
    if got:
        return got
    du, dv = f.displacement
    moving = f.speed_start >= r.moving or f.speed_end >= r.moving
    if not moving:
        if abs(f.turn) >= r.turn_in_place:
            return "turn", [_side(f.turn)]
        if f.hands_forward >= r.grab_reach:
            return "catch", []
        if (f.lifts >= 1 and abs(dv) >= 2 * r.step and abs(dv) > abs(du)
                and f.trunk_sway >= r.side_step_sway):
            return "side_step", [_side(dv)]
        got = _step(f, r, {"forward": "step_forward", "back": "step_back", "left": "step_left",
                           "right": "step_right"})
        return got or ("stand", [])
    if f.hands_forward >= r.grab_reach:  # on the run, or braking to a stop under the reach from a walk
        return "catch", []
    if f.speed_start >= r.moving and f.speed_end < r.still_speed:
        return "stop", []
    if f.trunk_pitch >= r.stumble_pitch and f.speed_end < f.speed_start:
        return "stumble", []
    if abs(f.turn) >= r.running_turn:
        return "turn", [_side(f.turn)]
    if abs(dv) >= r.dodge_side and f.trunk_roll >= r.dodge_roll and abs(f.turn) < r.dodge_turn:
        return "dodge", [_side(dv)]
    if f.speed_end >= r.sprint:
        return "sprint", []
    if f.speed_end >= r.run:
        return "run", []
    return "walk", []


_CLASSIFIERS: dict[str, Callable[[SegmentFeatures, Rules], tuple[str, list[str]]]] = {
    "boxing": _boxing, "sword": _sword, "running": _running,
}
