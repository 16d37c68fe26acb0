"""How deep a landed blow's striking part goes into the body it hits, over the strike's remaining frames.

Issue 10 item 2: "a blow that lands ends at the body it hits: the striking
hand, foot or sword goes no deeper than 3 cm".  For every ``hit`` and
``catch`` event (and apart, every ``blocked`` one) of timeline.json: the
attacker's striking part is found from what the timeline says of the striking
action (its tags: a punch's hand or a kick's foot on the side named, a
swordsman's blade) or, failing that, as the hand or foot whose far end moved
fastest over the frames just before the event (a catch: both hands); its capsule is measured against every capsule of
the victim, frame by frame, from the event's frame to the end of the
attacker's action that struck (timeline.json ``actions``); the depth is
``r1 + r2 - distance`` of the two segments.  For a catch, also how far the
hands are off the body while they close on it (``HOLD_SECONDS``): the largest
gap of either hand to the runaway's nearest capsule.  Nothing of the planner is used:
only the output files, through ``load``, and our own segment distance.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .geometry import segment_segment_distance
from .load import Character, Scene

END_PARTS = ("left_hand", "right_hand", "left_foot", "right_foot", "sword")
"""Parts that can strike: the blow's striking part is one of these."""

LIMIT = 0.03
"""Issue 10: the striking part no deeper than 3 cm in the struck body."""

HOLD_SECONDS = 0.15
"""A catch's hands are followed for this long after the event (the grip closing): each one's gap to the
runaway's nearest capsule (negative depth) says whether it rests on the body or floats off it."""

SPEED_FRAMES = 2
"""The striking part is the end part whose far end moved most over this many frames before the event."""


def _action_at(c: Character, time: float) -> dict[str, Any] | None:
    best = None
    for a in c.actions:
        if float(a["start"]) <= time + 1e-9:
            best = a
    return best


def striking_parts(scene: Scene, a: Character, f0: int, kind: str, tags: list[str]) -> list[int]:
    """The attacker's striking part(s) at frame f0: both hands for a catch; a punch's hand and a kick's foot
    on the side its tags name; a sword's blade for any other attack of a swordsman; else the end part whose
    far end moved most over the ``SPEED_FRAMES`` before the event."""
    names = a.part_names
    if kind == "catch":
        return [names.index(n) for n in ("left_hand", "right_hand") if n in names]
    limb = "hand" if "punch" in tags else ("foot" if "kick" in tags else None)
    sides = [sd for sd in ("left", "right") if sd in tags]
    if limb and len(sides) == 1 and f"{sides[0]}_{limb}" in names:
        return [names.index(f"{sides[0]}_{limb}")]
    if limb is None and "sword" in names:
        return [names.index("sword")]
    cand = [i for i, n in enumerate(names) if n in END_PARTS and (limb is None or n.endswith(limb))]
    if not cand:
        return []
    fa = max(f0 - SPEED_FRAMES, 0)
    tip = a.capsules[:, cand, 1]
    travel = np.linalg.norm(tip[f0] - tip[fa], axis=-1)
    return [cand[int(np.argmax(travel))]]


def strike_depths(scene: Scene) -> dict[str, Any]:
    """Per hit, catch and block: the deepest the striking part goes into the victim from the event to the end
    of the striking action; and per story the deepest over landed blows and how many exceed ``LIMIT``."""
    names = {c.name: c for c in scene.characters}
    rows = []
    for e in scene.events:
        kind = e.get("kind")
        if kind not in ("hit", "blocked", "catch") or e.get("other") not in names or e.get("who") not in names:
            continue
        a, v = names[e["who"]], names[e["other"]]
        t = float(e["time"])
        f0 = min(int(round(t * scene.fps)), scene.frame_count - 1)
        act = _action_at(a, t)
        end = float(act["end"]) if act else t
        f1 = min(scene.frame_count - 1, max(f0, int(np.floor(end * scene.fps + 1e-9))))
        fr = np.arange(f0, f1 + 1)
        fr = fr[a.visible[fr] & v.visible[fr]]
        sp = striking_parts(scene, a, f0, kind, list(act.get("tags", [])) if act else [])
        if fr.size == 0 or not sp:
            continue
        A = a.capsules[fr][:, sp]
        B = v.capsules[fr]
        d = segment_segment_distance(A[:, :, None, 0], A[:, :, None, 1], B[:, None, :, 0], B[:, None, :, 1])
        dep = a.radii[sp][None, :, None] + v.radii[None, None, :] - d   # (n, S, P)
        per = dep.reshape(fr.size, -1).max(axis=1)
        k = int(np.argmax(per))
        si, pj = np.unravel_index(int(np.argmax(dep[k])), dep[k].shape)
        hold_gap = None
        if kind == "catch":  # per frame of the hold, the worse of the two hands' gaps to the body
            nh = max(1, min(fr.size, int(round(HOLD_SECONDS * scene.fps)) + 1))
            hold_gap = round(float((-dep[:nh].max(axis=2)).max()), 4)
        rows.append({"time": round(t, 3), "kind": kind, "hold_gap_m": hold_gap, "who": a.name, "other": v.name,
                     "action": act["action"] if act else None, "striking_part": a.part_names[sp[si]],
                     "struck_part": v.part_names[pj], "frames": int(fr.size),
                     "depth_at_event_m": round(float(per[0]), 4), "deepest_m": round(float(per[k]), 4),
                     "deepest_time": round(float(fr[k] / scene.fps), 3)})
    landed = [r for r in rows if r["kind"] != "blocked"]
    blocked = [r for r in rows if r["kind"] == "blocked"]
    worst = max(landed, key=lambda r: r["deepest_m"], default=None)
    return {"events": rows, "landed": len(landed),
            "landed_deeper_than_3cm": sum(r["deepest_m"] > LIMIT for r in landed),
            "deepest_m": worst["deepest_m"] if worst else None, "deepest": worst,
            "catches": sum(r["kind"] == "catch" for r in rows),
            "catch_hold_gap_m": max((r["hold_gap_m"] for r in rows if r["kind"] == "catch"), default=None),
            "blocked": len(blocked), "blocked_deeper_than_3cm": sum(r["deepest_m"] > LIMIT for r in blocked),
            "blocked_deepest_m": max((r["deepest_m"] for r in blocked), default=None)}
