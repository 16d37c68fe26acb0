# Issue 11 diagnosis: two plain boxers in reach (1.1 m apart), same depth.
# tests/diag_fight.py overrides seed, depth and length; blows thrown and landed per minute.
Title: In Reach
Seed: 0
Length: 6s
Motions: boxing

CAST:
    LEFT: boxer, boxer, intelligence 3, at (0, 0), facing RIGHT, red.
    RIGHT: boxer, boxer, intelligence 3, at (1.1, 0), blue.

INT. GYM - DAY

LEFT and RIGHT fight.
