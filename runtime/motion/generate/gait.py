"""Gait cycles for the running library: speed-dependent gait parameters, the body path, footsteps.

Locomotion is planned as footsteps.  A stride (``cycle``) runs from a
touchdown of the left foot to the next one: the right foot lands half way,
each foot is planted where the body will be over it at mid-stance (the ankle
landing 40 % of the stance's travel ahead of the hip), stays still while on
the ground (the heel rising before toe-off, the ball fixed) and swings to its
next footstep with a heel kick that grows with speed.  A foot leaves the
ground when its contact time is up, or earlier if the body would otherwise
outrun it.  The body path is integrated from a speed that blends from the
stride's start to its end speed and a heading that turns smoothly, so
consecutive strides join with continuous velocity.  Cadence, contact time,
pelvis height, lean and arm swing follow the speed (``gait_at``).

Turning is bounded by grip: a stride's heading may change only as fast as a
runner's sideways acceleration allows (``LATERAL_G``: v * dpsi/dt at its peak,
``turn_limit``), so at a sprint a stride turns less than 20 degrees, at a run
about 40; a sharper turn has to shed speed in the same stride (at most
``BRAKE`` m/s^2) or in a slowing stride before it.  ``cycle`` clips every
stride's turn to the limit.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields

import numpy as np

from .performer import Performer
from .poses import Pose
from .skeleton import BALL_HEIGHT
from .tracks import minimum_jerk

WALK, RUN, SPRINT = 1.4, 3.5, 6.0
"""Nominal speeds, m/s."""
LATERAL_G = 0.65
"""Hardest sideways acceleration of a curving stride, in g (v^2 / R at its peak)."""
CUT_G = 0.8
"""Hardest sideways acceleration of a cut (a dodge: one hard plant), in g."""
BRAKE = 4.0
"""Hardest deceleration (m/s^2) a runner brings into a turning or cutting stride."""
G = 9.81
_AHEAD = 0.13
"""The ball of a flat foot is this far ahead of its ankle."""


@dataclass(frozen=True)
class Gait:
    cadence: float
    """Steps per second."""
    contact: float
    """Seconds a foot is on the ground per step."""
    stance_h: float
    """Pelvis height at mid-stance."""
    flight_h: float
    """Pelvis height between contacts (flight, or double support when walking)."""
    lean: float
    width: float
    """Lateral offset of each foot from the path."""
    lift: float
    """Height of the ball at the heel kick."""
    toe_off: float
    """Heel lift at toe-off, rad."""
    arm: float
    """Fore-aft swing of the fists, metres."""
    bend: float
    """How far the fists come up towards the chest (elbow flexion), metres."""
    sway: float
    twist: float


_TABLE: list[tuple[float, Gait]] = [
    # speed      cadence contact stance_h flight_h lean  width  lift  toe_off arm  bend  sway  twist
    (0.8, Gait(1.65, 0.68, 0.955, 0.945, 0.03, 0.090, 0.07, 0.70, 0.10, 0.00, 0.020, 0.06)),
    (WALK, Gait(1.90, 0.58, 0.950, 0.935, 0.04, 0.085, 0.10, 0.85, 0.18, 0.05, 0.025, 0.08)),
    (2.4, Gait(2.50, 0.30, 0.925, 0.940, 0.08, 0.065, 0.22, 0.95, 0.20, 0.22, 0.015, 0.10)),
    (RUN, Gait(2.85, 0.21, 0.905, 0.945, 0.12, 0.055, 0.32, 1.00, 0.22, 0.28, 0.012, 0.11)),
    (SPRINT, Gait(3.50, 0.13, 0.885, 0.935, 0.22, 0.035, 0.48, 1.10, 0.32, 0.34, 0.008, 0.12)),
]


def gait_at(speed: float) -> Gait:
    """Gait parameters at ``speed`` m/s, interpolated in the table (clamped at its ends)."""
    xs = [v for v, _ in _TABLE]
    out = {}
    for f in fields(Gait):
        ys = [getattr(g, f.name) for _, g in _TABLE]
        out[f.name] = float(np.interp(speed, xs, ys))
    return Gait(**out)


def stride_time(v0: float, v1: float) -> float:
    """Seconds of a stride (left touchdown to left touchdown) from ``v0`` to ``v1`` m/s, as ``cycle`` plans it."""
    return 2.0 / gait_at(max(0.5 * (v0 + v1), 0.8)).cadence


_S = np.linspace(0.0, 1.0, 201)
_MJ_RATE = 30.0 * _S**2 * (1.0 - _S) ** 2
"""The rate of the minimum-jerk blend per unit of its parameter (peak 1.875 half way)."""
_MJ_ACCEL_PEAK = 10.0 * np.sqrt(3.0) / 3.0
"""Peak second derivative of the minimum-jerk blend (5.77, at 21 % and 79 %)."""


def turn_limit(v0: float, v1: float, duration: float | None = None, g_lat: float = LATERAL_G) -> float:
    """The largest heading change (rad) of a stride from ``v0`` to ``v1`` whose sideways acceleration
    v(t) * dpsi/dt stays within ``g_lat`` g, the heading turning by minimum jerk as ``Path`` turns it."""
    T = stride_time(v0, v1) if duration is None else duration
    v = v0 + (v1 - v0) * minimum_jerk(_S)
    peak = float(np.max(v * _MJ_RATE))
    return float("inf") if peak <= 1e-9 else g_lat * G * T / peak


def cut_limit(duration: float, g_lat: float = CUT_G) -> float:
    """The farthest (metres) a stride of ``duration`` s can shift sideways by minimum jerk within ``g_lat`` g."""
    return g_lat * G * duration**2 / _MJ_ACCEL_PEAK


@dataclass
class Footstep:
    t: float
    """Touchdown time."""
    ball: np.ndarray
    yaw: float
    contact: float = float("inf")
    """How long the foot stays down (until the next step says otherwise)."""


@dataclass
class Runner(Performer):
    """A performer who also keeps a gait: speed and the last footstep of each foot."""

    speed: float = 0.0
    last: dict[str, Footstep] = field(default_factory=dict)

    def __post_init__(self) -> None:
        super().__post_init__()
        for s in ("l", "r"):
            self.last[s] = Footstep(0.0, self.feet[s][:3].copy(), float(self.feet[s][3]))

    @property
    def moving(self) -> bool:
        return self.speed > 0.05


def _fwd(psi: float) -> np.ndarray:
    return np.array([np.sin(psi), np.cos(psi)])


def _left(psi: float) -> np.ndarray:
    return np.array([np.cos(psi), -np.sin(psi)])


class Path:
    """The body frame over one action: speed and heading blended by minimum jerk, integrated."""

    def __init__(self, start: np.ndarray, duration: float, v0: float, v1: float, turn: float = 0.0,
                 lateral: float = 0.0, samples: int = 241, *, brake: bool = False) -> None:
        self.T = duration
        s = np.linspace(0.0, 1.0, samples)
        m = minimum_jerk(s)
        # braking to a stop sheds speed evenly (a firm stop), anything else blends smoothly
        speed = v0 + (v1 - v0) * (s if brake else m)
        heading = start[2] + turn * m
        dt = duration / (samples - 1)
        vx, vz = speed * np.sin(heading), speed * np.cos(heading)
        x = start[0] + np.concatenate([[0.0], np.cumsum(0.5 * (vx[1:] + vx[:-1]) * dt)])
        z = start[1] + np.concatenate([[0.0], np.cumsum(0.5 * (vz[1:] + vz[:-1]) * dt)])
        side = _left(start[2] + 0.5 * turn)
        x = x + side[0] * lateral * m
        z = z + side[1] * lateral * m
        self.s, self.x, self.z, self.psi, self.v1 = s, x, z, heading, v1

    def at(self, s: float) -> np.ndarray:
        """Body frame (x, z, heading) at fraction ``s``; beyond 1 it carries on at the end speed."""
        if s <= 1.0:
            return np.array([np.interp(s, self.s, self.x), np.interp(s, self.s, self.z), np.interp(s, self.s, self.psi)])
        end = self.at(1.0)
        d = _fwd(end[2]) * self.v1 * (s - 1.0) * self.T
        return np.array([end[0] + d[0], end[1] + d[1], end[2]])

    def velocity(self, s: float) -> np.ndarray:
        h = 1e-3
        a, b = self.at(max(s - h, 0.0)), self.at(min(s + h, 1.0))
        return (b - a) / ((min(s + h, 1.0) - max(s - h, 0.0)) * self.T)


def _foot_state(step: Footstep, pitch: float = 0.0) -> np.ndarray:
    return np.r_[step.ball, step.yaw, pitch]


_BEHIND = 0.45
"""Metres the hip may get ahead of a planted ball before the foot must leave the ground."""


def _latest_lift(path: Path, t0: float, ball: np.ndarray) -> float:
    """When the body on ``path`` (starting at ``t0``) gets too far past a ball planted on the floor."""
    s = path.s
    along = (path.x - ball[0]) * np.sin(path.psi) + (path.z - ball[2]) * np.cos(path.psi)
    past = np.nonzero(along > _BEHIND)[0]
    return float("inf") if past.size == 0 else t0 + float(s[past[0]]) * path.T


def _place(p: Runner, foot: str, t_td: float, ball: np.ndarray, yaw: float, t_off: float | None, g: Gait,
           *, lift: float | None = None, toe_off: float | None = None, contact: float | None = None,
           path: Path | None = None, t0: float = 0.0) -> None:
    """Lift ``foot`` off its last footstep and plant it at ``ball`` at ``t_td``.

    It lifts at ``t_off``, by default when its last footstep's contact time is up; the new
    footstep is planned to stay down ``contact`` (default: the gait's).
    """
    prev = p.last[foot]
    tr = p.tracks[f"{foot}foot"]
    if t_off is None:
        t_off = prev.t + prev.contact
        if path is not None:  # speeding up: the foot leaves before the body outruns it
            t_off = min(t_off, _latest_lift(path, t0, prev.ball))
    t_off = max(t_off, prev.t + 0.08)
    if t_td < t_off + 0.08:
        raise ValueError("a swing too short to plan")
    toe = g.toe_off if toe_off is None else toe_off
    heel = max(prev.t + 0.45 * (t_off - prev.t), tr.last_time + 1e-3)
    if heel < t_off - 0.03:  # the heel comes up before the ball leaves the ground
        tr.rest(heel, _foot_state(prev))
    tr.rest(t_off, _foot_state(prev, toe))
    lift = g.lift if lift is None else lift
    span = t_td - t_off
    for frac, up, pitch, along in ((0.28, lift, min(1.35, toe * 1.25), 0.12), (0.58, 0.55 * lift + 0.03, 0.45, 0.55),
                                   (0.85, 0.04 + 0.12 * lift, -0.15, 0.93)):
        pos = prev.ball + along * (ball - prev.ball)
        pos = pos.copy()
        pos[1] = BALL_HEIGHT + up
        yaw_k = prev.yaw + along * (yaw - prev.yaw)
        tr.key(t_off + frac * span, np.r_[pos, yaw_k, pitch])
    tr.rest(t_td, np.r_[ball, yaw, 0.0])
    p.last[foot] = Footstep(t_td, ball.copy(), yaw, g.contact if contact is None else contact)
    p.feet[foot] = np.r_[ball, yaw, 0.0]


def _footstep(path: Path, s_td: float, contact: float, side: float, width: float) -> tuple[np.ndarray, float]:
    """Where a foot landing at fraction ``s_td`` goes: under the body at its mid-stance."""
    mid = path.at(s_td + 0.5 * contact / path.T)
    f, l_ = _fwd(mid[2]), _left(mid[2])
    travel = float(np.linalg.norm(path.at(s_td + contact / path.T)[:2] - path.at(s_td)[:2]))
    # the ankle (13 cm behind the ball) lands 40 % of the stance's travel ahead of the hip
    xz = mid[:2] + (_AHEAD - 0.1 * travel) * f + side * width * l_
    return np.array([xz[0], BALL_HEIGHT, xz[1]]), float(mid[2] + side * 0.06)


def _arms(pose: Pose, g: Gait, forward: str, scale: float = 1.0) -> dict[str, tuple[float, ...]]:
    """Chest-frame fists and elbows with the ``forward`` side's fist in front, the other behind."""
    out: dict[str, tuple[float, ...]] = {}
    for side, sx in (("l", 1.0), ("r", -1.0)):
        front = side == forward
        a = g.arm * scale
        if front:
            fist = (sx * 0.15, -0.45 + 1.2 * g.bend, 0.06 + a)
        else:
            fist = (sx * 0.19, -0.45 + 0.6 * g.bend, 0.02 - 0.8 * a)
        out[f"{side}hand"] = fist
        out[f"{side}pole"] = (sx * 0.3, -0.7, -0.8)
    return out


def cycle(p: Runner, v1: float, turn: float = 0.0, lateral: float = 0.0, *, duration: float | None = None,
           start: bool = False, upper: Mapping[str, object] | None = None, upper_at: float = 0.5,
           step_scale: float = 1.0) -> float:
    """One stride from this left touchdown to the next (from standing with ``start``); returns its end time."""
    v0 = p.speed
    vm = 0.5 * (v0 + v1) if not start else 0.6 * v1
    g = gait_at(max(vm, 0.8))
    T = duration or (2.0 / g.cadence) * (1.25 if start else 1.0)
    t0 = p.t
    T = p.at_frame(t0 + T) - t0
    contact = min(g.contact, 0.7 * T)
    # grip: no stride turns or cuts faster than the feet can push sideways
    lim = turn_limit(v0, v1, T)
    turn = float(np.clip(turn, -lim, lim))
    cut = cut_limit(T)
    lateral = float(np.clip(lateral, -cut, cut))
    path = Path(p.body, T, v0, v1, turn, lateral)
    pose = p.pose
    # the two footsteps of the stride
    t_r = t0 + 0.5 * T * (1.15 if start else 1.0)
    s_r = (t_r - t0) / T
    g_r = gait_at(max(v0 + (v1 - v0) * float(minimum_jerk(np.array(s_r))), 0.8))
    ball, yaw = _footstep(path, s_r * step_scale, g_r.contact, -1.0, g_r.width)
    _place(p, "r", t_r, ball, yaw, (t0 + 0.12 * T) if start else None, g_r, lift=g.lift * (0.6 if start else 1.0),
           path=path, t0=t0)
    step_r = p.last["r"]  # it must lift before this stride's body gets too far past it
    step_r.contact = min(step_r.contact, _latest_lift(path, t0, step_r.ball) - step_r.t)
    t_l = t0 + T
    g_l = gait_at(max(v1, 0.8))  # the next stride runs at the end speed: plant for it
    ball, yaw = _footstep(path, 1.0, g_l.contact, 1.0, g_l.width)
    _place(p, "l", t_l, ball, yaw, (t_r - 0.3 * (t_r - t0)) if start else None, g_l, path=path, t0=t0)
    # the body frame, keyed with its velocity
    for s in (0.25, 0.5, 0.75, 1.0):
        p.body_key(t0 + s * T, path.at(s), vel=tuple(path.velocity(s)))
    # pelvis up and down and over the stance foot; trunk and arms in counter phase
    keys: dict[float, dict[str, object]] = {}
    for half, side, sx in ((0.0, "l", 1.0), (0.5, "r", -1.0)):
        s_mid = half + 0.5 * contact / T
        s_air = half + 0.5 * (contact / T + 0.5)
        if s_mid > 1e-3:
            keys.setdefault(round(s_mid, 6), {})["pelvis"] = (sx * g.sway, g.stance_h, 0.0)
        keys.setdefault(round(s_air, 6), {})["pelvis"] = (0.0, g.flight_h, 0.0)
    rate = turn / T
    roll = float(np.clip(-0.05 * max(v1, v0) * rate, -0.35, 0.35))
    for s, fwd_leg in ((0.5, "r"), (1.0, "l")):
        sign = -1.0 if fwd_leg == "l" else 1.0
        keys.setdefault(s, {}).update(
            pelvis_rot=(sign * g.twist, 0.05 + 0.3 * g.lean, roll), spine=(g.lean, 0.0, -sign * 1.4 * g.twist),
            head=(-0.05 - 0.2 * g.lean, 0.0, 0.0, 1.0), **_arms(pose, g, "r" if fwd_leg == "l" else "l"))
    if upper:
        keys.setdefault(round(upper_at, 6), {}).update(upper)
    for s in sorted(keys):
        p.key(t0 + s * T, **keys[s])
    p.body = path.at(1.0)
    p.speed = v1
    p.t = t_l
    return t_l


# ---- actions ----------------------------------------------------------------------------
