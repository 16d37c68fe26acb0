# Fig. 12 (top) of Shum et al.: two boxers fight while following a path.
#
# Both fighters are given the same winding path through a car park, five
# check points with times. They compete as usual (each scores the blows it
# lands and fears the blows it takes) but share the cooperative score of
# keeping to the path, so they trade blows on the move instead of blocking
# each other off it. `stagefight experiment path` plans this scene
# with the paper's separate cooperative score and with the folded objective
# of its earlier work [1], where opponents block each other from the path.
Title: On the Move
Seed: 6
Length: 16s
Motions: boxing

CAST:
    MARCO: boxer, intelligence 3, at (0, 0), facing LUIS, red.
    LUIS: boxer, intelligence 3, at (0.9, 0), blue.

EXT. CAR PARK - NIGHT

MARCO and LUIS fight.
MARCO and LUIS follow the path (2, 1) at 0:03, (4, 3) at 0:06, (5, 6) at 0:09,
    (7, 8) at 0:12, (10, 8) at 0:15.
CAMERA follows MARCO and LUIS.
