"""An independent measurement of what ``stagefight plan``/``render`` write (issue 10).

It reads only the output folder (``timeline.json``, ``timeline.npz``,
``story.json``, ``NAME.bvh``) with json and numpy, and computes with its own
geometry (``geometry.py``: segment distances, boxes, rotations, forward
kinematics) and its own BVH reader: nothing from ``runtime.planner`` or
``runtime.render`` is imported, so the planner's and the renderer's numbers can
be checked against it.

    python -m tests.independent OUT_DIR [OUT_DIR...] [--json]

Per scene: the deepest interpenetration between any parts of any two
characters per frame (frames over 2 cm and 5 cm, the deepest with its parts,
characters and time), frames with a body inside a prop's box, the BVH's FK
against the timeline's joints, how deep each landed blow's striking part goes
into the body it hits over the strike's remaining frames (``strikes.py``),
blows thrown and landed per minute, falls, and each direction kept or not,
beside what the planner says of itself.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .bodies import contact_depths, interpenetration, props_inside
from .directions import blows, directions
from .kinematics import bvh_check
from .load import load_scene
from .strikes import strike_depths


def measure(directory: str | Path) -> dict[str, Any]:
    scene = load_scene(directory)
    pen = interpenetration(scene)
    pen.pop("per_frame_depth")
    planner_pen = {n: c.get("penetration_frames") for n, c in scene.metrics.get("characters", {}).items()}
    return {
        "directory": str(scene.directory), "title": scene.title, "source": scene.source,
        "frames": scene.frame_count, "fps": scene.fps, "length": scene.length,
        "characters": [c.name for c in scene.characters],
        "interpenetration": pen, "planner_penetration_frames": planner_pen,
        "planner_solidity": scene.metrics.get("solidity"),
        "contacts": contact_depths(scene),
        "strikes": strike_depths(scene),
        "props": props_inside(scene),
        "bvh": bvh_check(scene),
        "blows": blows(scene),
        "directions": directions(scene),
        "planning_seconds": scene.timings.get("planning_seconds"),
    }


__all__ = ["measure", "load_scene"]
