"""BVH files: ``load`` reads them as real files come, ``save`` writes files Blender imports.

Written files are in metres (Blender imports them at scale 1), one 6-channel
root (position then rotation in the skeleton's orders) and 3 rotation channels
per joint, End Sites kept, ``Frame Time`` from the motion's frame rate.
"""

from __future__ import annotations

import os

import numpy as np

from . import rotations as R
from .skeleton import Motion, Skeleton


def dumps(motion: Motion, *, decimals: int = 5) -> str:
    """The BVH text of a motion."""
    sk = motion.skeleton
    lines: list[str] = ["HIERARCHY"]
    ends: dict[int, list[tuple[float, float, float]]] = {}
    for j, off in sk.end_sites:
        ends.setdefault(j, []).append(off)
    fmt = f"{{:.{decimals}f}}"

    def num(v: float) -> str:
        s = fmt.format(v)
        return "0" + s[2:] if s.startswith("-0") and float(s) == 0 else s

    def write(j: int, depth: int) -> None:
        pad = "\t" * depth
        kind = "ROOT" if sk.parents[j] < 0 else "JOINT"
        lines.append(f"{pad}{kind} {sk.names[j]}")
        lines.append(f"{pad}{{")
        off = sk.offsets[j]
        lines.append(f"{pad}\tOFFSET {num(off[0])} {num(off[1])} {num(off[2])}")
        rot = " ".join(f"{c}rotation" for c in sk.rotation_orders[j])
        if kind == "ROOT":
            pos = " ".join(f"{c}position" for c in sk.root_position_order)
            lines.append(f"{pad}\tCHANNELS 6 {pos} {rot}")
        else:
            lines.append(f"{pad}\tCHANNELS 3 {rot}")
        for c in sk.children(j):
            write(c, depth + 1)
        for e in ends.get(j, []):
            lines.append(f"{pad}\tEnd Site")
            lines.append(f"{pad}\t{{")
            lines.append(f"{pad}\t\tOFFSET {num(e[0])} {num(e[1])} {num(e[2])}")
            lines.append(f"{pad}\t}}")
        lines.append(f"{pad}}}")

    write(0, 0)
    lines.append("MOTION")
    lines.append(f"Frames: {motion.frame_count}")
    lines.append(f"Frame Time: {1.0 / motion.fps:.7f}")
    axis = {"X": 0, "Y": 1, "Z": 2}
    pos_cols = motion.root_positions[:, [axis[c] for c in sk.root_position_order]]
    eulers = [R.to_euler(motion.rotations[:, j], sk.rotation_orders[j]) for j in range(sk.joint_count)]
    table = np.concatenate([pos_cols] + eulers, axis=1) if motion.frame_count else np.zeros((0, 3 + 3 * sk.joint_count))
    table = np.round(table, decimals)
    table[table == 0] = 0.0  # no "-0.00000"
    for row in table:
        lines.append(" ".join(fmt.format(v) for v in row))
    return "\n".join(lines) + "\n"


def save(path: str | os.PathLike[str], motion: Motion, *, decimals: int = 5) -> None:
    """Write ``motion`` to ``path`` atomically (temporary file, then rename)."""
    from runtime.timeline import atomic_write_text

    atomic_write_text(path, dumps(motion, decimals=decimals))


def skeleton_from_data(names, parents, offsets, rotation_orders, end_sites=()) -> Skeleton:  # type: ignore[no-untyped-def]
    """A ``Skeleton`` from the plain data a timeline stores."""
    return Skeleton(tuple(names), tuple(parents), np.asarray(offsets, float), tuple(rotation_orders),
                    tuple((int(j), tuple(float(v) for v in off)) for j, off in end_sites))
