"""One story through every stage: compile, plan on the built-in library, render, export, load back."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from runtime.motion import bvh

STORY = Path(__file__).resolve().parent / "stories" / "short.story"


def test_render_a_story_end_to_end(tmp_path: Path) -> None:
    from runtime.errors import RenderUnavailable
    from runtime.render import gl

    try:
        gl.choose_platform()  # probes the libraries only; the render itself runs in a child process
    except RenderUnavailable as e:
        if os.environ.get("STAGEFIGHT_REQUIRE_GL") == "1":
            raise
        pytest.skip(f"no offscreen OpenGL here: {e.format()}")
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "runtime.cli", "render", str(STORY), "-o", str(out),
                          "--size", "160x90", "-q", "--no-glb"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert "report:" in run.stdout and "check point 1" in run.stdout
    timeline = json.loads((out / "timeline.json").read_text())
    assert timeline["frame_count"] == 60 and timeline["fps"] == 30
    video = out / "short.mp4"
    assert video.stat().st_size > 1000
    for name in ("RED", "BLUE"):
        m = bvh.load(out / f"{name}.bvh")
        assert m.frame_count == 60 and abs(m.fps - 30) < 1e-6
        assert np.isfinite(m.root_positions).all()
    assert (out / "report.html").read_text().count("<table") >= 2
    assert json.loads((out / "timings.json").read_text())["planning_seconds"] >= 0
