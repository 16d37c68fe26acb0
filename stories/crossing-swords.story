# Fig. 11 (b) of Shum et al.: sword pairs on crossing trajectories, apart in
# time.
#
# Four duels on four lines laid out like a # seen from above, 12 m apart.
# The EAST pairs fight their way along the two east-west lines first, passing
# the crossings between 0:08 and 0:22 and moving on east; the NORTH pairs
# fence on the spot well south of the square until 0:32 and only then work
# north along the two north-south lines, reaching the crossings at 0:42 and
# 0:52, long after the first pairs have gone. Their paths cross, their times do not.
Title: Crossroads
Seed: 14
Length: 52s
Motions: sword

CROWD EAST:
    2 pairs of swordsmen, intelligence 2
    in a grid of 1 by 2, 12 m apart around (-13, 0)
    each pair follows the path +(9, 0) at 0:10, +(18, 0) at 0:20, +(26, 0) at 0:30,
        +(34, 0) at 0:52.

CROWD NORTH:
    2 pairs of swordsmen, intelligence 2
    in a grid of 2 by 1, 12 m apart around (0, -20)
    each pair follows the path +(0, 4) at 0:32, +(0, 14) at 0:42, +(0, 26) at 0:52.

EXT. CROSSROADS - DAY

CAMERA shows the whole scene.
