"""A small BVH reader of our own (no project code): hierarchy, channels, the motion table.

Enough for files that this project writes and for ordinary BVH: ROOT/JOINT
blocks with OFFSET and CHANNELS, End Site blocks, ``Frames:``, ``Frame Time:``,
then one row of numbers per frame.  Forward kinematics is
``geometry.chain_fk`` on the Euler angles by ``geometry.euler_matrix``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .geometry import chain_fk, euler_matrix


@dataclass
class BVH:
    names: list[str]
    parents: list[int]
    offsets: np.ndarray          # (J, 3)
    channels: list[list[str]]    # per joint, e.g. ["Xposition", ..., "Zrotation", ...]
    frame_time: float
    table: np.ndarray            # (F, total channels)

    @property
    def frames(self) -> int:
        return int(self.table.shape[0])

    def fk(self) -> np.ndarray:
        """World joint positions (F, J, 3)."""
        F, J = self.frames, len(self.names)
        local = np.zeros((F, J, 3, 3))
        root = np.zeros((F, 3))
        col = 0
        for j, ch in enumerate(self.channels):
            vals = self.table[:, col:col + len(ch)]
            col += len(ch)
            rot = [(c[0].upper(), vals[:, k]) for k, c in enumerate(ch) if c.lower().endswith("rotation")]
            pos = {c[0].upper(): vals[:, k] for k, c in enumerate(ch) if c.lower().endswith("position")}
            if rot:
                order = "".join(a for a, _ in rot)
                local[:, j] = euler_matrix(order, np.stack([v for _, v in rot], axis=-1))
            else:
                local[:, j] = np.eye(3)
            if self.parents[j] < 0:
                root = np.stack([pos.get(a, np.zeros(F)) for a in "XYZ"], axis=-1)
        return chain_fk(self.parents, self.offsets, root, local)


def parse(text: str) -> BVH:
    tokens = text.split()
    i = 0
    names: list[str] = []
    parents: list[int] = []
    offsets: list[list[float]] = []
    channels: list[list[str]] = []
    stack: list[int] = []       # joint index per open block (-1: an End Site)
    if tokens[i].upper() != "HIERARCHY":
        raise ValueError("not a BVH file (no HIERARCHY)")
    i += 1
    pending_parent = -1
    while i < len(tokens):
        tok = tokens[i]
        up = tok.upper()
        if up in ("ROOT", "JOINT"):
            names.append(tokens[i + 1])
            parents.append(next((s for s in reversed(stack) if s >= 0), -1) if stack else -1)
            offsets.append([0.0, 0.0, 0.0])
            channels.append([])
            pending_parent = len(names) - 1
            i += 2
        elif up == "END":  # End Site
            pending_parent = -1
            i += 2
        elif tok == "{":
            stack.append(pending_parent)
            i += 1
        elif tok == "}":
            stack.pop()
            i += 1
        elif up == "OFFSET":
            vals = [float(tokens[i + 1 + k]) for k in range(3)]
            if stack and stack[-1] >= 0:
                offsets[stack[-1]] = vals
            i += 4
        elif up == "CHANNELS":
            n = int(tokens[i + 1])
            channels[stack[-1]] = tokens[i + 2:i + 2 + n]
            i += 2 + n
        elif up == "MOTION":
            i += 1
            break
        else:
            raise ValueError(f"unexpected token {tok!r} in the hierarchy")
    # MOTION
    if tokens[i].rstrip(":").upper() != "FRAMES":
        raise ValueError("expected Frames:")
    frames = int(tokens[i + 1])
    i += 2
    if tokens[i].upper() != "FRAME" or tokens[i + 1].rstrip(":").upper() != "TIME":
        raise ValueError("expected Frame Time:")
    frame_time = float(tokens[i + 2])
    i += 3
    width = sum(len(c) for c in channels)
    data = np.array(tokens[i:i + frames * width], float)
    if data.size != frames * width:
        raise ValueError(f"the motion table has {data.size} numbers, expected {frames * width}")
    return BVH(names, parents, np.array(offsets, float).reshape(-1, 3), channels, frame_time,
               data.reshape(frames, width))


def load(path: str | Path) -> BVH:
    return parse(Path(path).read_text(encoding="utf-8"))
