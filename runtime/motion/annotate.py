"""Attack and defence annotations of an action: from its annotation line, its motion, and per-tag defaults.

An attack (``library.AttackInfo``) is measured on its striking part's tip
(the capsule's far end: the fist, the toes, the blade's point), in the action
frame:

* striking part: the annotation's ``part=``; else by tag: punches the fist of
  their ``left``/``right`` modifier (else the faster fist), kicks the faster
  foot, every attack of a library with a sword the ``sword``, a ``catch`` the
  hand that reaches farther forward;
* active frames: the annotation's ``active=`` (session frames, made relative
  to the action); else from the motion: the blow is the tip's fastest frame
  while it moves away from its anchor (shoulder, hip; the sword arm's
  shoulder for the blade); the active frames run from where the tip, coming
  in, first reaches ``ACTIVE_SPEED`` of that speed, through full extension
  (the farthest from the anchor within 0.25 s after the blow) and
  ``ACTIVE_AFTER`` seconds past it;
* impact speed: the annotation's ``impact=``; else the tip's peak speed
  within the active frames (m/s);
* reach: the farthest forward (u) the tip gets within the active frames;
* targets: the annotation's ``targets=``; else the zones of the performer's
  own body (head above the neck, upper torso above mid-chest, lower torso
  above the hips, legs below) the tip passes through in the second half of
  the active frames;
* directions: the annotation's ``directions=``; else from the tip's mean
  velocity over the active frames: ``front`` when mostly forward, plus
  ``horizontal`` when it sweeps sideways, ``upwards``/``downwards`` when it
  rises or falls, each when that component is at least ``DIRECTION_SHARE``
  of the speed.

A defence (``library.DefenceInfo``) takes the annotation's ``covers=`` and
``directions=``, else the per-tag defaults in ``DEFENCE_DEFAULTS`` (keyed by
base tag and an optional ``high``/``low`` modifier).
"""

from __future__ import annotations

import numpy as np

from .annotations import ActionAnnotation
from .library import AttackInfo, DefenceInfo

__all__ = ["ACTIVE_AFTER", "ACTIVE_SPEED", "DEFENCE_DEFAULTS", "DIRECTION_SHARE", "attack_info", "defence_info",
           "striking_part"]

ACTIVE_SPEED = 0.5
"""The active frames start where the incoming tip reaches this fraction of its approach's peak speed."""
ACTIVE_AFTER = 0.05
"""... and end this many seconds after full extension."""
DIRECTION_SHARE = 0.45
"""A direction is named when its component is at least this fraction of the tip's mean velocity."""

DEFENCE_DEFAULTS: dict[tuple[str, str], tuple[tuple[str, ...], tuple[str, ...]]] = {
    ("duck", ""): (("head", "upper_torso"), ("front", "horizontal")),
    ("sway_back", ""): (("head",), ("front", "horizontal")),
    ("slip", ""): (("head",), ("front",)),
    ("block", "high"): (("head",), ("front", "horizontal")),
    ("block", "low"): (("upper_torso", "lower_torso"), ("front", "horizontal", "upwards")),
    ("block", ""): (("head", "upper_torso"), ("front", "horizontal", "downwards")),
    ("parry", "high"): (("head",), ("front",)),
    ("parry", "low"): (("upper_torso",), ("front",)),
    ("parry", ""): (("head", "upper_torso"), ("front", "horizontal")),
    ("jump_back", ""): (("upper_torso", "lower_torso"), ("horizontal", "upwards")),
    ("dodge", ""): (("head", "upper_torso"), ("front", "horizontal")),
    ("side_step", ""): (("upper_torso", "lower_torso"), ("front", "horizontal")),
}
"""(base tag, level modifier or "") -> (positions covered, directions covered)."""

_GENERIC_DEFENCE = (("head", "upper_torso"), ("front",))


def defence_info(ann: ActionAnnotation) -> DefenceInfo:
    """The defence's covered positions and directions: the annotation's, else the tag's defaults."""
    level = "high" if "high" in ann.modifiers else "low" if "low" in ann.modifiers else ""
    positions, directions = DEFENCE_DEFAULTS.get((ann.base, level)) or DEFENCE_DEFAULTS.get((ann.base, "")) \
        or _GENERIC_DEFENCE
    return DefenceInfo(tuple(ann.covers) or positions, tuple(ann.directions) or directions)


def striking_part(ann: ActionAnnotation, part_names: tuple[str, ...], tips: dict[str, np.ndarray]) -> str:
    """The body part that lands the blow (module docstring); ``tips`` maps part names to (n, 3) tip tracks."""
    if ann.part is not None and ann.part in part_names:
        return ann.part

    def fastest(cands: list[str]) -> str:
        cands = [c for c in cands if c in tips]
        return max(cands, key=lambda c: float(np.linalg.norm(np.diff(tips[c], axis=0), axis=-1).max(initial=0.0)))

    if "sword" in part_names:
        return "sword"
    if ann.base == "kick":
        side = "left" if "left" in ann.modifiers else "right" if "right" in ann.modifiers else None
        return f"{side}_foot" if side else fastest(["left_foot", "right_foot"])
    if ann.base == "catch":
        return max(["left_hand", "right_hand"], key=lambda c: float(tips[c][:, 0].max()))
    side = "left" if "left" in ann.modifiers else "right" if "right" in ann.modifiers else None
    return f"{side}_hand" if side else fastest(["left_hand", "right_hand"])


def attack_info(ann: ActionAnnotation, part: str, tip: np.ndarray, anchor: np.ndarray, fps: float,
                zones: tuple[float, float, float]) -> AttackInfo:
    """An attack's annotation measured on its striking part.

    ``tip`` (n, 3) and ``anchor`` (n, 3) are in the action frame (u, v, h);
    ``zones`` the heights (neck, mid-chest, hips) of the performer's body at
    the action's first frame.
    """
    n = len(tip)
    vel = np.gradient(tip, axis=0) * fps if n >= 3 else np.zeros_like(tip)
    speed = np.linalg.norm(vel, axis=-1)
    if ann.active is not None:
        lo = int(np.clip(ann.active[0] - ann.start, 0, n - 1))
        hi = int(np.clip(ann.active[1] - ann.start, lo + 1, n))
    else:
        lo, hi = _active_frames(tip, anchor, speed, fps)
    window = slice(lo, hi)
    impact = float(ann.impact) if ann.impact is not None else float(speed[window].max())
    reach = float(tip[window, 0].max())
    targets = tuple(ann.targets) or _targets(tip[lo + (hi - lo) // 2:hi], zones)
    directions = tuple(ann.directions) or _directions(vel[window])
    return AttackInfo(part, targets, directions, (lo, hi), round(impact, 4), round(reach, 4))


def _active_frames(tip: np.ndarray, anchor: np.ndarray, speed: np.ndarray, fps: float) -> tuple[int, int]:
    n = len(tip)
    ext = np.linalg.norm(tip - anchor, axis=-1)
    outward = np.gradient(ext) > 0 if n >= 3 else np.ones(n, bool)
    # the blow: the tip's fastest frame while it moves away from its anchor (not the way back)
    peak = int(np.argmax(np.where(outward, speed, -1.0))) if outward.any() else int(np.argmax(speed))
    lo = peak
    while lo > 0 and speed[lo - 1] >= ACTIVE_SPEED * speed[peak]:
        lo -= 1
    after = max(1, int(round(ACTIVE_AFTER * fps)))
    span = slice(peak, min(n, peak + int(round(0.25 * fps)) + 1))
    k = peak + int(np.argmax(ext[span]))  # full extension, soon after the fastest frame
    hi = min(n, k + 1 + after)
    return lo, max(hi, lo + 1)


def _targets(tip: np.ndarray, zones: tuple[float, float, float]) -> tuple[str, ...]:
    neck, mid, hips = zones
    hit = set()
    for h in tip[:, 2]:
        hit.add("head" if h >= neck else "upper_torso" if h >= mid else "lower_torso" if h >= hips else "legs")
    order = ("head", "upper_torso", "lower_torso", "legs")
    return tuple(p for p in order if p in hit) or ("upper_torso",)


def _directions(vel: np.ndarray) -> tuple[str, ...]:
    if len(vel) == 0:
        return ("front",)
    m = vel.mean(axis=0)
    norm = float(np.linalg.norm(m))
    if norm < 1e-6:
        return ("front",)
    u, v, h = m / norm
    out = []
    if u >= DIRECTION_SHARE:
        out.append("front")
    if abs(v) >= DIRECTION_SHARE:
        out.append("horizontal")
    if h >= DIRECTION_SHARE:
        out.append("upwards")
    if h <= -DIRECTION_SHARE:
        out.append("downwards")
    return tuple(out) or ("front",)
