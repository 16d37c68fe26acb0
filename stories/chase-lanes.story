# Fig. 10 (right) of Shum et al.: many chasing pairs on several trajectories
# that never collide.
#
# Three groups of chases side by side, one kind of trajectory each: five
# pairs running counter-clockwise round a 14 m ring in the middle, three more
# round a 9 m ring to the west, and three pairs sprinting down and back
# lanes 12 m apart to the east. The chases do not see one another; they stay
# apart because no two trajectories come near, and every runner weighs its
# trajectory ten times more than a plain chaser or runaway does, so however
# each chase goes, no two pairs ever meet.
Title: Rush Hour
Seed: 13
Length: 20s
Motions: running

STYLE hunter, like chaser:
    follows paths 100

STYLE quarry, like runaway:
    follows paths 100

CROWD RING:
    5 pairs of runners, hunter against quarry, intelligence 3 against 2
    on a circle of radius 14 m around (0, 0)
    each pair moves along the circle, 20 m by 0:20.

CROWD WEST:
    3 pairs of runners, hunter against quarry, intelligence 3 against 2
    on a circle of radius 9 m around (-36, 0)
    each pair moves along the circle, 16 m by 0:20.

CROWD LANES:
    3 pairs of runners, hunter against quarry, intelligence 3 against 2
    in a grid of 1 by 3, 12 m apart around (32, 0)
    each pair follows the path +(16, 0) at 0:10, +(0, 0) at 0:20.

EXT. STADIUM - NIGHT

CAMERA shows the whole scene.
