"""Issue 11 diagnosis: blows thrown / landed per minute per fighter over seeds and depths.

    nice -n 19 .venv/bin/python tests/diagnostics/issue11_fight.py tests/stories/diag/boxers-in-reach.story \
        --depths 3 --seeds 0-4 --length 6 [--gap 1.1] [--vs 2]

Thrown: chosen attack actions; landed: hit events with damage > 0 (not blocked, not a guard);
blocked: blows that met a guard.  With --vs D the second character gets depth D (the first the
depth of --depths) and the table says who won (more damage dealt than taken).  Not a test: a tool
kept for the next session (see /work/notes/issue11-diagnosis.md).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from runtime.commands.common import compile_story  # noqa: E402
from runtime.motion.libraries import load_libraries  # noqa: E402
from runtime.experiments.common import with_intelligence  # noqa: E402
from runtime.planner import plan_story  # noqa: E402


def seeds(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out += list(range(int(lo), int(hi or lo) + 1))
    return out


def with_gap(story, gap):  # type: ignore[no-untyped-def]
    a, b = story.characters[:2]
    dx, dy = b.start[0] - a.start[0], b.start[1] - a.start[1]
    n = math.hypot(dx, dy) or 1.0
    moved = dataclasses.replace(b, start=(a.start[0] + gap * dx / n, a.start[1] + gap * dy / n))
    return dataclasses.replace(story, characters=(a, moved, *story.characters[2:]))


def with_terms(story, sets):  # type: ignore[no-untyped-def]
    """Every phase's competitive (w_*, r_d ...) or cooperative (coop.w_*) terms overridden."""
    if not sets:
        return story
    comp = {k: float(v) for k, v in sets.items() if not k.startswith("coop.")}
    coop = {k[5:]: float(v) for k, v in sets.items() if k.startswith("coop.")}
    chars = tuple(dataclasses.replace(c, phases=tuple(dataclasses.replace(
        p, competitive=dataclasses.replace(p.competitive, **comp),
        cooperative=dataclasses.replace(p.cooperative, **coop)) for p in c.phases)) for c in story.characters)
    return dataclasses.replace(story, characters=chars)


SETS: dict = {}


def bout(story, libs, seed, depth, vs, length, gap):  # type: ignore[no-untyped-def]
    s = dataclasses.replace(with_terms(story, SETS), seed=seed, length=length or story.length)
    if gap is not None:
        s = with_gap(s, gap)
    a, b = (c.name for c in s.characters[:2])
    da, db = depth, vs if vs is not None else depth
    if vs is not None and seed % 2 == 1:  # as experiment intelligence: the deeper one second on odd seeds
        da, db = db, da
    s = with_intelligence(with_intelligence(s, a, da), b, db)
    t0 = time.perf_counter()
    tl = plan_story(s, libs, jobs=1)
    secs = time.perf_counter() - t0
    mins = s.length / 60.0
    row = {"seed": seed, "plan_s": round(secs, 1)}
    for ch in tl.characters[:2]:
        thrown = sum(1 for r in ch.actions if r.category == "attack" and not r.forced)
        landed = sum(1 for e in tl.events if e.kind == "hit" and e.who == ch.name and e.detail.damage > 0)
        blocked = sum(1 for e in tl.events if e.kind == "blocked" and e.who == ch.name)
        falls = tl.metrics.characters[ch.name].falls
        row[ch.name] = dict(thrown=thrown, landed=landed, blocked=blocked, falls=falls,
                            thrown_pm=round(thrown / mins, 1), landed_pm=round(landed / mins, 1),
                            dealt=tl.metrics.characters[ch.name].damage_dealt)
    deep = a if da >= db else b  # da, db: the depths
    ea, eb = row[a]["dealt"], row[b]["dealt"]
    row["winner"] = a if ea > eb else b if eb > ea else "draw"
    row["deeper_won"] = row["winner"] == deep
    row["deeper"] = deep
    reqs = tl.metrics.requirements
    if reqs:
        row["requirements_met"] = [r.met for r in reqs]
        row["falls_at"] = [round(e.time, 2) for e in tl.events if e.kind == "hit" and e.detail.response == "fall"]
    return row


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("story")
    ap.add_argument("--depths", default="3")
    ap.add_argument("--vs", type=int, default=None)
    ap.add_argument("--seeds", default="0-4")
    ap.add_argument("--length", type=float, default=None)
    ap.add_argument("--gap", type=float, default=None)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--set", action="append", default=[], help="override a weight of every phase: w_s=0, w_repeat=0, coop.w_a=1e5")
    args = ap.parse_args()
    SETS.update(kv.split("=", 1) for kv in args.set)
    story = compile_story(args.story, quiet=True)
    libs = load_libraries(c.library for c in story.characters)
    for depth in seeds(args.depths):
        rows = [bout(story, libs, sd, depth, args.vs, args.length, args.gap) for sd in seeds(args.seeds)]
        names = [c.name for c in story.characters[:2]]
        for r in rows:
            if args.json:
                print(json.dumps(r))
            else:
                cells = "  ".join(f"{n}: {r[n]['thrown']}t/{r[n]['landed']}l/{r[n]['blocked']}b/{r[n]['falls']}f" for n in names)
                extra = f"  req={r.get('requirements_met')} falls@{r.get('falls_at')}" if "requirements_met" in r else ""
                print(f"depth {depth}{'' if args.vs is None else f' vs {args.vs}'} seed {r['seed']}: {cells}  "
                      f"winner {r['winner']}  ({r['plan_s']} s){extra}", flush=True)
        mins = sum((args.length or story.length) for _ in rows) / 60.0
        for n in names:
            th = sum(r[n]["thrown"] for r in rows)
            la = sum(r[n]["landed"] for r in rows)
            print(f"  depth {depth} {n}: thrown {th / mins:.1f}/min, landed {la / mins:.1f}/min", flush=True)
        if args.vs is not None:
            wins = sum(1 for r in rows if r["deeper_won"])
            draws = sum(1 for r in rows if r["winner"] == "draw")
            print(f"  the deeper (depth {depth}, first of the cast on even seeds) won {wins}/{len(rows)}, draws {draws}", flush=True)


if __name__ == "__main__":
    main()
