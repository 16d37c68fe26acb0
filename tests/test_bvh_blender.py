"""Files we write import into Blender with the right bones, frames, frame rate and scale.

Runs Blender headless on tests/blender_import_bvh.py; skipped where Blender is
not installed (``apt-get install blender``; Debian's 3.4 is what we check).
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from runtime.motion import bvh
from runtime.motion.skeleton import Motion, forward_kinematics
from tests.test_bvh import random_motion, small_humanoid

BLENDER = shutil.which("blender")
SCRIPT = Path(__file__).with_name("blender_import_bvh.py")

pytestmark = pytest.mark.skipif(BLENDER is None, reason="Blender is not installed (apt-get install blender)")


def blender_import(path: Path, frames: list[int]) -> dict:
    out = path.with_suffix(".json")
    proc = subprocess.run(
        [str(BLENDER), "-b", "--factory-startup", "--python-exit-code", "1", "--python", str(SCRIPT), "--",
         str(path), str(out), *map(str, frames)],
        check=False, capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 0 and out.exists(), proc.stdout[-2000:] + proc.stderr[-2000:]
    return json.loads(out.read_text())


def check(motion: Motion, tmp_path: Path, frames: list[int]) -> float:
    """Write ``motion``, import it into Blender, compare; the largest joint error in metres."""
    path = tmp_path / f"{motion.name or 'motion'}.bvh"
    bvh.save(path, motion)
    got = blender_import(path, frames)
    assert got["result"] == ["FINISHED"]
    assert got["bones"] == motion.skeleton.joint_count
    assert got["bone_names"] == list(motion.skeleton.names)
    assert got["frames"] == motion.frame_count and got["frame_start"] == 1.0
    assert got["fps"] == pytest.approx(motion.fps, abs=1e-6)
    pos, _ = forward_kinematics(motion)
    worst = 0.0
    for f in frames:
        theirs = np.array([got["heads"][str(f)][n] for n in motion.skeleton.names])
        ours = np.stack([pos[f, :, 0], -pos[f, :, 2], pos[f, :, 1]], axis=-1)  # BVH Y-up -> Blender Z-up
        worst = max(worst, float(np.abs(theirs - ours).max()))
    assert worst < 1e-3, f"Blender puts a joint {worst * 1000:.2f} mm away from ours"
    back = bvh.load(path)  # and our own reader agrees
    assert back.frame_count == motion.frame_count and back.fps == motion.fps
    assert np.abs(forward_kinematics(back)[0] - pos).max() < 1e-4
    return worst


@pytest.mark.parametrize("fps", [60.0, 24.0])
def test_blender_imports_our_files(tmp_path: Path, fps: float) -> None:
    motion = random_motion(small_humanoid(), frames=40, fps=fps, seed=3)
    check(motion, tmp_path, [0, 17, 39])


def test_blender_imports_cmu_resampled(cmu_dir: Path, tmp_path: Path) -> None:
    motion = bvh.load(cmu_dir / "02_09_swordplay.bvh", fps=60)
    assert motion.frame_count == 517
    check(motion, tmp_path, [0, 250, 454, 516])
