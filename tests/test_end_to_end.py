"""One story through every stage: compile, plan on the built-in library, render, export, load back."""

from __future__ import annotations

import html
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from runtime.motion import bvh

STORY = Path(__file__).resolve().parent / "stories" / "short.story"


@pytest.mark.slow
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

    import imageio.v3 as iio

    from .test_render import hue_pixels

    poster = iio.imread(out / "poster.png")
    assert hue_pixels(poster, 0) > 20 and hue_pixels(poster, 2) > 20  # RED and BLUE, in their colours

    # the planned report in a real browser: video decodes, plots load, tables filled
    from .test_render_report import HARNESS, chromium

    browser = chromium()
    (out / "harness.html").write_text(HARNESS)
    profile = tmp_path / "profile"
    profile.mkdir()
    cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           f"--user-data-dir={profile}", "--allow-file-access-from-files", "--virtual-time-budget=10000",
           "--dump-dom", (out / "harness.html").as_uri()]
    dom = subprocess.run(cmd, capture_output=True, text=True, timeout=90).stdout
    found = re.search(r'<pre id="result">([^<]*)</pre>', dom)
    assert found and found.group(1) != "pending", dom[-2000:]
    r = json.loads(html.unescape(found.group(1)))
    assert all(r["images"].values()), r
    assert r["tables"]["cast"] == 3 and r["tables"]["checkpoints"] >= 3 and r["tables"]["stats"] == 3
    assert r["video"]["error"] is None and r["video"]["duration"] == pytest.approx(2.0, abs=0.05)


@pytest.mark.slow
def test_watch_survives_a_bad_edit(tmp_path: Path) -> None:
    """A broken story prints its error in the usual form; the watch carries on, and --once says it failed (exit 2)."""
    story = tmp_path / "bad.story"
    story.write_text(STORY.read_text().replace("RED and BLUE fight.", "RED and BLUE figth."))
    run = subprocess.run([sys.executable, "-m", "runtime.cli", "watch", str(story), "-o", str(tmp_path / "out"),
                          "--once"], capture_output=True, text=True, timeout=300)
    assert run.returncode == 2
    assert 'bad.story:13:14: error: unknown verb "figth"' in run.stderr
    assert "Traceback" not in run.stderr
