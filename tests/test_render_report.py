"""runtime.render.report: the page's content, escaping, missing data, and a real browser opening it.

The browser test needs Debian's ``chromium`` (``apt-get install -y chromium``); without it the
test skips and says so.  It opens a small harness page that loads the report in an iframe
(file access between files allowed) and reports what loaded: the video's metadata (so the
H.264 decodes), every figure, and the tables.
"""

from __future__ import annotations

import dataclasses
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from runtime.errors import RenderUnavailable
from runtime.planner.solidity import solidity
from runtime.render import render_timeline
from runtime.render.report import ReportFiles, render_report
from runtime.render.sample import sample_story, sample_timeline
from runtime.timeline import Metrics, Timeline


def test_story_text_never_becomes_markup() -> None:
    tl = sample_timeline(0.5, 10.0, title="<script>alert('x')</script> & Co")
    tl.characters[0].name = "<b>HERO</b>"
    tl.scenes = (type(tl.scenes[0])("EXT. <img src=x onerror=alert(1)>", 0.0),)
    html = render_report(tl, ReportFiles(video="v.mp4"), story=None)
    assert "<script>" not in html and "<b>HERO" not in html and "<img src=x" not in html
    assert "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; Co" in html
    assert "&lt;b&gt;HERO&lt;/b&gt;" in html


def test_report_shows_cast_styles_checkpoints_and_metrics() -> None:
    tl = sample_timeline(4.0, 10.0)
    html = render_report(tl, ReportFiles(video="v.mp4", path_plot="paths.png", timings="timings.json"),
                         story=sample_story(tl))
    assert "outboxer, intelligence 2" in html and "brawler, intelligence 4" in html
    assert "missed" in html and "reached" in html  # check points both ways
    assert "must not" in html and "fall" in html
    assert "5120" in html  # nodes searched
    assert 'href="timings.json"' in html  # timings only there (issue 16: the same page for the same story)
    assert 'src="v.mp4"' in html and "http" not in html.replace("http-equiv", "")  # nothing from the network


def test_report_degrades_without_story_or_metrics() -> None:
    tl = sample_timeline(0.5, 10.0)
    tl.metrics = Metrics()
    tl.events = []
    for c in tl.characters:
        c.path = ()
    html = render_report(tl, ReportFiles(), story=None)
    assert "No compiled story" in html and "No check points" in html and "No requirements recorded" in html
    assert "No video was rendered" in html
    assert "Solid bodies" in html and "Not measured" in html  # no solidity: said so, not a clean bill
    assert html.count("—") > 10  # every missing number said so


def test_live_report_reloads_itself() -> None:
    html = render_report(sample_timeline(0.2, 10.0), ReportFiles(), live=True)
    assert '<meta http-equiv="refresh"' in html


HARNESS = """<!DOCTYPE html><html><body><pre id="result">pending</pre>
<iframe id="f" src="report.html" width="1200" height="900"></iframe>
<script>
const out = document.getElementById('result');
document.getElementById('f').addEventListener('load', () => {
  const d = document.getElementById('f').contentDocument;
  const v = d.getElementById('video');
  let done = false;
  function finish() {
    if (done) return; done = true;
    const r = {images: {}};
    for (const id of ['path-plot', 'action-plot', 'contact-sheet']) {
      const i = d.getElementById(id); r.images[id] = !!i && i.complete && i.naturalWidth > 0;
    }
    r.tables = {};
    for (const id of ['cast', 'checkpoints', 'requirements', 'stats', 'solidity']) {
      const t = d.getElementById(id); r.tables[id] = t ? t.rows.length : 0;
    }
    r.video = v ? {ready: v.readyState, duration: v.duration, width: v.videoWidth, error: v.error && v.error.code} : null;
    r.scripts = d.querySelectorAll('script').length;
    r.title = d.getElementById('title').textContent;
    const sol = d.getElementById('solidity-section');
    r.solidity = sol ? {level: sol.className, headline: d.getElementById('solidity-headline').textContent,
                        top: sol.getBoundingClientRect().top < d.getElementById('video-section').getBoundingClientRect().top} : null;
    out.textContent = JSON.stringify(r);
  }
  if (v && v.readyState < 1) {
    v.addEventListener('loadedmetadata', finish); v.addEventListener('error', finish); setTimeout(finish, 6000);
  } else finish();
});
</script></body></html>
"""


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    pytest.skip("headless Chromium is not installed (Debian: apt-get install -y chromium); the browser test needs it")


@pytest.mark.slow
def test_report_opens_in_a_browser(tmp_path: Path) -> None:
    browser = chromium()
    tl = sample_timeline(1.0, 10.0, title="Browser <script>test</script>")
    solid, _ = solidity(tl.characters, tl.props, tl.fps, tl.frame_count)
    tl.metrics = dataclasses.replace(tl.metrics, solidity=solid)
    try:
        render_timeline(tl, tmp_path / "out", size=(96, 54), jobs=1, progress=False, story=sample_story(tl), glb=False)
    except RenderUnavailable as e:
        pytest.skip(f"no offscreen OpenGL here: {e.format()}")
    (tmp_path / "out" / "harness.html").write_text(HARNESS)
    profile = tmp_path / "profile"
    profile.mkdir()
    cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           f"--user-data-dir={profile}", "--allow-file-access-from-files", "--virtual-time-budget=10000",
           "--dump-dom", (tmp_path / "out" / "harness.html").as_uri()]
    dom = subprocess.run(cmd, capture_output=True, text=True, timeout=90).stdout
    found = re.search(r'<pre id="result">([^<]*)</pre>', dom)
    assert found and found.group(1) != "pending", dom[-2000:]
    r = json.loads(found.group(1).replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", '"'))
    assert r["images"] == {"path-plot": True, "action-plot": True, "contact-sheet": True}
    assert r["tables"]["cast"] == 3 and r["tables"]["checkpoints"] == 7 and r["tables"]["stats"] == 3
    assert r["tables"]["requirements"] == 3 and r["tables"]["solidity"] == 5
    assert r["solidity"]["top"] and r["solidity"]["level"] == "level-ok"  # the sample's bodies keep apart
    assert "No body passes into another" in r["solidity"]["headline"]
    assert r["video"]["error"] is None and r["video"]["ready"] >= 1 and r["video"]["width"] == 96
    assert r["video"]["duration"] == pytest.approx(tl.length, abs=0.05)
    assert r["scripts"] == 0 and r["title"] == "Browser <script>test</script>"


def test_timeline_round_trip_keeps_what_the_report_needs(tmp_path: Path) -> None:
    tl = sample_timeline(0.5, 10.0)
    back = Timeline.load(tl.save(tmp_path)[0])
    assert render_report(back, ReportFiles()) == render_report(tl, ReportFiles())
    assert np.array_equal(back.characters[1].visible, tl.characters[1].visible)
