# A tighter crowd (issue 10): four boxing pairs on a circle of radius 2.2 m
# (neighbouring pairs' middles 3.1 m apart), each pair drifting 1.5 m toward
# the centre while it fights. Watch whether the pairs keep out of each
# other's way or merge into one tangle.
Title: Tight Ring
Seed: 8
Length: 10s
Motions: boxing

CROWD RING:
    4 pairs of boxers, intelligence 3
    on a circle of radius 2.2 m around (0, 0)
    each pair moves toward (0, 0), 1.5 m by 0:08.

EXT. YARD - DAY

CAMERA shows the whole scene.
