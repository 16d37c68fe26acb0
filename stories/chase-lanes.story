# Fig. 10 (right) of Shum et al.: many chasing pairs on several trajectories
# that never collide.
#
# Three groups of chases side by side, one kind of trajectory each: five
# pairs running counter-clockwise round a ring of 14 m radius in the middle,
# three more round a ring of 9 m to the west (each pair 10 m along its ring,
# never as far as where the next pair started), and three pairs sprinting
# down and back lanes 20 m apart to the east. The chases do not see one another; they stay
# apart because no two trajectories come near: however each chase goes, no
# two pairs ever meet.
Title: Rush Hour
Seed: 13
Length: 20s
Motions: running

CROWD RING:
    5 pairs of runners, chaser against runaway, intelligence 3 against 2
    on a circle of radius 14 m around (0, 0)
    each pair moves along the circle, 10 m by 0:20.

CROWD WEST:
    3 pairs of runners, chaser against runaway, intelligence 3 against 2
    on a circle of radius 9 m around (-36, 0)
    each pair moves along the circle, 10 m by 0:20.

CROWD LANES:
    3 pairs of runners, chaser against runaway, intelligence 3 against 2
    in a grid of 1 by 3, 20 m apart around (32, 0)
    each pair follows the path +(16, 0) at 0:10, +(0, 0) at 0:20.

EXT. STADIUM - NIGHT

CAMERA shows the whole scene.
