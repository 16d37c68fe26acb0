# `stagefight bench plan`'s duel in reach (issue 14): two plain boxers 1.1 m
# apart, facing each other, where the game trees are widest (every attack is
# in range from the first decision). The bench plans its first 2 s.
Title: Bench Duel
Seed: 1
Length: 2s
Motions: boxing

CAST:
    LEFT: boxer, boxer, intelligence 3, at (0, 0), facing RIGHT, red.
    RIGHT: boxer, boxer, intelligence 3, at (1.1, 0), blue.

INT. GYM - DAY

LEFT and RIGHT fight.
