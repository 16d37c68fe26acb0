"""Run inside Blender: import a BVH file and report what Blender made of it, as JSON.

    blender -b --factory-startup --python tests/blender_import_bvh.py -- IN.bvh OUT.json [FRAME ...]

Reports the armature's bone count, the imported frame range, the scene frame
rate the importer set from ``Frame Time``, and the world position of every
bone's head at each requested BVH frame (0-based data line), in Blender's
axes (+Z up; the importer maps BVH (x, y, z) to (x, -z, y)).

Blender 3.4's importer opens files with mode 'rU', which Python 3.11 rejects;
``open`` is wrapped to drop the 'U'.  Used by tests/test_bvh_blender.py.
"""

import builtins
import json
import sys

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
src, out, frames = args[0], args[1], [int(a) for a in args[2:]]

_open = builtins.open


def _open_without_u(file, mode="r", *a, **k):  # type: ignore[no-untyped-def]
    if isinstance(mode, str):
        mode = mode.replace("U", "")
    return _open(file, mode, *a, **k)


builtins.open = _open_without_u
try:
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    result = bpy.ops.import_anim.bvh(filepath=src, update_scene_fps=True, update_scene_duration=True)
finally:
    builtins.open = _open

scene = bpy.context.scene
arm = next(o for o in scene.objects if o.type == "ARMATURE")
action = arm.animation_data.action
start, end = action.frame_range
heads: dict[str, dict[str, list[float]]] = {}
for f in frames:
    scene.frame_set(1 + f)
    bpy.context.view_layer.update()
    heads[str(f)] = {pb.name: list(arm.matrix_world @ pb.head) for pb in arm.pose.bones}

with _open(out, "w") as fh:
    json.dump({
        "result": sorted(result),
        "bones": len(arm.data.bones),
        "bone_names": [b.name for b in arm.data.bones],
        "frame_start": start,
        "frame_end": end,
        "frames": round(end - start) + 1,
        "fps": scene.render.fps / scene.render.fps_base,
        "scene_fps": scene.render.fps,
        "fps_base": scene.render.fps_base,
        "heads": heads,
    }, fh)
