"""Close quarters in the running library: grabs from a standstill and from a walk, short steps.

A chase does not only end at a run.  A chaser who has caught up with a runner
standing still (or walking) closes the last metre with a quick step or a lunge
and grabs with both hands; a runner squares up with a step or two forward,
back or aside.  Every action here is performed from the standing pose and
ends in it again, with a still moment on both feet at either end, except the
grab from a walk, which starts at a left touchdown at walking speed (like
``stop``) and ends standing.

* ``grab``: a quick step forward (0.3-0.55 m, step and close) or a lunge (the
  front foot shoots 0.6-0.85 m forward, the trunk pitched, then recovers
  backwards or brings the rear foot up), both hands reaching out in front at
  chest height and closing on what they hold, back in the standing carriage
  at the end.  Tagged ``catch attack``: the hand reaching farther strikes (the
  planner tests both).  The grab is live from a quarter of the way out until the
  hands close: what the hands meet on their way out is grabbed.
* ``walk_grab``: from a walk, a braking step forward under the reach, the
  other foot closing: standing.
* ``approach``: one step and the other foot closing, 0.3-0.8 m forward or back
  (either foot first) or 0.3-0.6 m sideways (the foot on that side first, so
  the feet never cross), upright: ``step_forward`` ... ``step_right`` with the
  family tag ``step``, as in the fighting libraries.  A ``side_step`` (a
  defence) leans away; these do not.
"""

from __future__ import annotations


from .footwork import moved_body, other
from .gait import Path, Runner, _place, gait_at
from .poses import Pose

__all__ = ["STEP_WAYS", "approach", "grab", "walk_grab"]

STEP_WAYS = {"forward": (0.0, 1.0), "back": (0.0, -1.0), "left": (1.0, 0.0), "right": (-1.0, 0.0)}
"""Body-frame (x left, z forward) direction of each approach step."""


def _reach_keys(p: Runner, t_start: float, t_out: float, t_hold: float, t_back: float, *, forward: float, height: float,
                strong: str, lean: float, drop: float, stand: Pose) -> None:
    """From ``t_start``, both fists out in front (body frame, ``forward`` m ahead at ``height``) at ``t_out``, closing on
    what they grab by ``t_hold`` and back in the standing carriage at ``t_back``; the trunk pitched
    ``lean`` rad and the pelvis ``drop`` m lower at full reach."""
    rng = p.rng
    for s, sx in (("l", 1.0), ("r", -1.0)):
        z = forward + (0.05 if s == strong else 0.0) + rng.normal(0.0, 0.015)
        y = height + rng.normal(0.0, 0.02)
        out = (sx * rng.uniform(0.12, 0.17), y, z)
        hold = (sx * rng.uniform(0.05, 0.08), y - 0.04, z - 0.06)
        # the weight rests at 0 until the reach starts: a weight left to interpolate from an earlier
        # action would drift the fists forward (see running.catch)
        p.rest(t_start, **{f"{s}hand_body": out, f"{s}hand_w": [0.0]})
        p.key(t_out, **{f"{s}hand_body": out, f"{s}hand_w": [1.0], f"{s}pole": (sx * 0.6, -1.0, -0.4)})
        p.key(t_hold, **{f"{s}hand_body": hold, f"{s}hand_w": [1.0]})
        p.rest(t_back, **{f"{s}hand_w": [0.0], f"{s}pole": stand.lpole if s == "l" else stand.rpole})
    px, py, pz = stand.pelvis
    p.key(t_out, spine=(stand.spine[0] + lean, 0.0, 0.0), pelvis=(px, py - drop, pz + 0.04),
          pelvis_rot=(0.0, stand.pelvis_rot[1] + 0.35 * lean, 0.0), clav=(0.04, 0.22, 0.04, 0.22),
          head=(-0.05, 0.0, 0.0, 1.0))
    p.key(t_hold, spine=(stand.spine[0] + 0.8 * lean, 0.0, 0.0), pelvis=(px, py - 0.8 * drop, pz + 0.02))


def grab(p: Runner, *, lunge: bool) -> None:
    """From standing: a quick step (``lunge`` False) or a lunge forward, grabbing with both hands."""
    rng = p.rng
    sp = p.tempo(0.9, 1.2)
    t0 = p.begin()
    stand = p.take_guard("stand")
    b0 = p.body.copy()
    lead = "l" if rng.random() < 0.5 else "r"
    rear = other(lead)
    strong = rear  # the hand opposite the stepping foot reaches farther
    d = rng.uniform(0.65, 0.9) if lunge else rng.uniform(0.3, 0.55)
    b1 = moved_body(b0, 0.0, d)
    ta0 = t0 + 0.04 / sp
    ta1 = ta0 + (0.20 + 0.12 * d) / sp
    t_out = ta1 + 0.02 / sp
    t_hold = t_out + rng.uniform(0.07, 0.11) / sp
    home = p.feet[lead].copy()
    p.swing(lead, ta0, ta1, p.stance_foot(lead, b1, stand), height=0.05 + 0.04 * d, pitch=-0.1 if lunge else 0.15)
    # the weight goes over the stepping foot as it lands
    p.body_key(ta1, b0 + (0.58 if lunge else 0.6) * (b1 - b0))
    if lunge and rng.random() < 0.6:  # recover backwards into the old stance
        tb0 = t_hold + 0.06 / sp
        tb1 = tb0 + (0.22 + 0.1 * d) / sp
        p.swing(lead, tb0, tb1, home, height=0.05)
        end = b0
    else:  # the rear foot comes up beside the front one
        tb0 = t_out + 0.04 / sp
        tb1 = tb0 + (0.18 + 0.12 * d) / sp
        p.swing(rear, tb0, tb1, p.stance_foot(rear, b1, stand), height=0.04 + 0.04 * d)
        end = b1
    t_end = tb1 + 0.10 / sp
    _reach_keys(p, t0, t_out, t_hold, tb1, forward=(1.0 if lunge else 0.74) + rng.normal(0.0, 0.02),
                height=rng.uniform(1.28, 1.40) if lunge else rng.uniform(1.24, 1.36), strong=strong, lean=0.58 if lunge else 0.28,
                drop=0.14 if lunge else 0.04, stand=stand)
    p.body_key(t_end, end, rest=True)
    p.body = end
    p.set_pose(t_end, stand)
    p.pose = stand
    side = "left" if strong == "l" else "right"
    p.finish(t_end, "catch", "attack", (), part=f"{side}_hand", targets=("upper_torso",), directions=("front",),
             active=(ta0 + 0.25 * (t_out - ta0), t_hold + 0.04 / sp))


def walk_grab(p: Runner) -> None:
    """From a walk: a braking step forward with the right foot under a two-handed grab, the left closes."""
    rng = p.rng
    p.begin(still=False)
    t0 = p.t
    v0 = p.speed
    g = gait_at(v0)
    D = p.at_frame(t0 + rng.uniform(0.8, 1.0)) - t0
    path = Path(p.body, D, v0, 0.0, brake=True)
    end = path.at(1.0)
    stand = p.take_guard("stand")
    t_r = t0 + 0.42 * D
    rball = p.stance_foot("r", end, stand)
    _place(p, "r", t_r, rball[:3], float(rball[3]), None, g, lift=0.6 * g.lift)
    t_l = t0 + 0.8 * D
    lball = p.stance_foot("l", end, stand)
    last = p.last["l"]  # it lifts in time to close, even after a slow walk's long contact
    t_off = max(min(last.t + last.contact, t_l - 0.22), t_r + 0.03)
    _place(p, "l", t_l, lball[:3], float(lball[3]), t_off, g, lift=0.5 * g.lift)
    for s_ in (0.25, 0.5, 0.75):
        p.body_key(t0 + s_ * D, path.at(s_), vel=tuple(path.velocity(s_)))
    t_end = p.at_frame(t0 + D)
    t_out = t_r + 0.03
    t_hold = t_out + rng.uniform(0.07, 0.11)
    _reach_keys(p, t0, t_out, t_hold, t_end - 0.08, forward=0.82 + rng.normal(0.0, 0.02), height=rng.uniform(1.22, 1.34),
                strong="l", lean=0.3, drop=0.05, stand=stand)
    p.body_key(t_end, end, rest=True)
    p.body = end
    p.speed = 0.0
    p.set_pose(t_end, stand)
    p.pose = stand
    p.finish(t_end, "catch", "attack", (), part="left_hand", targets=("upper_torso",), directions=("front",),
             active=(t0 + 0.25 * (t_out - t0), t_hold + 0.04))


def approach(p: Runner, way: str, distance: float) -> None:
    """One step ``way`` and the other foot closing beside it, upright, from standing to standing."""
    rng = p.rng
    sp = p.tempo(0.95, 1.2)
    t0 = p.begin()
    g0 = p.pose
    stand = p.take_guard("stand")
    ux, uz = STEP_WAYS[way]
    b0 = p.body.copy()
    b1 = moved_body(b0, ux * distance, uz * distance)
    first = {"left": "l", "right": "r"}.get(way) or ("l" if rng.random() < 0.5 else "r")
    second = other(first)
    ta0 = t0 + 0.04 / sp
    ta1 = ta0 + (0.22 + 0.16 * distance) / sp
    tb0 = ta1 + 0.03 / sp
    tb1 = tb0 + (0.18 + 0.10 * distance) / sp
    t_end = tb1 + 0.08 / sp
    px, py, pz = g0.pelvis
    fx = g0.lfoot[0] if second == "l" else g0.rfoot[0]
    p.key(0.5 * (ta0 + ta1), pelvis=(px + 0.2 * (fx - px), py - 0.012, pz))  # towards the standing foot
    p.swing(first, ta0, ta1, p.stance_foot(first, b1, stand), height=0.05 + 0.05 * distance)
    p.body_key(0.5 * (ta1 + tb0), b0 + 0.6 * (b1 - b0))
    fx = stand.lfoot[0] if first == "l" else stand.rfoot[0]
    p.key(0.5 * (tb0 + tb1), pelvis=(px + 0.2 * (fx - px), py - 0.012, pz))
    p.swing(second, tb0, tb1, p.stance_foot(second, b1, stand), height=0.04 + 0.04 * distance)
    p.body_key(t_end, b1, rest=True)
    p.body = b1
    p.set_pose(t_end, stand)
    p.pose = stand
    p.finish(t_end, f"step_{way}", "transition", ("step", way))
