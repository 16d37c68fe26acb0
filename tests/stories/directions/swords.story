# Issue 11 directions (tuning set): a sword duel with a timed fall.
Title: Steel At Seven
Seed: 7
Length: 12s
Motions: sword

CAST:
    KAI: swordsman, intelligence 3, at (0, 0), facing JIN, red.
    JIN: swordsman, intelligence 3, at (1.6, 0), blue.

EXT. COURTYARD - DAY

KAI and JIN fight.
At 0:07, JIN falls.
KAI must not fall before 0:10.
