"""Borrowed reactions: an imported library with no falls or staggers plays the built-in library's.

Issue 12, item 6.  Real takes rarely hold a performer being knocked down, yet the planner needs a
reaction for every blow that lands (``planner.contact.RESPONSE_CHAIN``).  When the performer's own
takes give no reaction, the library borrows one stretch of each kind in ``BORROW_KINDS`` from the
first take that holds it of the built-in library of its vocabulary (``BORROW_FROM``: boxing's for a
boxing library, sword's for a sword library), retargeted to the performer's
skeleton (``runtime.motion.retarget``), and builds again with them: they join its motion graph at the
performer's nearest poses (``graph.join_foreign``) and ``meta["borrowed"]`` says so (``motions info``:
``reactions: 6 borrowed from boxing``, ``... from sword``).  A fall brings the get-up that follows it in the session, so
the fallen body stands again.

What is borrowed is fixed by the built-in session and this code (no randomness), so the same takes
give the same library.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .annotations import ActionAnnotation
from .library import BodyPart
from .retarget import retarget
from .skeleton import Motion

__all__ = ["BORROW_FOR", "BORROW_FROM", "BORROW_KINDS", "borrowed_sessions"]

BORROW_FROM: dict[str, str] = {"boxing": "boxing", "sword": "sword"}
"""Per vocabulary of the importing library, the built-in library whose reactions it borrows: reactions
of the same kind, performed as that vocabulary's fighters are knocked about (a swordsman falls holding
its sword).  The sword library's skeleton holds a sword joint a performer's take has not: retargeting
drives the target's own parts only (``retarget``), so the sword is left behind and the hands fall as
the swordsman's do."""
BORROW_FOR = tuple(BORROW_FROM)
"""The vocabularies that borrow.  A running library's reactions are its own kind (``stumble``)."""
BORROW_KINDS = ("hit_head", "hit_body", "stagger", "lose_balance", "fall")
"""One of each reaction the planner's response chains ask for (``fall`` brings its ``get_up``): six
actions in all."""


def pick_stretches(annotations: Sequence[ActionAnnotation]) -> list[tuple[int, int, list[ActionAnnotation]]]:
    """(first frame, last frame inclusive, annotations shifted to start at 0) of the first action of
    each of ``BORROW_KINDS`` (a fall with the get-up that starts where it ends)."""
    out = []
    acts = sorted(annotations, key=lambda a: a.start)
    for kind in BORROW_KINDS:
        k = next((i for i, a in enumerate(acts) if a.base == kind), None)
        if k is None:
            continue
        chain = [acts[k]]
        if kind == "fall" and k + 1 < len(acts) and acts[k + 1].base == "get_up" and acts[k + 1].start == acts[k].end:
            chain.append(acts[k + 1])
        start, end = chain[0].start, chain[-1].end
        out.append((start, end, [a.shifted(-start) for a in chain]))
    return out


def borrowed_sessions(sources: Sequence[tuple[Motion, Sequence[ActionAnnotation]]], source_parts: Sequence[BodyPart],
                      target_ref: Motion, target_parts: Sequence[BodyPart], *, source_face: np.ndarray | None = None,
                      target_face: np.ndarray | None = None) -> list[tuple[Motion, list[ActionAnnotation]]]:
    """The stretches to borrow from ``sources`` (the built-in library's takes with their annotations),
    each retargeted to ``target_ref``'s skeleton, as (motion, annotations covering all of it).

    Each kind comes from the first take that holds it; the take's first frame (a guard) is the source's
    reference pose, ``target_ref``'s first frame the target's; the faces are each head joint's forward
    (``retarget``)."""
    out: list[tuple[Motion, list[ActionAnnotation]]] = []
    wanted = set(BORROW_KINDS)
    for motion, anns in sources:
        stretches = [s for s in pick_stretches(anns) if s[2][0].base in wanted]
        if not stretches:
            continue
        whole = retarget(motion, source_parts, 0, target_ref.skeleton, target_parts, target_ref,
                         source_face=source_face, target_face=target_face)
        for start, end, shifted in stretches:
            piece = whole.slice(start, min(end + 1, whole.frame_count))
            name = f"{motion.name}_{shifted[0].base}_{start}"
            out.append((Motion(piece.skeleton, piece.fps, piece.root_positions, piece.rotations, name,
                               dict(piece.meta)), shifted))
            wanted.discard(shifted[0].base)
        if not wanted:
            break
    return out
