"""Each rule and equation of the planner on hand-built scenes of the toy library."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from compiler.compiled import (CheckPoint, CompetitiveTerms, CompiledStory, CooperativeTerms, Character, Opponent,
                               Phase)
from runtime.planner import SearchLimits, plan_story
from runtime.planner.game import NEVER, Rule
from runtime.planner.libview import limb_of
from runtime.planner.scene import Simulation
from runtime.planner.search import search

from .planner_scenes import action, duel, view
from .toylib import build_toy_library


def names(result) -> list[str]:  # type: ignore[no-untyped-def]
    return [view().lib.actions[a].name for a, _, _ in result.root_children]


def test_attacks_pruned_out_of_range() -> None:
    assert "jab_0" in names(search(duel(0.8), SearchLimits(1)))
    far = names(search(duel(1.4), SearchLimits(1)))  # beyond ATTACK_RANGE (1.2 m since issue 11)
    assert not any(n.startswith(("jab", "straight", "hook", "body_shot")) for n in far)
    assert "step_forward_0" in far


def test_defend_only_while_the_opponent_attacks() -> None:
    calm = names(search(duel(0.8), SearchLimits(1)))
    assert not any(n.startswith(("duck", "block", "jump_back")) for n in calm)
    threatened = names(search(duel(0.8, b_action="jab_0", b_start=-2), SearchLimits(1)))
    assert {"duck_0", "block_0", "jump_back_0"} <= set(threatened)


def test_face_the_opponent_at_the_last_frame() -> None:
    # turned 0.5 rad away already, a further 45 degree turn ends 74 degrees off: pruned
    kept = names(search(duel(0.8, heading_a=0.5), SearchLimits(1)))
    assert "turn_left_0" not in kept and "turn_right_0" in kept


def test_an_attack_is_aimed_at_the_opponent() -> None:
    # turned 0.6 rad (34 degrees) away: every attack still ends within 60 degrees, but only those whose
    # blow sweeps within AIM_MARGIN_DEG (30) of the opponent are kept (the toy jab's arc is 0..2 degrees,
    # the hook's -12..-8: the opponent is 34 degrees to the right); 0.8 rad away, none
    assert {"jab_0", "hook_0"} <= set(names(search(duel(0.8, heading_a=0.4), SearchLimits(1))))
    kept = names(search(duel(0.8, heading_a=0.6), SearchLimits(1)))
    assert "hook_0" in kept and "jab_0" not in kept and "straight_0" not in kept
    assert not any(n.startswith(("jab", "straight", "hook", "body_shot")) for n in
                   names(search(duel(0.8, heading_a=0.8), SearchLimits(1))))


def test_no_stepping_into_the_opponent() -> None:
    assert "step_forward_0" in names(search(duel(0.9), SearchLimits(1)))
    # every part counts (issue 10): at 0.8 m the step would sink the guards' hands and forearms into
    # each other deeper than TOUCH_DEPTH, which the old head-and-torso rule let pass
    assert "step_forward_0" not in names(search(duel(0.8), SearchLimits(1)))
    assert "step_forward_0" not in names(search(duel(0.3), SearchLimits(1)))


def test_a_striking_limb_may_reach_the_opponent() -> None:
    """The jab's hand and forearm go into the opponent at 0.8 m: exempt while the attack strikes
    (contact resolves the blow); nothing else of the two bodies is."""
    assert "jab_0" in names(search(duel(0.8), SearchLimits(1)))
    assert limb_of("left_hand") == ("left_upper_arm", "left_lower_arm", "left_hand")
    assert limb_of("right_foot") == ("right_thigh", "right_shin", "right_foot")
    assert limb_of("sword") == ("sword",)


def test_penetration_fallback_keeps_the_least_deep() -> None:
    # 15 cm apart every action starts inside the opponent; moving away sinks least
    assert names(search(duel(0.15), SearchLimits(1))) == ["step_back_0"]


def test_counts_like_perft() -> None:
    """Exact node counts of a fixed scene: any change to expansion or pruning shows here."""
    counts = [(r.stats.nodes, r.stats.before, r.stats.after) for r in (search(duel(0.9), SearchLimits(d, exact=True)) for d in (1, 2, 3))]
    assert counts == [(12, 14, 11), (140, 168, 139), (1292, 1960, 1291)]  # the reference agrees (the solid rule; ATTACK_RANGE 1.2 m, issue 11: 1325 at 1 m; 1349 before attacks were aimed, issue 12)
    # the default narrows the plies after the first: the same nodes here (the toy has one clip per kind),
    # fewer counted (only fully expanded plies count)
    narrow = search(duel(0.9), SearchLimits(3))
    assert (narrow.stats.nodes, narrow.stats.before, narrow.stats.after) == (1292, 14, 11)


def test_a_must_not_requirement_costs_w_a() -> None:
    # B must not fall: a jab that would knock B down scores -w_a in S_coop
    v = view()
    rule = Rule(-1, v.mask(("fall",)), -NEVER, NEVER)
    with_rule = dict((a, so) for a, _, so in search(duel(0.7, rules_b=(rule,)), SearchLimits(2)).root_children)
    without = dict((a, so) for a, _, so in search(duel(0.7), SearchLimits(2)).root_children)
    jab = action("jab_0")
    assert with_rule[jab] == without[jab] - 100000
    assert all(with_rule[a] == without[a] for a in with_rule if a != jab)


def _story(folded_depth: int) -> CompiledStory:
    comp = CompetitiveTerms(10, 0, 10, 0.8, 1000, 1000, 1000, 10, 0, 0, 5)
    coop = CooperativeTerms(0, 100, 100000)  # the built-in boxing cooperative terms
    path = (CheckPoint((0.0, 2.0), None), CheckPoint((0.0, 4.0), None), CheckPoint((0.0, 6.0), None))

    def ch(name: str, x: float, opp: str) -> Character:
        return Character(name=name, library="toy", colour=(1, 1, 1), colour_name="white", team=None, start=(x, 0.0),
                         facing=None, facing_target=opp, enters=0.0,
                         phases=(Phase(0.0, "boxer", comp, coop, folded_depth),),
                         opponents=(Opponent(opp, "fights", 0.0),), path=path)

    return CompiledStory(title="t", author=None, source="t.story", seed=1, length=15.0, frame_rate=30.0,
                         default_library="toy", characters=(ch("A", -0.45, "B"), ch("B", 0.45, "A")))


@pytest.mark.slow
def test_cooperative_scheme_follows_the_path_where_folded_min_max_blocks_it() -> None:
    """Two fighters on one path, depth 3, over several seeds: the paper's separate cooperative score
    reaches more check points than the baseline that folds it into min-max (which blocks the path)."""
    import dataclasses

    lib = {"toy": build_toy_library()}
    reached = {False: 0, True: 0}
    # eight seeds: one seed's plan reaches at most one or two points either way, and with every part solid
    # (issue 10: same-tick opponents settle, the performed clip is tested) seeds 1 and 4 reach none with
    # either scheme, so four seeds tied 2 to 2 (seeds 1-8 now: 6 to 3)
    for seed in range(1, 9):
        for folded in (False, True):
            tl = plan_story(dataclasses.replace(_story(3), seed=seed), lib, limits=SearchLimits(folded=folded))
            reached[folded] += sum(cp.reached is not None for c in tl.characters for cp in c.path)
    assert reached[False] > reached[True]


def test_a_fast_blow_to_the_head_forces_a_fall() -> None:
    lib = build_toy_library()
    story = _story(1)
    sim = Simulation(story, ["A", "B"], {"toy": view()})
    a, b = sim.actors["A"], sim.actors["B"]
    a.x, a.y, a.heading = 0.0, 0.0, 0.0
    # 5 cm aside: the scene meets the jab over its whole way (``first_hits(performed=True)``), and square on
    # at 0.8 m its fist sweeps through B's guarding hands before the head (a block)
    b.x, b.y, b.heading = 0.76, 0.05, math.pi
    for actor in (a, b):
        sim.enter(actor, 0)
    sim.begin(a, action("jab_0"), 0)
    sim.begin(b, action("guard_0"), 0)
    assert sim.step_contacts(1, 24) is not None
    hit = [e for e in sim.events if e.kind == "hit"][0]
    assert hit.detail.part == "head" and hit.detail.response == "fall"  # type: ignore[union-attr]
    assert b.forced and "fall" in view().tags[b.action]
    assert b.records[-2].cut and b.records[-1].sim is not None  # the guard was cut, the fall starts from the simulation
    assert lib.actions[b.action].category == "reaction"
    assert np.all(b.records[-1].sim[..., 2] >= 0.0)


def test_nothing_strikes_into_a_downed_body() -> None:
    """No blow lands on a body that is falling or getting up (``contact.first_hits``), so there the
    jab's hand and forearm are not exempt: at 0.8 m they would sink into it, and the jab is pruned
    (bystander: a jab 19 cm into a rival getting up)."""
    v = view()
    down = dataclasses.replace(v, downed=np.ones_like(v.downed))
    assert "jab_0" in names(search(duel(0.8), SearchLimits(1)))
    assert "jab_0" not in names(search(duel(0.8, lib_view=down), SearchLimits(1)))
