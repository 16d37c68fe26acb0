# Fig. 11(a): a crowd of boxing pairs on a spiral; the red side knocks the
# blue side down at the last check point.
Title: The Spiral
Seed: 11
Length: 30s
Motions: boxing

CROWD SPIRAL:
    12 pairs of boxers, infighter against outboxer, intelligence 3
    on a spiral around (0, 0) from 2 m to 12 m
    each pair moves along the spiral inward, 4 m by 0:20.
    the red side knocks down the blue side at the last check point.

SCENE 1 - THE SPIRAL

CAMERA orbits (0, 0) at 18 m.
SPIRAL's blue side must not fall before 0:18.
