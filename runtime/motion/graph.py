"""The action-level motion graph: nodes are groups of similar start/end poses, edges are actions.

NOTES.md, pipeline step 3.  Every action has a start pose (its first frame)
and an end pose (its last frame, which is the next action's first frame in
the session).  A pose is described *relative to the root*: joint positions
with the root's floor point at the origin, turned to the body's heading, and
joint velocities in the same axes (so a standing guard and the same guard
while stepping differ).  The distance of two poses is

    d = rms_j |x_j - x'_j| + VELOCITY_WEIGHT * rms_j |v_j - v'_j|

(metres; rms over joints; divided by the body's size).  Poses are grouped by
average-linkage clustering: two groups merge while their mean pairwise
distance is at most ``POSE_THRESHOLD``.  Each group is a node; each action an
edge from the node of its start pose to the node of its end pose.

The planner never chooses the forced reactions (``vocabulary.FORCED_ONLY``: they
follow a hit), so every node an action ends at must have a *choosable* action leaving
it.  Pruning, repeated until nothing changes:

1. a dead end (a node with no choosable action out) joins the nearest node
   that has one, if their groups are within ``JOIN_FACTOR`` x the threshold
   (the planner's cross-fade hides the step); otherwise the actions ending
   there are dropped;
2. only the largest strongly connected component (the one holding the most
   actions; over all edges, forced ones included: a fall leads to the lying
   node, getting up leads back) is kept; actions outside it are dropped and
   reported.

When that would drop more than half of a (small, imported) library, dead
ends join their nearest node whatever the distance, with a warning; when
that still keeps less than half (takes of one performer recorded apart,
whose poses never meet: a walk cycle, a guard), every node outside the main
component joins its nearest node inside it, with a warning (the planner's
cross-fade blends the two poses).  So does a library that would lose a whole take (``pose_keys``
name each pose's session): a take none of whose actions the main component keeps was recorded apart
(a walk take cut into gait cycles loops on its own touchdown pose, which no guard meets), not cut
wrong; its far dead ends are still dropped.  Actions borrowed from another library (``foreign``) are linked
first: their outer poses join the nearest pose group of the library's own (``join_foreign``); so are the
libraries of a mixed library, at their nearest poses when none are shared (``join_libraries``).  Nodes
are numbered by the number of choosable actions leaving them, most first
(node 0 is the guard).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from .library import MotionLibrary
from .vocabulary import FORCED_ONLY

__all__ = ["GraphPlan", "JOIN_FACTOR", "join_foreign", "join_libraries", "POSE_THRESHOLD", "VELOCITY_WEIGHT", "group_poses",
           "plan_graph", "pose_distances", "pose_features", "to_networkx"]

POSE_THRESHOLD = 0.15
"""Metres (body size 1): poses whose groups' mean distance is at most this share a node.  Coarse, as the
paper's graphs are (about a hundred actions a node): a boxer's or fencer's stances stay apart (the feet
differ), high and low guards of one stance share a node (the planner's cross-fade blends the fists), and a
runner's touchdowns group by speed."""
VELOCITY_WEIGHT = 0.05
"""Seconds: a joint velocity difference of 1 m/s counts as a position difference of 0.05 m."""
JOIN_FACTOR = 1.5
"""A dead-end node joins the nearest node with a way out when within this many thresholds."""
MIN_KEEP = 0.5
"""Pruning that would keep less than this fraction of the actions joins dead ends at any distance."""


def pose_features(joints: np.ndarray, root: np.ndarray, frame: int, fps: float) -> np.ndarray:
    """(2, J, 3) root-relative joint positions and velocities of one frame of an action.

    ``joints`` (n, J, 3) and ``root`` (n, 3) are the action's rows in its action
    frame; ``frame`` is 0 (start pose) or -1 (end pose).
    """
    n = len(joints)
    k = frame % n
    u, v, phi = root[k]
    c, s = np.cos(phi), np.sin(phi)

    def turn(x: np.ndarray) -> np.ndarray:
        return np.stack([c * x[..., 0] + s * x[..., 1], -s * x[..., 0] + c * x[..., 1], x[..., 2]], axis=-1)

    pos = joints[k] - np.array([u, v, 0.0])
    if n >= 2:
        a, b = (k, k + 1) if k + 1 < n else (k - 1, k)
        vel = (joints[b] - joints[a]) * fps
    else:
        vel = np.zeros_like(pos)
    return np.stack([turn(pos), turn(vel)])


def pose_distances(features: np.ndarray, size: float = 1.0) -> np.ndarray:
    """(n, n) pose distances (module docstring) of ``features`` (n, 2, J, 3), divided by ``size``."""
    pos = features[:, 0].reshape(len(features), -1, 3)
    vel = features[:, 1].reshape(len(features), -1, 3)

    def rms(x: np.ndarray) -> np.ndarray:
        # |a - b|^2 summed over joints, via the Gram matrix, without an (n, n, J, 3) array
        flat = x.reshape(len(x), -1)
        sq = (flat ** 2).sum(1)
        d2 = np.maximum(sq[:, None] + sq[None, :] - 2 * flat @ flat.T, 0.0)
        return np.sqrt(d2 / max(x.shape[1], 1))

    return (rms(pos) + VELOCITY_WEIGHT * rms(vel)) / size


def group_poses(dist: np.ndarray, threshold: float = POSE_THRESHOLD) -> np.ndarray:
    """(n,) group labels by average-linkage clustering of a distance matrix (deterministic)."""
    n = len(dist)
    if n == 0:
        return np.zeros(0, np.int64)
    D = np.array(dist, dtype=float)
    np.fill_diagonal(D, np.inf)
    size = np.ones(n)
    label = np.arange(n)
    alive = np.ones(n, bool)
    while True:
        flat = int(np.argmin(D))
        i, j = divmod(flat, n)
        if not np.isfinite(D[i, j]) or D[i, j] > threshold:
            break
        i, j = min(i, j), max(i, j)
        row = (size[i] * D[i] + size[j] * D[j]) / (size[i] + size[j])  # Lance-Williams, average linkage
        D[i], D[:, i] = row, row
        D[i, i] = np.inf
        D[j], D[:, j] = np.inf, np.inf
        size[i] += size[j]
        alive[j] = False
        label[label == j] = i
    _, out = np.unique(label, return_inverse=True)
    return out.astype(np.int64)


@dataclass
class GraphPlan:
    """What ``plan_graph`` decided: node of each action's start and end, which actions stay, and why."""

    start: np.ndarray
    """(A,) node of each action's first frame (renumbered, -1 for dropped actions)."""
    end: np.ndarray
    keep: np.ndarray
    """(A,) bool."""
    nodes: int
    groups: int
    """Pose groups before pruning."""
    components: list[tuple[int, int]] = field(default_factory=list)
    """(nodes, actions) of each strongly connected component before pruning, largest first."""
    joined: list[tuple[int, int, float]] = field(default_factory=list)
    """(group, into group, distance / threshold) of each dead end joined to another node."""
    dropped: dict[int, str] = field(default_factory=dict)
    """Action index -> why it was dropped."""
    warnings: list[str] = field(default_factory=list)


def plan_graph(start_features: np.ndarray, end_features: np.ndarray, choosable: Sequence[bool],
               *, pose_keys: Sequence[tuple[object, object]] | None = None, size: float = 1.0,
               threshold: float = POSE_THRESHOLD, foreign: Sequence[bool] | None = None,
               library: Sequence[int] | None = None) -> GraphPlan:
    """Group the start and end poses of A actions into nodes and prune dead ends (module docstring).

    ``start_features``/``end_features``: (A, 2, J, 3) from ``pose_features``.
    ``pose_keys`` (optional): per action, hashable names of its start and end
    frames (session, frame); poses with the same name are the same pose.
    ``foreign`` (optional): per action, whether it was borrowed from another library
    (``join_foreign``: its outer poses join the nearest of the library's own).
    ``library`` (optional): per action, which library of a mixed one it comes from (``join_libraries``).
    """
    A = len(start_features)
    choosable = np.asarray(choosable, bool)
    if A == 0:
        return GraphPlan(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, bool), 0, 0)
    # one feature row per distinct pose
    keys: list[object] = []
    index: dict[object, int] = {}
    feats = []
    ref = np.zeros((A, 2), np.int64)
    for a in range(A):
        for side, f in ((0, start_features[a]), (1, end_features[a])):
            key = pose_keys[a][side] if pose_keys is not None else (a, side)
            if key not in index:
                index[key] = len(keys)
                keys.append(key)
                feats.append(f)
            ref[a, side] = index[key]
    dist = pose_distances(np.stack(feats), size)
    group = group_poses(dist, threshold)
    G = int(group.max()) + 1
    node = group[ref]  # (A, 2)
    members = [np.flatnonzero(group == g) for g in range(G)]
    plan = GraphPlan(np.zeros(A, np.int64), np.zeros(A, np.int64), np.ones(A, bool), 0, G)

    def group_distance(g: int, h: int) -> float:
        return float(dist[np.ix_(members[g], members[h])].mean())

    if library is not None and len(set(library)) > 1:
        node = join_libraries(node, ref, np.asarray(library), np.asarray(choosable, bool), group, group_distance,
                              plan, threshold)
    apart: set[int] = set()
    if foreign is not None and any(foreign) and not all(foreign):
        node, apart = join_foreign(node, ref, np.asarray(foreign, bool), group, group_distance, plan, threshold)

    graph0 = _multigraph(node, np.ones(A, bool))
    plan.components = sorted(((len(c), sum(1 for a in range(A) if node[a, 0] in c and node[a, 1] in c))
                              for c in nx.strongly_connected_components(graph0)), reverse=True)

    def prune(join_any: bool, bridge: bool = False) -> tuple[np.ndarray, np.ndarray, list[tuple[int, int, float]],
                                                              dict[int, str]]:
        nd = node.copy()
        keep = np.ones(A, bool)
        joined: list[tuple[int, int, float]] = []
        dropped: dict[int, str] = {}
        alias = np.arange(G)
        for _ in range(4 * G + 4):
            changed = False
            out = np.bincount(nd[keep & choosable, 0], minlength=G)
            dead = sorted(set(int(x) for x in nd[keep, 1]) - set(np.flatnonzero(out > 0).tolist()))
            for g in dead:
                exits = [h for h in np.flatnonzero(out > 0) if h != g]
                if not exits:
                    continue
                best = min(exits, key=lambda h: (group_distance(g, h), h))
                d = group_distance(g, best) / threshold
                if d <= JOIN_FACTOR or join_any:
                    nd[nd == g] = best
                    alias[alias == g] = best
                    joined.append((g, int(best), d))
                    out = np.bincount(nd[keep & choosable, 0], minlength=G)
                else:
                    for a in np.flatnonzero(keep & (nd[:, 1] == g)):
                        keep[a] = False
                        dropped[int(a)] = "it ends in a pose no choosable action starts from"
                changed = True
            if not (keep & choosable).any():
                break
            gr = _multigraph(nd, keep)
            comps = list(nx.strongly_connected_components(gr))
            inside = [int(np.sum(keep & np.isin(nd[:, 0], list(c)) & np.isin(nd[:, 1], list(c)))) for c in comps]
            main = comps[min(range(len(comps)), key=lambda k: (-inside[k], -len(comps[k]), min(comps[k])))] \
                if comps else set()
            outside = sorted(set(int(x) for x in nd[keep].ravel()) - set(main))
            bridged = [g for g in outside if g not in apart]
            if bridge and bridged and main:
                # takes that never meet the main component's poses (a walk cycle, a guard): each of their
                # poses joins the nearest pose of the main component (a borrowed chain's inner pose, the
                # floor between a fall and its get-up, stays apart: its ends join)
                for g in bridged:
                    best = min(main, key=lambda h: (group_distance(g, h), h))
                    nd[nd == g] = best
                    alias[alias == g] = best
                    joined.append((g, int(best), group_distance(g, best) / threshold))
                continue
            for a in np.flatnonzero(keep):
                if nd[a, 0] not in main or nd[a, 1] not in main:
                    keep[a] = False
                    dropped[int(a)] = "it is outside the graph's main strongly connected component"
                    changed = True
            if not changed:
                break
        return nd, keep, joined, dropped

    nd, keep, joined, dropped = prune(False)
    if keep.sum() < MIN_KEEP * A:
        nd2, keep2, joined2, dropped2 = prune(True)
        if keep2.sum() > keep.sum():
            far = [j for j in joined2 if j[2] > JOIN_FACTOR]
            plan.warnings.append(
                f"the poses of this library seldom recur: {len(far)} dead end(s) joined to poses up to "
                f"{max([j[2] for j in far] or [0]):.1f} x the pose threshold away to keep {int(keep2.sum())} of {A} actions")
            nd, keep, joined, dropped = nd2, keep2, joined2, dropped2
    if keep.sum() < MIN_KEEP * A or _lost_take(pose_keys, keep, choosable):
        nd3, keep3, joined3, dropped3 = prune(bool(keep.sum() < MIN_KEEP * A), bridge=True)
        if keep3.sum() > keep.sum():
            plan.warnings.append(
                f"the takes of this library seldom meet: the poses of {len(set(g for g, _, _ in joined3))} "
                f"node(s) outside the main component joined their nearest pose in it (up to "
                f"{max([j[2] for j in joined3] or [0]):.1f} x the pose threshold) to keep {int(keep3.sum())} "
                f"of {A} actions")
            nd, keep, joined, dropped = nd3, keep3, joined3, dropped3
    # renumber: most choosable actions out first
    used = sorted(set(int(x) for x in nd[keep].ravel()))
    counts = {g: int(np.sum(keep & choosable & (nd[:, 0] == g))) for g in used}
    order = sorted(used, key=lambda g: (-counts[g], g))
    new = {g: i for i, g in enumerate(order)}
    plan.start = np.array([new[int(nd[a, 0])] if keep[a] else -1 for a in range(A)], np.int64)
    plan.end = np.array([new[int(nd[a, 1])] if keep[a] else -1 for a in range(A)], np.int64)
    plan.keep = keep
    plan.nodes = len(order)
    plan.joined = plan.joined + joined
    plan.dropped = dropped
    if dropped:
        plan.warnings.append(f"{len(dropped)} of {A} actions dropped from the motion graph "
                             f"({', '.join(sorted(set(dropped.values())))})")
    return plan


def _lost_take(pose_keys: Sequence[tuple[object, object]] | None, keep: np.ndarray, choosable: np.ndarray) -> bool:
    """Whether a session (the first item of a ``(session, frame)`` pose key) with a choosable action
    keeps none of its actions."""
    if pose_keys is None:
        return False
    sessions: dict[object, bool] = {}
    for a, (start, _) in enumerate(pose_keys):
        if not (isinstance(start, tuple) and start):
            return False
        if choosable[a]:
            sessions[start[0]] = sessions.get(start[0], False) or bool(keep[a])
    return not all(sessions.values())


def join_libraries(node: np.ndarray, ref: np.ndarray, library: np.ndarray, choosable: np.ndarray,
                   group: np.ndarray, group_distance: Callable[[int, int], float], plan: GraphPlan,
                   threshold: float) -> np.ndarray:
    """Link the libraries of a mixed one (``running+boxing``) where their poses meet.

    When no pose group holds poses of both a library and the ones before it, the nearest pair of groups
    (mean pose distance), one of each, becomes one node; only groups that are *hubs* of their library
    are paired (a choosable action of it starts there and an action of it ends there), so that the link
    lies inside each library's own graph.  Groups the clustering already shares link the libraries
    where they meet at any pose.  The planner's cross-fade blends the two poses of a joined node.
    """
    out = node.copy()
    libs = sorted(set(int(x) for x in library))

    def groups_of(sel: np.ndarray, hubs: bool) -> set[int]:
        if not hubs:
            return {int(g) for g in out[sel].ravel()}
        starts = {int(g) for g in out[sel & choosable, 0]}
        ends = {int(g) for g in out[sel, 1]}
        return starts & ends

    for k, lib in enumerate(libs[1:], start=1):
        before = np.isin(library, libs[:k])
        mine = library == lib
        if groups_of(before, False) & groups_of(mine, False):
            continue
        a, b = sorted(groups_of(before, True)), sorted(groups_of(mine, True))
        if not a or not b:
            continue
        d, ga, gb = min((group_distance(g, h), g, h) for g in a for h in b)
        out[out == gb] = ga
        plan.joined.append((gb, ga, d / threshold))
        plan.warnings.append(f"the mixed libraries' poses meet nowhere within the pose threshold: linked at their "
                             f"nearest poses ({d / threshold:.1f} x the threshold apart)")
    return out


def join_foreign(node: np.ndarray, ref: np.ndarray, foreign: np.ndarray, group: np.ndarray,
                 group_distance: Callable[[int, int], float], plan: GraphPlan,
                 threshold: float) -> tuple[np.ndarray, set[int]]:
    """Link borrowed actions into the graph where their poses meet the library's own.

    A pose group made only of borrowed poses joins the nearest group holding a pose of the library's
    own (mean pose distance), however far: a borrowed reaction starts from (and returns to) the
    performer's nearest guard, and the planner's cross-fade blends the two.  A borrowed pose that is
    both the end of one borrowed action and the start of another (the floor between a fall and its
    get-up) stays a node of its own, so the chain is played through; the groups of such poses are
    returned with the new nodes, for the pruning to keep apart.
    """
    native_poses = set(ref[~foreign].ravel().tolist())
    inner = set(ref[foreign, 0].tolist()) & set(ref[foreign, 1].tolist())
    native_groups = sorted({int(group[p]) for p in native_poses})
    out = node.copy()
    apart: set[int] = set()
    for g in sorted({int(group[p]) for p in ref[foreign].ravel().tolist()}):
        poses = set(np.flatnonzero(group == g).tolist())
        if g in native_groups:
            continue
        if poses & inner:
            apart.add(g)
            continue
        best = min(native_groups, key=lambda h: (group_distance(g, h), h))
        out[node == g] = best
        plan.joined.append((g, best, group_distance(g, best) / threshold))
    return out, apart


def _multigraph(node: np.ndarray, keep: np.ndarray) -> nx.MultiDiGraph:
    g = nx.MultiDiGraph()
    g.add_nodes_from(int(x) for x in np.unique(node[keep]))
    for a in np.flatnonzero(keep):
        g.add_edge(int(node[a, 0]), int(node[a, 1]), key=int(a))
    return g


def to_networkx(lib: MotionLibrary) -> nx.MultiDiGraph:
    """The library's graph: nodes are pose groups, edges (key = action index) carry the action's metadata
    and views (not copies) of its per-frame arrays."""
    g = nx.MultiDiGraph()
    n_nodes = 1 + max([max(a.start_node, a.end_node) for a in lib.actions] or [-1])
    for n in range(n_nodes):
        g.add_node(n, actions_out=0, choosable_out=0)
    for a in lib.actions:
        rows = lib.rows(a.index)
        choosable = a.base not in FORCED_ONLY
        g.add_edge(a.start_node, a.end_node, key=a.index, name=a.name, tags=a.tags, category=a.category,
                   frames=a.frames, duration=(a.frames - 1) / lib.fps, displacement=a.displacement, turn=a.turn,
                   choosable=choosable, attack=a.attack, defence=a.defence, rows=rows,
                   root=lib.root[rows], capsules=lib.capsules[rows])
        g.nodes[a.start_node]["actions_out"] += 1
        g.nodes[a.start_node]["choosable_out"] += int(choosable)
    return g
