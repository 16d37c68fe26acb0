"""Body parts of any skeleton: joint-name rules, an override file, and per-frame capsules.

``map_body_parts`` finds, for the parts in ``vocabulary.PART_NAMES`` (and a
``sword`` when the skeleton carries one), the joints that bound each part, and
gives every part a capsule (``BodyPart``): two joints, or a joint and a tip
offset in that joint's frame, and a radius scaled to the body's size.
``part_capsules`` turns FK results into capsule end points for every frame at
once.

Name rules (case-insensitive).  A name loses any namespace before ``:`` or
``|`` (``mixamorig:``), then its side: ``Left``/``Right`` anywhere, a lone
``L``/``R`` between separators (``L_Thigh``, ``thigh_l``, ``thigh.L``,
``Bip01 L Thigh``), or a capital ``L``/``R`` before another capital (``LHip``,
``RKnee``, DAZ's ``lShldr``).  What remains, letters and digits only, is
matched by its *ending* against the words below, longest first (so
``forearm`` is not an ``arm``, and prefixes such as ``Bip01`` do not matter):

    hip joint (thigh):  upleg upperleg thigh hip femur     CMU/Mixamo LeftUpLeg, SMPL L_Hip
    knee (shin):        leg knee calf shin lowerleg tibia  LeftLeg, calf_l, L_Knee
    ankle (foot):       foot ankle                         (with an ankle, SMPL's Foot is the toe)
    toe:                toebase toe toes toe0 ball          LeftToeBase, ball_l
    clavicle:           clavicle collar shoulder*          *Mixamo LeftShoulder, when an arm exists
    shoulder (upper arm): arm upperarm uparm shldr shoulder*  SMPL/OpenPose L_Shoulder otherwise
    elbow (forearm):    forearm lowerarm elbow              LeftForeArm, lowerarm_l
    wrist (hand):       hand wrist                          (with a wrist, SMPL's Hand is the hand's end)
    neck, head:         a side-less name starting with neck / ending with head
    sword:              any name containing sword weapon blade katana saber sabre rapier

Where a role matches several joints, the one nearest the root wins.  The
torso runs from the pelvis (the lowest common ancestor of both hip joints and
the neck) to the neck; it is split at the spine joint nearest half its length
into ``lower_torso`` and ``upper_torso``.  Hands reach from the wrist along
the forearm, feet from the ankle to the toe (or their End Site), the head from
the head joint upward (toward its End Site, or away from the neck), the sword
from its joint to its blade tip (the farthest End Site or joint below it).

Override file (plain text, one part a line, ``#`` comments, quotes for names
with spaces; lengths in metres, ``tip`` in the joint's rest frame)::

    left_thigh   L_Thigh_Bone  L_Knee_Bone
    head         Head          tip=0,0.14,0   radius=0.11
    right_hand   radius=0.06                  # keep the rules' joints, change the radius
    sword        Katana        tip=0,0,0.9
    sword        none                         # this skeleton's "Weapon" joint is no sword
"""

from __future__ import annotations

import os
import re
import shlex
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from runtime.errors import LibraryError, MotionFileError

from . import rotations as R
from .library import BodyPart
from .skeleton import Skeleton, fk
from .vocabulary import PART_NAMES

__all__ = ["RADII", "SWORD_RADIUS", "BodyPartError", "PartOverride", "body_size", "joint_roles",
           "load_overrides", "map_body_parts", "parse_overrides", "part_capsules", "part_radii"]

ALL_PARTS: tuple[str, ...] = PART_NAMES + ("sword",)

RADII: dict[str, float] = {
    "head": 0.10, "upper_torso": 0.15, "lower_torso": 0.14,
    "upper_arm": 0.05, "lower_arm": 0.045, "hand": 0.05,
    "thigh": 0.075, "shin": 0.055, "foot": 0.045,
}
"""Capsule radii in metres for a body of size 1 (standing hip height 0.95 m); scaled by ``body_size``."""

SWORD_RADIUS = 0.03
"""Metres; the blade's capsule is not scaled with the body."""

TIP_LENGTHS = {"head": 0.12, "hand": 0.08, "foot": 0.15}
"""Metres for a body of size 1: the head's capsule above its joint, the fist beyond the wrist,
a foot without a toe joint."""

_ROLE_WORDS: dict[str, tuple[str, ...]] = {
    "thigh": ("upleg", "upperleg", "legupper", "uleg", "thigh", "thighbend", "hip", "femur"),
    "knee": ("leg", "lowerleg", "lowleg", "loleg", "leglower", "knee", "calf", "shin", "tibia"),
    "ankle": ("foot", "ankle"),
    "toe": ("toebase", "toe", "toes", "toe0", "ball"),
    "clavicle": ("clavicle", "collar", "scapula"),
    "upper_arm": ("arm", "upperarm", "uparm", "armupper", "humerus", "shldr", "shldrbend"),
    "elbow": ("forearm", "forearmbend", "lowerarm", "loarm", "lowarm", "armlower", "elbow"),
    "wrist": ("hand", "wrist"),
}
_ENDINGS = sorted(((w, role) for role, words in _ROLE_WORDS.items() for w in words),
                  key=lambda wr: -len(wr[0]))
_SWORD_WORDS = ("sword", "weapon", "blade", "katana", "saber", "sabre", "rapier")


class BodyPartError(LibraryError):
    """A skeleton whose body parts cannot all be found; names the missing parts."""


@dataclass(frozen=True)
class PartOverride:
    """One line of an override file: the joints and radius of one part."""

    part: str
    """One of ``PART_NAMES`` or ``"sword"``."""
    joint_a: str | None = None
    """The joint at the capsule's first end; ``None`` keeps the rules' joints."""
    joint_b: str | None = None
    """The joint at the far end, if not a tip."""
    tip: tuple[float, float, float] | None = None
    """The far end as an offset in ``joint_a``'s rest frame, metres."""
    radius: float | None = None
    """Metres, not scaled."""
    drop: bool = False
    """``sword none``: the skeleton has no sword."""
    source: str = "<overrides>"
    line: int | None = None


# --------------------------------------------------------------------------- names


def _side_and_base(name: str) -> tuple[str, str]:
    """(``"L"``, ``"R"`` or ``""``, the lower-case letters and digits left of the name)."""
    s = re.split(r"[:|]", name)[-1]
    low = s.lower()
    side = ""
    for word, sd in (("left", "L"), ("right", "R")):
        if word in low:
            side, low = sd, low.replace(word, " ", 1)
            break
    if not side:
        tokens = re.split(r"[_.\s\-]+", low)
        for letter, sd in (("l", "L"), ("r", "R")):
            if letter in tokens:
                tokens.remove(letter)
                side, low = sd, " ".join(tokens)
                break
    if not side and (m := re.match(r"^([LRlr])(?=[A-Z])", s)):
        side, low = m.group(1).upper(), low[1:]
    return side, re.sub(r"[^a-z0-9]", "", low)


def joint_roles(skeleton: Skeleton) -> dict[int, tuple[str, str]]:
    """Joint index -> (side, role) for every joint the name rules recognise."""
    found: dict[int, tuple[str, str]] = {}
    for j, name in enumerate(skeleton.names):
        side, base = _side_and_base(name)
        if any(w in base for w in _SWORD_WORDS):
            found[j] = (side, "sword")
        elif not side:
            if re.search(r"neck\d*$", base):
                found[j] = ("", "neck")
            elif base.endswith("head"):
                found[j] = ("", "head")
        elif base == "shoulder" or base.endswith("shoulder"):
            found[j] = (side, "shoulder")  # clavicle or upper arm: decided below
        else:
            for word, role in _ENDINGS:
                if base.endswith(word):
                    found[j] = (side, role)
                    break
    # Mixamo's LeftShoulder is a clavicle when a LeftArm exists; SMPL's L_Shoulder is the upper arm
    for j, (side, role) in list(found.items()):
        if role == "shoulder":
            has_arm = any(r == "upper_arm" and s == side for s, r in found.values())
            found[j] = (side, "clavicle" if has_arm else "upper_arm")
    # SMPL: L_Ankle + L_Foot (the toe), L_Wrist + L_Hand (the hand's end)
    for pair, low, high in ((("ankle", "foot"), "ankle", "toe"), (("wrist", "hand"), "wrist", "hand_end")):
        for side in "LR":
            bases = {j: _side_and_base(skeleton.names[j])[1] for j, (s, r) in found.items()
                     if s == side and r == low}
            if any(b.endswith(pair[0]) for b in bases.values()):
                for j, b in bases.items():
                    if b.endswith(pair[1]):
                        found[j] = (side, high)
    return found


# --------------------------------------------------------------------------- geometry


def _rest(skeleton: Skeleton) -> np.ndarray:
    pos, _ = fk(skeleton, np.zeros((1, 3)), R.identity((1, skeleton.joint_count)))
    return pos[0]


def _depths(skeleton: Skeleton) -> list[int]:
    d: list[int] = []
    for p in skeleton.parents:
        d.append(0 if p < 0 else d[p] + 1)
    return d


def _ancestors(skeleton: Skeleton, j: int) -> list[int]:
    """``j`` and its ancestors, ``j`` first."""
    out = [j]
    while skeleton.parents[out[-1]] >= 0:
        out.append(skeleton.parents[out[-1]])
    return out


def _is_below(skeleton: Skeleton, j: int, ancestor: int) -> bool:
    return j != ancestor and ancestor in _ancestors(skeleton, j)


def _common_ancestor(skeleton: Skeleton, joints: list[int]) -> int:
    common = set(_ancestors(skeleton, joints[0]))
    for j in joints[1:]:
        common &= set(_ancestors(skeleton, j))
    return max(common, key=lambda a: _depths(skeleton)[a])


def _descendant_points(skeleton: Skeleton, rest: np.ndarray, j: int) -> list[tuple[int | None, np.ndarray]]:
    """(joint or None for an End Site, rest position) of everything below ``j``."""
    out: list[tuple[int | None, np.ndarray]] = []
    for k in range(skeleton.joint_count):
        if _is_below(skeleton, k, j):
            out.append((k, rest[k]))
    for k, off in skeleton.end_sites:
        if k == j or _is_below(skeleton, k, j):
            out.append((None, rest[k] + np.asarray(off, float)))
    return out


def body_size(skeleton: Skeleton, exclude: tuple[int, ...] = ()) -> float:
    """The body's size relative to an adult's: standing hip height / 0.95 m.

    The hip height is measured as in ``bvh.units_factor`` (the lowest rest
    point below the root, or half the largest rest extent), leaving out the
    joints in ``exclude`` and everything below them (a sword).
    """
    rest = _rest(skeleton)
    keep = [j for j in range(skeleton.joint_count)
            if not any(j == e or _is_below(skeleton, j, e) for e in exclude)]
    pts = [rest[keep]] + [np.array([rest[j] + np.asarray(off, float)])
                          for j, off in skeleton.end_sites if j in keep]
    allp = np.concatenate(pts) - rest[0]
    h = max(-float(allp[:, 1].min()), 0.5 * float((allp.max(0) - allp.min(0)).max()))
    return h / 0.95 if h > 0 else 1.0


# --------------------------------------------------------------------------- mapping


def map_body_parts(skeleton: Skeleton, overrides: str | os.PathLike[str] | Mapping[str, PartOverride] | None = None,
                   *, sword: bool | None = None) -> tuple[BodyPart, ...]:
    """The capsules of ``PART_NAMES`` (then ``sword``) for ``skeleton``, in that order.

    ``overrides`` is an override file's path or ``parse_overrides``' result.
    ``sword``: ``None`` adds the sword when the skeleton has one, ``True``
    requires it, ``False`` leaves it out.  Raises ``BodyPartError`` naming
    every part it cannot place.
    """
    if overrides is not None and not isinstance(overrides, Mapping):
        overrides = load_overrides(overrides)
    ov: Mapping[str, PartOverride] = overrides or {}
    rest = _rest(skeleton)
    roles = joint_roles(skeleton)
    depth = _depths(skeleton)

    def pick(side: str, role: str) -> int | None:
        js = [j for j, (s, r) in roles.items() if s == side and r == role]
        return min(js, key=lambda j: (depth[j], j)) if js else None

    sword_joint = pick("", "sword")
    if sword_joint is None:
        sword_joint = next((pick(s, "sword") for s in "RL" if pick(s, "sword") is not None), None)
    size = body_size(skeleton, (sword_joint,) if sword_joint is not None else ())
    found: dict[str, BodyPart] = {}
    why: dict[str, str] = {}

    def chain(part: str, a: int | None, b: int | None, what_a: str, what_b: str) -> None:
        if a is None:
            why[part] = f"no {what_a} joint"
        elif b is None:
            why[part] = f"no {what_b} joint"
        elif not _is_below(skeleton, b, a):
            why[part] = f"{skeleton.names[b]!r} is not below {skeleton.names[a]!r}"
        else:
            found[part] = BodyPart(part, a, b, RADII[part.split("_", 1)[1]] * size)

    def tip_part(part: str, a: int, vec: np.ndarray, radius: float) -> None:
        found[part] = BodyPart(part, a, a, radius, tuple(float(v) for v in vec))  # type: ignore[arg-type]

    hips = [j for j in (pick("L", "thigh"), pick("R", "thigh")) if j is not None]
    head, neck = pick("", "head"), pick("", "neck")
    if neck is None and head is not None and skeleton.parents[head] >= 0:
        neck = skeleton.parents[head]
    top = neck if neck is not None else head
    forward = _forward(rest, hips, top)

    # legs and arms
    for side, word in (("L", "left"), ("R", "right")):
        hip, knee, ankle, toe = (pick(side, r) for r in ("thigh", "knee", "ankle", "toe"))
        chain(f"{word}_thigh", hip, knee, "hip (thigh)", "knee")
        chain(f"{word}_shin", knee, ankle, "knee", "ankle")
        foot = f"{word}_foot"
        if ankle is None:
            why[foot] = "no ankle (foot) joint"
        elif toe is not None and _is_below(skeleton, toe, ankle) and np.linalg.norm(rest[toe] - rest[ankle]) > 0.02 * size:
            found[foot] = BodyPart(foot, ankle, toe, RADII["foot"] * size)
        else:
            ends = [p for _, p in _descendant_points(skeleton, rest, ankle)]
            far = max(ends, key=lambda p: float(np.linalg.norm(p - rest[ankle])), default=None)
            if far is not None and np.linalg.norm(far - rest[ankle]) > 0.02 * size:
                vec = far - rest[ankle]
            else:
                vec = forward * TIP_LENGTHS["foot"] * size
            tip_part(foot, ankle, vec, RADII["foot"] * size)
        shoulder, elbow, wrist, hand_end = (pick(side, r) for r in ("upper_arm", "elbow", "wrist", "hand_end"))
        chain(f"{word}_upper_arm", shoulder, elbow, "shoulder (upper arm)", "elbow (forearm)")
        chain(f"{word}_lower_arm", elbow, wrist, "elbow (forearm)", "wrist (hand)")
        hand = f"{word}_hand"
        if wrist is None:
            why[hand] = "no wrist (hand) joint"
        elif hand_end is not None and _is_below(skeleton, hand_end, wrist):
            found[hand] = BodyPart(hand, wrist, hand_end, RADII["hand"] * size)
        else:
            if elbow is not None and np.linalg.norm(rest[wrist] - rest[elbow]) > 0:
                d = rest[wrist] - rest[elbow]
            else:
                d = rest[wrist] - rest[skeleton.parents[wrist]]
            n = np.linalg.norm(d)
            if n == 0:
                why[hand] = f"cannot tell which way the hand points from {skeleton.names[wrist]!r}"
            else:
                tip_part(hand, wrist, d / n * TIP_LENGTHS["hand"] * size, RADII["hand"] * size)

    # torso and head
    pelvis = 0
    if len(hips) < 2 or top is None:
        miss = "neck or head joint" if top is None else "hip (thigh) joints on both sides"
        why["lower_torso"] = why["upper_torso"] = f"no {miss} to bound the torso"
    else:
        pelvis = _common_ancestor(skeleton, hips + [top])
        path = _ancestors(skeleton, top)[::-1]
        path = path[path.index(pelvis):]
        steps = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(rest[path], axis=0), axis=1))]
        total = float(steps[-1])
        inner = [i for i in range(1, len(path) - 1) if 0.1 * total < steps[i] < 0.9 * total]
        if total <= 0:
            why["lower_torso"] = why["upper_torso"] = "the spine has no length"
        elif inner:
            k = min(inner, key=lambda i: abs(steps[i] - 0.5 * total))
            found["lower_torso"] = BodyPart("lower_torso", pelvis, path[k], RADII["lower_torso"] * size)
            found["upper_torso"] = BodyPart("upper_torso", path[k], top, RADII["upper_torso"] * size)
        else:
            mid = 0.5 * (rest[pelvis] + rest[top])
            tip_part("lower_torso", pelvis, mid - rest[pelvis], RADII["lower_torso"] * size)
            tip_part("upper_torso", top, mid - rest[top], RADII["upper_torso"] * size)
    if top is None:
        why["head"] = "no head or neck joint"
    else:
        a = head if head is not None else top
        up = _head_up(skeleton, rest, a, neck if a != neck else None, pelvis)
        tip_part("head", a, up * TIP_LENGTHS["head"] * size, RADII["head"] * size)

    # the sword
    want_sword = sword is not False and not ("sword" in ov and ov["sword"].drop)
    if want_sword and sword_joint is not None:
        below = _descendant_points(skeleton, rest, sword_joint)
        blade = max(below, key=lambda e: float(np.linalg.norm(e[1] - rest[sword_joint])), default=None)
        if blade is None or np.linalg.norm(blade[1] - rest[sword_joint]) == 0:
            why["sword"] = f"{skeleton.names[sword_joint]!r} has no End Site or joint below it to mark the blade tip"
        elif blade[0] is not None:
            found["sword"] = BodyPart("sword", sword_joint, blade[0], SWORD_RADIUS)
        else:
            tip_part("sword", sword_joint, blade[1] - rest[sword_joint], SWORD_RADIUS)
    elif sword is True and "sword" not in ov:
        why["sword"] = "no joint named like a sword (Sword, Weapon, Blade...)"

    for part, o in ov.items():
        if o.drop:
            continue
        got = _apply_override(skeleton, o, found.get(part), size)
        found[part] = got
        why.pop(part, None)

    wanted = list(PART_NAMES) + (["sword"] if "sword" in found or "sword" in why else [])
    if sword is False:
        wanted = list(PART_NAMES)
    missing = [p for p in wanted if p not in found]
    if missing:
        lines = "\n".join(f"  {p}: {why.get(p, 'not found')}" for p in missing)
        noun = "body part" if len(missing) == 1 else "body parts"
        raise BodyPartError(
            f"cannot find the {noun} {', '.join(missing)} in the skeleton "
            f"({skeleton.joint_count} joints: {', '.join(skeleton.names[:40])}"
            f"{', ...' if skeleton.joint_count > 40 else ''})\n{lines}",
            hint="name their joints in a body-part override file (see docs/motion-files.md)")
    return tuple(found[p] for p in wanted)


def _forward(rest: np.ndarray, hips: list[int], top: int | None) -> np.ndarray:
    """The rest pose's forward direction: the right-to-left hip axis crossed with up (+Z if unknown)."""
    if len(hips) < 2 or top is None:
        return np.array([0.0, 0.0, 1.0])
    left, right = hips
    lr = rest[left] - rest[right]
    up = rest[top] - 0.5 * (rest[left] + rest[right])
    f = np.cross(lr, up)
    n = np.linalg.norm(f)
    return f / n if n > 0 else np.array([0.0, 0.0, 1.0])


def _head_up(skeleton: Skeleton, rest: np.ndarray, head: int, neck: int | None, pelvis: int) -> np.ndarray:
    """Unit vector from the head joint to the crown: toward its End Site, else away from the neck."""
    ends = [p - rest[head] for _, p in _descendant_points(skeleton, rest, head)]
    for d in sorted(ends, key=lambda d: -float(np.linalg.norm(d))) + \
            ([rest[head] - rest[neck]] if neck is not None else []) + [rest[head] - rest[pelvis]]:
        n = float(np.linalg.norm(d))
        if n > 1e-6:
            return d / n
    return np.array([0.0, 1.0, 0.0])


def _apply_override(skeleton: Skeleton, o: PartOverride, rule: BodyPart | None, size: float) -> BodyPart:
    def joint(name: str) -> int:
        if name in skeleton.names:
            return skeleton.index(name)
        folded = [j for j, s in enumerate(skeleton.names) if s.lower() == name.lower()]
        if len(folded) == 1:
            return folded[0]
        raise MotionFileError(f"part {o.part}: the skeleton has no joint named {name!r}", path=o.source, line=o.line)

    key = o.part if o.part in ("head", "upper_torso", "lower_torso") else o.part.split("_", 1)[-1]
    radius = o.radius if o.radius is not None else (
        rule.radius if rule is not None else (SWORD_RADIUS if o.part == "sword" else RADII[key] * size))
    if o.joint_a is None:
        if rule is None:
            raise MotionFileError(f"part {o.part}: the rules found no joints for it, so the override must name them",
                                  path=o.source, line=o.line)
        return replace(rule, radius=radius, tip=o.tip if o.tip is not None else rule.tip)
    a = joint(o.joint_a)
    if o.joint_b is not None:
        return BodyPart(o.part, a, joint(o.joint_b), radius)
    if o.tip is not None:
        return BodyPart(o.part, a, a, radius, o.tip)
    if rule is not None and rule.joint_a == a:
        return replace(rule, radius=radius)
    kids = skeleton.children(a)
    ends = [off for j, off in skeleton.end_sites if j == a]
    if len(kids) == 1 and not ends:
        return BodyPart(o.part, a, kids[0], radius)
    if len(ends) == 1 and not kids:
        return BodyPart(o.part, a, a, radius, tuple(float(v) for v in ends[0]))  # type: ignore[arg-type]
    raise MotionFileError(f"part {o.part}: joint {o.joint_a!r} has {len(kids)} child joints and {len(ends)} End "
                          "Sites; name the far end (a second joint or tip=x,y,z)", path=o.source, line=o.line)


# --------------------------------------------------------------------------- override files


def parse_overrides(text: str, *, name: str = "<overrides>") -> dict[str, PartOverride]:
    """Read an override file's text (format in the module docstring)."""
    out: dict[str, PartOverride] = {}
    for number, line in enumerate(text.replace("\r\n", "\n").split("\n"), start=1):
        try:
            words = shlex.split(line, comments=True)
        except ValueError as exc:
            raise MotionFileError(f"cannot split this line into words: {exc}", path=name, line=number) from None
        if not words:
            continue

        def fail(message: str, line: int = number) -> MotionFileError:
            return MotionFileError(message, path=name, line=line)

        part, *rest = words
        part = part.rstrip(":").lower()
        if part not in ALL_PARTS:
            raise fail(f"unknown body part {part!r}; the parts are {', '.join(ALL_PARTS)}")
        if part in out:
            raise fail(f"part {part} is already given on line {out[part].line}")
        joints: list[str] = []
        tip: tuple[float, float, float] | None = None
        radius: float | None = None
        drop = False
        for w in rest:
            key, eq, value = w.partition("=")
            if eq and key.lower() == "tip":
                try:
                    vals = tuple(float(v) for v in value.split(","))
                except ValueError:
                    vals = ()
                if len(vals) != 3 or not all(np.isfinite(vals)):
                    raise fail(f"tip needs three numbers in metres, like tip=0,0.15,0 (found {value!r})")
                tip = vals  # type: ignore[assignment]
            elif eq and key.lower() == "radius":
                try:
                    radius = float(value)
                except ValueError:
                    radius = None
                if radius is None or not (np.isfinite(radius) and radius > 0):
                    raise fail(f"radius needs a positive number of metres (found {value!r})")
            elif eq:
                raise fail(f"unknown setting {key!r}; a part takes joints, tip=x,y,z and radius=r")
            elif w.lower() == "none" and not joints:
                drop = True
            else:
                joints.append(w)
        if drop and (part != "sword" or joints or tip or radius):
            raise fail("only 'sword none' may drop a part; every body part is needed")
        if len(joints) > 2:
            raise fail(f"part {part} takes at most two joints, found {len(joints)} (quote names with spaces)")
        if len(joints) == 2 and tip is not None:
            raise fail(f"part {part}: give a second joint or a tip, not both")
        out[part] = PartOverride(part, joints[0] if joints else None, joints[1] if len(joints) > 1 else None,
                                 tip, radius, drop, name, number)
    return out


def load_overrides(path: str | os.PathLike[str]) -> dict[str, PartOverride]:
    """Read an override file."""
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise MotionFileError(f"cannot read the body-part override file: {exc}", path=str(path)) from None
    return parse_overrides(text, name=str(path))


# --------------------------------------------------------------------------- capsules


def part_capsules(skeleton: Skeleton, parts: tuple[BodyPart, ...] | list[BodyPart],
                  positions: np.ndarray, global_rotations: np.ndarray) -> np.ndarray:
    """(frames, parts, 2, 3) capsule end points from FK's joint positions and global rotations."""
    frames, joints = positions.shape[:2]
    if joints != skeleton.joint_count or global_rotations.shape[:2] != (frames, joints):
        raise ValueError("positions and rotations do not match the skeleton")
    if not parts:
        return np.zeros((frames, 0, 2, 3))
    a = np.array([p.joint_a for p in parts])
    b = np.array([p.joint_b for p in parts])
    has_tip = np.array([p.tip is not None for p in parts])
    tips = np.array([p.tip if p.tip is not None else (0.0, 0.0, 0.0) for p in parts], dtype=float)
    start = positions[:, a]
    tip_end = start + R.rotate(global_rotations[:, a], np.broadcast_to(tips, start.shape))
    end = np.where(has_tip[None, :, None], tip_end, positions[:, b])
    return np.stack([start, end], axis=2)


def part_radii(parts: tuple[BodyPart, ...] | list[BodyPart]) -> np.ndarray:
    """(parts,) radii in metres."""
    return np.array([p.radius for p in parts], dtype=float)
