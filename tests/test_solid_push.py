"""runtime.planner.physics.push_clear: a forced response carried clear of the other bodies (issue 10).

Hand-made capsules: a victim's response that would pass into the striker is pushed away from it,
never faster than ``RESPONSE_PUSH_SPEED`` and never back; a response that stays clear is not pushed;
a neighbour on the far side turns the push (a fan of directions); a push that cannot clear (the body
held in a ring of others) is refused; the push is measured on the body as drawn (the blend from where
the blow found it), and the simulated posture the blend starts from is carried with it.
"""

from __future__ import annotations

import numpy as np

from runtime.planner import constants as K
from runtime.planner.geometry import segment_distance
from runtime.planner.physics import DT, as_drawn, carry_sim, push_clear, response_blend_weights, simulate
from runtime.planner.props import Box


def _pole(x: np.ndarray, y: float = 0.0) -> np.ndarray:
    """(n, 1, 2, 3) one upright capsule per tick at floor (x[k], y), 0.2 to 1.6 m high."""
    n = len(x)
    caps = np.zeros((n, 1, 2, 3))
    caps[:, 0, 0] = np.stack([x, np.full(n, y), np.full(n, 0.2)], -1)
    caps[:, 0, 1] = np.stack([x, np.full(n, y), np.full(n, 1.6)], -1)
    return caps


def _depth(a: np.ndarray, b: np.ndarray, r: float) -> np.ndarray:
    return 2 * r - segment_distance(a[:, 0, 0], a[:, 0, 1], b[:, 0, 0], b[:, 0, 1])


R = np.array([0.15])


def test_a_response_into_the_striker_is_pushed_away_from_it() -> None:
    n = 30
    victim = _pole(np.linspace(0.35, 0.10, n))      # the response steps back into the striker at x = 0
    striker = _pole(np.zeros(n))
    off = push_clear(victim, R, [(striker, R)], np.array([1.0, 0.0]))
    assert off is not None
    assert np.allclose(off[:, 1], 0.0) and (off[:, 0] >= 0).all()
    assert (np.diff(off[:, 0]) >= -1e-12).all()                         # pushed, it stays pushed
    assert np.abs(np.diff(off[:, 0])).max() <= K.RESPONSE_PUSH_SPEED * DT + 1e-12
    moved = victim.copy()
    moved[..., 0] += off[:, 0, None, None]
    assert _depth(moved, striker, 0.15).max() <= K.RESPONSE_PUSH_DEPTH + 1e-9


def test_a_response_that_stays_clear_is_not_pushed() -> None:
    n = 20
    assert push_clear(_pole(np.full(n, 0.5)), R, [(_pole(np.zeros(n)), R)], np.array([1.0, 0.0])) is None
    assert push_clear(_pole(np.full(n, 0.5)), R, [], np.array([1.0, 0.0])) is None


def test_a_push_that_cannot_clear_is_refused() -> None:
    """Held in rings of bodies closer than a push can carry it out of, in every direction of the fan."""
    n = 20
    victim = _pole(np.full(n, 0.2))
    behind = _pole(np.zeros(n))
    ring = [(_pole(np.full(n, 0.2 + d * np.cos(a)), d * np.sin(a)), R)       # rings, farther than a push
            for d in (0.32, 0.57, 0.82) for a in np.radians(np.arange(-150, 151, 15))]
    assert push_clear(victim, R, [(behind, R), *ring], np.array([1.0, 0.0])) is None


def test_a_neighbour_on_the_far_side_turns_the_push() -> None:
    """Issue 10, tight-ring: a crowd's neighbour stands right behind the victim, away from the striker;
    the push turns (a fan either side of away-from-the-striker, at most a right angle) and carries the
    victim clear of both, never toward the striker, within the push's speed and size limits."""
    n = 30
    # the stagger steps back into the striker at x = 0, then forward again: pushed straight, it ends in the
    # neighbour behind, clear of it at the blow (a push starts from nothing: it cannot leave a body it starts in)
    victim = _pole(np.concatenate([np.linspace(0.32, 0.10, 15), np.linspace(0.10, 0.32, 15)]))
    striker = _pole(np.zeros(n))
    neighbour = _pole(np.full(n, 0.64))
    away = np.array([1.0, 0.0])
    off = push_clear(victim, R, [(striker, R), (neighbour, R)], away)
    assert off is not None
    assert np.abs(off[:, 1]).max() > 0.0                                # turned off the straight line
    assert (off @ away >= -1e-12).all()                                 # never back toward the striker
    step = np.linalg.norm(np.diff(off, axis=0), axis=1)
    assert step.max() <= K.RESPONSE_PUSH_SPEED * DT + 1e-9
    assert np.linalg.norm(off, axis=1).max() <= K.RESPONSE_PUSH_MAX + 1e-9
    moved = victim.copy()
    moved[..., :2] += off[:, None, None, :]
    assert _depth(moved, striker, 0.15).max() <= K.SOLID_DEEP_DEPTH
    assert _depth(moved, neighbour, 0.15).max() <= K.SOLID_DEEP_DEPTH


def test_a_clear_straight_push_is_not_turned() -> None:
    """When away-from-the-striker clears, the push goes that way (the fan is only for a neighbour)."""
    n = 30
    victim = _pole(np.linspace(0.35, 0.10, n))
    striker = _pole(np.zeros(n))
    off = push_clear(victim, R, [(striker, R), (_pole(np.zeros(n), 2.0), R)], np.array([1.0, 0.0]))
    assert off is not None and np.allclose(off[:, 1], 0.0)


def test_the_push_is_measured_as_drawn() -> None:
    """Issue 10, spiral-knockdown: the response clip steps clear of the striker at once, but the drawn blend
    starts where the blow found the victim (in the striker's arm) and takes ``RESPONSE_BLEND_TICKS`` to
    reach the clip; measured on the clip alone there was nothing to push, measured as drawn the push
    clears the drawn body, and the blend's start is carried by the same push."""
    n = 30
    victim = _pole(np.full(n, 0.35))                  # the clip: clear of the striker from its first tick
    found = _pole(np.linspace(0.30, 0.0, K.RESPONSE_BLEND_TICKS))  # as the blow found it: stepping in
    striker = _pole(np.zeros(n))
    away = np.array([1.0, 0.0])
    assert push_clear(victim, R, [(striker, R)], away) is None
    off = push_clear(victim, R, [(striker, R)], away, start=found)
    assert off is not None and (off[:, 0] >= 0).all() and np.allclose(off[:, 1], 0.0)
    drawn = as_drawn(victim, found)
    w = response_blend_weights(K.RESPONSE_BLEND_TICKS)
    assert np.allclose(drawn[:K.RESPONSE_BLEND_TICKS, 0, 0, 0], found[:, 0, 0, 0] * (1 - w) + 0.35 * w)
    assert (np.diff(w) > 0).all() and w[-1] < 1.0
    drawn[..., :2] += off[:, None, None, :]
    assert _depth(drawn, striker, 0.15).max() <= K.RESPONSE_PUSH_DEPTH + 1e-9
    sim = np.zeros((K.PHYSICS_TICKS + 1, 3, 3))
    carried = carry_sim(sim, off)
    assert np.allclose(carried[..., :2], off[: K.PHYSICS_TICKS + 1, None])
    assert np.allclose(carried[..., 2], 0.0) and carry_sim(sim, None) is sim


def test_particles_struck_by_a_prop_keep_their_clearance() -> None:
    """A two-particle limb in front of a box moving into it: every tick, each particle stays its margin
    plus ``PROP_PARTICLE_CLEARANCE`` ahead of the front face (the drawn refit has that room)."""
    n = 6
    centres = np.stack([np.arange(n + 1) * 0.13 - 1.0, np.zeros(n + 1)], -1)   # 8 m/s along +x
    box = Box(centres, 1.0, 0.0, 1.0, 0.5, 1.5, 7.8)
    x = np.array([[0.05, 0.0, 1.0], [0.05, 0.0, 0.7]])                          # just ahead of its front face
    targets = np.repeat(x[None], n + 1, axis=0)
    sim = simulate(x, x, targets, (-1, 0), 0, np.zeros(3), None, n, box=box, margin=np.full(2, 0.05))
    front = centres[:, 0] + 1.0
    assert (sim[:, :, 0] >= front[:, None] + 0.05 + K.PROP_PARTICLE_CLEARANCE - 1e-9).all()
