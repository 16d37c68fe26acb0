"""The automatic action combination table: how well each defence answers each attack.

From the annotations (NOTES.md, "Action combination", Tables I and II): an
attack aims at target positions and comes from directions; a defence covers
positions and directions.  Both are sets of *elements* drawn from
``vocabulary.POSITIONS`` and ``vocabulary.DIRECTIONS``.  For a defence ``d`` and an
attack ``a``::

    S(d, a) = n_matched / n_defence

where ``n_defence`` is the number of elements the defence covers and
``n_matched`` the number of those elements the attack also has.  The paper's
worked example: Duck {head, upper torso; front, horizontal} against a Right
Jab {head; front, horizontal} shares head, front and horizontal: 3 / 4.

Only pairs with ``S > 0`` are stored; the planner reads a missing pair as 0.
The animator (a story's TABLE records) may amend or add records later.
"""

from __future__ import annotations

from collections.abc import Sequence

from .library import ActionInfo, AttackInfo, DefenceInfo


def suitability(defence: DefenceInfo, attack: AttackInfo) -> float:
    """S = n_matched / n_defence for one defence against one attack (0 when the defence covers nothing)."""
    n_defence = len(set(defence.positions)) + len(set(defence.directions))
    if n_defence == 0:
        return 0.0
    matched = len(set(defence.positions) & set(attack.targets)) + len(set(defence.directions) & set(attack.directions))
    return matched / n_defence


def combination_table(actions: Sequence[ActionInfo]) -> dict[tuple[int, int], float]:
    """{(defence action index, attack action index): S} for every pair with S > 0."""
    defences = [a for a in actions if a.defence is not None]
    attacks = [a for a in actions if a.attack is not None]
    table: dict[tuple[int, int], float] = {}
    # many actions share the same annotation: score each distinct pair of annotations once
    memo: dict[tuple[DefenceInfo, tuple[tuple[str, ...], tuple[str, ...]]], float] = {}
    for d in defences:
        assert d.defence is not None
        for a in attacks:
            assert a.attack is not None
            key = (d.defence, (a.attack.targets, a.attack.directions))
            s = memo.get(key)
            if s is None:
                s = memo[key] = suitability(d.defence, a.attack)
            if s > 0:
                table[(d.index, a.index)] = s
    return table
