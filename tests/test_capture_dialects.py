"""Real capture dialects (issue 12, item 1) on small files written here: a still ROOT whose child carries
the motion, 6 channels on every joint, Z-up, Mixamo names; takes that merge and takes that do not; the
reader's range checks (issue 16's motion-file cases); the limb-speed rules for captures under 60 fps."""

from __future__ import annotations

import numpy as np
import pytest

from runtime.errors import LibraryError, MotionFileError
from runtime.motion import bvh
from runtime.motion import rotations as R
from runtime.motion.bodyparts import map_body_parts
from runtime.motion.build import merge_takes
from runtime.motion.classify import CAPTURED_TURN, LIMB_SPEEDS, RULES, capture_factor, rules_for
from runtime.motion.signals import facing_calibration, signals
from runtime.motion.skeleton import Motion, forward_kinematics

# name, parent, offset (cm): a 93 cm hip height, facing +Z, Y up
BODY = [
    ("Hips", None, (0, 0, 0)), ("Spine", "Hips", (0, 10, 0)), ("Chest", "Spine", (0, 15, 0)),
    ("Neck", "Chest", (0, 20, 0)), ("Head", "Neck", (0, 8, 0)),
    ("Shoulder_L", "Chest", (8, 15, 0)), ("UpperArm_L", "Shoulder_L", (5, 0, 0)),
    ("LowerArm_L", "UpperArm_L", (25, 0, 0)), ("Hand_L", "LowerArm_L", (22, 0, 0)),
    ("Shoulder_R", "Chest", (-8, 15, 0)), ("UpperArm_R", "Shoulder_R", (-5, 0, 0)),
    ("LowerArm_R", "UpperArm_R", (-25, 0, 0)), ("Hand_R", "LowerArm_R", (-22, 0, 0)),
    ("UpperLeg_L", "Hips", (9, -5, 0)), ("LowerLeg_L", "UpperLeg_L", (0, -42, 0)),
    ("Foot_L", "LowerLeg_L", (0, -40, 0)), ("Toes_L", "Foot_L", (0, -6, 12)),
    ("UpperLeg_R", "Hips", (-9, -5, 0)), ("LowerLeg_R", "UpperLeg_R", (0, -42, 0)),
    ("Foot_R", "LowerLeg_R", (0, -40, 0)), ("Toes_R", "Foot_R", (0, -6, 12)),
]
FRAMES = 40


def motion_data(seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Root positions (cm) walking +Z and (frames, joints, 3) ZXY Euler angles (degrees)."""
    rng = np.random.default_rng(seed)
    t = np.arange(FRAMES) / 30.0
    root = np.stack([2 * np.sin(3 * t), 93 + np.sin(6 * t), 100 * t], axis=1)
    eul = rng.normal(0, 8, (FRAMES, len(BODY), 3)).cumsum(axis=0) * 0.2
    return root, eul


def write(*, still_root: bool = False, six: bool = False, names: dict[str, str] | None = None,
          end_site: float = 0.0, scale: float = 1.0, seed: int = 1) -> str:
    """BVH text of BODY: optionally under a still ``joint_Root``, with 6 channels on every joint."""
    root, eul = motion_data(seed)
    names = names or {}
    rename = lambda s: names.get(s, s)  # noqa: E731
    lines = ["HIERARCHY"]
    cols: list[list[float]] = [[] for _ in range(FRAMES)]
    depth0 = 0
    if still_root:
        lines += ["ROOT joint_Root", "{", "  OFFSET 0 0 0",
                  "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
        for f in range(FRAMES):
            cols[f] += [0, 0, 0, 0, 0, 0]
        depth0 = 1

    def joint(k: int, depth: int) -> None:
        name, parent, off = BODY[k]
        pad = "  " * depth
        kind = "ROOT" if depth == 0 else "JOINT"
        off = tuple(v * scale for v in off)
        lines.append(f"{pad}{kind} {rename(name)}")
        lines.append(f"{pad}{{")
        lines.append(f"{pad}  OFFSET {off[0]} {off[1]} {off[2]}")
        if parent is None or six:
            lines.append(f"{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation")
        else:
            lines.append(f"{pad}  CHANNELS 3 Zrotation Xrotation Yrotation")
        for f in range(FRAMES):
            if parent is None:
                cols[f] += list(root[f] * scale)
            elif six:
                cols[f] += list(off)
            cols[f] += list(eul[f, k])
        kids = [i for i, (_, p, _) in enumerate(BODY) if p == name]
        for i in kids:
            joint(i, depth + 1)
        if not kids:
            lines.extend([f"{pad}  End Site", f"{pad}  {{", f"{pad}    OFFSET 0 {end_site} 0", f"{pad}  }}"])
        lines.append(f"{pad}}}")

    joint(0, depth0)
    if still_root:
        lines.append("}")
    lines += ["MOTION", f"Frames: {FRAMES}", "Frame Time: 0.0333333"]
    lines += [" ".join(f"{v:.6f}" for v in row) for row in cols]
    return "\n".join(lines) + "\n"


def test_a_still_root_hands_the_motion_to_its_child() -> None:
    plain = bvh.loads(write(), name="plain.bvh")
    bandai = bvh.loads(write(still_root=True, six=True), name="bandai.bvh")
    assert bandai.meta["dropped_still_roots"] == ["joint_Root"]
    assert bandai.skeleton.names == plain.skeleton.names and bandai.meta["units"] == "cm"
    a, _ = forward_kinematics(plain)
    b, _ = forward_kinematics(bandai)
    assert np.abs(a - b).max() < 1e-6
    assert np.ptp(bandai.root_positions[:, 2]) > 1.0  # the travel is kept (it was frozen at its mean)


def test_z_up_is_found_and_turned_y_up() -> None:
    m = bvh.loads(write(), name="y.bvh", scale=0.01)
    turn = R.about_axis(0, np.array(np.pi / 2))  # Y up -> Z up
    F = m.frame_count
    rot = m.rotations.copy()
    rot[:, 0] = R.qmul(np.broadcast_to(turn, (F, 4)), rot[:, 0])
    z_up = Motion(m.skeleton, m.fps, R.rotate(np.broadcast_to(turn, (F, 4)), m.root_positions), rot, "z")
    back = bvh.loads(bvh.dumps(z_up, decimals=7), name="z.bvh", scale=1.0)
    assert back.meta["up_axis"] == "+Z" and m.meta["up_axis"] == "+Y"
    a, _ = forward_kinematics(m)
    b, _ = forward_kinematics(back)
    assert np.abs(a - b).max() < 1e-5


def test_mixamo_names_map_and_face_forward() -> None:
    mix = {"Hips": "Hips", "Spine": "Spine", "Chest": "Spine1", "Neck": "Neck", "Head": "Head"}
    for s, side in (("L", "Left"), ("R", "Right")):
        mix.update({f"Shoulder_{s}": f"{side}Shoulder", f"UpperArm_{s}": f"{side}Arm",
                    f"LowerArm_{s}": f"{side}ForeArm", f"Hand_{s}": f"{side}Hand", f"UpperLeg_{s}": f"{side}UpLeg",
                    f"LowerLeg_{s}": f"{side}Leg", f"Foot_{s}": f"{side}Foot", f"Toes_{s}": f"{side}ToeBase"})
    m = bvh.loads(write(names={k: f"mixamorig:{v}" for k, v in mix.items()}), name="mixamo.bvh")
    parts = {p.name: p for p in map_body_parts(m.skeleton)}
    names = m.skeleton.names
    assert names[parts["left_thigh"].joint_a] == "mixamorig:LeftUpLeg"
    assert names[parts["right_hand"].joint_a] == "mixamorig:RightHand"
    assert names[parts["left_upper_arm"].joint_a] == "mixamorig:LeftArm"  # LeftShoulder is the clavicle
    sig = signals(bvh.loads(write(names={k: f"mixamorig:{v}" for k, v in mix.items()}), name="m.bvh", fps=60))
    # the body faces where it walks: +Z, floor heading -90 degrees
    assert abs(np.degrees(np.median(sig.trunk_heading)) + 90) < 25


def test_facing_from_the_motion_when_the_rest_pose_lies_down() -> None:
    """A rest pose with every bone along X (as Bandai Namco's): the face's forward comes from the walk."""
    m = bvh.loads(write(), name="w.bvh", scale=0.01, fps=60)
    parts = map_body_parts(m.skeleton)
    assert facing_calibration([m], parts) is None  # upright rest pose: the rest pose's forward
    # lay the rest pose down: turn every joint's frame by a fixed rotation, compensated in the motion
    turn = R.about_axis(2, np.array(-np.pi / 2))  # +Y onto +X
    sk = m.skeleton
    off = R.rotate(np.broadcast_to(turn, (sk.joint_count, 4)), np.asarray(sk.offsets))
    lying = type(sk)(sk.names, sk.parents, off, sk.rotation_orders, (), sk.root_position_order)
    inv = R.conjugate(turn)
    # local rotations T L T^-1 (the root: L T^-1) keep every joint where it was
    rot = R.qmul(R.qmul(np.broadcast_to(turn, m.rotations.shape), m.rotations),
                 np.broadcast_to(inv, m.rotations.shape))
    rot[:, 0] = R.qmul(m.rotations[:, 0], np.broadcast_to(inv, (m.frame_count, 4)))
    lm = Motion(lying, m.fps, m.root_positions, rot, "lying", dict(m.meta))
    a, _ = forward_kinematics(m)
    b, _ = forward_kinematics(lm)
    assert np.abs(a - b).max() < 1e-9  # the same motion, another rest pose
    want = signals(m).head_heading
    got = signals(lm).head_heading
    assert np.abs(got - want).max() < np.radians(15)


def test_takes_of_one_performer_merge() -> None:
    a = bvh.loads(write(), name="a.bvh")
    b = bvh.loads(write(end_site=7.0, seed=2), name="b.bvh")
    merged = merge_takes("lib", [a, b])
    assert merged[0].skeleton is merged[1].skeleton
    assert max(abs(v) for _, off in merged[0].skeleton.end_sites for v in off) == pytest.approx(0.07)
    c = bvh.loads(write(scale=1.1), name="c.bvh", scale=0.01)
    with pytest.raises(LibraryError, match="takes of different skeletons: the bone to"):
        merge_takes("lib", [a, c])


@pytest.mark.parametrize("old, new, message", [
    ("Frame Time: 0.0333333", "Frame Time: 100000", "too long for motion capture"),
    ("OFFSET 0.0 10.0 0.0", "OFFSET 0.0 1e298 0.0", "too large for a length"),
])
def test_range_checks_are_located_errors(old: str, new: str, message: str) -> None:
    text = write()
    line = next(k for k, s in enumerate(text.splitlines(), start=1) if s.strip() == old)
    with pytest.raises(MotionFileError, match=message) as err:
        bvh.loads(text.replace(old, new, 1), name="r.bvh")
    assert err.value.line == line


def test_huge_frame_values_are_located_errors() -> None:
    text = write()
    rows = text.splitlines()
    first = rows.index("Frame Time: 0.0333333") + 1
    values = rows[first + 3].split()
    values[4] = "1e300"  # a rotation of the root
    rows[first + 3] = " ".join(values)
    with pytest.raises(MotionFileError, match="too large for an angle") as err:
        bvh.loads("\n".join(rows) + "\n", name="r.bvh")
    assert err.value.line == first + 4


def test_limb_speed_rules_scale_with_the_capture_rate() -> None:
    assert rules_for(None) is RULES  # the generated sessions: no file, no rate, the rules as tuned
    for fps in (60.0, 120.0):  # a captured take at the rules' rate or above: speeds as tuned, captured limits on
        r = rules_for(fps)
        assert all(getattr(r, f) == getattr(RULES, f) for f in LIMB_SPEEDS)
        assert r.kick_flight == RULES.flight and r.run_is_walk and r.turn == CAPTURED_TURN
    assert capture_factor(30.0) == pytest.approx(0.87, abs=0.005)
    r30 = rules_for(30.0)
    assert r30.punch_speed == pytest.approx(RULES.punch_speed * capture_factor(30.0))
    assert r30.walk_snap == RULES.walk_snap and r30.parry_other == RULES.parry_other  # upper bounds stay
    assert r30.kick_lift == RULES.kick_lift  # lengths do not depend on the frame rate
