"""Body parts of any skeleton: name rules for many conventions, overrides, capsules following FK."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runtime.errors import MotionFileError
from runtime.motion import bodyparts as B
from runtime.motion import bvh
from runtime.motion import rotations as R
from runtime.motion.skeleton import Skeleton, fk, forward_kinematics
from runtime.motion.vocabulary import PART_NAMES

# A T-posed adult in metres (+Y up, +X to its left, +Z forward): role -> (parent role, offset).
BODY: dict[str, tuple[str | None, tuple[float, float, float]]] = {
    "root": (None, (0.0, 0.0, 0.0)),
    "pelvis": ("root", (0.0, 0.95, 0.0)),
    "spine": ("pelvis", (0.0, 0.12, 0.0)),
    "chest": ("spine", (0.0, 0.15, 0.0)),
    "neck": ("chest", (0.0, 0.20, 0.0)),
    "head": ("neck", (0.0, 0.10, 0.0)),
    "head_end": ("head", (0.0, 0.18, 0.0)),
}
for s, x in (("L", 1.0), ("R", -1.0)):
    BODY.update({
        f"{s}_clavicle": ("chest", (0.03 * x, 0.15, 0.0)),
        f"{s}_upper_arm": (f"{s}_clavicle", (0.15 * x, 0.0, 0.0)),
        f"{s}_elbow": (f"{s}_upper_arm", (0.28 * x, 0.0, 0.0)),
        f"{s}_wrist": (f"{s}_elbow", (0.25 * x, 0.0, 0.0)),
        f"{s}_hand_end": (f"{s}_wrist", (0.08 * x, 0.0, 0.0)),
        f"{s}_finger": (f"{s}_wrist", (0.10 * x, 0.0, 0.02)),
        f"{s}_hip_bone": ("pelvis", (0.0, 0.0, 0.0)),
        f"{s}_thigh": (f"{s}_hip_bone", (0.10 * x, -0.05, 0.0)),
        f"{s}_knee": (f"{s}_thigh", (0.0, -0.43, 0.0)),
        f"{s}_ankle": (f"{s}_knee", (0.0, -0.42, 0.0)),
        f"{s}_toe": (f"{s}_ankle", (0.0, -0.06, 0.13)),
        f"{s}_toe_end": (f"{s}_toe", (0.0, 0.0, 0.06)),
    })
BODY["sword"] = ("R_wrist", (-0.05, 0.0, 0.0))
BODY["sword_tip"] = ("sword", (0.0, 0.0, 0.9))


def build(names: dict[str, str], with_end_sites: bool = True, scale: float = 1.0) -> Skeleton:
    """A skeleton of the roles in ``names`` (role -> joint name); others are left out, their
    offsets carried to their children; roles named ``""`` become End Sites."""
    out_names: list[str] = []
    parents: list[int] = []
    offsets: list[np.ndarray] = []
    ends: list[tuple[int, tuple[float, float, float]]] = []
    index: dict[str, int] = {}

    def place(role: str) -> tuple[int | None, np.ndarray]:
        """The nearest kept ancestor of ``role`` and the offset from it."""
        parent, off = BODY[role]
        total = np.array(off)
        while parent is not None and parent not in index:
            parent, up = BODY[parent]
            total = total + np.array(up)
        return (index[parent] if parent is not None else None), total

    for role in BODY:  # BODY lists parents first
        if names.get(role) == "":
            if not with_end_sites:
                continue
            p, off = place(role)
            assert p is not None
            ends.append((p, tuple(float(v) * scale for v in off)))  # type: ignore[arg-type]
        elif role in names:
            p, off = place(role)
            index[role] = len(out_names)
            out_names.append(names[role])
            parents.append(-1 if p is None else p)
            offsets.append(off * scale)
    return Skeleton(tuple(out_names), tuple(parents), np.array(offsets), (), tuple(ends))


def sides(pattern: dict[str, str]) -> dict[str, str]:
    """Expand ``{side}``/``{Side}``/``{s}``/``{S}`` in a role -> name pattern for both sides."""
    out: dict[str, str] = {}
    for role, name in pattern.items():
        if role.startswith("_"):
            for s, side in (("L", "left"), ("R", "right")):
                out[s + role] = name.format(side=side, Side=side.capitalize(), s=s.lower(), S=s)
        else:
            out[role] = name
    return out


END = {"head_end": "", "_toe_end": "", "_hand_end": "", "_finger": ""}
GENERATOR = sides({
    "pelvis": "Hips", "spine": "Spine", "chest": "Spine1", "neck": "Neck", "head": "Head", **END,
    "_clavicle": "{Side}Shoulder", "_upper_arm": "{Side}Arm", "_elbow": "{Side}ForeArm", "_wrist": "{Side}Hand",
    "_thigh": "{Side}UpLeg", "_knee": "{Side}Leg", "_ankle": "{Side}Foot", "_toe": "{Side}ToeBase",
    "sword": "Sword", "sword_tip": "",
})
CONVENTIONS: dict[str, dict[str, str]] = {
    "cmu": sides({
        "pelvis": "Hips", "spine": "Spine", "chest": "Spine1", "neck": "Neck", "head": "Head", **END,
        "_hip_bone": "{S}HipJoint", "_thigh": "{Side}UpLeg", "_knee": "{Side}Leg", "_ankle": "{Side}Foot",
        "_toe": "{Side}ToeBase", "_clavicle": "{Side}Shoulder", "_upper_arm": "{Side}Arm",
        "_elbow": "{Side}ForeArm", "_wrist": "{Side}Hand", "_finger": "{Side}HandIndex1",
    }),
    "mixamo": sides({
        "pelvis": "mixamorig:Hips", "spine": "mixamorig:Spine", "chest": "mixamorig:Spine2",
        "neck": "mixamorig:Neck", "head": "mixamorig:Head", "head_end": "mixamorig:HeadTop_End",
        "_clavicle": "mixamorig:{Side}Shoulder", "_upper_arm": "mixamorig:{Side}Arm",
        "_elbow": "mixamorig:{Side}ForeArm", "_wrist": "mixamorig:{Side}Hand", "_finger": "mixamorig:{Side}HandMiddle1",
        "_thigh": "mixamorig:{Side}UpLeg", "_knee": "mixamorig:{Side}Leg", "_ankle": "mixamorig:{Side}Foot",
        "_toe": "mixamorig:{Side}ToeBase", "_toe_end": "mixamorig:{Side}Toe_End",
    }),
    "unreal": sides({
        "root": "root", "pelvis": "pelvis", "spine": "spine_01", "chest": "spine_02", "neck": "neck_01", "head": "head",
        **END, "_clavicle": "clavicle_{s}", "_upper_arm": "upperarm_{s}", "_elbow": "lowerarm_{s}",
        "_wrist": "hand_{s}", "_thigh": "thigh_{s}", "_knee": "calf_{s}", "_ankle": "foot_{s}", "_toe": "ball_{s}",
    }),
    "smpl": sides({
        "pelvis": "Pelvis", "spine": "Spine1", "chest": "Spine2", "neck": "Neck", "head": "Head", "head_end": "",
        "_clavicle": "{S}_Collar", "_upper_arm": "{S}_Shoulder", "_elbow": "{S}_Elbow", "_wrist": "{S}_Wrist",
        "_hand_end": "{S}_Hand", "_thigh": "{S}_Hip", "_knee": "{S}_Knee", "_ankle": "{S}_Ankle", "_toe": "{S}_Foot",
    }),
    "biped": sides({
        "root": "Bip01", "pelvis": "Bip01 Pelvis", "spine": "Bip01 Spine", "chest": "Bip01 Spine1",
        "neck": "Bip01 Neck", "head": "Bip01 Head", **END, "_clavicle": "Bip01 {S} Clavicle",
        "_upper_arm": "Bip01 {S} UpperArm", "_elbow": "Bip01 {S} Forearm", "_wrist": "Bip01 {S} Hand",
        "_thigh": "Bip01 {S} Thigh", "_knee": "Bip01 {S} Calf", "_ankle": "Bip01 {S} Foot", "_toe": "Bip01 {S} Toe0",
    }),
    "blender": sides({
        "pelvis": "pelvis", "spine": "spine", "chest": "chest", "neck": "neck", "head": "head", **END,
        "_clavicle": "shoulder.{S}", "_upper_arm": "upper_arm.{S}", "_elbow": "forearm.{S}", "_wrist": "hand.{S}",
        "_thigh": "thigh.{S}", "_knee": "shin.{S}", "_ankle": "foot.{S}", "_toe": "toe.{S}",
    }),
    "h36m, no toes or clavicles": sides({
        "pelvis": "Hip", "spine": "Spine", "chest": "Thorax", "neck": "Neck", "head": "Head",
        "_upper_arm": "{S}Shoulder", "_elbow": "{S}Elbow", "_wrist": "{S}Wrist",
        "_thigh": "{S}Hip", "_knee": "{S}Knee", "_ankle": "{S}Ankle",
    }),
    "daz": sides({
        "pelvis": "hip", "spine": "abdomen", "chest": "chest", "neck": "neck", "head": "head", **END,
        "_clavicle": "{s}Collar", "_upper_arm": "{s}Shldr", "_elbow": "{s}ForeArm", "_wrist": "{s}Hand",
        "_thigh": "{s}Thigh", "_knee": "{s}Shin", "_ankle": "{s}Foot", "_toe": "{s}Toe",
    }),
    "generator": GENERATOR,
}

EXPECTED = {  # part -> (role at one end, role at the other or None for a tip)
    "head": ("head", None), "upper_torso": ("chest", "neck"), "lower_torso": ("pelvis", "chest"),
    **{f"{w}_{k}": v for s, w in (("L", "left"), ("R", "right")) for k, v in {
        "upper_arm": (f"{s}_upper_arm", f"{s}_elbow"), "lower_arm": (f"{s}_elbow", f"{s}_wrist"),
        "hand": (f"{s}_wrist", None), "thigh": (f"{s}_thigh", f"{s}_knee"),
        "shin": (f"{s}_knee", f"{s}_ankle"), "foot": (f"{s}_ankle", f"{s}_toe"),
    }.items()},
}


def random_pose(sk: Skeleton, frames: int = 8, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    rot = R.normalize(np.array([1.0, 0, 0, 0]) + 0.5 * rng.normal(size=(frames, sk.joint_count, 4)))
    return fk(sk, rng.normal(size=(frames, 3)), rot)


# ----------------------------------------------------------------------------- name rules


@pytest.mark.parametrize("convention", CONVENTIONS)
def test_name_rules(convention: str) -> None:
    names = CONVENTIONS[convention]
    sk = build(names)
    parts = B.map_body_parts(sk)
    assert [p.name for p in parts] == list(PART_NAMES) + (["sword"] if "sword" in names else [])
    by = {p.name: p for p in parts}
    for part, (a, b) in EXPECTED.items():
        if b is not None and b.endswith("_toe") and b not in names:
            b = None  # no toe joint: a tip toward the toes
        if part.endswith("hand") and names.get(a[0] + "_hand_end"):
            b = a[0] + "_hand_end"  # SMPL's Hand below its Wrist
        got = by[part]
        assert sk.names[got.joint_a] == names[a], part
        if b is None:
            assert got.tip is not None, part
        else:
            assert got.tip is None and sk.names[got.joint_b] == names[b], part


def test_tips_point_the_right_way() -> None:
    sk = build(CONVENTIONS["h36m, no toes or clavicles"], with_end_sites=False)
    by = {p.name: p for p in B.map_body_parts(sk)}
    size = B.body_size(sk)
    assert np.allclose(by["left_hand"].tip, [0.08 * size, 0, 0]) and by["right_hand"].tip[0] < 0
    assert np.allclose(by["head"].tip, [0, 0.12 * size, 0])  # up, away from the neck
    assert np.allclose(by["left_foot"].tip, [0, 0, 0.15 * size])  # forward, toward the toes
    cmu = build(CONVENTIONS["cmu"])
    by = {p.name: p for p in B.map_body_parts(cmu)}
    assert np.allclose(np.array(by["head"].tip) / np.linalg.norm(by["head"].tip), [0, 1, 0])


def test_smpl_hands_reach_their_hand_joint() -> None:
    names = CONVENTIONS["smpl"]
    sk = build(names)
    by = {p.name: p for p in B.map_body_parts(sk)}
    assert sk.names[by["left_hand"].joint_b] == "L_Hand" and sk.names[by["right_foot"].joint_b] == "R_Foot"
    assert sk.names[by["left_upper_arm"].joint_a] == "L_Shoulder"


def test_generator_sword() -> None:
    sk = build(GENERATOR)
    parts = B.map_body_parts(sk, sword=True)
    sword = parts[-1]
    assert sword.name == "sword" and sk.names[sword.joint_a] == "Sword"
    assert np.allclose(sword.tip, [0, 0, 0.9]) and sword.radius == B.SWORD_RADIUS
    assert [p.name for p in B.map_body_parts(sk, sword=False)] == list(PART_NAMES)
    with pytest.raises(B.BodyPartError, match="sword: no joint named like a sword"):
        B.map_body_parts(build(CONVENTIONS["mixamo"]), sword=True)
    tipless = build({**GENERATOR, "sword_tip": "SwordTip"})
    assert tipless.names[B.map_body_parts(tipless)[-1].joint_b] == "SwordTip"


def test_cmu_file(cmu_dir: Path) -> None:
    m = bvh.load(cmu_dir / "02_09_swordplay.bvh")
    sk = m.skeleton
    by = {p.name: (sk.names[p.joint_a], None if p.tip else sk.names[p.joint_b]) for p in B.map_body_parts(sk)}
    assert by == {
        "head": ("Head", None), "upper_torso": ("Spine", "Neck"), "lower_torso": ("Hips", "Spine"),
        "left_upper_arm": ("LeftArm", "LeftForeArm"), "left_lower_arm": ("LeftForeArm", "LeftHand"),
        "left_hand": ("LeftHand", None), "right_upper_arm": ("RightArm", "RightForeArm"),
        "right_lower_arm": ("RightForeArm", "RightHand"), "right_hand": ("RightHand", None),
        "left_thigh": ("LeftUpLeg", "LeftLeg"), "left_shin": ("LeftLeg", "LeftFoot"),
        "left_foot": ("LeftFoot", "LeftToeBase"), "right_thigh": ("RightUpLeg", "RightLeg"),
        "right_shin": ("RightLeg", "RightFoot"), "right_foot": ("RightFoot", "RightToeBase"),
    }
    caps = B.part_capsules(sk, B.map_body_parts(sk), *forward_kinematics(m))
    assert caps.shape == (1034, 15, 2, 3)
    head = caps[1:, 0].mean(axis=(0, 1))
    assert 1.2 < head[1] < 1.7  # the head of a standing adult, metres


def test_unmapped_parts_are_listed() -> None:
    sk = Skeleton(("a", "b", "c"), (-1, 0, 1), np.array([[0, 0, 0], [0, 1, 0], [0, 1, 0]], float))
    with pytest.raises(B.BodyPartError) as info:
        B.map_body_parts(sk)
    msg = info.value.message
    assert msg.startswith("cannot find the body parts " + ", ".join(PART_NAMES) + " in the skeleton (3 joints: a, b, c)")
    assert "  left_thigh: no hip (thigh) joint" in msg and "  head: no head or neck joint" in msg
    assert "  lower_torso: no neck or head joint to bound the torso" in msg
    assert "override file" in (info.value.hint or "")
    names = {k: v for k, v in GENERATOR.items() if k != "L_wrist"}
    with pytest.raises(B.BodyPartError) as info:
        B.map_body_parts(build(names))
    assert "body parts left_lower_arm, left_hand in" in info.value.message
    assert "  left_hand: no wrist (hand) joint" in info.value.message


def test_radii_scale_with_the_body() -> None:
    big = B.map_body_parts(build(GENERATOR))
    small = B.map_body_parts(build(GENERATOR, scale=0.5))
    for p, q in zip(big, small):
        if p.name == "sword":
            assert q.radius == p.radius
        else:
            assert q.radius == pytest.approx(0.5 * p.radius)
    assert B.body_size(build(GENERATOR)) == pytest.approx(0.96 / 0.95)  # the sword does not count


# ----------------------------------------------------------------------------- overrides


OPAQUE = {role: f"j{k:02d}" if name else "" for k, (role, name) in enumerate(GENERATOR.items())}
OVERRIDE_ALL = "\n".join([
    "# every part of a skeleton whose names say nothing",
    f"head {OPAQUE['head']} tip=0,0.12,0 radius=0.1",
    f"upper_torso {OPAQUE['chest']} {OPAQUE['neck']}",
    f"lower_torso: {OPAQUE['pelvis']} {OPAQUE['chest']}   # a colon after the part is fine",
    *(f"{w}_{part} {OPAQUE[s + '_' + a]} {OPAQUE[s + '_' + b]}" for s, w in (("L", "left"), ("R", "right"))
      for part, a, b in (("upper_arm", "upper_arm", "elbow"), ("lower_arm", "elbow", "wrist"),
                         ("thigh", "thigh", "knee"), ("shin", "knee", "ankle"), ("foot", "ankle", "toe"))),
    f"left_hand {OPAQUE['L_wrist']} tip=0.08,0,0",
    f'right_hand "{OPAQUE["R_wrist"]}" tip=-0.08,0,0 radius=0.06',
    f"sword {OPAQUE['sword']}",
])


def test_override_file_maps_any_skeleton(tmp_path: Path) -> None:
    sk = build(OPAQUE)
    with pytest.raises(B.BodyPartError):
        B.map_body_parts(sk)
    path = tmp_path / "parts.txt"
    path.write_text(OVERRIDE_ALL)
    parts = B.map_body_parts(sk, path)
    ref = B.map_body_parts(build(GENERATOR))
    assert [p.name for p in parts] == [p.name for p in ref]
    for p, q in zip(parts, ref):
        assert (p.joint_a, p.joint_b) == (q.joint_a, q.joint_b) or p.tip is not None, p.name
    by = {p.name: p for p in parts}
    assert by["right_hand"].radius == 0.06 and by["head"].tip == (0.0, 0.12, 0.0)
    assert np.allclose(by["sword"].tip, [0, 0, 0.9])  # its only End Site


def test_partial_overrides() -> None:
    sk = build(GENERATOR)
    ov = B.parse_overrides("right_hand radius=0.2\nsword none\nleft_foot LeftFoot tip=0,-0.05,0.2\n")
    by = {p.name: p for p in B.map_body_parts(sk, ov)}
    assert by["right_hand"].radius == 0.2 and "sword" not in by
    assert by["left_foot"].tip == (0.0, -0.05, 0.2)
    plain = {p.name: p for p in B.map_body_parts(sk)}
    assert by["right_hand"].joint_a == plain["right_hand"].joint_a and by["right_hand"].tip == plain["right_hand"].tip
    mixamo = build(CONVENTIONS["mixamo"])
    ov = B.parse_overrides("sword mixamorig:RightHand tip=0,0,0.8")
    assert B.map_body_parts(mixamo, ov)[-1] == B.BodyPart("sword", mixamo.index("mixamorig:RightHand"),
                                                          mixamo.index("mixamorig:RightHand"), B.SWORD_RADIUS,
                                                          (0.0, 0.0, 0.8))


OVERRIDE_ERRORS = [
    ("neck Neck", 1, "unknown body part 'neck'; the parts are " + ", ".join(B.ALL_PARTS)),
    ("head Head\nhead Head", 2, "part head is already given on line 1"),
    ("head Head tip=0,1", 1, "tip needs three numbers in metres, like tip=0,0.15,0 (found '0,1')"),
    ("head Head radius=-1", 1, "radius needs a positive number of metres (found '-1')"),
    ("head Head size=2", 1, "unknown setting 'size'; a part takes joints, tip=x,y,z and radius=r"),
    ("left_thigh none", 1, "only 'sword none' may drop a part; every body part is needed"),
    ("left_thigh A B C", 1, "part left_thigh takes at most two joints, found 3 (quote names with spaces)"),
    ("left_thigh A B tip=0,0,1", 1, "part left_thigh: give a second joint or a tip, not both"),
    ('head "Head', 1, "cannot split this line into words: No closing quotation"),
]


@pytest.mark.parametrize(("text", "line", "message"), OVERRIDE_ERRORS, ids=[e[2][:30] for e in OVERRIDE_ERRORS])
def test_override_file_errors(text: str, line: int, message: str) -> None:
    with pytest.raises(MotionFileError) as info:
        B.parse_overrides(text, name="parts.txt")
    assert info.value.message == f"parts.txt:{line}: {message}"


def test_override_errors_against_the_skeleton() -> None:
    sk = build(GENERATOR)
    with pytest.raises(MotionFileError) as info:
        B.map_body_parts(sk, B.parse_overrides("\n\nhead Skull", name="p.txt"))
    assert info.value.message == "p.txt:3: part head: the skeleton has no joint named 'Skull'"
    with pytest.raises(MotionFileError) as info:
        B.map_body_parts(sk, B.parse_overrides("left_hand Spine1", name="p.txt"))
    assert info.value.message == ("p.txt:1: part left_hand: joint 'Spine1' has 3 child joints and 0 End Sites; "
                                  "name the far end (a second joint or tip=x,y,z)")
    assert B.map_body_parts(sk, B.parse_overrides("left_thigh leftupleg"))[9].joint_a == sk.index("LeftUpLeg")
    with pytest.raises(MotionFileError, match="cannot read the body-part override file"):
        B.load_overrides("/nonexistent/parts.txt")


# ----------------------------------------------------------------------------- capsules


def test_capsules_follow_fk() -> None:
    sk = build(GENERATOR)
    parts = B.map_body_parts(sk)
    pos, rot = random_pose(sk)
    caps = B.part_capsules(sk, parts, pos, rot)
    assert caps.shape == (8, 16, 2, 3)
    for k, p in enumerate(parts):
        for f in range(8):
            assert np.allclose(caps[f, k, 0], pos[f, p.joint_a])
            if p.tip is None:
                assert np.allclose(caps[f, k, 1], pos[f, p.joint_b])
            else:
                m = R.to_matrix(rot[f, p.joint_a])
                assert np.allclose(caps[f, k, 1], pos[f, p.joint_a] + m @ np.array(p.tip))
    lengths = np.linalg.norm(caps[:, :, 1] - caps[:, :, 0], axis=-1)
    rigid = [k for k, p in enumerate(parts) if p.tip is not None or sk.parents[p.joint_b] == p.joint_a]
    assert len(rigid) == 15  # all but the lower torso, which bends at the spine
    assert np.allclose(lengths[:, rigid], lengths[0, rigid])
    # at rest a tip points where the rules measured it
    rest_pos, rest_rot = fk(sk, np.zeros((1, 3)), R.identity((1, sk.joint_count)))
    sword = B.part_capsules(sk, parts, rest_pos, rest_rot)[0, -1]
    assert np.allclose(sword[1] - sword[0], [0, 0, 0.9])
    assert B.part_capsules(sk, (), pos, rot).shape == (8, 0, 2, 3)
    assert np.allclose(B.part_radii(parts), [p.radius for p in parts])
    with pytest.raises(ValueError):
        B.part_capsules(sk, parts, pos[:, :3], rot[:, :3])
