"""Issue 10, "one source of poses": where do the timeline's joints and the BVH's rotations part?

    python -m tests.diagnostics.issue10_bvh_blend STORY OUT_DIR [--fix]

Plans STORY with ``runtime.planner.tracks.tick_poses`` wrapped: per tick it
compares the joints ``tick_poses`` builds (what the video and timeline.npz
show) with forward kinematics of the rotations and root it builds (what the
BVH gets), and sorts every tick into: steady (no blend), the cross-fade after a
chosen action (``BLEND_TICKS``), the blend in from Jakobsen's simulated
posture after a blow or collision (``RESPONSE_BLEND_TICKS``).  With ``--fix``
the joints and capsules are then rebuilt from that FK (the sketched fix), so
the written timeline can be measured with ``python -m tests.independent``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import runtime.planner.tracks as T
from runtime.motion import rotations as R
from runtime.motion.skeleton import fk
from runtime.planner import constants as K


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("story")
    ap.add_argument("out")
    ap.add_argument("--fix", action="store_true")
    args = ap.parse_args()
    stats: dict[str, dict] = {}
    orig = T.tick_poses

    def patched(a, end_tick):  # type: ignore[no-untyped-def]
        tp = orig(a, end_tick)
        lib = a.view.lib
        sk = lib.skeleton
        pos, glob = fk(sk, tp["root"], tp["rots"])           # world, from what the BVH gets
        shown = T.to_world(tp["joints"])                      # world, what the video shows
        err = np.linalg.norm(pos - shown, axis=-1)            # (ticks, J)
        n = err.shape[0]
        kind = np.zeros(n, int)                               # 0 steady, 1 blend, 2 simulated response
        for r in sorted(a.records, key=lambda r: r.start)[1:]:
            span = K.RESPONSE_BLEND_TICKS if r.sim is not None else K.BLEND_TICKS
            kind[max(r.start, 0):max(r.start, 0) + span] = 2 if r.sim is not None else 1
        vis = tp["visible"]
        per = err.max(axis=1)
        s = {}
        for k, label in enumerate(("steady", "blend after a chosen action", "blend from the simulated posture")):
            m = (kind == k) & vis
            s[label] = {"ticks": int(m.sum()), "ticks_over_1mm": int((per[m] > 1e-3).sum()),
                        "max_m": round(float(per[m].max()) if m.any() else 0.0, 5)}
        # the capsules from the same FK: a part's ends are its joints, or its joint and a tip in its frame
        caps = np.zeros_like(tp["caps"])
        for i, p in enumerate(lib.parts):
            caps[:, i, 0] = pos[:, p.joint_a]
            if p.tip is None:
                caps[:, i, 1] = pos[:, p.joint_b]
            else:
                caps[:, i, 1] = pos[:, p.joint_a] + R.rotate(glob[:, p.joint_a], np.broadcast_to(np.asarray(p.tip, float), (n, 3)))
        cap_err = np.linalg.norm(caps - T.to_world(tp["caps"]), axis=-1).max(axis=(1, 2))
        steady = (kind == 0) & vis
        s["capsules from FK vs stored, steady ticks (max m)"] = round(float(cap_err[steady].max()) if steady.any() else 0.0, 5)
        stats[a.name] = s
        if args.fix:
            def back(w):
                return np.stack([w[..., 0], -w[..., 2], w[..., 1]], axis=-1)  # world -> floor (x, y, h)
            tp["joints"] = back(pos)
            tp["caps"] = back(caps)
        return tp

    T.tick_poses = patched
    from runtime.commands.common import compile_story, write_plan
    from runtime.planner import plan_story

    story = compile_story(args.story, quiet=True)
    from runtime.motion.libraries import load_libraries
    libs = load_libraries(c.library for c in story.characters)
    t0 = time.perf_counter()
    tl = plan_story(story, libs, jobs=1)
    secs = time.perf_counter() - t0
    write_plan(tl, story, Path(args.out), timings={"planning_seconds": round(secs, 3)})
    print(json.dumps(stats, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
