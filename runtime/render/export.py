"""Exports for other tools: one BVH per character, the timeline, and a glTF binary (.glb) of the scene.

* ``CHARACTER.bvh``: the character's skeleton, root positions and local
  rotations at the timeline's frame rate, in metres (``runtime.motion.bvh``):
  for retargeting onto a rig (Blender, MotionBuilder, Maya).
* ``scene.glb``: every character as rigid capsules (one node per body part,
  animated translation and rotation), props as boxes, one animation at the
  timeline's frame rate: for looking at the blocking in any glTF viewer or
  bringing it into Blender, three.js or a game engine as reference.

glTF is written directly (JSON chunk + binary chunk, glTF 2.0): trimesh
exports static scenes only, and the format is small enough.
"""

from __future__ import annotations

import json
import os
import re
import struct
from pathlib import Path

import numpy as np

from runtime.motion import bvh
from runtime.motion.skeleton import Motion
from runtime.files import atomic_write_bytes
from runtime.timeline import CharacterTrack, Timeline

from .geometry import STEEL, tint, unit_box, unit_capsule


def safe_name(name: str) -> str:
    """A file name for a character: letters, digits, ``-`` and ``_`` kept, the rest ``_``."""
    return re.sub(r"[^A-Za-z0-9_-]+", "_", name).strip("_") or "character"


def character_motion(track: CharacterTrack, fps: float) -> Motion:
    sk = track.skeleton
    skeleton = bvh.skeleton_from_data(sk.names, sk.parents, sk.offsets, sk.rotation_orders, sk.end_sites)
    return Motion(skeleton, fps, np.asarray(track.root_positions, float), np.asarray(track.rotations, float), name=track.name)


def export_bvh(timeline: Timeline, out_dir: str | os.PathLike[str]) -> list[Path]:
    """``out_dir/NAME.bvh`` for every character that has a skeleton and rotations."""
    out = []
    for c in timeline.characters:
        if not c.skeleton.names or not len(c.root_positions) or c.rotations.shape[1:] != (len(c.skeleton.names), 4):
            continue
        path = Path(out_dir) / f"{safe_name(c.name)}.bvh"
        bvh.save(path, character_motion(c, timeline.fps))
        out.append(path)
    return out


# ---- glTF ---------------------------------------------------------------------


def _quat_y_to(d: np.ndarray) -> np.ndarray:
    """(n, 4) glTF quaternions (x, y, z, w) turning +Y onto the directions ``d`` (n, 3)."""
    n = np.linalg.norm(d, axis=1, keepdims=True)
    u = np.where(n > 1e-9, d / np.maximum(n, 1e-9), [[0.0, 1.0, 0.0]])
    w = 1.0 + u[:, 1]
    xyz = np.stack([u[:, 2], np.zeros(len(u)), -u[:, 0]], axis=1)  # cross((0,1,0), u)
    q = np.concatenate([xyz, w[:, None]], axis=1)
    flip = w < 1e-6
    q[flip] = [1.0, 0.0, 0.0, 0.0]  # half a turn about X
    return q / np.linalg.norm(q, axis=1, keepdims=True)


class _Builder:
    def __init__(self) -> None:
        self.blob = bytearray()
        self.views: list[dict] = []
        self.accessors: list[dict] = []

    def add(self, array: np.ndarray, kind: str, *, target: int | None = None, bounds: bool = False) -> int:
        data = np.ascontiguousarray(array)
        comp = 5126 if data.dtype == np.float32 else 5125
        while len(self.blob) % 4:
            self.blob.append(0)
        view: dict = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": data.nbytes}
        if target is not None:
            view["target"] = target
        self.blob += data.tobytes()
        self.views.append(view)
        acc: dict = {"bufferView": len(self.views) - 1, "componentType": comp,
                     "count": int(len(data)), "type": kind}
        if bounds:
            flat = data.reshape(len(data), -1)
            acc["min"] = [float(v) for v in flat.min(0)]
            acc["max"] = [float(v) for v in flat.max(0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1


def export_glb(timeline: Timeline, path: str | os.PathLike[str]) -> Path:
    """The scene as a .glb: rigid capsule characters and box props, animated."""
    b = _Builder()
    meshes: list[dict] = []
    materials: list[dict] = []
    nodes: list[dict] = []
    roots: list[int] = []
    channels: list[dict] = []
    samplers: list[dict] = []
    frames = timeline.frame_count
    times = b.add((np.arange(frames) / timeline.fps).astype(np.float32), "SCALAR", bounds=True)
    cap, box = unit_capsule(12, 4), unit_box()

    def material(colour: tuple[float, float, float], name: str) -> int:
        materials.append({"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": [*map(float, colour), 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.6}})
        return len(materials) - 1

    def mesh(positions: np.ndarray, normals: np.ndarray, indices: np.ndarray, mat: int, name: str) -> int:
        p = b.add(positions.astype(np.float32), "VEC3", target=34962, bounds=True)
        n = b.add(normals.astype(np.float32), "VEC3", target=34962)
        i = b.add(indices.astype(np.uint32).reshape(-1), "SCALAR", target=34963)
        meshes.append({"name": name, "primitives": [{"attributes": {"POSITION": p, "NORMAL": n}, "indices": i, "material": mat}]})
        return len(meshes) - 1

    def animate(node: int, path_name: str, values: np.ndarray, kind: str, step: bool = False) -> None:
        out = b.add(values.astype(np.float32), kind)
        samplers.append({"input": times, "output": out, "interpolation": "STEP" if step else "LINEAR"})
        channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path_name}})

    for c in timeline.characters:
        if not c.capsules.size:
            continue
        looks = {"body": (c.colour, "body"), "highlight": (tint(c.colour, 0.55), "highlight"), "sword": (STEEL, "blade")}
        made: dict[str, int] = {}

        def look(kind: str) -> int:  # materials made when first used: no unused objects in the file
            if kind not in made:
                colour, label = looks[kind]
                made[kind] = material(colour, f"{c.name} {label}")
            return made[kind]

        caps = np.asarray(c.capsules[:frames], float)
        visible = np.asarray(c.visible[:frames], bool) if len(c.visible) else np.ones(len(caps), bool)
        children = []
        for k, part in enumerate(c.part_names):
            r = float(c.part_radii[k])
            seg = caps[:, k, 1] - caps[:, k, 0]
            half = 0.5 * float(np.median(np.linalg.norm(seg[visible] if visible.any() else seg, axis=1)))
            pos = cap.positions.astype(float).copy()
            pos[:, 1] += np.sign(pos[:, 1]) * half / r
            mat = look("sword" if part == "sword" else "highlight" if part in c.highlight_parts else "body")
            m = mesh(pos * r, cap.normals, cap.indices, mat, f"{c.name} {part}")  # type: ignore[arg-type]
            centres, turns = (caps[:, k, 0] + caps[:, k, 1]) / 2, _quat_y_to(seg)
            # the first frame as the rest pose, for viewers that do not play the animation
            nodes.append({"name": f"{c.name}.{part}", "mesh": m, "translation": [float(v) for v in centres[0]],
                          "rotation": [float(v) for v in turns[0]]})
            node = len(nodes) - 1
            children.append(node)
            animate(node, "translation", centres, "VEC3")
            animate(node, "rotation", turns, "VEC4")
            if not visible.all():
                animate(node, "scale", np.repeat(visible[:, None].astype(float), 3, axis=1), "VEC3", step=True)
        nodes.append({"name": c.name, "children": children})
        roots.append(len(nodes) - 1)
    for p in timeline.props:
        if not len(p.centres):
            continue
        m = mesh(box.positions, box.normals, box.indices, material(p.colour, p.name), p.name)  # type: ignore[arg-type]
        cen = np.asarray(p.centres[:frames], float)
        where = np.stack([cen[:, 0], np.full(len(cen), p.size[2] / 2), -cen[:, 1]], 1)
        h = np.radians(np.asarray(p.headings[:frames], float)) / 2
        turn = np.stack([np.zeros_like(h), np.sin(h), np.zeros_like(h), np.cos(h)], 1)
        nodes.append({"name": p.name, "mesh": m, "scale": [float(p.size[0]), float(p.size[2]), float(p.size[1])],
                      "translation": [float(v) for v in where[0]], "rotation": [float(v) for v in turn[0]]})
        node = len(nodes) - 1
        roots.append(node)
        animate(node, "translation", where, "VEC3")
        animate(node, "rotation", turn, "VEC4")
    while len(b.blob) % 4:
        b.blob.append(0)
    doc: dict = {
        "asset": {"version": "2.0", "generator": "stagefight"},
        "scene": 0,
        "scenes": [{"name": timeline.title, "nodes": roots}],
        "nodes": nodes, "meshes": meshes, "materials": materials,
        "buffers": [{"byteLength": len(b.blob)}], "bufferViews": b.views, "accessors": b.accessors,
    }
    if channels and frames > 1:
        doc["animations"] = [{"name": "scene", "channels": channels, "samplers": samplers}]
    text = json.dumps(doc, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    body = bytes(b.blob)
    glb = (struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(body))
           + struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(body), 0x004E4942) + body)
    atomic_write_bytes(path, glb)
    return Path(path)
