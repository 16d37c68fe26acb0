"""The file format of a compiled motion library: versioned npz + json, written atomically.

``save_library(lib, path, key=...)`` writes ``<path>.npz`` (the pooled
per-frame arrays) and ``<path>.json`` (the metadata: skeleton, body parts,
actions, combination table, measured top speed...; a ``summary`` for the
compiler's catalog; the npz's SHA-256; and the ``key`` the caller names the
library's inputs by, opaque here).  ``read_library(path, key=...)`` returns
``None`` for a file that is missing, of another format version, of another
key, or corrupt (bad json, npz not matching its checksum, arrays of the wrong
shape).  The npz is written first and the json last, so a half-written
library is never trusted.  Where libraries are kept and what their keys hash
is the cache's business (``runtime.motion.cache``).
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import zipfile
from pathlib import Path

import numpy as np

from runtime.files import atomic_write_bytes, atomic_write_text, npz_bytes

from .graph import to_networkx
from .library import ActionInfo, AttackInfo, BodyPart, DefenceInfo, MotionLibrary
from .skeleton import Skeleton

__all__ = ["FORMAT", "STORE_VERSION", "read_library", "read_summary", "save_library", "summary"]

FORMAT = "stagefight.library"
STORE_VERSION = 1
"""Bump when the stored layout changes; older files are rebuilt."""


# --------------------------------------------------------------------------- writing and reading


def _r(x: float) -> float:
    """Floats are stored exactly (json writes the shortest repr that reads back the same), so a library
    read from the cache equals the one just built."""
    return float(x)


def _action_json(a: ActionInfo) -> dict:
    d: dict = {"index": a.index, "name": a.name, "tags": list(a.tags), "category": a.category,
               "start_node": a.start_node, "end_node": a.end_node, "frames": a.frames,
               "displacement": [_r(a.displacement[0]), _r(a.displacement[1])], "turn": _r(a.turn), "source": a.source}
    if a.attack is not None:
        t = a.attack
        d["attack"] = {"striking_part": t.striking_part, "targets": list(t.targets), "directions": list(t.directions),
                       "active": list(t.active), "impact_speed": _r(t.impact_speed), "reach": _r(t.reach)}
    if a.defence is not None:
        d["defence"] = {"positions": list(a.defence.positions), "directions": list(a.defence.directions)}
    return d


def _action_from(d: dict) -> ActionInfo:
    att = d.get("attack")
    dfc = d.get("defence")
    return ActionInfo(
        index=int(d["index"]), name=str(d["name"]), tags=tuple(d["tags"]), category=str(d["category"]),
        start_node=int(d["start_node"]), end_node=int(d["end_node"]), frames=int(d["frames"]),
        displacement=(float(d["displacement"][0]), float(d["displacement"][1])), turn=float(d["turn"]),
        source=str(d.get("source", "")),
        attack=None if att is None else AttackInfo(att["striking_part"], tuple(att["targets"]), tuple(att["directions"]),
                                                  (int(att["active"][0]), int(att["active"][1])),
                                                  float(att["impact_speed"]), float(att["reach"])),
        defence=None if dfc is None else DefenceInfo(tuple(dfc["positions"]), tuple(dfc["directions"])),
    )


def summary(lib: MotionLibrary) -> dict:
    """What the compiler's catalog needs without reading the arrays: tags, categories, speed, counts."""
    tags = sorted({t for a in lib.actions for t in a.tags})
    cats = {a.base: a.category for a in lib.actions}
    return {"tags": tags, "categories": dict(sorted(cats.items())), "top_speed": _r(lib.top_speed),
            "actions": len(lib.actions), "vocabulary": lib.meta.get("vocabulary")}


def save_library(lib: MotionLibrary, path: str | os.PathLike[str], *, key: str = "") -> tuple[Path, Path]:
    """Write ``<path>.npz`` and ``<path>.json`` (``path`` without suffix) atomically, json last."""
    base = Path(path)
    arrays = {"offsets": lib.offsets.astype(np.int64), "root": lib.root, "capsules": lib.capsules,
              "joints": lib.joints, "rotations": lib.rotations, "root_height": lib.root_height}
    data = npz_bytes(arrays)
    npz, js = base.with_suffix(".npz"), base.with_suffix(".json")
    atomic_write_bytes(npz, data)
    sk = lib.skeleton
    doc = {
        "format": FORMAT, "version": STORE_VERSION, "key": key, "name": lib.name, "fps": lib.fps,
        "npz_sha256": hashlib.sha256(data).hexdigest(),
        "skeleton": {"names": list(sk.names), "parents": list(sk.parents),
                     "offsets": [[_r(v) for v in row] for row in np.asarray(sk.offsets)],
                     "rotation_orders": list(sk.rotation_orders),
                     "end_sites": [[j, [_r(v) for v in off]] for j, off in sk.end_sites],
                     "root_position_order": sk.root_position_order},
        "parts": [{"name": p.name, "joint_a": p.joint_a, "joint_b": p.joint_b, "radius": _r(p.radius),
                   "tip": None if p.tip is None else [_r(v) for v in p.tip]} for p in lib.parts],
        "actions": [_action_json(a) for a in lib.actions],
        "table": [[d, a, _r(s)] for (d, a), s in sorted(lib.table.items())],
        "top_speed": _r(lib.top_speed), "attack_range": _r(lib.attack_range), "defence_range": _r(lib.defence_range),
        "summary": summary(lib), "meta": lib.meta,
    }
    atomic_write_text(js, json.dumps(doc, sort_keys=True, indent=1, default=_jsonable) + "\n")
    return npz, js


def _jsonable(x: object) -> object:
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.floating,)):
        return float(x)
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, tuple):
        return list(x)
    raise TypeError(f"cannot store {type(x).__name__} in a library's json")


def read_summary(path: str | os.PathLike[str], *, key: str | None = None) -> dict | None:
    """The json's summary if the file is of this version (and ``key``), else None; the npz is not read."""
    try:
        doc = json.loads(Path(path).with_suffix(".json").read_text(encoding="utf-8"))
        if doc.get("format") != FORMAT or doc.get("version") != STORE_VERSION:
            return None
        if key is not None and doc.get("key") != key:
            return None
        return dict(doc["summary"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def read_library(path: str | os.PathLike[str], *, key: str | None = None) -> MotionLibrary | None:
    """The library at ``path`` (without suffix), or None when missing, stale (other ``key``) or corrupt."""
    base = Path(path)
    try:
        doc = json.loads(base.with_suffix(".json").read_text(encoding="utf-8"))
        if doc.get("format") != FORMAT or doc.get("version") != STORE_VERSION:
            return None
        if key is not None and doc.get("key") != key:
            return None
        data = base.with_suffix(".npz").read_bytes()
        if hashlib.sha256(data).hexdigest() != doc["npz_sha256"]:
            return None
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            arrays = {k: z[k] for k in ("offsets", "root", "capsules", "joints", "rotations", "root_height")}
        s = doc["skeleton"]
        sk = Skeleton(tuple(s["names"]), tuple(int(p) for p in s["parents"]), np.array(s["offsets"], float),
                      tuple(s["rotation_orders"]), tuple((int(j), tuple(off)) for j, off in s["end_sites"]),
                      s["root_position_order"])
        parts = tuple(BodyPart(p["name"], int(p["joint_a"]), int(p["joint_b"]), float(p["radius"]),
                               None if p["tip"] is None else tuple(p["tip"])) for p in doc["parts"])
        actions = tuple(_action_from(d) for d in doc["actions"])
        off = arrays["offsets"]
        rows = int(off[-1])
        J, P = sk.joint_count, len(parts)
        if (len(off) != len(actions) + 1 or arrays["root"].shape != (rows, 3)
                or arrays["capsules"].shape != (rows, P, 2, 3) or arrays["joints"].shape != (rows, J, 3)
                or arrays["rotations"].shape != (rows, J, 4) or arrays["root_height"].shape != (rows,)
                or any(int(off[a.index + 1] - off[a.index]) != a.frames for a in actions)):
            return None
        lib = MotionLibrary(doc["name"], float(doc["fps"]), sk, parts, actions, off, arrays["root"],
                            arrays["capsules"], arrays["joints"], arrays["rotations"], arrays["root_height"],
                            table={(int(d), int(a)): float(v) for d, a, v in doc["table"]},
                            top_speed=float(doc["top_speed"]), attack_range=float(doc["attack_range"]),
                            defence_range=float(doc["defence_range"]), meta=dict(doc.get("meta", {})))
        lib.graph = to_networkx(lib)
        return lib
    except (OSError, ValueError, KeyError, TypeError, IndexError, EOFError, zipfile.BadZipFile):
        return None
