# Fig. 9 left, then Fig. 11 c, in one character: a runner runs in and then fights (issue 12, item 7).
#
# RUNNER's CAST line names two libraries of one skeleton, "running and boxing": its motion graph holds
# both, linked where their poses meet, and the planner moves between them. RUNNER starts nine metres
# away as a chaser (running's walks, runs, sprints and its tackle), and from 0:06 fights like a boxer:
# between 0:10 and 0:16 it must land a jab, a boxing blow, on BRUTE.
Title: Run In and Fight
Seed: 11
Length: 20s
Motions: boxing

CAST:
    RUNNER: running and boxing, chaser, at (-9, 0), facing BRUTE, blue.
    BRUTE: boxer, at (0, 0), facing RUNNER, red.

EXT. PARKING LOT - NIGHT

RUNNER chases BRUTE.
From 0:06, RUNNER fights like a boxer.
RUNNER and BRUTE fight.
RUNNER must hit BRUTE with a jab between 0:10 and 0:16.
CAMERA follows RUNNER and BRUTE.
