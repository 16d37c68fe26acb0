# Issue 11 directions (tuning set): a timed path of four check points while fighting.
Title: Keep Moving
Seed: 4
Length: 12s
Motions: boxing

CAST:
    ANA: boxer, intelligence 3, at (0, 0), facing BEA, red.
    BEA: boxer, intelligence 3, at (1, 0), blue.

EXT. STREET - DAY

ANA and BEA fight.
ANA and BEA follow the path (2, 0) at 0:03, (4, 1) at 0:06, (6, 3) at 0:09, (7, 5) at 0:11.
BEA must not fall before 0:09.
