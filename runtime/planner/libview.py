"""A motion library laid out for batched planning: padded per-action arrays and lookup tables.

``LibView`` is built once per library and story (the story's TABLE records
amend the combination table).  Every per-frame array is padded to the longest
action by repeating its last frame, so ``array[action, clip(frame, 0, dur)]``
works for any batch of (action, frame) pairs.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from compiler.compiled import CombinationRecord
from runtime.motion.library import MotionLibrary
from runtime.motion.vocabulary import SHORT_RANGE_ATTACKS

from . import constants as K

CATEGORY_CODES = {"attack": 0, "defence": 1, "transition": 2, "reaction": 3}
ATTACK, DEFENCE, TRANSITION, REACTION = 0, 1, 2, 3
CORE_PARTS = ("head", "upper_torso", "lower_torso")


@dataclass(eq=False)
class LibView:
    lib: MotionLibrary
    count: int
    dur: np.ndarray
    """(A,) ticks from the first to the last frame (frames - 1)."""
    start_node: np.ndarray
    end_node: np.ndarray
    category: np.ndarray
    """(A,) category codes (ATTACK, DEFENCE, TRANSITION, REACTION)."""
    choosable: np.ndarray
    """(A,) False for forced-only reactions."""
    short_range: np.ndarray
    """(A,) attacks scored with w_b_short."""
    is_catch: np.ndarray
    downed: np.ndarray
    """(A,) falling or getting up: cannot be struck (constants.DOWNED)."""
    reeling: np.ndarray
    """(A,) how hard a reaction rocks its performer (constants.SEVERITY), 0 for every other action."""
    root: np.ndarray
    """(A, F, 3) root (u, v, heading) padded."""
    caps: np.ndarray
    """(A, F, P, 2, 3) capsules in the action frame, padded."""
    radii: np.ndarray
    """(P,)"""
    part_weight: np.ndarray
    """(P,) w_part: head 2, torso 1, everything else 0."""
    core: np.ndarray
    """Indices of the core parts used for penetration tests."""
    strike_part: np.ndarray
    """(A,) part index of the striking part, -1 for non-attacks."""
    strike_other: np.ndarray
    """(A,) a catch's other hand (both hands grab: either may close on the runaway), -1 otherwise."""
    active: np.ndarray
    """(A, 2) active frames [first, last) of attacks."""
    tip: np.ndarray
    """(A, F, 3) the striking part's far end (its tip), padded; zeros for non-attacks."""
    tip_other: np.ndarray
    """(A, F, 3) the same for ``strike_other`` (zeros where there is none)."""
    impact_speed: np.ndarray
    """(A,) m/s."""
    aim: np.ndarray
    """(A, 2) the arc an attack's blow sweeps: the least and greatest floor bearing of the striking tip,
    seen from the action's start (radians off its start heading), over the active frames where the tip
    reaches at least ``constants.AIM_REACH_SHARE`` of its farthest from the root; zeros for non-attacks.
    A jab or a thrust sweeps a few degrees about the heading, a hook or a round kick tens of degrees
    from one side in (``libview.attack_aims``); pruning rule 2 asks the opponent to be near it."""
    node_ptr: np.ndarray
    """CSR over graph nodes: choosable actions starting at node n are node_idx[node_ptr[n]:node_ptr[n+1]]."""
    node_idx: np.ndarray
    variant_of: np.ndarray
    """(A,) the representative searched in this clip's place (itself when variants are off)."""
    kind_ptr: np.ndarray
    """CSR like node_ptr, over one clip per kind of action (see constants.FINE_PLIES)."""
    kind_idx: np.ndarray
    table: np.ndarray
    """(A, A) suitability S[defence, attack] (0 where no record)."""
    tags: tuple[frozenset[str], ...]
    base: tuple[str, ...]
    fall_speed: float
    stagger_speed: float
    attack_range: float
    action_range: np.ndarray
    """(A,) how far away an opponent may be for this attack to be launched: the library's attack
    range, or the attack's own reach when it reaches farther (a catch made at a run covers 2 m)."""
    defence_range: float
    start_pose: np.ndarray
    """(A, J, 3) root-relative joint positions of each action's first frame (response matching)."""
    cap_mid: np.ndarray
    """(A, F, P, 3) capsule midpoints, for the blows' per-part bounding spheres."""
    cap_half: np.ndarray
    """(A, F, P) capsule half-lengths."""
    pen_root: np.ndarray
    """(A, S, 2) the root's (u, v) at the penetration samples PENETRATION_STEP * (k + 1) (clamped)."""
    pen_extent: np.ndarray
    """(A, S) core_extent at the same samples."""
    body_extent: np.ndarray
    """(A, F) the same reach for every part: nothing of the body lies farther from the root."""
    core_extent: np.ndarray
    """(A, F) how far any core capsule reaches from the root's floor position at that frame
    (radius included): two bodies whose roots are farther apart than the sum cannot touch."""
    repeat_key: np.ndarray
    """(A,) what the recent-action penalty compares: the base tag of attacks and defences (a fighter
    who ducks three times running is repetitive whichever duck it was), the clip itself otherwise."""
    strike_limb: np.ndarray
    """(A, P) the striking part(s) of an attack and the limb behind them (a hand's forearm and upper
    arm, a foot's shin and thigh): what the solid rule lets into an opponent while the attack strikes
    (issue 10 item 1, ``solid_bounds``)."""
    solid_extent: np.ndarray
    """(A, S) ``body_extent`` at the penetration samples (the solid rule's broad phase, every part)."""

    # ---- lookups -------------------------------------------------------

    def mask(self, tags: tuple[str, ...]) -> np.ndarray:
        """(A,) actions that carry all of ``tags``."""
        want = set(tags)
        return np.array([want <= t for t in self.tags], bool)

    def with_tag(self, tag: str) -> np.ndarray:
        cache = self.__dict__.setdefault("_tag_cache", {})
        if tag not in cache:
            cache[tag] = np.flatnonzero(self.mask((tag,)))
        return cache[tag]

    def out_actions(self, node: int) -> np.ndarray:
        """The choices searched at a graph node (one per variant group), ascending."""
        return self.node_idx[self.node_ptr[node]:self.node_ptr[node + 1]]

    def variants(self, action: int) -> np.ndarray:
        """Every clip searched as ``action`` (its variant group), ascending."""
        return np.flatnonzero(self.variant_of == self.variant_of[action])

    @property
    def rest_node(self) -> int:
        """The guard pose: the node most choosable actions start from."""
        counts = np.diff(self.node_ptr)
        return int(np.argmax(counts))


def variant_groups(lib: MotionLibrary, frames: np.ndarray) -> np.ndarray:
    """For every action the lowest-index action of its variant group (see constants.VARIANT_TICKS)."""
    rep: dict[tuple, int] = {}
    out = np.arange(len(lib.actions))
    for a in lib.actions:
        key: tuple = (a.start_node, a.end_node, frozenset(a.tags), int(round((frames[a.index] - 1) / K.VARIANT_TICKS)),
                      int(round(a.displacement[0] / K.VARIANT_METRES)), int(round(a.displacement[1] / K.VARIANT_METRES)),
                      int(round(np.degrees(a.turn) / K.VARIANT_DEGREES)))
        if a.attack is not None:
            key += (a.attack.striking_part, frozenset(a.attack.targets), int(round(a.attack.reach / (K.VARIANT_METRES / 2))))
        out[a.index] = rep.setdefault(key, a.index)
    return out


KIND_REACH = 0.15
"""Attacks of one kind whose reaches differ by more than this (metres) stay separate kinds."""


def kind_representatives(lib: MotionLibrary, frames: np.ndarray, choosable: np.ndarray) -> np.ndarray:
    """(A,) True for one clip per kind of choosable action (same tags and graph nodes): the clip
    whose length is nearest the kind's median (the lower index on ties)."""
    groups: dict[tuple, list[int]] = {}
    for a in lib.actions:
        if choosable[a.index]:
            key: tuple = (a.start_node, a.end_node, frozenset(a.tags))
            if a.attack is not None:  # whether a blow lands depends on its reach: keep reaches apart
                key += (int(round(a.attack.reach / KIND_REACH)),)
            groups.setdefault(key, []).append(a.index)
    keep = np.zeros(len(lib.actions), bool)
    for members in groups.values():
        lengths = frames[members]
        median = float(np.median(lengths))
        best = min(members, key=lambda m: (abs(float(frames[m]) - median), m))
        keep[best] = True
    return keep


def build_view(lib: MotionLibrary, records: tuple[CombinationRecord, ...] = (), *, variants: bool = True) -> LibView:
    A = len(lib.actions)
    offsets = np.asarray(lib.offsets, np.int64)
    frames = np.diff(offsets)
    fmax = int(frames.max())
    pad = np.minimum(np.arange(fmax)[None, :], frames[:, None] - 1) + offsets[:-1, None]  # (A, F) rows
    root = lib.root[pad].astype(np.float64)
    caps = lib.capsules[pad].astype(np.float64)
    names = lib.part_names
    radii = np.array([p.radius for p in lib.parts], np.float64)
    part_weight = np.array([K.PART_WEIGHT.get(n, 0.0) for n in names])
    core = np.array([names.index(n) for n in CORE_PARTS if n in names], np.int64)

    category = np.array([CATEGORY_CODES[a.category] for a in lib.actions], np.int8)
    base = tuple(a.tags[0] for a in lib.actions)
    tags = tuple(frozenset(a.tags) for a in lib.actions)
    choosable = np.array([b not in K.FORCED_ONLY for b in base], bool)
    short = np.array([b in SHORT_RANGE_ATTACKS for b in base], bool)
    is_catch = np.array([b == "catch" for b in base], bool)
    downed = np.array([b in K.DOWNED for b in base], bool)
    reeling = np.array([max((v for k, v in K.SEVERITY.items() if k in t), default=0) if c == CATEGORY_CODES["reaction"]
                        else 0 for t, c in zip(tags, category)], np.int8)
    strike = np.full(A, -1, np.int64)
    active = np.zeros((A, 2), np.int64)
    impact = np.zeros(A)
    tip = np.zeros((A, fmax, 3))
    strike_other = np.full(A, -1, np.int64)
    tip_other = np.zeros((A, fmax, 3))
    for a in lib.actions:
        if a.attack is None or a.attack.striking_part not in names:
            if a.category == "attack":
                category[a.index] = CATEGORY_CODES["transition"]  # an attack with nothing to strike with
            continue
        pi = names.index(a.attack.striking_part)
        strike[a.index] = pi
        lo, hi = a.attack.active
        active[a.index] = (max(0, lo), min(hi, int(frames[a.index])))
        impact[a.index] = a.attack.impact_speed
        tip[a.index] = caps[a.index, :, pi, 1]
        if is_catch[a.index]:  # a two-handed grab: the other hand closes on the runaway as well
            hands = {"left_hand": "right_hand", "right_hand": "left_hand"}
            other = hands.get(a.attack.striking_part)
            if other in names:
                strike_other[a.index] = names.index(other)
                tip_other[a.index] = caps[a.index, :, strike_other[a.index], 1]

    start = np.asarray([a.start_node for a in lib.actions], np.int64)
    end = np.asarray([a.end_node for a in lib.actions], np.int64)
    n_nodes = int(max(start.max(), end.max())) + 1
    variant_of = variant_groups(lib, frames) if variants else np.arange(A)
    order = np.lexsort((np.arange(A), start))
    order = order[choosable[order] & (variant_of[order] == order)]
    counts = np.bincount(start[order], minlength=n_nodes)
    node_ptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    node_idx = order.astype(np.int64)
    kinds = kind_representatives(lib, frames, choosable)
    korder = np.lexsort((np.arange(A), start))
    korder = korder[kinds[korder]]
    kcounts = np.bincount(start[korder], minlength=n_nodes)
    kind_ptr = np.concatenate([[0], np.cumsum(kcounts)]).astype(np.int64)
    kind_idx = korder.astype(np.int64)

    table = np.zeros((A, A))
    for (d, a), s in lib.table.items():
        table[d, a] = s
    for rec in records:
        dm = np.array([set(rec.action) <= t for t in tags], bool)
        am = np.array([set(rec.against) <= t for t in tags], bool)
        table[np.ix_(dm, am)] = rec.value

    aim = attack_aims(root, tip, active, strike)

    speeds = impact[strike >= 0]
    fall_speed = float(np.quantile(speeds, K.FALL_QUANTILE)) if speeds.size else np.inf
    stagger_speed = float(np.quantile(speeds, K.STAGGER_QUANTILE)) if speeds.size else np.inf

    start_pose = lib.joints[offsets[:-1]].astype(np.float64)  # the action frame is root-relative already

    reach = max([a.attack.reach for a in lib.actions if a.attack is not None] or [0.0])
    attack_range = max(lib.attack_range, K.ATTACK_RANGE)
    # a weapon's reach widens the range: a sword reaches farther than a fist
    if "sword" in names and reach > 0:
        attack_range = max(attack_range, reach + K.WEAPON_MARGIN)
    cc = caps[:, :, core]  # (A, F, Pc, 2, 3)
    dx = cc[..., 0] - root[:, :, None, None, 0]
    dy = cc[..., 1] - root[:, :, None, None, 1]
    core_extent = (np.sqrt(dx * dx + dy * dy) + radii[core][None, None, :, None]).max(axis=(2, 3))
    bx = caps[..., 0] - root[:, :, None, None, 0]
    by = caps[..., 1] - root[:, :, None, None, 1]
    body_extent = (np.sqrt(bx * bx + by * by) + radii[None, None, :, None]).max(axis=(2, 3))
    cap_mid = 0.5 * (caps[:, :, :, 0] + caps[:, :, :, 1])
    cap_half = 0.5 * np.linalg.norm(caps[:, :, :, 1] - caps[:, :, :, 0], axis=-1)
    dur_a = frames - 1
    samples = max(int((dur_a.max() - 1) // K.PENETRATION_STEP), 1)
    grid = np.minimum((np.arange(samples)[None, :] + 1) * K.PENETRATION_STEP, dur_a[:, None])
    pen_root = root[np.arange(A)[:, None], grid, :2]
    pen_extent = core_extent[np.arange(A)[:, None], grid]
    action_range = np.full(A, attack_range)
    for a in lib.actions:
        if a.attack is not None:
            action_range[a.index] = max(attack_range, a.attack.reach)
    base_ids = {b: i for i, b in enumerate(sorted(set(base)))}
    repeat_key = np.array([base_ids[base[a]] if category[a] in (ATTACK, DEFENCE) else len(base_ids) + a
                           for a in range(A)], np.int64)
    return LibView(
        lib=lib, count=A, dur=(frames - 1).astype(np.int64), start_node=start, end_node=end,
        category=category, choosable=choosable, short_range=short, is_catch=is_catch, downed=downed, reeling=reeling,
        root=root, caps=caps, radii=radii, part_weight=part_weight, core=core,
        strike_part=strike, strike_other=strike_other, active=active, tip=tip, tip_other=tip_other,
        impact_speed=impact, aim=aim,
        node_ptr=node_ptr, node_idx=node_idx, variant_of=variant_of, kind_ptr=kind_ptr, kind_idx=kind_idx, table=table, tags=tags, base=base,
        fall_speed=fall_speed, stagger_speed=stagger_speed,
        attack_range=attack_range, action_range=action_range,
        defence_range=max(lib.defence_range, K.DEFENCE_RANGE),
        start_pose=start_pose, cap_mid=cap_mid, cap_half=cap_half, pen_root=pen_root, pen_extent=pen_extent,
        body_extent=body_extent, core_extent=core_extent, repeat_key=repeat_key,
        **solid_bounds(names, strike, strike_other, body_extent, grid),
    )


def attack_aims(root: np.ndarray, tip: np.ndarray, active: np.ndarray, strike: np.ndarray) -> np.ndarray:
    """Each attack's arc (``LibView.aim``), seen from the action's start (the action frame's origin,
    heading 0), so that a step in or a turn on the way counts; the frames where the tip is drawn in
    (a kick's chambered foot beside the hip) are left out: they cannot reach an opponent in range."""
    aim = np.zeros((len(strike), 2))
    for a in np.flatnonzero(strike >= 0):
        lo, hi = int(active[a, 0]), int(active[a, 1])
        if hi <= lo:
            continue
        rel = tip[a, lo:hi, :2] - root[a, lo:hi, :2]
        ext = np.hypot(rel[:, 0], rel[:, 1])
        far = ext >= K.AIM_REACH_SHARE * ext.max()
        bearing = np.unwrap(np.arctan2(tip[a, lo:hi, 1], tip[a, lo:hi, 0]))[far]
        aim[a] = bearing.min(), bearing.max()
    return aim


# ---- a phase's motions (issue 12 item 7) ----------------------------------


def chosen_from(view: LibView, motions: tuple[str, ...]) -> LibView:
    """The view of a character whose phase chooses only from the libraries ``motions`` of its mixed
    library (``From 0:08, RUNNER fights with the boxing motions.``; ``Phase.motions``); ``view`` itself
    for an empty ``motions``.  The same arrays, so an action index means the same clip in both: only the
    choices searched at each node differ (``restrict``).  Built once per view and motions."""
    base = view.__dict__.get("_base", view)
    if not motions:
        return base
    cache = base.__dict__.setdefault("_motions_cache", {})
    if motions not in cache:
        cache[motions] = restrict(base, base.lib.from_libraries(motions))
        cache[motions].__dict__["_base"] = base
    return cache[motions]


def restrict(view: LibView, allowed: np.ndarray) -> LibView:
    """``view`` searching only the choosable actions ``allowed``, and, at a node where none of them
    starts (a runner mid-stride when it is told to box), the actions of the others that bring it
    nearer, in actions, to a node where one does: the way to where the libraries' poses meet
    (``graph.join_libraries``), so the character is never left without a choice."""
    A = view.count
    n_nodes = len(view.node_ptr) - 1
    choosable = view.choosable
    mine = choosable & allowed
    if not mine.any():  # nothing of those libraries to choose (the compiler refuses such a library)
        return view
    start, end = view.start_node, view.end_node
    has = np.bincount(start[mine], minlength=n_nodes) > 0
    far = n_nodes + 1
    dist = np.where(has, 0, far)
    for _ in range(n_nodes):  # shortest paths, in actions, over the choosable edges
        new = dist.copy()
        np.minimum.at(new, start[choosable], np.minimum(dist[end[choosable]] + 1, far))
        if np.array_equal(new, dist):
            break
        dist = new
    keep = mine | (choosable & ~has[start] & (dist[end] < dist[start]))
    # variant groups of the clips kept only (a running and a boxing step may be variants of one another),
    # each searched by its lowest kept clip; a choosable clip left out is a group of its own, and the
    # forced reactions keep theirs
    variant_of = np.where(choosable, np.arange(A), view.variant_of)
    for g in np.unique(view.variant_of[keep]):
        members = np.flatnonzero((view.variant_of == g) & keep)
        variant_of[members] = members[0]
    order = np.lexsort((np.arange(A), start))
    order = order[keep[order] & (variant_of[order] == order)]
    node_ptr = np.concatenate([[0], np.cumsum(np.bincount(start[order], minlength=n_nodes))]).astype(np.int64)
    kinds = kind_representatives(view.lib, view.dur + 1, keep)
    korder = np.lexsort((np.arange(A), start))
    korder = korder[kinds[korder]]
    kind_ptr = np.concatenate([[0], np.cumsum(np.bincount(start[korder], minlength=n_nodes))]).astype(np.int64)
    return dataclasses.replace(view, node_ptr=node_ptr, node_idx=order.astype(np.int64), kind_ptr=kind_ptr,
                               kind_idx=korder.astype(np.int64), variant_of=variant_of)


# ---- gathers and bounds for the hot loops (issue 14) ---------------------


def frame_rows(table: np.ndarray, act: np.ndarray, frame: np.ndarray) -> np.ndarray:
    """``table[act, frame]`` of a per-frame table (A, F, ...), the same values by one ``np.take`` on
    the flattened table: numpy's gather with two index arrays is several times slower (measured
    10x on 200,000 rows of ``root``), and the planner gathers per frame in every step."""
    a, f = table.shape[:2]
    return np.take(table.reshape((a * f,) + table.shape[2:]), act * f + frame, axis=0)


def frame_part_rows(table: np.ndarray, act: np.ndarray, frame: np.ndarray, part: np.ndarray) -> np.ndarray:
    """``table[act, frame, part]`` of a per-frame, per-part table (A, F, P, ...), like ``frame_rows``."""
    a, f, p = table.shape[:3]
    return np.take(table.reshape((a * f * p,) + table.shape[3:]), (act * f + frame) * p + part, axis=0)


LIMBS = (("upper_arm", "lower_arm", "hand"), ("thigh", "shin", "foot"))
"""The parts of an arm and of a leg, from the body to the tip (the motion vocabulary's names)."""


def limb_of(part: str) -> tuple[str, ...]:
    """The part and, for a hand or a foot, the rest of its limb (``left_hand``: the left forearm and
    upper arm too); anything else (a sword, a head) is only itself."""
    side, _, rest = part.partition("_")
    for limb in LIMBS:
        if side in ("left", "right") and rest == limb[-1]:
            return tuple(f"{side}_{x}" for x in limb)
    return (part,)


def solid_bounds(names: tuple[str, ...] | list[str], strike: np.ndarray, strike_other: np.ndarray,
                 body_extent: np.ndarray, grid: np.ndarray) -> dict[str, np.ndarray]:
    """The solid rule's precomputed tables (issue 10 item 1): each attack's striking limb(s) and the
    body's reach at the penetration samples."""
    A = strike.shape[0]
    names = list(names)
    strike_limb = np.zeros((A, len(names)), bool)
    for sp in (strike, strike_other):
        for a in np.flatnonzero(sp >= 0):
            strike_limb[a, [names.index(n) for n in limb_of(names[sp[a]]) if n in names]] = True
    return {"strike_limb": strike_limb, "solid_extent": body_extent[np.arange(A)[:, None], grid]}
