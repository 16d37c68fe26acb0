# Fig. 10 (left) of Shum et al.: a chase along a circle of check points.
#
# The animator lays out a running track: eight check points on a circle of
# 8 m around the fountain, one lap in 24 s and then on to the start again.
# RABBIT runs the lap with HOUND on its heels; both follow the same track,
# competing locally (one chasing, one fleeing) while cooperating to keep to it.
Title: Round the Fountain
Seed: 12
Length: 30s
Motions: running

CAST:
    HOUND: runner, chaser, intelligence 3, at (8, -3), facing 90 deg, orange.
    RABBIT: runner, runaway, intelligence 2, at (8, 0), facing 90 deg, cyan.

EXT. TOWN SQUARE - DAY

HOUND chases RABBIT.
HOUND and RABBIT follow the path (5.66, 5.66) at 0:03, (0, 8) at 0:06,
    (-5.66, 5.66) at 0:09, (-8, 0) at 0:12, (-5.66, -5.66) at 0:15,
    (0, -8) at 0:18, (5.66, -5.66) at 0:21, (8, 0) at 0:24, (5.66, 5.66) at 0:27.
CAMERA shows the whole scene.
