"""Reactions, shared by the libraries: hit to the head or body, stagger, lose balance, fall, get up.

The actor performs them as a stunt performer would for the camera: the blow
lands at the start (a sharp snap of the head or a fold of the trunk, the
highest accelerations of the action), then the body gives way and recovers
into the library's guard.  A fall ends lying on the back on the floor, still,
both heels down; ``get_up`` is the only action that starts there.
"""

from __future__ import annotations

import numpy as np

from . import footwork as fw
from .performer import Performer, body_to_world
from .poses import Pose, posed
from .skeleton import ANKLE_HEIGHT, TOE

LYING_PELVIS = 0.115
"""Height of the Hips joint lying on the back, metres."""


def _guard_end(p: Performer, t_end: float, g1: Pose) -> None:
    p.set_pose(t_end, g1)
    p.pose = g1


def hit_head(p: Performer, side: str | None) -> None:
    """A blow to the head from the front (``None``) or from the ``left``/``right``: snap, give, recover."""
    sp = p.tempo(0.85, 1.15)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = 0.0 if side is None else (1.0 if side == "left" else -1.0)
    t_hit = t0 + 0.08 / sp
    t_give = t_hit + 0.16 / sp
    t_end = t_give + p.rng.uniform(0.4, 0.6) / sp
    p.key(t_hit, head=(g.head[0] - 0.45 + 0.25 * abs(s), g.head[1] - s * 0.55, g.head[2] - s * 0.3, 0.3),
          spine=(g.spine[0] - 0.12, g.spine[1] + s * 0.10, g.spine[2] - s * 0.15))
    p.key(t_give, pelvis=(g.pelvis[0] + s * 0.04, g.pelvis[1] - 0.05, g.pelvis[2] - 0.05),
          spine=(g.spine[0] - 0.2, g.spine[1] + s * 0.18, g.spine[2] - s * 0.25),
          head=(g.head[0] - 0.25, g.head[1] - s * 0.35, g.head[2] - s * 0.2, 0.5),
          lhand=np.array(g.lhand) + (0.06, -0.10, -0.04), rhand=np.array(g.rhand) + (-0.06, -0.10, -0.04))
    if p.rng.random() < 0.5:  # catch the weight with a short step back
        rear = fw.other(fw.lead_side(g))
        b1 = fw.moved_body(p.body, 0.0, -p.rng.uniform(0.12, 0.22))
        p.swing(rear, t_hit, t_give + 0.08 / sp, p.stance_foot(rear, b1, g1), height=0.04)
        lead = fw.lead_side(g)
        p.swing(lead, t_give + 0.12 / sp, t_end - 0.08 / sp, p.stance_foot(lead, b1, g1), height=0.03)
        p.body_key(t_end, b1, rest=True)
        p.body = b1
    _guard_end(p, t_end, g1)
    p.finish(t_end, "hit_head", "reaction", () if side is None else (side,))


def hit_body(p: Performer, side: str | None) -> None:
    """A blow to the body: the trunk folds over it, the gloves drop to cover, then straighten up."""
    sp = p.tempo(0.85, 1.15)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = 0.0 if side is None else (1.0 if side == "left" else -1.0)
    fold = posed(g.with_(spine=(g.spine[0] + 0.45, g.spine[1] + s * 0.15, g.spine[2] - s * 0.2),
                         pelvis=(g.pelvis[0], g.pelvis[1] - 0.08, g.pelvis[2] - 0.07),
                         head=(g.head[0] + 0.1, g.head[1], g.head[2], 0.5)),
                 lfist=(0.09, 1.05, 0.22), rfist=(-0.09, 1.05, 0.22), lpole=(0.3, -1, -0.3), rpole=(-0.3, -1, -0.3))
    t_hit = t0 + 0.10 / sp
    t_fold = t_hit + 0.16 / sp
    t_end = t_fold + p.rng.uniform(0.45, 0.7) / sp
    p.key(t_hit, spine=(g.spine[0] + 0.28, g.spine[1], g.spine[2] - s * 0.1), pelvis=(g.pelvis[0], g.pelvis[1] - 0.03, g.pelvis[2] - 0.06))
    # the body does not stop folded: the trunk, the gloves and the legs turn round one after another
    p.key(t_fold, spine=fold.spine, head=fold.head)
    p.key(t_fold + 0.07 / sp, lhand=fold.lhand, rhand=fold.rhand, lpole=fold.lpole, rpole=fold.rpole)
    p.key(t_fold + 0.14 / sp, pelvis=fold.pelvis)
    _guard_end(p, t_end, g1)
    p.finish(t_end, "hit_body", "reaction", () if side is None else (side,))


def stagger(p: Performer) -> None:
    """Pushed back off balance: two to four hurried uneven steps backwards, arms low, then guard."""
    sp = p.tempo(0.85, 1.1)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    n = int(p.rng.integers(2, 5))
    lead = fw.lead_side(g)
    foot = fw.other(lead)
    b = p.body.copy()
    t = t0 + 0.06 / sp
    p.key(t0 + 0.10 / sp, spine=(g.spine[0] - 0.25, g.spine[1], g.spine[2]), head=(g.head[0] - 0.3, g.head[1], g.head[2], 0.4),
          lhand=np.array(g.lhand) + (0.10, -0.15, -0.05), rhand=np.array(g.rhand) + (-0.10, -0.15, -0.05))
    for k in range(n):
        d = p.rng.uniform(0.22, 0.38) * (1.0 - 0.15 * k)
        b = fw.moved_body(b, p.rng.normal(0, 0.05), -d, p.rng.normal(0, 0.08))
        dur = p.rng.uniform(0.20, 0.28) / sp
        tgt = p.stance_foot(foot, b, g1)
        if k < n - 1:
            tgt[[0, 2]] += p.rng.normal(0, 0.04, 2)
        p.swing(foot, t, t + dur, tgt, height=0.05)
        p.key(t + 0.5 * dur, pelvis=(g.pelvis[0], g.pelvis[1] - 0.04, g.pelvis[2] - 0.06),
              spine=(g.spine[0] - 0.22 + 0.05 * k, g.spine[1] + p.rng.normal(0, 0.06), g.spine[2]))
        p.body_key(t + dur, b if k == n - 1 else 0.5 * (b + p.body))
        p.body = b
        t += dur + 0.02 / sp
        foot = fw.other(foot)
    # the last foot left behind closes into the stance
    dur = 0.22 / sp
    p.swing(foot, t, t + dur, p.stance_foot(foot, b, g1), height=0.04)
    t_end = t + dur + 0.25 / sp
    p.body_key(t_end, b, rest=True)
    _guard_end(p, t_end, g1)
    p.finish(t_end, "stagger", "reaction", ())


def lose_balance(p: Performer, side: str) -> None:
    """Tip over to one side, arms flung out, and save it with a wide step that way."""
    sp = p.tempo(0.85, 1.1)
    t0 = p.begin()
    g = p.pose
    g1 = p.take_guard()
    s = 1.0 if side == "left" else -1.0
    foot = "l" if side == "left" else "r"
    t_tip = t0 + 0.30 / sp
    t_wide = t_tip + 0.25 / sp
    t_back = t_wide + 0.35 / sp
    t_end = t_back + 0.45 / sp
    arm_out = {"lhand": np.array(g.lhand) + (0.25, 0.05, -0.1), "rhand": np.array(g.rhand) + (-0.25, 0.05, -0.1)}
    p.key(t0 + 0.15 / sp, pelvis_rot=(g.pelvis_rot[0], g.pelvis_rot[1], -s * 0.10), spine=(g.spine[0] - 0.05, -s * 0.20, g.spine[2]),
          head=(g.head[0], g.head[1], s * 0.15, 0.6))
    p.key(t_tip, pelvis=(g.pelvis[0] + s * 0.10, g.pelvis[1] - 0.03, g.pelvis[2]), spine=(g.spine[0], -s * 0.35, g.spine[2]),
          pelvis_rot=(g.pelvis_rot[0], g.pelvis_rot[1], -s * 0.18), **arm_out)
    b_wide = fw.moved_body(p.body, s * p.rng.uniform(0.18, 0.3), p.rng.normal(0, 0.08))
    wide = p.stance_foot(foot, b_wide, g1)
    wide[[0, 2]] += body_to_world(np.array([0, 0, p.body[2]]), (s * 0.15, 0, 0))[[0, 2]]
    p.swing(foot, t_tip - 0.05 / sp, t_wide, wide, height=0.08)
    p.key(t_wide + 0.1 / sp, pelvis=(g.pelvis[0] + s * 0.14, g.pelvis[1] - 0.08, g.pelvis[2]),
          spine=(g.spine[0] + 0.1, s * 0.15, g.spine[2]), pelvis_rot=g.pelvis_rot,
          lhand=np.array(g.lhand) + (0.15, -0.1, 0.0), rhand=np.array(g.rhand) + (-0.15, -0.1, 0.0))
    p.body_key(t_wide + 0.1 / sp, b_wide)
    p.body = b_wide
    other = fw.other(foot)
    p.swing(other, t_back, t_back + 0.25 / sp, p.stance_foot(other, b_wide, g1), height=0.05)
    p.swing(foot, t_back + 0.27 / sp, t_end - 0.05 / sp, p.stance_foot(foot, b_wide, g1), height=0.04)
    p.body_key(t_end, b_wide, rest=True)
    _guard_end(p, t_end, g1)
    p.finish(t_end, "lose_balance", "reaction", (side,))


def lying_pose(base: Pose) -> Pose:
    """Flat on the back, arms out on the floor (the fists are placed in the body frame)."""
    return base.with_(pelvis=(0.0, LYING_PELVIS, -0.62), pelvis_rot=(0.0, -1.50, 0.0), spine=(0.02, 0.0, 0.0),
                      head=(0.12, 0.0, 0.0, 0.0), clav=(0.0, 0.0, 0.0, 0.0))


def _foot_flat_out(body: np.ndarray, x: float, z: float, yaw: float) -> np.ndarray:
    """A foot lying heel down, toes up, ``x``/``z`` in the body frame."""
    pitch = -1.25
    c, s = np.cos(pitch), np.sin(pitch)
    toe = np.array(TOE)
    rel = np.array([toe[0], c * toe[1] - s * toe[2], s * toe[1] + c * toe[2]])
    ankle = body_to_world(body, (x, ANKLE_HEIGHT + 0.01, z))
    ball = ankle + rel  # yaw about the body heading is small; ignore it for the height
    return np.array([ball[0], ball[1], ball[2], body[2] + yaw, pitch])


def fall(p: Performer) -> None:
    """Knocked down backwards: knees give, sit down, roll onto the back and lie still."""
    sp = p.tempo(0.9, 1.15)
    t0 = p.begin()
    g = p.pose
    b = p.body.copy()
    lie = lying_pose(g)
    t_hit = t0 + 0.12 / sp
    t_buckle = t_hit + 0.35 / sp
    t_sit = t_buckle + 0.28 / sp
    t_roll = t_sit + 0.30 / sp
    t_flat = t_roll + 0.30 / sp
    t_end = t_flat + p.rng.uniform(0.3, 0.6)
    p.key(t_hit, head=(g.head[0] - 0.5, g.head[1], g.head[2], 0.2), spine=(g.spine[0] - 0.25, g.spine[1], g.spine[2] * 0.5),
          pelvis=(g.pelvis[0], g.pelvis[1] - 0.02, g.pelvis[2] - 0.04),
          lhand=np.array(g.lhand) + (0.12, 0.05, -0.10), rhand=np.array(g.rhand) + (-0.12, 0.05, -0.10))
    p.key(t_buckle, pelvis=(0.0, 0.56, -0.28), pelvis_rot=(g.pelvis_rot[0] * 0.5, 0.25, 0.0), spine=(0.25, 0.0, 0.0),
          head=(0.1, 0.0, 0.0, 0.6), lhand=(0.30, -0.25, 0.20), rhand=(-0.30, -0.25, 0.20))
    p.key(t_sit, pelvis=(0.0, 0.16, -0.48), pelvis_rot=(g.pelvis_rot[0] * 0.2, -0.35, 0.0), spine=(0.30, 0.0, 0.0),
          head=(0.25, 0.0, 0.0, 0.3), lhand=(0.32, -0.35, 0.0), rhand=(-0.32, -0.35, 0.0))
    p.key(t_roll, pelvis=(0.0, 0.13, -0.58), pelvis_rot=(0.0, -1.15, 0.0), spine=(0.15, 0.0, 0.0), head=(0.35, 0.0, 0.0, 0.0))
    for s, x in (("l", 0.13), ("r", -0.13)):
        tgt = _foot_flat_out(b, x, 0.12 + p.rng.normal(0, 0.04), x * 1.5)
        p.swing(s, t_sit + 0.05 / sp, t_flat, tgt, height=0.10, pitch=-0.6)
    lie_keys = lie.values()
    for name in ("pelvis", "pelvis_rot", "spine", "head", "clav"):
        p.rest(t_flat, **{name: lie_keys[name]})
    for side, x in (("l", 0.42), ("r", -0.42)):
        y = 0.12 if (p.sword and side == "r") else 0.06  # the grip of a sword lies on its guard
        p.rest(t_sit, **{f"{side}hand_body": (x * 0.8, 0.3, -0.6)})
        p.key(t_roll, **{f"{side}hand_w": [0.6]})
        p.rest(t_flat, **{f"{side}hand_body": (x, y, -0.85 + p.rng.normal(0, 0.05)), f"{side}hand_w": [1.0]})
    p.rest(t_flat, lpole=(0.6, -0.6, 0.5), rpole=(-0.6, -0.6, 0.5))  # elbows out on the floor, not into it
    if p.sword:
        p.rest(t_sit, blade_body=(-0.6, 0.3, 0.7))
        p.rest(t_flat, blade_body=(-0.7, 0.02, 0.7))
    p.pose = lie
    p.lying = "supine"
    p.finish(t_end, "fall", "reaction", ())


def get_up(p: Performer) -> None:
    """From lying on the back: sit up on the hands, pull the feet in, rise through a crouch to guard."""
    sp = p.tempo(0.9, 1.15)
    t0 = p.begin()
    b = p.body.copy()
    g1 = p.take_guard()
    t_sit = t0 + 0.55 / sp
    t_feet = t_sit + 0.35 / sp
    t_crouch = t_feet + 0.45 / sp
    t_rise = t_crouch + 0.45 / sp
    t_end = t_rise + 0.45 / sp
    p.key(t_sit, pelvis=(0.0, 0.12, -0.58), pelvis_rot=(0.0, -0.45, 0.0), spine=(0.35, 0.0, 0.0), head=(0.1, 0.0, 0.0, 0.6))
    for side, x in (("l", 0.25), ("r", -0.25)):
        y = 0.14 if (p.sword and side == "r") else 0.05
        p.key(t_sit, **{f"{side}hand_body": (x, y, -0.88)})
        p.key(t_feet, **{f"{side}hand_body": (x, y, -0.82), f"{side}hand_w": [1.0]})
    b1 = fw.moved_body(b, 0.0, -0.25)
    for s, x in (("l", 0.13), ("r", -0.13)):
        flat = body_to_world(b, (x, 0.0, -0.22))
        tgt = np.array([flat[0], p.feet[s][1] * 0 + 0.015, flat[2], b[2] + x * 0.8, 0.0])
        p.swing(s, t_sit - 0.15 / sp, t_feet, tgt, height=0.12, pitch=-0.3)
    p.key(t_crouch, pelvis=(0.0, 0.46, -0.42), pelvis_rot=(0.0, 0.55, 0.0), spine=(0.45, 0.0, 0.0), head=(-0.2, 0.0, 0.0, 0.8),
          lhand_w=[0.5], rhand_w=[0.5], lhand_body=(0.25, 0.25, -0.45), rhand_body=(-0.25, 0.25, -0.45))
    p.key(t_rise, pelvis=(0.0, 0.84, -0.30), pelvis_rot=(0.0, 0.25, 0.0), spine=(0.2, 0.0, 0.0), head=(0.0, 0.0, 0.0, 1.0),
          lhand_w=[0.0], rhand_w=[0.0])
    # step into the stance around the new body frame
    lead = fw.lead_side(g1)
    rear = fw.other(lead)
    p.swing(rear, t_rise - 0.1 / sp, t_rise + 0.18 / sp, p.stance_foot(rear, b1, g1), height=0.05)
    p.swing(lead, t_rise + 0.2 / sp, t_end - 0.1 / sp, p.stance_foot(lead, b1, g1), height=0.04)
    # the pelvis track is relative to the body frame, which moves to b1 as the stance forms
    p.body_key(t_rise, b, rest=True)
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, g1)
    p.pose = g1
    p.lying = None
    p.finish(t_end, "get_up", "reaction", ())
