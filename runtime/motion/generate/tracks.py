"""Key-framed channels, interpolated by quintic Hermite splines (minimum jerk between rests).

A ``Track`` is one named channel of a few dimensions (a hand target, the
pelvis offset, a foot).  Actions put keys on it: a time, a value and, per
dimension, an optional velocity and acceleration.  A *rest* key has both zero;
between two rest keys the curve is exactly the minimum-jerk profile
``10 s^3 - 15 s^4 + 6 s^5``, so every boundary between actions is a moment of
zero velocity and zero acceleration.  An interior key left *auto* gets a
shape-preserving velocity (zero at a reversal, like the full extension of a
punch) and the divided-difference acceleration, clipped so the curve does not
overshoot: reversals are therefore sharp (high acceleration) while rests are
soft.  Evaluation is vectorised over all frames of a session.
"""

from __future__ import annotations

import numpy as np

AUTO = float("nan")
"""Velocity or acceleration left to the spline (per dimension)."""

_ACC_LIMIT = 3.0
"""Auto accelerations are clipped to this many |dp| / h^2 of either adjacent piece."""


class Track:
    """One channel: keys at increasing times, each with value, velocity and acceleration."""

    def __init__(self, name: str, initial: np.ndarray | list[float] | tuple[float, ...]) -> None:
        self.name = name
        v = np.asarray(initial, dtype=float).reshape(-1)
        self.dims = v.size
        self._t: list[float] = []
        self._p: list[np.ndarray] = []
        self._v: list[np.ndarray] = []
        self._a: list[np.ndarray] = []
        self._initial = v

    @property
    def last(self) -> np.ndarray:
        """The value of the latest key (the initial value before any key)."""
        return (self._p[-1] if self._p else self._initial).copy()

    @property
    def last_time(self) -> float:
        return self._t[-1] if self._t else -np.inf

    def key(self, t: float, value: np.ndarray | list[float] | tuple[float, ...] | None = None,
            vel: np.ndarray | list[float] | tuple[float, ...] | float | None = None,
            acc: np.ndarray | list[float] | tuple[float, ...] | float | None = None) -> None:
        """Add a key; ``None`` value keeps the last one, ``None`` vel/acc mean auto."""
        p = self.last if value is None else np.asarray(value, dtype=float).reshape(-1)
        if p.size != self.dims:
            raise ValueError(f"track {self.name}: key of {p.size} values, expected {self.dims}")
        vv = np.full(self.dims, AUTO) if vel is None else np.broadcast_to(np.asarray(vel, float), (self.dims,)).copy()
        aa = np.full(self.dims, AUTO) if acc is None else np.broadcast_to(np.asarray(acc, float), (self.dims,)).copy()
        if self._t and t < self._t[-1] - 1e-9:
            raise ValueError(f"track {self.name}: key at {t:.4f} s before the last key at {self._t[-1]:.4f} s")
        if self._t and t <= self._t[-1] + 1e-9:
            self._p[-1], self._v[-1], self._a[-1] = p, vv, aa
            return
        self._t.append(float(t))
        self._p.append(p)
        self._v.append(vv)
        self._a.append(aa)

    def rest(self, t: float, value: np.ndarray | list[float] | tuple[float, ...] | None = None) -> None:
        """A key with zero velocity and acceleration: the channel is still at ``t``."""
        self.key(t, value, 0.0, 0.0)

    def evaluate(self, times: np.ndarray) -> np.ndarray:
        """Values (len(times), dims); constant before the first and after the last key."""
        times = np.asarray(times, dtype=float)
        if not self._t:
            return np.broadcast_to(self._initial, (times.size, self.dims)).copy()
        t = np.asarray(self._t)
        p = np.stack(self._p)
        v, a = _fill_auto(t, p, np.stack(self._v), np.stack(self._a))
        if t.size == 1:
            return np.broadcast_to(p[0], (times.size, self.dims)).copy()
        i = np.clip(np.searchsorted(t, times, side="right") - 1, 0, t.size - 2)
        h = (t[i + 1] - t[i])[:, None]
        s = np.clip((times[:, None] - t[i][:, None]) / h, 0.0, 1.0)
        return hermite5(p[i], v[i], a[i], p[i + 1], v[i + 1], a[i + 1], h, s)


def hermite5(p0: np.ndarray, v0: np.ndarray, a0: np.ndarray, p1: np.ndarray, v1: np.ndarray,
             a1: np.ndarray, h: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The quintic with the given value, velocity and acceleration at both ends of a piece."""
    s2 = s * s
    s3 = s2 * s
    s4 = s3 * s
    s5 = s4 * s
    h00 = 1 - 10 * s3 + 15 * s4 - 6 * s5
    h10 = s - 6 * s3 + 8 * s4 - 3 * s5
    h20 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5
    h21 = 0.5 * s3 - s4 + 0.5 * s5
    h11 = -4 * s3 + 7 * s4 - 3 * s5
    h01 = 10 * s3 - 15 * s4 + 6 * s5
    return (h00 * p0 + h10 * h * v0 + h20 * h * h * a0
            + h21 * h * h * a1 + h11 * h * v1 + h01 * p1)


def _fill_auto(t: np.ndarray, p: np.ndarray, v: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Replace auto velocities and accelerations (NaN) by shape-preserving estimates."""
    v = v.copy()
    a = a.copy()
    k = t.size
    for row in (0, k - 1):  # the first and last keys are rests unless told otherwise
        v[row] = np.where(np.isnan(v[row]), 0.0, v[row])
        a[row] = np.where(np.isnan(a[row]), 0.0, a[row])
    if k < 3:
        return np.nan_to_num(v), np.nan_to_num(a)
    h = np.diff(t)[:, None]
    d = np.diff(p, axis=0) / h  # slopes of the pieces
    h0, h1 = h[:-1], h[1:]
    s0, s1 = d[:-1], d[1:]
    # velocity: weighted harmonic mean of the slopes (PCHIP), zero at a reversal or a flat
    w1 = 2 * h1 + h0
    w2 = h1 + 2 * h0
    with np.errstate(divide="ignore", invalid="ignore"):
        vh = (w1 + w2) / (w1 / s0 + w2 / s1)
    vh = np.where(s0 * s1 > 0, vh, 0.0)
    acc = 2 * (s1 - s0) / (h0 + h1)
    # clip so neither adjacent quintic overshoots
    lim = _ACC_LIMIT * np.minimum(np.abs(s0) / h0, np.abs(s1) / h1)
    lim = np.maximum(lim, _ACC_LIMIT * np.maximum(np.abs(s0) / h0, np.abs(s1) / h1) * (s0 * s1 < 0))
    acc = np.clip(acc, -lim, lim)
    inner_v = v[1:-1]
    inner_a = a[1:-1]
    v[1:-1] = np.where(np.isnan(inner_v), vh, inner_v)
    a[1:-1] = np.where(np.isnan(inner_a), acc, inner_a)
    return np.nan_to_num(v), np.nan_to_num(a)


def minimum_jerk(s: np.ndarray) -> np.ndarray:
    """The minimum-jerk blend 0 -> 1 for ``s`` in [0, 1] (zero velocity and acceleration at both ends)."""
    s = np.clip(s, 0.0, 1.0)
    return s * s * s * (10 - 15 * s + 6 * s * s)
