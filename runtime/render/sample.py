"""A hand-made, plausible ``Timeline`` for developing and testing the renderer without a planner.

``sample_timeline()`` builds two (or more) capsule figures of 15 body parts
that walk a path of check points, swinging their arms and throwing jabs, a
car prop driving past, a couple of hits and check-point events, and metrics
in the shape the planner writes.  The figures are driven by a real skeleton
and local rotations, so joints, capsules and the BVH export agree with each
other (the capsules are forward kinematics of the rotations).

``sample_story()`` is a matching ``CompiledStory`` (styles, intelligence) for
the report.  ``crowd_timeline(n)`` lays out ``n`` walkers for benchmarks.

Everything is deterministic: same arguments, same arrays.
"""

from __future__ import annotations

import numpy as np

from compiler.compiled import (
    CameraDirective,
    Character,
    CheckPoint,
    CompetitiveTerms,
    CompiledStory,
    CooperativeTerms,
    Opponent,
    Phase,
    Prop,
    Requirement,
    Scene,
)
from runtime.files import atomic_write_text
from runtime.motion import rotations as R
from runtime.motion.skeleton import Skeleton, end_site_positions, fk, floor_to_world
from runtime.timeline import (
    ActionRecord,
    BlowDetail,
    CharacterMetrics,
    CharacterTrack,
    CheckPointDetail,
    CheckPointRecord,
    Event,
    Metrics,
    PropTrack,
    RequirementOutcome,
    SkeletonData,
    Timeline,
)

# ---- the figure --------------------------------------------------------------

JOINTS: tuple[tuple[str, int, tuple[float, float, float]], ...] = (
    ("Hips", -1, (0.0, 0.0, 0.0)),
    ("Spine", 0, (0.0, 0.12, 0.0)),
    ("Chest", 1, (0.0, 0.22, 0.0)),
    ("Neck", 2, (0.0, 0.20, 0.0)),
    ("Head", 3, (0.0, 0.08, 0.0)),
    ("LeftArm", 2, (0.19, 0.16, 0.0)),
    ("LeftForeArm", 5, (0.0, -0.28, 0.0)),
    ("LeftHand", 6, (0.0, -0.25, 0.0)),
    ("RightArm", 2, (-0.19, 0.16, 0.0)),
    ("RightForeArm", 8, (0.0, -0.28, 0.0)),
    ("RightHand", 9, (0.0, -0.25, 0.0)),
    ("LeftUpLeg", 0, (0.10, -0.04, 0.0)),
    ("LeftLeg", 11, (0.0, -0.42, 0.0)),
    ("LeftFoot", 12, (0.0, -0.43, 0.0)),
    ("RightUpLeg", 0, (-0.10, -0.04, 0.0)),
    ("RightLeg", 14, (0.0, -0.42, 0.0)),
    ("RightFoot", 15, (0.0, -0.43, 0.0)),
)
"""Name, parent, rest offset (metres; +Y up, the body faces +Z, its left is +X)."""

END_SITES: tuple[tuple[int, tuple[float, float, float]], ...] = (
    (4, (0.0, 0.20, 0.0)),
    (7, (0.0, -0.10, 0.0)),
    (10, (0.0, -0.10, 0.0)),
    (13, (0.0, -0.05, 0.15)),
    (16, (0.0, -0.05, 0.15)),
)

# part name, end a (joint index or "e<k>" for End Site k), end b, radius
PARTS: tuple[tuple[str, int | str, int | str, float], ...] = (
    ("head", 4, "e0", 0.10),
    ("upper_torso", 1, 3, 0.15),
    ("lower_torso", 0, 1, 0.14),
    ("left_upper_arm", 5, 6, 0.05),
    ("left_lower_arm", 6, 7, 0.045),
    ("left_hand", 7, "e1", 0.06),
    ("right_upper_arm", 8, 9, 0.05),
    ("right_lower_arm", 9, 10, 0.045),
    ("right_hand", 10, "e2", 0.06),
    ("left_thigh", 11, 12, 0.075),
    ("left_shin", 12, 13, 0.055),
    ("left_foot", 13, "e3", 0.05),
    ("right_thigh", 14, 15, 0.075),
    ("right_shin", 15, 16, 0.055),
    ("right_foot", 16, "e4", 0.05),
)


def sample_skeleton() -> Skeleton:
    return Skeleton(
        tuple(j[0] for j in JOINTS),
        tuple(j[1] for j in JOINTS),
        np.array([j[2] for j in JOINTS], float),
        ("ZXY",) * len(JOINTS),
        END_SITES,
    )


def skeleton_data(sk: Skeleton) -> SkeletonData:
    return SkeletonData(
        names=sk.names,
        parents=sk.parents,
        offsets=tuple(tuple(float(v) for v in o) for o in np.asarray(sk.offsets)),  # type: ignore[misc]
        rotation_orders=sk.rotation_orders,
        end_sites=sk.end_sites,
    )


# ---- motion ------------------------------------------------------------------


def _polyline(points: np.ndarray, speed: float, fps: float, frames: int) -> tuple[np.ndarray, np.ndarray]:
    """Floor positions (frames, 2) and headings (frames,) walking ``points`` at ``speed``, then standing."""
    seg = np.diff(points, axis=0)
    seg_len = np.linalg.norm(seg, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    s = np.minimum(np.arange(frames) / fps * speed, cum[-1])
    i = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    a = (s - cum[i]) / np.where(seg_len[i] > 0, seg_len[i], 1.0)
    pos = points[i] + seg[i] * a[:, None]
    heading = np.arctan2(seg[i, 1], seg[i, 0])
    return pos, heading


def _walker(
    sk: Skeleton,
    floor: np.ndarray,
    heading: np.ndarray,
    fps: float,
    *,
    phase: float,
    jabs: list[tuple[float, float]],
    walking: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Root positions (frames, 3) and local rotations (frames, joints, 4) of a walking, jabbing figure."""
    frames = len(floor)
    t = np.arange(frames) / fps
    w = 2 * np.pi * 1.8 * t + phase  # step cycle
    amp = walking.astype(float)
    rot = R.identity((frames, sk.joint_count))
    hips = floor_to_world(floor, 0.95 + 0.02 * np.cos(2 * w) * amp)
    rot[:, 0] = R.qmul(R.yaw(heading + np.pi / 2), R.about_axis(2, 0.05 * np.sin(w) * amp))
    # heading theta (CCW from +x on the floor) is yaw theta + 90 deg about +Y; yaw() turns +Z to
    # (sin, 0, cos), the floor direction (cos(theta), sin(theta)) is world (cos, 0, -sin) = yaw(theta + 90)
    swing = 0.45 * np.sin(w) * amp
    knee = 0.6 * np.clip(np.sin(w + 1.2), 0, None) * amp + 0.1
    rot[:, 11] = R.about_axis(0, -swing)
    rot[:, 12] = R.about_axis(0, knee)
    rot[:, 14] = R.about_axis(0, swing)
    rot[:, 15] = R.about_axis(0, np.clip(-np.sin(w + 1.2), 0, None) * 0.6 * amp + 0.1)
    # guard: fore arms up, hands in front of the chin; arms swing against the legs
    rot[:, 5] = R.qmul(R.about_axis(2, np.full(frames, 0.25)), R.about_axis(0, -0.5 + 0.25 * np.sin(w) * amp))
    rot[:, 6] = R.about_axis(0, np.full(frames, -1.9))
    rot[:, 8] = R.qmul(R.about_axis(2, np.full(frames, -0.25)), R.about_axis(0, -0.5 - 0.25 * np.sin(w) * amp))
    rot[:, 9] = R.about_axis(0, np.full(frames, -1.9))
    for start, end in jabs:
        k = (t >= start) & (t < end)
        u = np.sin(np.pi * (t[k] - start) / (end - start))  # out and back
        rot[k, 8] = R.qmul(R.about_axis(2, np.full(k.sum(), -0.25 + 0.2 * u)), R.about_axis(0, -0.5 - 0.95 * u))
        rot[k, 9] = R.about_axis(0, -1.9 * (1 - u))
    rot[:, 3] = R.about_axis(0, np.full(frames, 0.1))
    return hips, R.normalize(rot)


SWORD_PART = ("sword", 10, "blade", 0.025)
"""A blade from the right hand, 0.9 m along the hand's End Site direction (no joint: the BVH is unchanged)."""


def _capsules(sk: Skeleton, root: np.ndarray, rot: np.ndarray,
              parts: tuple[tuple[str, int | str, int | str, float], ...] = PARTS) -> tuple[np.ndarray, np.ndarray]:
    joints, grot = fk(sk, root, rot)
    ends = end_site_positions(sk, joints, grot)

    def point(ref: int | str) -> np.ndarray:
        if ref == "blade":
            return joints[:, 10] + 9.0 * (ends[:, 2] - joints[:, 10])
        return ends[:, int(ref[1:])] if isinstance(ref, str) else joints[:, ref]

    caps = np.stack([np.stack([point(a), point(b)], axis=1) for _, a, b, _ in parts], axis=1)
    return joints.astype(np.float32), caps.astype(np.float32)


def make_track(
    name: str,
    colour: tuple[float, float, float],
    waypoints: list[tuple[float, float]],
    fps: float,
    frames: int,
    *,
    speed: float = 1.1,
    phase: float = 0.0,
    jabs: tuple[tuple[float, float], ...] = (),
    enters: float = 0.0,
    checkpoint_times: tuple[float | None, ...] | None = None,
    sword: bool = False,
) -> CharacterTrack:
    """A character walking ``waypoints`` (floor metres) from the first, jabbing at the ``jabs`` windows
    (with a sword in the right hand when ``sword``)."""
    sk = sample_skeleton()
    pts = np.asarray(waypoints, float)
    floor, heading = _polyline(pts, speed, fps, frames)
    moving = np.r_[np.linalg.norm(np.diff(floor, axis=0), axis=1) > 1e-6, False]
    root, rot = _walker(sk, floor, heading, fps, phase=phase, jabs=list(jabs), walking=moving)
    parts = PARTS + (SWORD_PART,) if sword else PARTS
    joints, caps = _capsules(sk, root, rot, parts)
    t = np.arange(frames) / fps
    # the path: every waypoint after the start is a check point, reached when first within 0.3 m
    records = []
    for k, p in enumerate(pts[1:]):
        d = np.linalg.norm(floor - p, axis=1)
        hit = np.nonzero(d < 0.3)[0]
        planned = checkpoint_times[k] if checkpoint_times else None
        records.append(CheckPointRecord((float(p[0]), float(p[1])), planned,
                                        float(t[hit[0]]) if len(hit) else None, float(d.min())))
    # actions: walking between jabs
    actions: list[ActionRecord] = []
    cursor = 0.0
    length = frames / fps
    for a, b in list(jabs) + [(length, length)]:
        if a > cursor:
            i = int(cursor * fps)
            actions.append(ActionRecord(cursor, a, "walk_0", ("walk", "transition"), "transition",
                                        root=(float(floor[i, 0]), float(floor[i, 1]), float(np.degrees(heading[i])))))
        if b > a:
            i = int(a * fps)
            actions.append(ActionRecord(a, b, "jab_0", ("jab", "right", "attack", "punch"), "attack",
                                        root=(float(floor[i, 0]), float(floor[i, 1]), float(np.degrees(heading[i])))))
        cursor = b
    return CharacterTrack(
        name=name, colour=colour, library="sword" if sword else "boxing", skeleton=skeleton_data(sk),
        part_names=tuple(p[0] for p in parts), part_radii=tuple(p[3] for p in parts),
        highlight_parts=("sword",) if sword else ("left_hand", "right_hand"), actions=tuple(actions), path=tuple(records),
        joints=joints, capsules=caps, root_positions=root.astype(np.float32),
        rotations=rot.astype(np.float32), visible=t >= enters,
    )


def moving_prop(name: str, size: tuple[float, float, float], start: tuple[float, float], end: tuple[float, float],
                speed: float, start_time: float, fps: float, frames: int,
                colour: tuple[float, float, float] = (0.55, 0.55, 0.6)) -> PropTrack:
    prop = Prop(name, size, start, end, speed, start_time, float(np.degrees(np.arctan2(end[1] - start[1], end[0] - start[0]))), colour)
    centres = np.array([prop.position_at(i / fps) for i in range(frames)], np.float32)
    return PropTrack(name, size, colour, centres, np.full(frames, prop.heading, np.float32))


# ---- timelines -----------------------------------------------------------------

BLUE = (0.15, 0.3, 0.85)
RED = (0.8, 0.15, 0.12)


def sample_timeline(seconds: float = 4.0, fps: float = 30.0, *, title: str = "Sample: Knockout Rehearsal") -> Timeline:
    """Two boxers walking a path of check points, trading jabs, while a car drives past."""
    frames = max(1, int(round(seconds * fps)))
    hero_path = [(0.0, 0.0), (1.5, 0.0), (2.5, 1.5), (3.0, 3.0)]
    brute_path = [(1.2, 0.0), (2.6, 0.3), (3.6, 1.6), (4.0, 3.2)]
    hero = make_track("HERO", BLUE, hero_path, fps, frames, speed=1.1, jabs=((0.6 * seconds, 0.6 * seconds + 0.4),),
                      checkpoint_times=(1.0, None, 0.75 * seconds))
    brute = make_track("BRUTE", RED, brute_path, fps, frames, speed=1.0, phase=1.3,
                       jabs=((0.3 * seconds, 0.3 * seconds + 0.4),), checkpoint_times=(None, 0.5 * seconds, None))
    car = moving_prop("CAR", (4.5, 1.8, 1.5), (-8.0, 6.0), (14.0, 6.0), 8.0, 0.25 * seconds, fps, frames,
                      colour=(0.35, 0.38, 0.42))
    events = [
        Event(0.3 * seconds + 0.2, "hit", "BRUTE", "HERO", BlowDetail(4.5, "head", 6.2, "jab_0", "")),
        Event(0.6 * seconds + 0.2, "hit", "HERO", "BRUTE", BlowDetail(3.0, "upper_torso", 5.4, "jab_0", "")),
    ]
    for track in (hero, brute):
        for k, cp in enumerate(track.path):
            if cp.reached is not None:
                events.append(Event(cp.reached, "checkpoint", track.name, None, CheckPointDetail(
                    k, round(cp.error, 4), None if cp.late is None else round(cp.late, 4))))
    events.sort(key=lambda e: (e.time, e.who))
    metrics = Metrics(
        characters={
            "HERO": CharacterMetrics(damage_dealt=3.0, damage_taken=4.5, hits_landed=1, hits_taken=1, blocked=0, falls=0,
                                     decisions=14, nodes=412, actions_before_pruning=31.0, actions_after_pruning=9.5,
                                     penetration_frames=0),
            "BRUTE": CharacterMetrics(damage_dealt=4.5, damage_taken=3.0, hits_landed=1, hits_taken=1, blocked=0, falls=0,
                                      decisions=12, nodes=5120, actions_before_pruning=31.0, actions_after_pruning=8.25,
                                      penetration_frames=2),
        },
        requirements=(
            RequirementOutcome(who="BRUTE", kind="must_not", tags=("fall",), start=None, end=0.75 * seconds, at=None,
                               by=None, met=True, line=22),
            RequirementOutcome(who="HERO", kind="must", tags=("jab",), start=0.0, end=seconds, at=None, by=None,
                               met=True, line=23),
        ),
    )
    return Timeline(
        title=title, source="sample.story", seed=7, fps=fps, frame_count=frames, length=frames / fps,
        scenes=(Scene("EXT. STREET - NIGHT", 0.0), Scene("EXT. STREET - LATER", 0.5 * seconds)),
        camera=(CameraDirective(0.0, "follow", ("HERO", "BRUTE")), CameraDirective(0.7 * seconds, "whole")),
        characters=[hero, brute], props=[car], events=events, metrics=metrics,
    )


def sample_story(timeline: Timeline | None = None) -> CompiledStory:
    """A compiled story matching ``sample_timeline()`` (cast, styles, intelligence) for the report."""
    title = timeline.title if timeline is not None else "Sample: Knockout Rehearsal"
    comp = CompetitiveTerms(10, 0, 10, 0.8, 1000, 1000, 1000, 10, 0, 0, 5)
    coop = CooperativeTerms(0, 10, 100000)
    hero = Character(
        name="HERO", library="boxing", colour=BLUE, colour_name="blue", team=None, start=(0.0, 0.0),
        facing=None, facing_target="BRUTE", enters=0.0,
        phases=(Phase(0.0, "outboxer", comp, coop, 2), Phase(2.0, "brawler", comp, coop, 2)),
        opponents=(Opponent("BRUTE", "fights", 0.0),),
        path=(CheckPoint((1.5, 0.0), 1.0), CheckPoint((2.5, 1.5), None), CheckPoint((3.0, 3.0), 3.0)),
    )
    brute = Character(
        name="BRUTE", library="boxing", colour=RED, colour_name="red", team=None, start=(1.2, 0.0),
        facing=None, facing_target=None, enters=0.0, phases=(Phase(0.0, "brawler", comp, coop, 4),),
        opponents=(Opponent("HERO", "fights", 0.0),),
        path=(CheckPoint((2.6, 0.3), None), CheckPoint((3.6, 1.6), 2.0), CheckPoint((4.0, 3.2), None)),
        requirements=(Requirement("must_not", ("fall",), None, 3.0, line=22),),
    )
    return CompiledStory(
        title=title, author="stagefight", source="sample.story", seed=7, length=4.0, frame_rate=30.0,
        default_library="boxing", characters=(hero, brute),
        props=(Prop("CAR", (4.5, 1.8, 1.5), (-8.0, 6.0), (14.0, 6.0), 8.0, 1.0, 0.0),),
        scenes=(Scene("EXT. STREET - NIGHT", 0.0),), camera=(CameraDirective(0.0, "follow", ("HERO", "BRUTE")),),
    )


_PALETTE = ((0.15, 0.3, 0.85), (0.8, 0.15, 0.12), (0.15, 0.65, 0.25), (0.9, 0.75, 0.1),
            (0.55, 0.25, 0.7), (0.95, 0.5, 0.1), (0.1, 0.7, 0.75), (0.85, 0.4, 0.6))


def crowd_timeline(count: int, seconds: float = 2.0, fps: float = 30.0) -> Timeline:
    """``count`` walkers in a grid, each walking a short square, for benchmarks."""
    frames = max(1, int(round(seconds * fps)))
    side = int(np.ceil(np.sqrt(count)))
    tracks = []
    for i in range(count):
        x0, y0 = 2.0 * (i % side), 2.0 * (i // side)
        square = [(x0, y0), (x0 + 1.0, y0), (x0 + 1.0, y0 + 1.0), (x0, y0 + 1.0), (x0, y0)]
        tracks.append(make_track(f"C{i + 1}", _PALETTE[i % len(_PALETTE)], square, fps, frames,
                                 speed=1.0, phase=0.7 * i, jabs=((0.4 * seconds, 0.4 * seconds + 0.4),)))
    return Timeline(title=f"Crowd of {count}", source="crowd.story", seed=1, fps=fps, frame_count=frames,
                    length=frames / fps, scenes=(Scene("EXT. SQUARE - DAY", 0.0),),
                    camera=(CameraDirective(0.0, "whole"),), characters=tracks)


def main(argv: list[str] | None = None) -> int:
    """``python -m runtime.render.sample DIR [SECONDS]``: write the sample timeline and story to DIR,
    ready for ``stagefight render --from DIR/timeline.json``."""
    import sys

    args = sys.argv[1:] if argv is None else argv
    if not args:
        print("usage: python -m runtime.render.sample DIR [SECONDS]", file=sys.stderr)
        return 2
    from pathlib import Path

    tl = sample_timeline(float(args[1]) if len(args) > 1 else 4.0)
    json_path, _ = tl.save(args[0])
    atomic_write_text(Path(args[0]) / "story.json", sample_story(tl).to_json())
    print(json_path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
