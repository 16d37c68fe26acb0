"""Reactions, shared by the libraries: hit to the head or body, stagger, lose balance, fall, get up.

The actor performs them as a stunt performer would for the camera: the blow
lands at the start (a sharp snap of the head or a fold of the trunk, the
highest accelerations of the action), then the body gives way and recovers
into the library's guard.  A fall ends lying on the back on the floor, still,
both heels down; ``get_up`` is the only action that starts there.

Each reaction's choreography is a frozen dataclass of its knobs (ours, tuned
by eye and by what the analyzer segments cleanly), passed in with a default:
times in seconds at tempo 1 (divided by the random tempo), lengths in metres
in the body frame (x left, y up, z forward), angles in radians, in the
channels of ``poses.Pose``.  Offsets are from the guard held when the blow
lands; a side-dependent part is multiplied by ``s`` (1 for a blow from the
left, -1 from the right, 0 from the front).  A pair ``(lo, hi)`` is the range
of a uniform draw.  Fists given once are the left one: the right one is its
mirror image (x negated).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import footwork as fw
from .performer import Performer, body_to_world
from .poses import KeyPose, Pose, Vec, mirror_x, posed
from .skeleton import ANKLE_HEIGHT, TOE

LYING_PELVIS = 0.115
"""Height of the Hips joint lying on the back, metres."""


def _guard_end(p: Performer, t_end: float, g1: Pose) -> None:
    p.set_pose(t_end, g1)
    p.pose = g1


# ---- hit to the head ------------------------------------------------------------------------


@dataclass(frozen=True)
class HeadHit:
    """``hit_head``: the head snaps away from the blow, the body gives, then recovers to guard."""

    tempo: tuple[float, float] = (0.85, 1.15)
    snap: float = 0.08
    """From the start to the snap of the head (the blow lands)."""
    give: float = 0.16
    """From the snap to the deepest give of the body."""
    recover: tuple[float, float] = (0.4, 0.6)
    """From the give back to the guard."""
    snap_head: Vec = (0.45, 0.55, 0.3, 0.3)
    """At the snap: head pitched back, yawed and rolled away from a side blow (times ``s``), and
    how much it still looks to the front."""
    snap_side_pitch: float = 0.25
    """... pitched back this much less when the blow comes from a side."""
    snap_spine: Vec = (0.12, 0.10, 0.15)
    """At the snap: chest pitched back, rolled and twisted with a side blow (times ``s``)."""
    give_pelvis: Vec = (0.04, 0.05, 0.05)
    """At the give: hips shifted with a side blow (times ``s``), sunk and moved back."""
    give_spine: Vec = (0.2, 0.18, 0.25)
    """At the give: chest pitched back, rolled and twisted (times ``s``), deeper than at the snap."""
    give_head: Vec = (0.25, 0.35, 0.2, 0.5)
    """At the give: head still back and turned away (times ``s``), looking ahead again by half."""
    give_fist: Vec = (0.06, -0.10, -0.04)
    """At the give: the left fist out, down and in (the right one mirrored): the guard opens."""
    step_chance: float = 0.5
    """Chance of catching the weight with a short step back."""
    step_back: tuple[float, float] = (0.12, 0.22)
    """Length of that step."""
    rear_late: float = 0.08
    """The rear foot lands this long after the give ..."""
    lead_after: float = 0.12
    """... the lead foot leaves this long after the give ..."""
    lead_early: float = 0.08
    """... and lands this long before the end."""
    rear_lift: float = 0.04
    """Height the rear foot clears."""
    lead_lift: float = 0.03
    """Height the lead foot clears (it slides back more than it steps)."""


HEAD_HIT = HeadHit()


def hit_head(p: Performer, side: str | None, k: HeadHit = HEAD_HIT) -> None:
    """A blow to the head from the front (``None``) or from the ``left``/``right``: snap, give, recover."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = 0.0 if side is None else (1.0 if side == "left" else -1.0)
    t_hit = t0 + k.snap / sp
    t_give = t_hit + k.give / sp
    t_end = t_give + p.rng.uniform(*k.recover) / sp
    sh, ss = k.snap_head, k.snap_spine
    p.key(t_hit, head=(g.head[0] - sh[0] + k.snap_side_pitch * abs(s), g.head[1] - s * sh[1], g.head[2] - s * sh[2], sh[3]),
          spine=(g.spine[0] - ss[0], g.spine[1] + s * ss[1], g.spine[2] - s * ss[2]))
    gp, gs, gh = k.give_pelvis, k.give_spine, k.give_head
    p.key(t_give, pelvis=(g.pelvis[0] + s * gp[0], g.pelvis[1] - gp[1], g.pelvis[2] - gp[2]),
          spine=(g.spine[0] - gs[0], g.spine[1] + s * gs[1], g.spine[2] - s * gs[2]),
          head=(g.head[0] - gh[0], g.head[1] - s * gh[1], g.head[2] - s * gh[2], gh[3]),
          lhand=np.array(g.lhand) + k.give_fist, rhand=np.array(g.rhand) + mirror_x(k.give_fist))
    if p.rng.random() < k.step_chance:  # catch the weight with a short step back
        rear = fw.other(fw.lead_side(g))
        b1 = fw.moved_body(p.body, 0.0, -p.rng.uniform(*k.step_back))
        p.swing(rear, t_hit, t_give + k.rear_late / sp, p.stance_foot(rear, b1, g1), height=k.rear_lift)
        lead = fw.lead_side(g)
        p.swing(lead, t_give + k.lead_after / sp, t_end - k.lead_early / sp, p.stance_foot(lead, b1, g1),
                height=k.lead_lift)
        p.body_key(t_end, b1, rest=True)
        p.body = b1
    _guard_end(p, t_end, g1)
    p.finish(t_end, "hit_head", "reaction", () if side is None else (side,))


# ---- hit to the body ------------------------------------------------------------------------


@dataclass(frozen=True)
class BodyHit:
    """``hit_body``: the trunk folds over the blow, the gloves drop to cover, then it straightens."""

    tempo: tuple[float, float] = (0.85, 1.15)
    impact: float = 0.10
    """From the start to the blow landing."""
    fold: float = 0.16
    """From the blow to the trunk fully folded."""
    recover: tuple[float, float] = (0.45, 0.7)
    """From the fold back to the guard."""
    hit_spine: Vec = (0.28, 0.1)
    """As the blow lands: chest pitched forward, twisted with a side blow (times ``s``)."""
    hit_pelvis: Vec = (0.03, 0.06)
    """As the blow lands: hips sunk and moved back."""
    fold_spine: Vec = (0.45, 0.15, 0.2)
    """Folded: chest pitched forward, rolled and twisted over a side blow (times ``s``)."""
    fold_pelvis: Vec = (0.08, 0.07)
    """Folded: hips sunk and moved back."""
    fold_head: Vec = (0.1, 0.5)
    """Folded: head pitched down, and how much it still looks to the front."""
    fold_fist: Vec = (0.09, 1.05, 0.22)
    """Folded: the left fist covering the belly, body frame (the right one mirrored)."""
    fold_pole: Vec = (0.3, -1, -0.3)
    """Folded: the left elbow down and in over the ribs, body frame (the right one mirrored)."""
    hands_after: float = 0.07
    """The gloves arrive this long after the trunk ..."""
    pelvis_after: float = 0.14
    """... and the hips this long after it: the body does not stop all at once."""


BODY_HIT = BodyHit()


def hit_body(p: Performer, side: str | None, k: BodyHit = BODY_HIT) -> None:
    """A blow to the body: the trunk folds over it, the gloves drop to cover, then straighten up."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = 0.0 if side is None else (1.0 if side == "left" else -1.0)
    fs, fp = k.fold_spine, k.fold_pelvis
    fold = posed(g.with_(spine=(g.spine[0] + fs[0], g.spine[1] + s * fs[1], g.spine[2] - s * fs[2]),
                         pelvis=(g.pelvis[0], g.pelvis[1] - fp[0], g.pelvis[2] - fp[1]),
                         head=(g.head[0] + k.fold_head[0], g.head[1], g.head[2], k.fold_head[1])),
                 lfist=k.fold_fist, rfist=mirror_x(k.fold_fist), lpole=k.fold_pole, rpole=mirror_x(k.fold_pole))
    t_hit = t0 + k.impact / sp
    t_fold = t_hit + k.fold / sp
    t_end = t_fold + p.rng.uniform(*k.recover) / sp
    p.key(t_hit, spine=(g.spine[0] + k.hit_spine[0], g.spine[1], g.spine[2] - s * k.hit_spine[1]),
          pelvis=(g.pelvis[0], g.pelvis[1] - k.hit_pelvis[0], g.pelvis[2] - k.hit_pelvis[1]))
    # the body does not stop folded: the trunk, the gloves and the legs turn round one after another
    p.key(t_fold, spine=fold.spine, head=fold.head)
    p.key(t_fold + k.hands_after / sp, lhand=fold.lhand, rhand=fold.rhand, lpole=fold.lpole, rpole=fold.rpole)
    p.key(t_fold + k.pelvis_after / sp, pelvis=fold.pelvis)
    _guard_end(p, t_end, g1)
    p.finish(t_end, "hit_body", "reaction", () if side is None else (side,))


# ---- stagger --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Stagger:
    """``stagger``: pushed back, a few hurried uneven steps, then the guard again."""

    tempo: tuple[float, float] = (0.85, 1.1)
    steps: tuple[int, int] = (2, 5)
    """Range of the number of steps back, upper bound excluded (two to four)."""
    first_step: float = 0.06
    """From the start to the first foot leaving."""
    lean: float = 0.10
    """From the start to the lean back."""
    lean_spine: float = 0.25
    """Chest pitched back by the push."""
    lean_head: Vec = (0.3, 0.4)
    """Head pitched back, and how much it still looks to the front."""
    lean_fist: Vec = (0.10, -0.15, -0.05)
    """The left fist flung out, down and in (the right one mirrored): arms low."""
    step: tuple[float, float] = (0.22, 0.38)
    """Length of a step back ..."""
    step_shrink: float = 0.15
    """... each one this fraction of the first shorter than the one before."""
    step_drift: float = 0.05
    """Standard deviation of a step's sideways drift."""
    step_turn: float = 0.08
    """Standard deviation of a step's turn of the body, rad."""
    step_time: tuple[float, float] = (0.20, 0.28)
    """Duration of a step."""
    foot_scatter: float = 0.04
    """Standard deviation of where a hurried foot lands off its stance (not the last)."""
    lift: float = 0.05
    """Height a hurried foot clears."""
    step_pelvis: Vec = (0.04, 0.06)
    """Mid-step: hips sunk and moved back."""
    step_spine: float = 0.22
    """Mid-step: chest pitched back ..."""
    step_spine_recover: float = 0.05
    """... less by this with each step ..."""
    step_spine_roll: float = 0.06
    """... rolled at random by this standard deviation."""
    step_gap: float = 0.02
    """Pause between one foot landing and the other leaving."""
    close: float = 0.22
    """Duration of the last foot closing into the stance."""
    close_lift: float = 0.04
    """Height it clears."""
    settle: float = 0.25
    """From the stance closed to the end."""


STAGGER = Stagger()


def stagger(p: Performer, k: Stagger = STAGGER) -> None:
    """Pushed back off balance: two to four hurried uneven steps backwards, arms low, then guard."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    n = int(p.rng.integers(*k.steps))
    lead = fw.lead_side(g)
    foot = fw.other(lead)
    b = p.body.copy()
    t = t0 + k.first_step / sp
    p.key(t0 + k.lean / sp, spine=(g.spine[0] - k.lean_spine, g.spine[1], g.spine[2]),
          head=(g.head[0] - k.lean_head[0], g.head[1], g.head[2], k.lean_head[1]),
          lhand=np.array(g.lhand) + k.lean_fist, rhand=np.array(g.rhand) + mirror_x(k.lean_fist))
    for i in range(n):
        d = p.rng.uniform(*k.step) * (1.0 - k.step_shrink * i)
        b = fw.moved_body(b, p.rng.normal(0, k.step_drift), -d, p.rng.normal(0, k.step_turn))
        dur = p.rng.uniform(*k.step_time) / sp
        tgt = p.stance_foot(foot, b, g1)
        if i < n - 1:
            tgt[[0, 2]] += p.rng.normal(0, k.foot_scatter, 2)
        p.swing(foot, t, t + dur, tgt, height=k.lift)
        p.key(t + 0.5 * dur, pelvis=(g.pelvis[0], g.pelvis[1] - k.step_pelvis[0], g.pelvis[2] - k.step_pelvis[1]),
              spine=(g.spine[0] - k.step_spine + k.step_spine_recover * i, g.spine[1] + p.rng.normal(0, k.step_spine_roll),
                     g.spine[2]))
        p.body_key(t + dur, b if i == n - 1 else 0.5 * (b + p.body))
        p.body = b
        t += dur + k.step_gap / sp
        foot = fw.other(foot)
    # the last foot left behind closes into the stance
    dur = k.close / sp
    p.swing(foot, t, t + dur, p.stance_foot(foot, b, g1), height=k.close_lift)
    t_end = t + dur + k.settle / sp
    p.body_key(t_end, b, rest=True)
    _guard_end(p, t_end, g1)
    p.finish(t_end, "stagger", "reaction", ())


# ---- lose balance ---------------------------------------------------------------------------


@dataclass(frozen=True)
class LoseBalance:
    """``lose_balance``: tip over to a side, arms flung out, saved by a wide step that way.

    Side-dependent offsets are times ``s``, 1 tipping to the left, -1 to the right."""

    tempo: tuple[float, float] = (0.85, 1.1)
    lean: float = 0.15
    """From the start to the first lean."""
    tip: float = 0.30
    """From the start to the furthest tip."""
    wide: float = 0.25
    """From the tip to the saving foot landing."""
    back: float = 0.35
    """From that to the feet stepping back under the body ..."""
    end: float = 0.45
    """... and from that to the end."""
    arms_out: Vec = (0.25, 0.05, -0.1)
    """At the tip: the left fist flung out, up and in (the right one mirrored)."""
    lean_roll: float = 0.10
    """First lean: pelvis rolled (times ``-s``) ..."""
    lean_spine: Vec = (0.05, 0.20)
    """... chest pitched back and rolled (times ``-s``) ..."""
    lean_head: Vec = (0.15, 0.6)
    """... head rolled into the fall (times ``s``), and how much it still looks to the front."""
    tip_shift: Vec = (0.10, 0.03)
    """At the tip: hips out to the side (times ``s``) and down ..."""
    tip_spine_roll: float = 0.35
    """... chest rolled (times ``-s``) ..."""
    tip_roll: float = 0.18
    """... pelvis rolled (times ``-s``)."""
    step_out: tuple[float, float] = (0.18, 0.3)
    """The body moves this far to the side (times ``s``) with the saving step ..."""
    step_drift: float = 0.08
    """... drifting forward or back by this standard deviation ..."""
    foot_out: float = 0.15
    """... and the foot lands this much wider still (times ``s``)."""
    step_early: float = 0.05
    """The saving foot leaves this long before the tip."""
    step_lift: float = 0.08
    """Height it clears."""
    caught: float = 0.1
    """After the foot lands: the body caught ..."""
    caught_pelvis: Vec = (0.14, 0.08)
    """... hips out to the side (times ``s``) and down ..."""
    caught_spine: Vec = (0.1, 0.15)
    """... chest pitched forward and rolled back over the foot (times ``s``) ..."""
    caught_fist: Vec = (0.15, -0.1, 0.0)
    """... the left fist out and down (the right one mirrored)."""
    other_step: float = 0.25
    """Duration of the other foot stepping under the body ..."""
    other_lift: float = 0.05
    """... and the height it clears."""
    foot_after: float = 0.27
    """The saving foot steps back into the stance this long after the other one leaves ..."""
    foot_early: float = 0.05
    """... landing this long before the end ..."""
    foot_lift: float = 0.04
    """... clearing this height."""


LOSE_BALANCE = LoseBalance()


def lose_balance(p: Performer, side: str, k: LoseBalance = LOSE_BALANCE) -> None:
    """Tip over to one side, arms flung out, and save it with a wide step that way."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = 1.0 if side == "left" else -1.0
    foot = "l" if side == "left" else "r"
    t_tip = t0 + k.tip / sp
    t_wide = t_tip + k.wide / sp
    t_back = t_wide + k.back / sp
    t_end = t_back + k.end / sp
    arm_out = {"lhand": np.array(g.lhand) + k.arms_out, "rhand": np.array(g.rhand) + mirror_x(k.arms_out)}
    p.key(t0 + k.lean / sp, pelvis_rot=(g.pelvis_rot[0], g.pelvis_rot[1], -s * k.lean_roll),
          spine=(g.spine[0] - k.lean_spine[0], -s * k.lean_spine[1], g.spine[2]),
          head=(g.head[0], g.head[1], s * k.lean_head[0], k.lean_head[1]))
    p.key(t_tip, pelvis=(g.pelvis[0] + s * k.tip_shift[0], g.pelvis[1] - k.tip_shift[1], g.pelvis[2]),
          spine=(g.spine[0], -s * k.tip_spine_roll, g.spine[2]),
          pelvis_rot=(g.pelvis_rot[0], g.pelvis_rot[1], -s * k.tip_roll), **arm_out)
    b_wide = fw.moved_body(p.body, s * p.rng.uniform(*k.step_out), p.rng.normal(0, k.step_drift))
    wide = p.stance_foot(foot, b_wide, g1)
    wide[[0, 2]] += body_to_world(np.array([0, 0, p.body[2]]), (s * k.foot_out, 0, 0))[[0, 2]]
    p.swing(foot, t_tip - k.step_early / sp, t_wide, wide, height=k.step_lift)
    p.key(t_wide + k.caught / sp, pelvis=(g.pelvis[0] + s * k.caught_pelvis[0], g.pelvis[1] - k.caught_pelvis[1], g.pelvis[2]),
          spine=(g.spine[0] + k.caught_spine[0], s * k.caught_spine[1], g.spine[2]), pelvis_rot=g.pelvis_rot,
          lhand=np.array(g.lhand) + k.caught_fist, rhand=np.array(g.rhand) + mirror_x(k.caught_fist))
    p.body_key(t_wide + k.caught / sp, b_wide)
    p.body = b_wide
    other = fw.other(foot)
    p.swing(other, t_back, t_back + k.other_step / sp, p.stance_foot(other, b_wide, g1), height=k.other_lift)
    p.swing(foot, t_back + k.foot_after / sp, t_end - k.foot_early / sp, p.stance_foot(foot, b_wide, g1),
            height=k.foot_lift)
    p.body_key(t_end, b_wide, rest=True)
    _guard_end(p, t_end, g1)
    p.finish(t_end, "lose_balance", "reaction", (side,))


# ---- lying, fall and get up -----------------------------------------------------------------

LYING = KeyPose(pelvis=(0.0, LYING_PELVIS, -0.62), pelvis_rot=(0.0, -1.50, 0.0), spine=(0.02, 0.0, 0.0),
                head=(0.12, 0.0, 0.0, 0.0), clav=(0.0, 0.0, 0.0, 0.0))
"""Flat on the back: hips behind the feet, pelvis pitched back near 90 degrees, chin a little in."""

FOOT_FLAT_PITCH = -1.25
"""Pitch of a foot lying heel down, toes up, rad."""


def lying_pose(base: Pose) -> Pose:
    """Flat on the back, arms out on the floor (the fists are placed in the body frame)."""
    return base.with_(**LYING.channels())


def _foot_flat_out(body: np.ndarray, x: float, z: float, yaw: float) -> np.ndarray:
    """A foot lying heel down, toes up, ``x``/``z`` in the body frame."""
    pitch = FOOT_FLAT_PITCH
    c, s = np.cos(pitch), np.sin(pitch)
    toe = np.array(TOE)
    rel = np.array([toe[0], c * toe[1] - s * toe[2], s * toe[1] + c * toe[2]])
    ankle = body_to_world(body, (x, ANKLE_HEIGHT + 0.01, z))  # a centimetre of heel under the ankle
    ball = ankle + rel  # yaw about the body heading is small; ignore it for the height
    return np.array([ball[0], ball[1], ball[2], body[2] + yaw, pitch])


FALL_BUCKLED = KeyPose(pelvis=(0.0, 0.56, -0.28), spine=(0.25, 0.0, 0.0), head=(0.1, 0.0, 0.0, 0.6),
                       lhand=(0.30, -0.25, 0.20))
"""Knees buckled: hips down at a crouch behind the feet, trunk over them, arms forward."""
FALL_SITTING = KeyPose(pelvis=(0.0, 0.16, -0.48), spine=(0.30, 0.0, 0.0), head=(0.25, 0.0, 0.0, 0.3),
                       lhand=(0.32, -0.35, 0.0))
"""Sat down: hips on the floor, trunk forward over the legs, arms down beside it."""
FALL_ROLLING = KeyPose(pelvis=(0.0, 0.13, -0.58), pelvis_rot=(0.0, -1.15, 0.0), spine=(0.15, 0.0, 0.0),
                       head=(0.35, 0.0, 0.0, 0.0))
"""Rolling back: pelvis most of the way to lying, chin tucked in to keep the head off the floor."""


@dataclass(frozen=True)
class Fall:
    """``fall``: knocked down backwards, knees give, sit down, roll onto the back, lie still."""

    tempo: tuple[float, float] = (0.9, 1.15)
    impact: float = 0.12
    """From the start to the blow's recoil."""
    buckle: float = 0.35
    """Then to the knees buckled ..."""
    sit: float = 0.28
    """... sitting on the floor ..."""
    roll: float = 0.30
    """... rolling back ..."""
    flat: float = 0.30
    """... and flat on the back."""
    lie: tuple[float, float] = (0.3, 0.6)
    """Lying still at the end (not scaled by the tempo)."""
    hit_head: Vec = (0.5, 0.2)
    """Recoil: head pitched back, and how much it still looks to the front ..."""
    hit_spine: float = 0.25
    """... chest pitched back ..."""
    hit_twist_kept: float = 0.5
    """... its twist kept by this fraction ..."""
    hit_pelvis: Vec = (0.02, 0.04)
    """... hips down and back ..."""
    hit_fist: Vec = (0.12, 0.05, -0.10)
    """... the left fist thrown out, up and in (the right one mirrored)."""
    buckled: KeyPose = FALL_BUCKLED
    """The key pose (default ``FALL_BUCKLED``)."""
    buckled_turn: Vec = (0.5, 0.25)
    """Knees buckled: the pelvis keeps this fraction of its yaw, pitched forward by the other."""
    sitting: KeyPose = FALL_SITTING
    """The key pose (default ``FALL_SITTING``)."""
    sitting_turn: Vec = (0.2, -0.35)
    """Sat down: the pelvis keeps this fraction of its yaw, pitched back by the other."""
    rolling: KeyPose = FALL_ROLLING
    """The key pose (default ``FALL_ROLLING``)."""
    foot_x: float = 0.13
    """The left foot lies this far to the left of the body (the right one mirrored) ..."""
    foot_z: float = 0.12
    """... this far in front ..."""
    foot_scatter: float = 0.04
    """... give or take this standard deviation ..."""
    foot_splay: float = 1.5
    """... yawed out by this times its x."""
    feet_after: float = 0.05
    """The feet leave the floor this long after sitting ..."""
    feet_lift: float = 0.10
    """... clearing this height ..."""
    feet_pitch: float = -0.6
    """... toes up by this at the top of the swing."""
    hand_x: float = 0.42
    """The left hand lies this far out to the left (the right one mirrored) ..."""
    hand_y: float = 0.06
    """... this high (the back of the fist on the floor) ..."""
    grip_y: float = 0.12
    """... or this high for the sword hand: the grip lies on its guard ..."""
    hand_z: float = -0.85
    """... this far behind the body frame ..."""
    hand_scatter: float = 0.05
    """... give or take this standard deviation."""
    sit_hand: Vec = (0.8, 0.3, -0.6)
    """Sat down, a hand reaches back: this fraction of its lying x, its height and z."""
    roll_hand_w: float = 0.6
    """Rolling back, the hands follow their body-frame targets by this much (fully once flat)."""
    lying_pole: Vec = (0.6, -0.6, 0.5)
    """Flat: the left elbow out on the floor, not into it (the right one mirrored)."""
    sit_blade: Vec = (-0.6, 0.3, 0.7)
    """Sat down: the sword's direction, body frame ..."""
    lying_blade: Vec = (-0.7, 0.02, 0.7)
    """... and flat on the floor once lying."""


FALL = Fall()


def fall(p: Performer, k: Fall = FALL) -> None:
    """Knocked down backwards: knees give, sit down, roll onto the back and lie still."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    g = p.pose
    b = p.body.copy()
    lie = lying_pose(g)
    t_hit = t0 + k.impact / sp
    t_buckle = t_hit + k.buckle / sp
    t_sit = t_buckle + k.sit / sp
    t_roll = t_sit + k.roll / sp
    t_flat = t_roll + k.flat / sp
    t_end = t_flat + p.rng.uniform(*k.lie)
    p.key(t_hit, head=(g.head[0] - k.hit_head[0], g.head[1], g.head[2], k.hit_head[1]),
          spine=(g.spine[0] - k.hit_spine, g.spine[1], g.spine[2] * k.hit_twist_kept),
          pelvis=(g.pelvis[0], g.pelvis[1] - k.hit_pelvis[0], g.pelvis[2] - k.hit_pelvis[1]),
          lhand=np.array(g.lhand) + k.hit_fist, rhand=np.array(g.rhand) + mirror_x(k.hit_fist))
    p.key(t_buckle, pelvis_rot=(g.pelvis_rot[0] * k.buckled_turn[0], k.buckled_turn[1], 0.0), **k.buckled.channels())
    p.key(t_sit, pelvis_rot=(g.pelvis_rot[0] * k.sitting_turn[0], k.sitting_turn[1], 0.0), **k.sitting.channels())
    p.key(t_roll, **k.rolling.channels())
    for s, x in (("l", k.foot_x), ("r", -k.foot_x)):
        tgt = _foot_flat_out(b, x, k.foot_z + p.rng.normal(0, k.foot_scatter), x * k.foot_splay)
        p.swing(s, t_sit + k.feet_after / sp, t_flat, tgt, height=k.feet_lift, pitch=k.feet_pitch)
    lie_keys = lie.values()
    for name in ("pelvis", "pelvis_rot", "spine", "head", "clav"):
        p.rest(t_flat, **{name: lie_keys[name]})
    for side, x in (("l", k.hand_x), ("r", -k.hand_x)):
        y = k.grip_y if (p.sword and side == "r") else k.hand_y
        p.rest(t_sit, **{f"{side}hand_body": (x * k.sit_hand[0], k.sit_hand[1], k.sit_hand[2])})
        p.key(t_roll, **{f"{side}hand_w": [k.roll_hand_w]})
        p.rest(t_flat, **{f"{side}hand_body": (x, y, k.hand_z + p.rng.normal(0, k.hand_scatter)), f"{side}hand_w": [1.0]})
    p.rest(t_flat, lpole=k.lying_pole, rpole=mirror_x(k.lying_pole))
    if p.sword:
        p.rest(t_sit, blade_body=k.sit_blade)
        p.rest(t_flat, blade_body=k.lying_blade)
    p.pose = lie
    p.lying = "supine"
    p.finish(t_end, "fall", "reaction", ())


GET_UP_SITTING = KeyPose(pelvis=(0.0, 0.12, -0.58), pelvis_rot=(0.0, -0.45, 0.0), spine=(0.35, 0.0, 0.0),
                         head=(0.1, 0.0, 0.0, 0.6))
"""Sat up, leaning back on the hands."""
GET_UP_CROUCHING = KeyPose(pelvis=(0.0, 0.46, -0.42), pelvis_rot=(0.0, 0.55, 0.0), spine=(0.45, 0.0, 0.0),
                           head=(-0.2, 0.0, 0.0, 0.8))
"""Crouching over the feet, the head up to look ahead."""
GET_UP_RISING = KeyPose(pelvis=(0.0, 0.84, -0.30), pelvis_rot=(0.0, 0.25, 0.0), spine=(0.2, 0.0, 0.0),
                        head=(0.0, 0.0, 0.0, 1.0))
"""Nearly standing, still bent forward; the hands free again."""


@dataclass(frozen=True)
class GetUp:
    """``get_up``: from lying on the back, sit up on the hands, feet in, rise through a crouch."""

    tempo: tuple[float, float] = (0.9, 1.15)
    sit: float = 0.55
    """From the start to sitting up ..."""
    feet: float = 0.35
    """... the feet pulled in ..."""
    crouch: float = 0.45
    """... in a crouch ..."""
    rise: float = 0.45
    """... nearly standing ..."""
    end: float = 0.45
    """... and in guard."""
    sitting: KeyPose = GET_UP_SITTING
    """The key pose (default ``GET_UP_SITTING``)."""
    hand_x: float = 0.25
    """The left hand pushes on the floor this far to the left (the right one mirrored) ..."""
    hand_y: float = 0.05
    """... this high ..."""
    grip_y: float = 0.14
    """... or this high for the sword hand (the grip on its guard) ..."""
    sit_hand_z: float = -0.88
    """... this far behind the body frame as it sits up ..."""
    feet_hand_z: float = -0.82
    """... and this far as the feet come in."""
    step_back: float = 0.25
    """The body frame ends this far behind where it lay."""
    foot_x: float = 0.13
    """The left foot is drawn in flat this far to the left (the right one mirrored) ..."""
    foot_z: float = -0.22
    """... and this far behind the body frame ..."""
    foot_y: float = 0.015
    """... its ball this high ..."""
    foot_splay: float = 0.8
    """... yawed out by this times its x."""
    feet_early: float = 0.15
    """The feet leave this long before sitting up ..."""
    feet_lift: float = 0.12
    """... clear this height ..."""
    feet_pitch: float = -0.3
    """... heel down by this at the top."""
    crouching: KeyPose = GET_UP_CROUCHING
    """The key pose (default ``GET_UP_CROUCHING``)."""
    crouch_hand_w: float = 0.5
    """In the crouch, the hands half follow their body-frame targets ..."""
    crouch_hand: Vec = (0.25, 0.25, -0.45)
    """... the left one on the floor beside the hips (the right one mirrored)."""
    rising: KeyPose = GET_UP_RISING
    """The key pose (default ``GET_UP_RISING``)."""
    rear_early: float = 0.1
    """The rear foot steps into the stance from this long before rising ..."""
    rear_late: float = 0.18
    """... to this long after ..."""
    rear_lift: float = 0.05
    """... clearing this height; ..."""
    lead_after: float = 0.2
    """... the lead foot from this long after rising ..."""
    lead_early: float = 0.1
    """... to this long before the end ..."""
    lead_lift: float = 0.04
    """... clearing this height."""


GET_UP = GetUp()


def get_up(p: Performer, k: GetUp = GET_UP) -> None:
    """From lying on the back: sit up on the hands, pull the feet in, rise through a crouch to guard."""
    sp = p.tempo(*k.tempo)
    t0 = p.begin()
    b = p.body.copy()
    g1 = p.take_guard()
    t_sit = t0 + k.sit / sp
    t_feet = t_sit + k.feet / sp
    t_crouch = t_feet + k.crouch / sp
    t_rise = t_crouch + k.rise / sp
    t_end = t_rise + k.end / sp
    p.key(t_sit, **k.sitting.channels())
    for side, x in (("l", k.hand_x), ("r", -k.hand_x)):
        y = k.grip_y if (p.sword and side == "r") else k.hand_y
        p.key(t_sit, **{f"{side}hand_body": (x, y, k.sit_hand_z)})
        p.key(t_feet, **{f"{side}hand_body": (x, y, k.feet_hand_z), f"{side}hand_w": [1.0]})
    b1 = fw.moved_body(b, 0.0, -k.step_back)
    for s, x in (("l", k.foot_x), ("r", -k.foot_x)):
        flat = body_to_world(b, (x, 0.0, k.foot_z))
        tgt = np.array([flat[0], p.feet[s][1] * 0 + k.foot_y, flat[2], b[2] + x * k.foot_splay, 0.0])
        p.swing(s, t_sit - k.feet_early / sp, t_feet, tgt, height=k.feet_lift, pitch=k.feet_pitch)
    p.key(t_crouch, **k.crouching.channels(), lhand_w=[k.crouch_hand_w], rhand_w=[k.crouch_hand_w],
          lhand_body=k.crouch_hand, rhand_body=mirror_x(k.crouch_hand))
    p.key(t_rise, **k.rising.channels(), lhand_w=[0.0], rhand_w=[0.0])
    # step into the stance around the new body frame
    lead = fw.lead_side(g1)
    rear = fw.other(lead)
    p.swing(rear, t_rise - k.rear_early / sp, t_rise + k.rear_late / sp, p.stance_foot(rear, b1, g1), height=k.rear_lift)
    p.swing(lead, t_rise + k.lead_after / sp, t_end - k.lead_early / sp, p.stance_foot(lead, b1, g1), height=k.lead_lift)
    # the pelvis track is relative to the body frame, which moves to b1 as the stance forms
    p.body_key(t_rise, b, rest=True)
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, g1)
    p.pose = g1
    p.lying = None
    p.finish(t_end, "get_up", "reaction", ())
