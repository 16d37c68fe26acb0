# `stagefight bench plan`'s crowd (issue 14): sixteen boxing pairs in a grid,
# 12 m apart (farther than the solid rule's 8 m meeting distance, so each pair
# is a component of its own), so the planner spreads them over the workers. The bench compares one job with all cores on it.
Title: Bench Crowd
Seed: 1
Length: 4s
Motions: boxing

CROWD GRID:
    16 pairs of boxers, intelligence 2
    in a grid of 4 by 4, 12 m apart around (0, 0)

EXT. GYM - DAY

CAMERA shows the whole scene.
