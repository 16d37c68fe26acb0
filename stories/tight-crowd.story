# A tight crowd: four boxing pairs side by side, 3 m apart (issue 10).
#
# Written from docs/language.md as a new user would: a grid of four pairs in
# a row, each pair squaring off along the row. Watch whether neighbouring
# pairs stay apart or merge into one tangle.
Title: Tight Crowd
Seed: 3
Length: 10s
Motions: boxing

CROWD RING:
    4 pairs of boxers, intelligence 3
    in a grid of 4 by 1, 3 m apart around (0, 0)

EXT. GYM - DAY

CAMERA shows the whole scene.
