"""``python -m tests.independent OUT_DIR [OUT_DIR...] [--json]``: a table per scene, or JSON."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from . import measure


def _fmt_deep(d: dict[str, Any] | None, keys: tuple[str, ...]) -> str:
    if not d:
        return "none"
    return f"{100 * d['depth_m']:.1f} cm ({', '.join(str(d[k]) for k in keys)}, {d['time']:.2f} s)"


def table(m: dict[str, Any]) -> str:
    L = []
    pen = m["interpenetration"]
    L.append(f"== {m['title']}  ({m['directory']}; {m['frames']} frames at {m['fps']:g} fps, {m['length']:g} s)")
    L.append(f"interpenetration: frames > 2 cm {pen['frames_over_2cm']}, > 5 cm {pen['frames_over_5cm']} "
             f"({100 * pen['share_over_5cm']:.1f} %); deepest "
             + _fmt_deep(pen["deepest"], ("a", "part_a", "b", "part_b")))
    L.append(f"  planner's own count per character (penetration_frames): {m['planner_penetration_frames']}; "
             f"ours (any part, any other character, > 5 cm): {pen['character_frames_over_5cm']}; "
             f"the old criterion (opponents, head/torso only, > 6 cm): {pen['planner_criterion_frames']}")
    sol = m.get("planner_solidity")
    if sol:
        dp = sol.get("deepest") or {}
        L.append(f"  planner's own solidity: > 2 cm {sol['frames_over_2cm']}, > 5 cm {sol['frames_over_5cm']}, deepest "
                 f"{100 * dp.get('depth_m', 0):.1f} cm; in prop {sol['prop_frames']} (> 5 cm {sol['prop_frames_over_5cm']})")
    for p in pen["pairs"][:8]:
        if p["frames_over_2cm"] == 0:
            continue
        L.append(f"  {p['a']:>14} - {p['b']:<14} {p['relation']:<9} >2cm {p['frames_over_2cm']:4d}  >5cm "
                 f"{p['frames_over_5cm']:4d} (outside contact {p['frames_over_5cm_outside_contact']:4d}; core "
                 f"{p['core_frames_over_5cm']}, limbs {p['limb_frames_over_5cm']})  deepest {100 * p['deepest_m']:.1f} cm "
                 f"{'/'.join(p['deepest_parts'])} at {p['deepest_time']:.2f} s")
    cd = m["contacts"]
    if cd["landed"]:
        L.append(f"contact: {cd['landed']} blows/catches landed, {cd['landed_deeper_than_3cm']} went deeper than 3 cm into the "
                 f"body (median depth at the event {100 * cd['median_depth_at_event_m']:.1f} cm, deepest within "
                 f"0.5 s after {100 * cd['max_depth_after_m']:.1f} cm)")
    st = m["strikes"]
    if st["landed"] or st["blocked"]:
        dp = st["deepest"]
        where = f" ({dp['who']}.{dp['striking_part']} in {dp['other']}.{dp['struck_part']}, {dp['deepest_time']:.2f} s)" if dp else ""
        L.append(f"strikes: {st['landed']} landed, {st['landed_deeper_than_3cm']} with the striking part deeper than 3 cm "
                 f"over the strike's remaining frames; deepest "
                 f"{100 * (st['deepest_m'] or 0):.1f} cm{where}; blocked {st['blocked']}, "
                 f"{st['blocked_deeper_than_3cm']} deeper than 3 cm (deepest {100 * (st['blocked_deepest_m'] or 0):.1f} cm)"
                 + (f"; {st['catches']} catches, hands at most {100 * st['catch_hold_gap_m']:.1f} cm off the body while "
                    "they close" if st["catches"] else ""))
    pr = m["props"]
    L.append(f"props: frames with a body inside {pr['frames_inside']}, > 5 cm {pr['frames_over_5cm']}; deepest "
             + _fmt_deep(pr["deepest"], ("who", "part", "prop")))
    for p in pr["props"]:
        L.append(f"  {p['prop']} ({'moving' if p['moving'] else 'standing'}): inside {p['frames_inside']} frames, "
                 f"> 5 cm {p['frames_over_5cm']}, spans {p['spans'][:4]}")
    L.append("BVH FK vs timeline joints (frames > 1 mm; worst):")
    for name, b in m["bvh"].items():
        for src in ("bvh", "rotations"):
            s = b[src]
            if s is None:
                L.append(f"  {name:<14} {src:<9} (no BVH file)")
                continue
            L.append(f"  {name:<14} {src:<9} {s['frames_over_1mm']:5d} frames, worst {100 * s['worst_m']:.2f} cm "
                     f"({s['worst_joint']}, frame {s['worst_frame']}, {s['worst_time']:.2f} s); {s['bursts']} bursts; "
                     f"in blend windows {s['bad_frames_in_blend_window']}, after hits {s['bad_frames_after_forced_response']}, "
                     f"elsewhere {s['bad_frames_elsewhere']}")
    L.append("blows (thrown / landed per minute; blocked; catches; falls):")
    for name, b in m["blows"].items():
        L.append(f"  {name:<14} {b['thrown']:3d} thrown ({b['thrown_per_min']:.1f}/min), {b['landed']:3d} landed "
                 f"({b['landed_per_min']:.1f}/min), {b['blocked']} blocked, grabs {b['grabs']}, catches {b['catches']}, "
                 f"falls at {b['falls']}")
    d = m["directions"]
    if d.get("total"):
        L.append(f"directions: kept {d['kept']} of {d['total']} (judged from the timeline); the planner claims "
                 f"{d['planner_claims_kept']}")
        for x in d["disagreements"][:10]:
            if "index" in x:
                L.append(f"  disagree: {x['who']} check point {x['index'] + 1} {tuple(x['position'])} due {x['time']}: "
                         f"ours reached {x['reached']} (kept {x['kept']}), planner reached {x['planner_reached']}")
            else:
                L.append(f"  disagree: {x['who']} {x['kind']} {' '.join(x['tags'])} (line {x['line']}): ours "
                         f"{x['kept']} {x['when']} {x['why_not']}, planner {x['planner_met']}")
    return "\n".join(L)


def markdown(results: list[dict[str, Any]]) -> str:
    """One row per scene: the baseline table of /work/notes/issue10-baseline.md."""
    L = ["| story | frames | >2 cm | >5 cm | deepest (parts, time) | in prop (>5 cm) | deepest in prop | BVH frames >1 mm | worst BVH | "
         "blows thrown/landed per min | directions kept: judge / planner |",
         "|---|---:|---:|---:|---|---:|---|---|---|---|---|"]
    for m in results:
        pen, pr = m["interpenetration"], m["props"]
        dp = pen["deepest"]
        deep = "-" if not dp else f"{100 * dp['depth_m']:.1f} cm {dp['a']}.{dp['part_a']} / {dp['b']}.{dp['part_b']}, {dp['time']:.2f} s"
        pd = pr["deepest"]
        pdeep = "-" if not pd else f"{100 * pd['depth_m']:.0f} cm {pd['who']}.{pd['part']} in {pd['prop']}, {pd['time']:.2f} s"
        bvh_frames, worst = [], None
        for name, b in m["bvh"].items():
            s = b["bvh"] or b["rotations"]
            bvh_frames.append(f"{name} {s['frames_over_1mm']}")
            if worst is None or s["worst_m"] > worst[0]:
                worst = (s["worst_m"], name, s["worst_joint"], s["worst_frame"])
        w = "-" if worst is None else f"{100 * worst[0]:.1f} cm {worst[1]}.{worst[2]} f{worst[3]}"
        if len(bvh_frames) > 3:
            counts = [int(x.rsplit(" ", 1)[1]) for x in bvh_frames]
            bvh_frames = [f"{len(counts)} characters {min(counts)}-{max(counts)} each"]
        bl = ", ".join(f"{n} {b['thrown_per_min']:g}/{b['landed_per_min']:g}" for n, b in m["blows"].items()
                       if b["thrown"] or b["landed"])
        grabs = [f"{n} {b['grabs']} grabs/{b['catches']} catches" for n, b in m["blows"].items() if b["grabs"]]
        bl = ", ".join(x for x in (bl, ", ".join(grabs)) if x)
        if len(m["blows"]) > 4:
            tot_t = sum(b["thrown"] for b in m["blows"].values())
            tot_l = sum(b["landed"] for b in m["blows"].values())
            per = m["length"] / 60 * len(m["blows"])
            bl = f"mean per fighter {tot_t / per:.1f}/{tot_l / per:.1f}"
            grabs = sum(b["grabs"] for b in m["blows"].values())
            if grabs:
                bl = f"chases: {grabs} grabs, {sum(b['catches'] for b in m['blows'].values())} catches"
        d = m["directions"]
        dirs = f"{d['kept']}/{d['total']} vs {d['planner_claims_kept']}/{d['total']}" if d.get("total") else "-"
        name = m["source"].rsplit("/", 1)[-1] if m.get("source") else m["title"]
        L.append(f"| {name} | {m['frames']} | {pen['frames_over_2cm']} | {pen['frames_over_5cm']} | {deep} | "
                 f"{pr['frames_inside']} ({pr['frames_over_5cm']}) | {pdeep} | {'; '.join(bvh_frames)} | {w} | {bl or '0'} | {dirs} |")
    return "\n".join(L)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.independent", description=__doc__)
    ap.add_argument("dirs", nargs="+", help="output folders of stagefight plan or render")
    ap.add_argument("--json", action="store_true", help="print JSON instead of tables")
    ap.add_argument("--markdown", action="store_true", help="print one markdown row per scene (a baseline table)")
    args = ap.parse_args(argv)
    results = [measure(d) for d in args.dirs]
    if args.markdown:
        print(markdown(results))
    elif args.json:
        json.dump(results if len(results) > 1 else results[0], sys.stdout, indent=1, sort_keys=True, default=float)
        print()
    else:
        print("\n\n".join(table(m) for m in results))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
