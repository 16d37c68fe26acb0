# Issue 11 directions (held out): two pairs on a timed path, the red side knocks the blue side down at its end.
Title: Two Rings
Seed: 24
Length: 12s
Motions: boxing

CROWD PAIRS:
    2 pairs of boxers, intelligence 3
    in a grid of 2 by 1, 6 m apart around (0, 0)
    each pair follows the path +(0, 2) at 0:04, +(1, 4) at 0:08.
    the red side knocks down the blue side at the last check point.
