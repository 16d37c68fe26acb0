"""OpenUSD export (runtime/render/usd.py), read back with pxr: skeletons, props, camera, bytes.

The joints are checked as a USD reader computes them (``UsdSkel.Cache`` and ``SkeletonQuery``, world
transforms through ``UsdGeom.XformCache``) against the timeline's ``joints`` at every frame: on the
sample timeline here (fast), and on a planned story through the ``plan`` and ``render`` commands
against ``timeline.npz`` as the command wrote it (slow).  Blender's import is tested when a Blender
built with USD is installed (Debian's 3.4 is built without it: that test then skips and says so), or
with ``STAGEFIGHT_BPY_PYTHON`` naming a Python that has ``bpy`` (``pip install bpy``: 4.2 has USD).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from runtime.cli import main
from runtime.errors import RuntimeFailure
from runtime.render import usd
from runtime.render.camera import YFOV, CameraPlanner
from runtime.render.sample import sample_timeline
from runtime.timeline import Timeline
from tests.imports import modules_loaded

pxr = pytest.importorskip("pxr", reason="the usd extra is not installed (pip install 'stagefight[usd]')")
from pxr import Usd, UsdGeom, UsdSkel  # noqa: E402  (after the skip: the usd extra)

ROOT = Path(__file__).resolve().parent.parent
STORY = ROOT / "tests" / "stories" / "short.story"
TOLERANCE = 1e-3
"""Metres: the skeleton's world joints and the timeline's, at every frame (the issue's 1 mm)."""


def world_joints(stage: Usd.Stage, character: str) -> np.ndarray:
    """(time codes, joints, 3) world joint positions of ``character``'s skeleton, as UsdSkel computes them."""
    skel = UsdSkel.Skeleton(stage.GetPrimAtPath(f"/Scene/Characters/{character}/Skeleton"))
    assert skel, f"no skeleton for {character}"
    query = UsdSkel.Cache().GetSkelQuery(skel)
    assert query.GetAnimQuery(), f"{character}: the skeleton has no animation bound"
    start, end = int(stage.GetStartTimeCode()), int(stage.GetEndTimeCode())
    xforms = UsdGeom.XformCache()
    out = []
    for t in range(start, end + 1):
        xforms.SetTime(Usd.TimeCode(t))
        out.append([list(m.ExtractTranslation()) for m in query.ComputeJointWorldTransforms(xforms)])
    return np.asarray(out, float)


def check_stage(path: Path, timeline: Timeline, joints: dict[str, np.ndarray]) -> float:
    """Everything the export promises, against ``timeline`` and its ``joints`` per character; the worst joint error."""
    stage = Usd.Stage.Open(str(path))
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.y
    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    assert stage.GetTimeCodesPerSecond() == timeline.fps and stage.GetFramesPerSecond() == timeline.fps
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode()) == (0, timeline.frame_count - 1)
    assert stage.GetDefaultPrim().GetPath() == "/Scene"
    worst = 0.0
    for c in timeline.characters:
        name = usd.identifier(c.name)
        root = stage.GetPrimAtPath(f"/Scene/Characters/{name}")
        assert root.IsA(UsdSkel.Root)
        skel = UsdSkel.Skeleton(root.GetChild("Skeleton"))
        assert list(skel.GetJointNamesAttr().Get()) == list(c.skeleton.names)
        assert len(skel.GetJointsAttr().Get()) == len(c.skeleton.names)
        got = world_joints(stage, name)
        assert got.shape == joints[c.name].shape
        err = float(np.linalg.norm(got - joints[c.name], axis=-1).max())
        assert err < TOLERANCE, f"{c.name}: a joint {err * 1000:.2f} mm from the timeline's"
        worst = max(worst, err)
        visible = np.asarray(c.visible, bool)
        shown = [UsdGeom.Imageable(root).ComputeVisibility(Usd.TimeCode(f)) != UsdGeom.Tokens.invisible
                 for f in range(timeline.frame_count)]
        assert shown == visible.tolist(), f"{c.name}: visible in other frames than on stage"
    for p in timeline.props:
        xf = UsdGeom.Xformable(stage.GetPrimAtPath(f"/Scene/Props/{usd.identifier(p.name)}"))
        box = UsdGeom.Mesh(xf.GetPrim().GetChild("Box"))
        assert len(box.GetPointsAttr().Get()) == 24 and len(box.GetFaceVertexCountsAttr().Get()) == 12
        for f in (0, timeline.frame_count // 2, timeline.frame_count - 1):
            m = np.array(UsdGeom.Xformable(box).ComputeLocalToWorldTransform(Usd.TimeCode(f))).T  # column vectors
            centre = m[:3, 3]
            want = np.array([p.centres[f, 0], p.size[2] / 2, -p.centres[f, 1]])
            assert np.abs(centre - want).max() < 1e-5
            sizes = np.linalg.norm(m[:3, :3], axis=0)
            assert np.abs(sizes - [p.size[0], p.size[2], p.size[1]]).max() < 1e-5
            h = np.radians(p.headings[f])  # the box's +X axis turned by the heading about +Y
            assert np.abs(m[:3, 0] / sizes[0] - [np.cos(h), 0.0, -np.sin(h)]).max() < 1e-5
    cam = UsdGeom.Camera(stage.GetPrimAtPath("/Scene/Camera"))
    gf = cam.GetCamera(Usd.TimeCode(0))
    assert gf.GetFieldOfView(gf.FOVVertical) == pytest.approx(np.degrees(YFOV), abs=1e-3)
    assert len(cam.GetPrim().GetAttribute("xformOp:transform").GetTimeSamples()) == timeline.frame_count
    return worst


def saved(timeline: Timeline, tmp: Path) -> Timeline:
    return Timeline.load(timeline.save(tmp)[0])


def test_sample_timeline_reads_back_joint_for_joint(tmp_path: Path) -> None:
    tl = saved(sample_timeline(seconds=2.0), tmp_path)
    tl.characters[1].visible[:12] = False  # enters late: invisible until then
    for fmt in usd.FORMATS:
        path = usd.export_usd(tl, tmp_path / f"scene.{fmt}")
        worst = check_stage(path, tl, {c.name: np.asarray(c.joints, float) for c in tl.characters})
        assert worst < 1e-5  # float32 rotations, the same FK: far inside the 1 mm
    camera = CameraPlanner(tl, 16 / 9).poses(np.arange(tl.frame_count))
    stage = Usd.Stage.Open(str(tmp_path / "scene.usdc"))
    op = stage.GetPrimAtPath("/Scene/Camera").GetAttribute("xformOp:transform")
    for f in (0, 30, tl.frame_count - 1):
        assert np.abs(np.array(op.Get(Usd.TimeCode(f))).T - camera[f]).max() < 1e-6


def test_same_timeline_same_bytes_wherever_and_whenever_written(tmp_path: Path) -> None:
    tl = saved(sample_timeline(seconds=1.0), tmp_path)
    (tmp_path / "a").mkdir()
    (tmp_path / "somewhere" / "else").mkdir(parents=True)
    for fmt in usd.FORMATS:
        a = usd.export_usd(tl, tmp_path / "a" / f"scene.{fmt}").read_bytes()
        b = usd.export_usd(tl, tmp_path / "somewhere" / "else" / f"scene.{fmt}").read_bytes()
        assert a == b, fmt
        assert b"somewhere" not in b and str(tmp_path).encode() not in b


def test_a_run_leaves_only_its_own_usd_file(tmp_path: Path) -> None:
    tl = saved(sample_timeline(seconds=0.5), tmp_path)
    assert usd.write_usd(tl, tmp_path, "usdc") == tmp_path / "scene.usdc"
    assert usd.write_usd(tl, tmp_path, "usda") == tmp_path / "scene.usda"
    assert not (tmp_path / "scene.usdc").exists()  # another run's, perhaps another plan's
    assert usd.write_usd(tl, tmp_path, None) is None
    assert not (tmp_path / "scene.usda").exists() and not (tmp_path / "scene.usdc").exists()
    assert not list(tmp_path.glob(".scene.*"))  # no temporary file left


def test_names_become_usd_identifiers() -> None:
    assert usd.identifier("crate 1") == "crate_1"
    assert usd.identifier("9LIVES") == "_9LIVES"
    assert usd.identifier("mixamorig:Hips") == "mixamorig_Hips"
    assert usd.joint_paths(("Hips", "a b", "a-b"), (-1, 0, 1)) == ["Hips", "Hips/a_b", "Hips/a_b/a_b_2"]


def test_the_format_a_command_writes(monkeypatch: pytest.MonkeyPatch) -> None:
    assert usd.choose_format(None, False) == ("usdc", None)
    assert usd.choose_format("usda", False) == ("usda", None)
    assert usd.choose_format(None, True) == (None, None)
    monkeypatch.setattr(usd, "available", lambda: False)
    fmt, note = usd.choose_format(None, False)
    assert fmt is None and note == ("note: scene.usdc not written: USD export needs usd-core, which comes with "
                                    "the usd extra: pip install 'stagefight[usd]'")
    with pytest.raises(RuntimeFailure, match=r"--usd usdc: .*pip install 'stagefight\[usd\]'"):
        usd.choose_format("usdc", False)
    assert usd.choose_format("usdc", True) == (None, None)


def test_asking_for_usd_without_the_extra_is_refused_before_any_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pxr", None)  # find_spec answers None: as if not installed
    out = tmp_path / "out"
    for command in ("plan", "render"):
        assert main([command, str(STORY), "-o", str(out), "--usd", "usda"]) == 2
        err = capsys.readouterr().err
        assert err == ("error: --usd usda: USD export needs usd-core, which comes with the usd extra: "
                       "pip install 'stagefight[usd]'\n")
        assert not out.exists()


def test_a_usd_file_where_a_folder_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "scene.usdc").mkdir()
    assert main(["plan", str(STORY), "-o", str(tmp_path)]) == 2
    assert "scene.usdc: is a folder" in capsys.readouterr().err


def test_only_writing_usd_imports_pxr() -> None:
    assert modules_loaded("from runtime.cli import build_parser, main; build_parser(); "
                          "main(['check', '-q', 'stories/knockout.story']); import runtime.render.pipeline",
                          ("pxr",)) == []


# ---- through the commands, on a planned story ----------------------------------------------------

def _npz_joints(out: Path, timeline: Timeline) -> dict[str, np.ndarray]:
    """Each character's joints straight from timeline.npz (``character{i}/joints``), as a user reads the file."""
    with np.load(out / "timeline.npz") as arrays:
        return {c.name: np.asarray(arrays[f"character{i}/joints"], float) for i, c in enumerate(timeline.characters)}


@pytest.mark.slow
def test_plan_writes_the_scene_and_render_writes_the_same(tmp_path: Path) -> None:
    from runtime.render import gl
    from runtime.errors import RenderUnavailable

    a, b = tmp_path / "a", tmp_path / "b"
    for out in (a, b):
        run = subprocess.run([sys.executable, "-m", "runtime.cli", "plan", str(STORY), "-o", str(out), "--jobs", "1"],
                             capture_output=True, text=True, timeout=600, cwd=ROOT)
        assert run.returncode == 0, run.stderr
        assert "scene.usdc" in run.stdout and "not written" not in run.stderr
    assert (a / "scene.usdc").read_bytes() == (b / "scene.usdc").read_bytes()
    timeline = Timeline.load(a / "timeline.json")
    worst = check_stage(a / "scene.usdc", timeline, _npz_joints(a, timeline))
    assert worst < TOLERANCE

    # the text form, and no stale binary left beside it
    run = subprocess.run([sys.executable, "-m", "runtime.cli", "plan", str(STORY), "-o", str(b), "--jobs", "1",
                          "--usd", "usda"], capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    assert (b / "scene.usda").read_text().startswith("#usda 1.0") and not (b / "scene.usdc").exists()
    check_stage(b / "scene.usda", timeline, _npz_joints(a, timeline))

    try:
        gl.choose_platform()
    except RenderUnavailable as e:
        pytest.skip(f"no offscreen OpenGL here for the render half: {e.format()}")
    run = subprocess.run([sys.executable, "-m", "runtime.cli", "render", "--from", str(a), "-o", str(tmp_path / "r"),
                          "-q", "--no-glb"], capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    # the default 960x540 render's camera is the plan's: the same stage, byte for byte
    assert (tmp_path / "r" / "scene.usdc").read_bytes() == (a / "scene.usdc").read_bytes()


@pytest.mark.slow
def test_without_the_extra_plan_still_works_and_says_so_once(tmp_path: Path) -> None:
    code = ("import sys; sys.modules['pxr'] = None; from runtime.cli import main; "
            f"sys.exit(main(['plan', {str(STORY)!r}, '-o', {str(tmp_path / 'out')!r}, '--jobs', '1', '--depth', '1']))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    assert run.stderr.count("not written") == 1
    assert run.stderr.strip().splitlines()[-1] == ("note: scene.usdc not written: USD export needs usd-core, which "
                                                   "comes with the usd extra: pip install 'stagefight[usd]'")
    assert (tmp_path / "out" / "timeline.json").exists() and not (tmp_path / "out" / "scene.usdc").exists()


# ---- Blender ----------------------------------------------------------------------------------------

BLENDER = shutil.which("blender")
BPY_PYTHON = os.environ.get("STAGEFIGHT_BPY_PYTHON")
"""A Python with Blender's ``bpy`` module (``pip install bpy``, Blender as a module: built with USD) to import
with instead of the ``blender`` command, whose Debian build has no USD."""
BLENDER_SCRIPT = """
import bpy, json, sys
args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
path, out, frames = args[0], args[1], [int(f) for f in args[2:]]
report = {"usd": bool(getattr(bpy.app.build_options, "usd", False)), "version": bpy.app.version_string}
if report["usd"]:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    report["result"] = sorted(bpy.ops.wm.usd_import(filepath=path))
    s = bpy.context.scene
    report["frames"] = [s.frame_start, s.frame_end]
    report["fps"] = s.render.fps / s.render.fps_base
    report["objects"] = sorted([o.name, o.type] for o in bpy.data.objects)
    arm = {o.parent.name if o.parent else o.name: o for o in bpy.data.objects if o.type == "ARMATURE"}
    report["bones"] = {k: [b.name for b in o.data.bones] for k, o in arm.items()}
    cam = bpy.data.objects.get("Camera")
    report["camera_angle_y"] = cam.data.angle_y if cam else None
    report["heads"], report["camera"] = {}, {}
    for f in frames:
        s.frame_set(f)
        report["heads"][str(f)] = {k: {b.name: list(o.matrix_world @ b.head) for b in o.pose.bones} for k, o in arm.items()}
        if cam:
            report["camera"][str(f)] = list(cam.evaluated_get(bpy.context.evaluated_depsgraph_get()).matrix_world.translation)
json.dump(report, open(out, "w"))
"""


@pytest.mark.slow
@pytest.mark.skipif(BLENDER is None and BPY_PYTHON is None,
                    reason="Blender is not installed (apt-get install blender; or STAGEFIGHT_BPY_PYTHON=a Python with bpy)")
def test_blender_imports_the_scene(tmp_path: Path) -> None:
    tl = saved(sample_timeline(seconds=2.0), tmp_path)
    path = usd.export_usd(tl, tmp_path / "scene.usdc")
    script, report = tmp_path / "import_usd.py", tmp_path / "report.json"
    script.write_text(BLENDER_SCRIPT)
    frames = [0, tl.frame_count // 2, tl.frame_count - 1]
    args = [str(path), str(report), *map(str, frames)]
    command = ([BPY_PYTHON, str(script), *args] if BPY_PYTHON else
               [str(BLENDER), "-b", "--factory-startup", "--python-exit-code", "1", "--python", str(script), "--", *args])
    proc = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0 and report.exists(), proc.stdout[-2000:] + proc.stderr[-2000:]
    got = json.loads(report.read_text())
    if not got["usd"]:
        pytest.skip(f"this Blender ({got['version']}) is built without USD (Debian's 3.4 is): "
                    "bpy.ops.wm.usd_import cannot run")
    assert got["result"] == ["FINISHED"]
    assert got["frames"] == [0, tl.frame_count - 1]  # (Blender keeps its own frame rate: not asserted)
    assert ["Camera", "CAMERA"] in got["objects"] and ["Box", "MESH"] in got["objects"]
    assert sorted(got["bones"]) == sorted(c.name for c in tl.characters)  # one armature under each character
    assert got["camera_angle_y"] == pytest.approx(YFOV, abs=1e-5)
    camera = CameraPlanner(tl, 16 / 9).poses(np.arange(tl.frame_count))[:, :3, 3]
    for c in tl.characters:
        assert got["bones"][c.name] == list(c.skeleton.names)
        for f in frames:
            theirs = np.array([got["heads"][str(f)][c.name][n] for n in c.skeleton.names])
            ours = np.asarray(c.joints[f], float)
            ours = np.stack([ours[:, 0], -ours[:, 2], ours[:, 1]], axis=-1)  # Y-up -> Blender's Z-up
            assert np.abs(theirs - ours).max() < TOLERANCE, f"{c.name} frame {f}: Blender puts a joint elsewhere"
    for f in frames:
        eye = camera[f]
        assert np.abs(np.array(got["camera"][str(f)]) - [eye[0], -eye[2], eye[1]]).max() < TOLERANCE, f"camera, frame {f}"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["knockout", "screenplay"])  # the stories with props
def test_planned_stories_with_props_read_back(tmp_path: Path, name: str) -> None:
    from tests.regenerate_golden import planned

    tl = planned(ROOT / "stories" / f"{name}.story").timeline  # the plan golden's: planned once per run
    tl = saved(tl, tmp_path)
    assert tl.props, f"{name} has no props"
    path = usd.export_usd(tl, tmp_path / "scene.usdc")
    assert check_stage(path, tl, {c.name: np.asarray(c.joints, float) for c in tl.characters}) < TOLERANCE
