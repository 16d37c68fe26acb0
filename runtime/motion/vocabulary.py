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
