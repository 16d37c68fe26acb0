"""Compile sessions into a ``MotionLibrary``: cut the actions, express them in their action frames,
annotate them, tabulate their combinations and link them into the action-level motion graph.

``build_library(name, motions, annotations)`` is the whole compile for
sessions already in memory; the front door, ``runtime.motion.libraries``,
reads the files, caches the result and is what the rest of the program calls
(``libraries.load_library``).

Where the actions come from, per session: with no annotation file, the
analyzer's segmentation and labels; with a file covering the whole session,
the file (as the paper's animators validated the analyzer's cut); with a
file covering a stretch, the file there and the analyzer elsewhere (the
analyzer's pieces overlapping the stretch are trimmed and relabelled).
Annotation lines without ``part``/``targets``/... get them from the motion
and the per-tag defaults (``runtime.motion.annotate``).

Action ``a`` keeps the session frames ``start .. end`` *inclusive*: its last
row is the first frame of the action after it, as ``library`` requires.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from runtime.errors import LibraryError
from runtime.progress import LineProgress

from . import rotations as R
from . import signals as _signals
from .analyzer import segment
from .annotate import attack_info, defence_info, striking_part
from .annotations import ActionAnnotation
from .bodyparts import map_body_parts
from .classify import capture_rate, classify
from .combination import combination_table
from .features import to_action_frame
from .graph import pose_features, plan_graph, to_networkx
from .library import ActionInfo, BodyPart, MotionLibrary
from .signals import Signals, facing_calibration, signals
from .skeleton import Motion, Skeleton, resample
from .vocabulary import ATTACK_RANGE, BUILTIN, DEFENCE_RANGE, FORCED_ONLY, WEAPON_MARGIN

__all__ = ["FPS", "Progress", "amend", "build_library", "guess_vocabulary", "merge_takes", "missing_kinds", "top_speed"]

FPS = 60.0
"""Every library runs at the paper's 60 frames per second."""
BONE_TOLERANCE = 0.02
"""Takes of one performer: every bone agrees with the first take's within this fraction of its length
(issue 12: the Bandai takes agree within 0.1 %; a different performer differs by far more)."""
BONE_SLACK = 0.002
"""... plus this many metres (bones of zero length, mocap rounding)."""
LOCOMOTION_MIN = 0.10
"""A transition counts as locomotion for ``top_speed`` when it travels at least this far, metres."""
GAIT_BASES = frozenset({"walk", "walk_back", "run"})
"""The base tags of a gait cycle: a captured take's cycles also give their half-cycle steps (``half_steps``)."""
SIDEWAYS = frozenset({"left", "right"})
"""... but not a sideways gait's (``walk_left``): its half steps would give the guard node steps whose trunk
faces 45-55 degrees off the heading (the side-walk takes' trunk and travel disagree that much); measured
on the duel story: fewer blows with them (docs/motion-library.md)."""
HALF_STEP = (0.3, 0.9)
"""Metres (body size 1): a half-cycle step, from one foot's touchdown to the other's, travels this far to
be kept (ours: the Bandai Namco walks' half cycles carry 0.6-0.75 m; shorter is a shuffle at a gait's
edge, longer a stride of a dash the planner cannot stop)."""

Progress = LineProgress


def guess_vocabulary(name: str, motions: Sequence[Motion], parts: Sequence[BodyPart], words: Sequence[str] = ()) -> str:
    """Which built-in vocabulary an imported library's actions are labelled with.

    A sword part means ``sword``; else a word in the library's or its files' names, the
    first that matches of ``sword``/``fenc``/``saber`` -> sword, ``box``/``punch``/``fight``/``kick``
    -> boxing (a fighter's takes include walks), ``run``/``walk``/``jog``/``chase`` -> running; else ``running`` when the root
    moves faster than 1 m/s on average, ``boxing`` otherwise.
    """
    if name in BUILTIN:
        return name
    if any(p.name == "sword" for p in parts):
        return "sword"
    text = " ".join([name, *words]).lower()
    for keys, voc in ((("sword", "fenc", "saber", "sabre", "katana"), "sword"),
                      (("box", "punch", "fight", "kick"), "boxing"),
                      (("run", "walk", "jog", "chase", "sprint"), "running")):
        if any(k in text for k in keys):
            return voc
    dist = sum(float(np.linalg.norm(np.diff(m.root_positions[:, [0, 2]], axis=0), axis=1).sum()) for m in motions)
    secs = sum(m.duration for m in motions)
    return "running" if secs > 0 and dist / secs > 1.0 else "boxing"


def amend(analyzed: Sequence[ActionAnnotation], manual: Sequence[ActionAnnotation]) -> list[ActionAnnotation]:
    """The analyzer's actions with ``manual`` laid over the stretch of frames it covers.

    Analyzed actions overlapping the stretch's edges are trimmed to the part
    outside it (dropped when less than 2 frames remain); the caller relabels
    trimmed pieces.
    """
    if not manual:
        return list(analyzed)
    lo, hi = manual[0].start, manual[-1].end
    out: list[ActionAnnotation] = []
    for a in analyzed:
        if a.end <= lo or a.start >= hi:
            out.append(a)
            continue
        if a.start < lo and lo - a.start >= 2:
            out.append(_trimmed(a, a.start, lo))
        if a.end > hi and a.end - hi >= 2:
            out.append(_trimmed(a, hi, a.end))
    out.extend(manual)
    return sorted(out, key=lambda a: a.start)


def _trimmed(a: ActionAnnotation, start: int, end: int) -> ActionAnnotation:
    return ActionAnnotation(start, end, a.base, a.category, a.modifiers)


def _actions_of(sig: Signals, manual: Sequence[ActionAnnotation] | None, vocabulary: str) -> list[ActionAnnotation]:
    F = sig.frames
    if manual:
        manual = [m for m in manual if m.start < F]
    if manual and manual[0].start <= sig.start + 1 and manual[-1].end >= F - 1:
        return list(manual)
    th = _signals.THRESHOLDS  # looked up now: a measurement may switch the cutter
    analyzed = classify(sig, segment(sig, cycles=vocabulary == "running", thresholds=th), vocabulary)
    if th.bursts and capture_rate(sig) is not None and vocabulary != "running":
        analyzed = analyzed + half_steps(sig, analyzed, vocabulary)
    if not manual:
        return analyzed
    merged = amend(analyzed, manual)
    manual_ids = {id(m) for m in manual}
    trimmed = [(a.start, a.end) for a in merged if id(a) not in manual_ids and a not in analyzed]
    if trimmed:
        relabelled = {(r.start, r.end): r for r in classify(sig, trimmed, vocabulary)}
        merged = [relabelled.get((a.start, a.end), a) if id(a) not in manual_ids else a for a in merged]
    return merged


def half_steps(sig: Signals, actions: Sequence[ActionAnnotation], vocabulary: str) -> list[ActionAnnotation]:
    """Each gait cycle's two half-cycle steps, as actions of their own beside the cycle (which stays).

    The burst cutter cuts a captured walk into whole cycles (left touchdown to left touchdown, 1.1 s and
    1.4 m for the Bandai Namco performer): no fighter closes the last metre into reach with them.  Cut
    again at the right foot's touchdown inside the cycle (the one nearest its middle), a cycle gives a
    step from the left touchdown to the right and one from the right to the left, each of ``HALF_STEP``
    metres (labelled by the classifier), whose right-touchdown pose the motion graph places with the
    poses it is near (``graph.plan_graph``).  Only pieces of at least ``min_length`` are kept."""
    th = _signals.THRESHOLDS
    min_len = max(2, int(round(th.min_length * sig.fps)))
    right = sig.planted[:, 1]
    downs = np.flatnonzero(right[1:] & ~right[:-1]) + 1
    root = sig.positions[:, 0][:, [0, 2]]
    pieces = []
    for a in actions:
        if a.base not in GAIT_BASES or SIDEWAYS & set(a.modifiers):
            continue
        inner = downs[(downs >= a.start + min_len) & (downs <= a.end - min_len)]
        if not len(inner):
            continue
        k = int(inner[np.argmin(np.abs(inner - 0.5 * (a.start + a.end)))])
        for s, e in ((a.start, k), (k, a.end)):
            d = float(np.linalg.norm(root[min(e, sig.frames - 1)] - root[s])) / sig.size
            if HALF_STEP[0] <= d <= HALF_STEP[1]:
                pieces.append((s, e))
    return classify(sig, pieces, vocabulary) if pieces else []


def build_library(name: str, motions: Sequence[Motion], annotations: Sequence[Sequence[ActionAnnotation] | None],
                  *, parts: Sequence[BodyPart] | None = None, progress: Progress | None = None,
                  vocabulary: str | None = None, sources: Sequence[str] | None = None,
                  borrowed: Sequence[tuple[Motion, Sequence[ActionAnnotation]]] = (),
                  borrowed_from: str = "", session_library: Sequence[int] | None = None) -> MotionLibrary:
    """Compile sessions (``motions``, each with its annotations or ``None``) into a library (module docstring).

    ``parts`` default to ``bodyparts.map_body_parts`` of the sessions' shared
    skeleton; ``vocabulary`` (boxing, sword, running) to the library's name or
    ``guess_vocabulary``; ``sources`` name the sessions in ``ActionInfo.source``.
    ``borrowed``: stretches of another library's sessions already retargeted to this skeleton
    (``runtime.motion.borrow``), each with annotations covering all of it; their actions join the
    motion graph at the nearest pose of the library's own (``graph.plan_graph``'s ``foreign``), and
    ``meta["borrowed"]`` counts them, naming ``borrowed_from``.  ``session_library``: per session, which
    library of a mixed one (``running+boxing``) it belongs to; the graph links them where their poses meet
    (``graph.plan_graph``'s ``library``).
    """
    say = progress or (lambda _m: None)
    started = time.perf_counter()
    if not motions:
        raise LibraryError(f"library {name!r}: no motion sessions to build it from")
    if len(annotations) != len(motions):
        raise ValueError("one annotation list (or None) per motion")
    motions = merge_takes(name, motions, sources)
    sk = motions[0].skeleton
    native = len(motions)
    parts = tuple(parts) if parts is not None else map_body_parts(sk)
    # the vocabulary is guessed from the performer's own takes (a borrowed session's name says "boxing")
    voc = vocabulary or guess_vocabulary(name, motions, parts, list(sources) if sources is not None else
                                         [m.name or f"session{k + 1}" for k, m in enumerate(motions)])
    if borrowed:
        sources = (list(sources) if sources is not None else [m.name or f"session{k + 1}" for k, m in enumerate(motions)]) \
            + [f"{borrowed_from}:{m.name}" for m, _ in borrowed]
        motions = list(motions) + [Motion(sk, m.fps, m.root_positions, m.rotations, m.name, dict(m.meta))
                                   for m, _ in borrowed]
        annotations = list(annotations) + [list(a) for _, a in borrowed]
    names = tuple(p.name for p in parts)
    sources = list(sources) if sources is not None else [m.name or f"session{k + 1}" for k, m in enumerate(motions)]
    if voc not in BUILTIN:
        raise LibraryError(f"unknown vocabulary {voc!r} (known: {', '.join(BUILTIN)})")

    infos: list[dict] = []
    rows: dict[str, list[np.ndarray]] = {k: [] for k in ("root", "capsules", "joints", "rotations", "root_height")}
    starts, ends, keys, foreign, owner = [], [], [], [], []
    anchor_of = _anchors(sk, parts)
    motions = [m if abs(m.fps - FPS) <= 1e-9 else resample(m, FPS) for m in motions]
    head_forward = facing_calibration(motions[:native], parts)  # the performer's own takes only
    for k, m in enumerate(motions):
        say(f"building {name}: analysing session {k + 1}/{len(motions)} ({m.frame_count} frames)")
        sig = signals(m, parts, head_forward=head_forward)
        for ann in _actions_of(sig, annotations[k], voc):
            got = _cut(sig, ann, parts, anchor_of, sources[k])
            if got is None:
                continue
            info, arrays = got
            infos.append(info)
            for key in rows:
                rows[key].append(arrays[key])
            starts.append(pose_features(arrays["joints"], arrays["root"], 0, FPS))
            ends.append(pose_features(arrays["joints"], arrays["root"], -1, FPS))
            keys.append(((k, ann.start), (k, min(ann.end, sig.frames - 1))))
            foreign.append(k >= native)
            owner.append(int(session_library[k]) if session_library is not None and k < native else -1)
    if not infos:
        raise LibraryError(f"library {name!r}: the sessions hold no action of 2 frames or more")

    say(f"building {name}: linking {len(infos)} actions into the motion graph")
    choosable = [i["tags"][0] not in FORCED_ONLY for i in infos]
    size = float(np.median([i["size"] for i in infos]))
    plan = plan_graph(np.stack(starts), np.stack(ends), choosable, pose_keys=keys, size=size,
                      foreign=foreign if borrowed else None,
                      library=owner if session_library is not None else None)
    kept = np.flatnonzero(plan.keep)
    actions: list[ActionInfo] = []
    counters: dict[str, int] = {}
    for new, old in enumerate(kept):
        i = infos[old]
        label = "_".join([i["tags"][0]] + [t for t in i["tags"][2:] if t in ("left", "right")][:1])
        counters[label] = counters.get(label, 0) + 1
        actions.append(ActionInfo(
            index=new, name=f"{label}_{counters[label]:03d}", tags=i["tags"], category=i["category"],
            start_node=int(plan.start[old]), end_node=int(plan.end[old]), frames=i["frames"],
            displacement=i["displacement"], turn=i["turn"], source=i["source"], attack=i["attack"],
            defence=i["defence"]))
    lengths = np.array([infos[o]["frames"] for o in kept], np.int64)
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)

    def pool(key: str, dtype: type = np.float32) -> np.ndarray:
        return np.concatenate([rows[key][o] for o in kept]).astype(dtype)

    reaches = [a.attack.reach for a in actions if a.attack is not None]
    attack_range = ATTACK_RANGE
    if "sword" in names and reaches:
        attack_range = max(ATTACK_RANGE, float(np.percentile(reaches, 90)) + WEAPON_MARGIN)
    lib = MotionLibrary(
        name=name, fps=FPS, skeleton=sk, parts=parts, actions=tuple(actions), offsets=offsets,
        root=pool("root"), capsules=pool("capsules"), joints=pool("joints"), rotations=pool("rotations"),
        root_height=pool("root_height"), attack_range=round(attack_range, 4), defence_range=DEFENCE_RANGE,
    )
    lib.table = combination_table(lib.actions)
    lib.top_speed = round(top_speed(lib), 4)
    lib.graph = to_networkx(lib)
    lib.meta.update(
        vocabulary=voc, sessions=list(sources), analysed_actions=len(infos), graph_groups=plan.groups,
        components=[list(c) for c in plan.components[:10]], joined=[list(j) for j in plan.joined],
        dropped={infos[a]["source"]: why for a, why in plan.dropped.items()}, warnings=list(plan.warnings),
        build_seconds=round(time.perf_counter() - started, 3),
    )
    if session_library is not None:  # per action, which library of the mixed one it comes from (-1: borrowed)
        lib.meta["action_library"] = [owner[o] for o in kept]
    if borrowed:
        lib.meta["borrowed"] = {"from": borrowed_from, "actions": int(sum(foreign[o] for o in kept)),
                                "kinds": sorted({infos[o]["tags"][0] for o in kept if foreign[o]})}
    for w in plan.warnings:
        say(f"building {name}: warning: {w}")
    return lib


def merge_takes(name: str, motions: Sequence[Motion], sources: Sequence[str] | None = None) -> list[Motion]:
    """The sessions on one skeleton: takes of one performer whose headers differ only in what a take
    may change.

    Takes merge when they have the same joints (names and parents) and every bone (each joint's offset
    from its parent, the root's excepted: its position channels replace it) agrees with the first
    take's within ``BONE_TOLERANCE`` of its length (plus ``BONE_SLACK`` for bones near zero length).
    The merged skeleton is the first take's; each End Site takes the longest offset any take gives it
    (exporters write 0 for some takes, 5-10 cm for others); the root's offset is the first take's.
    Otherwise the takes are of different skeletons, and the error says which joint or bone differs.
    """
    if len(motions) < 2:
        return list(motions)
    label = list(sources) if sources is not None else [m.name or f"session {k + 1}" for k, m in enumerate(motions)]
    first = motions[0].skeleton
    for k, m in enumerate(motions[1:], start=1):
        sk = m.skeleton
        what = f"library {name!r}: {label[k]} and {label[0]} are takes of different skeletons"
        if sk.names != first.names or sk.parents != first.parents:
            extra = sorted(set(sk.names) ^ set(first.names))
            why = (f"joints {', '.join(extra[:6])} are in one and not the other" if extra
                   else "their joints hang differently")
            raise LibraryError(f"{what}: {why} ({sk.joint_count} and {first.joint_count} joints)",
                               hint="import the takes of each performer as a library of their own")
        a, b = np.asarray(first.offsets)[1:], np.asarray(sk.offsets)[1:]
        la = np.linalg.norm(a, axis=1)
        gap = np.linalg.norm(a - b, axis=1)
        bad = np.flatnonzero(gap > BONE_TOLERANCE * la + BONE_SLACK)
        if bad.size:
            j = int(bad[np.argmax(gap[bad] / np.maximum(la[bad], 1e-9))]) + 1
            lb = float(np.linalg.norm(b[j - 1]))
            raise LibraryError(f"{what}: the bone to {first.names[j]!r} is {la[j - 1] * 100:.1f} cm in one and "
                               f"{lb * 100:.1f} cm in the other (or points another way); takes of one performer "
                               f"agree within {BONE_TOLERANCE:.0%}",
                               hint="import the takes of each performer as a library of their own")
        if [j for j, _ in sk.end_sites] != [j for j, _ in first.end_sites]:
            raise LibraryError(f"{what}: their End Sites sit on different joints")
    ends = []
    for e, (j, off) in enumerate(first.end_sites):
        offs = [m.skeleton.end_sites[e][1] for m in motions]
        ends.append((j, max(offs, key=lambda o: (float(np.linalg.norm(o)), o))))
    merged = Skeleton(first.names, first.parents, np.asarray(first.offsets), first.rotation_orders, tuple(ends),
                      first.root_position_order)
    if all(m.skeleton.same_as(merged) and m.skeleton.end_sites == merged.end_sites for m in motions):
        return list(motions)
    return [Motion(merged, m.fps, m.root_positions, m.rotations, m.name, dict(m.meta))
            for m in motions]


def missing_kinds(lib: MotionLibrary) -> list[str]:
    """What a library lacks to fight with, in words: ``nothing a character can choose`` (every action a
    forced reaction), ``no attack``, ``no locomotion`` (no transition that travels ``LOCOMOTION_MIN``),
    ``no reaction`` (the planner then has nothing to play when a blow lands)."""
    out = []
    if all(a.base in FORCED_ONLY for a in lib.actions):
        out.append("nothing a character can choose")
    if not any(a.category == "attack" for a in lib.actions):
        out.append("no attack")
    if not any(a.category == "transition" and float(np.hypot(*a.displacement)) >= LOCOMOTION_MIN
               for a in lib.actions):
        out.append("no locomotion")
    if not any(a.category == "reaction" for a in lib.actions):
        out.append("no reaction")
    return out


def top_speed(lib: MotionLibrary) -> float:
    """The fastest net root speed |displacement| / duration of any locomotion (transition) action, m/s."""
    best = 0.0
    for a in lib.actions:
        dist = float(np.hypot(*a.displacement))
        if a.category == "transition" and dist >= LOCOMOTION_MIN and a.frames > 1:
            best = max(best, dist / ((a.frames - 1) / lib.fps))
    return best


def _anchors(sk, parts: Sequence[BodyPart]) -> dict[str, int]:  # type: ignore[no-untyped-def]
    """The joint each striking part's extension is measured from: shoulders for hands, hips for feet,
    the sword arm's shoulder for the sword."""
    by = {p.name: p for p in parts}
    out = {}
    for side in ("left", "right"):
        out[f"{side}_hand"] = by[f"{side}_upper_arm"].joint_a
        out[f"{side}_foot"] = by[f"{side}_thigh"].joint_a
    if "sword" in by:
        j = by["sword"].joint_a
        chain = set()
        while j >= 0:
            chain.add(j)
            j = sk.parents[j]
        out["sword"] = next((by[f"{s}_upper_arm"].joint_a for s in ("right", "left")
                             if by[f"{s}_upper_arm"].joint_a in chain), by["right_upper_arm"].joint_a)
    return out


def _cut(sig: Signals, ann: ActionAnnotation, parts: Sequence[BodyPart], anchor_of: dict[str, int],
         source: str) -> tuple[dict, dict[str, np.ndarray]] | None:
    """One action's metadata and per-frame arrays in its action frame, or None if it has < 2 frames."""
    F = sig.frames
    s = max(0, ann.start)
    last = min(ann.end, F - 1)
    if last - s + 1 < 2:
        return None
    sl = slice(s, last + 1)
    heading = sig.heading(s, last)
    theta0 = float(heading[0])
    pos = sig.positions[sl]
    origin = np.array([pos[0, 0, 0], -pos[0, 0, 2]])
    joints = to_action_frame(pos, origin, theta0, sig.floor)
    caps = to_action_frame(sig.capsules[sl], origin, theta0, sig.floor)
    root = np.concatenate([joints[:, 0, :2], (heading - theta0)[:, None]], axis=1)
    rot = np.array(sig.motion.rotations[sl], dtype=float)
    rot[:, 0] = R.qmul(R.yaw(np.full(len(rot), -theta0)), rot[:, 0])
    names = tuple(p.name for p in parts)
    tags = tuple(dict.fromkeys((ann.base, ann.category) + tuple(ann.modifiers)))
    attack = defence = None
    if ann.category == "attack":
        tips = {p: caps[:, names.index(p), 1] for p in names
                if p.endswith("_hand") or p.endswith("_foot") or p == "sword"}
        part = striking_part(ann, names, tips)
        if part in names:
            anchor = to_action_frame(pos[:, anchor_of.get(part, 0)], origin, theta0, sig.floor)
            neck = caps[0, names.index("upper_torso"), 1, 2]
            hips = caps[0, names.index("lower_torso"), 0, 2]
            zones = (neck - 0.05 * sig.size, 0.5 * (neck + hips), hips)
            attack = attack_info(ann, part, tips[part] if part in tips else caps[:, names.index(part), 1],
                                 anchor, sig.fps, zones)
    elif ann.category == "defence":
        defence = defence_info(ann)
    info = dict(
        tags=tags, category=ann.category, frames=last - s + 1,
        displacement=(round(float(root[-1, 0]), 5), round(float(root[-1, 1]), 5)),
        turn=round(float(root[-1, 2]), 5), source=f"{source}:{ann.start}-{ann.end}", attack=attack,
        defence=defence, size=sig.size,
    )
    arrays = dict(root=root, capsules=caps, joints=joints, rotations=rot,
                  root_height=sig.root_height[sl])
    return info, arrays
