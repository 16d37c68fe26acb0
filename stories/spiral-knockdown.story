# Fig. 11 (a) of Shum et al.: a crowd of boxing pairs on spirals forming a
# shape; at the final check point the red-gloved fighters knock their
# opponents down.
#
# Two spirals side by side, like a pair of eyes seen from above, six pairs on
# each. Every pair fights its way 4 m inward along its spiral, arriving by
# 0:12. The red fighters think three moves ahead, the blue ones two; the blue
# fighters must stay on their feet until 0:12, and then each red fighter must
# knock his own opponent down at their last check point.
Title: The Spirals
Seed: 11
Length: 18s
Motions: boxing

CROWD LEFT:
    6 pairs of boxers, intelligence 3 against 2
    on a spiral around (-10, 0) from 3 m to 9 m
    each pair moves along the spiral inward, 4 m by 0:12.
    the red side knocks down the blue side at the last check point.

CROWD RIGHT:
    6 pairs of boxers, intelligence 3 against 2
    on a spiral around (10, 0) from 3 m to 9 m
    each pair moves along the spiral inward, 4 m by 0:12.
    the red side knocks down the blue side at the last check point.

EXT. PLAZA - NIGHT

LEFT's blue side must not fall before 0:12.
RIGHT's blue side must not fall before 0:12.
CAMERA shows the whole scene.
