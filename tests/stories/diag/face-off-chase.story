# Issue 11 diagnosis: a chase that starts face to face, 2 m apart (a guess at the paper's Fig. 9
# left: the runaway must turn before it can flee, and the deeper chaser can use that).
Title: Face Off
Seed: 0
Length: 10s
Motions: running

CAST:
    HOUND: runner, chaser, intelligence 4, at (0, 0), facing RABBIT, orange.
    RABBIT: runner, runaway, intelligence 2, at (2, 0), facing HOUND, cyan.

EXT. CITY PARK - DAY

HOUND chases RABBIT.
