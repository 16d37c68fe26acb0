"""The action vocabulary of the built-in motion libraries: tags, categories, role words.

Every action of a library carries a set of tags.  One tag names what it is
(``jab``, ``duck``, ``fall``), one its category (``attack``, ``defence``,
``transition``, ``reaction``), and modifiers say more (``left``/``right`` for
the limb or direction, ``high``/``low``, ``horizontal``/``vertical``/
``diagonal`` for slashes, family tags such as ``punch`` or ``step``).  A story
names an action by one or more tags, all of which must be present
(``right jab`` = {right, jab}).

Footwork of the fighting libraries: ``step_forward`` ... ``step_right`` is
one step (family tag ``step``, and its direction); ``walk`` is several steps
in guard, tagged with the way it goes (``forward``, ``back``, ``left``,
``right``, or two of them for a diagonal: ``walk back left``); ``circle``
curves round the opponent; ``turn`` changes the facing.  In running, ``walk``
is a gait cycle at walking speed; ``step_forward`` ... ``step_right`` are the
same single steps as in fighting (one step and the other foot closing, from
standing to standing, to square up or back off), upright where a
``side_step`` (a defence) leans out of the way; ``catch`` grabs with both
hands, on the run, from a walk or from standing.

The generator (``runtime.motion.generate``) performs exactly these actions;
the analyzer classifies segments into them; the compiler checks a story's
action words against them.

Also here, as the lowest layer that needs them: the body parts every library
maps its skeleton onto, the target positions and directions of attacks and
defences, and the paper's rules on which actions the planner may choose
(``FORCED_ONLY``, ``ATTACK_RANGE``, ``DEFENCE_RANGE``, with our
``WEAPON_MARGIN``), which the library builder and the planner both apply.
"""

from __future__ import annotations

CATEGORIES = ("attack", "defence", "transition", "reaction")

MODIFIERS = ("left", "right", "high", "low", "horizontal", "vertical", "diagonal", "punch", "step", "forward", "back")

# base tag -> category, per library
BOXING: dict[str, str] = {
    "jab": "attack", "straight": "attack", "hook": "attack", "uppercut": "attack",
    "body_shot": "attack", "kick": "attack",
    "duck": "defence", "sway_back": "defence", "slip": "defence", "block": "defence",
    "parry": "defence", "jump_back": "defence",
    "step_forward": "transition", "step_back": "transition", "step_left": "transition",
    "step_right": "transition", "walk": "transition", "turn": "transition", "circle": "transition",
    "guard": "transition",
    "hit_head": "reaction", "hit_body": "reaction", "stagger": "reaction",
    "lose_balance": "reaction", "fall": "reaction", "get_up": "reaction",
}

SWORD: dict[str, str] = {
    "slash": "attack", "thrust": "attack", "lunge": "attack",
    "block": "defence", "parry": "defence", "dodge": "defence",
    "step_forward": "transition", "step_back": "transition", "step_left": "transition",
    "step_right": "transition", "walk": "transition", "turn": "transition", "guard": "transition",
    "hit_head": "reaction", "hit_body": "reaction", "stagger": "reaction",
    "lose_balance": "reaction", "fall": "reaction", "get_up": "reaction",
}

RUNNING: dict[str, str] = {
    "catch": "attack",
    "dodge": "defence", "side_step": "defence",
    "walk": "transition", "run": "transition", "sprint": "transition", "turn": "transition",
    "stop": "transition", "stand": "transition",
    "step_forward": "transition", "step_back": "transition", "step_left": "transition",
    "step_right": "transition",
    "stumble": "reaction", "fall": "reaction", "get_up": "reaction",
}

BUILTIN: dict[str, dict[str, str]] = {"boxing": BOXING, "sword": SWORD, "running": RUNNING}

ROLE_WORDS: dict[str, str] = {"boxer": "boxing", "swordsman": "sword", "runner": "running"}
"""A CAST line may name a library by the role word of its performer."""

SHORT_RANGE_ATTACKS = frozenset({"hook", "uppercut", "body_shot"})
"""Attacks scored with w_b_short; every other attack uses w_b_long."""


def library_tags(base: dict[str, str]) -> frozenset[str]:
    """Every tag an action of such a library may carry."""
    return frozenset(base) | frozenset(CATEGORIES) | frozenset(MODIFIERS)


# --------------------------------------------------------------------------- bodies: parts, targets, directions

PART_NAMES: tuple[str, ...] = (
    "head", "upper_torso", "lower_torso",
    "left_upper_arm", "left_lower_arm", "left_hand",
    "right_upper_arm", "right_lower_arm", "right_hand",
    "left_thigh", "left_shin", "left_foot",
    "right_thigh", "right_shin", "right_foot",
)
"""The body parts every library maps its skeleton onto; a sword library adds ``"sword"``."""

TARGET_OF_PART: dict[str, str] = {
    "head": "head", "upper_torso": "upper_torso", "lower_torso": "lower_torso",
    "left_thigh": "legs", "left_shin": "legs", "left_foot": "legs",
    "right_thigh": "legs", "right_shin": "legs", "right_foot": "legs",
}
"""Which annotated target position (head, upper_torso, lower_torso, legs) a part belongs to;
arms, hands and the sword are the guard and are not targets."""

POSITIONS = ("head", "upper_torso", "lower_torso", "legs")
"""The target positions an attack aims at and a defence covers."""
DIRECTIONS = ("front", "horizontal", "upwards", "downwards")
"""The directions an attack comes from and a defence defends from."""


# --------------------------------------------------------------------------- the paper's rules on choosing actions

FORCED_ONLY = frozenset({"hit_head", "hit_body", "stagger", "lose_balance", "fall", "stumble"})
"""Reactions the planner never chooses: they only follow a hit or a collision (``get_up`` is chosen).
The motion graph keeps a choosable way out of every node for them (``runtime.motion.graph``)."""

ATTACK_RANGE = 1.2
"""Pruning rule 3 ("Out of range"): no attack when the opponent is farther than this, metres (paper:
"farther away than 1 or 3 meters"; NOTES.md).  A library may widen it by its measured reach (a
sword: ``WEAPON_MARGIN``).  1.2 m, not the paper's 1 m (ours, issue 11): the rule reads the distance
when the attack is chosen, root to root, and our boxers' fists reach 0.7-0.9 m with a step in; at
1.0-1.3 m every punch was pruned and nothing pulled two boxers of one style closer (the zero-sum
distance term cancels), so a pair 1.1 m apart never fought (docs/notes/issue11-diagnosis.md, M1).
The paper's "1 m" is a reconstruction in its own units."""
WEAPON_MARGIN = 0.3
"""With a weapon the attack range is the 90th percentile of the attacks' reach plus this, and at least
``ATTACK_RANGE``, metres (ours: a blade reaches farther than fists; ``runtime.motion.build``).  The
planner lets an attack start from as far as the library's longest reach plus the same margin
(``runtime.planner.libview``): the attacker closes in while it strikes, and the blade's tip meets the
victim's capsule, not its root."""
DEFENCE_RANGE = 3.0
"""Pruning rule 3: no defence when the opponent is farther than this, metres (paper: 3 m)."""
