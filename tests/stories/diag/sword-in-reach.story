# Issue 11 diagnosis: two swordsmen at a blade's length (1.5 m), same depth.
Title: Blades In Reach
Seed: 0
Length: 6s
Motions: sword

CAST:
    LEFT: swordsman, intelligence 3, at (0, 0), facing RIGHT, blue.
    RIGHT: swordsman, intelligence 3, at (1.5, 0), red.

EXT. COURTYARD - DAY

LEFT and RIGHT fight.
