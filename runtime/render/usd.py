"""OpenUSD export: ``scene.usdc`` (or ``scene.usda``), the planned scene for a USD pipeline.

One stage, metres (``metersPerUnit`` 1), +Y up (as the BVH and glTF), one time code per timeline
frame at the story's frame rate (``timeCodesPerSecond`` = ``framesPerSecond`` = the timeline's fps,
time codes 0 to frames - 1):

* ``/Scene/Characters/NAME``: a ``SkelRoot`` holding a ``Skeleton`` (joint names, parents first;
  rest and bind transforms from the skeleton's offsets with no rotation) and a ``SkelAnimation``
  (every frame: the root's translation, every joint's local rotation; the other joints keep their
  offsets).  These are the stored float32 ``root_positions`` and ``rotations`` that the BVH is
  written from and the timeline's ``joints`` are computed from (docs/rendering.md, "One source of
  poses"), so the skeleton's world joints equal ``timeline.npz``'s within float32.  The character
  is ``invisible`` before it enters.
* ``/Scene/Props/NAME``: an ``Xform`` animated in translation and turn about +Y, with a ``Box``
  mesh scaled to the prop's size (the glTF's box: centred on the prop's floor point, resting on
  the floor) in the prop's colour.
* ``/Scene/Camera``: the video's camera (``CameraPlanner`` at every frame, for the aspect of the
  video; ``plan`` uses the default 960x540), its transform animated, its vertical field of view
  the renderer's.

Same timeline, same bytes: nothing in the file depends on the clock, the machine or the path.
pxr comes with the ``usd`` extra (``pip install 'stagefight[usd]'``): this is the only module that
imports it, and only inside ``export_usd``, after ``available()`` said it is there.
"""

from __future__ import annotations

import importlib.util
import os
import re
import tempfile
from pathlib import Path

import numpy as np

from runtime.errors import RuntimeFailure
from runtime.timeline import CharacterTrack, PropTrack, Timeline

from .camera import YFOV, CameraPlanner
from .geometry import unit_box

FORMATS = ("usdc", "usda")
"""``usdc``: USD's binary crate file, the default (compact, fast to load: what pipelines exchange);
``usda``: its text form, for reading and diffing."""
EXTRA_MISSING = "USD export needs usd-core, which comes with the usd extra: pip install 'stagefight[usd]'"
SKIPPED = "note: scene.usdc not written: " + EXTRA_MISSING
CAMERA_VERTICAL_APERTURE = 24.0
"""The film back's height, in USD's lens unit (a tenth of a scene unit, so Blender reads 2400 mm in
a metre stage): only its ratio to the focal length matters, which follows from it and the
renderer's ``YFOV``, so any value gives the same view.  24, 35 mm film's, ours."""
CAMERA_CLIPPING = (0.25, 400.0)
"""Metres, the renderer's near and far planes (runtime/render/gl.py)."""


def available() -> bool:
    """Whether pxr (usd-core) can be imported."""
    return importlib.util.find_spec("pxr") is not None


def file_name(fmt: str) -> str:
    return f"scene.{fmt}"


def choose_format(requested: str | None, skip: bool) -> tuple[str | None, str | None]:
    """What a command writes: ``(format or None, note to print once or None)``.

    ``--no-usd``: nothing, silently.  ``--usd FORMAT`` asked for: that, or a ``RuntimeFailure``
    (exit 2, before any work) naming the extra when pxr is missing.  Neither: ``usdc`` when pxr is
    there, else nothing and a one-line note saying so (plan and render still do everything else).
    """
    if skip:
        return None, None
    if not available():
        if requested is not None:
            raise RuntimeFailure(f"--usd {requested}: {EXTRA_MISSING}")
        return None, SKIPPED
    return requested or "usdc", None


def identifier(name: str) -> str:
    """A USD prim or joint name for ``name``: letters, digits and ``_``, not starting with a digit."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", name) or "_"
    return "_" + s if s[0].isdigit() else s


def _unique(names: list[str]) -> list[str]:
    seen: set[str] = set()
    out = []
    for n in names:
        m, k = n, 1
        while m in seen:
            k += 1
            m = f"{n}_{k}"
        seen.add(m)
        out.append(m)
    return out


def joint_paths(names: tuple[str, ...], parents: tuple[int, ...]) -> list[str]:
    """UsdSkel's joint tokens: each joint's path from the root (``Hips/Spine/Chest``), names made
    identifiers (and unique, among all joints: Blender names bones by the last element)."""
    ids = _unique([identifier(n) for n in names])
    paths: list[str] = []
    for j, p in enumerate(parents):
        paths.append(ids[j] if p < 0 else f"{paths[p]}/{ids[j]}")
    return paths


def write_usd(timeline: Timeline, out: Path, fmt: str | None, *, aspect: float = 16 / 9,
              camera_poses: np.ndarray | None = None) -> Path | None:
    """``out/scene.FMT`` (``fmt`` None: none), and an earlier run's file of the other format (or of
    both, when none is written) removed: it would be another plan's."""
    for other in FORMATS:
        if other != fmt and (out / file_name(other)).is_file():
            (out / file_name(other)).unlink()
    if fmt is None:
        return None
    return export_usd(timeline, out / file_name(fmt), aspect=aspect, camera_poses=camera_poses)


def export_usd(timeline: Timeline, path: str | os.PathLike[str], *, aspect: float = 16 / 9,
               camera_poses: np.ndarray | None = None) -> Path:
    """Write the stage to ``path`` (``.usdc`` or ``.usda``, by its suffix), atomically.

    ``camera_poses`` (frames, 4, 4) are the video's camera at every timeline frame when the caller
    has them; otherwise they are planned here for ``aspect``."""
    if not available():
        raise RuntimeFailure(EXTRA_MISSING)
    from pxr import Gf, Sdf, Usd, UsdGeom, UsdSkel, Vt  # the usd extra: checked just above

    path = Path(path)
    fmt = path.suffix.lstrip(".")
    if fmt not in FORMATS:
        raise ValueError(f"{path}: a USD export is .usdc or .usda")
    frames = max(int(timeline.frame_count), 1)
    layer = Sdf.Layer.CreateAnonymous(f"stagefight.{fmt}")
    stage = Usd.Stage.Open(layer)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    stage.SetTimeCodesPerSecond(float(timeline.fps))
    stage.SetFramesPerSecond(float(timeline.fps))
    stage.SetStartTimeCode(0.0)
    stage.SetEndTimeCode(float(frames - 1))
    layer.customLayerData = {"stagefight": {"title": timeline.title, "seed": int(timeline.seed),
                                            "source": Path(timeline.source).name if timeline.source else ""}}
    root = UsdGeom.Xform.Define(stage, "/Scene")
    stage.SetDefaultPrim(root.GetPrim())
    UsdGeom.Scope.Define(stage, "/Scene/Characters")
    UsdGeom.Scope.Define(stage, "/Scene/Props")
    times = [Usd.TimeCode(float(f)) for f in range(frames)]

    names = _unique([identifier(c.name) for c in timeline.characters])
    for c, name in zip(timeline.characters, names):
        if not c.skeleton.names or c.rotations.shape[1:] != (len(c.skeleton.names), 4) or not len(c.root_positions):
            continue
        _character(stage, f"/Scene/Characters/{name}", c, frames, times, Gf, Sdf, UsdGeom, UsdSkel, Vt)

    box = unit_box()
    prop_names = _unique([identifier(p.name) for p in timeline.props])
    for p, name in zip(timeline.props, prop_names):
        if len(p.centres):
            _prop(stage, f"/Scene/Props/{name}", p, frames, times, box, Gf, Sdf, UsdGeom, Vt)

    if camera_poses is None:
        camera_poses = CameraPlanner(timeline, aspect).poses(np.arange(frames))
    cam = UsdGeom.Camera.Define(stage, "/Scene/Camera")
    vertical = CAMERA_VERTICAL_APERTURE
    cam.CreateProjectionAttr(UsdGeom.Tokens.perspective)
    cam.CreateVerticalApertureAttr(vertical)
    cam.CreateHorizontalApertureAttr(float(vertical * aspect))
    cam.CreateFocalLengthAttr(float(vertical / 2 / np.tan(YFOV / 2)))
    cam.CreateClippingRangeAttr(Gf.Vec2f(*CAMERA_CLIPPING))
    op = cam.AddTransformOp()
    poses = np.asarray(camera_poses, float)
    with Sdf.ChangeBlock():
        for f, t in enumerate(times):
            # pyrender's pose is camera to world, looking down -Z with +Y up: USD's camera convention;
            # USD's matrices act on row vectors, so the pose goes in transposed
            op.Set(Gf.Matrix4d(poses[min(f, len(poses) - 1)].T.tolist()), t)

    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f".tmp.{fmt}", dir=path.parent)
    os.close(fd)
    try:
        if not layer.Export(tmp):
            raise RuntimeFailure(f"{path}: USD could not write the stage")
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _character(stage, where: str, c: CharacterTrack, frames: int, times: list, Gf, Sdf, UsdGeom, UsdSkel,  # type: ignore[no-untyped-def]
               Vt) -> None:
    """A SkelRoot with the character's Skeleton and SkelAnimation at ``where``."""
    sk = c.skeleton
    n = len(sk.names)
    skel_root = UsdSkel.Root.Define(stage, where)
    skeleton = UsdSkel.Skeleton.Define(stage, f"{where}/Skeleton")
    anim = UsdSkel.Animation.Define(stage, f"{where}/Animation")
    joints = joint_paths(sk.names, sk.parents)
    skeleton.CreateJointsAttr(joints)
    skeleton.CreateJointNamesAttr([str(s) for s in sk.names])
    offsets = np.asarray(sk.offsets, float).reshape(n, 3)
    rest, bind = [], []
    world = np.zeros((n, 3))
    for j, p in enumerate(sk.parents):
        world[j] = offsets[j] if p < 0 else world[p] + offsets[j]
        rest.append(Gf.Matrix4d().SetTranslate(Gf.Vec3d(*offsets[j].tolist())))
        bind.append(Gf.Matrix4d().SetTranslate(Gf.Vec3d(*world[j].tolist())))
    skeleton.CreateRestTransformsAttr(Vt.Matrix4dArray(rest))
    skeleton.CreateBindTransformsAttr(Vt.Matrix4dArray(bind))
    UsdSkel.BindingAPI.Apply(skeleton.GetPrim()).CreateAnimationSourceRel().SetTargets([anim.GetPath()])
    UsdSkel.BindingAPI.Apply(skel_root.GetPrim()).CreateSkeletonRel().SetTargets([skeleton.GetPath()])

    anim.CreateJointsAttr(joints)
    roots = np.asarray(c.root_positions, np.float32)
    rotations = np.asarray(c.rotations, np.float32)
    trans = np.broadcast_to(offsets.astype(np.float32), (frames, n, 3)).copy()
    trans[:, 0] = roots[np.minimum(np.arange(frames), len(roots) - 1)]
    quats = rotations[np.minimum(np.arange(frames), len(rotations) - 1)][:, :, [1, 2, 3, 0]]  # Gf.Quatf: x, y, z, w
    t_attr, r_attr, s_attr = anim.CreateTranslationsAttr(), anim.CreateRotationsAttr(), anim.CreateScalesAttr()
    ones = Vt.Vec3hArray.FromNumpy(np.ones((n, 3), np.float16))
    with Sdf.ChangeBlock():  # values only (no prims made): one change notice instead of one per sample
        for f, t in enumerate(times):
            t_attr.Set(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(trans[f])), t)
            r_attr.Set(Vt.QuatfArray.FromNumpy(np.ascontiguousarray(quats[f])), t)
            # scales too, at every frame: Blender's UsdSkel reader takes the three with the same samples
            s_attr.Set(ones, t)

    visible = np.asarray(c.visible, bool) if len(c.visible) else np.ones(frames, bool)
    if not visible[:frames].all():
        vis = UsdGeom.Imageable(skel_root.GetPrim()).CreateVisibilityAttr()
        last = None
        for f in range(frames):  # a token is held: only the changes
            v = bool(visible[min(f, len(visible) - 1)])
            if v != last:
                vis.Set(UsdGeom.Tokens.inherited if v else UsdGeom.Tokens.invisible, times[f])
                last = v
    UsdGeom.PrimvarsAPI(skel_root.GetPrim()).CreatePrimvar(
        "displayColor", Sdf.ValueTypeNames.Color3fArray, UsdGeom.Tokens.constant).Set(
        Vt.Vec3fArray([Gf.Vec3f(*map(float, c.colour))]))


def _prop(stage, where: str, p: PropTrack, frames: int, times: list, box, Gf, Sdf, UsdGeom, Vt) -> None:  # type: ignore[no-untyped-def]
    """An Xform moving as the prop, with its box as a mesh below it."""
    xf = UsdGeom.Xform.Define(stage, where)
    move, turn = xf.AddTranslateOp(), xf.AddRotateYOp()
    cen = np.asarray(p.centres, float)
    head = np.asarray(p.headings, float)
    with Sdf.ChangeBlock():
        for f, t in enumerate(times):
            k = min(f, len(cen) - 1)
            move.Set(Gf.Vec3d(float(cen[k, 0]), float(p.size[2]) / 2, float(-cen[k, 1])), t)
            turn.Set(float(head[min(f, len(head) - 1)]) if len(head) else 0.0, t)
    mesh = UsdGeom.Mesh.Define(stage, f"{where}/Box")
    mesh.AddScaleOp().Set(Gf.Vec3f(float(p.size[0]), float(p.size[2]), float(p.size[1])))
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(box.positions, np.float32)))
    tris = np.asarray(box.indices, np.int32)
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray([3] * len(tris)))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(np.ascontiguousarray(tris.reshape(-1))))
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    mesh.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(-0.5, -0.5, -0.5), Gf.Vec3f(0.5, 0.5, 0.5)]))
    mesh.CreateDisplayColorAttr(Vt.Vec3fArray([Gf.Vec3f(*map(float, p.colour))]))
