# Fig. 11 (b) of Shum et al.: sword pairs on crossing trajectories, apart in
# time.
#
# Four duels on four lines laid out like a # seen from above, 12 m apart.
# The EAST pairs fight their way along the two east-west lines first, passing
# the crossings between 0:08 and 0:22; the NORTH pairs fence on the spot south
# of the square until 0:28 and only then work north along the two north-south
# lines, reaching the crossings from 0:35, long after the first pairs have
# gone. Their paths cross, their times do not. Every pair fights under a
# style that weighs the path ten times more than a plain swordsman does, so
# that it keeps to its schedule.
Title: Crossroads
Seed: 14
Length: 48s
Motions: sword

STYLE column, like swordsman:
    follows paths 100

CROWD EAST:
    2 pairs of swordsmen, column, intelligence 2
    in a grid of 1 by 2, 12 m apart around (-13, 0)
    each pair follows the path +(9, 0) at 0:10, +(18, 0) at 0:20, +(26, 0) at 0:28.

CROWD NORTH:
    2 pairs of swordsmen, column, intelligence 2
    in a grid of 2 by 1, 12 m apart around (0, -16)
    each pair follows the path +(0, 4) at 0:28, +(0, 13) at 0:38, +(0, 22) at 0:48.

EXT. CROSSROADS - DAY

CAMERA shows the whole scene.
