# Two chasers of one runaway, starting side by side (issue 10). HOUND and
# WOLF start 60 cm apart behind RABBIT and are allies; both run for the same
# runaway. Watch whether the two chasers run through each other.
Title: Close Pincer
Seed: 6
Length: 12s
Motions: running

CAST:
    HOUND: runner, chaser, intelligence 3, at (0, 0), facing RABBIT, orange.
    WOLF: runner, chaser, intelligence 3, at (0, 0.6), facing RABBIT, purple.
    RABBIT: runner, runaway, intelligence 2, at (3, 0.3), facing 0 deg, cyan.

EXT. CITY PARK - DAY

HOUND and WOLF chase RABBIT.
CAMERA follows HOUND, WOLF and RABBIT.
