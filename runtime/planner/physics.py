"""Jakobsen's method for the first frames after a blow, and matching the result to a response motion.

Each joint is a particle (Verlet integration), bones are distance
constraints, a PD controller pulls every particle toward the pose the
motion would have had, the support foot is pinned to the floor, and the
floor holds everything above it.  A blow adds its velocity to the struck
joint (and, less, to its neighbours).  After ``PHYSICS_TICKS`` the posture
(root-relative, in the body's heading frame) and its velocities are compared
with the first frames of the library's response motions of the kind the blow
calls for; the nearest is blended in.

Positions are floor space (x, y, h) in metres; one step is one tick (1/60 s).
"""

from __future__ import annotations

import numpy as np

from . import constants as K

DT = 1.0 / K.TICKS_PER_SECOND
KP = 120.0
"""PD stiffness toward the captured pose (1/s^2)."""
KD = 12.0
"""PD damping (1/s)."""
ITERATIONS = 8
"""Constraint relaxation sweeps per step."""
GRAVITY = 9.81


def simulate(positions: np.ndarray, previous: np.ndarray, targets: np.ndarray, parents: tuple[int, ...],
             struck: int, impulse: np.ndarray, support: int | None, ticks: int = K.PHYSICS_TICKS) -> np.ndarray:
    """Particle trajectories (ticks + 1, J, 3) from ``positions`` (J, 3) after adding ``impulse`` (m/s) at ``struck``.

    ``previous`` is the pose one tick before (it sets the velocities),
    ``targets`` (ticks + 1, J, 3) the poses the PD controller pulls toward.
    """
    J = positions.shape[0]
    x = positions.astype(np.float64).copy()
    v = (positions - previous) / DT
    kick = np.zeros((J, 3))
    kick[struck] = impulse
    for j, p in enumerate(parents):  # the struck joint's neighbours feel half of it
        if p == struck:
            kick[j] += 0.5 * impulse
        if j == struck and p >= 0:
            kick[p] += 0.5 * impulse
    v = v + kick
    x_prev = x - v * DT
    bones = [(j, p) for j, p in enumerate(parents) if p >= 0]
    bi = np.array([j for j, _ in bones], np.int64)
    bp = np.array([p for _, p in bones], np.int64)
    rest = np.linalg.norm(positions[bi] - positions[bp], axis=1)
    pin = positions[support].copy() if support is not None else None
    out = [x.copy()]
    for k in range(1, ticks + 1):
        vel = (x - x_prev) / DT
        acc = KP * (targets[k] - x) - KD * (vel - (targets[k] - targets[k - 1]) / DT)
        acc[:, 2] -= GRAVITY * 0.2  # the PD holds most of the weight; a little sag reads as impact
        x_new = x + (x - x_prev) + acc * DT * DT
        x_prev = x
        x = x_new
        for _ in range(ITERATIONS):
            d = x[bi] - x[bp]
            length = np.linalg.norm(d, axis=1)
            length = np.where(length < 1e-9, 1e-9, length)
            corr = (0.5 * (length - rest) / length)[:, None] * d
            np.subtract.at(x, bi, corr)
            np.add.at(x, bp, corr)
            if pin is not None:
                x[support] = pin
            x[:, 2] = np.maximum(x[:, 2], 0.0)
        out.append(x.copy())
    return np.stack(out)


def heading_frame(points: np.ndarray, root: np.ndarray, heading: float) -> np.ndarray:
    """Points (..., J, 3) relative to a root floor position and heading (u forward, v left, h)."""
    c, s = np.cos(-heading), np.sin(-heading)
    dx = points[..., 0] - root[0]
    dy = points[..., 1] - root[1]
    return np.stack([c * dx - s * dy, s * dx + c * dy, points[..., 2]], axis=-1)


def match_response(sim_rel: np.ndarray, sim_vel: np.ndarray, starts: np.ndarray, start_vel: np.ndarray) -> int:
    """Index of the candidate whose first pose and velocity are nearest the simulated ones.

    ``sim_rel`` (J, 3) and ``starts`` (n, J, 3) are root-relative in the heading frame;
    velocities in m/s weigh a tenth of a second of motion.
    """
    d = ((starts - sim_rel[None]) ** 2).sum(axis=(1, 2)) + 0.01 * ((start_vel - sim_vel[None]) ** 2).sum(axis=(1, 2))
    return int(np.argmin(d))
