# Fig. 9 (left) of Shum et al., as we read it: a chaser catching a runaway that starts face to face.
#
# The paper's text gives no walls and no head start; its figure shows the two close together. Here
# they start 2 m apart, facing each other: RABBIT (depth 2) must turn before it can flee, and HOUND
# (depth 4) can see the turn coming. In open ground with a head start (the-catch.story) the same two
# runners, with the same speed and grip, never come within reach (docs/results.md, section 2).
# `stagefight experiment chase` plans this scene beside the-catch.
Title: Face Off
Seed: 0
Length: 10s
Motions: running

CAST:
    HOUND: runner, chaser, intelligence 4, at (0, 0), facing RABBIT, orange.
    RABBIT: runner, runaway, intelligence 2, at (2, 0), facing HOUND, cyan.

EXT. CITY PARK - DAY

HOUND chases RABBIT.
CAMERA follows HOUND and RABBIT.
