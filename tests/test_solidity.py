"""runtime.planner.solidity: the honest numbers, on hand-made tracks with known overlaps, and against the
independent measurement (tests/independent, which shares no geometry with the planner).

The planned test plans a short scene whose bodies are known to overlap and to enter a wall
(stories/wall-duel.story, its first seconds, shallow) and recomputes the numbers from the
files ``plan`` writes with ``tests.independent``: frame counts equal, the deepest within 1 mm.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from runtime.commands.common import solidity_lines, summary
from runtime.planner import constants as K
from runtime.planner.game import Game
from runtime.planner.actors import clear_clip
from runtime.planner.pruning import Obstacle, SolidGame, begun_depth
from runtime.planner.scene import Simulation, components, linked_groups
from runtime.planner.search import SearchLimits, search
from runtime.planner.solidity import segment_box_depth, solidity
from runtime.render.report import ReportFiles, render_report
from runtime.render.sample import sample_timeline
from runtime.timeline import Metrics, PropTrack, Timeline
from tests.independent.bodies import interpenetration, props_inside
from tests.independent.load import load_scene
from tests.planner_scenes import action, chase, duel, view
from tests.reference_planner import reference_search
from tests.test_planner_scene import crowd

FPS = 10.0


def _world(x: float, y: float, h: float) -> list[float]:
    return [x, h, -y]  # floor (x, y), height h -> world (x, h, -y)


def hand_made(n_frames: int = 8) -> Timeline:
    """Three bodies of two parts each: a torso (r 0.15, a vertical segment 1.0-1.4 m high) and a hand
    (r 0.05, a point).  HERO stands at x=0; BRUTE's torso comes closer frame by frame; PASSERBY (nobody's
    opponent) stands away and then puts his hand in HERO's torso; a wall stands at x=5."""
    tl = sample_timeline(n_frames / FPS, FPS)
    tl.characters = tl.characters[:2] + [dataclasses.replace(tl.characters[0], name="PASSERBY")]
    gaps = [1.0, 0.31, 0.29, 0.27, 0.24, 0.20, 0.10, 0.05][:n_frames]  # axis distance HERO-BRUTE torsos
    for i, c in enumerate(tl.characters):
        caps = np.zeros((n_frames, 2, 2, 3), np.float32)
        for f in range(n_frames):
            x = [0.0, gaps[f], 3.0][i]
            caps[f, 0] = [_world(x, 0, 1.0), _world(x, 0, 1.4)]
            caps[f, 1] = [_world(x + 0.5, 2.0, 1.2)] * 2
        c.part_names = ("upper_torso", "right_hand")
        c.part_radii = (0.15, 0.05)
        c.capsules = caps
        c.joints = np.zeros((n_frames, 1, 3), np.float32)
        c.visible = np.ones(n_frames, bool)
        c.rotations = np.tile(np.array([1, 0, 0, 0], np.float32), (n_frames, 1, 1))
        c.root_positions = np.zeros((n_frames, 3), np.float32)
    # PASSERBY's hand into HERO's torso (axis at x=0, 1.0-1.4 m): 0.12 m from the axis -> 0.08 deep, frame 1
    tl.characters[2].capsules[1, 1] = [_world(0.12, 0.0, 1.2)] * 2
    # HERO invisible at frame 7: BRUTE's deepest (0.25 deep) is not drawn, so not counted
    tl.characters[0].visible[7] = False
    # a wall at x=5 (length 2 along x, width 1, height 2); BRUTE's hand walks into it at frame 3 and 4
    tl.props = [PropTrack("WALL", (2.0, 1.0, 2.0), (0.5, 0.5, 0.5), np.tile(np.float32([5.0, 0.0]), (n_frames, 1)),
                          np.zeros(n_frames, np.float32))]
    tl.characters[1].capsules[3, 1] = [_world(4.03, 0.0, 1.0)] * 2   # 0.03 past the face x=4: 0.08 deep
    tl.characters[1].capsules[4, 1] = [_world(3.97, 0.0, 1.0)] * 2   # 0.02 deep
    tl.frame_count = n_frames
    tl.length = n_frames / FPS
    tl.events = []
    return tl


def test_every_pair_and_every_part_counts() -> None:
    tl = hand_made()
    s, per = solidity(tl.characters, tl.props, FPS, tl.frame_count)
    # torso-torso depths 0.3 - gap: -0.01, 0.01, 0.03, 0.06, 0.10, 0.20 (frame 7 invisible); PASSERBY 0.08 at 1
    assert s.frames_over_2cm == 5          # frames 1 (hand, 0.08), 3, 4, 5, 6
    assert s.frames_over_5cm == 4          # frames 1, 4, 5, 6
    assert s.deepest is not None
    assert s.deepest.depth_m == pytest.approx(0.20, abs=1e-5) and s.deepest.frame == 6
    assert s.deepest.time == pytest.approx(0.6)
    assert {(s.deepest.a, s.deepest.part_a), (s.deepest.b, s.deepest.part_b)} == {("HERO", "upper_torso"),
                                                                               ("BRUTE", "upper_torso")}
    assert per == {"HERO": 4, "BRUTE": 3, "PASSERBY": 1}


def test_a_body_inside_a_prop() -> None:
    tl = hand_made()
    s, _ = solidity(tl.characters, tl.props, FPS, tl.frame_count)
    assert s.prop_frames == 2 and s.prop_frames_over_5cm == 1
    p = s.deepest_in_prop
    assert p is not None and (p.who, p.part, p.prop, p.frame) == ("BRUTE", "right_hand", "WALL", 3)
    assert p.depth_m == pytest.approx(0.08, abs=1e-5)


def test_a_turned_and_moving_prop() -> None:
    tl = hand_made()
    n = tl.frame_count
    # the wall turned 90 degrees: now 1 m along x (4.5..5.5), so the hand at x=4.03 is 0.47 m outside
    tl.props[0].headings = np.full(n, 90.0, np.float32)
    s, _ = solidity(tl.characters, tl.props, FPS, tl.frame_count)
    assert s.prop_frames == 0 and s.deepest_in_prop is None
    # a car (length 4 along x) driving onto HERO's torso: its front face at x = -1.0 + 0.2 f
    tl.props = [PropTrack("CAR", (4.0, 1.8, 1.5), (0.3, 0.3, 0.3),
                          np.array([[-3.0 + 0.2 * f, 0.0] for f in range(n)], np.float32), np.zeros(n, np.float32))]
    tl.characters[1].visible[7] = False  # BRUTE too (it would be deepest in the car at frame 7)
    s, _ = solidity(tl.characters, tl.props, FPS, tl.frame_count)
    # HERO's torso axis at x=0, r 0.15, from 1.0 m up (the car is 1.5 m high): inside once the face passes -0.15
    front = np.array([-1.0 + 0.2 * f for f in range(n)])
    expect = np.where(np.arange(n) == 7, -1.0, 0.15 + front)  # HERO invisible at frame 7
    assert s.prop_frames == int((expect > 1e-9).sum())
    assert s.deepest_in_prop is not None and s.deepest_in_prop.who == "HERO"
    assert s.deepest_in_prop.depth_m == pytest.approx(float(expect.max()), abs=1e-4)


def test_segment_box_depth_matches_closed_forms() -> None:
    half = np.array([1.0, 0.5, 1.0])
    # a segment through the box along its length, centred: the deepest point is 0.5 from the side faces
    assert segment_box_depth(np.array([-3.0, 0, 0]), np.array([3.0, 0, 0]), 0.1, half) == pytest.approx(0.6)
    # a point outside a corner: the distance to the corner
    corner = segment_box_depth(np.array([1.3, 0.9, 1.0]), np.array([1.3, 0.9, 1.0]), 0.1, half)
    assert corner == pytest.approx(0.1 - 0.5, abs=1e-9)
    # a segment passing a face at 0.2: depth r - 0.2
    d = segment_box_depth(np.array([-2.0, 0.7, 0.0]), np.array([2.0, 0.7, 0.3]), 0.25, half)
    assert d == pytest.approx(0.05, abs=1e-9)


def test_summary_and_report_say_it() -> None:
    tl = hand_made()
    s, per = solidity(tl.characters, tl.props, FPS, tl.frame_count)
    tl.metrics = dataclasses.replace(tl.metrics, solidity=s)
    text = summary(tl, 1.0)
    assert "warning: bodies overlap deeper than 5 cm in 4 of 8 frames" in text
    assert "deepest 20.0 cm" in text and "upper torso" in text and "at 0.6 s" in text
    assert "warning: a body is inside a prop in 2 of 8 frames, deeper than 5 cm in 1" in text
    assert "BRUTE's right hand in WALL" in text
    html = render_report(tl, ReportFiles())
    assert 'id="solidity-section" class="level-bad"' in html
    assert "deeper than 5 cm in 4 of 8 frames" in html and "20.0 cm" in html and "BRUTE&#39;s right hand in WALL" in html
    # a thinner part reads as in the thicker one
    tl.characters[1].capsules[:] = tl.characters[1].capsules[0]  # BRUTE stays away
    s, _ = solidity(tl.characters, [], FPS, tl.frame_count)
    tl.metrics = dataclasses.replace(tl.metrics, solidity=s)
    assert "PASSERBY's right hand in HERO's upper torso at 0.1 s" in summary(tl, 1.0)


def test_clean_and_unmeasured_scenes() -> None:
    tl = sample_timeline(1.0, 10.0)
    s, _ = solidity(tl.characters, tl.props, tl.fps, tl.frame_count)
    assert s.frames_over_2cm == 0 and s.prop_frames == 0 and s.clean
    lines = solidity_lines(s)
    assert len(lines) == 1 and "warning" not in lines[0]
    tl.metrics = dataclasses.replace(tl.metrics, solidity=s)
    assert 'class="level-ok"' in render_report(tl, ReportFiles())
    assert solidity_lines(None) == ["  solidity: not measured"]
    tl.metrics = Metrics()
    assert "Not measured" in render_report(tl, ReportFiles())


def test_round_trip(tmp_path: Path) -> None:
    tl = hand_made()
    s, _ = solidity(tl.characters, tl.props, FPS, tl.frame_count)
    tl.metrics = dataclasses.replace(tl.metrics, solidity=s)
    back = Timeline.load(tl.save(tmp_path)[0])
    assert back.metrics.solidity == s


def _agree(directory: Path, s) -> None:  # type: ignore[no-untyped-def]
    scene = load_scene(directory)
    pen = interpenetration(scene)
    pr = props_inside(scene)
    assert (s.frames_over_2cm, s.frames_over_5cm) == (pen["frames_over_2cm"], pen["frames_over_5cm"])
    if pen["deepest"] is None:
        assert s.deepest is None
    else:
        assert s.deepest is not None
        assert s.deepest.depth_m == pytest.approx(pen["deepest"]["depth_m"], abs=1e-3)
        assert s.deepest.frame == pen["deepest"]["frame"]
    assert (s.prop_frames, s.prop_frames_over_5cm) == (pr["frames_inside"], pr["frames_over_5cm"])
    if pr["deepest"] is None:
        assert s.deepest_in_prop is None
    else:
        assert s.deepest_in_prop is not None
        assert s.deepest_in_prop.depth_m == pytest.approx(pr["deepest"]["depth_m"], abs=1e-3)


def test_agrees_with_the_independent_count_on_random_bodies(tmp_path: Path) -> None:
    """Random capsules jittered round the hand-made scene: many overlaps of every depth."""
    tl = hand_made()
    rng = np.random.default_rng(5)
    for c in tl.characters:
        c.capsules = (c.capsules + rng.normal(0.0, 0.12, c.capsules.shape)).astype(np.float32)
    s, _ = solidity(tl.characters, tl.props, FPS, tl.frame_count)
    tl.metrics = dataclasses.replace(tl.metrics, solidity=s)
    tl.save(tmp_path)
    _agree(tmp_path, s)


def test_a_planned_scene_agrees_with_the_independent_count(tmp_path: Path) -> None:
    """Plan the first seconds of wall-duel shallowly (its fighters overlap and touch the wall) and count again
    from the files with tests/independent."""
    from compiler.driver import compile_file
    from runtime.commands.common import write_plan
    from runtime.motion.libraries import load_library
    from runtime.planner import SearchLimits, plan_story
    from tests.catalogs import builtin_catalog

    story = Path(__file__).parent.parent / "stories" / "wall-duel.story"
    compiled = compile_file(story, catalog=builtin_catalog()).story
    short = dataclasses.replace(compiled, length=min(compiled.length, PLANNED_SECONDS))
    libs = {name: load_library(name) for name in sorted({c.library for c in short.characters})}
    tl = plan_story(short, libs, limits=SearchLimits(depth=2), jobs=1)
    write_plan(tl, short, tmp_path)
    s = tl.metrics.solidity
    assert s is not None and s.frames == tl.frame_count
    assert s.frames_over_2cm > 0 or s.prop_frames > 0, "the scene was chosen for its overlaps: pick another"
    _agree(tmp_path, s)
    assert sum(m.penetration_frames for m in tl.metrics.characters.values()) >= s.frames_over_5cm


PLANNED_SECONDS = 4.0
"""Seconds of wall-duel planned (depth 2) for the agreement test."""

assert K.SOLID_TOUCH_DEPTH == 0.02 and K.SOLID_DEEP_DEPTH == 0.05  # the record's field names say so


def test_per_character_counts_agree(tmp_path: Path) -> None:
    tl = hand_made()
    s, per = solidity(tl.characters, tl.props, FPS, tl.frame_count)
    tl.save(tmp_path)
    assert interpenetration(load_scene(tmp_path))["character_frames_over_5cm"] == per


# ---- the solid rule (issue 10 item 1): what the planner prunes ------------------------------------------


def _names(result) -> list[str]:  # type: ignore[no-untyped-def]
    return [view().lib.actions[a].name for a, _, _ in result.root_children]


def _with_bystander(game: Game, x: float, y: float) -> SolidGame:
    """The game with a character of the scene who is in nobody's game standing on guard at (x, y)."""
    v = view()
    guard = action("guard_0")
    by = Obstacle(v, guard, 0, int(v.dur[guard]), x, y, 0.0)
    return SolidGame(game.players, game.root, game.time, game.mover, game.standing_props, game.enemies, obstacles=(by,))


def test_a_bystander_is_solid() -> None:
    """A bystander 0.7 m to A's left: A may not step left into him, everything else stays open."""
    free = _names(search(duel(0.9), SearchLimits(1)))
    hemmed = _names(search(_with_bystander(duel(0.9), 0.0, 0.7), SearchLimits(1)))
    assert "step_left_0" in free and "step_left_0" not in hemmed
    assert set(free) - set(hemmed) == {"step_left_0"}


@pytest.mark.parametrize("depth", [1, 2])
def test_obstacles_match_the_reference(depth: int) -> None:
    """The reference planner implements the rule with obstacles on its own and chooses the same."""
    game = _with_bystander(duel(0.9), 0.0, 0.7)
    fast = search(game, SearchLimits(depth, exact=True))
    a, sc, so, scored, _ = reference_search(game, depth, exact=True)
    assert fast.action == a and fast.s_comp == pytest.approx(sc) and fast.s_coop == pytest.approx(so)
    assert [x for x, _, _ in fast.root_children] == [x for x, _, _ in scored]


def test_allies_are_solid_to_each_other() -> None:
    """Two chasers of one runaway side by side: with B 0.7 m to A's left, A may not step into B (the
    old rule tested opponents only); 3 m away, it may."""
    game = chase()

    def kept(y: float) -> list[str]:
        beside = dataclasses.replace(game.root[1], x=0.0, y=y, heading=0.0)
        return _names(search(Game(game.players, [game.root[0], beside, game.root[2]], 0), SearchLimits(1)))

    assert "step_left_0" in kept(3.0) and "step_left_0" not in kept(0.7)


def test_groups_that_can_meet_are_simulated_together() -> None:
    """Three boxing pairs 3 m apart can drift into each other: one component.  Spread 20 m apart
    they never meet and stay apart (each its own component, simulated in parallel)."""
    story = crowd(3)
    assert linked_groups(story) == [["P0R", "P0B"], ["P1R", "P1B"], ["P2R", "P2B"]]
    assert components(story) == [["P0R", "P0B", "P1R", "P1B", "P2R", "P2B"]]
    far = []
    for c in story.characters:
        k = int(c.name[1])
        shift = (0.0, 20.0 * k - 3.0 * k)
        far.append(dataclasses.replace(
            c, start=(c.start[0] + shift[0], c.start[1] + shift[1]),
            path=tuple(dataclasses.replace(cp, position=(cp.position[0], cp.position[1] + shift[1])) for cp in c.path)))
    assert components(dataclasses.replace(story, characters=tuple(far))) == linked_groups(story)


def _side_by_side():  # type: ignore[no-untyped-def]
    """Two boxers of neighbouring pairs of a crowd of two, side by side 0.6 m apart, entered at tick 0."""
    story = crowd(2)
    sim = Simulation(story, [c.name for c in story.characters], {"toy": view()})
    a, b = sim.actors["P0R"], sim.actors["P1R"]
    a.x, a.y, a.heading = 0.0, 0.0, 0.0
    b.x, b.y, b.heading = 0.0, 0.6, 0.0
    for actor in sim.order:
        sim.enter(actor, 0)
    return sim, a, b


def test_non_opponents_who_choose_together_settle() -> None:
    """Two boxers of neighbouring pairs side by side, 0.6 m apart: stepping toward each other at the same
    tick collides (``collide``), and the later of the cast chooses again seeing the other's choice as
    begun; opponents too (only when their moves would run into each other)."""
    sim, a, b = _side_by_side()
    left, right = action("step_left_0"), action("step_right_0")
    assert sim.collide(a, left, b, right, 0) and not sim.collide(a, right, b, left, 0)
    settled = sim.settle_together([(a, left), (b, right)], 0)
    assert settled[0] == (a, left) and settled[1][1] != right
    assert sim.actors["P0R"] is a  # the copy seen while choosing is gone
    foe = sim.actors["P0B"]
    foe.x, foe.y, foe.heading = 0.0, 0.6, 0.0
    assert sim.collide(a, left, foe, right, 0)
    settled = sim.settle_together([(a, left), (foe, right)], 0)
    assert settled[0] == (a, left) and settled[1][1] != right


def test_the_clip_performed_is_tested_itself() -> None:
    """``actors.clear_clip``: of the clips offered (a variant group, least recently used first), the
    first that passes into no body around is performed, else the least deep; a foe's striking limb is
    exempt as in the search, an ally's or a bystander's is not."""
    sim, a, b = _side_by_side()
    left, right = action("step_left_0"), action("step_right_0")
    assert clear_clip(a, [left, right], 0, sim.actors) == right  # the step toward b sinks into it
    assert clear_clip(a, [right, left], 0, sim.actors) == right
    assert clear_clip(a, [left], 0, sim.actors) == left  # nothing clear: the least deep


def test_opponents_exempt_the_blow_in_the_same_tick_check() -> None:
    """``pruning.begun_depth``: a jab begun 0.8 m from a guard goes into it with the striking limb (the
    blow, which contact resolves); between opponents that is no overlap, between others it is."""
    v = view()
    jab = Obstacle(v, action("jab_0"), 0, int(v.dur[action("jab_0")]), 0.0, 0.0, 0.0)
    guard = Obstacle(v, action("guard_0"), 0, int(v.dur[action("guard_0")]), 0.8, 0.0, np.pi)
    tk = np.arange(1, int(v.dur[action("jab_0")]) + 1)
    assert (begun_depth(jab, guard, tk, False) > 0).any()
    assert not (begun_depth(jab, guard, tk, True) > 0).any()


def test_a_blocked_blow_drives_the_guard_back() -> None:
    """``Simulation.drive_back`` (issue 10 item 2, wall-duel: a blocked jab's forearm 19 cm in the guard's
    torso): the striker's jab plays on, its arm exempt in the search; the guard it met is carried away
    from the striker, from the block's tick on, until the jab no longer passes into it."""
    sim, a, _ = _side_by_side()
    foe = sim.actors["P0B"]
    jab, guard = action("jab_0"), action("guard_0")
    sim.begin(a, jab, 0, at=(0.0, 0.0, 0.0))
    sim.begin(foe, guard, 0, at=(0.55, 0.0, np.pi))
    tk = np.arange(0, int(a.view.dur[jab]) + 1)

    def depth() -> np.ndarray:
        mine, theirs = sim.caps_at(a, tk), sim.caps_at(foe, tk)
        dist = np.stack([np.linalg.norm(mine[:, :, None, e] - theirs[:, None, :, f], axis=-1)
                         for e in (0, 1) for f in (0, 1)]).min(axis=0)  # end-point distance: enough to see it move
        return (a.view.radii[None, :, None] + foe.view.radii[None, None, :] - dist).max(axis=(1, 2))

    before = depth()
    t = int(np.argmax(before > K.RESPONSE_PUSH_DEPTH))
    assert t > 0 and before.max() > K.SOLID_DEEP_DEPTH
    sim.drive_back(foe, t, a)
    assert foe.offset is not None and foe.records[-1].offset is foe.offset
    assert np.allclose(foe.offset[:t], 0.0) and (foe.offset[t:, 0] >= -1e-12).all()
    assert foe.offset[-1, 0] > 0.0
    assert depth()[t + 1:].max() < before[t + 1:].max()
    end = foe.end  # a search after the push places the guard where it is drawn (``Actor.carried_frame``)
    assert np.allclose(foe.carried_frame(end), (foe.x + foe.offset[-1, 0], foe.y + foe.offset[-1, 1]))
    game, present = sim.exec_game(end)  # the contact pass too
    root = game.root[present.index(foe)]
    assert np.allclose((root.x, root.y), foe.carried_frame(end))
