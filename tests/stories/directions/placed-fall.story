# Issue 11 directions (tuning set): a knock-down at a place, reached along a timed path.
Title: On The Spot
Seed: 3
Length: 12s
Motions: boxing

CAST:
    MARCO: boxer, intelligence 3, at (0, 0), facing LUIS, red.
    LUIS: boxer, intelligence 3, at (1, 0), blue.

EXT. CAR PARK - NIGHT

MARCO and LUIS fight.
MARCO and LUIS follow the path (2, 1) at 0:04.
MARCO knocks down LUIS at (4, 2).
