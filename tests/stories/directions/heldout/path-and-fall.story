# Issue 11 directions (held out): a timed path and a fall at its last check point.
Title: End Of The Road
Seed: 22
Length: 12s
Motions: boxing

CAST:
    OTTO: boxer, intelligence 3, at (0, 0), facing IVAN, red.
    IVAN: boxer, intelligence 3, at (1, 0), blue.

EXT. PIER - DAY

OTTO and IVAN fight.
OTTO and IVAN follow the path (-2, 1) at 0:04, (-4, 3) at 0:08.
OTTO knocks down IVAN at the last check point.
