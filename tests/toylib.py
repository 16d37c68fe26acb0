"""A tiny hand-built motion library for planner tests: known geometry, known timings.

Every action is a keyframed stick body in its action frame (u forward, v left,
h up).  Facts the tests rely on: the jab's glove reaches ``JAB_REACH`` in
front of the root at head height during frames 8-16; the straight reaches
0.85 m; a step moves 0.3 m; the fall ends lying down (graph node 1) and only
``get_up`` leaves that node.
"""

from __future__ import annotations

import networkx as nx
import numpy as np

from runtime.motion import rotations as R
from runtime.motion.library import ActionInfo, AttackInfo, BodyPart, DefenceInfo, MotionLibrary
from runtime.motion.skeleton import Skeleton

JAB_REACH = 0.75
FPS = 60.0

POINTS = ("hips", "chest", "neck", "head_top", "l_sh", "l_el", "l_hand", "r_sh", "r_el", "r_hand",
          "l_hip", "l_knee", "l_foot", "r_hip", "r_knee", "r_foot")
P = {n: i for i, n in enumerate(POINTS)}

GUARD = {
    "hips": (0.0, 0.0, 1.0), "chest": (0.0, 0.0, 1.35), "neck": (0.0, 0.0, 1.55), "head_top": (0.0, 0.0, 1.75),
    "l_sh": (0.0, 0.2, 1.45), "l_el": (0.1, 0.25, 1.2), "l_hand": (0.25, 0.12, 1.5),
    "r_sh": (0.0, -0.2, 1.45), "r_el": (0.05, -0.25, 1.2), "r_hand": (0.2, -0.12, 1.45),
    "l_hip": (0.0, 0.1, 0.95), "l_knee": (0.12, 0.13, 0.5), "l_foot": (0.15, 0.15, 0.05),
    "r_hip": (0.0, -0.1, 0.95), "r_knee": (-0.1, -0.13, 0.5), "r_foot": (-0.15, -0.15, 0.05),
}

PARTS = (  # name, point a, point b, radius
    ("head", "neck", "head_top", 0.11),
    ("upper_torso", "chest", "neck", 0.16),
    ("lower_torso", "hips", "chest", 0.15),
    ("left_lower_arm", "l_el", "l_hand", 0.05),
    ("left_hand", "l_hand", "l_hand", 0.06),
    ("right_lower_arm", "r_el", "r_hand", 0.05),
    ("right_hand", "r_hand", "r_hand", 0.06),
    ("left_thigh", "l_hip", "l_knee", 0.08),
    ("left_shin", "l_knee", "l_foot", 0.06),
    ("right_thigh", "r_hip", "r_knee", 0.08),
    ("right_shin", "r_knee", "r_foot", 0.06),
)


def _guard_array() -> np.ndarray:
    return np.array([GUARD[n] for n in POINTS], float)


def _smooth(x: np.ndarray) -> np.ndarray:
    return x * x * x * (10 - 15 * x + 6 * x * x)


def _animate(frames: int, keys: list[tuple[int, dict[str, tuple[float, float, float]]]],
             root: list[tuple[int, tuple[float, float, float]]]) -> tuple[np.ndarray, np.ndarray]:
    """Points (frames, points, 3) and root (frames, 3) from keyframes of point offsets and root (u, v, turn)."""
    base = _guard_array()
    pose_keys = [(0, np.zeros_like(base))]
    for f, mods in keys:
        off = np.zeros_like(base)
        for n, d in mods.items():
            off[P[n]] = d
        pose_keys.append((f, off))
    if pose_keys[-1][0] != frames - 1:
        pose_keys.append((frames - 1, np.zeros_like(base)))
    root_keys = [(0, (0.0, 0.0, 0.0))] + root
    if root_keys[-1][0] != frames - 1:
        root_keys.append((frames - 1, root_keys[-1][1]))
    pts = np.zeros((frames, len(POINTS), 3))
    rt = np.zeros((frames, 3))
    for seq, out in ((pose_keys, pts), (root_keys, rt)):
        for (f0, a), (f1, b) in zip(seq[:-1], seq[1:]):
            a = np.asarray(a, float)
            b = np.asarray(b, float)
            n = f1 - f0
            w = _smooth(np.arange(n + 1) / max(n, 1))
            shape = (-1,) + (1,) * a.ndim
            out[f0:f1 + 1] = a + (b - a) * w.reshape(shape)
    # place body points: offsets on the guard pose, rotated by the root turn, moved by the root
    body = base[None] + pts
    c, s = np.cos(rt[:, 2]), np.sin(rt[:, 2])
    u = body[..., 0]
    v = body[..., 1]
    world = np.stack([rt[:, :1] + c[:, None] * u - s[:, None] * v,
                      rt[:, 1:2] + s[:, None] * u + c[:, None] * v, body[..., 2]], -1)
    return world, rt


SPECS: list[dict] = []


def _spec(name: str, tags: tuple[str, ...], category: str, frames: int, keys=(), root=(), start=0, end=0,
          attack=None, defence=None) -> None:  # type: ignore[no-untyped-def]
    SPECS.append(dict(name=name, tags=tags, category=category, frames=frames, keys=list(keys), root=list(root),
                      start=start, end=end, attack=attack, defence=defence))


def _build_specs() -> None:
    if SPECS:
        return
    _spec("guard_0", ("guard", "transition"), "transition", 31)
    for name, d in (("step_forward", (0.3, 0, 0)), ("step_back", (-0.3, 0, 0)),
                    ("step_left", (0, 0.3, 0)), ("step_right", (0, -0.3, 0))):
        _spec(f"{name}_0", (name, "transition", "step"), "transition", 31,
              keys=[(15, {"l_foot": (d[0] * 0.5, d[1] * 0.5, 0.12)})], root=[(30, d)])
    _spec("turn_left_0", ("turn", "transition", "left"), "transition", 31, root=[(30, (0, 0, np.pi / 4))])
    _spec("turn_right_0", ("turn", "transition", "right"), "transition", 31, root=[(30, (0, 0, -np.pi / 4))])
    # attacks: hand extended at frame 12 (active 8..16)
    _spec("jab_0", ("jab", "attack", "left", "punch"), "attack", 25,
          keys=[(12, {"l_hand": (JAB_REACH - 0.25, -0.12, 0.05), "l_el": (0.35, -0.1, 0.25)})],
          attack=dict(part="left_hand", targets=("head",), directions=("front", "horizontal"), active=(8, 17)))
    _spec("straight_0", ("straight", "attack", "right", "punch"), "attack", 31,
          keys=[(15, {"r_hand": (0.65, 0.12, 0.1), "r_el": (0.4, 0.1, 0.25), "r_sh": (0.1, 0.05, 0.0)})],
          attack=dict(part="right_hand", targets=("head",), directions=("front",), active=(10, 20)))
    _spec("hook_0", ("hook", "attack", "left", "punch"), "attack", 31,
          keys=[(15, {"l_hand": (0.35, -0.25, 0.0), "l_el": (0.25, 0.0, 0.3)})],
          attack=dict(part="left_hand", targets=("head",), directions=("horizontal",), active=(10, 20)))
    _spec("body_shot_0", ("body_shot", "attack", "right", "punch"), "attack", 31,
          keys=[(15, {"r_hand": (0.45, 0.1, -0.35), "r_el": (0.3, 0.05, -0.1)})],
          attack=dict(part="right_hand", targets=("upper_torso", "lower_torso"), directions=("front", "upwards"), active=(10, 20)))
    _spec("duck_0", ("duck", "defence"), "defence", 31,
          keys=[(15, {n: (0.05, 0, -0.35) for n in ("chest", "neck", "head_top", "l_sh", "l_el", "l_hand", "r_sh", "r_el", "r_hand")}
                 | {"hips": (0, 0, -0.2)})],
          defence=dict(positions=("head", "upper_torso"), directions=("front", "horizontal")))
    _spec("jump_back_0", ("jump_back", "defence"), "defence", 31, root=[(30, (-0.5, 0, 0))],
          defence=dict(positions=("upper_torso", "lower_torso"), directions=("horizontal", "upwards")))
    _spec("block_0", ("block", "defence", "high"), "defence", 25,
          keys=[(12, {"l_hand": (0.0, -0.05, 0.15), "r_hand": (0.05, 0.05, 0.2)})],
          defence=dict(positions=("head",), directions=("front", "horizontal")))
    # reactions
    _spec("hit_head_0", ("hit_head", "reaction"), "reaction", 25,
          keys=[(8, {"neck": (-0.1, 0, 0), "head_top": (-0.15, 0, -0.02)})], root=[(24, (-0.15, 0, 0))])
    _spec("hit_body_0", ("hit_body", "reaction"), "reaction", 25,
          keys=[(8, {"chest": (-0.05, 0, -0.05), "neck": (-0.05, 0, -0.05)})], root=[(24, (-0.1, 0, 0))])
    _spec("stagger_0", ("stagger", "reaction", "back"), "reaction", 37, root=[(36, (-0.6, 0, 0))])
    lying = {"hips": (-0.5, 0, -0.85), "chest": (-0.85, 0, -1.2), "neck": (-1.05, 0, -1.4), "head_top": (-1.25, 0, -1.6),
             "l_sh": (-0.9, 0, -1.3), "l_el": (-0.9, 0, -1.05), "l_hand": (-1.0, 0, -1.35),
             "r_sh": (-0.9, 0, -1.3), "r_el": (-0.85, 0, -1.05), "r_hand": (-0.95, 0, -1.3),
             "l_hip": (-0.5, 0, -0.8), "l_knee": (-0.2, 0, -0.35), "l_foot": (0.2, 0, 0.0),
             "r_hip": (-0.5, 0, -0.8), "r_knee": (-0.1, 0, -0.35), "r_foot": (0.25, 0, 0.0)}
    _spec("fall_0", ("fall", "reaction"), "reaction", 61, keys=[(60, lying)], end=1)
    _spec("get_up_0", ("get_up", "reaction"), "reaction", 61, keys=[(0, lying)], start=1)


def build_toy_library(*, extra_steps: int = 0) -> MotionLibrary:
    """The toy library; ``extra_steps`` adds more step variants (for bigger branching factors)."""
    _build_specs()
    specs = list(SPECS)
    for k in range(extra_steps):
        ang = 2 * np.pi * (k + 0.5) / max(extra_steps, 1)
        d = (0.25 * np.cos(ang), 0.25 * np.sin(ang), 0.0)
        specs.append(dict(name=f"step_{k}", tags=("step_forward", "transition", "step"), category="transition", frames=29 + (k % 5),
                          keys=[(14, {"r_foot": (d[0] * 0.5, d[1] * 0.5, 0.1)})], root=[(28 + (k % 5), d)],
                          start=0, end=0, attack=None, defence=None))
    part_names = tuple(p[0] for p in PARTS)
    joint_names = ("Hips",) + tuple(n for n in POINTS if n != "hips")
    parents = (-1,) + (0,) * (len(joint_names) - 1)
    skeleton = Skeleton(joint_names, parents, np.vstack([[0, 1.0, 0], np.zeros((len(joint_names) - 1, 3))]))
    parts = tuple(BodyPart(n, P[a], P[b], r) for n, a, b, r in PARTS)
    actions: list[ActionInfo] = []
    roots, caps, joints, rots, heights = [], [], [], [], []
    offsets = [0]
    for i, sp in enumerate(specs):
        pts, rt = _animate(sp["frames"], sp["keys"], sp["root"])
        cap = np.stack([np.stack([pts[:, P[a]], pts[:, P[b]]], axis=1) for _, a, b, _ in PARTS], axis=1)
        att = None
        if sp["attack"]:
            a = sp["attack"]
            pi = part_names.index(a["part"])
            tip = cap[:, pi, 1]
            speed = np.linalg.norm(np.diff(tip, axis=0), axis=1) * FPS
            lo, hi = a["active"]
            att = AttackInfo(a["part"], a["targets"], a["directions"], (lo, hi), float(speed[lo:hi].max()),
                             float(tip[lo:hi, 0].max()))
        dfn = DefenceInfo(**sp["defence"]) if sp["defence"] else None
        actions.append(ActionInfo(i, sp["name"], sp["tags"], sp["category"], sp["start"], sp["end"], sp["frames"],
                                  (float(rt[-1, 0]), float(rt[-1, 1])), float(rt[-1, 2]), "toy", att, dfn))
        roots.append(rt)
        caps.append(cap)
        joints.append(pts)
        rots.append(np.broadcast_to(R.identity((1, 1)), (sp["frames"], len(joint_names), 4)))
        heights.append(pts[:, P["hips"], 2])
        offsets.append(offsets[-1] + sp["frames"])
    g = nx.MultiDiGraph()
    g.add_nodes_from([0, 1])
    for a in actions:
        g.add_edge(a.start_node, a.end_node, key=a.index)
    lib = MotionLibrary(
        name="toy", fps=FPS, skeleton=skeleton, parts=parts, actions=tuple(actions),
        offsets=np.array(offsets, np.int64),
        root=np.concatenate(roots).astype(np.float32),
        capsules=np.concatenate(caps).astype(np.float32),
        joints=np.concatenate(joints).astype(np.float32),
        rotations=np.concatenate(rots).astype(np.float32),
        root_height=np.concatenate(heights).astype(np.float32),
        graph=g, top_speed=1.2, attack_range=1.0, defence_range=3.0,
    )
    lib.table = automatic_table(lib)
    return lib


def automatic_table(lib: MotionLibrary) -> dict[tuple[int, int], float]:
    """S = n_matched / n_defence for every (defence, attack) pair (the paper's rule)."""
    table = {}
    for d in lib.actions:
        if d.defence is None:
            continue
        elems = set(d.defence.positions) | set(d.defence.directions)
        for a in lib.actions:
            if a.attack is None:
                continue
            matched = len(elems & (set(a.attack.targets) | set(a.attack.directions)))
            if matched:
                table[(d.index, a.index)] = matched / len(elems)
    return table
