# Fig. 9 (right) of Shum et al.: two chasers after one runaway.
#
# HOUND and WOLF hunt RABBIT together: a catch by either pays both, so they
# plan as a team (the compiler makes two chasers of one runaway allies) and
# close in from two sides, while RABBIT keeps away from both.
Title: Pincer
Seed: 10
Length: 20s
Motions: running

CAST:
    HOUND: runner, chaser, intelligence 3, at (0, 0), facing RABBIT, orange.
    WOLF: runner, chaser, intelligence 3, at (0, 6), facing RABBIT, purple.
    RABBIT: runner, runaway, intelligence 2, at (4, 3), facing 0 deg, cyan.

EXT. CITY PARK - DAY

HOUND and WOLF chase RABBIT.
CAMERA follows HOUND, WOLF and RABBIT.
