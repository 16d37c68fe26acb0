# Issue 11 directions (tuning set): a timed fall and a timed knock-down in one duel, boxers in reach.
Title: Down On Time
Seed: 1
Length: 12s
Motions: boxing

CAST:
    LEFT: boxer, intelligence 3, at (0, 0), facing RIGHT, red.
    RIGHT: boxer, intelligence 3, at (1.1, 0), blue.

INT. GYM - DAY

LEFT and RIGHT fight.
At 0:06, LEFT knocks down RIGHT.
RIGHT must not fall before 0:05.
