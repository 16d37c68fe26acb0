# Issue 11 diagnosis: a knock-down required at 0:06 in a 10 s duel in reach.
Title: Down At Six
Seed: 0
Length: 10s
Motions: boxing

CAST:
    LEFT: boxer, boxer, intelligence 3, at (0, 0), facing RIGHT, red.
    RIGHT: boxer, boxer, intelligence 3, at (1.1, 0), blue.

INT. GYM - DAY

LEFT and RIGHT fight.
At 0:06, LEFT knocks down RIGHT.
