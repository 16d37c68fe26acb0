"""Issue 11: how many of the story's directions the default plan keeps, judged from the plan's files alone.

    nice .venv/bin/python tests/diagnostics/issue11_directions.py tests/stories/directions/*.story \
        [--out /tmp/dirs] [--root /path/to/another/checkout] [--json]

Every story is planned as a user would (``stagefight plan STORY -o DIR --jobs 1``, the default depth
and seed) and measured by ``tests.independent`` (the timeline, ``story.json`` and the motion only:
a fall is a ``fall`` action, a knock-down by X needs X's hit on the victim at the fall's tick, a
timed check point is kept when reached at most 1 s late), never by the planner's own
``requirement_met`` events; the planner's claim is listed beside it.  Printed: one line per
direction (kind, kept, when, the planner's claim), per story kept/total, per kind and overall, and
blows thrown / landed a minute per fighter.  ``--root`` plans with another checkout of the project
(the same measurement of a baseline).  Not a test: a measuring tool (docs/results.md, issue 11).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.independent.directions import blows, directions  # noqa: E402
from tests.independent.load import load_scene  # noqa: E402


def kind_of(req: dict) -> str:
    """The direction kind a requirement stands for (the issue's list)."""
    tags = set(req["tags"])
    if req["kind"] != "must":
        return "must-not window"
    if "fall" in tags:
        if req.get("by"):
            return "placed knock-down" if req.get("at") else "knock-down by a named character"
        return "placed fall" if req.get("at") else "timed fall"
    if "catch" in tags:
        return "catch"
    return "timed action"


def plan(story: Path, out: Path, root: Path) -> float:
    """Plan ``story`` into ``out`` with the checkout ``root``; the wall time, seconds."""
    env = dict(os.environ, PYTHONPATH=str(root))
    if root != ROOT:
        env["STAGEFIGHT_CACHE"] = str(out.parent / ".cache-baseline")
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "runtime.cli", "plan", str(story.resolve()), "-o", str(out), "--jobs", "1"],
                   cwd=root, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("stories", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, default=Path("/tmp/issue11-directions"))
    ap.add_argument("--root", type=Path, default=ROOT, help="the checkout that plans (default: this one)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    kinds: dict[str, list[int]] = {}
    total = kept = 0
    rows = []
    for story in args.stories:
        out = args.out / story.stem
        wall = plan(story, out, args.root.resolve())
        scene = load_scene(out)
        m = {"directions": directions(scene), "blows": blows(scene)}
        d = m["directions"]
        lines = []
        for cp in d["checkpoints"]:
            k = "timed check point" if cp["time"] is not None else "check point"
            kinds.setdefault(k, [0, 0])
            kinds[k][0] += cp["kept"]
            kinds[k][1] += 1
            lines.append(f"  {k:32s} {cp['who']:12s} #{cp['index'] + 1} due {cp['time']}  "
                         f"{'KEPT  ' if cp['kept'] else 'missed'} late {cp['late_s']}  (planner: {cp['planner_kept']})")
        for r in d["requirements"]:
            k = kind_of(r)
            kinds.setdefault(k, [0, 0])
            kinds[k][0] += r["kept"]
            kinds[k][1] += 1
            lines.append(f"  {k:32s} {r['who']:12s} {'/'.join(r['tags'])} [{r['start']}, {r['end']}) by {r['by']}  "
                         f"{'KEPT  ' if r['kept'] else 'missed'} {r['when']} {'; '.join(r['why_not'])}  (planner: {r['planner_met']})")
        total += d["total"]
        kept += d["kept"]
        fights = {n: (b["thrown_per_min"], b["landed_per_min"]) for n, b in m["blows"].items()}
        rows.append({"story": str(story), "kept": d["kept"], "total": d["total"], "wall_s": round(wall, 1),
                     "blows": fights, "lines": lines})
        print(f"{story}: {d['kept']}/{d['total']} kept  ({wall:.1f} s)  blows/min thrown,landed: "
              + ", ".join(f"{n} {t:g},{got:g}" for n, (t, got) in fights.items()))
        print("\n".join(lines), flush=True)
    print("by kind:")
    for k, (a, n) in sorted(kinds.items()):
        print(f"  {k:32s} {a}/{n}")
    print(f"overall: {kept}/{total} kept ({100.0 * kept / max(total, 1):.0f} %)")
    if args.json:
        json.dump({"stories": rows, "kinds": kinds, "kept": kept, "total": total}, sys.stdout, indent=1)
        print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
