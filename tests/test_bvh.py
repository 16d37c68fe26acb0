"""BVH reading and writing: format features, real CMU files, the error table, units, resampling."""

from __future__ import annotations

import json
import random
from pathlib import Path

import numpy as np
import pytest

from runtime.cli import main
from runtime.errors import MotionFileError
from runtime.motion import bvh
from runtime.motion import rotations as R
from runtime.motion.skeleton import Motion, Skeleton, end_site_positions, fk, forward_kinematics

# ----------------------------------------------------------------------------- helpers


def _axis_matrix(axis: str, degrees: np.ndarray) -> np.ndarray:
    """(frames, 3, 3) rotation matrices about one axis, written out independently of rotations.py."""
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    rows = {
        "X": [[one, zero, zero], [zero, c, -s], [zero, s, c]],
        "Y": [[c, zero, s], [zero, one, zero], [-s, zero, c]],
        "Z": [[c, -s, zero], [s, c, zero], [zero, zero, one]],
    }[axis]
    return np.moveaxis(np.array(rows), [0, 1], [-2, -1])


def reference_fk(text: str) -> tuple[list[str], np.ndarray]:
    """Joint names and (frames, joints, 3) world positions of BVH text, in file units.

    A deliberately plain reader: rotation channels compose in file order
    (R = R_first R_second R_third), position channels replace the OFFSET.
    """
    words = text.replace("{", " { ").replace("}", " } ").split()
    names, parents, offsets, channels = [], [], [], []
    stack: list[int] = []
    i = 1  # past HIERARCHY
    in_end = False
    while words[i].upper() != "MOTION":
        w = words[i].upper()
        if w in ("ROOT", "JOINT"):
            k = words.index("{", i)
            names.append(" ".join(words[i + 1:k]))
            parents.append(stack[-1] if stack else -1)
            offsets.append(None)
            channels.append([])
            i = k
        elif w == "END":
            in_end = True
            i += 2
        elif w == "{":
            stack.append(len(names) - 1 if not in_end else -2)
            i += 1
        elif w == "}":
            stack.pop()
            in_end = False
            i += 1
        elif w == "OFFSET":
            if stack[-1] != -2:
                offsets[-1] = [float(v) for v in words[i + 1:i + 4]]
            i += 4
        elif w == "CHANNELS":
            n = int(words[i + 1])
            channels[-1] = words[i + 2:i + 2 + n]
            i += 2 + n
        else:
            raise AssertionError(words[i])
    lines = [ln for ln in text.splitlines()[[ln.strip().upper() for ln in text.splitlines()].index("MOTION") + 3:]
             if ln.strip()]
    data = np.array([[float(v) for v in ln.split()] for ln in lines])
    frames = len(data)
    world_r = np.zeros((frames, len(names), 3, 3))
    world_p = np.zeros((frames, len(names), 3))
    col = 0
    for j in range(len(names)):
        local_r = np.broadcast_to(np.eye(3), (frames, 3, 3)).copy()
        local_t = np.broadcast_to(np.array(offsets[j]), (frames, 3)).copy()
        for ch in channels[j]:
            axis = ch[0].upper()
            if ch.lower().endswith("rotation"):
                local_r = local_r @ _axis_matrix(axis, data[:, col])
            else:
                local_t[:, "XYZ".index(axis)] = data[:, col]
            col += 1
        p = parents[j]
        if p < 0:
            world_r[:, j], world_p[:, j] = local_r, local_t
        else:
            world_r[:, j] = world_r[:, p] @ local_r
            world_p[:, j] = world_p[:, p] + np.einsum("fij,fj->fi", world_r[:, p], local_t)
    return names, world_p


def random_motion(skeleton: Skeleton, frames: int = 20, fps: float = 30.0, seed: int = 0) -> Motion:
    rng = np.random.default_rng(seed)
    rot = R.normalize(np.array([1.0, 0, 0, 0]) + 0.4 * rng.normal(size=(frames, skeleton.joint_count, 4)))
    root = np.cumsum(rng.normal(scale=0.02, size=(frames, 3)), axis=0) + [0.0, 0.95, 0.0]
    return Motion(skeleton, fps, root, rot, "random")


def small_humanoid() -> Skeleton:
    names = ("Hips", "Spine", "Head", "LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot")
    parents = (-1, 0, 1, 0, 3, 4, 0, 6, 7)
    offsets = np.array([[0, 0, 0], [0, 0.25, 0], [0, 0.3, 0], [0.1, -0.05, 0], [0, -0.42, 0], [0, -0.42, 0],
                        [-0.1, -0.05, 0], [0, -0.42, 0], [0, -0.42, 0]], float)
    orders = ("ZYX", "XYZ", "YXZ", "ZXY", "XZY", "YZX", "ZYX", "ZYX", "ZYX")
    ends = ((2, (0.0, 0.15, 0.0)), (5, (0.0, -0.06, 0.14)), (8, (0.0, -0.06, 0.14)))
    return Skeleton(names, parents, offsets, orders, ends, "ZXY")


BASE = """HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
\tJOINT Spine
\t{
\t\tOFFSET 0 10 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 10 0
\t\t}
\t}
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 90 0 0 0 0 0 0 0
1 90 0 10 0 0 5 0 0
"""


def edit(line: int, new: str | None) -> str:
    """BASE with 1-based ``line`` replaced (``None`` deletes it)."""
    lines = BASE.splitlines()
    if new is None:
        del lines[line - 1]
    else:
        lines[line - 1] = new
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- reading features


FEATURES = {
    "channel orders and 6-channel joints below the root": """HIERARCHY
ROOT Root
{
  OFFSET 1 2 3
  CHANNELS 6 Zrotation Xposition Xrotation Zposition Yrotation Yposition
  JOINT Chest
  {
    OFFSET 0 20 0
    CHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation
    JOINT Arm
    {
      OFFSET 15 0 0
      CHANNELS 3 Yrotation Zrotation Xrotation
      End Site
      {
        OFFSET 25 0 0
      }
    }
  }
  JOINT Fixed
  {
    OFFSET 0 -5 5
    CHANNELS 0
    End Site
    {
      OFFSET 0 -40 0
    }
  }
  JOINT Hinge
  {
    OFFSET 0 -5 -5
    CHANNELS 1 Xrotation
    End Site
    {
      OFFSET 0 -40 0
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.04
-370 1 20 2 30 90 10 20 30 10 20 30 40 5 -7 12
-20 3 45 2 10 95 10 20 30 -60 20 -90 40 5 -7 -30
30 5 90 3 20 90 10 20 30 170 10 0 0 0 0 90
""",
    "mixamo names, tabs, CRLF, BOM, blank lines, spaced names": "\ufeffHIERARCHY\r\n"
    "ROOT mixamorig:Hips\r\n{\r\n\tOFFSET\t0\t95\t0\r\n\tCHANNELS 6 Xposition Yposition Zposition "
    "Zrotation Xrotation Yrotation\r\n\tJOINT mixamorig:Left Up Leg\r\n\t{\r\n\t\tOFFSET 9 -6 0\r\n"
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\r\n\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 -85 0\r\n"
    "\t\t}\r\n\t}\r\n}\r\nMOTION\r\nFrames:\t2\r\nFrame Time:\t0.0166667\r\n"
    "0 95 0 0 0 0 10 20 30\r\n\r\n1  96\t0 5 5 5 -10 -20 -30  \r\n\r\n\r\n",
    "a root with one position channel and a 2-channel joint": """HIERARCHY
ROOT Pelvis
{
	OFFSET 5 0 7
	CHANNELS 4 Yposition Yrotation Xrotation Zrotation
	JOINT Knee
	{
		OFFSET 0 -40 0
		CHANNELS 2 Zrotation Xrotation
		End Site
		{
			OFFSET 0 -40 0
		}
	}
}
MOTION
Frames: 2
Frame Time: 0.0333333
90 10 20 30 40 50
91 -10 -20 -30 -40 -50
""",
    "a root with rotation channels only": """HIERARCHY
ROOT Pelvis
{
	OFFSET 0 90 0
	CHANNELS 3 Yrotation Zrotation Xrotation
	JOINT Spine
	{
		OFFSET 0 40 0
		CHANNELS 3 Xrotation Yrotation Zrotation
		End Site
		{
			OFFSET 0 30 0
		}
	}
}
MOTION
Frames: 2
Frame Time: 0.0333333
10 20 30 40 50 60
-10 -20 -30 -40 -50 -60
""",
    "braces on the joint line, lower-case keywords and channels": """hierarchy
root Hips {
  offset 0 0 0
  channels 6 xposition yposition zposition zrotation yrotation xrotation
  joint Leg { offset 0 -0.45 0 channels 3 XROTATION YROTATION ZROTATION
    end site { offset 0 -0.45 0 }
  }
}
motion
frames: 1
frame time: 0.01
0 0.9 0 10 20 30 40 50 60
""",
}


@pytest.mark.parametrize("case", FEATURES)
def test_reading_matches_an_independent_reader(case: str) -> None:
    text = FEATURES[case]
    motion = bvh.loads(text, name=f"{case}.bvh", scale=1.0)
    names, expected = reference_fk(text.lstrip("\ufeff"))
    pos, _ = forward_kinematics(motion)
    assert motion.skeleton.names == tuple(names)
    assert pos.shape == expected.shape
    assert np.abs(pos - expected).max() < 1e-9


def test_channel_layout_is_kept() -> None:
    m = bvh.loads(FEATURES["channel orders and 6-channel joints below the root"], name="c.bvh", scale=1.0)
    sk = m.skeleton
    assert sk.rotation_orders == ("ZXY", "XZY", "YZX", "XYZ", "XYZ")
    assert sk.root_position_order == "XZY"
    assert [j for j, _ in sk.end_sites] == [2, 3, 4]
    assert np.allclose(sk.offsets[1], [10, 20, 30])  # the Chest's translations, constant: its offset
    assert "varying_translations" not in m.meta
    assert m.fps == 25.0


def test_varying_translations_below_the_root_are_reported() -> None:
    text = edit(9, "\t\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation")
    text = text.replace("0 90 0 0 0 0 0 0 0\n", "0 90 0 0 0 0 0 10 0 0 0 0\n").replace(
        "1 90 0 10 0 0 5 0 0\n", "1 90 0 10 0 0 0 12 0 5 0 0\n")
    m = bvh.loads(text, name="stretch.bvh", scale=0.01)
    assert np.allclose(m.skeleton.offsets[1], [0, 0.11, 0])
    assert m.meta["varying_translations"] == {"Spine": 0.01}


def test_names_with_spaces_and_duplicates() -> None:
    text = edit(6, "\tJOINT Bip01 L Thigh").replace("End Site", "JOINT Bip01 L Thigh", 1)
    m = bvh.loads(text, name="dup.bvh")
    assert m.skeleton.names == ("Hips", "Bip01 L Thigh", "Bip01 L Thigh_2")
    assert m.meta["renamed_joints"] == {"Bip01 L Thigh_2": "Bip01 L Thigh"}


# ----------------------------------------------------------------------------- writing and round trips


@pytest.mark.parametrize("case", FEATURES)
def test_features_round_trip_through_our_writer(case: str) -> None:
    first = bvh.loads(FEATURES[case], name="x.bvh", scale=1.0)
    text = bvh.dumps(first)
    again = bvh.loads(text, name="y.bvh", scale=1.0)
    p1, g1 = forward_kinematics(first)
    p2, g2 = forward_kinematics(again)
    assert again.skeleton.names == first.skeleton.names
    assert again.skeleton.rotation_orders == first.skeleton.rotation_orders
    assert again.skeleton.root_position_order == first.skeleton.root_position_order
    assert again.skeleton.end_sites == first.skeleton.end_sites
    assert np.abs(p2 - p1).max() < 2e-5
    e1 = end_site_positions(first.skeleton, p1, g1)
    e2 = end_site_positions(again.skeleton, p2, g2)
    assert np.abs(e2 - e1).max() < 1e-4
    assert bvh.dumps(again) == text  # the writer is a fixed point


def test_random_motion_round_trip(tmp_path: Path) -> None:
    m = random_motion(small_humanoid(), frames=50, fps=60.0)
    path = tmp_path / "walk.bvh"
    bvh.save(path, m)
    back = bvh.load(path)
    assert back.meta["units"] == "m" and back.meta["scale"] == 1.0
    assert back.fps == 60.0 and back.frame_count == 50 and back.name == "walk"
    assert back.skeleton.same_as(m.skeleton)
    assert back.skeleton.rotation_orders == m.skeleton.rotation_orders
    assert back.skeleton.root_position_order == "ZXY"
    p1, _ = forward_kinematics(m)
    p2, _ = forward_kinematics(back)
    assert np.abs(p2 - p1).max() < 1e-4
    dot = np.abs(np.sum(back.rotations * m.rotations, axis=-1))
    assert dot.min() > 1 - 1e-9


def test_written_angles_are_continuous_in_time() -> None:
    sk = Skeleton(("Root",), (-1,), np.zeros((1, 3)))
    angle = np.radians(np.arange(0, 720, 10.0))  # two full turns about +Y
    m = Motion(sk, 30.0, np.zeros((len(angle), 3)), R.yaw(angle)[:, None])
    rows = np.array([[float(v) for v in ln.split()] for ln in bvh.dumps(m).splitlines()[-len(angle):]])
    assert np.abs(np.diff(rows[:, 3:], axis=0)).max() < 10.0 + 1e-6
    back = bvh.loads(bvh.dumps(m), name="turn.bvh", scale=1.0)
    assert np.abs(np.abs(np.sum(back.rotations * m.rotations, -1)) - 1).max() < 1e-9


def test_write_in_centimetres() -> None:
    m = random_motion(small_humanoid(), frames=5)
    back = bvh.loads(bvh.dumps(m, scale=100.0), name="cm.bvh")
    assert back.meta["units"] == "cm"
    assert np.abs(forward_kinematics(back)[0] - forward_kinematics(m)[0]).max() < 1e-4


def test_writer_refuses_names_bvh_cannot_hold() -> None:
    sk = Skeleton(("Root", "Bad{name"), (-1, 0), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="cannot be written"):
        bvh.dumps(Motion(sk, 30.0, np.zeros((1, 3)), R.identity((1, 2))))


# ----------------------------------------------------------------------------- real CMU files


def test_cmu_run(cmu_dir: Path) -> None:
    m = bvh.load(cmu_dir / "02_03_run.bvh")
    assert (m.frame_count, m.fps, m.skeleton.joint_count) == (174, 120.0, 31)
    assert m.meta["units"] == "cmu" and m.meta["scale"] == pytest.approx(0.0254 / 0.45)
    assert m.meta["rest_pose_first_frame"] is True
    assert len(m.skeleton.end_sites) == 7
    pos, _ = forward_kinematics(m)
    assert 0.85 < pos[1:, 0, 1].mean() < 1.05  # the hips of a running adult, metres
    assert -0.05 < pos[1:, :, 1].min() < 0.05  # feet on the floor
    _, expected = reference_fk((cmu_dir / "02_03_run.bvh").read_text())
    assert np.abs(pos - expected * m.meta["scale"]).max() < 1e-9


def test_cmu_swordplay_unwrapped_hips(cmu_dir: Path) -> None:
    path = cmu_dir / "02_09_swordplay.bvh"
    m = bvh.load(path, fps=60)
    assert m.fps == 60.0 and m.frame_count == 517 and m.meta["resampled_from"] == 120.0
    raw = np.array([[float(v) for v in ln.split()[3:6]] for ln in path.read_text().splitlines()[-1034:]])
    assert raw.min() < -360  # the file really holds an unwrapped angle
    full = bvh.load(path)
    _, expected = reference_fk(path.read_text())
    assert np.abs(forward_kinematics(full)[0] - expected * full.meta["scale"]).max() < 1e-9
    # smooth through the gimbal-lock jump of the Euler angles near frame 908
    pos, _ = forward_kinematics(full)
    speed = np.linalg.norm(np.diff(pos[1:], axis=0), axis=-1).max() * 120
    assert speed < 15.0


def test_cmu_round_trip(cmu_dir: Path, tmp_path: Path) -> None:
    m = bvh.load(cmu_dir / "02_03_run.bvh", fps=60)
    bvh.save(tmp_path / "run60.bvh", m)
    back = bvh.load(tmp_path / "run60.bvh")
    assert back.meta["units"] == "m" and back.frame_count == m.frame_count and back.fps == 60.0
    assert np.abs(forward_kinematics(back)[0] - forward_kinematics(m)[0]).max() < 1e-4


# ----------------------------------------------------------------------------- errors


ERRORS = [
    ("", None, "the file is empty"),
    (" \n\t\n\n", None, "the file is empty"),
    (BASE.replace("HIERARCHY\n", ""), 1, "a BVH file starts with HIERARCHY, this one with 'ROOT'"),
    ("HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 0.1\n", 2, "no ROOT joint in the HIERARCHY section"),
    (edit(2, "JOINT Hips"), 2, "the hierarchy must start with ROOT, not JOINT"),
    (edit(2, "ROOT"), 2, "ROOT without a name"),
    ("\n".join(BASE.splitlines()[:15]) + "\n\n", 15, "no MOTION section: the file ends after the hierarchy (truncated?)"),
    ("\n".join(BASE.splitlines()[:9]), 9, ("joint 'Spine' (line 6) is never closed: a '}' is missing before MOTION "
     "or the end of the file")),
    (edit(14, None), 15, "joint 'Hips' (line 2) is never closed: a '}' is missing before MOTION or the end of the file"),
    (edit(15, "}\n}"), 16, "unbalanced '}': every joint is already closed here"),
    (edit(15, "}\nROOT Other\n{\n}"), 16, "a second ROOT: files with more than one skeleton are not supported"),
    (edit(8, "\t\tOFFSET 0 ten 0"), 8, "'ten' is not a number (OFFSET of joint 'Spine')"),
    (edit(8, None), 6, "joint 'Spine' has no OFFSET"),
    (edit(8, "\t\tOFFSETS 0 10 0"), 8, ("unexpected 'OFFSETS' in joint 'Spine'; expected OFFSET, CHANNELS, JOINT, "
     "End Site or '}'")),
    (edit(9, "\t\tCHANNELS 3 Zrotation Xrotation"), 9, ("CHANNELS says 3 but lists 2 channel names (then 'End'); "
     "channels are Xposition ... Zrotation")),
    (edit(9, "\t\tCHANNELS three Zrotation Xrotation Yrotation"), 9, ("the channel count 'three' is not a whole "
     "number (CHANNELS of joint 'Spine')")),
    (edit(9, "\t\tCHANNELS 3 Zrotation Xrotation Zrotation"), 9, ("channel Zrotation appears twice (CHANNELS of "
     "joint 'Spine')")),
    (edit(12, "\t\t\tOFFSET 0 10"), 13, "'}' is not a number (OFFSET of the End Site of joint 'Spine')"),
    (edit(17, "Frame count: 2"), 17, "expected 'Frames: <count>' after MOTION"),
    (edit(17, "Frames: two"), 17, "the frame count 'two' is not a whole number"),
    (edit(18, None), 18, "expected 'Frame Time: <seconds>' after the Frames line"),
    (edit(18, "Frame Time: fast"), 18, "the frame time 'fast' is not a number"),
    (edit(18, "Frame Time: 0"), 18, "the frame time must be a positive number of seconds, not '0'"),
    (edit(18, "Frame Time: 1e-320"), 18, ("a frame time of '1e-320' seconds is too short for motion capture "
                                          "(over 100,000 frames a second)")),
    (edit(20, "1 90 0 10 0 0 5 0"), 20, "this frame line has 8 values but the hierarchy has 9 channels"),
    (BASE[:-8] + "\n", 20, "this frame line has 5 values but the hierarchy has 9 channels"),
    (edit(19, "0 90 0 abc 0 0 0 0 0"), 19, "'abc' is not a number (value 4 of this frame)"),
    (edit(20, "1 90 0 10 0 0 5 0 nan"), 20, "'nan' is not a finite number (value 9 of this frame)"),
    (edit(17, "Frames: 3"), 17, "Frames: says 3 frames but the file has only 2 frame lines (the file is truncated?)"),
    (edit(17, "Frames: 1"), 17, "Frames: says 1 frame but the file has 2 frame lines"),
    ("\x89PNG\r\n\x1a\n\x7fjunk", 1, "a BVH file starts with HIERARCHY, this one with '?PNG'"),
    ("HIERARCHY\x00\x01\x02", None, "this is binary data, not a BVH text file"),
]


@pytest.mark.parametrize(("text", "line", "message"), ERRORS, ids=[e[2][:40] for e in ERRORS])
def test_broken_files_name_the_line_and_the_problem(text: str, line: int | None, message: str) -> None:
    with pytest.raises(MotionFileError) as info:
        bvh.loads(text, name="broken.bvh")
    where = "broken.bvh" if line is None else f"broken.bvh:{line}"
    assert info.value.message == f"{where}: {message}"
    assert info.value.line == line and info.value.path == "broken.bvh"


def test_broken_files_from_disk(tmp_path: Path) -> None:
    junk = tmp_path / "junk.bvh"
    junk.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(MotionFileError, match="binary data"):
        bvh.load(junk)
    with pytest.raises(MotionFileError, match="cannot read the file: No such file"):
        bvh.load(tmp_path / "missing.bvh")
    (tmp_path / "empty.bvh").write_bytes(b"")
    with pytest.raises(MotionFileError, match="empty.bvh: the file is empty"):
        bvh.load(tmp_path / "empty.bvh")
    cut = tmp_path / "cut.bvh"
    cut.write_text(BASE[: BASE.index("MOTION") + 20])
    with pytest.raises(MotionFileError, match=r"cut\.bvh:18: expected 'Frame Time"):
        bvh.load(cut)


def test_any_damage_gives_a_motion_or_a_motion_file_error() -> None:
    rng = random.Random(0)
    texts = [BASE, *FEATURES.values()]
    junk = ["{", "}", "\n", " ", "x", "0", "-", "ROOT", "JOINT a", "End Site", "MOTION", "Frames:", "nan", "1e999",
            "CHANNELS 6", "OFFSET", "\r", "\u00b2", "\t", "\ufeff"]
    outcomes = {"motion": 0, "error": 0}
    for _ in range(600):
        text = rng.choice(texts)
        for _ in range(rng.randint(1, 3)):
            i = rng.randrange(len(text) + 1)
            op = rng.random()
            if op < 0.4:
                text = text[:i] + text[i + rng.randint(1, 20):]
            elif op < 0.85:
                text = text[:i] + rng.choice(junk) + text[i:]
            else:
                text = text[:i]
        try:
            bvh.loads(text, name="damaged.bvh")
            outcomes["motion"] += 1
        except MotionFileError as exc:
            assert exc.message.startswith("damaged.bvh")
            outcomes["error"] += 1
    assert outcomes["error"] > 400 and outcomes["motion"] > 5


def test_deep_nesting_is_refused() -> None:
    text = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n" + "JOINT b\n{\nOFFSET 0 1 0\n" * 2000
    with pytest.raises(MotionFileError, match="deep.bvh:905: the hierarchy nests more than 300 joints deep"):
        bvh.loads(text, name="deep.bvh")


# ----------------------------------------------------------------------------- units and resampling


@pytest.mark.parametrize(("factor", "units"), [(1.0, "m"), (100.0, "cm"), (1 / 0.0254, "in"),
                                               (0.45 / 0.0254, "cmu"), (1000.0, "mm")])
def test_units_rule(factor: float, units: str) -> None:
    m = random_motion(small_humanoid(), frames=4)
    text = bvh.dumps(m, scale=factor, decimals=6)
    back = bvh.loads(text, name="u.bvh")
    assert back.meta["units"] == units
    assert back.meta["scale"] == pytest.approx(1 / factor, rel=1e-12 if units != "cmu" else 1e-9)
    assert np.abs(back.skeleton.offsets - m.skeleton.offsets).max() < 1e-5
    forced = bvh.loads(text, name="u.bvh", scale=2.0)
    assert forced.meta["units"] == "given" and forced.meta["scale"] == 2.0
    assert np.allclose(forced.skeleton.offsets, back.skeleton.offsets * factor * 2.0, atol=1e-5)


def test_units_rule_on_z_up_and_floor_rooted_skeletons() -> None:
    # legs along -Z (a Z-up export) in centimetres
    sk = Skeleton(("Hips", "Leg", "Foot", "Head"), (-1, 0, 1, 0), np.array([[0, 0, 0], [10, 0, -45], [0, 0, -45],
                                                                           [0, 0, 70]], float))
    assert bvh.units_factor(sk) == (0.01, "cm")
    # a root on the floor with the hips 0.9 m above it, metres
    sk = Skeleton(("Reference", "Hips", "Leg", "Head"), (-1, 0, 1, 1),
                  np.array([[0, 0, 0], [0, 0.9, 0], [0.1, -0.9, 0], [0, 0.8, 0]]))
    assert bvh.units_factor(sk) == (1.0, "m")
    assert bvh.units_factor(Skeleton(("Root",), (-1,), np.zeros((1, 3)))) == (1.0, "m")


def test_frame_time_snaps_to_whole_rates() -> None:
    assert bvh.loads(edit(18, "Frame Time: .0083333"), name="a").fps == 120.0
    assert bvh.loads(edit(18, "Frame Time: 0.0333667"), name="b").fps == pytest.approx(29.97, abs=1e-3)


def test_resampling_on_load() -> None:
    m = random_motion(small_humanoid(), frames=121, fps=120.0)
    text = bvh.dumps(m)
    full = bvh.loads(text, name="r.bvh")
    half = bvh.loads(text, name="r.bvh", fps=60)
    assert half.frame_count == 61 and half.fps == 60.0 and half.meta["resampled_from"] == 120.0
    assert np.allclose(half.rotations, full.rotations[::2]) and np.allclose(half.root_positions, full.root_positions[::2])
    other = bvh.loads(text, name="r.bvh", fps=50)
    assert other.frame_count == 51
    assert np.allclose(other.root_positions[-1], full.root_positions[-1])
    assert bvh.loads(text, name="r.bvh", fps=120).frame_count == 121


def test_rest_pose_first_frame_flag() -> None:
    m = random_motion(small_humanoid(), frames=30)
    smooth = R.slerp(m.rotations[:1], m.rotations[-1:], np.linspace(0, 1, 30)[:, None])
    rest = smooth.copy()
    rest[0] = R.identity((m.skeleton.joint_count,))
    for rot, flag in ((smooth, False), (rest, True)):
        text = bvh.dumps(Motion(m.skeleton, 30.0, m.root_positions, rot))
        assert bvh.loads(text, name="f").meta["rest_pose_first_frame"] is flag


@pytest.mark.parametrize("fps", [30.0, 60.0, 120.0])
def test_rest_pose_is_compared_with_the_next_second_at_any_frame_rate(fps: float) -> None:
    """A rest first frame, a held pose for a second and a half, then a fast turn: the turn is outside the
    one-second look-ahead whatever the frame rate (it was 120 frames: four seconds at 30 fps)."""
    sk = small_humanoid()
    n = int(3 * fps)
    rot = np.broadcast_to(R.about_axis(0, np.radians(100.0)), (n, sk.joint_count, 4)).copy()
    rot[0] = R.identity((sk.joint_count,))
    turn = int(1.5 * fps)
    rot[turn:] = R.qmul(R.about_axis(1, np.radians(40.0)), rot[turn:])  # a 40 degree step: 3 x 40 > 100
    text = bvh.dumps(Motion(sk, fps, np.zeros((n, 3)), rot))
    assert bvh.loads(text, name="f").meta["rest_pose_first_frame"] is True


def test_zero_frames() -> None:
    m = bvh.loads(edit(17, "Frames: 0").rsplit("\n", 3)[0] + "\n", name="z")
    assert m.frame_count == 0 and m.skeleton.joint_count == 2


def test_bench_bvh_writes_and_reads_a_long_file(capsys: pytest.CaptureFixture[str]) -> None:
    # the speed itself is measured by `stagefight bench bvh`, not asserted: a wall-clock limit fails
    # on a loaded machine
    assert main(["bench", "bvh", "--frames", "300", "--repeat", "1", "--json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert (row["frames"], row["joints"]) == (300, 31)
    assert row["read_seconds"] >= 0 and row["write_seconds"] >= 0 and row["megabytes"] > 0


def test_fk_of_loaded_motion_is_consistent() -> None:
    m = bvh.loads(BASE, name="b.bvh", scale=1.0)
    pos, _ = fk(m.skeleton, m.root_positions, m.rotations)
    _, expected = reference_fk(BASE)
    assert np.abs(pos - expected).max() < 1e-9
