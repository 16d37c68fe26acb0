"""Props are solid: the standing-prop pruning rule (equal to the reference), a moving prop's throw,
the particles' box constraint, and the scene's safety net."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from runtime.planner import constants as K
from runtime.planner.physics import box_constraint
from runtime.planner.props import Box, capsule_points, slide, throw
from runtime.planner.search import SearchLimits, search

from .planner_scenes import duel
from .reference_planner import reference_search
from .test_planner_reference import _same


def walled(y: float, height: float = 2.5, heading: float = 0.0, **kw):  # type: ignore[no-untyped-def]
    """A duel along +x with a 3 m by 0.3 m wall centred at (0.5, y)."""
    g = duel(0.9, **kw)
    return dataclasses.replace(g, standing_props=((0.5, y, 1.5, 0.15, heading),), prop_heights=(height,))


@pytest.mark.parametrize("depth", [1, 2])
@pytest.mark.parametrize("y", [0.35, 0.5, -0.45])
def test_walled_duels_match_reference(depth: int, y: float) -> None:
    g = walled(y)
    _same(search(g, SearchLimits(depth)), reference_search(g, depth))


def kept(g) -> int:  # type: ignore[no-untyped-def]
    """Actions kept by pruning at the root of a one-ply search."""
    return search(g, SearchLimits(1)).stats.after


def test_the_rule_prunes_arms_not_only_roots() -> None:
    """A wall 0.35 m beside the fighter: its root is 0.2 m from the wall's face, within the old root
    rule's 0.25 m margin only with a wall nearer still; its arms and torso reach in, and are pruned."""
    assert kept(walled(0.35)) < kept(duel(0.9))
    assert kept(walled(3.0)) == kept(duel(0.9))  # a wall out of reach changes nothing


def test_a_low_prop_is_measured_by_its_height() -> None:
    """Without a height the box is as tall as a body reaches; a 0.2 m kerb blocks less than a wall."""
    tall = search(walled(0.6), SearchLimits(2)).stats
    kerb = search(walled(0.6, height=0.05), SearchLimits(2)).stats
    assert kerb.after >= tall.after


def test_throw_carries_a_body_clear_of_a_moving_box() -> None:
    n = 40
    tt = np.arange(n)
    speed = 8.0
    centres = np.stack([-2.0 + speed * tt / K.TICKS_PER_SECOND, np.zeros(n)], axis=1)
    box = Box(centres, 1.0, 0.0, 2.25, 0.9, 1.5, speed)
    # a standing body at the origin: a vertical capsule of radius 0.15 m, already 0.1 m inside the front face
    caps = np.zeros((n, 1, 2, 3))
    caps[:, 0, 0, :] = (0.25 - 0.1 + 0.0, 0.1, 0.2)
    caps[:, 0, 1, :] = (0.25 - 0.1 + 0.0, 0.1, 1.5)
    pts, r = capsule_points(caps, np.array([0.15]))
    off = throw(pts, r, box, side=1.0)
    moved = pts.copy()
    moved[..., :2] += off[:, None]
    assert (box.depth(moved, r) <= 0.0).all()
    assert off[-1, 1] > 0.9  # thrown aside, to the side it stood on (left of the motion)
    assert off[-1, 0] > 1.0  # and along the car's motion


def test_box_constraint_holds_particles_outside() -> None:
    box = Box(np.array([[0.0, 0.0]]), 1.0, 0.0, 1.0, 0.5, 1.0, 0.0)
    x = np.array([[0.9, 0.0, 0.5], [0.0, 0.45, 0.5], [0.0, 0.0, 0.95], [3.0, 3.0, 0.1]])
    y = box_constraint(x, box, 0, np.full(4, 0.05))
    assert y[0, 0] == pytest.approx(1.05)
    assert y[1, 1] == pytest.approx(0.55)
    assert y[2, 2] == pytest.approx(1.05)
    assert (y[3] == x[3]).all()
    assert (box.depth(y[None], np.full(4, 0.05)) <= 1e-9).all()


def _deepest_in_props(tl) -> float:  # type: ignore[no-untyped-def]
    """The deepest any capsule point (ends, middle; grown by the radius) is inside any prop, over every frame."""
    worst = 0.0
    for pt in tl.props:
        for ch in tl.characters:
            caps = np.asarray(ch.capsules, np.float64)  # world (x, h, -y)
            floor = np.stack([caps[..., 0], -caps[..., 2], caps[..., 1]], axis=-1)
            r = np.array(ch.part_radii)
            for f in range(caps.shape[0]):
                if not ch.visible[f]:
                    continue
                box = Box(np.asarray(pt.centres[f:f + 1], np.float64), float(np.cos(np.radians(pt.headings[f]))),
                          float(np.sin(np.radians(pt.headings[f]))), pt.size[0] / 2, pt.size[1] / 2, pt.size[2], 0.0)
                pts, rr = capsule_points(floor[f:f + 1], r)
                worst = max(worst, float(box.depth(pts, rr).max()))
    return worst


def test_a_car_knocks_down_and_throws_clear_whoever_it_meets() -> None:
    """The scene test's crowd: a car at 8 m/s drives through the pair at 1 s.  Each struck body falls
    within a second of its collision, and no frame has a body more than 5 cm inside the car."""
    from runtime.planner import plan_story

    from .test_planner_scene import crowd
    from .toylib import build_toy_library

    tl = plan_story(crowd(1), {"toy": build_toy_library()})
    hits = [e for e in tl.events if e.kind == "prop_collision"]
    assert hits
    for e in hits:
        ch = next(c for c in tl.characters if c.name == e.who)
        assert any(a.forced and e.time - 1e-6 <= a.start <= e.time + 1.0 for a in ch.actions)
    assert _deepest_in_props(tl) <= 0.05


def test_slide_stops_a_body_at_the_wall_and_keeps_it_there() -> None:
    """A body walking 1 m north into a wall whose face is 0.5 m away stops at the face (within 1 cm)."""
    wall = Box(np.array([[0.0, 0.75]]), 1.0, 0.0, 3.0, 0.15, 2.5, 0.0)
    n = 30
    caps = np.zeros((n, 1, 2, 3))
    y = np.linspace(0.0, 1.0, n)
    caps[:, 0, 0] = np.stack([np.zeros(n), y, np.full(n, 0.2)], axis=1)
    caps[:, 0, 1] = np.stack([np.zeros(n), y, np.full(n, 1.5)], axis=1)
    pts, r = capsule_points(caps, np.array([0.15]))
    off = slide(pts, r, [wall])
    assert off is not None
    moved = pts.copy()
    moved[..., :2] += off[:, None]
    assert wall.depth(moved, r).max() <= K.PROP_CONTACT_DEPTH + 1e-9
    assert (off[:, 0] == 0).all() and off[-1, 1] < -0.5  # pushed back south, never sideways
    far = pts.copy()
    far[..., 1] -= 3.0
    assert slide(far, r, [wall]) is None


def test_a_check_point_behind_a_wall_is_approached_round_it() -> None:
    from runtime.planner.props import detour

    wall = ((0.0, 0.9, 3.0, 0.15, 0.0),)
    m = K.PROP_DETOUR_MARGIN
    assert detour((0.0, 0.0), (0.0, 2.0), wall) == pytest.approx((3.0 + m, 0.75 - m))  # a near corner first
    assert detour((3.0 + m, 0.75 - m), (0.0, 2.0), wall) == pytest.approx((3.0 + m, 1.05 + m))  # then round
    assert detour((3.0 + m, 1.05 + m), (0.0, 2.0), wall) == (0.0, 2.0)  # then straight at it
    assert detour((0.0, -1.0), (0.0, -2.0), wall) == (0.0, -2.0)  # a clear way is left alone


def test_a_drawn_body_inside_a_moving_prop_is_carried_out_of_it() -> None:
    """``tracks.clear_of_moving_props``: a standing body whose drawn pose the car overlaps (its root 0.3 m
    inside the car's front half as the car passes) is carried out of the box at every tick, by the 5
    samples along each capsule, and a body the car never reaches is left exactly as it was."""
    from types import SimpleNamespace

    from compiler.compiled import Prop
    from runtime.planner.reach import world_points
    from runtime.planner.tracks import clear_of_moving_props

    from .toylib import build_toy_library

    lib = build_toy_library()
    n = 90
    car = Prop("CAR", (4.0, 2.0, 1.4), (-6.0, 0.0), (6.0, 0.0), 8.0, 0.5, 0.0)
    J = lib.skeleton.joint_count

    def pose(y: float) -> dict[str, np.ndarray]:
        rots = np.zeros((n, J, 4))
        rots[..., 0] = 1.0
        root = np.tile([0.0, float(lib.root_height[0]), -y], (n, 1))
        return dict(rots=rots, root=root, visible=np.ones(n, bool))

    who = SimpleNamespace(view=SimpleNamespace(lib=lib))
    hit, far = pose(0.7), pose(3.0)
    before = far["root"].copy()
    clear_of_moving_props(who, hit, [car])  # type: ignore[arg-type]
    clear_of_moving_props(who, far, [car])  # type: ignore[arg-type]
    assert np.array_equal(far["root"], before)
    box = Box.of(car, np.arange(n))
    caps = world_points(lib, hit["root"], hit["rots"])[2]
    floor = np.stack([caps[..., 0], -caps[..., 2], caps[..., 1]], axis=-1)
    k = np.linspace(0.0, 1.0, 9)
    pts = (floor[:, :, None, 0] * (1 - k)[None, None, :, None] + floor[:, :, None, 1] * k[None, None, :, None]).reshape(n, -1, 3)
    r = np.repeat([p.radius for p in lib.parts], k.size)
    assert not np.array_equal(hit["root"], pose(0.7)["root"]), "the car reaches the body: it was moved"
    assert float(box.depth(pts, r).max()) <= K.PROP_DRAWN_DEPTH + 0.01
