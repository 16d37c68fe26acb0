# Fig. 9 and 10: two chasers after one runaway, and chasing pairs on a circle.
Title: Chases
Author: stagefight tests
Seed: 5
Length: 0:25
Frame rate: 24
Motions: running

CAST:
    SEEKER: runner, chaser, intelligence 4, at (0, 0), orange.
    HUNTER: runner, chaser, intelligence 2, at (0, 6), facing -90 deg, purple.
    RUNNER: runner, runaway, intelligence 2, at (4, 3).

CROWD RING:
    6 pairs of runners, chaser against runaway, intelligence 4 against 2
    on a circle of radius 10 m around (0, 0)
    each pair moves along the circle, 12 m by 0:20.

EXT. PARK - DAY

SEEKER and HUNTER chase RUNNER.
RUNNER follows the path (10, 3) at 0:08, (14, 10) at 0:16.
When RUNNER reaches the last check point, RUNNER stumbles.
CAMERA follows SEEKER, HUNTER and RUNNER.
