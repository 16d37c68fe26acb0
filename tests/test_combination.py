"""The automatic action combination table, and the paper's worked example (Tables I and II)."""

from __future__ import annotations

import pytest

from runtime.motion.combination import combination_table, suitability
from runtime.motion.library import ActionInfo, AttackInfo, DefenceInfo

# Table I: the annotations of the worked example
RIGHT_JAB = AttackInfo("right_hand", ("head",), ("front", "horizontal"), (0, 10), 6.0, 0.7)
UPWARDS_KICK = AttackInfo("right_foot", ("upper_torso", "lower_torso"), ("upwards",), (0, 10), 9.0, 0.9)
DUCK = DefenceInfo(("head", "upper_torso"), ("front", "horizontal"))
JUMP_BACK = DefenceInfo(("upper_torso", "lower_torso"), ("horizontal", "upwards"))


def _action(index: int, base: str, attack: AttackInfo | None = None, defence: DefenceInfo | None = None) -> ActionInfo:
    category = "attack" if attack else "defence" if defence else "transition"
    return ActionInfo(index, f"{base}_{index:03d}", (base, category), category, 0, 0, 30, (0.0, 0.0), 0.0,
                      attack=attack, defence=defence)


def test_worked_example_table_ii() -> None:
    assert suitability(DUCK, RIGHT_JAB) == 0.75
    assert suitability(DUCK, UPWARDS_KICK) == 0.25
    assert suitability(JUMP_BACK, RIGHT_JAB) == 0.25
    assert suitability(JUMP_BACK, UPWARDS_KICK) == 0.75


def test_table_over_actions() -> None:
    actions = [_action(0, "jab", RIGHT_JAB), _action(1, "kick", UPWARDS_KICK), _action(2, "duck", defence=DUCK),
               _action(3, "jump_back", defence=JUMP_BACK), _action(4, "guard")]
    table = combination_table(actions)
    assert table == {(2, 0): 0.75, (2, 1): 0.25, (3, 0): 0.25, (3, 1): 0.75}


def test_only_matching_pairs_are_stored() -> None:
    low_block = DefenceInfo(("legs",), ("downwards",))
    actions = [_action(0, "jab", RIGHT_JAB), _action(1, "block", defence=low_block)]
    assert combination_table(actions) == {}
    assert suitability(DefenceInfo((), ()), RIGHT_JAB) == 0.0


@pytest.mark.parametrize("defence", [DUCK, JUMP_BACK])
def test_a_defence_fully_matched_scores_one(defence: DefenceInfo) -> None:
    attack = AttackInfo("sword", defence.positions, defence.directions, (0, 1), 1.0, 1.0)
    assert suitability(defence, attack) == 1.0
