"""`stagefight bench`: measurements of the stages on synthetic inputs.

``bench render``: frames per second; ``bench plan``: nodes per second and the
real-time factor; ``bench bvh``: seconds to write and read a long BVH file.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from . import options

KNOCKOUT_SECONDS = 10.0
"""Seconds of knockout.story planned (the table of docs/planner.md has always used its first 10 s)."""
SCENES = {
    "knockout": ("stories/knockout.story", KNOCKOUT_SECONDS),
    "duel": ("tests/stories/bench/duel.story", None),
    "crowd": ("tests/stories/bench/crowd.story", None),
}
"""The bench's scenes: story (from the repository's root) and seconds planned (None: all of it).
Knockout's fighters walk apart for much of it; the duel is two boxers in reach, where the trees are
widest (issue 14); the crowd is sixteen pairs, one component each, spread over the workers."""
CROWD_DEPTH = 2
"""The crowd's depth: sixteen pairs planned twice (one job, all cores) stay a matter of a minute."""

BVH_FRAMES = 10_000
"""Frames of the benchmark's BVH file: 83 s at 120 fps, a long motion-capture take."""
BVH_JOINTS = 31
"""Joints of its skeleton, as many as a CMU skeleton."""
BVH_DECIMALS = 4
"""Decimals written per channel (as motion-capture exports usually have)."""


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("bench", help="measure the stages on synthetic inputs")
    stages = p.add_subparsers(dest="stage", metavar="STAGE")
    r = stages.add_parser("render", help="frames per second of the renderer for 2 and 40 characters",
                          description="Renders synthetic timelines (walking, jabbing capsule figures) to an MP4 "
                                      "in a temporary folder and reports the speed, start-up excluded.")
    r.add_argument("--characters", type=options.count, nargs="+", default=[2, 40], metavar="N")
    r.add_argument("--sizes", nargs="+", default=["960x540"], metavar="WxH")
    r.add_argument("--jobs", type=options.jobs, nargs="+", default=[1], metavar="N", help="worker processes to compare")
    r.add_argument("--frames", type=options.count, default=90, metavar="N", help="frames per measurement (default 90)")
    r.add_argument("--repeat", type=options.count, default=1, metavar="N",
                   help="measure N times and keep the fastest (robust to other load on the machine)")
    r.add_argument("--no-video", action="store_true", help="draw frames only, no H.264 encoding")
    r.add_argument("--json", action="store_true", help="print the results as JSON")
    r.set_defaults(run=run_render)
    pl = stages.add_parser("plan", help="nodes per second, the real-time factor and peak memory of planning",
                           description="Plans the bench's scenes with every character at each depth and reports "
                                       "nodes evaluated per second (of wall and of CPU time), planning seconds per "
                                       "second of animation and the peak memory: knockout (stories/knockout.story, "
                                       f"first {KNOCKOUT_SECONDS:g} s), duel (two boxers in reach, "
                                       "tests/stories/bench/duel.story) and crowd (16 boxing pairs, "
                                       "tests/stories/bench/crowd.story, planned with one job and with --jobs: "
                                       "the speed-up of all cores over one).")
    pl.add_argument("--story", default=None, metavar="FILE", help="plan this story instead of the bench's scenes")
    pl.add_argument("--scenes", nargs="+", choices=list(SCENES), default=list(SCENES), metavar="SCENE",
                    help=f"the bench's scenes to plan ({', '.join(SCENES)}; default: all)")
    pl.add_argument("--depths", type=options.depth, nargs="+", default=[2, 3, 4], metavar="N")
    pl.add_argument("--crowd-depth", type=options.depth, default=CROWD_DEPTH, metavar="N",
                    help=f"the crowd's depth (default {CROWD_DEPTH}: sixteen pairs are planned twice)")
    pl.add_argument("--seconds", type=options.seconds, default=None, metavar="S",
                    help="plan only the first S seconds of each scene (default: the bench's, or all of --story)")
    pl.add_argument("--jobs", type=options.jobs, default=None, metavar="N", help="worker processes (default: all cores)")
    pl.add_argument("--exact", action="store_true", help="every variant at every ply (see stagefight plan --exact)")
    pl.add_argument("--json", action="store_true", help="print the results as JSON")
    pl.set_defaults(run=run_plan)
    bv = stages.add_parser("bvh", help="seconds to write and read a long BVH file",
                           description="Writes a random motion of a 31-joint chain (default 10,000 frames at 120 fps) "
                                       "to a BVH file in a temporary folder and reads it back, and reports the "
                                       "seconds each takes (the reader's fast path: one np.loadtxt of the frames).")
    bv.add_argument("--frames", type=options.count, default=BVH_FRAMES, metavar="N", help=f"frames (default {BVH_FRAMES:,})")
    bv.add_argument("--joints", type=options.count, default=BVH_JOINTS, metavar="N", help=f"joints (default {BVH_JOINTS})")
    bv.add_argument("--repeat", type=options.count, default=3, metavar="N",
                    help="measure N times and keep the fastest (default 3; robust to other load on the machine)")
    bv.add_argument("--json", action="store_true", help="print the results as JSON")
    bv.set_defaults(run=run_bvh)
    p.set_defaults(run=lambda args: (p.print_help(), 2)[1])


def measure(characters: int, size: tuple[int, int], jobs: int, frames: int, video: bool = True) -> dict[str, Any]:
    """One measurement: seconds to the first frame, then frames per second over the rest."""
    import numpy as np

    from runtime.render.camera import CameraPlanner
    from runtime.render.frames import FrameJob, iter_frames
    from runtime.render.sample import crowd_timeline, sample_timeline
    from runtime.render.video import VideoWriter

    seconds = frames / 30.0
    tl = sample_timeline(seconds) if characters == 2 else crowd_timeline(characters, seconds)
    index = np.arange(tl.frame_count)
    job = FrameJob(tl, index, CameraPlanner(tl, size[0] / size[1]).poses(index), size)
    with tempfile.TemporaryDirectory(prefix="stagefight-bench-") as tmp:
        start = time.perf_counter()
        first = None
        writer = VideoWriter(Path(tmp) / "bench.mp4", size, tl.fps) if video else None
        try:
            for image in iter_frames(job, jobs):
                if writer is not None:
                    writer.write(image)
                if first is None:
                    first = time.perf_counter()
            if writer is not None:
                writer.close()
        finally:
            if writer is not None:
                writer.abort()
        end = time.perf_counter()
    steady = (len(index) - 1) / (end - first) if first is not None and end > first else 0.0
    return {"characters": characters, "size": f"{size[0]}x{size[1]}", "jobs": jobs, "frames": len(index),
            "video": video, "startup_seconds": round((first or end) - start, 3),
            "ms_per_frame": round(1000.0 / steady, 1) if steady else None, "frames_per_second": round(steady, 1)}


def run_render(args: argparse.Namespace) -> int:
    from runtime.render import parse_size

    sizes = [parse_size(s) for s in args.sizes]
    results = []
    for size in sizes:
        for n in args.characters:
            for jobs in args.jobs:
                runs = [measure(n, size, jobs, max(2, args.frames), video=not args.no_video)
                        for _ in range(max(1, args.repeat))]
                row = max(runs, key=lambda r: r["frames_per_second"])
                results.append(row)
                if not args.json:
                    print(f"  measured {n} characters at {row['size']}, {jobs} job(s)", file=sys.stderr)
    if args.json:
        print(json.dumps(results, indent=1))
        return 0
    head = f"{'characters':>10} {'size':>10} {'jobs':>4} {'frames':>6} {'start-up s':>10} {'ms/frame':>8} {'fps':>6}"
    print(head)
    print("-" * len(head))
    for r in results:
        print(f"{r['characters']:>10} {r['size']:>10} {r['jobs']:>4} {r['frames']:>6} {r['startup_seconds']:>10.2f} "
              f"{r['ms_per_frame'] or 0:>8.1f} {r['frames_per_second']:>6.1f}")
    print("(frames drawn and encoded to H.264 per second, start-up excluded)" if not args.no_video
          else "(frames drawn per second, start-up excluded)")
    return 0


def run_plan(args: argparse.Namespace) -> int:
    from runtime.motion.libraries import load_libraries
    from runtime.planner import SearchLimits
    from runtime.planner.bench import bench_plan, bench_scaling, format_table

    from .common import compile_story

    root = Path(__file__).resolve().parents[2]
    limits = SearchLimits(exact=args.exact)
    if args.story:
        plans = [(Path(args.story).stem, args.story, args.seconds)]
    else:
        plans = [(name, str(root / SCENES[name][0]), args.seconds or SCENES[name][1]) for name in args.scenes]
    stories = [(name, compile_story(path, quiet=True), seconds) for name, path, seconds in plans]  # errors before any work
    rows = []
    for name, story, seconds in stories:
        libs = load_libraries(c.library for c in story.characters)
        if name == "crowd" and not args.story:
            if not args.json:
                print(f"  planning the crowd at depth {args.crowd_depth} with 1 job and with all...", file=sys.stderr)
            rows.extend(bench_scaling(story, libs, args.crowd_depth, scene=name, seconds=seconds, jobs=args.jobs,
                                      limits=limits))
            continue
        for depth in args.depths:
            if not args.json:
                print(f"  planning {name} at depth {depth}...", file=sys.stderr)
            rows.extend(bench_plan(story, libs, [depth], scene=name, seconds=seconds, jobs=args.jobs or None,
                                   limits=limits))
    if args.json:
        print(json.dumps(rows, indent=1))
        return 0
    print(format_table(rows))
    return 0


def measure_bvh(frames: int, joints: int, seed: int = 0) -> dict[str, Any]:
    """One measurement: seconds to write (``bvh.save``) and to read (``bvh.load``) a random motion."""
    import numpy as np

    from runtime.motion import bvh
    from runtime.motion import rotations as R
    from runtime.motion.skeleton import Motion, Skeleton

    names = ("Hips",) + tuple(f"J{i}" for i in range(joints - 1))
    skeleton = Skeleton(names, (-1,) + tuple(range(joints - 1)), np.tile([0.0, 0.05, 0.0], (joints, 1)))
    rng = np.random.default_rng(seed)
    rotations = R.normalize(np.array([1.0, 0, 0, 0]) + 0.4 * rng.normal(size=(frames, joints, 4)))
    root = np.cumsum(rng.normal(scale=0.02, size=(frames, 3)), axis=0) + [0.0, 0.95, 0.0]
    motion = Motion(skeleton, 120.0, root, rotations, "bench")
    with tempfile.TemporaryDirectory(prefix="stagefight-bench-") as tmp:
        path = Path(tmp) / "bench.bvh"
        start = time.perf_counter()
        bvh.save(path, motion, decimals=BVH_DECIMALS)
        written = time.perf_counter()
        back = bvh.load(path)
        read = time.perf_counter()
        size = path.stat().st_size
    if back.frame_count != frames:
        raise RuntimeError(f"read {back.frame_count} frames of the {frames} written")
    return {"frames": frames, "joints": joints, "megabytes": round(size / 1e6, 1),
            "write_seconds": round(written - start, 3), "read_seconds": round(read - written, 3),
            "frames_read_per_second": round(frames / (read - written)) if read > written else None}


def run_bvh(args: argparse.Namespace) -> int:
    runs = [measure_bvh(max(1, args.frames), max(1, args.joints)) for _ in range(max(1, args.repeat))]
    row = {**min(runs, key=lambda r: r["read_seconds"]), "write_seconds": min(r["write_seconds"] for r in runs)}
    if args.json:
        print(json.dumps([row], indent=1))
        return 0
    head = f"{'frames':>7} {'joints':>6} {'MB':>6} {'write s':>8} {'read s':>7} {'frames read/s':>13}"
    print(head)
    print("-" * len(head))
    print(f"{row['frames']:>7} {row['joints']:>6} {row['megabytes']:>6.1f} {row['write_seconds']:>8.3f} "
          f"{row['read_seconds']:>7.3f} {row['frames_read_per_second'] or 0:>13}")
    print(f"(bvh.save and bvh.load through a temporary file, fastest of {len(runs)})")
    return 0
