"""The performer: an actor's state and the vocabulary actions are written in.

An action is a short script of keys on the rig's tracks (``rig.TRACK_DIMS``),
written at absolute session times: "at t0 + 0.12 s the lead fist is at the
target", "the right foot lifts at t1 and lands there at t2".  The performer
keeps what the actor is doing now (the time, the body frame on the floor,
where each foot is planted, the guard held) so the next action starts from
it, and records every action's frames and labels as an ``ActionAnnotation``.

At a boundary between actions (``begin`` with ``still=True``) every track gets
a rest key: all of the body is momentarily still with both feet planted, as
an actor is between two moves.  Feet only move through ``swing`` (lifted,
single support) and ``pivot`` (turning on the ball of a planted foot), so a
planted ball never slides.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..annotations import ActionAnnotation
from .poses import Pose, jitter
from .rig import TRACK_DIMS, RigOutput, evaluate
from .skeleton import BALL_HEIGHT
from .tracks import Track

UPPER = ("pelvis", "pelvis_rot", "spine", "head", "clav", "lhand", "rhand", "lpole", "rpole",
         "lwrist", "rwrist", "lhand_w", "rhand_w", "blade")
"""Tracks a ``Pose`` sets."""


def body_to_world(body: np.ndarray, point: np.ndarray | tuple[float, ...]) -> np.ndarray:
    """A body-frame point (x left, y up, z forward) in world coordinates."""
    x, z, psi = body
    bx, by, bz = point
    c, s = np.cos(psi), np.sin(psi)
    return np.array([x + c * bx + s * bz, by, z - s * bx + c * bz])


@dataclass
class Performer:
    """One actor performing one take."""

    fps: float
    rng: np.random.Generator
    pose: Pose
    """The guard (or rest) pose the actor is in, or last was in."""
    body: np.ndarray = field(default_factory=lambda: np.zeros(3))
    """Body frame on the floor: x, z, heading (rad)."""
    t: float = 0.0
    """Now, seconds (a whole frame at every boundary)."""
    records: list[ActionAnnotation] = field(default_factory=list)
    tracks: dict[str, Track] = field(default_factory=dict)
    feet: dict[str, np.ndarray] = field(default_factory=dict)
    """Where each foot (``l``, ``r``) is: ball x, y, z, yaw, pitch (world)."""
    guards: dict[str, Pose] = field(default_factory=dict)
    """The recurring guard (or rest) poses of the library, by name."""
    guard: str = ""
    """Name of the guard the actor holds (``pose`` is an instance of it)."""
    lying: str | None = None
    """``supine`` or ``prone`` after a fall, until the actor gets up."""
    sword: bool = False
    """A sword in the right hand (it must stay off the floor when the actor falls)."""
    _start: int = 0

    def __post_init__(self) -> None:
        vals = self.pose.values()
        for name, dims in TRACK_DIMS.items():
            init = vals.get(name, np.zeros(dims))
            self.tracks[name] = Track(name, init)
        self.tracks["head"] = Track("head", vals["head"])
        self.tracks["body"] = Track("body", self.body)
        self.tracks["blade_body"] = Track("blade_body", [0.0, 0.0, 1.0])
        for s in ("l", "r"):
            self.feet[s] = self.stance_foot(s, self.body, self.pose)
            self.tracks[f"{s}foot"] = Track(f"{s}foot", self.feet[s])

    def take_guard(self, name: str | None = None, *, exact: bool = False) -> Pose:
        """The guard ``name`` (default: the one held) as the actor takes it this time."""
        name = name or self.guard
        base = self.guards[name]
        return base if exact else jitter(base, self.rng)

    def tempo(self, lo: float = 0.85, hi: float = 1.2) -> float:
        """A random tempo for the next action (1 = the nominal timing)."""
        return float(self.rng.uniform(lo, hi))

    # ---- time and records -------------------------------------------------------------
    @property
    def frame(self) -> int:
        return round(self.t * self.fps)

    def at_frame(self, t: float) -> float:
        """``t`` moved up to the next whole frame."""
        return float(np.ceil(t * self.fps - 1e-6) / self.fps)

    def begin(self, *, still: bool = True) -> float:
        """Start an action now and return when its movement starts.

        With ``still`` every track rests here (a boundary pose) and stays still
        for a frame or two before the action moves (``finish`` adds as many at
        its end), so a boundary is a short still moment, not a single frame.
        """
        self._start = self.frame
        if not still:
            return self.t
        for tr in self.tracks.values():
            tr.rest(self.t)
        lead = int(self.rng.integers(1, 3)) / self.fps
        for tr in self.tracks.values():
            tr.rest(self.t + lead)
        return self.t + lead

    def finish(self, t_end: float, base: str, category: str, modifiers: tuple[str, ...] = (), *,
               still: bool = True, active: tuple[float, float] | None = None, **fields: object) -> ActionAnnotation:
        """End the action at ``t_end`` (rounded up to a frame) and record it."""
        t_end = self.at_frame(t_end)
        if still:
            for tr in self.tracks.values():
                if tr.last_time < t_end - 1e-9:
                    tr.rest(t_end)
                else:
                    tr.rest(t_end, tr.last)
            t_end += int(self.rng.integers(1, 3)) / self.fps
            for tr in self.tracks.values():
                tr.rest(t_end)
        end = round(t_end * self.fps)
        if end <= self._start:
            raise ValueError(f"{base}: an action of no frames")
        act = None
        if active is not None:
            a0 = max(self._start, round(active[0] * self.fps))
            a1 = min(end, max(a0 + 1, round(active[1] * self.fps)))
            act = (a0, a1)
        rec = ActionAnnotation(self._start, end, base, category, tuple(modifiers), active=act, **fields)  # type: ignore[arg-type]
        self.records.append(rec)
        self.t = t_end
        return rec

    # ---- keys ---------------------------------------------------------------------------
    def key(self, t: float, **values: object) -> None:
        """Auto keys (the curve passes through, smoothly) on the named tracks."""
        for name, v in values.items():
            self.tracks[name].key(t, np.asarray(v, float))

    def rest(self, t: float, **values: object) -> None:
        """Rest keys (still at ``t``) on the named tracks."""
        for name, v in values.items():
            self.tracks[name].rest(t, np.asarray(v, float))

    def set_pose(self, t: float, pose: Pose, *, rest: bool = True, only: tuple[str, ...] = UPPER) -> None:
        """Key the upper body (and pelvis) to ``pose`` at ``t``."""
        vals = pose.values()
        for name in only:
            if rest:
                self.tracks[name].rest(t, vals[name])
            else:
                self.tracks[name].key(t, vals[name])

    def body_key(self, t: float, body: np.ndarray | tuple[float, float, float], *, rest: bool = False,
                 vel: tuple[float, float, float] | None = None) -> None:
        b = np.asarray(body, float)
        if rest:
            self.tracks["body"].rest(t, b)
        else:
            self.tracks["body"].key(t, b, vel=None if vel is None else np.asarray(vel, float))

    # ---- feet ---------------------------------------------------------------------------
    def stance_foot(self, side: str, body: np.ndarray, pose: Pose) -> np.ndarray:
        """World ball position, yaw and heel lift the stance of ``pose`` gives a foot."""
        fx, fz, fyaw, heel = pose.lfoot if side == "l" else pose.rfoot
        p = body_to_world(np.asarray(body, float), (fx, BALL_HEIGHT, fz))
        return np.array([p[0], p[1], p[2], body[2] + fyaw, heel])

    def stance_center(self, pose: Pose, heading: float) -> np.ndarray:
        """The body frame implied by where both feet are now, at ``heading``."""
        out = []
        for s in ("l", "r"):
            fx, fz, _, _ = pose.lfoot if s == "l" else pose.rfoot
            c, sn = np.cos(heading), np.sin(heading)
            off = np.array([c * fx + sn * fz, -sn * fx + c * fz])
            out.append(self.feet[s][[0, 2]] - off)
        m = np.mean(out, axis=0)
        return np.array([m[0], m[1], heading])

    def swing(self, side: str, t0: float, t1: float, target: np.ndarray, *, height: float = 0.07,
              pitch: float = 0.15, apex: float = 0.5) -> None:
        """Lift a foot at ``t0`` and plant it at ``target`` (ball x, y, z, yaw, pitch) at ``t1``."""
        tr = self.tracks[f"{side}foot"]
        start = self.feet[side].copy()
        tr.rest(t0, start)
        tm = t0 + apex * (t1 - t0)
        mid = start + apex * (target - start)
        mid[1] = max(start[1], target[1]) + height
        mid[4] = max(start[4], target[4]) * 0.5 + pitch
        tr.key(tm, mid)
        tr.rest(t1, target)
        self.feet[side] = np.asarray(target, float).copy()

    def pivot(self, side: str, t0: float, t1: float, yaw: float, heel: float, *, lift: float = 0.25) -> None:
        """Turn a planted foot on its ball (heel raised on the way); the ball does not move."""
        tr = self.tracks[f"{side}foot"]
        start = self.feet[side].copy()
        end = start.copy()
        end[3], end[4] = yaw, heel
        tr.rest(t0, start)
        mid = 0.5 * (start + end)
        mid[4] = max(start[4], heel, lift)
        tr.key(0.5 * (t0 + t1), mid)
        tr.rest(t1, end)
        self.feet[side] = end

    def foot_key(self, side: str, t: float, value: np.ndarray, *, rest: bool = True) -> None:
        tr = self.tracks[f"{side}foot"]
        if rest:
            tr.rest(t, value)
        else:
            tr.key(t, value)
        self.feet[side] = np.asarray(value, float).copy()

    # ---- output -------------------------------------------------------------------------
    def breathing(self, frames: int) -> dict[str, np.ndarray]:
        """Slow breathing and sway added on top of the tracks (millimetres at the hands)."""
        t = np.arange(frames) / self.fps
        period = self.rng.uniform(3.2, 4.2)
        phase = self.rng.uniform(0, 2 * np.pi)
        b = np.sin(2 * np.pi * t / period + phase)
        sway = np.sin(2 * np.pi * t / (period * 2.3) + 1.7 * phase)
        return {"spine": np.stack([0.006 * b, 0.003 * sway, np.zeros(frames)], 1),
                "clav": np.stack([0.012 * b, np.zeros(frames), 0.012 * b, np.zeros(frames)], 1)}

    def render(self, skeleton, name: str = "") -> RigOutput:  # type: ignore[no-untyped-def]
        """Evaluate every track over the take's frames and solve the rig."""
        frames = self.frame + 1 if not self.records else self.records[-1].end
        times = np.arange(frames) / self.fps
        ch = {n: tr.evaluate(times) for n, tr in self.tracks.items()}
        for n, extra in self.breathing(frames).items():
            ch[n] = ch[n] + extra
        out = evaluate(skeleton, self.fps, ch, name)
        out.motion.meta["body"] = ch["body"]
        return out
