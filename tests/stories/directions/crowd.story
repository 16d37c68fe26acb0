# Issue 11 directions (tuning set): a crowd of boxing pairs; the red side knocks down the blue at the last check point.
Title: Three Rings
Seed: 6
Length: 12s
Motions: boxing

CROWD RING:
    3 pairs of boxers, intelligence 3 against 2
    in a grid of 3 by 1, 5 m apart around (0, 0)
    each pair follows the path +(2, 0) at 0:06.
    the red side knocks down the blue side at the last check point.

EXT. PLAZA - NIGHT

RING's blue side must not fall before 0:05.
