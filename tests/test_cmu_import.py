"""Real motion capture (CMU subject 2) imported as libraries: it builds, and the cut is plausible."""

from __future__ import annotations

from pathlib import Path

from runtime.motion import bvh
from runtime.motion.analyzer import analyze
from runtime.motion.libraries import import_library, load_library
from runtime.motion.signals import signals
from runtime.motion.vocabulary import FORCED_ONLY

QUIET = lambda _m: None  # noqa: E731


def test_cmu_run_builds_a_library(cmu_dir: Path, tmp_path: Path) -> None:
    lib = import_library("cmu_run", [cmu_dir / "02_03_run.bvh"], cache_dir=tmp_path, progress=QUIET)
    assert lib.meta["vocabulary"] == "running"
    assert len(lib.actions) >= 1 and lib.skeleton.joint_count == 31
    assert {a.base for a in lib.actions} <= {"run", "walk", "sprint", "turn"}
    assert 1.5 < lib.top_speed < 4.0  # subject 2 jogs about 3.7 m in 1.45 s
    ends = {a.end_node for a in lib.actions}
    assert ends <= {a.start_node for a in lib.actions if a.base not in FORCED_ONLY}
    again = load_library("cmu_run", cache_dir=tmp_path, progress=QUIET)
    assert again.actions == lib.actions


def test_cmu_swordplay_is_cut_into_plausible_actions(cmu_dir: Path, tmp_path: Path) -> None:
    path = cmu_dir / "02_09_swordplay.bvh"
    motion = bvh.load(path, fps=60)
    assert abs(motion.duration - 8.6) < 0.1
    actions = analyze(motion, vocabulary="sword")
    assert actions[0].start == 1  # the file's first frame is a rest pose
    assert actions[-1].end == motion.frame_count
    lengths = [(a.end - a.start) / 60 for a in actions]
    assert len(actions) >= 4 and all(0.3 <= t <= 3.0 for t in lengths), lengths
    assert any(a.category == "attack" for a in actions)
    lib = import_library("cmu_sword", [path], cache_dir=tmp_path, progress=QUIET)
    own = [a for a in lib.actions if not a.source.startswith("sword:")]  # no reaction: six borrowed besides
    assert len(own) == len(actions) and lib.meta["borrowed"]["from"] == "sword"
    assert sum((a.frames - 1) / 60 for a in lib.actions) > 8.0


def test_cmu_signals(cmu_dir: Path) -> None:
    sig = signals(bvh.load(cmu_dir / "02_09_swordplay.bvh", fps=60))
    assert 0.9 < sig.size < 1.1 and 0.85 < sig.stand_height < 1.0
    assert sig.double_support[1:].mean() > 0.5
    assert sig.speed[1] < 1.0  # the rest pose's jump is not motion
