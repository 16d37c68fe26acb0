"""Issue 11 diagnosis: what a fighter's game tree says at each decision.

    nice -n 19 .venv/bin/python tests/diagnostics/issue11_decision.py STORY --seed 0 --depth 3 --length 4 [--who LEFT] [--pv]

For every decision (of ``--who``, default all): the distance to the opponent, the root's candidate
attacks before pruning and which rule removed each (penetration, facing, range, logic), the
attacks kept, the best backed-up key (S_comp + S_coop for the decider) of an attack and of a
non-attack, and the chosen action.  ``--pv`` also prints the principal line below the best attack
and below the chosen action (each node: mover, action, S_comp, S_coop of the line), and the
edge-by-edge F_comp terms are left to the reader of evaluate.py.  Not a test: a tool for the next
session (see /work/notes/issue11-diagnosis.md).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from runtime.commands.common import compile_story  # noqa: E402
from runtime.motion.libraries import load_libraries  # noqa: E402
from runtime.experiments.common import with_intelligence  # noqa: E402
from runtime.planner import constants as K  # noqa: E402
from runtime.planner import scene as scene_mod  # noqa: E402
from runtime.planner import search as S  # noqa: E402
from runtime.planner.batch import root_batch  # noqa: E402
from runtime.planner.libview import ATTACK  # noqa: E402
from runtime.planner.pruning import rule_masks  # noqa: E402
from runtime.planner import plan_story  # noqa: E402

DETAIL = False
CAT = {0: "A", 1: "D", 2: "T", 3: "R"}


def name(view, a: int) -> str:  # type: ignore[no-untyped-def]
    return view.lib.actions[int(a)].name


def root_analysis(game, depth: int, pv: bool) -> dict:  # type: ignore[no-untyped-def]
    """Everything about the root: candidates, verdicts, kept children and their backed-up scores."""
    stats = S.SearchStats()
    root = root_batch(game)
    b = root
    ends = b.t0 + b.dur
    mover = int(np.argmin(ends, axis=1)[0])
    T = int(ends[0, mover])
    # the root's candidates before pruning (as expand() builds them)
    bb = b.take(np.arange(1))
    S.close_edge(game, bb, np.array([0]), mover, np.array([T]))
    view = game.players[mover].view
    act = bb.act[0, mover]
    node = view.start_node[act] if bb.dur[0, mover] == 0 else view.end_node[act]
    acts = view.out_actions(int(node))
    parent = np.zeros(acts.size, np.int64)
    cand = S.candidates(game, bb, parent, mover, acts, np.full(acts.size, T))
    m = rule_masks(game, cand, mover, np.full(acts.size, T), parent)
    is_att = view.category[acts] == ATTACK
    why = {}
    from runtime.planner.batch import pose2d
    from runtime.planner.geometry import wrap_angle
    te = T + cand.dur[:, mover]
    xe, ye, he = pose2d(cand, game.players, mover, te)
    o = game.players[mover].opponents[0] if game.players[mover].opponents else None
    detail = []
    for k in np.flatnonzero(is_att):
        fails = [r for r in ("facing", "range", "logic") if not m[r][k]]
        if m["penetration_depth"][k] > 0:
            fails.append("penetration")
        why[int(acts[k])] = fails
        if o is not None:
            ox, oy, _ = pose2d(cand, game.players, o, te)
            ang = abs(math.degrees(float(wrap_angle(np.arctan2(oy[k] - ye[k], ox[k] - xe[k]) - he[k]))))
            detail.append((name(view, acts[k]), round(float(view.action_range[acts[k]]), 2),
                           round(float(math.hypot(ox[k] - xe[k], oy[k] - ye[k])), 2), round(ang), fails))
    if DETAIL:
        for d_ in detail:
            print("        attack", d_)
    child, par, caction, _ = S.expand(game, b, stats)
    sc, so = S.evaluate(game, child, depth - 1, stats, K.FINE_PLIES - 1)
    key = sc + so
    out = dict(mover=mover, T=T, candidates=int(acts.size), attacks_before=int(is_att.sum()), why=why,
               kept=[(int(a), float(c), float(o), float(k)) for a, c, o, k in zip(caction, sc, so, key)])
    if pv:
        cat = view.category[caction]
        lines = {}
        for label, mask in (("best attack", cat == ATTACK), ("best other", cat != ATTACK)):
            if mask.any():
                i = int(np.flatnonzero(mask)[np.argmax(key[mask])])
                lines[label] = principal(game, child.take(np.array([i])), depth - 1, K.FINE_PLIES - 1)
        out["pv"] = lines
    return out


def principal(game, b, remaining: int, fine: int) -> list:  # type: ignore[no-untyped-def]
    """The line the backup rule follows below a one-row batch: (mover, action, S_comp, S_coop) per ply."""
    line = []
    while remaining > 0:
        stats = S.SearchStats()
        child, par, acts, mover = S.expand(game, b, stats, coarse=fine < 1)
        if child.n == 0:
            break
        sc, so = S.evaluate(game, child, remaining - 1, stats, fine - 1)
        mv = int(mover[0])
        side = game.players[mv].side
        key = sc + so if side > 0 else so - sc
        i = int(np.argmax(key))
        view = game.players[mv].view
        alts = sorted(zip(key, acts, sc, so), key=lambda r: -r[0])[:3]
        line.append((game.players[mv].name, name(view, acts[i]), round(float(sc[i]), 2), round(float(so[i]), 2),
                     int(child.t0[i, mv]),
                     [(name(view, a), round(float(c), 1)) for _, a, c, _ in alts]))
        b = child.take(np.array([i]))
        remaining -= 1
        fine -= 1
    sc, so = S.closure(game, b)
    line.append(("leaf", float(sc[0]), float(so[0])))
    return line


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("story")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--depth", type=int, default=3)
    ap.add_argument("--length", type=float, default=4.0)
    ap.add_argument("--who", default=None)
    ap.add_argument("--pv", action="store_true")
    ap.add_argument("--detail", action="store_true", help="every root attack: range, distance and angle at its end, rules failed")
    ap.add_argument("--max-dist", type=float, default=1.6, help="only decisions with the opponent nearer than this")
    args = ap.parse_args()
    global DETAIL
    DETAIL = args.detail
    story = compile_story(args.story, quiet=True)
    libs = load_libraries(c.library for c in story.characters)
    import dataclasses
    s = dataclasses.replace(story, seed=args.seed, length=args.length)
    for c in s.characters:
        s = with_intelligence(s, c.name, args.depth)

    orig = scene_mod.Simulation.choose

    def choose(self, a, t, due=None, predicted=None):  # type: ignore[no-untyped-def]
        act = orig(self, a, t, due, predicted)
        if args.who and a.name != args.who:
            return act
        game = scene_mod.build_game(a, t, self.actors, self.rules_of, self.standing, self.standing_heights)
        game.folded = self.limits.folded
        _x0, _y0 = game.root[0].x, game.root[0].y
        others = [(self.actors[p.name]) for p in game.players[1:]]
        ax, ay, _ = a.pose(t)
        d = min((math.dist((ax, ay), o.pose(t)[:2]) for o in others), default=math.inf)
        if d > args.max_dist:
            print(f"t={t / 60:5.2f} {a.name} d={d:.2f} -> {name(a.view, act)} (far)")
            return act
        depth = self.depth_of(a, t)
        r = root_analysis(game, depth, args.pv)
        view = a.view
        kept = r["kept"]
        att = [k for k in kept if view.category[k[0]] == ATTACK]
        non = [k for k in kept if view.category[k[0]] != ATTACK]
        ba = max(att, key=lambda k: k[3]) if att else None
        bn = max(non, key=lambda k: k[3]) if non else None
        pruned: dict[str, int] = {}
        for fails in r["why"].values():
            for f in fails or ["kept?"]:
                pruned[f] = pruned.get(f, 0) + 1
        print(f"t={t / 60:5.2f} {a.name} d={d:.2f} cands={r['candidates']} attacks={r['attacks_before']} "
              f"fail-by-rule={pruned} kept={len(kept)} kept_attacks={len(att)} -> {name(view, act)} ({CAT[int(view.category[act])]})")
        if ba:
            print(f"     best attack {name(view, ba[0])}: Sc={ba[1]:.1f} So={ba[2]:.1f} key={ba[3]:.1f}")
        if bn:
            print(f"     best other  {name(view, bn[0])}: Sc={bn[1]:.1f} So={bn[2]:.1f} key={bn[3]:.1f}")
        if args.pv:
            for label, line in r.get("pv", {}).items():
                print(f"     PV {label}:")
                for step in line:
                    print(f"        {step}")
        return act

    scene_mod.Simulation.choose = choose  # type: ignore[method-assign]
    plan_story(s, libs, jobs=1)


if __name__ == "__main__":
    main()
