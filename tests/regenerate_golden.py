"""Rewrite the golden files from the stories, on purpose: ``make golden`` (then review ``git diff``).

Every story in ``stories/`` and ``tests/stories/`` has two golden files named
after it (``knockout.story``):

- ``tests/golden/knockout.json``: the compiled story; the golden tests compare
  the compiler's output with it byte for byte;
- ``tests/golden/plans/knockout.json``: a summary of the planned timeline of
  the story's first ``PLAN_SECONDS`` seconds with every character at depth
  ``PLAN_DEPTH`` (short and shallow so that planning every story stays a matter
  of seconds): each character's actions, event counts by kind, metrics
  rounded (``penetration_frames``: frames its body is more than 5 cm inside
  another's), check points and requirements, and the scene's solidity (frames
  of bodies through bodies and props, the deepest).  It changes whenever the planner or
  a motion library changes what the characters do; regenerate it then.

``python -m tests.regenerate_golden`` rewrites both; ``--compiled`` or
``--plans`` only one kind.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import sys
from collections import Counter
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden"
PLANS = GOLDEN / "plans"

PLAN_SECONDS = 3.0
"""Seconds of each story planned for its summary."""
PLAN_DEPTH = 2
"""Every character's tree depth for the summary (the stories' own go up to 5)."""


def story_files() -> list[Path]:
    """Every story with a golden file, in a fixed order."""
    return sorted((ROOT / "stories").glob("*.story")) + sorted((ROOT / "tests" / "stories").glob("*.story"))


def golden_path(story: Path) -> Path:
    return GOLDEN / f"{story.stem}.json"


def plan_path(story: Path) -> Path:
    return PLANS / f"{story.stem}.json"


def compiled_text(story: Path) -> str:
    from compiler.driver import compile_file
    from tests.catalogs import builtin_catalog

    return compile_file(story, catalog=builtin_catalog()).story.to_json()


def _r(x: float | None, digits: int = 4) -> float | None:
    return None if x is None else round(float(x), digits)


@functools.lru_cache(maxsize=None)
def planned(story: Path, seconds: float = PLAN_SECONDS, depth: int = PLAN_DEPTH) -> tuple[Any, dict[str, Any], float]:
    """The story's first ``seconds`` planned at ``depth`` (the timeline, its libraries and the length planned),
    once per process: the plan goldens and tests/test_bvh_matches_timeline.py plan the same prefix of every
    story, and whichever runs second reads the first's (treat both as read-only)."""
    from compiler.driver import compile_file
    from runtime.motion.libraries import load_library
    from runtime.planner import SearchLimits, plan_story
    from tests.catalogs import builtin_catalog

    compiled = compile_file(story, catalog=builtin_catalog()).story
    short = dataclasses.replace(compiled, length=min(compiled.length, seconds))
    libraries = {name: load_library(name) for name in sorted({c.library for c in short.characters})}
    return plan_story(short, libraries, limits=SearchLimits(depth=depth), jobs=1), libraries, short.length


def plan_summary(story: Path, *, seconds: float = PLAN_SECONDS, depth: int = PLAN_DEPTH) -> dict[str, Any]:
    """Plan the story's first ``seconds`` at ``depth`` and summarise the timeline (JSON-ready, rounded)."""
    tl, _, length = planned(story, seconds, depth)
    chars = {}
    for track in tl.characters:
        m = tl.metrics.characters[track.name]
        chars[track.name] = {
            "actions": [a.action + (" (forced)" if a.forced else "") + (" (cut)" if a.cut else "")
                        for a in track.actions],
            "damage_dealt": _r(m.damage_dealt), "damage_taken": _r(m.damage_taken),
            "hits_landed": m.hits_landed, "hits_taken": m.hits_taken, "blocked": m.blocked,
            "falls": m.falls, "decisions": m.decisions, "nodes": m.nodes,
            "actions_before_pruning": _r(m.actions_before_pruning, 2),
            "actions_after_pruning": _r(m.actions_after_pruning, 2),
            "penetration_frames": m.penetration_frames,
            "checkpoints": [{"index": i, "reached": _r(cp.reached, 3), "error_m": _r(cp.error, 3)}
                            for i, cp in enumerate(track.path)],
        }
    sol = tl.metrics.solidity
    solid = None if sol is None else {
        "frames_over_2cm": sol.frames_over_2cm, "frames_over_5cm": sol.frames_over_5cm,
        "deepest_m": _r(sol.deepest.depth_m if sol.deepest else None, 3),
        "prop_frames": sol.prop_frames, "prop_frames_over_5cm": sol.prop_frames_over_5cm,
        "deepest_in_prop_m": _r(sol.deepest_in_prop.depth_m if sol.deepest_in_prop else None, 3),
    }
    return {
        "story": story.name, "seconds": length, "depth": depth,
        "characters": chars, "solidity": solid,
        "events": dict(sorted(Counter(e.kind for e in tl.events).items())),
        "requirements": [{"who": r.who, "kind": r.kind, "tags": list(r.tags), "met": r.met}
                         for r in tl.metrics.requirements],
    }


def plan_text(story: Path) -> str:
    return json.dumps(plan_summary(story), indent=1, sort_keys=True, ensure_ascii=False) + "\n"


def _write(out: Path, text: str) -> None:
    changed = not out.exists() or out.read_text(encoding="utf-8") != text
    out.write_text(text, encoding="utf-8")
    print(f"{'wrote' if changed else 'same '} {out.relative_to(ROOT)}", flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.regenerate_golden", description=__doc__.splitlines()[0])
    only = parser.add_mutually_exclusive_group()
    only.add_argument("--compiled", action="store_true", help="only the compiled stories")
    only.add_argument("--plans", action="store_true", help="only the plan summaries")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    GOLDEN.mkdir(parents=True, exist_ok=True)
    PLANS.mkdir(parents=True, exist_ok=True)
    stems = [s.stem for s in story_files()]
    if len(stems) != len(set(stems)):
        print("two stories share a name; golden files are named after stories", file=sys.stderr)
        return 1
    for story in story_files():
        if not args.plans:
            _write(golden_path(story), compiled_text(story))
        if not args.compiled:
            _write(plan_path(story), plan_text(story))
    return 0


if __name__ == "__main__":
    sys.exit(main())
