# Fig. 9 left, then Fig. 11 c, switched by a beat (issue 12, item 7): RUNNER's CAST line gives it the
# running motions alone, and from 0:03 it fights with the boxing motions instead.
#
# The beat adds boxing to RUNNER's library (running+boxing, linked where their poses meet). Before 0:03
# RUNNER chooses only running's walks, runs and stops, and runs to BRUTE; from 0:03 only boxing's guard,
# steps and blows (run-in-and-fight.story gives it both from the start). The style changes by its own
# beat, at the same time: between 0:04 and 0:12 RUNNER must land a jab, a boxing blow, on BRUTE.
Title: Run, Then Box
Seed: 11
Length: 14s
Motions: boxing

CAST:
    RUNNER: running, chaser, at (-9, 0), facing BRUTE, blue.
    BRUTE: boxer, at (0, 0), facing RUNNER, red.

EXT. PARKING LOT - NIGHT

RUNNER goes to (-2.5, 0).
From 0:03, RUNNER fights with the boxing motions.
From 0:03, RUNNER fights like a boxer.
From 0:03, RUNNER and BRUTE fight.
RUNNER must hit BRUTE with a jab between 0:04 and 0:12.
CAMERA follows RUNNER and BRUTE.
